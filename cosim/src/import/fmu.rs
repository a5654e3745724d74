//! An FMU opened for use: its modelDescription read and its binary loaded with every FMI function
//! resolved. From a .fmu archive (unpacked to a temporary folder, removed when the Fmu is dropped) or
//! from a folder that holds an FMU unpacked already (no decompression: fast start-up).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::import::description::ModelDescription;
use crate::import::library::Fmi2Library;
use crate::{Error, Result};

/// `binaries/<platform>` folder name of FMI 2.0 (§2.3) for this machine.
pub fn platform() -> &'static str {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("macos", _) => "darwin64",
        ("windows", _) => "win64",
        _ => "linux64",
    }
}

/// The most bytes an archive (an FMU, an SSP) may unpack to, counted as they are read (a declared
/// size can lie): 1 GiB, ten times the largest FMU pair vbi writes with its libraries.
pub const MAX_UNPACKED_BYTES: u64 = 1 << 30;
/// The most entries an archive may have.
pub const MAX_ENTRIES: usize = 100_000;
/// The largest XML file read (a modelDescription, a SystemStructure.ssd), bytes.
pub const MAX_XML_BYTES: u64 = 256 << 20;

/// Unpacks the zip archive at `path` into `dir` (an FMU, an SSP), the error naming the archive: each
/// entry at its own name inside `dir` (none may leave it), at most [`MAX_ENTRIES`] and
/// [`MAX_UNPACKED_BYTES`] in all as read, whatever the archive declares.
pub fn unpack(path: &Path, dir: &Path) -> Result<()> {
    unpack_within(path, dir, MAX_UNPACKED_BYTES)
}

/// [`unpack`] with at most `limit` bytes unpacked.
fn unpack_within(path: &Path, dir: &Path, limit: u64) -> Result<()> {
    let at = path.display().to_string();
    let file = std::fs::File::open(path).map_err(Error::io(format!("cannot open {at}")))?;
    let mut archive = zip::ZipArchive::new(file).map_err(Error::archive(format!("{at} is not a zip archive")))?;
    let too_big = |what: String| Error::Invalid(format!("{at}: {what}"));
    if archive.len() > MAX_ENTRIES {
        return Err(too_big(format!("{} entries, more than the {MAX_ENTRIES} an archive may have", archive.len())));
    }
    let mut left = limit;
    for k in 0..archive.len() {
        let mut entry = archive.by_index(k).map_err(Error::archive(format!("cannot unpack {at}")))?;
        let name = entry
            .enclosed_name()
            .ok_or_else(|| too_big(format!("entry `{}` would leave the folder it is unpacked to", entry.name())))?;
        let target = dir.join(name);
        if entry.is_dir() {
            std::fs::create_dir_all(&target).map_err(Error::io(format!("cannot unpack {at}")))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(Error::io(format!("cannot unpack {at}")))?;
        }
        let mut out = std::fs::File::create(&target).map_err(Error::io(format!("cannot unpack {at}")))?;
        let copied = std::io::copy(&mut std::io::Read::take(&mut entry, left + 1), &mut out)
            .map_err(Error::io(format!("cannot unpack {at}")))?;
        if copied > left {
            return Err(too_big(format!("unpacks to more than {limit} bytes (as read)")));
        }
        left -= copied;
    }
    Ok(())
}

/// Where the unpacked FMU lies.
enum Folder {
    /// Unpacked by us; removed on drop.
    Temporary(tempfile::TempDir),
    /// Given unpacked; left alone.
    Given(PathBuf),
}

/// An opened FMU.
pub struct Fmu {
    /// Its model description.
    pub description: Arc<ModelDescription>,
    /// The loaded binary.
    pub library: Arc<Fmi2Library>,
    folder: Folder,
}

impl Fmu {
    /// Opens a .fmu file.
    pub fn open(path: &Path) -> Result<Self> {
        let folder = tempfile::Builder::new()
            .prefix("vbi-fmu-")
            .tempdir()
            .map_err(Error::io("cannot make a temporary folder"))?;
        unpack(path, folder.path())?;
        let dir = folder.path().to_path_buf();
        Fmu::load(&dir, &path.display().to_string(), Folder::Temporary(folder))
    }

    /// Opens an FMU unpacked in `dir` (modelDescription.xml, binaries/, resources/).
    pub fn open_unpacked(dir: &Path) -> Result<Self> {
        Fmu::load(dir, &dir.display().to_string(), Folder::Given(dir.to_path_buf()))
    }

    fn load(dir: &Path, origin: &str, folder: Folder) -> Result<Self> {
        let md = dir.join("modelDescription.xml");
        if let Ok(meta) = std::fs::metadata(&md)
            && meta.len() > MAX_XML_BYTES
        {
            return Err(Error::ModelDescription {
                origin: origin.to_string(),
                problem: format!("modelDescription.xml has {} bytes, more than {MAX_XML_BYTES}", meta.len()),
            });
        }
        let xml = std::fs::read_to_string(&md).map_err(|_| Error::ModelDescription {
            origin: origin.to_string(),
            problem: "no modelDescription.xml".into(),
        })?;
        let description = ModelDescription::parse(&xml, &format!("{origin}: modelDescription.xml"))?;
        let file = format!("{}{}", description.model_identifier, std::env::consts::DLL_SUFFIX);
        let binary = dir.join("binaries").join(platform()).join(&file);
        if !binary.is_file() {
            return Err(Error::Load {
                library: binary,
                reason: format!("{origin}: no binary for this platform (binaries/{}/{file})", platform()),
            });
        }
        let library = Arc::new(Fmi2Library::open(&binary)?);
        Ok(Fmu { description: Arc::new(description), library, folder })
    }

    /// The `file:` URI of the unpacked resources folder, percent-encoded (RFC 8089), with its
    /// trailing slash (a folder).
    pub fn resource_uri(&self) -> String {
        let folder = std::path::absolute(self.resources()).unwrap_or_else(|_| self.resources());
        match url::Url::from_directory_path(&folder) {
            Ok(uri) => uri.into(),
            // Only a relative path is refused, and the path is absolute.
            Err(()) => format!("file://{}", folder.display()),
        }
    }

    /// The unpacked resources folder.
    pub fn resources(&self) -> PathBuf {
        match &self.folder {
            Folder::Temporary(t) => t.path().join("resources"),
            Folder::Given(p) => p.join("resources"),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::io::Write;

    use super::*;

    /// An archive is unpacked up to its limit as read: a small archive whose entry inflates past the
    /// limit is refused, having written no more than the limit (and one byte); within it, all of it.
    #[test]
    fn an_archive_is_unpacked_within_its_limit_as_read() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bomb.zip");
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("resources/zeros.bin", options).unwrap();
        zip.write_all(&vec![0u8; 4 << 20]).unwrap();
        zip.finish().unwrap();
        assert!(std::fs::metadata(&path).unwrap().len() < 64 << 10, "4 MiB of zeros deflate to a few kB");
        let out = dir.path().join("out");
        let e = unpack_within(&path, &out, 1 << 20).unwrap_err().to_string();
        assert!(e.contains("unpacks to more than 1048576 bytes (as read)"), "{e}");
        let written = std::fs::metadata(out.join("resources/zeros.bin")).unwrap().len();
        assert!(written <= (1 << 20) + 1, "{written} bytes written");
        let fine = dir.path().join("fine");
        unpack_within(&path, &fine, 8 << 20).unwrap();
        assert_eq!(std::fs::metadata(fine.join("resources/zeros.bin")).unwrap().len(), 4 << 20);
    }
}
