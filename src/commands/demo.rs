//! `vbi demo`: the built-in default scenario, with nothing to prepare.

use std::path::Path;

use anyhow::{Context, Result};
use vbi::package::{fmu_libraries, package};
use vbi::summary::reference_summary;
use vbi_scenario::Scenario;

use super::reference::{solve_scenario, write_results};

/// The default scenario, built into the binary.
pub const DEMO_SCENARIO: &str = include_str!("../../scenarios/demo.toml");

/// The subcommand.
pub fn run(out_dir: &Path) -> Result<()> {
    let scenario = Scenario::parse(DEMO_SCENARIO, "built-in demo scenario")?;
    if let Some(d) = &scenario.description {
        println!("{}", d.trim());
    }
    std::fs::create_dir_all(out_dir).with_context(|| format!("cannot create {}", out_dir.display()))?;
    std::fs::write(out_dir.join("scenario.toml"), DEMO_SCENARIO)
        .with_context(|| format!("cannot write {}", out_dir.join("scenario.toml").display()))?;
    let started = std::time::Instant::now();
    let solution = solve_scenario(&scenario, "demo")?;
    let elapsed = started.elapsed();
    let csv = out_dir.join("reference.csv");
    write_results(&solution, Some(&csv))?;
    println!("\nreference solution (modal superposition, DOP853):");
    print!("{}", reference_summary(&solution));
    println!("solved in {:.2} ms", elapsed.as_secs_f64() * 1e3);
    println!("wrote {} and {}", csv.display(), out_dir.join("scenario.toml").display());
    for (identifier, library) in fmu_libraries()? {
        let path = package(&identifier, &library, DEMO_SCENARIO, out_dir)?;
        println!("wrote {} (FMI 2.0 Co-Simulation; try it in fmpy)", path.display());
    }
    Ok(())
}
