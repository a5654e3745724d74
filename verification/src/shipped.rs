//! What the report's studies take from the source tree: the workspace's folder and its shipped
//! scenarios (`scenarios/`).

use std::path::{Path, PathBuf};

use anyhow::Result;
use vbi_scenario::Scenario;

/// The workspace's folder (this crate's parent).
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// A shipped scenario (`scenarios/NAME`).
pub fn scenario(name: &str) -> Result<Scenario> {
    Ok(Scenario::load(&workspace().join("scenarios").join(name))?)
}
