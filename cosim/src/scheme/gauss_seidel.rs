//! Gauss–Seidel: the simulators step one after another in a given order; each interpolates the new
//! outputs of those before it and extrapolates those after it.

use crate::scheme::{CouplingScheme, StepReport};
use crate::system::System;
use crate::{Error, Result};

/// Sequential stepping in `order` (a permutation of the simulators' indices).
#[derive(Clone, Debug)]
pub struct GaussSeidel {
    /// Polynomial degree.
    pub degree: usize,
    /// The order in which the simulators step.
    pub order: Vec<usize>,
    settled: Vec<bool>,
    label: String,
}

impl GaussSeidel {
    /// Stepping in `order`.
    pub fn new(degree: usize, order: Vec<usize>) -> Self {
        GaussSeidel { degree, order, settled: vec![], label: String::new() }
    }

    /// Two simulators, `first` (0 or 1) first.
    pub fn two(degree: usize, first: usize) -> Self {
        assert!(first < 2, "GaussSeidel::two: first must be 0 or 1, not {first}");
        GaussSeidel::new(degree, vec![first, 1 - first])
    }
}

impl CouplingScheme for GaussSeidel {
    fn name(&self) -> String {
        let order = || self.order.iter().map(|k| k.to_string()).collect::<Vec<_>>().join(" → ");
        let label = if self.label.is_empty() { order() } else { self.label.clone() };
        format!("gauss-seidel ({label}), degree {}", self.degree)
    }

    fn degree(&self) -> usize {
        self.degree
    }

    /// Checks the order and finds the simulators whose sources all step before them.
    fn prepare(&mut self, sim: &mut System) -> Result<()> {
        let n = sim.len();
        let mut sorted = self.order.clone();
        sorted.sort_unstable();
        if sorted != (0..n).collect::<Vec<_>>() {
            let named: Vec<&str> = self.order.iter().map(|&k| sim.names().get(k).map_or("?", |s| s.as_str())).collect();
            return Err(Error::Invalid(format!(
                "gauss-seidel order [{}] must name each of the {n} simulators once ({})",
                named.join(", "),
                sim.names().join(", ")
            )));
        }
        let position = |k: usize| self.order.iter().position(|&o| o == k).unwrap_or(n);
        self.settled = (0..n).map(|k| sim.sources_of(k).all(|s| position(s) < position(k))).collect();
        self.label = if n == 2 {
            format!("{} first", sim.names()[self.order[0]])
        } else {
            self.order.iter().map(|&k| sim.names()[k].as_str()).collect::<Vec<_>>().join(" → ")
        };
        Ok(())
    }

    fn settled(&self, k: usize) -> bool {
        self.settled.get(k).copied().unwrap_or(false)
    }

    fn step(&mut self, sim: &mut System, t: f64, t_next: f64) -> Result<StepReport> {
        let h = t_next - t;
        for &k in &self.order {
            sim.set_inputs(k, t, self.degree)?;
            sim.do_step(k, t, h)?;
            sim.read_outputs(k, t_next)?;
        }
        Ok(StepReport { iterations: 1, residual: 0.0 })
    }
}
