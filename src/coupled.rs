//! A scenario as a coupled system: its two FMUs prepared (from the cache) and opened, their
//! instances joined by the wheel–rail connections, the energy monitor's power bonds, the recorded
//! columns, the coupling scheme `[run]` names, and the system as SSP for other tools.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use vbi_cosim::acceleration::{Accelerator, Aitken, Constant, IqnIls};
use vbi_cosim::observer::{Column, EnergyMonitor, PowerBond, RangeGuard};
use vbi_cosim::scheme::{CouplingScheme, GaussSeidel, Implicit, InterfaceJacobian, Jacobi};
use vbi_cosim::ssp::{Component, SspConnection, SystemStructure};
use vbi_cosim::{Discontinuity, Fmu, Instance, Simulator, System};
use vbi_scenario::{Acceleration, Coupling, FirstFmu, Run, Scenario, UnsprungSide};

use crate::package::{fmu_libraries, prepared};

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

/// The configuration handed to both FMUs: the parsed scenario written out again, so that what the
/// FMUs read is what the master runs (with any `--step`/`--end` already applied).
pub fn fmu_config(scenario: &Scenario) -> Result<String> {
    toml::to_string(scenario).context("cannot write the scenario for the FMUs")
}

/// The two FMUs of a scenario, opened.
pub struct ScenarioFmus {
    /// Vehicle.fmu.
    pub vehicle: Fmu,
    /// Bridge.fmu.
    pub bridge: Fmu,
    /// Wheel–rail contacts.
    pub contacts: usize,
    /// The .fmu files (vehicle, bridge).
    pub files: [PathBuf; 2],
    /// Whether the rail accelerations are connected to the vehicle (it carries the unsprung masses;
    /// FMUs opened from files are connected so, and a vehicle that does not use them declares so).
    pub connect_accelerations: bool,
    /// When each contact enters and leaves the span ([`wheel_events`]).
    pub events: Vec<(usize, f64)>,
    /// The range guard's rail acceleration limit, m/s².
    pub rail_acceleration_limit: f64,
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
    /// The FMUs for the scenario, prepared in the FMU cache (packaged only the first time a
    /// configuration is seen) and opened from their unpacked folders.
    pub fn new(scenario: &Scenario) -> Result<Self> {
        let config = fmu_config(scenario)?;
        let mut opened = Vec::new();
        for (identifier, library) in fmu_libraries()? {
            let p = prepared(&identifier, &library, &config)?;
            opened.push((Fmu::open_unpacked(&p.dir)?, p.archive));
        }
        let (bridge, bridge_file) = opened.pop().context("Bridge.fmu")?;
        let (vehicle, vehicle_file) = opened.pop().context("Vehicle.fmu")?;
        Ok(ScenarioFmus {
            vehicle,
            bridge,
            contacts: scenario.contact_count(),
            files: [vehicle_file, bridge_file],
            connect_accelerations: scenario.run.unsprung == UnsprungSide::Vehicle,
            events: wheel_events(scenario),
            rail_acceleration_limit: match scenario.bridge.integrator {
                vbi_scenario::Integrator::Hht => HHT_RAIL_ACCELERATION_LIMIT,
                vbi_scenario::Integrator::Modal => RAIL_ACCELERATION_LIMIT,
            },
        })
    }

    /// Opens given FMU files (for tests and for FMUs made elsewhere) for a scenario's contacts.
    pub fn from_files(vehicle: &Path, bridge: &Path, contacts: usize) -> Result<Self> {
        Ok(ScenarioFmus {
            vehicle: Fmu::open(vehicle)?,
            bridge: Fmu::open(bridge)?,
            contacts,
            files: [vehicle.to_path_buf(), bridge.to_path_buf()],
            connect_accelerations: true,
            events: vec![],
            rail_acceleration_limit: RAIL_ACCELERATION_LIMIT,
        })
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

    /// Fresh instances joined by the connections; `echo` prints every FMU log message.
    pub fn system(&self, echo: bool) -> Result<System> {
        self.system_with(echo, &self.events, None)
    }

    /// Fresh instances joined by the connections, with no wheel entries or exits marked (for runs in
    /// which the train does not move the way the scenario says, such as a train standing).
    pub fn system_without_events(&self, echo: bool) -> Result<System> {
        self.system_with(echo, &[], None)
    }

    /// Fresh instances for `scenario`, which differs from the FMUs' own at most in the train's speed
    /// (a study over speeds): the speed reaches both FMUs as their `speed` parameter, and the wheels'
    /// entries and exits are those of that speed.
    pub fn system_for(&self, scenario: &Scenario, echo: bool) -> Result<System> {
        self.system_with(echo, &wheel_events(scenario), Some(scenario.train.speed_ms()))
    }

    fn system_with(&self, echo: bool, events: &[(usize, f64)], speed: Option<f64>) -> Result<System> {
        let mut builder = System::builder();
        for (fmu, name) in [(&self.vehicle, NAMES[0]), (&self.bridge, NAMES[1])] {
            let mut instance = Instance::new(fmu, name, echo)?;
            if let Some(v) = speed {
                let vr = fmu.description.variable("speed")?.value_reference;
                instance.set_real(&[vr], &[v])?;
            }
            builder.add(instance);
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

    /// The plausibility guard of the wheel–rail contacts: the rail under a wheel accelerating faster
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
        Ok(RangeGuard::new(sim, bounds)?)
    }

    /// The default recorded columns (DESIGN.md): bridge midspan and quarter deflections, midspan
    /// acceleration, and per contact the body displacement and acceleration and the wheel load.
    pub fn default_column_names(&self) -> Vec<String> {
        let mut names = vec!["bridge.midspan.u".to_string(), "bridge.quarter.u".into(), "bridge.midspan.a".into()];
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
        SystemStructure { name: "vbi".into(), components, connections, stop_time: Some(stop_time) }
    }

    /// Writes the system as a .ssp with both FMUs inside.
    pub fn write_ssp(&self, out: &Path, stop_time: f64) -> Result<()> {
        let fmus = [(NAMES[0], self.files[0].as_path()), (NAMES[1], self.files[1].as_path())];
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

/// A factory of fresh systems of the scenario, each with its energy monitor (for studies that run
/// many schemes and steps on the same FMUs).
pub fn system_factory(scenario: &Scenario) -> Result<vbi_verification::cosim_convergence::SystemFactory> {
    let fmus = ScenarioFmus::new(scenario)?;
    Ok(Box::new(move || {
        let sim = fmus.system(false)?;
        let energy = fmus.energy_monitor(&sim)?;
        Ok((sim, energy))
    }))
}
