//! The Bridge FMU: variable table and FMI glue around [`ModalBeam`] (DESIGN.md, "FMU variables").

use serde::{Deserialize, Serialize};
use vbi_fmi2::{DefaultExperiment, Model, Variability, Variable};
use vbi_scenario::{BridgeModel, Integrator, Scenario, UnsprungSide};
use vbi_structure::arch::{Arch, Kept};
use vbi_structure::beam::{ContactLoad, ModalBeam, Rail, RailScratch, StepCache};
use vbi_structure::direct::DirectBridge;
use vbi_structure::rails::RailResponse;

const PARAMETERS: usize = 5;
const PER_CONTACT: usize = 5;
/// How far a contact's position may stray over a step from the constant speed the bridge assumes,
/// m: the master's second derivative of the positions, ½ |ẍ| h², is rounding noise below it (its
/// divided differences of positions tens of metres large over sub-steps of microseconds give up to
/// 0.1 m/s²), a real acceleration above it.
const MAX_POSITION_CURVATURE: f64 = 1e-9;

/// What a value reference means.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Slot {
    Parameter(usize),
    X(usize),
    Force(usize),
    U(usize),
    V(usize),
    A(usize),
    MidspanU,
    QuarterU,
    MidspanA,
    Unsprung(usize),
    Energy,
    PointU(usize),
    PointA(usize),
}

/// The bridge FMU's model.
#[derive(Clone, Serialize, Deserialize)]
pub struct BridgeFmu {
    beam: ModalBeam,
    /// Which bridge.
    kind: Kind,
    contacts: usize,
    experiment: (f64, f64, f64),
    /// Speed of the contacts when no input derivative gives it, m/s.
    train_speed: f64,
    /// Unsprung mass riding on the rail at each contact, kg (0 when the vehicle carries it).
    #[serde(default)]
    unsprung: Vec<f64>,
    /// Inputs at the current communication point.
    x: Vec<f64>,
    force: Vec<f64>,
    /// Input derivatives set for the next step (cleared after it).
    x_rate: Vec<Option<f64>>,
    x_curvature: Vec<f64>,
    force_rate: Vec<[f64; 2]>,
    /// The speed each contact moved at over the last step: the speed of the outputs until the next
    /// step (a master that sets the positions again at the communication point does not change it).
    #[serde(default)]
    step_speed: Vec<f64>,
    /// How it is integrated in time.
    method: Method,
    /// The output points along the track, m (`[bridge] points`).
    #[serde(default)]
    points: Vec<f64>,
    #[serde(skip)]
    cache: StepCache,
    #[serde(skip)]
    outputs: Outputs,
}

/// Which bridge.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
enum Kind {
    /// The simply supported beam: its span, EI and mass are parameters.
    Beam,
    /// A finite-element model of the Kuilenburgse spoorbrug, with its total mass, kg.
    Arch {
        /// Which model.
        arch: Arch,
        /// The frame's mass, kg.
        mass: f64,
    },
    /// A frame file's finite-element model, with its total mass, kg.
    Frame {
        /// The frame's mass, kg.
        mass: f64,
        /// Its lowest natural frequency, Hz, for HHT-α (which keeps no modes); NaN otherwise.
        first_frequency: f64,
    },
    /// Imported modes (a modes file).
    Imported,
}

impl Kind {
    /// The same bridge (the mass to the bit).
    fn same(&self, other: &Kind) -> bool {
        match (self, other) {
            (Kind::Beam, Kind::Beam) => true,
            (Kind::Arch { arch: a, mass: m }, Kind::Arch { arch: b, mass: n }) => a == b && m.to_bits() == n.to_bits(),
            (Kind::Frame { mass: m, .. }, Kind::Frame { mass: n, .. }) => m.to_bits() == n.to_bits(),
            (Kind::Imported, Kind::Imported) => true,
            _ => false,
        }
    }
}

/// How the bridge is integrated in time.
#[derive(Clone, Serialize, Deserialize)]
enum Method {
    /// Modal superposition of the kept modes, each mode's step exact (thesis App. D.3).
    Modal,
    /// HHT-α on a finite-element bridge's full system (`integrator = "hht"`, App. L.1).
    Hht(Box<DirectBridge>),
}

/// Outputs computed from the current state and inputs (u, v, a per contact, then the three section
/// outputs), until an input or the state changes; with scratch space, so that nothing is allocated
/// per step.
#[derive(Clone, Default)]
struct Outputs {
    valid: bool,
    /// The points (contacts, then midspan) and their mode shapes of the last directional derivative
    /// (wheelsets on the bridge side).
    jacobian_shapes: (Vec<f64>, Vec<f64>),
    /// The rails' free part and gain in the loads (no wheelsets on the bridge side), and the
    /// midspan and quarter-span deflections, valid until the state, a position, a speed or a
    /// parameter changes (not a load).
    response: RailResponse,
    sections: [f64; 2],
    response_valid: bool,
    values: Vec<f64>,
    loads: Vec<ContactLoad>,
    rails: Vec<Rail>,
    scratch: RailScratch,
}

