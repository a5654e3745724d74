//! The `vbi` command line (DESIGN.md, "Command line").

mod commands;
mod output;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{CommandFactory, Parser, Subcommand, ValueEnum};

/// Vehicle–bridge interaction by FMI co-simulation.
#[derive(Parser)]
#[command(name = "vbi", version, about)]
struct Cli {
    /// Less output: no progress bars, summaries or notes (errors still go to standard error).
    #[arg(short, long, global = true)]
    quiet: bool,
    /// More output: -v also prints the FMUs' log messages.
    #[arg(short, long, global = true, action = clap::ArgAction::Count, conflicts_with = "quiet")]
    verbose: u8,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
#[allow(clippy::large_enum_variant)]
enum Command {
    /// The built-in default: the thesis's 25 m beam with one sprung mass (the reference solution,
    /// the two FMUs and their co-simulation compared), then the main job, the VIRM-6 full coach
    /// model at 125 km/h over the 2D Kuilenburgse spoorbrug, with its comfort verdict per coach and
    /// an HTML report.
    Demo {
        /// Folder for the results.
        #[arg(long, visible_alias = "out-dir", value_name = "DIR", default_value = "vbi-demo")]
        out: PathBuf,
    },
    /// The co-simulation of a scenario through Vehicle.fmu and Bridge.fmu (or of the system in an
    /// SSP 1.0 archive, SYSTEM.ssp).
    Run {
        /// The scenario file (TOML), or a .ssp.
        scenario: PathBuf,
        /// Write the CSV here instead of standard output.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Record every k-th macro step (and the last).
        #[arg(long, default_value_t = 1, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
        every: usize,
        /// Variables to record, e.g. `bridge.midspan.u,vehicle.body[1].a` (default: the contract set).
        #[arg(long, value_delimiter = ',')]
        variables: Vec<String>,
        /// Print the FMUs' log messages (as -v does).
        #[arg(long)]
        log: bool,
        /// Print the summary as JSON (on standard output; the CSV then needs --out).
        #[arg(long, requires = "out")]
        json: bool,
        /// Also write the system as an SSP 1.0 archive (both FMUs, connections) for other tools.
        #[arg(long)]
        ssp: Option<PathBuf>,
        /// How to run.
        #[command(flatten)]
        how: HowToRun,
    },
    /// Checks a scenario (or a .ssp) as `vbi run` would, up to the FMUs instantiated and
    /// initialized, without stepping: the same refusals with the same messages, or what would run.
    Check {
        /// The scenario file (TOML), or a .ssp.
        scenario: PathBuf,
        /// Where the CSV would go (checked against the output policy; nothing is written).
        #[arg(long)]
        out: Option<PathBuf>,
        /// As for `vbi run`.
        #[arg(long, default_value_t = 1, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
        every: usize,
        /// Variables that would be recorded (checked against the FMUs' names).
        #[arg(long, value_delimiter = ',')]
        variables: Vec<String>,
        /// Where the system's SSP archive would go (checked; nothing is written).
        #[arg(long)]
        ssp: Option<PathBuf>,
        /// How it would run.
        #[command(flatten)]
        how: HowToRun,
    },
    /// The independent reference solution of a scenario: the beam or imported modes (an arch's or a
    /// frame's by `vbi modes --export`) under the train's 1-DOF, bogie or full-coach vehicles, or
    /// bare forces, integrated as one system (thesis §2.6, App. E).
    Reference {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Write the CSV here instead of standard output.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the summary as JSON (on standard output; the CSV then needs --out).
        #[arg(long, requires = "out")]
        json: bool,
    },
    /// Write Vehicle.fmu and Bridge.fmu (FMI 2.0 Co-Simulation) for a scenario.
    Fmu {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Folder for the two .fmu files.
        #[arg(long, visible_alias = "out-dir", value_name = "DIR")]
        out: PathBuf,
    },
    /// Passenger comfort per acceleration column of results (CSV of `vbi run` or `vbi reference`) or
    /// measurements (`time;acceleration`, decimal commas): EN 1990 A2, ISO 2631, EN 12299.
    Comfort {
        /// Results or measurement files; several are set side by side.
        #[arg(required = true)]
        results: Vec<PathBuf>,
        /// Columns to assess (default: every `vehicle.body[i].a`).
        #[arg(long, value_delimiter = ',')]
        column: Vec<String>,
        /// Print JSON keyed by column.
        #[arg(long)]
        json: bool,
        /// Also write an HTML page with plots into this folder.
        #[arg(long)]
        report: Option<PathBuf>,
    },
    /// A parameter study over speeds, suspension damping or the rail's seeds, on all cores, in shards for many
    /// machines; `vbi sweep merge DIR` joins the shards' cases.
    Sweep(SweepCli),
    /// The model against the measured rides over the Kuilenburgse spoorbrug: the scenario's
    /// irregularity calibrated on the ordinary-track records, the bridge trips predicted over seeds,
    /// DIR/index.html and DIR/ride.json written.
    Ride {
        /// The scenario file (TOML), e.g. scenarios/kuilenburg-measured-ride.toml.
        scenario: PathBuf,
        /// The thesis author's measurements (default: measurements/ of $VBI_SHARED/reference-data/komen2016,
        /// else of ../shared/reference-data/komen2016 beside the source tree).
        #[arg(long)]
        measurements: Option<PathBuf>,
        /// Seeds of the prediction, A:B.
        #[arg(long, default_value = "1:20")]
        seeds: String,
        /// Where the page and the JSON go.
        #[arg(long, default_value = "target/ride")]
        out: PathBuf,
        /// Print the JSON.
        #[arg(long)]
        json: bool,
    },
    /// The rail a scenario's `[track]` describes, as CSV `x,z` (m, upward positive).
    Profile {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Another seed than the scenario's `[track] seed`.
        #[arg(long)]
        seed: Option<u64>,
        /// From x, m (default: where the last contact starts, at the run-in's start).
        #[arg(long, allow_hyphen_values = true)]
        from: Option<f64>,
        /// To x, m (default: where the front is when the last contact leaves the bridge).
        #[arg(long, allow_hyphen_values = true)]
        to: Option<f64>,
        /// Spacing, m (default 0.05).
        #[arg(long)]
        dx: Option<f64>,
        /// The CSV (default: standard output).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The bridge's lowest natural frequencies, Hz, ascending.
    Modes {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// How many (default 10; with --max-frequency at most how many, default all up to it), at
        /// most 2000 (the most modes a scenario keeps).
        #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=vbi_scenario::MAX_MODES as u64))]
        count: Option<usize>,
        /// All modes up to this frequency, Hz (finite-element bridges and imported modes).
        #[arg(long)]
        max_frequency: Option<f64>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Write the modes the Bridge FMU keeps to this file, in the modes-file format (JSON), for
        /// `model = "modes"`.
        #[arg(long, value_name = "FILE.json")]
        export: Option<PathBuf>,
        /// Write the mesh and its mode shapes to DIR/modes.vtk (VTK legacy, for ParaView or PyVista).
        #[arg(long, value_name = "DIR")]
        vtk: Option<PathBuf>,
        /// Write a finite-element bridge (arch2d, arch3d, frame) as a frame file (TOML, or JSON by
        /// the extension), to start one's own bridge from.
        #[arg(long, value_name = "FILE.toml")]
        frame: Option<PathBuf>,
        /// Write DIR/index.html: the kept modes' shapes along the track as SVG.
        #[arg(long, value_name = "DIR")]
        report: Option<PathBuf>,
    },
    /// The FMU cache (`$VBI_CACHE_DIR`, else `$XDG_CACHE_HOME/vbi/fmus` or `~/.cache/vbi/fmus`): one entry per FMU structure,
    /// one copy of each library; bounded by `$VBI_CACHE_MAX_MB` (default 1024).
    Cache {
        /// `info` (the default) or `clean`.
        #[arg(value_enum, default_value = "info")]
        action: commands::cache::Action,
    },
    /// The verification report: every study, each figure beside its reference with a tolerance,
    /// written as DIR/report.md (with SVG plots) and DIR/report.json; a non-zero exit when a figure
    /// does not hold. With a STUDY, that study's tables on standard output instead.
    Verify {
        /// One study's tables only (the report is not written).
        #[arg(value_enum)]
        study: Option<Study>,
        /// The subset fit for CI (App. E.1.3 and K.2 at 25 m, no VIRM-6 convergence, the 2D arch only).
        #[arg(long)]
        quick: bool,
        /// Where the report goes.
        #[arg(long, default_value = "target/verification")]
        out: PathBuf,
        /// The scenario of a STUDY's mode-convergence, amplification or co-simulation tables
        /// (default: the shipped thesis-e1-single-25m.toml).
        #[arg(long)]
        scenario: Option<PathBuf>,
    },
    /// The shell completion script, on standard output (e.g. `vbi completions bash >
    /// ~/.local/share/bash-completion/completions/vbi`).
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// The manual page (roff): `vbi.1` on standard output, or with --out one page per command
    /// (vbi.1, vbi-run.1, …) into DIR.
    Man {
        /// The folder of the pages.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
}

/// What `vbi run` and `vbi check` take alike: the `[run]` keys, and a .ssp's settings.
#[derive(clap::Args)]
struct HowToRun {
    /// The `[run]` keys from the command line.
    #[command(flatten)]
    options: commands::run::RunOptions,
    /// A TOML file whose [run] table says how to run a .ssp (same keys as a scenario's).
    #[arg(long)]
    settings: Option<PathBuf>,
    /// For a .ssp: load components whose FMU lies outside the archive (`../x.fmu`, an absolute
    /// path); refused without it, as an archive should carry what it runs.
    #[arg(long)]
    allow_outside_fmus: bool,
}

/// `vbi sweep`.
#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
struct SweepCli {
    #[command(subcommand)]
    merge: Option<SweepCommand>,
    /// The scenario file (TOML).
    scenario: Option<PathBuf>,
    /// Train speeds, km/h, as A:B:STEP (e.g. 50:300:1; thesis Fig. 3.18).
    #[arg(long)]
    speeds: Option<String>,
    /// Primary suspension damping ratios (of critical) A:B:STEP (e.g. 0:0.25:0.05; Fig. 3.20).
    #[arg(long)]
    primary_damping: Option<String>,
    /// Secondary suspension damping ratios A:B:STEP.
    #[arg(long)]
    secondary_damping: Option<String>,
    /// Primary and secondary damping ratios together, A:B:STEP.
    #[arg(long)]
    damping: Option<String>,
    /// Seeds of the random rail A:B (e.g. 1:100): a Monte Carlo study, with the distribution of each
    /// body point's peak and Wb RMS in `seeds.csv`.
    #[arg(long)]
    seeds: Option<String>,
    /// The folder of the case files, `sweep.csv` and `sweep.svg`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Run only shard K of N (K from 1), for many machines; merge afterwards.
    #[arg(long)]
    shard: Option<String>,
}

#[derive(clap::Subcommand)]
enum SweepCommand {
    /// Joins the case files of a study's folder into its table and plot.
    Merge {
        /// The folder the shards wrote into.
        dir: PathBuf,
    },
}

fn sweep(cli: SweepCli, quiet: bool) -> anyhow::Result<()> {
    use anyhow::Context;
    use vbi::sweep::Parameter;
    if let Some(SweepCommand::Merge { dir }) = cli.merge {
        return commands::sweep::merge(&dir, quiet);
    }
    let scenario = cli.scenario.context("give a scenario file (or `vbi sweep merge DIR`)")?;
    let out = cli.out.context("give --out DIR, the folder of the study's files")?;
    let given: Vec<(Parameter, String)> = [
        (Parameter::SpeedKmh, cli.speeds),
        (Parameter::PrimaryDamping, cli.primary_damping),
        (Parameter::SecondaryDamping, cli.secondary_damping),
        (Parameter::Damping, cli.damping),
        (Parameter::Seed, cli.seeds),
    ]
    .into_iter()
    .filter_map(|(p, r)| r.map(|r| (p, r)))
    .collect();
    let [(parameter, range)] = &given[..] else {
        anyhow::bail!(
            "give one of --speeds, --primary-damping, --secondary-damping or --damping, as A:B:STEP, or --seeds A:B"
        );
    };
    commands::sweep::run(commands::sweep::SweepArgs {
        scenario: &scenario,
        parameter: *parameter,
        range,
        out: &out,
        shard: cli.shard.as_deref(),
        quiet,
    })
}

/// `vbi run`, or with `check_only` `vbi check`.
fn run_or_check(
    scenario: &std::path::Path,
    variables: Vec<String>,
    how: HowToRun,
    output: commands::run::Output<'_>,
    quiet: bool,
    log: bool,
    check_only: bool,
) -> anyhow::Result<()> {
    let overrides = how.options.overrides()?;
    commands::run::run(commands::run::RunArgs {
        scenario,
        out: output.out,
        every: output.every,
        variables,
        quiet,
        log,
        json: output.json,
        check_only,
        ssp: output.ssp,
        settings: how.settings.as_deref(),
        overrides,
        allow_outside_fmus: how.allow_outside_fmus,
    })
}

/// A shipped scenario: `scenarios/NAME` of the working folder if it is there (the source tree),
/// else of the install ([`vbi::package::shipped_scenarios`]).
fn shipped(name: &str) -> PathBuf {
    let here = PathBuf::from("scenarios").join(name);
    match vbi::package::shipped_scenarios() {
        Some(dir) if !here.is_file() => dir.join(name),
        _ => here,
    }
}

/// The studies whose tables `vbi verify STUDY` prints.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Study {
    /// Everything below.
    All,
    /// The reference against the thesis author's Matlab results.
    Matlab,
    /// Peak responses against the number of modes kept.
    Modes,
    /// Dynamic amplification of a moving force against the speed parameter.
    Amplification,
    /// The co-simulation's convergence to the reference, per scheme, degree and macro step.
    Cosim,
}

fn main() -> ExitCode {
    output::install();
    let cli = Cli::parse();
    let quiet = cli.quiet;
    let result = match cli.command {
        Command::Demo { out } => commands::demo::run(&out, quiet),
        Command::Run { scenario, out, every, variables, log, json, ssp, how } => {
            let output = commands::run::Output { out: out.as_deref(), every, json, ssp: ssp.as_deref() };
            run_or_check(&scenario, variables, how, output, quiet, log || cli.verbose > 0, false)
        }
        Command::Check { scenario, out, every, variables, ssp, how } => {
            let output = commands::run::Output { out: out.as_deref(), every, json: false, ssp: ssp.as_deref() };
            run_or_check(&scenario, variables, how, output, quiet, cli.verbose > 0, true)
        }
        Command::Reference { scenario, out, json } => commands::reference::run(&scenario, out.as_deref(), quiet, json),
        Command::Fmu { scenario, out } => commands::fmu::run(&scenario, &out, quiet),
        Command::Comfort { results, column, json, report } => {
            commands::comfort::run(&results, &column, json || quiet, json, report.as_deref())
        }
        Command::Sweep(cli) => sweep(cli, quiet),
        Command::Completions { shell } => {
            let mut script = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "vbi", &mut script);
            use std::io::Write;
            std::io::stdout().write_all(&script).map_err(|e| anyhow::anyhow!("cannot write to standard output: {e}"))
        }
        Command::Man { out } => commands::man::run(Cli::command(), out.as_deref(), quiet),
        Command::Cache { action } => commands::cache::run(action),
        Command::Ride { scenario, measurements, seeds, out, json } => {
            let measurements = measurements.unwrap_or_else(commands::ride::default_measurements);
            commands::ride::run(commands::ride::RideArgs {
                scenario: &scenario,
                measurements: &measurements,
                seeds: &seeds,
                out: &out,
                json,
            })
        }
        Command::Profile { scenario, seed, from, to, dx, out } => {
            commands::profile::run(commands::profile::ProfileArgs {
                scenario: &scenario,
                seed,
                from,
                to,
                dx,
                out: out.as_deref(),
            })
        }
        Command::Modes { scenario, count, max_frequency, json, export, vtk, frame, report } => {
            commands::modes::run(commands::modes::ModesArgs {
                scenario: &scenario,
                count,
                max_frequency,
                json,
                export: export.as_deref(),
                vtk: vtk.as_deref(),
                frame: frame.as_deref(),
                report: report.as_deref(),
            })
        }
        Command::Verify { study: None, quick, out, .. } => commands::verify_report::run(quick, &out),
        Command::Verify { study: Some(Study::Cosim), scenario, .. } => {
            commands::verify::cosim_report(&scenario.unwrap_or_else(|| shipped("thesis-e1-single-25m.toml")))
        }
        Command::Verify { study: Some(study), scenario, .. } => commands::verify::run(
            matches!(study, Study::All | Study::Matlab),
            matches!(study, Study::All | Study::Modes),
            matches!(study, Study::All | Study::Amplification),
            &scenario.unwrap_or_else(|| shipped("thesis-e1-single-25m.toml")),
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
