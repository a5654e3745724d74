//! An in-process test double: a linear time-invariant simulator ẋ = A x + B u, y = C x + D u, stepped
//! exactly for inputs that are polynomials of degree ≤ 2 over the step (the matrix exponential of the
//! system augmented with the chain that generates the input: ṗ₀ = p₁, ṗ₁ = p₂, ṗ₂ = 0, ẋ = A x + B p₀).
//! It keeps the FMI call sequence ([`crate::lifecycle`]), saves and restores states, declares its
//! feedthrough from D, and can be told to fail a step, so that coupling schemes, accelerators and
//! observers are tested against closed-form answers without loading a library.

use nalgebra::{DMatrix, DVector};

use crate::import::{Capabilities, Dependencies, ModelDescription, ScalarVariable};
use crate::lifecycle::{Call, Lifecycle, Phase};
use crate::simulator::{Simulator, StateId};
use crate::{Error, Result, Status};

/// A state of a [`LinearSimulator`].
#[derive(Clone, Debug, PartialEq)]
struct Snapshot {
    x: DVector<f64>,
    u: DVector<f64>,
    du: [DVector<f64>; 2],
    steps: usize,
}

/// ẋ = A x + B u, y = C x + D u, with named inputs and outputs.
pub struct LinearSimulator {
    name: String,
    description: ModelDescription,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    now: Snapshot,
    saved: Vec<Snapshot>,
    life: Lifecycle,
    /// exp(M h) of the augmented system for the last h.
    propagator: Option<(f64, DMatrix<f64>)>,
    fail: Option<(usize, Status)>,
}

impl LinearSimulator {
    /// A simulator called `name` with state x(0) = `x0`; `inputs` and `outputs` name the columns of B
    /// and the rows of C (value references: inputs 0…m−1, outputs m…m+p−1).
    pub fn new(name: &str, matrices: [DMatrix<f64>; 4], x0: &[f64], inputs: &[&str], outputs: &[&str]) -> Result<Self> {
        let [a, b, c, d] = matrices;
        let (n, m, p) = (a.nrows(), inputs.len(), outputs.len());
        let shapes = [(a.shape(), (n, n)), (b.shape(), (n, m)), (c.shape(), (p, n)), (d.shape(), (p, m))];
        if x0.len() != n || shapes.iter().any(|(have, want)| have != want) {
            return Err(Error::Invalid(format!(
                "{name}: matrices of shapes A {:?}, B {:?}, C {:?}, D {:?} and {} initial states do not fit {n} states, {m} inputs, {p} outputs",
                a.shape(),
                b.shape(),
                c.shape(),
                d.shape(),
                x0.len()
            )));
        }
        let variable = |k: usize, name: &str, causality: &str| ScalarVariable {
            name: name.to_string(),
            value_reference: k as u32,
            causality: causality.into(),
            variability: "continuous".into(),
            is_real: true,
            start: Some(0.0),
            nominal: None,
        };
        let mut variables: Vec<ScalarVariable> =
            inputs.iter().enumerate().map(|(k, v)| variable(k, v, "input")).collect();
        variables.extend(outputs.iter().enumerate().map(|(k, v)| variable(m + k, v, "output")));
        let output_dependencies = (0..p)
            .map(|i| {
                ((m + i) as u32, Dependencies::Only((0..m).filter(|&j| d[(i, j)] != 0.0).map(|j| j as u32).collect()))
            })
            .collect();
        let description = ModelDescription {
            model_name: name.to_string(),
            guid: "{linear-simulator}".into(),
            model_identifier: "LinearSimulator".into(),
            capabilities: Capabilities {
                variable_step: true,
                interpolate_inputs: true,
                max_output_derivative_order: 0,
                get_set_state: true,
                serialize_state: false,
                directional_derivative: true,
            },
            variables,
            output_dependencies,
        };
        let zeros = DVector::zeros(m);
        Ok(LinearSimulator {
            name: name.to_string(),
            description,
            now: Snapshot { x: DVector::from_column_slice(x0), u: zeros.clone(), du: [zeros.clone(), zeros], steps: 0 },
            a,
            b,
            c,
            d,
            saved: vec![],
            life: Lifecycle::new(name),
            propagator: None,
            fail: None,
        })
    }

    /// Makes its `step`-th macro step (1 is the first; the count is part of the saved state, so a
    /// repeated step counts once) return `status` from fmi2DoStep.
    pub fn failing_at(mut self, step: usize, status: Status) -> Self {
        self.fail = Some((step, status));
        self
    }

    /// Says it cannot save and restore its state (canGetAndSetFMUstate = false).
    pub fn without_state(mut self) -> Self {
        self.description.capabilities.get_set_state = false;
        self
    }

    /// The state vector.
    pub fn state(&self) -> &[f64] {
        self.now.x.as_slice()
    }

    fn inputs(&self) -> usize {
        self.b.ncols()
    }

    fn outputs(&self) -> DVector<f64> {
        &self.c * &self.now.x + &self.d * &self.now.u
    }

    /// exp(M h) for the augmented matrix M of order n + 3m.
    fn propagator(&mut self, h: f64) -> &DMatrix<f64> {
        if self.propagator.as_ref().is_none_or(|(k, _)| *k != h) {
            let (n, m) = (self.a.nrows(), self.inputs());
            let mut big = DMatrix::zeros(n + 3 * m, n + 3 * m);
            big.view_mut((0, 0), (n, n)).copy_from(&self.a);
            big.view_mut((0, n), (n, m)).copy_from(&self.b);
            for j in 0..2 * m {
                big[(n + j, n + m + j)] = 1.0;
            }
            self.propagator = Some((h, (big * h).exp()));
        }
        &self.propagator.as_ref().expect("set above").1
    }

