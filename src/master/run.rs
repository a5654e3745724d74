//! Running a scenario through the FMUs: package and open them, join them, pick the coupling scheme
//! named in `[run]`, step to the end with the observers, and report.

use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use vbi_scenario::{Acceleration, Coupling, FirstFmu, Scenario};

use crate::import::{Fmu, Instance};
use crate::master::acceleration::{Aitken, Constant, IqnIls};
use crate::master::communication::Feedthrough;
use crate::master::coupling::{CouplingScheme, GaussSeidel, Implicit, Jacobi};
use crate::master::observer::{Column, Observer};
use crate::master::system::{CoSimulation, Connection, InterfaceWork, Port, PowerBond};
use crate::package::{fmu_libraries, package};

/// The two FMUs of a scenario, packaged into a temporary folder and opened.
pub struct ScenarioFmus {
    /// Vehicle.fmu.
    pub vehicle: Fmu,
    /// Bridge.fmu.
    pub bridge: Fmu,
    /// Wheel–rail contacts.
    pub contacts: usize,
    /// The .fmu files (vehicle, bridge).
    pub files: [std::path::PathBuf; 2],
    _folder: tempfile::TempDir,
}

impl ScenarioFmus {
    /// Packages and opens the FMUs for the scenario text.
    pub fn new(scenario: &Scenario, text: &str) -> Result<Self> {
        let folder = tempfile::Builder::new().prefix("vbi-run-").tempdir()?;
        let mut opened = Vec::new();
        let mut files = Vec::new();
        for (identifier, library) in fmu_libraries()? {
            let path = package(&identifier, &library, text, folder.path())?;
            opened.push(Fmu::open(&path)?);
            files.push(path);
        }
        let bridge = opened.pop().context("Bridge.fmu")?;
        let vehicle = opened.pop().context("Vehicle.fmu")?;
        let files = [files[0].clone(), files[1].clone()];
        Ok(ScenarioFmus { vehicle, bridge, contacts: scenario.contact_count(), files, _folder: folder })
    }

    /// Opens given FMU files (for tests and for FMUs made elsewhere) for a scenario's contacts.
    pub fn from_files(vehicle: &std::path::Path, bridge: &std::path::Path, contacts: usize) -> Result<Self> {
        Ok(ScenarioFmus {
            vehicle: Fmu::open(vehicle)?,
            bridge: Fmu::open(bridge)?,
            contacts,
            files: [vehicle.to_path_buf(), bridge.to_path_buf()],
            _folder: tempfile::Builder::new().prefix("vbi-run-").tempdir()?,
        })
    }

    /// Fresh instances joined: vehicle.contact[i].{x, force} → bridge, bridge.contact[i].{u, v, a} →
    /// vehicle. `echo` prints every FMU log message.
    pub fn system(&self, echo: bool) -> Result<CoSimulation> {
        let fmus = [&self.vehicle, &self.bridge];
        let names = ["vehicle", "bridge"];
        let instances =
            vec![Instance::new(&self.vehicle, "vehicle", echo)?, Instance::new(&self.bridge, "bridge", echo)?];
        let port = |k: usize, variable: &str| -> Result<Port> {
            let v = fmus[k].description.variable(variable).with_context(|| format!("connecting {}", names[k]))?;
            Ok(Port { instance: k, vr: v.value_reference, name: format!("{}.{variable}", names[k]) })
        };
        let mut connections = Vec::new();
        let mut bonds = Vec::new();
        for i in 1..=self.contacts {
            for (from, to, variable) in [(0, 1, "x"), (0, 1, "force"), (1, 0, "u"), (1, 0, "v"), (1, 0, "a")] {
                let name = format!("contact[{i}].{variable}");
                if variable == "force" {
                    bonds.push(PowerBond { force: connections.len(), velocity: connections.len() + 2 });
                }
                connections.push(Connection { from: port(from, &name)?, to: port(to, &name)? });
            }
        }
        let accepts = fmus.iter().map(|f| if f.description.capabilities.interpolate_inputs { 2 } else { 0 }).collect();
        let feedthrough = fmus.map(|f| Feedthrough::of(&f.description));
        Ok(CoSimulation::new(instances, names.iter().map(|s| s.to_string()).collect(), accepts, connections, bonds)
            .with_feedthrough(&feedthrough))
    }

