//! The Vehicle FMU: variable table and FMI glue around the train's linear units.

use serde::{Deserialize, Serialize};
use vbi_fmi2::{DefaultExperiment, Model, Variable};
use vbi_scenario::{Scenario, UnsprungSide};

use crate::step::{UnitGenerator, UnitStep};
use crate::train::{UnitSpec, units};
use crate::unit::{LinearUnit, Matrices};

/// The most sub-steps an odd step goes by the generator (a stiffer unit or a longer step builds its
/// matrix exponential instead, whose cost grows only with the logarithm).
const MAX_GENERATOR_PARTS: f64 = 64.0;

/// A unit with its state.
#[derive(Clone, Serialize, Deserialize)]
struct Unit {
    spec: UnitSpec,
    built: LinearUnit,
    /// The unsprung mass at each of its contacts, kg, also where the Bridge FMU carries it: the
    /// profile's part of the rail acceleration moves it in every partition.
    unsprung: Vec<f64>,
    /// (x, ẋ).
    z: Vec<f64>,
    #[serde(skip)]
    step: Option<(f64, UnitStep)>,
    /// The last other step size (a step cut short at a discontinuity) and how many times in a row
    /// it was taken: such steps go by the generator, so that the regular step's matrices are kept;
    /// taken three times in a row, it becomes the regular step.
    #[serde(skip)]
    odd: Option<(f64, usize)>,
    #[serde(skip)]
    generator: Option<UnitGenerator>,
    /// Inputs of the step and scratch space (no allocation per step).
    #[serde(skip)]
    inputs: Vec<f64>,
    #[serde(skip)]
    scratch: Vec<f64>,
}

/// Outputs per contact (force, body u, body a) and per coach (u, a, pitch), computed together from
/// the current state and inputs until either changes; with scratch space, so that nothing is
/// allocated per step.
#[derive(Clone, Default)]
struct Outputs {
    valid: bool,
    per_contact: Vec<[f64; 3]>,
    per_coach: Vec<[f64; 3]>,
    rail: Vec<(f64, f64)>,
    acceleration: Vec<f64>,
    /// The rail's profile under each contact: height, and its first and second time derivatives.
    profile: Vec<[f64; 3]>,
}

/// What a value reference means.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
enum Slot {
    Speed,
    Gravity,
    UnitParameter(usize, usize),
    RailU(usize),
    RailV(usize),
    RailA(usize),
    X(usize),
    Force(usize),
    BodyU(usize),
    BodyA(usize),
    CoachU(usize),
    CoachA(usize),
    CoachPitch(usize),
    Energy,
    Start,
    TrackSeed,
    TrackScale,
    TrackSpan,
}

/// The vehicle FMU's model.
#[derive(Clone, Serialize, Deserialize)]
pub struct VehicleFmu {
    speed: f64,
    /// Position of the front (offset 0) at t = 0, m.
    start: f64,
    gravity: f64,
    offsets: Vec<f64>,
    units: Vec<Unit>,
    /// Unit and local index of each contact.
    owner: Vec<(usize, usize)>,
    /// Units that are coaches, by coach index.
    coaches: Vec<usize>,
    slots: Vec<Slot>,
    time: f64,
    experiment: (f64, f64, f64),
    /// Rail inputs (u, v, a) per contact, and the derivatives of u and v set for the next step.
    rail: Vec<[f64; 3]>,
    rail_rates: Vec<[f64; 4]>,
    /// The derivatives of the rail acceleration set for the next step: it enters only the wheel load
    /// (the unsprung mass follows the rail), which after the step holds it moved on by them.
    #[serde(default)]
    acceleration_rates: Vec<[f64; 2]>,
    /// Whether the wheel loads include the unsprung masses' inertia m ẅ (`[run] unsprung =
    /// "vehicle"`); otherwise the Bridge FMU carries it and the rail accelerations are not used.
    #[serde(default = "yes")]
    inertia_here: bool,
    #[serde(skip)]
    outputs: Outputs,
    /// What the contacts ride on besides the bridge ([`crate::rail`]).
    track: crate::rail::TrackState,
}

fn yes() -> bool {
    true
}

impl VehicleFmu {
    /// Unit `u` built again for its current parameters, its step operators dropped.
    fn rebuild(&mut self, u: usize) {
        let built = self.build(&self.units[u].spec);
        let unsprung = self.units[u].spec.build(self.gravity).contacts.iter().map(|c| c.unsprung_mass).collect();
        let unit = &mut self.units[u];
        (unit.built, unit.unsprung, unit.step, unit.odd, unit.generator) = (built, unsprung, None, None, None);
    }

