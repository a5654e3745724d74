//! `vbi verify [--quick] [--out DIR]`: the verification report's suite
//! ([`vbi_verification::suite`]) with a progress bar, written as `DIR/report.md` (with SVG plots)
//! and `DIR/report.json`; an error when a figure does not hold.

use std::path::Path;

use anyhow::{Context, Result, bail};
use vbi_verification::suite::{Progress, report, runs};

/// The progress bar of the suite.
struct Bar(indicatif::ProgressBar);

impl Progress for Bar {
    fn study(&self, what: &str) {
        self.0.set_message(what.to_string());
    }
    fn tick(&self) {
        self.0.inc(1);
    }
}

/// Runs the report's studies and writes it into `out`; fails when a figure does not hold.
pub fn run(quick: bool, out: &Path) -> Result<()> {
    // Refused before the studies run, not after.
    if out.exists() && !out.is_dir() {
        bail!(
            "--out {}: is a file, not a directory (the report writes report.md, report.json and plots/ into it)",
            out.display()
        );
    }
    vbi::outputs::Outputs::new(&[]).check_folder("--out", out, &["report.md", "report.json"])?;
    std::fs::create_dir_all(out).with_context(|| format!("--out {}: cannot create it", out.display()))?;
    let bar = indicatif::ProgressBar::new(runs(quick)? as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} {msg:28} {wide_bar} {pos}/{len} {elapsed}")
            .expect("template"),
    );
    let bar = Bar(bar);
    let report = report(quick, &bar)?;
    bar.0.finish_and_clear();
    report.write(out)?;
    let (all, failures) = (report.figures().count(), report.failures());
    let known = report.known_differences().len();
    eprintln!(
        "{all} figures: {} hold, {known} known differences from the thesis, {} fail; the report is in {}",
        all - failures.len() - known,
        failures.len(),
        out.join("report.md").display()
    );
    if !failures.is_empty() {
        for f in &failures {
            eprintln!("  does not hold: {} ({} = {:e}, reference {:e})", f.id, f.what, f.value, f.reference);
        }
        bail!("{} of {all} figures do not hold (see {})", failures.len(), out.join("report.md").display());
    }
    Ok(())
}
