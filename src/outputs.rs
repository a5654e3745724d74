//! One output policy for every command that writes: no output may be one of the command's inputs
//! (the same file, or a link to one), lie inside the FMU cache, or hold an input inside a folder it
//! writes; and files are written whole, to a temporary name beside them and then renamed, so that a
//! command stopped midway leaves no half file where its output goes.

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};

/// The path made absolute without following a last component that does not exist yet.
fn resolved(p: &Path) -> Option<PathBuf> {
    if let Ok(c) = p.canonicalize() {
        return Some(c);
    }
    let folder = match p.parent() {
        Some(f) if !f.as_os_str().is_empty() => f.canonicalize().ok()?,
        _ => std::env::current_dir().ok()?,
    };
    Some(folder.join(p.file_name()?))
}

/// The same file: the same resolved path, or (for files that exist) the same device and inode.
pub fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            if x.dev() == y.dev() && x.ino() == y.ino() {
                return true;
            }
        }
    }
    matches!((resolved(a), resolved(b)), (Some(x), Some(y)) if x == y)
}

/// What a command reads: its outputs are checked against these and against the FMU cache.
pub struct Outputs {
    inputs: Vec<PathBuf>,
}

impl Outputs {
    /// For a command that reads `inputs`.
    pub fn new(inputs: &[&Path]) -> Self {
        Outputs { inputs: inputs.iter().map(|p| p.to_path_buf()).collect() }
    }

    /// Refuses the file `out`, given by `option`: an input, a link to one, or a file of the FMU cache.
    pub fn check(&self, option: &str, out: &Path) -> Result<()> {
        if let Some(input) = self.inputs.iter().find(|i| same_file(i, out)) {
            bail!("{option} {} is an input of this command ({}): choose another file", out.display(), input.display());
        }
        if in_cache(out) {
            bail!(
                "{option} {} is inside the FMU cache ({}): choose a file elsewhere",
                out.display(),
                vbi_system::package::cache_dir().display()
            );
        }
        Ok(())
    }

    /// Refuses the folder `dir`, given by `option`, that the command writes `files` into: the files
    /// as [`Outputs::check`] does, an input inside the folder, and a folder inside the FMU cache.
    pub fn check_folder(&self, option: &str, dir: &Path, files: &[&str]) -> Result<()> {
        if in_cache(dir) {
            bail!(
                "{option} {} is inside the FMU cache ({}): choose a folder elsewhere",
                dir.display(),
                vbi_system::package::cache_dir().display()
            );
        }
        if let Some(folder) = resolved(dir) {
            if let Some(input) = self.inputs.iter().find(|i| resolved(i).is_some_and(|i| i.starts_with(&folder))) {
                if files.is_empty() {
                    bail!(
                        "{option} {} holds an input of this command ({}), and the command writes into it: choose another folder",
                        dir.display(),
                        input.display()
                    );
                }
            }
        }
        for file in files {
            self.check(option, &dir.join(file))?;
        }
        Ok(())
    }
}

/// Whether a path lies in the FMU cache.
fn in_cache(p: &Path) -> bool {
    match (resolved(p), vbi_system::package::cache_dir().canonicalize()) {
        (Some(p), Ok(cache)) => p.starts_with(cache),
        _ => false,
    }
}

/// Writes a file whole: to a temporary name beside it (a dot file), then renamed (the studies' own
/// [`vbi_system::sweep::write_whole`]).
pub use vbi_system::sweep::write_whole;
