//! `vbi run SCENARIO [--out FILE.csv]`: the co-simulation through the FMUs, of a scenario or of the
//! system in an SSP archive.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result, bail};
use vbi::coupled::{ScenarioFmus, scheme_of};
use vbi::scenario_run::{
    Prepared, Stepping, lead_of, lead_steps, overridden, prepare, ready, ready_line, step, whole_rows, with_overrides,
};
use vbi_cosim::observer::{EnergyMonitor, RangeGuard, Recorder};
use vbi_cosim::ssp::SspSystem;
use vbi_cosim::{RunReport, System};
use vbi_scenario::{Run, Scenario};

/// What `vbi run` writes: the CSV (standard output if none) of every `every`-th step, the summary
/// as JSON, the system as SSP.
pub struct Output<'a> {
    /// `--out`.
    pub out: Option<&'a Path>,
    /// `--every`.
    pub every: usize,
    /// `--json`.
    pub json: bool,
    /// `--ssp`.
    pub ssp: Option<&'a Path>,
}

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
    /// The summary as JSON, on standard output.
    pub json: bool,
    /// Stop before the first step (`vbi check`): everything checked, the FMUs initialized.
    pub check_only: bool,
    /// Also write the system as SSP here.
    pub ssp: Option<&'a Path>,
    /// A TOML file whose `[run]` table sets how to run (for a .ssp; a scenario has its own).
    pub settings: Option<&'a Path>,
    /// `[run]` keys given on the command line, as TOML values; they override the file's.
    pub overrides: toml::Table,
    /// For a .ssp: load components whose FMU lies outside the archive.
    pub allow_outside_fmus: bool,
}

/// A path made absolute with its folder resolved (the file itself need not exist yet).
/// Refuses outputs that would overwrite an input or each other.
fn check_outputs(args: &RunArgs<'_>) -> Result<()> {
    let read = Scenario::files_read_by(args.scenario);
    let inputs: Vec<&Path> = read.iter().map(|p| p.as_path()).chain(args.settings).collect();
    let outputs: Vec<(&str, &Path)> =
        [("--out", args.out), ("--ssp", args.ssp)].into_iter().filter_map(|(n, p)| p.map(|p| (n, p))).collect();
    let policy = vbi::outputs::Outputs::new(&inputs);
    for (name, out) in &outputs {
        policy.check(name, out)?;
    }
    if let [(_, a), (_, b)] = outputs[..] {
        if a == b || vbi::outputs::same_file(a, b) {
            bail!("--out and --ssp name the same file {}", a.display());
        }
    }
    if args.scenario.extension().is_some_and(|e| e.eq_ignore_ascii_case("ssp")) && args.ssp.is_some() {
        bail!("--ssp writes the system of a scenario; {} is a system already", args.scenario.display());
    }
    Ok(())
}

/// The CSV destination: the file, or standard output.
fn csv_sink(out: Option<&Path>) -> Result<Box<dyn Write + Send>> {
    Ok(match out {
        Some(p) => Box::new(std::fs::File::create(p).with_context(|| format!("cannot create {}", p.display()))?),
        None => Box::new(std::io::stdout()),
    })
}

/// A run that stopped before its first row (the system's initialization or the scheme's
/// preparation refused it) leaves no CSV of its own behind: the file made for it is removed.
fn without_empty_output<T>(out: Option<&Path>, made: bool, recorder: &Recorder, result: Result<T>) -> Result<T> {
    if let (Err(_), Some(path), true) = (&result, out, made)
        && recorder.is_empty()
    {
        let _ = std::fs::remove_file(path);
    }
    result
}

/// Steps the system with a progress bar and the guards ([`step`]); SIGINT and SIGTERM stop it at the
/// next communication point, with the rows so far written.
#[allow(clippy::too_many_arguments)]
fn run_system(
    sim: &mut System,
    run: &Run,
    scheme: Box<dyn vbi_cosim::scheme::CouplingScheme>,
    span: (usize, f64),
    recorder: &mut Recorder,
    energy: Option<&mut EnergyMonitor>,
    range: Option<&mut RangeGuard>,
    quiet: bool,
) -> Result<RunReport> {
    let bar = if quiet { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(0) };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} {wide_bar} {pos}/{len} steps {elapsed}").expect("template"),
    );
    let started = std::time::Instant::now();
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, stop.clone()).context("cannot watch for SIGINT and SIGTERM")?;
    }
    let mut progress = |done: usize, all: usize| {
        if started.elapsed().as_secs_f64() > 1.0 {
            bar.set_length(all as u64);
            bar.set_position(done as u64);
        }
    };
    let stepping = Stepping { quiet, stop, progress: &mut progress };
    let report = step(sim, run, scheme, span, recorder, energy, range, stepping);
    bar.finish_and_clear();
    report
}

