//! A scenario as a coupled system: its two FMUs prepared (from the cache) and opened, their
//! instances joined by the wheel–rail connections, the energy monitor's power bonds, the recorded
//! columns, the coupling scheme `[run]` names, and the system as SSP for other tools.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use vbi_cosim::acceleration::{Accelerator, Aitken, Constant, IqnIls};
use vbi_cosim::observer::{Column, EnergyMonitor, PowerBond, RangeGuard};
use vbi_cosim::scheme::{CouplingScheme, GaussSeidel, Implicit, InterfaceJacobian, Jacobi};
use vbi_cosim::ssp::{Component, SspConnection, SystemStructure};
use vbi_cosim::{Discontinuity, Fmu, Instance, Simulator, System};
use vbi_scenario::{Acceleration, Coupling, FirstFmu, Run, Scenario, UnsprungSide};

use crate::package::{describe, fmu_libraries, package, prepared};

/// The interface energy residual, relative to the largest work exchanged, past which a run is taken
/// to diverge: stable runs of the shipped scenarios stay below 1e-3 (the 25 m case: 2e-4).
pub const ENERGY_LIMIT: f64 = 0.5;

/// The largest rail acceleration under a wheel that a run accepts, m/s² (10 g).
pub const RAIL_ACCELERATION_LIMIT: f64 = 98.1;

/// The same with HHT-α on a finite-element bridge's full system, m/s² (100 g): a wheel stepping onto
/// the 3D arch's end cross girder, which flexes, rings the rail in the full system's high modes for
/// some ten steps (146 m/s² in one step at 1 ms); an unstable coupling grows past any bound within a
/// few steps more, and the energy guard watches its growth.
pub const HHT_RAIL_ACCELERATION_LIMIT: f64 = 981.0;

/// The largest rail velocity under a wheel that a run accepts, m/s: 100 times what a train at
/// 100 m/s over a deck sloped by 1e-3 sees.
pub const RAIL_VELOCITY_LIMIT: f64 = 10.0;

/// The simulators' names, in the order of the system: the vehicle is 0, the bridge 1.
pub const NAMES: [&str; 2] = ["vehicle", "bridge"];

/// The configuration of a scenario's FMUs as `vbi fmu` writes them: the parsed scenario written out
/// again (with any `--step`/`--end` already applied), so that the parameters' start values are the
/// run's.
pub fn fmu_config(scenario: &Scenario) -> Result<String> {
    scenario.to_toml().context("cannot write the scenario for the FMUs")
}

/// A scenario's values of the FMUs' parameters, per FMU (vehicle, bridge): (value reference, value),
/// read from the start values of the modelDescription that each library writes for the scenario
/// itself (so the master knows no model: what a parameter means stays the FMU's).
pub type Parameters = [Vec<(u32, f64)>; 2];

/// The two FMUs of a scenario's structure, opened: every scenario of that structure runs on them,
/// its values set as parameters before initialization ([`ScenarioFmus::system_for`]).
pub struct ScenarioFmus {
    /// Vehicle.fmu.
    pub vehicle: Fmu,
    /// Bridge.fmu.
    pub bridge: Fmu,
    /// Wheel–rail contacts.
    pub contacts: usize,
    /// Whether the rail accelerations are connected to the vehicle (it carries the unsprung masses;
    /// FMUs opened from files are connected so, and a vehicle that does not use them declares so).
    pub connect_accelerations: bool,
    /// When each contact enters and leaves the span ([`wheel_events`]).
    pub events: Vec<(usize, f64)>,
    /// The range guard's rail acceleration limit, m/s².
    pub rail_acceleration_limit: f64,
    /// The scenario the FMUs were opened for, and its parameters (none for FMUs opened from files).
    origin: Option<(Scenario, Parameters)>,
    /// The libraries (vehicle, bridge), for describing other scenarios and packaging archives.
    libraries: Option<[PathBuf; 2]>,
    /// The structure text the cached FMUs are configured with.
    structure: String,
    /// The .fmu archives of the scenario, packaged when first asked for ([`ScenarioFmus::archives`]).
    archives: std::sync::OnceLock<Result<(tempfile::TempDir, [PathBuf; 2]), String>>,
    /// FMU files given ([`ScenarioFmus::from_files`]).
    given: Option<[PathBuf; 2]>,
}