    /// The unit for the current parameters, with the unsprung masses' inertia where it is carried.
    fn build(&self, spec: &UnitSpec) -> LinearUnit {
        let mut built = spec.build(self.gravity);
        if !self.inertia_here {
            built.contacts.iter_mut().for_each(|c| c.unsprung_mass = 0.0);
        }
        built
    }
}

const PER_CONTACT: [fn(usize) -> Slot; 7] =
    [Slot::RailU, Slot::RailV, Slot::RailA, Slot::X, Slot::Force, Slot::BodyU, Slot::BodyA];

impl VehicleFmu {
    /// All outputs at once: per unit one evaluation of the accelerations and of its contact forces.
    fn outputs(&mut self) -> &Outputs {
        if !self.outputs.valid {
            let mut profile = std::mem::take(&mut self.outputs.profile);
            profile.clear();
            for c in 0..self.offsets.len() {
                let x = self.position(c);
                profile.push(self.track.under(c + 1, x, self.speed));
            }
            let o = &mut self.outputs;
            o.profile = profile;
            o.per_contact.resize(self.offsets.len(), [0.0; 3]);
            o.per_coach.resize(self.coaches.len(), [0.0; 3]);
            for (k, unit) in self.units.iter().enumerate() {
                o.rail.clear();
                o.rail.extend(
                    unit.spec
                        .contacts
                        .iter()
                        .map(|&c| (self.rail[c][0] + o.profile[c][0], self.rail[c][1] + o.profile[c][1])),
                );
                let n = unit.built.dofs();
                let (x, xd) = unit.z.split_at(n);
                unit.built.accelerations(x, xd, &o.rail, &mut o.acceleration);
                for (local, &c) in unit.spec.contacts.iter().enumerate() {
                    let force = unit.built.contact_force(local, x, xd, &o.rail, self.rail[c][2])
                        + unit.unsprung[local] * o.profile[c][2];
                    let (u, a) = match &unit.built.contacts[local].body {
                        Some(p) => (LinearUnit::point(p, x), LinearUnit::point(p, &o.acceleration)),
                        None => (0.0, 0.0),
                    };
                    o.per_contact[c] = [force, u, a];
                }
                if let Some(j) = self.coaches.iter().position(|&u| u == k) {
                    o.per_coach[j] = [x[0], o.acceleration[0], x[1]];
                }
            }
            o.valid = true;
        }
        &self.outputs
    }
}

impl VehicleFmu {
    /// The train's mechanical energy at the current state and rail inputs, J: per unit
    /// [`LinearUnit::energy`] (x from static equilibrium, so gravity on the sprung dofs cancels with
    /// the springs' preload), and per contact the potential W r of its static load W on the rail
    /// (r upward, the profile included), less the work the rail's profile has done on the train.
    /// Coupled to a bridge that outputs its own energy, the sum changes only by the work of the
    /// coupling's interface residual and of what keeps the train at its speed.
    fn energy(&mut self) -> f64 {
        let profile: Vec<[f64; 3]> = self.outputs().profile.clone();
        let mut total = -self.track.work;
        for unit in &self.units {
            let rail: Vec<(f64, f64)> = unit
                .spec
                .contacts
                .iter()
                .map(|&c| (self.rail[c][0] + profile[c][0], self.rail[c][1] + profile[c][1]))
                .collect();
            let (x, xd) = unit.z.split_at(unit.built.dofs());
            total += unit.built.energy(x, xd, &rail);
            total +=
                unit.built.contacts.iter().zip(&rail).map(|(support, (r, _))| support.static_load * r).sum::<f64>();
        }
        total
    }
}

impl Model for VehicleFmu {
    const IDENTIFIER: &'static str = "Vehicle";
    // Unchanged since before the rail's profile and the coaches on axles, so that the FMUs of earlier
    // scenarios keep their bytes; the variables' descriptions say what a track adds.
    const DESCRIPTION: &'static str = "Railway vehicle: 1-DOF sprung masses, 2-DOF bogies or full coaches (Komen 2016, App. C.3), exact steps for polynomial rail inputs";

    fn structure_of(config: &str) -> String {
        Scenario::structure_of(config)
    }