impl BridgeFmu {
    /// Whether the full system is integrated by HHT-α.
    fn is_hht(&self) -> bool {
        matches!(self.method, Method::Hht(_))
    }

    /// The lowest natural frequency, Hz: of the kept modes, or with HHT-α (which keeps none) the
    /// frame's own, computed when first asked for.
    fn first_frequency(&self) -> f64 {
        match (self.kind, &self.method) {
            (Kind::Arch { arch, .. }, Method::Hht(_)) => vbi_structure::arch::first_frequency(arch).unwrap_or(f64::NAN),
            (Kind::Frame { first_frequency, .. }, Method::Hht(_)) => first_frequency,
            _ => self.beam.circular_frequency(1) / (2.0 * std::f64::consts::PI),
        }
    }

    fn slot(&self, vr: usize) -> Slot {
        if vr < PARAMETERS {
            return Slot::Parameter(vr);
        }
        let k = vr - PARAMETERS;
        if k < PER_CONTACT * self.contacts {
            let i = k / PER_CONTACT;
            return [Slot::X(i), Slot::Force(i), Slot::U(i), Slot::V(i), Slot::A(i)][k % PER_CONTACT];
        }
        match k - PER_CONTACT * self.contacts {
            0 => Slot::MidspanU,
            1 => Slot::QuarterU,
            2 => Slot::MidspanA,
            j if j - 3 < self.contacts => Slot::Unsprung(j - 3),
            j if j - 3 == self.contacts => Slot::Energy,
            j => {
                let p = j - 4 - self.contacts;
                if p % 2 == 0 { Slot::PointU(p / 2) } else { Slot::PointA(p / 2) }
            }
        }
    }

    /// The speed of contact i: its input derivative; else, for the outputs at a communication point,
    /// the speed of the last step, and for a step the train speed parameter (vehicles run at constant
    /// speed; a speed inferred from the positions would be wrong whenever a master's positions lead
    /// by a varying amount, as with held inputs and steps of different lengths).
    fn speed(&self, i: usize, for_step: bool) -> f64 {
        if let Some(v) = self.x_rate[i] {
            return v;
        }
        match self.step_speed.get(i) {
            Some(&v) if !for_step => v,
            _ => self.train_speed,
        }
    }

    /// The inputs' physical ranges, checked when a step commits them (not when outputs are read: a
    /// master's Newton iterates on the loads may pass through any value): a wheel load within
    /// [`vbi_scenario::MAX_CONTACT_FORCE`], a position within [`vbi_scenario::MAX_CONTACT_POSITION`]
    /// of the bridge.
    fn check_inputs(&self) -> Result<(), String> {
        let far = vbi_scenario::MAX_CONTACT_POSITION;
        if let Some(i) = self.x.iter().position(|x| !(x.is_finite() && x.abs() <= far)) {
            return Err(format!("contact[{}].x = {} m is not within {far:e} m of the bridge", i + 1, self.x[i]));
        }
        let most = vbi_scenario::MAX_CONTACT_FORCE;
        if let Some(i) = self.force.iter().position(|f| !(f.is_finite() && f.abs() <= most)) {
            return Err(format!(
                "contact[{}].force = {:e} N is beyond any wheel load (at most {most:e} N either way)",
                i + 1,
                self.force[i]
            ));
        }
        Ok(())
    }

    fn output(&mut self, k: usize) -> Result<f64, String> {
        if !self.outputs.valid {
            let mut o = std::mem::take(&mut self.outputs);
            self.loads_into(&mut o.loads, false);
            let b = &self.beam;
            let (n, points) = (self.contacts, self.points.len());
            o.values.clear();
            let sections = self.sections();
            if let Method::Hht(direct) = &mut self.method {
                let response = direct.response(&o.loads, &sections);
                match response {
                    Ok(r) => o.values.extend((0..3 * n + 3 + 2 * points).map(|k| r.value(k, &self.force))),
                    Err(e) => {
                        self.outputs = o;
                        return Err(e);
                    }
                }
            } else {
                // The points ride along as contacts at rest without load: their rail is the bridge's
                // deflection and acceleration there.
                o.loads.extend(self.points.iter().map(|&x| ContactLoad {
                    x,
                    speed: 0.0,
                    force: [0.0; 3],
                    unsprung_mass: 0.0,
                }));
                let mut at_points = Vec::with_capacity(2 * points);
                if self.wheelsets_on_bridge() {
                    let midspan_a = b.rails_and_acceleration(&o.loads, 0.5 * b.length, &mut o.scratch, &mut o.rails);
                    o.values.extend(o.rails[..n].iter().flat_map(|r| [r.u, r.v, r.a]));
                    o.values.extend([b.deflection(0.5 * b.length), b.deflection(0.25 * b.length), midspan_a]);
                    at_points.extend(o.rails[n..].iter().zip(&self.points).flat_map(|(r, &x)| [b.deflection(x), r.a]));
                } else {
                    if !o.response_valid {
                        b.rail_response(&o.loads, 0.5 * b.length, &mut o.response);
                        o.sections = [b.deflection(0.5 * b.length), b.deflection(0.25 * b.length)];
                        o.response_valid = true;
                    }
                    let (r, f) = (&o.response, &self.force);
                    o.values.extend((0..n).flat_map(|i| [r.free[i].u, r.free[i].v, r.acceleration(i, f)]));
                    o.values.extend([o.sections[0], o.sections[1], r.acceleration(n + points, f)]);
                    let point = |j: usize| [b.deflection(self.points[j]), r.acceleration(n + j, f)];
                    at_points.extend((0..points).flat_map(point));
                }
                o.values.extend(at_points);
                o.loads.truncate(n);
            }
            o.valid = true;
            self.outputs = o;
        }
        Ok(self.outputs.values[k])
    }

