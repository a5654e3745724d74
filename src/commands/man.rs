//! `vbi man [--out DIR]`: the manual pages, made from the command line's own definition.

use std::path::Path;

use anyhow::{Context, Result};

/// Writes `vbi.1` to standard output, or one page per command into `out`.
pub fn run(command: clap::Command, out: Option<&Path>, quiet: bool) -> Result<()> {
    let Some(dir) = out else {
        let mut page = Vec::new();
        clap_mangen::Man::new(command).render(&mut page).context("cannot render the manual page")?;
        use std::io::Write;
        return std::io::stdout().write_all(&page).context("cannot write to standard output");
    };
    vbi::outputs::Outputs::new(&[]).check_folder("--out", dir, &["vbi.1"])?;
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    clap_mangen::generate_to(command, dir).with_context(|| format!("cannot write the pages into {}", dir.display()))?;
    if !quiet {
        println!("wrote the manual pages into {}", dir.display());
    }
    Ok(())
}