    fn from_config(config: &str) -> Result<Self, String> {
        let s = Scenario::parse(config, "config.toml").map_err(|e| e.to_string())?;
        let (specs, offsets) = units(&s)?;
        let g = s.run.gravity;
        let mut owner = vec![(0, 0); offsets.len()];
        let mut coaches = Vec::new();
        let units: Vec<Unit> = specs
            .into_iter()
            .enumerate()
            .map(|(k, spec)| {
                for (local, &c) in spec.contacts.iter().enumerate() {
                    owner[c] = (k, local);
                }
                if spec.coach.is_some() {
                    coaches.push(k);
                }
                let built = spec.build(g);
                let z = vec![0.0; 2 * built.dofs()];
                let unsprung = vec![];
                Unit {
                    spec,
                    built,
                    unsprung,
                    z,
                    step: None,
                    odd: None,
                    generator: None,
                    inputs: vec![],
                    scratch: vec![],
                }
            })
            .collect();
        let n = offsets.len();
        let mut fmu = VehicleFmu {
            speed: s.train.speed_ms(),
            start: 0.0,
            gravity: g,
            offsets,
            units,
            owner,
            coaches,
            slots: vec![],
            time: 0.0,
            experiment: (s.start_time(), s.end_time(), s.run.step),
            rail: vec![[0.0; 3]; n],
            rail_rates: vec![[0.0; 4]; n],
            acceleration_rates: vec![[0.0; 2]; n],
            inertia_here: s.run.unsprung == UnsprungSide::Vehicle,
            outputs: Outputs::default(),
            track: crate::rail::TrackState::new(s.track.clone(), s.bridge.span().unwrap_or(0.0)),
        };
        fmu.slots = fmu.variable_slots();
        (0..fmu.units.len()).for_each(|u| fmu.rebuild(u));
        Ok(fmu)
    }

