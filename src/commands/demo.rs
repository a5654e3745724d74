//! `vbi demo`: the built-in default scenario, with nothing to prepare: the reference solution, the two
//! FMUs, and their co-simulation compared with the reference; then the main job, the thesis's VIRM-6
//! at 125 km/h over the beam, with the comfort verdict per coach and the HTML report.

use std::path::Path;

use anyhow::{Context, Result};
use vbi::coupled::{ScenarioFmus, fmu_config, scheme_of};
use vbi::package::{fmu_libraries, package};
use vbi::summary::reference_summary;
use vbi_cosim::observer::Recorder;
use vbi_cosim::simulate;
use vbi_reference::peak;
use vbi_scenario::Scenario;

use super::reference::write_results;
use vbi::reference_table::solve_scenario;

/// `println!` unless -q.
macro_rules! say {
    ($quiet:expr, $($line:tt)*) => {
        if !$quiet {
            println!($($line)*);
        }
    };
}

/// `print!` unless -q.
macro_rules! say_inline {
    ($quiet:expr, $($text:tt)*) => {
        if !$quiet {
            print!($($text)*);
        }
    };
}

/// The default scenario, built into the binary.
pub const DEMO_SCENARIO: &str = include_str!("../../scenarios/demo.toml");

/// The main job's scenario: the VIRM-6 coach model at 125 km/h over the 2D Kuilenburgse spoorbrug
/// (App. M, modes up to 30 Hz).
pub const VIRM6_SCENARIO: &str = include_str!("../../scenarios/virm6-coach-arch2d.toml");

/// The subcommand.
pub fn run(out_dir: &Path, quiet: bool) -> Result<()> {
    vbi::outputs::Outputs::new(&[]).check_folder(
        "--out",
        out_dir,
        &["scenario.toml", "reference.csv", "cosim.csv", "virm6.csv", "Vehicle.fmu", "Bridge.fmu"],
    )?;
    let scenario = Scenario::parse(DEMO_SCENARIO, "built-in demo scenario")?;
    if let Some(d) = &scenario.description {
        say!(quiet, "{}", d.trim());
    }
    std::fs::create_dir_all(out_dir).with_context(|| format!("cannot create {}", out_dir.display()))?;
    std::fs::write(out_dir.join("scenario.toml"), DEMO_SCENARIO)
        .with_context(|| format!("cannot write {}", out_dir.join("scenario.toml").display()))?;
    let started = std::time::Instant::now();
    let solution = solve_scenario(&scenario, "demo")?;
    let elapsed = started.elapsed();
    let csv = out_dir.join("reference.csv");
    write_results(&solution, Some(&csv))?;
    say!(quiet, "\nreference solution (modal superposition, DOP853):");
    say_inline!(quiet, "{}", reference_summary(&solution));
    say!(quiet, "solved in {:.2} ms", elapsed.as_secs_f64() * 1e3);
    say!(quiet, "wrote {} and {}", csv.display(), out_dir.join("scenario.toml").display());
    let config = fmu_config(&scenario)?;
    for (identifier, library) in fmu_libraries()? {
        let path = package(&identifier, &library, &config, out_dir)?;
        say!(quiet, "wrote {} (FMI 2.0 Co-Simulation; try it in fmpy)", path.display());
    }

    // The main job: the co-simulation of the two FMUs, against the reference.
    let fmus = ScenarioFmus::new(&scenario)?;
    let cosim_csv = out_dir.join("cosim.csv");
    let mut sim = fmus.system(false)?;
    let mut energy = fmus.energy_monitor(&sim)?;
    let columns = ScenarioFmus::columns(&sim, &fmus.default_column_names())?;
    let mut memory = Recorder::in_memory(columns.clone(), 1);
    let sink =
        Box::new(std::fs::File::create(&cosim_csv).with_context(|| format!("cannot create {}", cosim_csv.display()))?);
    let mut recorder = Recorder::to_csv(columns, 1, sink)?;
    let mut scheme = scheme_of(&scenario.run, sim.names())?;
    let report = simulate(
        &mut sim,
        scheme.as_mut(),
        scenario.run.step,
        scenario.end_time(),
        &mut [&mut recorder, &mut memory, &mut energy],
        |_, _| {},
    );
    let finished = recorder.finish();
    let report = report?;
    finished?;
    let recorder = memory;
    let cosim = recorder.column("bridge.midspan.u").unwrap_or_default();
    let accel = recorder.column("vehicle.body[1].a").unwrap_or_default();
    let worst = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    say!(
        quiet,
        "
co-simulation through the FMUs ({}, {} steps of {} s) in {:.1} ms:",
        report.scheme,
        report.steps,
        scenario.run.step,
        report.elapsed.as_secs_f64() * 1e3
    );
    say!(quiet, "  peak midspan deflection {:.6e} m (reference {:.6e} m)", peak(&cosim), peak(&solution.midspan_u));
    say!(
        quiet,
        "  largest difference from the reference: {:.3e} m midspan, {:.3e} m/s² vehicle acceleration",
        worst(&cosim, &solution.midspan_u),
        worst(&accel, &solution.bodies[0].a)
    );
    let (residual, scale) = energy.residual();
    say!(quiet, "  interface energy residual {residual:.3e} J (of {scale:.3e} J)");
    say!(quiet, "wrote {}", cosim_csv.display());
    comfort_of_the_virm6(out_dir, quiet)
}