    /// The system as SSP: both FMUs, a connector per connected variable and per recorded output, and
    /// the connections of [`ScenarioFmus::system`].
    pub fn system_structure(&self, stop_time: f64) -> Result<crate::ssp::SystemStructure> {
        use crate::ssp::{Component, SspConnection, SystemStructure};
        let sim = self.system(false)?;
        let names = ["vehicle", "bridge"];
        let sources = ["resources/Vehicle.fmu", "resources/Bridge.fmu"];
        let mut connectors: [Vec<(String, String)>; 2] = [vec![], vec![]];
        let mut connections = Vec::new();
        let local = |p: &Port| p.name.split_once('.').map(|(_, v)| v.to_string()).unwrap_or_default();
        for c in &sim.connections {
            connectors[c.from.instance].push((local(&c.from), "output".into()));
            connectors[c.to.instance].push((local(&c.to), "input".into()));
            connections.push(SspConnection {
                from: (names[c.from.instance].into(), local(&c.from)),
                to: (names[c.to.instance].into(), local(&c.to)),
            });
        }
        for column in self.default_columns()? {
            let name = column.name.split_once('.').map(|(_, v)| v.to_string()).unwrap_or_default();
            if !connectors[column.instance].iter().any(|(n, _)| *n == name) {
                connectors[column.instance].push((name, "output".into()));
            }
        }
        let components = (0..2)
            .map(|k| Component {
                name: names[k].into(),
                source: sources[k].into(),
                connectors: connectors[k].clone(),
                parameters: vec![],
            })
            .collect();
        Ok(SystemStructure { name: "vbi".into(), components, connections, stop_time: Some(stop_time) })
    }

    /// Writes the system as a .ssp with both FMUs inside.
    pub fn write_ssp(&self, out: &std::path::Path, stop_time: f64) -> Result<()> {
        self.system_structure(stop_time)?.write_ssp(out, &[("vehicle", &self.files[0]), ("bridge", &self.files[1])])
    }

    /// The default recorded columns (DESIGN.md): bridge midspan and quarter deflections, midspan
    /// acceleration, and per contact the body displacement and acceleration and the wheel load.
    pub fn default_columns(&self) -> Result<Vec<Column>> {
        let mut names = vec![(1, "midspan.u".to_string()), (1, "quarter.u".to_string()), (1, "midspan.a".to_string())];
        for i in 1..=self.contacts {
            names.push((0, format!("body[{i}].u")));
            names.push((0, format!("body[{i}].a")));
            names.push((0, format!("contact[{i}].force")));
        }
        self.columns(&names)
    }

    /// Columns from (instance, variable) pairs.
    pub fn columns(&self, names: &[(usize, String)]) -> Result<Vec<Column>> {
        let fmus = [&self.vehicle, &self.bridge];
        let prefix = ["vehicle", "bridge"];
        names
            .iter()
            .map(|(k, name)| {
                let v = fmus[*k].description.variable(name)?;
                Ok(Column { instance: *k, vr: v.value_reference, name: format!("{}.{name}", prefix[*k]) })
            })
            .collect()
    }
}

/// The coupling scheme `[run]` names.
pub fn scheme_of(scenario: &Scenario) -> Box<dyn CouplingScheme> {
    let r = &scenario.run;
    let degree = r.extrapolation as usize;
    match r.coupling {
        Coupling::Jacobi => Box::new(Jacobi { degree }),
        Coupling::GaussSeidel => {
            Box::new(GaussSeidel { degree, first: if r.first == FirstFmu::Vehicle { 0 } else { 1 } })
        }
        Coupling::Implicit => {
            let accelerator: Box<dyn crate::master::acceleration::Accelerator> = match r.acceleration {
                Acceleration::Constant => Box::new(Constant { relaxation: r.relaxation }),
                Acceleration::Aitken => Box::new(Aitken::new(r.relaxation)),
                Acceleration::IqnIls => Box::new(IqnIls::new(r.relaxation, 8)),
            };
            Box::new(Implicit::new(degree, accelerator, r.tolerance, r.max_iterations))
        }
    }
}

/// What a run did.
#[derive(Clone, Debug, Default)]
pub struct RunReport {
    /// Scheme name.
    pub scheme: String,
    /// Macro steps.
    pub steps: usize,
    /// Iterations, summed.
    pub iterations: usize,
    /// Largest iterations in one step.
    pub max_iterations: usize,
    /// Largest final residual.
    pub max_residual: f64,
    /// Interface work per contact.
    pub work: Vec<InterfaceWork>,
    /// Wall time.
    pub elapsed: Duration,
}

impl RunReport {
    /// Mean iterations per step.
    pub fn mean_iterations(&self) -> f64 {
        self.iterations as f64 / self.steps.max(1) as f64
    }

    /// |Σ vehicle-side − bridge-side work| over all contacts, and the largest |work| for scale.
    pub fn energy_residual(&self) -> (f64, f64) {
        let residual: f64 = self.work.iter().map(|w| w.vehicle_side - w.bridge_side).sum();
        let scale = self.work.iter().map(|w| w.bridge_side.abs().max(w.vehicle_side.abs())).fold(0.0, f64::max);
        (residual.abs(), scale)
    }
}