    /// Forgets the outputs' split into a free part and a gain when `moved` (a position, a speed or a
    /// parameter changed; not a load).
    fn moved(&mut self, moved: bool) {
        if moved {
            self.outputs.response_valid = false;
            if let Method::Hht(d) = &mut self.method {
                d.moved();
            }
        }
    }

    /// The section outputs' places and kinds (0 displacement, 2 acceleration), in the outputs'
    /// order: midspan.u, quarter.u, midspan.a, then point[k].u, point[k].a.
    fn sections(&self) -> Vec<(f64, usize)> {
        let l = self.beam.length;
        let mut s = vec![(0.5 * l, 0), (0.25 * l, 0), (0.5 * l, 2)];
        s.extend(self.points.iter().flat_map(|&x| [(x, 0), (x, 2)]));
        s
    }

    /// The bridge's kinetic and strain energy, J: Σ M_n (q̇_n² + ω_n² q_n²) / 2 over the kept modes
    /// (M_n the modal mass, eq. D.20), or HHT's ½ vᵀMv + ½ uᵀKu, and ½ m ṙ² of the wheelsets it
    /// carries.
    fn energy(&mut self) -> Result<f64, String> {
        if self.is_hht() {
            let mut loads = std::mem::take(&mut self.outputs.loads);
            self.loads_into(&mut loads, false);
            let energy = match &mut self.method {
                Method::Hht(d) => d.energy(&loads),
                Method::Modal => Ok(f64::NAN),
            };
            self.outputs.loads = loads;
            return energy;
        }
        let b = &self.beam;
        let modal: f64 = (0..b.modes())
            .map(|n| {
                let w = b.circular_frequency(n + 1);
                0.5 * b.modal_mass() * (b.qd[n].powi(2) + (w * b.q[n]).powi(2))
            })
            .sum();
        let mut wheelsets = 0.0;
        for i in 0..self.contacts {
            if self.unsprung[i] > 0.0 {
                wheelsets += 0.5 * self.unsprung[i] * self.output(3 * i + 1)?.powi(2);
            }
        }
        Ok(modal + wheelsets)
    }

    /// Whether wheelsets ride on the bridge side (their inertia enters the modal mass matrix).
    fn wheelsets_on_bridge(&self) -> bool {
        self.unsprung.iter().any(|&m| m > 0.0)
    }

    fn loads_into(&self, loads: &mut Vec<ContactLoad>, for_step: bool) {
        loads.clear();
        loads.extend((0..self.contacts).map(|i| ContactLoad {
            x: self.x[i],
            speed: self.speed(i, for_step),
            force: [self.force[i], self.force_rate[i][0], 0.5 * self.force_rate[i][1]],
            unsprung_mass: self.unsprung.get(i).copied().unwrap_or(0.0),
        }));
    }
}

impl Model for BridgeFmu {
    const IDENTIFIER: &'static str = "Bridge";
    const DESCRIPTION: &'static str = "Railway bridge by modal superposition: a simply supported Euler-Bernoulli beam (Komen 2016, App. D.3) or the finite-element modes of the 2D and 3D tied arch (App. M, N); moving contacts, exact modal steps; or the arches' full systems by HHT-alpha (App. L.1)";

    fn structure_of(config: &str) -> String {
        Scenario::structure_of(config)
    }

    fn from_config(config: &str) -> Result<Self, String> {
        Self::configured(config, true)
    }

    /// A finite-element bridge without its modes (the variables do not depend on them).
    fn for_description(config: &str) -> Result<Self, String> {
        Self::configured(config, false)
    }

