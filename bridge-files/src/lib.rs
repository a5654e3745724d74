//! The files a user's own bridge comes in, as plain data with their checks: the modes file (JSON,
//! a contract: DESIGN.md, "Any bridge") of mode shapes along the track ([`modes`]), and the frame
//! file (TOML or JSON) of a plane or space frame ([`frame`]). Every refusal names the place in the
//! file: the key, the mode, the station, the member.

pub mod frame;
pub mod modes;

pub use frame::FrameFile;
pub use modes::{Mode, ModesFile};

use std::path::Path;

/// The largest file read, bytes: a modes file of 2000 modes at 100 000 stations with slopes is
/// under 8 GB of text, which no bridge needs; 512 MiB holds 20 million values.
pub const MAX_FILE_BYTES: u64 = 512 << 20;

/// The text of a file, refused when it is larger than [`MAX_FILE_BYTES`] or not UTF-8.
pub fn read_text(path: &Path) -> Result<String, String> {
    let size = std::fs::metadata(path).map_err(|e| format!("{}: {e}", path.display()))?.len();
    if size > MAX_FILE_BYTES {
        return Err(format!("{}: {size} bytes, more than the {MAX_FILE_BYTES} a bridge file may have", path.display()));
    }
    std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// A refusal: where (a key path such as `modes[2].shape[5]`) and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Fault {
    /// The place in the file, array indices from 0.
    pub at: String,
    /// What is wrong.
    pub reason: String,
}

impl Fault {
    /// A fault at `at`.
    pub fn new(at: impl Into<String>, reason: impl Into<String>) -> Self {
        Fault { at: at.into(), reason: reason.into() }
    }
}

impl std::fmt::Display for Fault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.at.is_empty() { write!(f, "{}", self.reason) } else { write!(f, "{}: {}", self.at, self.reason) }
    }
}

/// A number as a message shows it (1e-300, not three hundred zeros).
pub(crate) fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e7).contains(&v.abs()) { format!("{v}") } else { format!("{v:e}") }
}