/// The summary printed after a run.
fn summary(report: &RunReport, h: f64, recorder: &Recorder, energy: Option<&EnergyMonitor>) -> String {
    let mut s = format!(
        "{}: {} steps of {} s to t = {:.4} s in {:.1} ms\n",
        report.scheme,
        report.steps,
        h,
        report.end,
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

/// The summary as JSON: the scheme, the steps, each recorded displacement's and acceleration's
/// peak with its time, the implicit scheme's iterations and the interface energy.
fn summary_json(report: &RunReport, h: f64, recorder: &Recorder, energy: Option<&EnergyMonitor>) -> serde_json::Value {
    let peaks: serde_json::Map<String, serde_json::Value> = recorder
        .peaks()
        .filter(|(name, _)| name.ends_with(".u") || name.ends_with(".a"))
        .map(|(name, p)| (name.to_string(), serde_json::json!({ "value": p.value, "time": p.time })))
        .collect();
    let mut json = serde_json::json!({
        "scheme": report.scheme,
        "steps": report.steps,
        "step": h,
        "end": report.end,
        "elapsed_s": report.elapsed.as_secs_f64(),
        "peaks": peaks,
        "iterations": {
            "mean": report.mean_iterations(),
            "max": report.max_iterations,
            "largest_final_residual": report.max_residual,
        },
    });
    if let Some(e) = energy {
        let (residual, scale) = e.residual();
        json["interface_energy"] = serde_json::json!({ "residual_j": residual, "largest_side_j": scale });
    }
    json
}

fn print_summary(args: &RunArgs<'_>, text: String, json: serde_json::Value) {
    if args.json {
        println!("{json:#}");
        return;
    }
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
    let system = SspSystem::open_with(args.scenario, args.allow_outside_fmus)?;
    if !args.quiet {
        for c in system.structure.components.iter().filter(|c| c.is_outside()) {
            eprintln!("note: component `{}` is loaded from outside the archive: {}", c.name, c.source);
        }
    }
    // The step of the archive's DefaultExperiment, then --settings, then the command line.
    let mut defaults = Run::default();
    if let Some(step) = system.structure.step {
        defaults.step = step;
    }
    // The settings file's [run] keys, then the command line's, checked once together.
    let settings = match args.settings {
        Some(path) => {
            #[derive(serde::Deserialize)]
            #[serde(deny_unknown_fields)]
            struct Settings {
                #[serde(default)]
                run: toml::Table,
            }
            let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
            toml::from_str::<Settings>(&text).with_context(|| format!("{}", path.display()))?.run
        }
        None => toml::Table::new(),
    };
    let mut merged = settings.clone();
    merged.extend(args.overrides.clone());
    let run = overridden(&defaults, &merged).with_context(|| match args.settings {
        Some(path) => format!("{} with the command line's run settings", path.display()),
        None => "the command line's run settings".to_string(),
    })?;
    let file_end = settings.get("end").and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)));
    let (end, source) = match (args.overrides.get("end").and(run.end), file_end, system.structure.stop_time) {
        (Some(end), _, _) => (end, "--end".to_string()),
        (None, Some(end), _) => {
            (end, format!("run.end of {}", args.settings.map_or(String::new(), |p| p.display().to_string())))
        }
        (None, None, Some(end)) => (end, "the DefaultExperiment's stopTime".to_string()),
        (None, None, None) => {
            bail!("{}: the .ssp has no DefaultExperiment stopTime: give --end", args.scenario.display())
        }
    };
    let steps = end / run.step;
    if end.is_finite() && end > 0.0 && run.step > end {
        bail!(
            "{}: run.step: a step of {} s is longer than the run, which ends at t = {} s ({source}): give a smaller step",
            args.scenario.display(),
            vbi_scenario::number(run.step),
            vbi_scenario::number(end)
        );
    }
    if !(end.is_finite() && end > 0.0) || steps > vbi_scenario::MAX_STEPS {
        bail!(
            "{}: {source} is {} s: a run needs an end time > 0 that {} s steps reach in at most {:e} steps",
            args.scenario.display(),
            vbi_scenario::number(end),
            vbi_scenario::number(run.step),
            vbi_scenario::MAX_STEPS
        );
    }
    let mut sim = system.system(args.log).with_context(|| format!("{}", args.scenario.display()))?;
    let names = if args.variables.is_empty() { system.output_names() } else { args.variables.clone() };
    let columns = ScenarioFmus::columns(&sim, &names)?;
    let mut scheme = scheme_of(&run, sim.names())?;
    // A startTime before 0 (a scenario's run-in) is a whole number of steps before t = 0.
    let lead = lead_of(system.structure.start_time, run.step)
        .with_context(|| format!("{}: the DefaultExperiment's startTime", args.scenario.display()))?;
    if args.check_only {
        let (steps, _) = vbi_cosim::simulate::begin(&mut sim, scheme.as_mut(), run.step, lead, end)?;
        if !args.quiet {
            let what = format!("{} components, {}", sim.len(), scheme.name());
            println!("{}", ready_line(&args.scenario.display().to_string(), &what, steps, run.step, end));
        }
        return Ok(());
    }
    let made = args.out.is_some_and(|p| !p.exists());
    let mut recorder = Recorder::to_csv(columns, args.every, csv_sink(args.out)?)?;
    let lead = whole_rows(lead, args.every);
    let report = run_system(&mut sim, &run, scheme, (lead, end), &mut recorder, None, None, args.quiet);
    let report = without_empty_output(args.out, made, &recorder, report)?;
    print_summary(args, summary(&report, run.step, &recorder, None), summary_json(&report, run.step, &recorder, None));
    Ok(())
}

