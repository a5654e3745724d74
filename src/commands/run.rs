//! `vbi run SCENARIO [--out FILE.csv]`: the co-simulation through the FMUs.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result, bail};
use vbi::master::observer::Recorder;
use vbi::master::run::{ScenarioFmus, scheme_of, simulate};
use vbi_scenario::Scenario;

/// Options of the subcommand.
pub struct RunArgs<'a> {
    /// The scenario file.
    pub scenario: &'a Path,
    /// CSV destination (standard output if none).
    pub out: Option<&'a Path>,
    /// Record every k-th step.
    pub every: usize,
    /// Variables to record (`vehicle.body[1].a`, …); the default set if empty.
    pub variables: Vec<String>,
    /// No progress bar and no summary.
    pub quiet: bool,
    /// Print the FMUs' log messages.
    pub log: bool,
    /// Also write the system as SSP here.
    pub ssp: Option<&'a Path>,
    /// Macro step override, s.
    pub step: Option<f64>,
    /// End time override, s.
    pub end: Option<f64>,
}

/// The CSV destination: the file, or standard output.
fn csv_sink(out: Option<&Path>) -> Result<Box<dyn Write>> {
    Ok(match out {
        Some(p) => Box::new(std::io::BufWriter::new(
            std::fs::File::create(p).with_context(|| format!("cannot create {}", p.display()))?,
        )),
        None => Box::new(std::io::BufWriter::new(std::io::stdout())),
    })
}

/// `vbi run SYSTEM.ssp`: the system of an SSP archive, Gauss–Seidel of degree 1 (the first component
/// first), every output connector recorded.
fn run_ssp(args: &RunArgs<'_>) -> Result<()> {
    use vbi::master::coupling::GaussSeidel;
    use vbi::master::run::SspSystem;
    let system = SspSystem::open(args.scenario)?;
    let h = args.step.unwrap_or(1e-3);
    let end =
        args.end.or(system.structure.stop_time).context("the .ssp has no DefaultExperiment stopTime: give --end")?;
    let sink = csv_sink(args.out)?;
    let mut recorder = Recorder::new(system.output_columns()?, args.every, system.fmus.len(), Some(sink))?;
    let mut sim = system.system()?;
    let result = simulate(&mut sim, &mut GaussSeidel { degree: 1, first: 0 }, h, end, &mut [&mut recorder], |_| {});
    recorder.flush()?;
    let report = result.context("the co-simulation stopped; what was recorded so far is written")?;
    if !args.quiet {
        eprintln!("{}: {} steps of {h} s in {:.1} ms", report.scheme, report.steps, report.elapsed.as_secs_f64() * 1e3);
    }
    Ok(())
}

/// The subcommand.
pub fn run(args: RunArgs<'_>) -> Result<()> {
    if args.scenario.extension().is_some_and(|e| e == "ssp") {
        return run_ssp(&args);
    }
    let text =
        std::fs::read_to_string(args.scenario).with_context(|| format!("cannot read {}", args.scenario.display()))?;
    let mut scenario = Scenario::parse(&text, &args.scenario.display().to_string())?;
    if let Some(h) = args.step {
        scenario.run.step = h;
    }
    if let Some(end) = args.end {
        scenario.run.end = Some(end);
    }
    let fmus = ScenarioFmus::new(&scenario, &text)?;
    if let Some(path) = args.ssp {
        fmus.write_ssp(path, scenario.end_time())?;
        if !args.quiet {
            eprintln!("wrote {}", path.display());
        }
    }
    let columns = if args.variables.is_empty() {
        fmus.default_columns()?
    } else {
        let mut names = Vec::new();
        for v in &args.variables {
            match v.split_once('.') {
                Some(("vehicle", rest)) => names.push((0, rest.to_string())),
                Some(("bridge", rest)) => names.push((1, rest.to_string())),
                _ => bail!("--variables: `{v}` is not `vehicle.<variable>` or `bridge.<variable>`"),
            }
        }
        fmus.columns(&names)?
    };
    let sink = csv_sink(args.out)?;
    let mut recorder = Recorder::new(columns, args.every, 2, Some(sink))?;
    let mut sim = fmus.system(args.log)?;
    let mut scheme = scheme_of(&scenario);
    let (h, end) = (scenario.run.step, scenario.end_time());
    let bar = if args.quiet { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(1000) };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} {wide_bar} {percent}% {elapsed}").expect("template"),
    );
    let started = std::time::Instant::now();
    let result = simulate(&mut sim, scheme.as_mut(), h, end, &mut [&mut recorder], |f| {
        if started.elapsed().as_secs_f64() > 1.0 {
            bar.set_position((f * 1000.0) as u64);
        }
    });
    bar.finish_and_clear();
    recorder.flush()?;
    let report = result.with_context(|| "the co-simulation stopped; what was recorded so far is written")?;
    if !args.quiet {
        let mut s = String::new();
        s += &format!(
            "{}: {} steps of {} s to t = {:.4} s in {:.1} ms\n",
            report.scheme,
            report.steps,
            h,
            report.steps as f64 * h,
            report.elapsed.as_secs_f64() * 1e3
        );
        for name in recorder.header().iter().skip(1) {
            if name.ends_with(".u") || name.ends_with(".a") {
                let c = recorder.column(name).unwrap_or_default();
                let (k, v) = c
                    .iter()
                    .enumerate()
                    .fold((0, 0.0f64), |(i, m), (j, v)| if v.abs() > m { (j, v.abs()) } else { (i, m) });
                let t = recorder.rows.get(k).map_or(0.0, |r| r[0]);
                s += &format!("  peak |{name}| {v:.6e} at t = {t:.4} s\n");
            }
        }
        if report.mean_iterations() > 1.0 {
            s += &format!(
                "  iterations per step: mean {:.2}, max {}; largest final residual {:.2e}\n",
                report.mean_iterations(),
                report.max_iterations,
                report.max_residual
            );
        }
        let (residual, scale) = report.energy_residual();
        s += &format!(
            "  interface energy: vehicle-side − bridge-side work {residual:.3e} J (largest side {scale:.3e} J)\n"
        );
        match args.out {
            Some(p) => println!("{s}wrote {}", p.display()),
            None => eprint!("{s}"),
        }
    }
    Ok(())
}