/// The times at which a contact enters or leaves the span: the rail velocity and acceleration under
/// it jump there (the rail kinks at the supports), so the master puts a communication point at each
/// and extrapolates nothing across it (the Bridge FMU reports the rail under a contact at a support
/// as the limit from before).
/// As (contact, time), contacts from 1.
pub fn wheel_events(scenario: &Scenario) -> Vec<(usize, f64)> {
    let (Some(length), speed) = (scenario.bridge.span(), scenario.train.speed_ms()) else {
        return vec![];
    };
    let end = scenario.end_time();
    scenario
        .contact_offsets()
        .iter()
        .enumerate()
        .flat_map(|(i, d)| [(i + 1, d / speed), (i + 1, (d + length) / speed)])
        .filter(|&(_, t)| t > 0.0 && t < end)
        .collect()
}

impl ScenarioFmus {
    /// The FMUs of the scenario's structure, prepared in the FMU cache (written only the first time
    /// a structure is seen) and opened from there; the scenario's own values are its parameters.
    pub fn new(scenario: &Scenario) -> Result<Self> {
        let structure = scenario.structure_text();
        let mut opened = Vec::new();
        let mut libraries = Vec::new();
        let mut pair = Vec::new();
        for (identifier, library) in fmu_libraries()? {
            pair.push(prepared(&identifier, &library, &structure)?);
        }
        // Both prepared before the cache is pruned, so that neither removes the other's library.
        crate::package::prune(&pair.iter().collect::<Vec<_>>());
        for p in pair {
            opened.push(Fmu::open_unpacked(&p.dir)?);
            libraries.push(p.library);
        }
        let bridge = opened.pop().context("Bridge.fmu")?;
        let vehicle = opened.pop().context("Vehicle.fmu")?;
        let libraries: [PathBuf; 2] = libraries.try_into().map_err(|_| anyhow::anyhow!("two FMU libraries"))?;
        let mut fmus = ScenarioFmus {
            vehicle,
            bridge,
            contacts: scenario.contact_count(),
            connect_accelerations: scenario.run.unsprung == UnsprungSide::Vehicle,
            events: wheel_events(scenario),
            rail_acceleration_limit: match scenario.bridge.integrator {
                vbi_scenario::Integrator::Hht => HHT_RAIL_ACCELERATION_LIMIT,
                vbi_scenario::Integrator::Modal => RAIL_ACCELERATION_LIMIT,
            },
            origin: None,
            libraries: Some(libraries),
            structure,
            archives: std::sync::OnceLock::new(),
            given: None,
        };
        let parameters = fmus.parameters(scenario)?;
        fmus.origin = Some((scenario.clone(), parameters));
        Ok(fmus)
    }

    /// Opens given FMU files (for tests and for FMUs made elsewhere) for a scenario's contacts.
    pub fn from_files(vehicle: &Path, bridge: &Path, contacts: usize) -> Result<Self> {
        Ok(ScenarioFmus {
            vehicle: Fmu::open(vehicle)?,
            bridge: Fmu::open(bridge)?,
            contacts,
            connect_accelerations: true,
            events: vec![],
            rail_acceleration_limit: RAIL_ACCELERATION_LIMIT,
            origin: None,
            libraries: None,
            structure: String::new(),
            archives: std::sync::OnceLock::new(),
            given: Some([vehicle.to_path_buf(), bridge.to_path_buf()]),
        })
    }

    /// The parameters of `scenario`, which must be of these FMUs' structure: the start values of
    /// every parameter in the modelDescription each library writes for it.
    pub fn parameters(&self, scenario: &Scenario) -> Result<Parameters> {
        let Some(libraries) = &self.libraries else {
            bail!("FMUs opened from files take no scenario");
        };
        if scenario.structure_text() != self.structure {
            bail!("the scenario is not of the structure these FMUs were made for (bridge, train, contacts, partition)");
        }
        let config = fmu_config(scenario)?;
        let mut parameters: Parameters = [vec![], vec![]];
        for (k, (library, fmu)) in libraries.iter().zip([&self.vehicle, &self.bridge]).enumerate() {
            let (xml, _) = describe(library, &config)?;
            let own = vbi_cosim::ModelDescription::parse(&xml, &library.display().to_string())?;
            for v in own.variables.iter().filter(|v| v.causality == "parameter" && v.is_real) {
                let Some(start) = v.start else { continue };
                let vr = fmu.description.variable(&v.name)?.value_reference;
                parameters[k].push((vr, start));
            }
        }
        Ok(parameters)
    }

