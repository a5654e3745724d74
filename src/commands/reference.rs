//! `vbi reference SCENARIO [--out FILE.csv]`.

use std::path::Path;

use anyhow::{Context, Result};
use vbi::reference_table::reference_table;
use vbi::reference_table::solve_scenario;
use vbi::summary::{reference_summary, reference_summary_json};
use vbi_reference::Solution;
use vbi_scenario::Scenario;

/// Writes the solution's table as CSV to `out`, or to standard output.
pub fn write_results(solution: &Solution, out: Option<&Path>) -> Result<()> {
    let table = reference_table(solution);
    match out {
        Some(path) => {
            let mut bytes = Vec::new();
            table.write_csv(&mut bytes).context("cannot write the CSV")?;
            vbi::outputs::write_whole(path, &bytes)
        }
        None => table.write_csv(std::io::stdout().lock()).context("cannot write the CSV to standard output"),
    }
}

/// The subcommand.
pub fn run(path: &Path, out: Option<&Path>, quiet: bool, json: bool) -> Result<()> {
    if let Some(out) = out {
        let read = Scenario::files_read_by(path);
        vbi::outputs::Outputs::new(&read.iter().map(|p| p.as_path()).collect::<Vec<_>>()).check("--out", out)?;
    }
    let scenario = Scenario::load(path)?;
    let started = std::time::Instant::now();
    let solution = solve_scenario(&scenario, &path.display().to_string())?;
    let elapsed = started.elapsed();
    write_results(&solution, out)?;
    if json {
        let mut summary = reference_summary_json(&solution);
        summary["elapsed_s"] = elapsed.as_secs_f64().into();
        println!("{summary:#}");
    } else if !quiet {
        let summary = reference_summary(&solution);
        let timing = format!("solved in {:.2} ms", elapsed.as_secs_f64() * 1e3);
        // The CSV may be on standard output: keep the summary out of it.
        match out {
            Some(p) => print!("{summary}{timing}\nwrote {}\n", p.display()),
            None => eprintln!("{summary}{timing}"),
        }
    }
    Ok(())
}
