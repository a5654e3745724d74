//! `vbi verify`: the verification report.

use std::path::Path;

use anyhow::{Context, Result};

use vbi_reference::fryba::speed_parameter;
use vbi_scenario::Scenario;
use vbi_verification::amplification::dynamic_amplification;
use vbi_verification::matlab_comparison::{compare_run, thesis_runs};
use vbi_verification::mode_convergence::mode_convergence;
use vbi_verification::scenario_reference::reference_problem;

/// The co-simulation's convergence to the reference: every scheme, degree and macro step, with the
/// iterations and the interface energy residual.
pub fn cosim_report(path: &Path) -> Result<()> {
    use vbi_verification::cosim_convergence::{Study, observed_order};
    let scenario = Scenario::load(path)?;
    let mut study = Study::new(&scenario, 8e-3, vbi::coupled::system_factory(&scenario)?)?;
    if let Some(v) = scenario.train.vehicle.first() {
        study.until = (v.offset + scenario.bridge.span().unwrap_or(0.0)) / scenario.train.speed_ms();
    }
    let steps = [8e-3, 4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4];
    println!(
        "== Co-simulation vs reference: {} (errors every 8 ms while the first mass is on the span) ==",
        path.display()
    );
    println!("{:<38} {:>8} {:>11} {:>11} {:>6} {:>11}", "scheme", "H ms", "|du| m", "|da| m/s2", "iter", "dE J");
    for degree in 0..=2usize {
        let makers = vbi_verification::sections::convergence::every_scheme(degree);
        for (name, _, make) in &makers {
            let mut rows = Vec::new();
            for &h in &steps {
                let row = study.errors(make().as_mut(), h)?;
                let residual = row.energy_residual;
                println!(
                    "{:<38} {:>8.2} {:>11.3e} {:>11.3e} {:>6.2} {:>11.3e}",
                    format!("{name}, degree {degree}"),
                    h * 1e3,
                    row.midspan_error,
                    row.acceleration_error,
                    row.report.mean_iterations(),
                    residual
                );
                rows.push(row);
            }
            println!(
                "{:<38} observed order {:.2} (midspan), {:.2} (acceleration)\n",
                "",
                observed_order(&rows, |r| r.midspan_error),
                observed_order(&rows, |r| r.acceleration_error)
            );
        }
    }
    Ok(())
}

/// The subcommand: the parts asked for.
pub fn run(matlab: bool, modes: bool, amplification: bool, scenario: &Path) -> Result<()> {
    if matlab {
        matlab_report()?;
    }
    if modes {
        modes_report(scenario)?;
    }
    if amplification {
        amplification_report(scenario)?;
    }
    Ok(())
}

fn pct(x: f64) -> String {
    format!("{:+.3} %", 100.0 * x)
}

fn matlab_report() -> Result<()> {
    println!("== Reference vs the thesis's Matlab results (1 mode, the scripts' parameters) ==");
    println!("peak: (ours - published)/published; rms: RMS of the difference / published peak");
    println!("replica: the scripts' equations as written (with their slips), integrated at rtol 1e-12\n");
    println!(
        "{:<22} {:>11} {:>9} | {:>9} {:>9} {:>9} | {:>9} {:>9}",
        "run", "mid peak", "mid rms", "veh rms", "on span", "replica", "rep mid", ""
    );
    for (run, crossing) in thesis_runs() {
        let c = compare_run(&run, &crossing).with_context(|| format!("comparing {run}"))?;
        let worst =
            |d: &[vbi_verification::matlab_comparison::Difference]| d.iter().map(|x| x.rms_error).fold(0.0, f64::max);
        println!(
            "{:<22} {:>11} {:>9} | {:>9} {:>9} {:>9} | {:>9}",
            run,
            pct(c.midspan.peak_error),
            pct(c.midspan.rms_error),
            pct(worst(&c.vehicles)),
            pct(worst(&c.vehicles_on_span)),
            pct(worst(&c.replica_vehicles)),
            pct(c.replica_midspan.rms_error),
        );
    }
    println!(
        "\nveh rms: worst vehicle over the run; on span: while each mass is on the span; replica: script \
         replica vs published.\nWhere the replica is much closer than the reference, the difference is the \
         scripts' slips, not the tolerance of ode45.\n"
    );
    Ok(())
}

fn modes_report(path: &Path) -> Result<()> {
    let scenario = Scenario::load(path)?;
    let (crossing, mut options) = reference_problem(&scenario)?;
    options.step = options.step.min(1e-4);
    let counts = [1, 2, 5, 10, 20, 50];
    let rows = mode_convergence(&crossing, &options, &counts)?;
    let last = *rows.last().expect("rows");
    println!("== Convergence in modes: {} (samples every {} s) ==", path.display(), options.step);
    println!(
        "{:>5} {:>15} {:>10} {:>15} {:>10} {:>8}",
        "modes", "peak |w(L/2)| m", "vs 50", "peak |a_v| m/s²", "vs 50", "steps"
    );
    for r in &rows {
        println!(
            "{:>5} {:>15.6e} {:>10} {:>15.6e} {:>10} {:>8}",
            r.modes,
            r.peak_midspan_u,
            pct(r.peak_midspan_u / last.peak_midspan_u - 1.0),
            r.peak_body_a,
            pct(r.peak_body_a / last.peak_body_a - 1.0),
            r.steps
        );
    }
    println!();
    Ok(())
}

fn amplification_report(path: &Path) -> Result<()> {
    let scenario = Scenario::load(path)?;
    let (crossing, _) = reference_problem(&scenario)?;
    let beam = crossing.beam;
    let alphas: Vec<f64> = (1..=30).map(|k| 0.05 * k as f64).collect();
    println!(
        "== Dynamic amplification of a moving constant force (Fryba's series, {} modes, L = {} m, f1 = {:.3} Hz) ==",
        beam.modes,
        beam.length,
        beam.natural_frequency(1)
    );
    println!("scenario speed {:.2} m/s is alpha = {:.4}", crossing.speed, speed_parameter(&beam, crossing.speed));
    println!("{:>6} {:>9} {:>12} {:>12}", "alpha", "v m/s", "on span", "with free");
    for r in dynamic_amplification(&beam, &alphas, 4000) {
        println!("{:>6.2} {:>9.2} {:>12.4} {:>12.4}", r.alpha, r.speed, r.while_on_span, r.overall);
    }
    println!();
    Ok(())
}