    /// The .fmu archives of the scenario the FMUs were opened for (vehicle, bridge), with its values
    /// as the parameters' start values, as `vbi fmu` writes them: packaged once, into a temporary
    /// folder kept while these FMUs are; or the files given.
    pub fn archives(&self) -> Result<[PathBuf; 2]> {
        if let Some(given) = &self.given {
            return Ok(given.clone());
        }
        let made = self.archives.get_or_init(|| {
            let make = || -> Result<(tempfile::TempDir, [PathBuf; 2])> {
                let (Some(libraries), Some((scenario, _))) = (&self.libraries, &self.origin) else {
                    bail!("no scenario to package");
                };
                let config = fmu_config(scenario)?;
                let dir = tempfile::Builder::new().prefix("vbi-fmus-").tempdir().context("a temporary folder")?;
                let vehicle = package("Vehicle", &libraries[0], &config, dir.path())?;
                let bridge = package("Bridge", &libraries[1], &config, dir.path())?;
                Ok((dir, [vehicle, bridge]))
            };
            make().map_err(|e| format!("{e:#}"))
        });
        match made {
            Ok((_, files)) => Ok(files.clone()),
            Err(e) => bail!("{e}"),
        }
    }

    /// The connections as (from, to): vehicle.contact[i].{x, force} → bridge, bridge.contact[i].{u, v}
    /// → vehicle, and bridge.contact[i].a → vehicle when the vehicle carries the unsprung masses.
    pub fn connection_names(&self) -> Vec<(String, String)> {
        let mut names = Vec::new();
        let variables = [(0, 1, "x"), (0, 1, "force"), (1, 0, "u"), (1, 0, "v"), (1, 0, "a")];
        let connected = if self.connect_accelerations { 5 } else { 4 };
        for i in 1..=self.contacts {
            for &(from, to, variable) in &variables[..connected] {
                names.push((
                    format!("{}.contact[{i}].{variable}", NAMES[from]),
                    format!("{}.contact[{i}].{variable}", NAMES[to]),
                ));
            }
        }
        names
    }

    /// Fresh instances of the scenario the FMUs were opened for, joined by the connections; `echo`
    /// prints every FMU log message.
    pub fn system(&self, echo: bool) -> Result<System> {
        self.system_with(echo, &self.events, self.origin.as_ref().map(|(_, p)| p))
    }

    /// The same, with no wheel entries or exits marked (for runs in which the train does not move
    /// the way the scenario says, such as a train standing).
    pub fn system_without_events(&self, echo: bool) -> Result<System> {
        self.system_with(echo, &[], self.origin.as_ref().map(|(_, p)| p))
    }

    /// Fresh instances for `scenario`, of the same structure as the FMUs' own (a case of a study: a
    /// speed, a step, masses, damping): its values reach both FMUs as parameters, and the wheels'
    /// entries and exits are its own.
    pub fn system_for(&self, scenario: &Scenario, echo: bool) -> Result<System> {
        let parameters = self.parameters(scenario)?;
        self.system_with(echo, &wheel_events(scenario), Some(&parameters))
    }

    /// FMU `which` (0 the vehicle, 1 the bridge).
    pub fn fmu(&self, which: usize) -> &Fmu {
        if which == 0 { &self.vehicle } else { &self.bridge }
    }

    /// A fresh instance of FMU `which` (0 the vehicle, 1 the bridge) named `name`, with the
    /// parameters of the scenario the FMUs were opened for, not yet initialized.
    pub fn instance(&self, which: usize, name: &str, echo: bool) -> Result<Instance> {
        self.instance_with(which, name, echo, self.origin.as_ref().map(|(_, p)| p))
    }

    fn instance_with(&self, which: usize, name: &str, echo: bool, parameters: Option<&Parameters>) -> Result<Instance> {
        let mut instance = Instance::new(self.fmu(which), name, echo)?;
        if let Some(p) = parameters {
            let (vrs, values): (Vec<u32>, Vec<f64>) = p[which].iter().copied().unzip();
            instance.set_real(&vrs, &values)?;
        }
        Ok(instance)
    }

    fn system_with(&self, echo: bool, events: &[(usize, f64)], parameters: Option<&Parameters>) -> Result<System> {
        let mut builder = System::builder();
        for (k, name) in NAMES.into_iter().enumerate() {
            builder.add(self.instance_with(k, name, echo, parameters)?);
        }
        for (from, to) in self.connection_names() {
            builder.connect(&from, &to);
        }
        let mut sim = builder.build()?;
        // At a wheel's entry or exit its load and the rail under it jump; the other signals do not.
        let discontinuities = events
            .iter()
            .map(|&(i, time)| {
                let names = [
                    format!("bridge.contact[{i}].force"),
                    format!("vehicle.contact[{i}].u"),
                    format!("vehicle.contact[{i}].v"),
                    format!("vehicle.contact[{i}].a"),
                ];
                Discontinuity { time, connections: names.iter().filter_map(|n| sim.connection_into(n)).collect() }
            })
            .collect();
        if std::env::var("VBI_NO_EVENTS").is_err() {
            sim.set_discontinuities(discontinuities)?;
        }
        Ok(sim)
    }

