//! An FMU archive opened for use: unpacked to a temporary folder (removed when the Fmu is dropped),
//! its modelDescription read, its binary loaded with every FMI function resolved.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result, bail};

use crate::import::description::ModelDescription;
use crate::import::library::Fmi2Library;
use crate::package::platform;

/// An opened FMU.
pub struct Fmu {
    /// Its model description.
    pub description: ModelDescription,
    /// The loaded binary.
    pub library: Arc<Fmi2Library>,
    folder: tempfile::TempDir,
}

impl Fmu {
    /// Opens a .fmu file.
    pub fn open(path: &Path) -> Result<Self> {
        let file = std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
        let mut archive =
            zip::ZipArchive::new(file).with_context(|| format!("{} is not a zip archive", path.display()))?;
        let folder = tempfile::Builder::new().prefix("vbi-fmu-").tempdir().context("cannot make a temporary folder")?;
        archive.extract(folder.path()).with_context(|| format!("cannot unpack {}", path.display()))?;
        let xml_path = folder.path().join("modelDescription.xml");
        let xml = std::fs::read_to_string(&xml_path)
            .with_context(|| format!("{}: no modelDescription.xml", path.display()))?;
        let description = ModelDescription::parse(&xml, &format!("{}: modelDescription.xml", path.display()))?;
        let binary = folder.path().join("binaries").join(platform()).join(format!(
            "{}{}",
            description.model_identifier,
            std::env::consts::DLL_SUFFIX
        ));
        if !binary.is_file() {
            bail!(
                "{}: no binary for this platform (binaries/{}/{}{})",
                path.display(),
                platform(),
                description.model_identifier,
                std::env::consts::DLL_SUFFIX
            );
        }
        let library = Arc::new(Fmi2Library::open(&binary).with_context(|| format!("{}", path.display()))?);
        Ok(Fmu { description, library, folder })
    }

    /// The `file:` URI of the unpacked resources folder.
    pub fn resource_uri(&self) -> String {
        format!("file://{}", self.resources().display())
    }

    /// The unpacked resources folder.
    pub fn resources(&self) -> PathBuf {
        self.folder.path().join("resources")
    }
}