    fn variables(&self) -> Vec<Variable> {
        let b = &self.beam;
        let bridge = match self.kind {
            Kind::Beam => vec![
                Variable::parameter("length", b.length, "m", "span L"),
                Variable::parameter("EI", b.bending_stiffness, "N.m2", "bending stiffness"),
                Variable::parameter("mass_per_length", b.mass_per_length, "kg/m", "mass per unit length"),
            ],
            Kind::Arch { .. } | Kind::Frame { .. } | Kind::Imported => vec![
                Variable::fixed_local("length", "m", "length of track on the bridge, fixed by the model"),
                Variable::fixed_local(
                    "first_frequency",
                    "Hz",
                    "lowest natural frequency: of the kept modes, or with HHT-alpha the frame's own",
                ),
                if self.kind == Kind::Imported {
                    Variable::fixed_local("modes", "1", "number of imported modes kept")
                } else {
                    Variable::fixed_local("mass", "kg", "total mass of the finite-element model")
                },
            ],
        };
        let mut v = bridge;
        v.extend([
            Variable::parameter("damping_ratio", b.damping_ratio, "1", "modal damping ratio, every mode"),
            Variable::parameter(
                "speed",
                self.train_speed,
                "m/s",
                "contact speed when contact[i].x comes without a derivative (vehicles run at constant speed)",
            ),
        ]);
        let x_index = |i: usize| PARAMETERS + PER_CONTACT * i;
        let all_inputs: Vec<usize> = (0..self.contacts).flat_map(|i| [x_index(i), x_index(i) + 1]).collect();
        for i in 0..self.contacts {
            let c = i + 1;
            v.push(Variable::input(
                format!("contact[{c}].x"),
                self.x[i],
                "m",
                format!("position of contact {c} from the left support; its speed is the input derivative, or the change over the last step"),
            ));
            v.push(Variable::input(
                format!("contact[{c}].force"),
                0.0,
                "N",
                format!("wheel load of contact {c}, downward positive; acts while 0 <= x <= L"),
            ));
            // HHT's end state depends on the end loads: every output feeds them through.
            let state = if self.is_hht() { all_inputs.clone() } else { vec![x_index(i)] };
            v.push(Variable::output(
                format!("contact[{c}].u"),
                "m",
                format!("rail displacement under contact {c}"),
                state.clone(),
            ));
            v.push(Variable::output(
                format!("contact[{c}].v"),
                "m/s",
                format!("total time derivative of the rail displacement under contact {c} (convective term included)"),
                state,
            ));
            v.push(Variable::output(
                format!("contact[{c}].a"),
                "m/s2",
                format!("total second time derivative of the rail displacement under contact {c}"),
                all_inputs.clone(),
            ));
        }
        let sections = if self.is_hht() { all_inputs.clone() } else { vec![] };
        v.push(Variable::output("midspan.u", "m", "deflection at x = L/2", sections.clone()));
        v.push(Variable::output("quarter.u", "m", "deflection at x = L/4", sections));
        v.push(Variable::output("midspan.a", "m/s2", "acceleration at x = L/2", all_inputs.clone()));
        for i in 0..self.contacts {
            let mut p = Variable::parameter(
                format!("contact[{}].unsprung_mass", i + 1),
                self.unsprung[i],
                "kg",
                "unsprung mass (wheelsets) that follows the rail under this contact; its inertia loads the beam (0: the vehicle carries it)",
            );
            p.variability = Variability::Fixed;
            v.push(p);
        }
        let energy_inputs = match (&self.method, self.wheelsets_on_bridge()) {
            (Method::Hht(_), _) => (0..self.contacts).flat_map(|i| [x_index(i), x_index(i) + 1]).collect(),
            (Method::Modal, true) => (0..self.contacts).map(x_index).collect(),
            (Method::Modal, false) => vec![],
        };
        v.push(Variable::output(
            "energy",
            "J",
            "kinetic and strain energy of the bridge (the kept modes, or HHT's full system), with the wheelsets' kinetic energy where this FMU carries them",
            energy_inputs,
        ));
        let point_inputs = if self.is_hht() { all_inputs.clone() } else { vec![] };
        for (k, x) in self.points.iter().enumerate() {
            let p = k + 1;
            v.push(Variable::output(
                format!("point[{p}].u"),
                "m",
                format!("deflection at point {p}, x = {x} m"),
                point_inputs.clone(),
            ));
            v.push(Variable::output(
                format!("point[{p}].a"),
                "m/s2",
                format!("acceleration at point {p}, x = {x} m"),
                all_inputs.clone(),
            ));
        }
        for p in v.iter_mut().take(PARAMETERS) {
            p.variability = Variability::Fixed;
        }
        v
    }

    fn default_experiment(&self) -> DefaultExperiment {
        DefaultExperiment { start: self.experiment.0, stop: self.experiment.1, step: self.experiment.2 }
    }

    fn get_real(&mut self, vr: usize) -> f64 {
        let n = self.contacts;
        let b = &self.beam;
        match self.slot(vr) {
            Slot::Parameter(0) => b.length,
            Slot::Parameter(1) if self.kind != Kind::Beam => self.first_frequency(),
            Slot::Parameter(2) if self.kind != Kind::Beam => match self.kind {
                Kind::Arch { mass, .. } | Kind::Frame { mass, .. } => mass,
                Kind::Imported => self.beam.modes() as f64,
                Kind::Beam => f64::NAN,
            },
            Slot::Parameter(1) => b.bending_stiffness,
            Slot::Parameter(2) => b.mass_per_length,
            Slot::Parameter(3) => b.damping_ratio,
            Slot::Parameter(_) => self.train_speed,
            Slot::X(i) => self.x[i],
            Slot::Force(i) => self.force[i],
            // (A failed evaluation is no finite number: the layer fails the call, naming the variable.)
            Slot::U(i) => self.output(3 * i).unwrap_or(f64::NAN),
            Slot::V(i) => self.output(3 * i + 1).unwrap_or(f64::NAN),
            Slot::A(i) => self.output(3 * i + 2).unwrap_or(f64::NAN),
            Slot::MidspanU => self.output(3 * n).unwrap_or(f64::NAN),
            Slot::QuarterU => self.output(3 * n + 1).unwrap_or(f64::NAN),
            Slot::MidspanA => self.output(3 * n + 2).unwrap_or(f64::NAN),
            Slot::Unsprung(i) => self.unsprung[i],
            Slot::Energy => self.energy().unwrap_or(f64::NAN),
            Slot::PointU(j) => self.output(3 * n + 3 + 2 * j).unwrap_or(f64::NAN),
            Slot::PointA(j) => self.output(3 * n + 4 + 2 * j).unwrap_or(f64::NAN),
        }
    }