/// The subcommand (and `vbi check`, which stops before the first step).
pub fn run(args: RunArgs<'_>) -> Result<()> {
    check_outputs(&args)?;
    if args.scenario.extension().is_some_and(|e| e.eq_ignore_ascii_case("ssp")) {
        return run_ssp(&args);
    }
    if args.settings.is_some() {
        bail!("--settings is for a .ssp; a scenario has its own [run] table");
    }
    if args.allow_outside_fmus {
        bail!("--allow-outside-fmus is for a .ssp; a scenario's FMUs are made for it");
    }
    let scenario = with_overrides(args.scenario, &args.overrides)?;
    let end = scenario.end_time();
    let prepared = prepare(&scenario, &args.variables, args.log)?;
    if let Some(path) = args.ssp.filter(|_| !args.check_only) {
        prepared.fmus.write_ssp(path, end)?;
        if !args.quiet {
            eprintln!("wrote {}", path.display());
        }
    }
    let mut prepared = prepared;
    if args.check_only {
        let line = ready(&mut prepared, &args.scenario.display().to_string(), &scenario)?;
        if !args.quiet {
            println!("{line}");
        }
        return Ok(());
    }
    let Prepared { mut sim, columns, mut energy, mut range, scheme, .. } = prepared;
    let made = args.out.is_some_and(|p| !p.exists());
    let mut recorder = Recorder::to_csv(columns, args.every, csv_sink(args.out)?)?;
    let report = run_system(
        &mut sim,
        &scenario.run,
        scheme,
        (lead_steps(&scenario, args.every), end),
        &mut recorder,
        Some(&mut energy),
        Some(&mut range),
        args.quiet,
    );
    let report = without_empty_output(args.out, made, &recorder, report)?;
    let (h, energy) = (scenario.run.step, Some(&energy));
    print_summary(&args, summary(&report, h, &recorder, energy), summary_json(&report, h, &recorder, energy));
    Ok(())
}

/// The `[run]` keys that may be given on the command line; each overrides the file's. Field names
/// are the keys.
#[derive(clap::Args, serde::Serialize, Clone, Debug, Default)]
pub struct RunOptions {
    /// Macro step, s (overrides [run].step; for a .ssp, its DefaultExperiment's step, else 1 ms).
    #[arg(long, allow_hyphen_values = true)]
    #[serde(skip_serializing_if = "Option::is_none")]
    step: Option<f64>,
    /// End time, s (overrides [run].end; a .ssp's stopTime by default).
    #[arg(long, allow_hyphen_values = true)]
    #[serde(skip_serializing_if = "Option::is_none")]
    end: Option<f64>,
    /// Coupling scheme (overrides [run].coupling).
    #[arg(long, value_enum)]
    #[serde(skip_serializing_if = "Option::is_none")]
    coupling: Option<vbi_scenario::Coupling>,
    /// Degree of input extrapolation.
    #[arg(long, value_parser = clap::builder::TypedValueParser::map(clap::builder::PossibleValuesParser::new(["0", "1", "2"]), |d| d.parse::<u8>().unwrap_or(1)))]
    #[serde(skip_serializing_if = "Option::is_none")]
    extrapolation: Option<u8>,
    /// Gauss–Seidel: the FMU that steps first.
    #[arg(long, value_enum)]
    #[serde(skip_serializing_if = "Option::is_none")]
    first: Option<vbi_scenario::FirstFmu>,
    /// Gauss–Seidel: the stepping order by component name, e.g. `a,b,c` (systems from SSP).
    #[arg(long, value_delimiter = ',')]
    #[serde(skip_serializing_if = "Vec::is_empty")]
    order: Vec<String>,
    /// Implicit: how the fixed-point iteration is accelerated.
    #[arg(long, value_enum)]
    #[serde(skip_serializing_if = "Option::is_none")]
    acceleration: Option<vbi_scenario::Acceleration>,
    /// Implicit: convergence tolerance.
    #[arg(long, allow_hyphen_values = true)]
    #[serde(skip_serializing_if = "Option::is_none")]
    tolerance: Option<f64>,
    /// Implicit: iteration limit per macro step.
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    max_iterations: Option<usize>,
    /// Implicit, IQN-ILS: past steps whose columns are reused.
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    reuse: Option<usize>,
    /// Explicit schemes: close the interface's algebraic loops at each communication point with the
    /// interface Jacobian.
    #[arg(long, value_name = "BOOL")]
    #[serde(skip_serializing_if = "Option::is_none")]
    interface_jacobian: Option<bool>,
    /// Which FMU carries the unsprung masses that follow the rail.
    #[arg(long, value_enum)]
    #[serde(skip_serializing_if = "Option::is_none")]
    unsprung: Option<vbi_scenario::UnsprungSide>,
}

impl RunOptions {
    /// The options given, as a TOML table of `[run]` keys.
    pub fn overrides(&self) -> Result<toml::Table> {
        toml::Table::try_from(self).context("the command line's run options")
    }
}