    fn variables(&self) -> Vec<Variable> {
        let mut v = vec![
            Variable::parameter("speed", self.speed, "m/s", "train speed (constant)"),
            Variable::parameter("gravity", self.gravity, "m/s2", "gravitational acceleration"),
        ];
        for u in &self.units {
            for ((name, unit), value) in u.spec.parameter_names().into_iter().zip(&u.spec.parameters) {
                v.push(Variable::parameter(name, *value, unit, "vehicle parameter (thesis Table C.3)"));
            }
        }
        let first_contact = v.len();
        let index = |c: usize, k: usize| first_contact + 7 * c + k;
        for c in 0..self.offsets.len() {
            let i = c + 1;
            let (unit, local) = self.owner[c];
            let built = &self.units[unit].built;
            let rails: Vec<usize> = self.units[unit].spec.contacts.clone();
            // A body point depends directly on the rail if a rail link acts on one of its dofs.
            let m = built.matrices();
            let body_feedthrough: Vec<usize> = match &built.contacts[local].body {
                Some(point) => rails
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| point.iter().any(|(d, _)| rail_coupled(&m, *d, *j)))
                    .flat_map(|(_, &rc)| [index(rc, 0), index(rc, 1)])
                    .collect(),
                None => vec![],
            };
            v.push(Variable::input(
                format!("contact[{i}].u"),
                0.0,
                "m",
                format!("rail displacement under contact {i}"),
            ));
            v.push(Variable::input(
                format!("contact[{i}].v"),
                0.0,
                "m/s",
                format!("total time derivative of the rail displacement under contact {i}"),
            ));
            v.push(Variable::input(
                format!("contact[{i}].a"),
                0.0,
                "m/s2",
                if self.inertia_here {
                    format!("rail acceleration under contact {i} (for the unsprung mass)")
                } else {
                    format!("rail acceleration under contact {i}: not used, the Bridge FMU carries the unsprung mass")
                },
            ));
            v.push(Variable::output(
                format!("contact[{i}].x"),
                "m",
                format!("position of contact {i}: start + speed * t - offset ({} m)", self.offsets[c]),
                vec![],
            ));
            v.push(Variable::output(
                format!("contact[{i}].force"),
                "N",
                if self.inertia_here {
                    format!("wheel load of contact {i} on the rail, downward positive (static load at rest)")
                } else {
                    format!("wheel load of contact {i} on the rail, downward positive (static load at rest), less the unsprung mass's inertia, which the Bridge FMU adds")
                },
                if self.inertia_here { vec![index(c, 0), index(c, 1), index(c, 2)] } else { vec![index(c, 0), index(c, 1)] },
            ));
            v.push(Variable::output(
                format!("body[{i}].u"),
                "m",
                format!("car body displacement above contact {i} (0 for a bare force)"),
                vec![],
            ));
            v.push(Variable::output(
                format!("body[{i}].a"),
                "m/s2",
                format!("car body acceleration above contact {i}"),
                body_feedthrough,
            ));
        }
        for j in 0..self.coaches.len() {
            let i = j + 1;
            v.push(Variable::output(
                format!("coach[{i}].u"),
                "m",
                format!("bounce of coach {i}'s body centre"),
                vec![],
            ));
            v.push(Variable::output(
                format!("coach[{i}].a"),
                "m/s2",
                format!("bounce acceleration of coach {i}"),
                vec![],
            ));
            v.push(Variable::output(
                format!("coach[{i}].pitch"),
                "rad",
                format!("pitch of coach {i}, front up positive"),
                vec![],
            ));
        }
        let rails: Vec<usize> = (0..self.offsets.len()).flat_map(|c| [index(c, 0), index(c, 1)]).collect();
        let energy = if self.track.track.is_some() {
            "mechanical energy: kinetic and suspension strain energy from static equilibrium on rigid track, the wheelsets' kinetic energy where this FMU carries them, and the potential of the static wheel loads on the rails, the track's profile included, less the work the profile has done on the train"
        } else {
            "mechanical energy: kinetic and suspension strain energy from static equilibrium on rigid track, the wheelsets' kinetic energy where this FMU carries them, and the potential of the static wheel loads on the rails"
        };
        v.push(Variable::output("energy", "J", energy, rails));
        v.push(Variable::parameter("start", self.start, "m", "position of the front (offset 0) at t = 0"));
        if let Some(track) = &self.track.track {
            v.push(Variable::parameter(
                "track.seed",
                track.seed as f64,
                "",
                "seed of the random rail (an integer, 0 to 2^53)",
            ));
            v.push(Variable::parameter("track.scale", track.scale, "", "factor on the random rail's amplitudes"));
            v.push(Variable::parameter(
                "track.span",
                self.track.span,
                "m",
                "where the bridge ends (the exit's transition lies beyond)",
            ));
        }
        v
    }

    fn default_experiment(&self) -> DefaultExperiment {
        DefaultExperiment { start: self.experiment.0, stop: self.experiment.1, step: self.experiment.2 }
    }

    fn get_real(&mut self, vr: usize) -> f64 {
        match self.slots[vr] {
            Slot::Speed => self.speed,
            Slot::Gravity => self.gravity,
            Slot::UnitParameter(u, k) => self.units[u].spec.parameters[k],
            Slot::RailU(c) => self.rail[c][0],
            Slot::RailV(c) => self.rail[c][1],
            Slot::RailA(c) => self.rail[c][2],
            Slot::X(c) => self.position(c),
            Slot::Force(c) => self.outputs().per_contact[c][0],
            Slot::BodyU(c) => self.outputs().per_contact[c][1],
            Slot::BodyA(c) => self.outputs().per_contact[c][2],
            Slot::CoachU(j) => self.outputs().per_coach[j][0],
            Slot::CoachA(j) => self.outputs().per_coach[j][1],
            Slot::CoachPitch(j) => self.outputs().per_coach[j][2],
            Slot::Energy => self.energy(),
            Slot::Start => self.start,
            Slot::TrackSeed => self.track.seed_parameter(),
            Slot::TrackScale => self.track.track.as_ref().map_or(0.0, |t| t.scale),
            Slot::TrackSpan => self.track.span,
        }
    }

    fn set_real(&mut self, vr: usize, value: f64) {
        self.outputs.valid = false;
        match self.slots[vr] {
            Slot::Speed => self.speed = value,
            Slot::Start => self.start = value,
            // A unit's equations follow its parameters at once: the outputs a master reads in
            // initialization mode are those of the values it has set.
            Slot::Gravity => {
                self.gravity = value;
                (0..self.units.len()).for_each(|u| self.rebuild(u));
            }
            Slot::UnitParameter(u, k) => {
                self.units[u].spec.parameters[k] = value;
                self.rebuild(u);
            }
            Slot::RailU(c) => self.rail[c][0] = value,
            Slot::RailV(c) => self.rail[c][1] = value,
            Slot::RailA(c) => self.rail[c][2] = value,
            // Checked when the rail is built (at initialization at the latest).
            Slot::TrackSeed => self.track.set_seed(value),
            Slot::TrackScale => {
                if let Some(t) = &mut self.track.track {
                    t.scale = value;
                }
            }
            Slot::TrackSpan => self.track.span = value,
            _ => unreachable!("the layer refuses to set outputs"),
        }
    }

    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;

    /// The wheel loads and body motions are linear in the rail displacement, velocity and
    /// acceleration (thesis App. C.3: linear suspensions, unsprung masses following the rail); the
    /// energy is quadratic.
    fn affine_in(&self, output: usize, input: usize) -> bool {
        self.slots[output] != Slot::Energy
            && matches!(self.slots[input], Slot::RailU(_) | Slot::RailV(_) | Slot::RailA(_))
    }

    fn set_input_derivative(&mut self, vr: usize, order: usize, value: f64) -> Result<(), String> {
        match self.slots[vr] {
            Slot::RailU(c) => self.rail_rates[c][order - 1] = value,
            Slot::RailV(c) => self.rail_rates[c][1 + order] = value,
            // The rail acceleration only enters the wheel load: moved on over the step by these.
            Slot::RailA(c) => self.acceleration_rates[c][order - 1] = value,
            _ => unreachable!("the layer accepts derivatives of inputs only"),
        }
        Ok(())
    }

    fn fits(&self, saved: &Self) -> Result<(), String> {
        if saved.slots != self.slots
            || saved.owner != self.owner
            || saved.coaches != self.coaches
            || saved.inertia_here != self.inertia_here
        {
            return Err("its variables, contacts, coaches or partition are not this train's".into());
        }
        let n = self.offsets.len();
        let sizes = [saved.offsets.len(), saved.rail.len(), saved.rail_rates.len(), saved.acceleration_rates.len()];
        if sizes.iter().any(|&s| s != n) || saved.units.len() != self.units.len() {
            return Err(format!(
                "its contacts or units are not this train's {n} contacts and {} units",
                self.units.len()
            ));
        }
        for (k, (ours, theirs)) in self.units.iter().zip(&saved.units).enumerate() {
            let same = theirs.spec.kind == ours.spec.kind
                && theirs.spec.coach == ours.spec.coach
                && theirs.spec.contacts == ours.spec.contacts
                && theirs.spec.parameters.len() == ours.spec.parameters.len()
                && theirs.z.len() == ours.z.len();
            if !same {
                return Err(format!("unit {} is not this train's", k + 1));
            }
            theirs.spec.validate().map_err(|e| format!("unit {}: {e}", k + 1))?;
            if theirs.built != saved.build(&theirs.spec) {
                return Err(format!("unit {}'s equations are not those of its parameters", k + 1));
            }
            let unsprung: Vec<f64> =
                theirs.spec.build(saved.gravity).contacts.iter().map(|c| c.unsprung_mass).collect();
            if theirs.unsprung != unsprung {
                return Err(format!("unit {}'s unsprung masses are not those of its parameters", k + 1));
            }
        }
        let values = saved.offsets.iter().chain(saved.rail.iter().flatten()).chain(saved.rail_rates.iter().flatten());
        let values =
            values.chain(saved.acceleration_rates.iter().flatten()).chain(saved.units.iter().flat_map(|u| &u.z));
        if values.chain([&saved.speed, &saved.start, &saved.gravity, &saved.time]).any(|v| !v.is_finite()) {
            return Err("a value in it is not a finite number".into());
        }
        if saved.speed < 0.0 || saved.gravity < 0.0 {
            return Err("its speed or gravity is negative".into());
        }
        self.track.fits(&saved.track)
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        self.outputs.valid = false;
        if self.speed < 0.0 {
            return Err(format!("parameter `speed` must be >= 0, got {}", self.speed));
        }
        if self.gravity < 0.0 {
            return Err(format!("parameter `gravity` must be >= 0, got {}", self.gravity));
        }
        if !(self.start.is_finite() && self.start.abs() <= 1e7) {
            return Err(format!(
                "parameter `start` must be a position within 10 000 km of the bridge, got {}",
                self.start
            ));
        }
        for k in 0..self.units.len() {
            self.units[k].spec.validate()?;
            self.rebuild(k);
        }
        self.track.prepare()?;
        self.track.work = 0.0;
        self.check_geometry()?;
        if self.track.active() {
            self.settle();
        }
        Ok(())
    }

    fn setup_experiment(&mut self, start: f64) {
        self.time = start;
    }

    fn keep_configuration(&self, restored: &mut Self) {
        self.track.keep(&mut restored.track);
    }

    fn do_step(&mut self, time: f64, h: f64) -> Result<(), String> {
        // The rail's inputs within their physical ranges (vbi_scenario::MAX_RAIL_INPUT).
        for (c, rail) in self.rail.iter().enumerate() {
            for (d, (value, most)) in rail.iter().zip(vbi_scenario::MAX_RAIL_INPUT).enumerate() {
                if !(value.is_finite() && value.abs() <= most) {
                    let (name, unit) = [("u", "m"), ("v", "m/s"), ("a", "m/s²")][d];
                    return Err(format!(
                        "contact[{}].{name} = {value:e} {unit} is beyond any rail's (at most {most:e} {unit})",
                        c + 1
                    ));
                }
            }
        }
        self.time = time;
        let active = self.track.active();
        if active {
            self.track.ensure()?;
        }
        // The profile's power F ṙ at the step's start, for its work over the step.
        let power_before = if active { self.profile_power() } else { 0.0 };
        let profiles: Vec<[[f64; 3]; 2]> = (0..self.offsets.len())
            .map(|c| {
                let x = self.position(c);
                self.track.over_step(c + 1, x, self.speed, h)
            })
            .collect();
        self.outputs.valid = false;
        let (rail, rates) = (&self.rail, &self.rail_rates);
        for (k, unit) in self.units.iter_mut().enumerate() {
            if unit.built.dofs() == 0 {
                continue;
            }
            // Step sizes equal up to rounding (a master's t_{k+1} − t_k) reuse the exact step.
            let regular = unit.step.as_ref().is_some_and(|(step, _)| vbi_fmi2::same_step(*step, h, time));
            let mut by_generator = false;
            if regular {
                unit.odd = None;
            } else {
                let taken = match unit.odd {
                    Some((step, taken)) if vbi_fmi2::same_step(step, h, time) => taken + 1,
                    _ => 1,
                };
                if taken >= 3 || unit.step.is_none() {
                    unit.step = Some((h, UnitStep::new(&unit.built.matrices(), h)));
                    unit.odd = None;
                } else {
                    unit.odd = Some((h, taken));
                    by_generator = true;
                }
            }
            unit.inputs.resize(6 * unit.spec.contacts.len(), 0.0);
            // [r, ṙ] and their first and second derivatives as the master gave them (0 if not given:
            // the inputs are then held over the step).
            let nc = unit.spec.contacts.len();
            for (j, &c) in unit.spec.contacts.iter().enumerate() {
                let [u0, v0, _] = rail[c];
                let [u1, u2, v1, v2] = rates[c];
                let [[p0, p1, p2], [q0, q1, q2]] = profiles[c];
                let w = &mut unit.inputs;
                (w[j], w[nc + j], w[2 * nc + j], w[3 * nc + j], w[4 * nc + j], w[5 * nc + j]) =
                    (u0 + p0, v0 + q0, u1 + p1, v1 + q1, u2 + p2, v2 + q2);
            }
            if by_generator {
                let built = &unit.built;
                let generator = unit.generator.get_or_insert_with(|| UnitGenerator::new(&built.matrices()));
                if generator.parts(h) <= MAX_GENERATOR_PARTS {
                    generator.advance(&mut unit.z, &unit.inputs, h, &mut unit.scratch);
                } else {
                    unit.scratch.resize(unit.z.len(), 0.0);
                    UnitStep::new(&built.matrices(), h).apply(&mut unit.z, &unit.inputs, &mut unit.scratch);
                }
            } else if let Some((_, step)) = &unit.step {
                unit.scratch.resize(unit.z.len(), 0.0);
                step.apply(&mut unit.z, &unit.inputs, &mut unit.scratch);
            }
            if unit.z.iter().any(|v| !v.is_finite()) {
                return Err(format!("the state of unit {} is no longer finite", k + 1));
            }
        }
        // Rail inputs move on by their derivatives; the master overwrites them with its own values.
        for (rail, rates) in self.rail.iter_mut().zip(&mut self.acceleration_rates) {
            let [a1, a2] = *rates;
            rail[2] += h * a1 + 0.5 * h * h * a2;
            *rates = [0.0; 2];
        }
        for (rail, rates) in self.rail.iter_mut().zip(&mut self.rail_rates) {
            let [u1, u2, v1, v2] = *rates;
            rail[0] += h * u1 + 0.5 * h * h * u2;
            rail[1] += h * v1 + 0.5 * h * h * v2;
            *rates = [0.0; 4];
        }
        self.time = time + h;
        if active {
            self.track.work += 0.5 * h * (power_before + self.profile_power());
        }
        Ok(())
    }
}