    /// Checks the call, runs it, and moves the phase on.
    fn call<T>(&mut self, call: Call, f: impl FnOnce(&mut Self) -> Result<T>) -> Result<T> {
        self.life.begin(call)?;
        let outcome = f(self);
        self.life.end(call, outcome)
    }

    fn slot(&self, vr: u32, inputs: bool) -> Result<usize> {
        let m = self.inputs();
        let k = vr as usize;
        let ok = if inputs { k < m } else { k < m + self.c.nrows() };
        if ok {
            Ok(k)
        } else {
            Err(Error::Invalid(format!(
                "{}: no {} with value reference {vr}",
                self.name,
                if inputs { "input" } else { "variable" }
            )))
        }
    }
}

impl Simulator for LinearSimulator {
    fn name(&self) -> &str {
        &self.name
    }

    fn description(&self) -> &ModelDescription {
        &self.description
    }

    fn phase(&self) -> Phase {
        self.life.phase()
    }

    fn enter_initialization(&mut self, _start: f64, _stop: Option<f64>) -> Result<()> {
        self.call(Call::SetupExperiment, |_| Ok(()))?;
        self.call(Call::EnterInitializationMode, |_| Ok(()))
    }

    fn exit_initialization(&mut self) -> Result<()> {
        self.call(Call::ExitInitializationMode, |_| Ok(()))
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        self.call(Call::SetReal, |s| {
            for (&vr, &v) in vrs.iter().zip(values) {
                let k = s.slot(vr, true)?;
                s.now.u[k] = v;
            }
            Ok(())
        })
    }

    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        self.call(Call::GetReal, |s| {
            let (m, y) = (s.inputs(), s.outputs());
            for (&vr, v) in vrs.iter().zip(values.iter_mut()) {
                let k = s.slot(vr, false)?;
                *v = if k < m { s.now.u[k] } else { y[k - m] };
            }
            Ok(())
        })
    }

    fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Result<()> {
        self.call(Call::SetRealInputDerivatives, |s| {
            for ((&vr, &order), &v) in vrs.iter().zip(orders).zip(values) {
                let k = s.slot(vr, true)?;
                match order {
                    1 | 2 => s.now.du[order as usize - 1][k] = v,
                    _ => return Err(Error::Invalid(format!("{}: derivative order {order} is not 1 or 2", s.name))),
                }
            }
            Ok(())
        })
    }

    /// Advances exactly for u(τ) = u + u′τ + u″τ²/2; after it, u holds u(h) and the derivatives are
    /// spent (FMI 2.0 §4.2.1: they apply to the next step only).
    fn do_step(&mut self, _t: f64, h: f64) -> Result<()> {
        self.call(Call::DoStep, |s| {
            s.now.steps += 1;
            if let Some((step, status)) = s.fail.filter(|(k, _)| *k == s.now.steps) {
                return Err(Error::Simulator {
                    instance: s.name.clone(),
                    call: Call::DoStep,
                    status,
                    messages: vec![format!("told to fail step {step}")],
                });
            }
            let (n, m) = (s.a.nrows(), s.inputs());
            let mut z = DVector::zeros(n + 3 * m);
            z.rows_mut(0, n).copy_from(&s.now.x);
            z.rows_mut(n, m).copy_from(&s.now.u);
            z.rows_mut(n + m, m).copy_from(&s.now.du[0]);
            z.rows_mut(n + 2 * m, m).copy_from(&s.now.du[1]);
            let z = s.propagator(h) * z;
            s.now.x.copy_from(&z.rows(0, n));
            s.now.u.copy_from(&z.rows(n, m));
            s.now.du = [DVector::zeros(m), DVector::zeros(m)];
            Ok(())
        })
    }

    fn save_state(&mut self) -> Result<StateId> {
        self.call(Call::GetFmuState, |s| {
            s.saved.push(s.now.clone());
            Ok(StateId(s.saved.len() - 1))
        })
    }

    fn save_state_into(&mut self, state: StateId) -> Result<()> {
        self.call(Call::GetFmuState, |s| match s.saved.get_mut(state.0) {
            Some(slot) => {
                slot.clone_from(&s.now);
                Ok(())
            }
            None => Err(Error::Invalid(format!("{}: no saved state {}", s.name, state.0))),
        })
    }

    fn restore_state(&mut self, state: StateId) -> Result<()> {
        self.call(Call::SetFmuState, |s| match s.saved.get(state.0) {
            Some(saved) => {
                s.now = saved.clone();
                Ok(())
            }
            None => Err(Error::Invalid(format!("{}: no saved state {}", s.name, state.0))),
        })
    }

    fn terminate(&mut self) -> Result<()> {
        self.call(Call::Terminate, |_| Ok(()))
    }

    /// D · seed: the outputs are C x + D u.
    fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        self.call(Call::GetDirectionalDerivative, |s| {
            let m = s.inputs();
            for (o, &y) in out.iter_mut().zip(unknowns) {
                let i = s
                    .slot(y, false)?
                    .checked_sub(m)
                    .ok_or_else(|| Error::Invalid(format!("{}: {y} is not an output", s.name)))?;
                *o = 0.0;
                for (&u, &v) in knowns.iter().zip(seed) {
                    *o += s.d[(i, s.slot(u, true)?)] * v;
                }
            }
            Ok(())
        })
    }
}