    fn set_real(&mut self, vr: usize, value: f64) {
        // A master sets every input again at each Newton step: the same value changes nothing.
        let same = |held: f64| held.to_bits() == value.to_bits();
        let unchanged = match self.slot(vr) {
            Slot::X(i) => same(self.x[i]),
            Slot::Force(i) => same(self.force[i]),
            _ => false,
        };
        if unchanged {
            return;
        }
        self.outputs.valid = false;
        // The loads enter the outputs through the gain only.
        self.moved(!matches!(self.slot(vr), Slot::Force(_)));
        match self.slot(vr) {
            Slot::Parameter(0) => self.beam.length = value,
            Slot::Parameter(1) => self.beam.bending_stiffness = value,
            Slot::Parameter(2) => self.beam.mass_per_length = value,
            Slot::Parameter(3) => self.beam.damping_ratio = value,
            Slot::Parameter(_) => self.train_speed = value,
            Slot::X(i) => self.x[i] = value,
            Slot::Force(i) => self.force[i] = value,
            Slot::Unsprung(i) => self.unsprung[i] = value,
            _ => unreachable!("the layer refuses to set outputs"),
        }
    }

    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;

    /// In the contact forces, in closed form: a force F_j (downward) on the span adds −φ_n(x_j) F_j / M_n
    /// to each modal acceleration (eq. D.11, M_n = m L / 2 for the beam, 1 for mass-normalised
    /// finite-element modes), so ∂a(x)/∂F_j = −Σ_n φ_n(x) φ_n(x_j) / M_n
    /// at the contacts and at midspan, through the modal mass matrix M I + Σ m φφᵀ when wheelsets
    /// ride on the span; the displacements and velocities do not depend on them. With HHT-α every
    /// output is affine in the loads at the open step's end ([`vbi_structure::direct`]): G times the seed.
    fn directional_derivative(
        &mut self,
        unknowns: &[usize],
        knowns: &[usize],
        seed: &[f64],
        out: &mut [f64],
    ) -> Option<Result<(), String>> {
        let forces: Option<Vec<usize>> =
            knowns.iter().map(|&k| if let Slot::Force(j) = self.slot(k) { Some(j) } else { None }).collect();
        let forces = forces?;
        let mut f = vec![0.0; self.contacts];
        for (&j, &s) in forces.iter().zip(seed) {
            f[j] += s;
        }
        if self.is_hht() {
            // G times the seed, for every output (the end state is affine in the loads).
            let mut loads = std::mem::take(&mut self.outputs.loads);
            self.loads_into(&mut loads, false);
            let n = self.contacts;
            let sections = self.sections();
            let rows: Vec<Option<usize>> = unknowns
                .iter()
                .map(|&u| match self.slot(u) {
                    Slot::U(i) => Some(3 * i),
                    Slot::V(i) => Some(3 * i + 1),
                    Slot::A(i) => Some(3 * i + 2),
                    Slot::MidspanU => Some(3 * n),
                    Slot::QuarterU => Some(3 * n + 1),
                    Slot::MidspanA => Some(3 * n + 2),
                    Slot::PointU(j) => Some(3 * n + 3 + 2 * j),
                    Slot::PointA(j) => Some(3 * n + 4 + 2 * j),
                    _ => None,
                })
                .collect();
            let energy: Vec<bool> = unknowns.iter().map(|&u| self.slot(u) == Slot::Energy).collect();
            let Method::Hht(direct) = &mut self.method else { return None };
            let mut result = direct.response(&loads, &sections).map(|response| {
                for (o, row) in out.iter_mut().zip(&rows) {
                    *o = row.map_or(0.0, |k| response.gain_times(k, &f));
                }
            });
            if energy.contains(&true) && result.is_ok() {
                // The energy is quadratic in the loads: its own derivative.
                result = direct.energy_derivative(&loads, &f).map(|de| {
                    out.iter_mut().zip(&energy).filter(|(_, e)| **e).for_each(|(o, _)| *o = de);
                });
            }
            self.outputs.loads = loads;
            return Some(result);
        }
        if !self.wheelsets_on_bridge() {
            // G times the seed (the response is the one the outputs use).
            if let Err(e) = self.output(0) {
                return Some(Err(e));
            }
            let (r, n, points) = (&self.outputs.response, self.contacts, self.points.len());
            for (o, &u) in out.iter_mut().zip(unknowns) {
                *o = match self.slot(u) {
                    Slot::A(i) => r.gain_times(i, &f),
                    Slot::MidspanA => r.gain_times(n + points, &f),
                    Slot::PointA(j) => r.gain_times(n + j, &f),
                    _ => 0.0,
                };
            }
            return Some(Ok(()));
        }
        let mut loads = Vec::new();
        self.loads_into(&mut loads, false);
        // The mode shapes at the contacts and at midspan, once for all the seeds at these positions.
        let points = || self.x.iter().copied().chain([0.5 * self.beam.length]).chain(self.points.iter().copied());
        let mut cache = std::mem::take(&mut self.outputs.jacobian_shapes);
        let same = cache.0.len() == self.contacts + 1 + self.points.len() && cache.0.iter().copied().eq(points());
        if !same || cache.1.len() != cache.0.len() * self.beam.modes() {
            cache.0.clear();
            cache.0.extend(points());
            self.beam.shapes_at(points(), &mut cache.1);
        }
        let modes = self.beam.modes();
        let modal_forces = self.beam.modal_force_derivative(&loads, &cache.1, &forces, seed);
        let sum = |k: usize| -> f64 {
            cache.1[k * modes..(k + 1) * modes].iter().zip(&modal_forces).map(|(a, b)| a * b).sum()
        };
        let n = self.contacts;
        for (o, &u) in out.iter_mut().zip(unknowns) {
            *o = match self.slot(u) {
                // A contact within rounding of the entry reads the rail it ran on until then (fixed
                // ground), even where the bridge's end moves (the 3D arch's end cross girder bends).
                Slot::A(i) if self.beam.rail_on_span(self.x[i]) => sum(i),
                Slot::A(_) => 0.0,
                Slot::MidspanA => sum(n),
                Slot::PointA(j) => sum(n + 1 + j),
                _ => 0.0,
            };
        }
        self.outputs.jacobian_shapes = cache;
        Some(Ok(()))
    }