    /// The energy monitor of the wheel–rail contacts: per contact the wheel load (downward positive)
    /// working on the rail velocity (upward positive), so the power into the bridge is −F v. It stops
    /// a run whose interface residual exceeds the work exchanged ([`ENERGY_LIMIT`]).
    pub fn energy_monitor(&self, sim: &System) -> Result<EnergyMonitor> {
        let connection = |to: String| sim.connection_into(&to).with_context(|| format!("no connection into {to}"));
        let bonds = (1..=self.contacts)
            .map(|i| {
                Ok(PowerBond {
                    force: connection(format!("bridge.contact[{i}].force"))?,
                    velocity: connection(format!("vehicle.contact[{i}].v"))?,
                    sign: -1.0,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(EnergyMonitor::new(sim, bonds)?.with_limit(ENERGY_LIMIT))
    }

    /// The plausibility guard of the wheel–rail contacts: a wheel load below zero (the wheel would
    /// leave the rail), the rail under a wheel accelerating faster
    /// than [`RAIL_ACCELERATION_LIMIT`] ([`HHT_RAIL_ACCELERATION_LIMIT`] with HHT-α) or moving faster than [`RAIL_VELOCITY_LIMIT`] means the
    /// coupling became unstable (a real deck stays far below: EN 1990 A2.4.4.2.1 limits its
    /// acceleration to 3.5 m/s² on ballasted track).
    pub fn range_guard(&self, sim: &System) -> Result<RangeGuard> {
        let bounds = (1..=self.contacts)
            .flat_map(|i| [("a", self.rail_acceleration_limit), ("v", RAIL_VELOCITY_LIMIT)].map(move |b| (i, b)))
            .filter_map(|(i, (variable, limit))| {
                sim.connection_into(&format!("vehicle.contact[{i}].{variable}")).map(|c| (c, limit))
            })
            .collect();
        // A wheel load below zero pulls the wheel onto the rail: the wheel has lifted off, which the
        // rigid wheel–rail contact of these models cannot follow (a rough rail, a flat, a step).
        // Only under vehicles (a bare moving force may pull up), and only with gravity (without it, as
        // in a run for superposition, the loads are only their changes).
        let vehicles = self
            .origin
            .as_ref()
            .filter(|(s, _)| s.run.gravity > 0.0)
            .map_or(0, |(s, _)| s.contact_count() - if s.consist().is_some() { 0 } else { s.train.force.len() });
        let floors = (1..=vehicles)
            .filter_map(|i| sim.connection_into(&format!("bridge.contact[{i}].force")))
            .map(|c| (c, 0.0, "the wheel load is negative: the wheel lifts off the rail, which the rigid wheel–rail contact of this model cannot follow (a rail too rough, a flat or a step too sharp for the speed)".to_string()))
            .collect();
        Ok(RangeGuard::new(sim, bounds)?.with_floors(sim, floors)?)
    }

    /// The default recorded columns (DESIGN.md): bridge midspan and quarter deflections, midspan
    /// acceleration, each output point's deflection and acceleration, and per contact the body displacement and acceleration and the wheel load.
    pub fn default_column_names(&self) -> Vec<String> {
        let mut names = vec!["bridge.midspan.u".to_string(), "bridge.quarter.u".into(), "bridge.midspan.a".into()];
        let points = self.origin.as_ref().map_or(0, |(s, _)| s.bridge.points.len());
        for k in 1..=points {
            names.push(format!("bridge.point[{k}].u"));
            names.push(format!("bridge.point[{k}].a"));
        }
        for i in 1..=self.contacts {
            names.push(format!("vehicle.body[{i}].u"));
            names.push(format!("vehicle.body[{i}].a"));
            names.push(format!("vehicle.contact[{i}].force"));
        }
        names
    }

    /// Columns of `sim` from `<instance>.<variable>` names.
    pub fn columns(sim: &System, names: &[String]) -> Result<Vec<Column>> {
        names.iter().map(|n| Column::of(sim, n).with_context(|| format!("recording `{n}`"))).collect()
    }

    /// The system as SSP: both FMUs, a connector per connected variable and per recorded output, and
    /// the connections of [`ScenarioFmus::system`].
    pub fn system_structure(&self, stop_time: f64) -> SystemStructure {
        let sources = ["resources/Vehicle.fmu", "resources/Bridge.fmu"];
        let mut connectors: [Vec<(String, String)>; 2] = [vec![], vec![]];
        let mut connections = Vec::new();
        let split = |n: &str| {
            let (instance, variable) = n.split_once('.').unwrap_or(("", n));
            (NAMES.iter().position(|k| *k == instance).unwrap_or(0), variable.to_string())
        };
        for (from, to) in self.connection_names() {
            let ((a, va), (b, vb)) = (split(&from), split(&to));
            connectors[a].push((va.clone(), "output".into()));
            connectors[b].push((vb.clone(), "input".into()));
            connections.push(SspConnection { from: (NAMES[a].into(), va), to: (NAMES[b].into(), vb) });
        }
        for column in self.default_column_names() {
            let (k, name) = split(&column);
            if !connectors[k].iter().any(|(n, _)| *n == name) {
                connectors[k].push((name, "output".into()));
            }
        }
        let components = (0..2)
            .map(|k| Component {
                name: NAMES[k].into(),
                source: sources[k].into(),
                connectors: connectors[k].clone(),
                parameters: vec![],
            })
            .collect();
        // A scenario's run-in starts the experiment before t = 0.
        // (+ 0.0: no run-in writes 0.0, not −0.0.)
        let start_time = self.origin.as_ref().map_or(0.0, |(s, _)| s.start_time()) + 0.0;
        let step = self.origin.as_ref().map(|(s, _)| s.run.step);
        SystemStructure { name: "vbi".into(), components, connections, stop_time: Some(stop_time), start_time, step }
    }

    /// Writes the system as a .ssp with both FMUs inside.
    pub fn write_ssp(&self, out: &Path, stop_time: f64) -> Result<()> {
        let files = self.archives()?;
        let fmus = [(NAMES[0], files[0].as_path()), (NAMES[1], files[1].as_path())];
        Ok(self.system_structure(stop_time).write_ssp(out, &fmus)?)
    }
}

/// The coupling scheme `[run]` names, for simulators in `names` (Gauss–Seidel: `order` by name, or
/// for a vehicle–bridge pair `first`; otherwise the order of the system).
pub fn scheme_of(run: &Run, names: &[String]) -> Result<Box<dyn CouplingScheme>> {
    let degree = run.extrapolation as usize;
    let explicit = |s: Box<dyn CouplingScheme>| -> Box<dyn CouplingScheme> {
        if run.interface_jacobian { Box::new(InterfaceJacobian::new(s)) } else { s }
    };
    Ok(match run.coupling {
        Coupling::Jacobi => explicit(Box::new(Jacobi { degree })),
        Coupling::GaussSeidel => {
            let order = match &run.order {
                Some(order) => order
                    .iter()
                    .map(|n| {
                        names.iter().position(|k| k == n).with_context(|| {
                            format!("run.order: no component `{n}` (the system has {})", names.join(", "))
                        })
                    })
                    .collect::<Result<Vec<_>>>()?,
                None if names == NAMES => {
                    if run.first == FirstFmu::Vehicle {
                        vec![0, 1]
                    } else {
                        vec![1, 0]
                    }
                }
                None => (0..names.len()).collect(),
            };
            explicit(Box::new(GaussSeidel::new(degree, order)))
        }
        Coupling::Implicit => {
            let accelerator: Box<dyn Accelerator> = match run.acceleration {
                Acceleration::Constant => Box::new(Constant { relaxation: run.relaxation }),
                Acceleration::Aitken => Box::new(Aitken::new(run.relaxation)),
                Acceleration::IqnIls => Box::new(IqnIls::new(run.relaxation, run.reuse)),
            };
            Box::new(Implicit::new(degree, accelerator, run.tolerance, run.max_iterations))
        }
    })
}

/// Makes a fresh system with its energy monitor, as often as a study asks.
pub type SystemFactory = Box<dyn Fn() -> Result<(System, EnergyMonitor)>>;

/// A factory of fresh systems of the scenario, each with its energy monitor (for studies that run
/// many schemes and steps on the same FMUs).
pub fn system_factory(scenario: &Scenario) -> Result<SystemFactory> {
    let fmus = ScenarioFmus::new(scenario)?;
    Ok(Box::new(move || {
        let sim = fmus.system(false)?;
        let energy = fmus.energy_monitor(&sim)?;
        Ok((sim, energy))
    }))
}
