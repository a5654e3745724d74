//! `vbi._vbi`, the native part of the Python package `vbi`: the command line's own code behind
//! functions that take paths and TOML text and give columns as little-endian f64 bytes (which
//! `vbi/__init__.py` turns into NumPy arrays without a copy of the values' bits). Every error is
//! raised as `vbi.VbiError` with the message the command line prints.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;

use vbi::coupled::{ScenarioFmus, scheme_of};
use vbi::scenario_run::{Stepping, lead_steps, overridden, prepare, step, with_overrides};
use vbi_cosim::observer::Recorder;
use vbi_cosim::{Fmu, Instance, System};

pyo3::create_exception!(_vbi, VbiError, PyValueError, "A refusal or failure of vbi, with its message.");

/// The error as Python sees it: the chain of causes as `vbi` prints it after `error: `.
fn raised(e: anyhow::Error) -> PyErr {
    VbiError::new_err(format!("{e:#}"))
}

/// A `Write` into memory that the recorder can own while the caller keeps a handle.
#[derive(Clone, Default)]
struct SharedBuffer(Arc<Mutex<Vec<u8>>>);

impl Write for SharedBuffer {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        self.0.lock().map_err(|_| std::io::Error::other("poisoned"))?.extend_from_slice(bytes);
        Ok(bytes.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl SharedBuffer {
    fn take(&self) -> Vec<u8> {
        std::mem::take(&mut *self.0.lock().unwrap_or_else(|p| p.into_inner()))
    }
}

/// Column names and each column's values as bytes.
type Columns = (Vec<String>, Vec<Vec<u8>>);

/// A CSV of numbers as columns of little-endian f64 bytes.
fn columns_of(csv_bytes: &[u8]) -> anyhow::Result<Columns> {
    let mut reader = csv::Reader::from_reader(csv_bytes);
    let names: Vec<String> = reader.headers()?.iter().map(str::to_string).collect();
    let mut columns = vec![Vec::new(); names.len()];
    for row in reader.records() {
        let row = row?;
        for (column, field) in columns.iter_mut().zip(row.iter()) {
            let v: f64 = field.parse().map_err(|_| anyhow::anyhow!("`{field}` is not a number"))?;
            column.extend_from_slice(&v.to_le_bytes());
        }
    }
    Ok((names, columns))
}

/// Python's view of columns: (names, [bytes]).
fn to_python(py: Python<'_>, (names, columns): Columns) -> (Vec<String>, Vec<Py<PyBytes>>) {
    (names, columns.iter().map(|c| PyBytes::new(py, c).unbind()).collect())
}

/// The `[run]` keys of a TOML text (`step = 0.0005`), as the command line's options are.
fn overrides_of(text: &str) -> anyhow::Result<toml::Table> {
    toml::from_str(text).map_err(|e| anyhow::anyhow!("the run options: {e}"))
}

/// Runs the body on a thread of its own with the GIL released, while this thread watches for
/// Ctrl-C: a KeyboardInterrupt sets `stop`, which ends a run at its next communication point (and a
/// study before its next case), and is raised once the body has returned.
fn detached<T: Send>(py: Python<'_>, body: impl FnOnce(Arc<AtomicBool>) -> anyhow::Result<T> + Send) -> PyResult<T> {
    watched(py, body, |_| Ok(()))
}

/// [`detached`], calling `tick` with the GIL every 50 ms while the body runs (a study's progress);
/// an error of `tick` stops the body as Ctrl-C does.
fn watched<T: Send>(
    py: Python<'_>,
    body: impl FnOnce(Arc<AtomicBool>) -> anyhow::Result<T> + Send,
    mut tick: impl FnMut(Python<'_>) -> PyResult<()> + Send,
) -> PyResult<T> {
    let stop = Arc::new(AtomicBool::new(false));
    let (outcome, interrupted) = py.detach(|| {
        std::thread::scope(|scope| {
            let worker = scope.spawn({
                let stop = stop.clone();
                move || body(stop)
            });
            let mut interrupted = None;
            while !worker.is_finished() {
                std::thread::sleep(std::time::Duration::from_millis(50));
                if interrupted.is_none()
                    && let Err(e) = Python::attach(|py| tick(py).and_then(|_| py.check_signals()))
                {
                    stop.store(true, Ordering::Relaxed);
                    interrupted = Some(e);
                }
            }
            (worker.join(), interrupted)
        })
    });
    if let Some(e) = interrupted {
        return Err(e);
    }
    match outcome {
        Ok(result) => result.map_err(raised),
        Err(_) => Err(VbiError::new_err("vbi panicked: a bug, please report it with the scenario")),
    }
}

/// `vbi run SCENARIO` with `[run]` keys as TOML text: the recorded columns, bit for bit those of
/// the command line's CSV.
#[pyfunction]
#[pyo3(signature = (scenario, overrides = "", variables = Vec::new(), every = 1))]
fn run(
    py: Python<'_>,
    scenario: PathBuf,
    overrides: &str,
    variables: Vec<String>,
    every: usize,
) -> PyResult<(Vec<String>, Vec<Py<PyBytes>>)> {
    if every == 0 {
        return Err(VbiError::new_err("every: must be 1 or more"));
    }
    let columns = detached(py, |stop| {
        let scenario = with_overrides(&scenario, &overrides_of(overrides)?)?;
        let end = scenario.end_time();
        let prepared = prepare(&scenario, &variables, false)?;
        let vbi::scenario_run::Prepared { mut sim, columns, mut energy, mut range, scheme, .. } = prepared;
        let buffer = SharedBuffer::default();
        let mut recorder = Recorder::to_csv(columns, every, Box::new(buffer.clone()))?;
        let stepping = Stepping { quiet: true, stop, progress: &mut |_, _| {} };
        let span = (lead_steps(&scenario, every), end);
        step(&mut sim, &scenario.run, scheme, span, &mut recorder, Some(&mut energy), Some(&mut range), stepping)?;
        drop(recorder);
        columns_of(&buffer.take())
    })?;
    Ok(to_python(py, columns))
}

/// `vbi check SCENARIO`: what would run, or the refusal `vbi run` gives.
#[pyfunction]
#[pyo3(signature = (scenario, overrides = ""))]
fn check(py: Python<'_>, scenario: PathBuf, overrides: &str) -> PyResult<String> {
    detached(py, |_| {
        let parsed = with_overrides(&scenario, &overrides_of(overrides)?)?;
        let mut prepared = prepare(&parsed, &[], false)?;
        vbi::scenario_run::ready(&mut prepared, &scenario.display().to_string(), &parsed)
    })
}

/// `vbi reference SCENARIO`: the reference solution's columns.
#[pyfunction]
fn reference(py: Python<'_>, scenario: PathBuf) -> PyResult<(Vec<String>, Vec<Py<PyBytes>>)> {
    let columns = detached(py, |_| {
        let parsed = vbi_scenario::Scenario::load(&scenario)?;
        let solution = vbi::reference_table::solve_scenario(&parsed, &scenario.display().to_string())?;
        let mut bytes = Vec::new();
        vbi::reference_table::reference_table(&solution).write_csv(&mut bytes)?;
        columns_of(&bytes)
    })?;
    Ok(to_python(py, columns))
}

/// `vbi modes SCENARIO --json`: the bridge's natural frequencies and what goes with them, as JSON
/// text.
#[pyfunction]
#[pyo3(signature = (scenario, count = None, max_frequency = None))]
fn modes(py: Python<'_>, scenario: PathBuf, count: Option<usize>, max_frequency: Option<f64>) -> PyResult<String> {
    detached(py, |_| vbi::mode_table::modes_json(&scenario, count, max_frequency))
}

/// `vbi comfort` of one signal sampled every `dt` seconds: the measures and verdicts as JSON text.
#[pyfunction]
fn comfort(py: Python<'_>, signal: Vec<f64>, dt: f64) -> PyResult<String> {
    detached(py, |_| {
        let assessment = vbi_comfort::assess(&signal, dt).map_err(|e| anyhow::anyhow!("{e}"))?;
        Ok(serde_json::to_string(&assessment)?)
    })
}

/// A study (`vbi sweep`) of `parameter` (`speed_kmh`, `primary_damping`, `secondary_damping`,
/// `damping`, `seed`) over `values` (`A:B:STEP`, seeds `A:B`), on all cores; `progress(done, all)`
/// is called from Python's thread as cases finish. The cases as JSON text.
#[pyfunction]
fn sweep(py: Python<'_>, scenario: PathBuf, parameter: &str, values: &str, progress: Py<PyAny>) -> PyResult<String> {
    use rayon::prelude::*;
    use vbi::sweep::{Parameter, Study, range, seeds};
    let parameter = match parameter {
        "speed_kmh" => Parameter::SpeedKmh,
        "primary_damping" => Parameter::PrimaryDamping,
        "secondary_damping" => Parameter::SecondaryDamping,
        "damping" => Parameter::Damping,
        "seed" => Parameter::Seed,
        other => {
            return Err(VbiError::new_err(format!(
                "parameter `{other}`: speed_kmh, primary_damping, secondary_damping, damping or seed"
            )));
        }
    };
    let origin = scenario.display().to_string();
    let study = (|| -> anyhow::Result<Study> {
        let parsed = vbi_scenario::Scenario::load(&scenario)?;
        let values = if parameter == Parameter::Seed { seeds(values)? } else { range(values)? };
        let study = Study { scenario: parsed, parameter, values };
        study.check(&origin)?;
        Ok(study)
    })()
    .map_err(raised)?;
    let all = study.values.len();
    let done = AtomicUsize::new(0);
    let mut reported = usize::MAX;
    let tick = |py: Python<'_>| {
        let now = done.load(Ordering::Relaxed);
        if now != reported {
            reported = now;
            progress.call1(py, (now, all))?;
        }
        Ok(())
    };
    let cases = watched(
        py,
        |cancel| {
            let fmus = ScenarioFmus::new(&study.scenario)?;
            (0..all)
                .into_par_iter()
                .map(|i| {
                    if cancel.load(Ordering::Relaxed) {
                        anyhow::bail!("the study was interrupted");
                    }
                    let case = study.run_case(&fmus, i).map_err(|e| e.context(format!("{origin}: case {}", i + 1)));
                    done.fetch_add(1, Ordering::Relaxed);
                    case
                })
                .collect::<anyhow::Result<Vec<vbi::sweep::CaseResult>>>()
        },
        tick,
    )?;
    progress.call1(py, (all, all))?;
    serde_json::to_string(&cases).map_err(|e| raised(e.into()))
}

/// Couples any FMI 2.0 Co-Simulation FMUs, `fmus` as (instance name, path), joined by
/// `connections` (`"a.y"`, `"b.u"`), with vbi's schemes (the `[run]` keys as TOML text: coupling,
/// extrapolation, order, acceleration, the interface Jacobian, …) from `start` to `end`, recording
/// `variables` (`"a.y"`; every output of every FMU if empty).
#[pyfunction]
#[pyo3(signature = (fmus, connections, end, settings = "", variables = Vec::new(), start = 0.0, every = 1))]
#[allow(clippy::too_many_arguments)]
fn cosim(
    py: Python<'_>,
    fmus: Vec<(String, PathBuf)>,
    connections: Vec<(String, String)>,
    end: f64,
    settings: &str,
    variables: Vec<String>,
    start: f64,
    every: usize,
) -> PyResult<(Vec<String>, Vec<Py<PyBytes>>)> {
    if every == 0 {
        return Err(VbiError::new_err("every: must be 1 or more"));
    }
    let columns = detached(py, |stop| {
        let run = overridden(&vbi_scenario::Run::default(), &overrides_of(settings)?)?;
        vbi::scenario_run::check_end(end, run.step)?;
        let opened: Vec<Fmu> = fmus
            .iter()
            .map(|(name, path)| Fmu::open(path).map_err(|e| anyhow::anyhow!("{name}: {e:#}")))
            .collect::<anyhow::Result<_>>()?;
        let mut builder = System::builder();
        for ((name, _), fmu) in fmus.iter().zip(&opened) {
            builder.add(Instance::new(fmu, name, false)?);
        }
        for (from, to) in &connections {
            builder.connect(from, to);
        }
        let mut sim = builder.build()?;
        let names = if variables.is_empty() { outputs_of(&fmus, &opened) } else { variables.clone() };
        let recorded = ScenarioFmus::columns(&sim, &names)?;
        let scheme = scheme_of(&run, sim.names())?;
        let lead = vbi::scenario_run::lead_of(start, run.step).map_err(|e| anyhow::anyhow!("start: {e:#}"))?;
        let buffer = SharedBuffer::default();
        let mut recorder = Recorder::to_csv(recorded, every, Box::new(buffer.clone()))?;
        let stepping = Stepping { quiet: true, stop, progress: &mut |_, _| {} };
        step(
            &mut sim,
            &run,
            scheme,
            (vbi::scenario_run::whole_rows(lead, every), end),
            &mut recorder,
            None,
            None,
            stepping,
        )?;
        drop(recorder);
        drop(sim);
        drop(opened);
        columns_of(&buffer.take())
    })?;
    Ok(to_python(py, columns))
}

/// Every output variable of the FMUs, as `instance.variable`.
fn outputs_of(fmus: &[(String, PathBuf)], opened: &[Fmu]) -> Vec<String> {
    let mut names = Vec::new();
    for ((name, _), fmu) in fmus.iter().zip(opened) {
        for v in fmu.description.variables.iter().filter(|v| v.causality == "output" && v.is_real) {
            names.push(format!("{name}.{}", v.name));
        }
    }
    names
}

/// The FMU libraries' folder when the extension was built in the source tree (the wheel carries
/// its own copies instead).
#[pyfunction]
fn source_libraries() -> Option<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/release");
    dir.is_dir().then(|| dir.display().to_string())
}

/// The module `vbi._vbi`.
#[pymodule]
fn _vbi(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("VbiError", m.py().get_type::<VbiError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    for f in [
        wrap_pyfunction!(run, m)?,
        wrap_pyfunction!(check, m)?,
        wrap_pyfunction!(reference, m)?,
        wrap_pyfunction!(modes, m)?,
        wrap_pyfunction!(comfort, m)?,
        wrap_pyfunction!(sweep, m)?,
        wrap_pyfunction!(cosim, m)?,
        wrap_pyfunction!(source_libraries, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}
