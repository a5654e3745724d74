//! `vbi run SCENARIO [--out FILE.csv]`: the co-simulation through the FMUs, of a scenario or of the
//! system in an SSP archive.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result, bail};
use vbi::coupled::{ScenarioFmus, scheme_of};
use vbi_cosim::observer::{EnergyMonitor, Observer, Recorder};
use vbi_cosim::simulate::held_inputs;
use vbi_cosim::ssp::SspSystem;
use vbi_cosim::{RunReport, System, simulate};
use vbi_scenario::{Run, Scenario};

/// Options of the subcommand.
pub struct RunArgs<'a> {
    /// The scenario file, or a .ssp.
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
    /// A TOML file whose `[run]` table sets how to run (for a .ssp; a scenario has its own).
    pub settings: Option<&'a Path>,
    /// `[run]` keys given on the command line, as TOML values; they override the file's.
    pub overrides: toml::Table,
}

/// The same file, by canonical path (a file that does not exist yet is none of the inputs).
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Refuses outputs that would overwrite an input or each other.
fn check_outputs(args: &RunArgs<'_>) -> Result<()> {
    let inputs: Vec<&Path> = [Some(args.scenario), args.settings].into_iter().flatten().collect();
    let outputs: Vec<(&str, &Path)> =
        [("--out", args.out), ("--ssp", args.ssp)].into_iter().filter_map(|(n, p)| p.map(|p| (n, p))).collect();
    for (name, out) in &outputs {
        if let Some(input) = inputs.iter().find(|i| same_file(i, out)) {
            bail!("{name} {} is an input of this run ({}); choose another file", out.display(), input.display());
        }
    }
    if let [(_, a), (_, b)] = outputs[..] {
        if a == b || same_file(a, b) {
            bail!("--out and --ssp name the same file {}", a.display());
        }
    }
    Ok(())
}

/// `run` with the command line's keys laid over it, checked.
fn overridden(run: &Run, overrides: &toml::Table) -> Result<Run> {
    let mut table = toml::Table::try_from(run).context("cannot read the [run] settings")?;
    for (k, v) in overrides {
        table.insert(k.clone(), v.clone());
    }
    let run: Run = table.try_into().context("run settings")?;
    run.validate().map_err(|(key, reason)| anyhow::anyhow!("{key}: {reason}"))?;
    Ok(run)
}

/// The CSV destination: the file, or standard output.
fn csv_sink(out: Option<&Path>) -> Result<Box<dyn Write + Send>> {
    Ok(match out {
        Some(p) => Box::new(std::fs::File::create(p).with_context(|| format!("cannot create {}", p.display()))?),
        None => Box::new(std::io::stdout()),
    })
}

/// Steps the system with a progress bar, then finishes the recorder whatever happened, so that what
/// was recorded is on disk.
fn run_system(
    sim: &mut System,
    run: &Run,
    end: f64,
    recorder: &mut Recorder,
    energy: Option<&mut EnergyMonitor>,
    quiet: bool,
) -> Result<RunReport> {
    let mut scheme = scheme_of(run, sim.names())?;
    if !quiet {
        for note in held_inputs(sim, scheme.as_ref()) {
            eprintln!("note: {note}");
        }
    }
    let bar = if quiet { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(0) };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} {wide_bar} {pos}/{len} steps {elapsed}").expect("template"),
    );
    let started = std::time::Instant::now();
    let mut observers: Vec<&mut dyn Observer> = vec![recorder];
    if let Some(e) = energy {
        observers.push(e);
    }
    let result = simulate(sim, scheme.as_mut(), run.step, end, &mut observers, |done, all| {
        if started.elapsed().as_secs_f64() > 1.0 {
            bar.set_length(all as u64);
            bar.set_position(done as u64);
        }
    });
    bar.finish_and_clear();
    let finished = recorder.finish();
    let report = result.context("the co-simulation stopped; what was recorded until then is written")?;
    finished?;
    Ok(report)
}

