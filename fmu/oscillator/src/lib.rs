//! The two-mass oscillator, the classic benchmark of co-simulation coupling (Kübler & Schiehlen 2000;
//! Busch 2016), split force–displacement: subsystem `mass` is m₁ on k₁, c₁ to the wall, driven by the
//! coupling force; subsystem `coupled` is m₂ on k₂, c₂ to the wall and joined to m₁ by the coupling
//! spring k_c and damper d_c, driven by m₁'s displacement and velocity. Split in three instead,
//! `mass`, `spring` (the coupling spring and damper alone: the forces on m₁ and m₂ from both masses'
//! displacements and velocities) and `mass2` (m₂ on k₂, c₂, driven by its coupling force). Each is
//! linear and advanced exactly over a step for inputs polynomial of degree ≤ 2 (one matrix
//! exponential of the system with the chain that generates its inputs). The configuration
//! (`resources/config.toml`) names the role.

use nalgebra::SMatrix;
use serde::{Deserialize, Serialize};
use vbi_fmi2::{DefaultExperiment, Model, Variable};

/// The parameters of the benchmark.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// m₁, k₁, c₁.
    pub m1: f64,
    /// Stiffness of m₁ to the wall.
    pub k1: f64,
    /// Damping of m₁ to the wall.
    pub c1: f64,
    /// m₂.
    pub m2: f64,
    /// Stiffness of m₂ to the wall.
    pub k2: f64,
    /// Damping of m₂ to the wall.
    pub c2: f64,
    /// Coupling stiffness.
    pub kc: f64,
    /// Coupling damping.
    pub dc: f64,
    /// Initial displacement of m₁ and of m₂.
    pub x1: f64,
    /// Initial displacement of m₂.
    pub x2: f64,
    /// Initial velocity of m₁ (default 0).
    #[serde(default)]
    pub v1: f64,
    /// Initial velocity of m₂ (default 0).
    #[serde(default)]
    pub v2: f64,
}

#[derive(Deserialize)]
struct Config {
    role: String,
    parameters: Parameters,
}

/// Which half of the benchmark.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Role {
    /// m₁: input force, outputs x₁, v₁.
    Mass,
    /// m₂ with the coupling: inputs x₁, v₁, output the coupling force on m₁.
    Coupled,
    /// The coupling alone: inputs x₁, v₁, x₂, v₂; outputs the forces on m₁ and on m₂.
    Spring,
    /// m₂ alone: input the coupling force on m₂, outputs x₂, v₂.
    Mass2,
}

/// One half of the oscillator.
#[derive(Clone, Serialize, Deserialize)]
pub struct Oscillator {
    role: Role,
    p: Parameters,
    /// (x, v) of this half's mass.
    z: [f64; 2],
    /// Inputs (value, d1, d2), up to four signals.
    inputs: [[f64; 3]; 4],
}

impl Oscillator {
    /// ż = A z + B u: the mass's equation and the input matrix for (u₁, u₂).
    fn system(&self) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
        let p = &self.p;
        match self.role {
            // m₁ ẍ₁ = −k₁ x₁ − c₁ ẋ₁ + F.
            Role::Mass => ([[0.0, 1.0], [-p.k1 / p.m1, -p.c1 / p.m1]], [[0.0, 0.0], [1.0 / p.m1, 0.0]]),
            // m₂ ẍ₂ = −k₂ x₂ − c₂ ẋ₂ − k_c (x₂ − x₁) − d_c (ẋ₂ − ẋ₁).
            Role::Coupled => {
                ([[0.0, 1.0], [-(p.k2 + p.kc) / p.m2, -(p.c2 + p.dc) / p.m2]], [[0.0, 0.0], [p.kc / p.m2, p.dc / p.m2]])
            }
            // m₂ ẍ₂ = −k₂ x₂ − c₂ ẋ₂ + F₂.
            Role::Mass2 => ([[0.0, 1.0], [-p.k2 / p.m2, -p.c2 / p.m2]], [[0.0, 0.0], [1.0 / p.m2, 0.0]]),
            // No state of its own.
            Role::Spring => ([[0.0; 2]; 2], [[0.0; 2]; 2]),
        }
    }

    /// The coupling force on m₁: k_c (x₂ − x₁) + d_c (ẋ₂ − ẋ₁).
    fn force(&self) -> f64 {
        let p = &self.p;
        match self.role {
            Role::Spring => {
                let u = |k: usize| self.inputs[k][0];
                p.kc * (u(2) - u(0)) + p.dc * (u(3) - u(1))
            }
            _ => p.kc * (self.z[0] - self.inputs[0][0]) + p.dc * (self.z[1] - self.inputs[1][0]),
        }
    }
}

impl Model for Oscillator {
    const IDENTIFIER: &'static str = "Oscillator";
    const DESCRIPTION: &'static str = "two-mass oscillator benchmark, one half (force-displacement coupling)";