/// Whether dof `d` is linked to the rail of local contact `j`.
fn rail_coupled(m: &Matrices, d: usize, j: usize) -> bool {
    m.rail_stiffness[(d, j)] != 0.0 || m.rail_damping[(d, j)] != 0.0
}

impl VehicleFmu {
    fn variable_slots(&self) -> Vec<Slot> {
        let mut slots = vec![Slot::Speed, Slot::Gravity];
        for (u, unit) in self.units.iter().enumerate() {
            slots.extend((0..unit.spec.parameters.len()).map(|k| Slot::UnitParameter(u, k)));
        }
        for c in 0..self.offsets.len() {
            slots.extend(PER_CONTACT.iter().map(|f| f(c)));
        }
        for j in 0..self.coaches.len() {
            slots.extend([Slot::CoachU(j), Slot::CoachA(j), Slot::CoachPitch(j)]);
        }
        slots.extend([Slot::Energy, Slot::Start]);
        if self.track.track.is_some() {
            slots.extend([Slot::TrackSeed, Slot::TrackScale, Slot::TrackSpan]);
        }
        slots
    }

    /// The geometry of the coaches' parameters against the contacts' offsets, which the structure
    /// fixes: twice `half_bogie_distance` (and `half_wheelbase`) must be the distance between the
    /// contacts it stands for.
    fn check_geometry(&self) -> Result<(), String> {
        for unit in &self.units {
            let (p, c) = (&unit.spec.parameters, &unit.spec.contacts);
            let gap = |a: usize, b: usize| self.offsets[c[b]] - self.offsets[c[a]];
            let lengths: Vec<(usize, f64)> = match unit.spec.kind {
                crate::train::Kind::Coach => vec![(2, gap(0, 1))],
                crate::train::Kind::CoachAxles => vec![(2, gap(0, 2)), (3, gap(0, 1))],
                _ => vec![],
            };
            for (k, length) in lengths {
                if (2.0 * p[k] - length).abs() > 1e-9 * length.abs().max(1.0) {
                    let (name, _) = &unit.spec.parameter_names()[k];
                    return Err(format!(
                        "parameter `{name}` is {}, but the contacts it stands for are {length} m apart (twice it): the distances between contacts are the FMU's structure; make another FMU for another geometry",
                        p[k]
                    ));
                }
            }
        }
        Ok(())
    }