/// The VIRM-6 run, its comfort per coach (the worse of its two body points over the bogies), and
/// the report.
fn comfort_of_the_virm6(out_dir: &Path, quiet: bool) -> Result<()> {
    let scenario = Scenario::parse(VIRM6_SCENARIO, "built-in VIRM-6 scenario")?;
    let fmus = ScenarioFmus::new(&scenario)?;
    let mut sim = fmus.system(false)?;
    let columns = ScenarioFmus::columns(&sim, &fmus.default_column_names())?;
    let csv = out_dir.join("virm6.csv");
    let sink = Box::new(std::fs::File::create(&csv).with_context(|| format!("cannot create {}", csv.display()))?);
    let mut recorder = Recorder::to_csv(columns, 1, sink)?;
    let mut scheme = scheme_of(&scenario.run, sim.names())?;
    let h = scenario.run.step;
    let report = simulate(&mut sim, scheme.as_mut(), h, scenario.end_time(), &mut [&mut recorder], |_, _| {});
    let finished = recorder.finish();
    let report = report?;
    finished?;
    say!(
        quiet,
        "\nthe VIRM-6 (6 coaches, full coach model) at 125 km/h over the 2D Kuilenburgse spoorbrug: {}, {} steps in {:.1} ms",
        report.scheme,
        report.steps,
        report.elapsed.as_secs_f64() * 1e3
    );
    let records = vbi::accelerations::read(&csv, &[])?;
    let assessed = records.into_iter().map(|r| r.assess().map(|a| (r, a))).collect::<Result<Vec<_>>>()?;
    say!(quiet, "  coach  peak body acc.  Wb RMS     EN 1990 A2 (Table A2.9)  ISO 2631-1 (C.2.3)");
    for (k, pair) in assessed.chunks(2).enumerate() {
        let worst = |f: fn(&vbi_comfort::Assessment) -> f64| pair.iter().map(|(_, a)| f(a)).fold(0.0, f64::max);
        let (peak, wb) = (worst(|a| a.peak), worst(|a| a.wb_rms));
        say!(
            quiet,
            "  {:>5}  {peak:>9.3} m/s²  {wb:.3} m/s²  {:<23}  {}",
            k + 1,
            vbi_comfort::scales::eurocode_level(peak),
            vbi_comfort::scales::iso2631_perception(wb)
        );
    }
    let bridge = [("virm6".to_string(), vbi::bridge_response::bridge_peaks(&csv)?)];
    let page = vbi::comfort_report::write(
        &out_dir.join("comfort"),
        std::slice::from_ref(&csv),
        &assessed,
        &bridge,
        Some(&scenario),
    )?;
    say!(quiet, "wrote {} and {} (open it in a browser)", csv.display(), page.display());
    Ok(())
}