    fn from_config(config: &str) -> Result<Self, String> {
        let c: Config = toml::from_str(config).map_err(|e| e.to_string())?;
        let role = match c.role.as_str() {
            "mass" => Role::Mass,
            "coupled" => Role::Coupled,
            "spring" => Role::Spring,
            "mass2" => Role::Mass2,
            other => return Err(format!("role: `{other}` is not `mass`, `coupled`, `spring` or `mass2`")),
        };
        let p = c.parameters;
        let z = if role == Role::Mass { [p.x1, p.v1] } else { [p.x2, p.v2] };
        let mut inputs = [[0.0; 3]; 4];
        if role == Role::Coupled {
            (inputs[0][0], inputs[1][0]) = (p.x1, p.v1);
        }
        if role == Role::Spring {
            (inputs[0][0], inputs[1][0], inputs[2][0], inputs[3][0]) = (p.x1, p.v1, p.x2, p.v2);
        }
        Ok(Oscillator { role, p, z, inputs })
    }

    fn variables(&self) -> Vec<Variable> {
        match self.role {
            Role::Mass => vec![
                Variable::input("F", 0.0, "N", "coupling force on m1"),
                Variable::output("x1", "m", "displacement of m1", vec![]),
                Variable::output("v1", "m/s", "velocity of m1", vec![]),
            ],
            Role::Coupled => vec![
                Variable::input("x1", self.p.x1, "m", "displacement of m1"),
                Variable::input("v1", self.p.v1, "m/s", "velocity of m1"),
                Variable::output("F", "N", "coupling force on m1", vec![0, 1]),
                Variable::output("x2", "m", "displacement of m2", vec![]),
            ],
            Role::Spring => vec![
                Variable::input("x1", self.p.x1, "m", "displacement of m1"),
                Variable::input("v1", self.p.v1, "m/s", "velocity of m1"),
                Variable::input("x2", self.p.x2, "m", "displacement of m2"),
                Variable::input("v2", self.p.v2, "m/s", "velocity of m2"),
                Variable::output("F1", "N", "coupling force on m1", vec![0, 1, 2, 3]),
                Variable::output("F2", "N", "coupling force on m2", vec![0, 1, 2, 3]),
            ],
            Role::Mass2 => vec![
                Variable::input("F", 0.0, "N", "coupling force on m2"),
                Variable::output("x2", "m", "displacement of m2", vec![]),
                Variable::output("v2", "m/s", "velocity of m2", vec![]),
            ],
        }
    }

    fn default_experiment(&self) -> DefaultExperiment {
        DefaultExperiment { start: 0.0, stop: 10.0, step: 0.01 }
    }

    fn get_real(&mut self, vr: usize) -> f64 {
        match (self.role, vr) {
            (Role::Mass, 0) => self.inputs[0][0],
            (Role::Mass, 1) => self.z[0],
            (Role::Mass, _) => self.z[1],
            (Role::Coupled, 0) => self.inputs[0][0],
            (Role::Coupled, 1) => self.inputs[1][0],
            (Role::Coupled, 2) => self.force(),
            (Role::Coupled, _) => self.z[0],
            (Role::Spring, k @ 0..=3) => self.inputs[k][0],
            (Role::Spring, 4) => self.force(),
            (Role::Spring, _) => -self.force(),
            (Role::Mass2, 0) => self.inputs[0][0],
            (Role::Mass2, 1) => self.z[0],
            (Role::Mass2, _) => self.z[1],
        }
    }

    fn set_real(&mut self, vr: usize, value: f64) {
        self.inputs[vr][0] = value;
    }

    fn set_input_derivative(&mut self, vr: usize, order: usize, value: f64) -> Result<(), String> {
        self.inputs[vr][order] = value;
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        let p = &self.p;
        for (name, v) in [("m1", p.m1), ("m2", p.m2)] {
            if v <= 0.0 {
                return Err(format!("parameter `{name}` must be > 0, got {v}"));
            }
        }
        Ok(())
    }

    fn do_step(&mut self, _time: f64, h: f64) -> Result<(), String> {
        if self.role == Role::Spring {
            self.advance_inputs(h);
            return Ok(());
        }
        // Augmented state (x, v, u₁, u₁', u₁'', u₂, u₂', u₂''): exact for quadratic inputs.
        let (a, b) = self.system();
        let mut m = SMatrix::<f64, 8, 8>::zeros();
        for i in 0..2 {
            for j in 0..2 {
                m[(i, j)] = a[i][j];
                m[(i, 2 + 3 * j)] = b[i][j];
            }
        }
        for k in 0..2 {
            m[(2 + 3 * k, 3 + 3 * k)] = 1.0;
            m[(3 + 3 * k, 4 + 3 * k)] = 1.0;
        }
        let e = (m * h).exp();
        let mut y = [0.0; 8];
        y[0] = self.z[0];
        y[1] = self.z[1];
        for k in 0..2 {
            y[2 + 3 * k..5 + 3 * k].copy_from_slice(&self.inputs[k]);
        }
        let next = |i: usize| (0..8).map(|j| e[(i, j)] * y[j]).sum::<f64>();
        self.z = [next(0), next(1)];
        self.advance_inputs(h);
        Ok(())
    }
}

impl Oscillator {
    /// Moves each input along its polynomial to the end of the step.
    fn advance_inputs(&mut self, h: f64) {
        for input in &mut self.inputs {
            let [u, d1, d2] = *input;
            *input = [u + d1 * h + 0.5 * d2 * h * h, d1 + d2 * h, d2];
        }
    }
}

vbi_fmi2::export_fmi2!(crate::Oscillator);