    /// The accelerations are linear in the contact forces (modal superposition, thesis eq. D.11;
    /// with HHT-α every output is but the energy, which is quadratic); the positions enter through
    /// the shape functions, nonlinearly.
    fn affine_in(&self, output: usize, input: usize) -> bool {
        self.slot(output) != Slot::Energy && matches!(self.slot(input), Slot::Force(_))
    }

    fn set_input_derivative(&mut self, vr: usize, order: usize, value: f64) -> Result<(), String> {
        self.outputs.valid = false;
        self.moved(!matches!(self.slot(vr), Slot::Force(_)));
        match (self.slot(vr), order) {
            (Slot::X(i), 1) => self.x_rate[i] = Some(value),
            // Contacts move at constant speed: a second derivative is checked at the step.
            (Slot::X(i), _) => self.x_curvature[i] = value,
            (Slot::Force(i), k) => self.force_rate[i][k - 1] = value,
            _ => unreachable!("the layer accepts derivatives of inputs only"),
        }
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        self.check_parameters()
    }

    fn keep_configuration(&self, restored: &mut Self) {
        // A finite-element bridge's tables and span are the configuration's, not the state's.
        if self.kind != Kind::Beam {
            restored.beam.track = self.beam.track.clone();
            restored.beam.length = self.beam.length;
            restored.beam.bending_stiffness = self.beam.bending_stiffness;
            restored.beam.mass_per_length = self.beam.mass_per_length;
        }
        if let (Method::Hht(ours), Method::Hht(theirs)) = (&self.method, &mut restored.method) {
            ours.keep_configuration(theirs);
        }
    }