/// Initializes the system at t = 0 and steps it to `end` with macro step `h` (t_k = k h), calling the
/// observers after initialization and after each step; `progress` is told the fraction done.
pub fn simulate(
    sim: &mut CoSimulation,
    scheme: &mut dyn CouplingScheme,
    h: f64,
    end: f64,
    observers: &mut [&mut dyn Observer],
    mut progress: impl FnMut(f64),
) -> Result<RunReport> {
    let started = Instant::now();
    for (k, name) in sim.names.iter().enumerate() {
        if sim.accepts_degree[k] < scheme.degree() {
            eprintln!(
                "note: {name} cannot interpolate inputs (canInterpolateInputs = false): its inputs are held constant over each step"
            );
        }
    }
    sim.initialize(0.0)?;
    scheme.prepare(sim)?;
    for o in observers.iter_mut() {
        o.observe(0, 0.0, sim)?;
    }
    let steps = (end / h * (1.0 + 1e-12)).floor() as usize;
    let mut report = RunReport { scheme: scheme.name(), steps, ..RunReport::default() };
    for k in 0..steps {
        let (t, t_next) = (k as f64 * h, (k + 1) as f64 * h);
        let s = scheme.step(sim, t, t_next).with_context(|| format!("step {} at t = {t} s", k + 1))?;
        report.iterations += s.iterations;
        report.max_iterations = report.max_iterations.max(s.iterations);
        report.max_residual = report.max_residual.max(s.residual);
        if observers.iter().any(|o| o.looks_at(k + 1)) {
            sim.make_consistent(|i| scheme.settled(i))?;
        }
        for o in observers.iter_mut() {
            o.observe(k + 1, t_next, sim)?;
        }
        if k % 256 == 0 {
            progress(k as f64 / steps as f64);
        }
    }
    report.work = sim.work.clone();
    report.elapsed = started.elapsed();
    Ok(report)
}

/// A system read from an SSP archive: its FMUs unpacked and instantiated, joined by its connections,
/// with every output connector as a recorded column. (Power bonds are not known for a general system.)
pub struct SspSystem {
    /// The opened FMUs, in the order of the components.
    pub fmus: Vec<Fmu>,
    /// The component names.
    pub names: Vec<String>,
    /// The connections.
    pub structure: crate::ssp::SystemStructure,
    _folder: tempfile::TempDir,
}

impl SspSystem {
    /// Opens the .ssp: reads SystemStructure.ssd and opens each component's FMU.
    pub fn open(path: &std::path::Path) -> Result<Self> {
        let structure = crate::ssp::SystemStructure::read_ssp(path)?;
        let folder = tempfile::Builder::new().prefix("vbi-ssp-").tempdir()?;
        let mut archive = zip::ZipArchive::new(std::fs::File::open(path)?)?;
        archive.extract(folder.path()).with_context(|| format!("cannot unpack {}", path.display()))?;
        let fmus = structure
            .components
            .iter()
            .map(|c| Fmu::open(&folder.path().join(&c.source)))
            .collect::<Result<Vec<_>>>()?;
        let names = structure.components.iter().map(|c| c.name.clone()).collect();
        Ok(SspSystem { fmus, names, structure, _folder: folder })
    }

    /// Fresh instances, the parameter bindings applied at instantiation, joined by the connections.
    pub fn system(&self) -> Result<CoSimulation> {
        let index =
            |name: &str| self.names.iter().position(|n| n == name).with_context(|| format!("no component `{name}`"));
        let mut instances = Vec::new();
        for (k, c) in self.structure.components.iter().enumerate() {
            let mut i = Instance::new(&self.fmus[k], &c.name, false)?;
            for (name, value) in &c.parameters {
                let vr = self.fmus[k].description.variable(name)?.value_reference;
                i.set_real(&[vr], &[*value])?;
            }
            instances.push(i);
        }
        let mut connections = Vec::new();
        for c in &self.structure.connections {
            let port = |(element, connector): &(String, String)| -> Result<Port> {
                let k = index(element)?;
                let vr = self.fmus[k].description.variable(connector)?.value_reference;
                Ok(Port { instance: k, vr, name: format!("{element}.{connector}") })
            };
            connections.push(Connection { from: port(&c.from)?, to: port(&c.to)? });
        }
        let accepts =
            self.fmus.iter().map(|f| if f.description.capabilities.interpolate_inputs { 2 } else { 0 }).collect();
        let feedthrough: Vec<Feedthrough> = self.fmus.iter().map(|f| Feedthrough::of(&f.description)).collect();
        Ok(CoSimulation::new(instances, self.names.clone(), accepts, connections, vec![])
            .with_feedthrough(&feedthrough))
    }

    /// Every output connector, as `<component>.<connector>`.
    pub fn output_columns(&self) -> Result<Vec<Column>> {
        let mut columns = Vec::new();
        for (k, c) in self.structure.components.iter().enumerate() {
            for (name, kind) in &c.connectors {
                if kind == "output" {
                    let vr = self.fmus[k].description.variable(name)?.value_reference;
                    columns.push(Column { instance: k, vr, name: format!("{}.{name}", c.name) });
                }
            }
        }
        Ok(columns)
    }
}