/// The summary printed after a run.
fn summary(report: &RunReport, h: f64, recorder: &Recorder, energy: Option<&EnergyMonitor>) -> String {
    let mut s = format!(
        "{}: {} steps of {} s to t = {:.4} s in {:.1} ms\n",
        report.scheme,
        report.steps,
        h,
        report.steps as f64 * h,
        report.elapsed.as_secs_f64() * 1e3
    );
    for (name, peak) in recorder.peaks() {
        if name.ends_with(".u") || name.ends_with(".a") {
            s += &format!("  peak |{name}| {:.6e} at t = {:.4} s\n", peak.value, peak.time);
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
    if let Some(e) = energy {
        let (residual, scale) = e.residual();
        s += &format!(
            "  interface energy: vehicle-side − bridge-side work {residual:.3e} J (largest side {scale:.3e} J)\n"
        );
    }
    s
}

fn print_summary(args: &RunArgs<'_>, text: String) {
    if args.quiet {
        return;
    }
    match args.out {
        Some(p) => println!("{text}wrote {}", p.display()),
        None => eprint!("{text}"),
    }
}

/// `vbi run SYSTEM.ssp`: the system of an SSP archive, any number of components, run as `[run]` of
/// `--settings` and the command line say (by default Gauss–Seidel of degree 1 in the order of the
/// components), every output connector recorded.
fn run_ssp(args: &RunArgs<'_>) -> Result<()> {
    let system = SspSystem::open(args.scenario)?;
    let file_run = match args.settings {
        Some(path) => {
            #[derive(serde::Deserialize)]
            #[serde(deny_unknown_fields)]
            struct Settings {
                #[serde(default)]
                run: Run,
            }
            let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
            toml::from_str::<Settings>(&text).with_context(|| format!("{}", path.display()))?.run
        }
        None => Run::default(),
    };
    let run = overridden(&file_run, &args.overrides)?;
    let end = (args.overrides.get("end").and(run.end))
        .or(file_run.end)
        .or(system.structure.stop_time)
        .context("the .ssp has no DefaultExperiment stopTime: give --end")?;
    let mut sim = system.system(args.log)?;
    let names = if args.variables.is_empty() { system.output_names() } else { args.variables.clone() };
    let columns = ScenarioFmus::columns(&sim, &names)?;
    let mut recorder = Recorder::to_csv(columns, args.every, csv_sink(args.out)?)?;
    let report = run_system(&mut sim, &run, end, &mut recorder, None, args.quiet)?;
    print_summary(args, summary(&report, run.step, &recorder, None));
    Ok(())
}

/// The subcommand.
pub fn run(args: RunArgs<'_>) -> Result<()> {
    check_outputs(&args)?;
    if args.scenario.extension().is_some_and(|e| e == "ssp") {
        return run_ssp(&args);
    }
    if args.settings.is_some() {
        bail!("--settings is for a .ssp; a scenario has its own [run] table");
    }
    let mut scenario = Scenario::load(args.scenario)?;
    scenario.run = overridden(&scenario.run, &args.overrides)
        .with_context(|| format!("{}: the command line's run settings", args.scenario.display()))?;
    let fmus = ScenarioFmus::new(&scenario)?;
    let end = scenario.end_time();
    if let Some(path) = args.ssp {
        fmus.write_ssp(path, end)?;
        if !args.quiet {
            eprintln!("wrote {}", path.display());
        }
    }
    let mut sim = fmus.system(args.log)?;
    let names = if args.variables.is_empty() { fmus.default_column_names() } else { args.variables.clone() };
    let columns = ScenarioFmus::columns(&sim, &names).context("--variables")?;
    let mut energy = fmus.energy_monitor(&sim)?;
    let mut recorder = Recorder::to_csv(columns, args.every, csv_sink(args.out)?)?;
    let report = run_system(&mut sim, &scenario.run, end, &mut recorder, Some(&mut energy), args.quiet)?;
    print_summary(&args, summary(&report, scenario.run.step, &recorder, Some(&energy)));
    Ok(())
}

/// The `[run]` keys that may be given on the command line; each overrides the file's.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct RunOptions {
    /// Macro step, s (overrides [run].step; 1 ms for a .ssp).
    #[arg(long)]
    step: Option<f64>,
    /// End time, s (overrides [run].end; a .ssp's stopTime by default).
    #[arg(long, allow_hyphen_values = true)]
    end: Option<f64>,
    /// Coupling scheme: jacobi | gauss-seidel | implicit (overrides [run].coupling).
    #[arg(long)]
    coupling: Option<String>,
    /// Degree of input extrapolation: 0 | 1 | 2.
    #[arg(long)]
    extrapolation: Option<u8>,
    /// Gauss–Seidel: the FMU that steps first, vehicle | bridge.
    #[arg(long)]
    first: Option<String>,
    /// Gauss–Seidel: the stepping order by component name, e.g. `a,b,c` (systems from SSP).
    #[arg(long, value_delimiter = ',')]
    order: Vec<String>,
    /// Implicit: acceleration, constant | aitken | iqn-ils.
    #[arg(long)]
    acceleration: Option<String>,
    /// Implicit: convergence tolerance.
    #[arg(long)]
    tolerance: Option<f64>,
    /// Implicit: iteration limit per macro step.
    #[arg(long)]
    max_iterations: Option<usize>,
    /// Implicit, IQN-ILS: past steps whose columns are reused.
    #[arg(long)]
    reuse: Option<usize>,
}

impl RunOptions {
    /// The options given, as a TOML table of `[run]` keys.
    pub fn overrides(&self) -> toml::Table {
        let mut t = toml::Table::new();
        let mut put = |k: &str, v: Option<toml::Value>| {
            if let Some(v) = v {
                t.insert(k.into(), v);
            }
        };
        let text = |s: &Option<String>| s.clone().map(toml::Value::String);
        let whole = |n: Option<usize>| n.map(|v| toml::Value::Integer(v as i64));
        put("step", self.step.map(toml::Value::Float));
        put("end", self.end.map(toml::Value::Float));
        put("coupling", text(&self.coupling));
        put("extrapolation", self.extrapolation.map(|v| toml::Value::Integer(v.into())));
        put("first", text(&self.first));
        put("acceleration", text(&self.acceleration));
        put("tolerance", self.tolerance.map(toml::Value::Float));
        put("max_iterations", whole(self.max_iterations));
        put("reuse", whole(self.reuse));
        if !self.order.is_empty() {
            put("order", Some(toml::Value::Array(self.order.iter().cloned().map(toml::Value::String).collect())));
        }
        t
    }
}