    fn fits(&self, saved: &Self) -> Result<(), String> {
        if !saved.kind.same(&self.kind) {
            return Err("it is of another bridge model".into());
        }
        match (&self.method, &saved.method) {
            (Method::Hht(ours), Method::Hht(theirs)) => ours.fits(theirs)?,
            (Method::Modal, Method::Modal) => {}
            _ => return Err("it is of another integrator (modal or hht)".into()),
        }
        let n = self.contacts;
        let sizes = [
            ("contacts", saved.contacts, n),
            ("modal coordinates", saved.beam.q.len(), self.beam.q.len()),
            ("modal rates", saved.beam.qd.len(), self.beam.q.len()),
            ("positions", saved.x.len(), n),
            ("forces", saved.force.len(), n),
            ("position rates", saved.x_rate.len(), n),
            ("position curvatures", saved.x_curvature.len(), n),
            ("force rates", saved.force_rate.len(), n),
            ("unsprung masses", saved.unsprung.len(), n),
            ("step speeds", if saved.step_speed.is_empty() { n } else { saved.step_speed.len() }, n),
            ("output points", saved.points.len(), self.points.len()),
        ];
        if let Some((what, have, want)) = sizes.iter().find(|(_, have, want)| have != want) {
            return Err(format!("it has {have} {what}, this bridge {want}"));
        }
        if saved.points.iter().zip(&self.points).any(|(a, b)| a.to_bits() != b.to_bits()) {
            return Err("its output points are not this bridge's".into());
        }
        let values = saved.beam.q.iter().chain(&saved.beam.qd).chain(&saved.x).chain(&saved.force);
        let values = values.chain(saved.x_rate.iter().flatten()).chain(&saved.x_curvature).chain(&saved.step_speed);
        if values.chain(saved.force_rate.iter().flatten()).any(|v| !v.is_finite()) {
            return Err("a value in it is not a finite number".into());
        }
        saved.check_parameters()
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        self.check_inputs()?;
        self.outputs.valid = false;
        self.outputs.response_valid = false;
        if let Some(i) = self.x_curvature.iter().position(|a| 0.5 * a.abs() * step * step > MAX_POSITION_CURVATURE) {
            let a = self.x_curvature[i];
            return Err(format!(
                "contact[{}].x: contacts move at constant speed, but its second derivative {a} m/s² moves it by {:e} m over the step of {step} s (more than {MAX_POSITION_CURVATURE:e} m)",
                i + 1,
                0.5 * a.abs() * step * step
            ));
        }
        let mut loads = std::mem::take(&mut self.outputs.loads);
        self.loads_into(&mut loads, true);
        let stepped = match &mut self.method {
            Method::Hht(direct) => direct.step(&loads, step),
            Method::Modal => self.beam.advance(time, step, &loads, &mut self.cache),
        };
        if let Err(e) = stepped {
            self.outputs.loads = loads;
            return Err(e);
        }
        if self.beam.q.iter().chain(&self.beam.qd).any(|v| !v.is_finite()) {
            return Err("the modal state is no longer finite".into());
        }
        // Positions move on with the speed used; the master overwrites them with its own values.
        self.step_speed.clear();
        self.step_speed.extend(loads.iter().map(|l| l.speed));
        for (i, load) in loads.iter().enumerate() {
            self.x[i] = load.x + load.speed * step;
            let [f0, f1, f2] = load.force;
            self.force[i] = f0 + f1 * step + f2 * step * step;
        }
        self.x_rate.iter_mut().for_each(|r| *r = None);
        self.x_curvature.iter_mut().for_each(|a| *a = 0.0);
        self.force_rate.iter_mut().for_each(|r| *r = [0.0; 2]);
        self.outputs.loads = loads;
        Ok(())
    }
}

impl BridgeFmu {
    /// The model of a configuration, with the modes of a finite-element bridge or without.
    fn configured(config: &str, with_modes: bool) -> Result<Self, String> {
        let s = Scenario::parse(config, "config.toml").map_err(|e| e.to_string())?;
        Self::of_scenario(&s, with_modes)
    }

    /// The bridge a scenario's Bridge FMU steps by modal superposition (whatever its integrator):
    /// the modes kept, their shapes along the track and their damping.
    pub fn modal_bridge(scenario: &Scenario) -> Result<ModalBeam, String> {
        let mut s = scenario.clone();
        (s.bridge.integrator, s.bridge.hht_alpha) = (Integrator::Modal, None);
        Ok(Self::of_scenario(&s, true)?.beam)
    }

