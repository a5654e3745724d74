//! `vbi cache`: where the FMU cache is, what it holds, and emptying it.

use anyhow::Result;
use vbi::package::{cache_dir, cache_usage, clean_cache};

/// What `vbi cache` does.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Action {
    /// Print the folder, its entries (one per FMU structure), library copies and size.
    Info,
    /// Remove every entry and library copy (they are made again when needed).
    Clean,
}

/// Runs `vbi cache ACTION`.
pub fn run(action: Action) -> Result<()> {
    let root = cache_dir();
    let mb = |bytes: u64| bytes as f64 / (1 << 20) as f64;
    match action {
        Action::Info => {
            let (entries, libraries, bytes) = cache_usage(&root);
            println!("{}: {entries} FMU entries, {libraries} library copies, {:.1} MB", root.display(), mb(bytes));
        }
        Action::Clean => {
            let (entries, libraries, bytes) = clean_cache(&root)?;
            println!(
                "removed {entries} FMU entries and {libraries} library copies ({:.1} MB) from {}",
                mb(bytes),
                root.display()
            );
        }
    }
    Ok(())
}