    /// Where contact c is, m.
    fn position(&self, c: usize) -> f64 {
        self.start + self.speed * self.time - self.offsets[c]
    }

    /// The power of the wheel loads on the rail's profile, W: Σ F ṙ_profile (a wheel load F, downward
    /// on the rail, pushes the train up by as much).
    fn profile_power(&mut self) -> f64 {
        let o = self.outputs();
        o.per_contact.iter().zip(&o.profile).map(|(f, p)| f[0] * p[1]).sum()
    }

    /// Each unit at rest in its static equilibrium on the rail under it (K x = K_r r), so that a
    /// train that starts on a rough rail or a settled embankment starts without a jolt.
    fn settle(&mut self) {
        for k in 0..self.units.len() {
            let contacts = self.units[k].spec.contacts.clone();
            let r: Vec<f64> = contacts
                .iter()
                .map(|&c| {
                    let x = self.position(c);
                    self.rail[c][0] + self.track.under(c + 1, x, self.speed)[0]
                })
                .collect();
            let unit = &mut self.units[k];
            let n = unit.built.dofs();
            if n == 0 {
                continue;
            }
            let m = unit.built.matrices();
            let load = &m.rail_stiffness * nalgebra::DVector::from_vec(r);
            if let Some(x) = m.stiffness.clone().lu().solve(&load) {
                unit.z[..n].copy_from_slice(x.as_slice());
                unit.z[n..].iter_mut().for_each(|v| *v = 0.0);
            }
        }
        self.outputs.valid = false;
    }
}
