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

/// Unpacks the zip archive at `path` into `dir` (an FMU, an SSP), the error naming the archive.
pub fn unpack(path: &Path, dir: &Path) -> Result<()> {
    let file = std::fs::File::open(path).map_err(Error::io(format!("cannot open {}", path.display())))?;
    let mut archive =
        zip::ZipArchive::new(file).map_err(Error::archive(format!("{} is not a zip archive", path.display())))?;
    archive.extract(dir).map_err(Error::archive(format!("cannot unpack {}", path.display())))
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
        let xml = std::fs::read_to_string(dir.join("modelDescription.xml")).map_err(|_| Error::ModelDescription {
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

    /// The `file:` URI of the unpacked resources folder.
    pub fn resource_uri(&self) -> String {
        format!("file://{}", self.resources().display())
    }

    /// The unpacked resources folder.
    pub fn resources(&self) -> PathBuf {
        match &self.folder {
            Folder::Temporary(t) => t.path().join("resources"),
            Folder::Given(p) => p.join("resources"),
        }
    }
}