    /// The model of a (validated) scenario, with the modes of a finite-element bridge or without.
    fn of_scenario(s: &Scenario, with_modes: bool) -> Result<Self, String> {
        let n = s.contact_count();
        let b = &s.bridge;
        let required = |v: Option<f64>, key: &str| v.ok_or_else(|| format!("{key} is required"));
        let arch = match b.model {
            BridgeModel::Arch2d => Some(Arch::Plane),
            BridgeModel::Arch3d => Some(Arch::Space),
            _ => None,
        };
        // HHT-α integrates the full system: the modes are not computed for it.
        let modal = b.integrator == Integrator::Modal;
        let (count, max_frequency) = b.cut_off();
        let kept = Kept { count, max_frequency };
        let span = b.span().ok_or("bridge: the length of track on the bridge is not known")?;
        let frame_file = || b.frame_data.as_ref().ok_or_else(|| "bridge.frame_data is required".to_string());
        let (beam, kind) = match (b.model, arch) {
            (BridgeModel::Beam, _) => (
                ModalBeam::new(
                    required(b.length, "bridge.length")?,
                    required(b.ei(), "bridge.EI")?,
                    required(b.mass_per_length, "bridge.mass_per_length")?,
                    b.damping_ratio,
                    b.modes,
                ),
                Kind::Beam,
            ),
            (BridgeModel::Modes, _) => {
                let data = b.modes_data.as_ref().ok_or("bridge.modes_data is required")?;
                let track = vbi_structure::imported::track_modes(data, count, max_frequency)
                    .map_err(|e| format!("bridge.{e}"))?;
                (ModalBeam::on_track(std::sync::Arc::new(track), b.damping_ratio), Kind::Imported)
            }
            (_, Some(arch)) if with_modes && modal => {
                let fe = vbi_structure::arch::build(arch, kept).map_err(|e| format!("bridge.{e}"))?;
                (ModalBeam::on_track(fe.track.clone(), b.damping_ratio), Kind::Arch { arch, mass: fe.mass })
            }
            (_, Some(arch)) => {
                let (frame, _) = vbi_structure::arch::frame_of(arch);
                (ModalBeam::new(span, 0.0, 0.0, b.damping_ratio, 0), Kind::Arch { arch, mass: frame.mass() })
            }
            (_, None) if with_modes && modal => {
                let fe = vbi_structure::arch::build_frame(frame_file()?, kept).map_err(|e| format!("bridge.{e}"))?;
                let kind = Kind::Frame { mass: fe.mass, first_frequency: f64::NAN };
                (ModalBeam::on_track(fe.track.clone(), b.damping_ratio), kind)
            }
            (_, None) => {
                let (frame, _) = vbi_structure::frame_file::model_of(frame_file()?)
                    .map_err(|f| format!("bridge.frame_data: {f}"))?;
                let first_frequency = if with_modes {
                    frame.modes(1, None)?.frequencies().first().copied().unwrap_or(f64::NAN)
                } else {
                    f64::NAN
                };
                (
                    ModalBeam::new(span, 0.0, 0.0, b.damping_ratio, 0),
                    Kind::Frame { mass: frame.mass(), first_frequency },
                )
            }
        };
        let mut beam = beam;
        beam.rayleigh = b.rayleigh;
        // Rayleigh's ζ_n = a_M / 2ω_n + a_K ω_n / 2 grows without bound at both ends of the spectrum:
        // every kept mode must stay underdamped, as one `damping_ratio` must.
        if let Some(n) = (1..=beam.modes()).find(|&n| beam.damping(n).is_nan() || beam.damping(n) >= 1.0) {
            return Err(format!(
                "bridge.rayleigh: gives mode {n} ({:.4} Hz) the damping ratio {:.4}, not below 1 (an overdamped mode): lower a_M or a_K, or keep fewer modes",
                beam.circular_frequency(n) / std::f64::consts::TAU,
                beam.damping(n)
            ));
        }
        let method = match (b.integrator, arch) {
            (Integrator::Hht, arch) if with_modes => {
                let system = match arch {
                    Some(arch) => vbi_structure::arch::full_system(arch)?,
                    None => vbi_structure::arch::frame_full_system(frame_file()?)?,
                };
                let alpha = b.hht_alpha.unwrap_or(vbi_scenario::THESIS_HHT_ALPHA);
                Method::Hht(Box::new(DirectBridge::new(system, alpha, b.rayleigh.unwrap_or([0.0; 2]))?))
            }
            (Integrator::Hht, _) => Method::Hht(Box::new(DirectBridge::describing())),
            (Integrator::Modal, _) => Method::Modal,
        };
        Ok(BridgeFmu {
            method,
            beam,
            kind,
            contacts: n,
            unsprung: match s.run.unsprung {
                UnsprungSide::Bridge => s.unsprung_masses(),
                UnsprungSide::Vehicle => vec![0.0; n],
            },
            experiment: (0.0, s.end_time(), s.run.step),
            train_speed: s.train.speed_ms(),
            x: s.contact_offsets().iter().map(|d| -d).collect(),
            force: vec![0.0; n],
            x_rate: vec![None; n],
            x_curvature: vec![0.0; n],
            force_rate: vec![[0.0; 2]; n],
            step_speed: vec![],
            points: b.points.clone(),
            cache: StepCache::default(),
            outputs: Outputs::default(),
        })
    }

    /// The parameters' ranges (at the end of initialization, and in a restored state).
    fn check_parameters(&self) -> Result<(), String> {
        let b = &self.beam;
        let beam = [("length", b.length), ("EI", b.bending_stiffness), ("mass_per_length", b.mass_per_length)];
        for (name, value) in beam.into_iter().filter(|_| self.kind == Kind::Beam) {
            if !(value > 0.0 && value.is_finite()) {
                return Err(format!("parameter `{name}` must be > 0, got {value}"));
            }
        }
        if !(0.0..1.0).contains(&b.damping_ratio) {
            return Err(format!("parameter `damping_ratio` must be in [0, 1), got {}", b.damping_ratio));
        }
        if self.is_hht() && self.wheelsets_on_bridge() {
            return Err(
                "the parameters `contact[i].unsprung_mass` must be 0 with HHT-α (the vehicle carries the wheelsets)"
                    .into(),
            );
        }
        if self.is_hht() && b.damping_ratio != 0.0 {
            return Err(format!(
                "parameter `damping_ratio` must be 0 with HHT-α (the full system takes Rayleigh damping), got {}",
                b.damping_ratio
            ));
        }
        if !self.train_speed.is_finite() {
            return Err(format!("parameter `speed` must be a finite number, got {}", self.train_speed));
        }
        if let Some(i) = self.unsprung.iter().position(|m| !(*m >= 0.0 && m.is_finite())) {
            return Err(format!("parameter `contact[{}].unsprung_mass` must be >= 0, got {}", i + 1, self.unsprung[i]));
        }
        Ok(())
    }
}
