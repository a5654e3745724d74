//! The stability guard of explicit schemes: at the start and every few steps, the growth per step of
//! an error in the interface's algebraic loop, from the eigenvalues λ of the interface Jacobian (the
//! simulators' directional derivatives). A scheme that extrapolates the loop's values with a
//! polynomial of degree p through the last p + 1 samples passes an error e as
//! e_{n+1} = μ Σ_k c_k e_{n−k}, c = (1), (2, −1), (3, −3, 1) for p = 0, 1, 2, with μ = λ for Jacobi
//! and μ = λ² for Gauss–Seidel of two simulators (the second takes the first's new values). The
//! growth is the largest root of z^{p+1} = μ Σ_k c_k z^{p−k}; at 1 or more the scheme diverges (the
//! added-mass instability; for a real negative μ, as for Gauss–Seidel on the wheel–rail loop:
//! |μ| ≥ 1, 1/3, 1/7 for p = 0, 1, 2). The model takes both sides to extrapolate alike and leaves
//! out the simulators' own step responses: a screen for the loop, not a proof of stability.

use nalgebra::Complex;

use crate::interface::AlgebraicLoop;
use crate::observer::Observer;
use crate::system::System;
use crate::{Error, Result};

/// Stops a run whose loop error would grow from step to step.
#[derive(Clone, Debug)]
pub struct StabilityGuard {
    lp: Option<AlgebraicLoop>,
    every: usize,
    degree: usize,
    sequential: bool,
    /// The largest growth per step seen.
    pub largest: f64,
}

/// The largest |root| of z^{p+1} = μ Σ_k c_k z^{p−k} (Durand–Kerner iteration; p ≤ 2).
pub fn growth_per_step(mu: Complex<f64>, degree: usize) -> f64 {
    let c: &[f64] = match degree {
        0 => &[1.0],
        1 => &[2.0, -1.0],
        _ => &[3.0, -3.0, 1.0],
    };
    let n = c.len();
    // Monic polynomial z^n + a_1 z^{n−1} + … + a_n with a_k = −μ c_{k−1}.
    let a: Vec<Complex<f64>> = c.iter().map(|&ck| -mu * ck).collect();
    let p = |z: Complex<f64>| a.iter().fold(Complex::new(1.0, 0.0), |acc, ak| acc * z + ak);
    let mut roots: Vec<Complex<f64>> =
        (0..n).map(|k| Complex::new(0.4, 0.9).powu(k as u32) * (1.0 + mu.norm())).collect();
    for _ in 0..500 {
        let mut moved = 0.0f64;
        for i in 0..n {
            let mut denominator = Complex::new(1.0, 0.0);
            for j in (0..n).filter(|&j| j != i) {
                denominator *= roots[i] - roots[j];
            }
            let step = p(roots[i]) / denominator;
            roots[i] -= step;
            moved = moved.max(step.norm());
        }
        if moved <= 1e-14 * (1.0 + mu.norm()) || !moved.is_finite() {
            break;
        }
    }
    roots.iter().map(|r| r.norm()).fold(0.0, crate::interface::nan_max)
}

impl StabilityGuard {
    /// Checks at step 0 and every `every` steps (the Jacobian changes as the system moves: the
    /// contacts of a train enter the bridge one by one), for a scheme of extrapolation `degree` that
    /// steps the simulators at once (Jacobi) or one after the other (`sequential`: Gauss–Seidel).
    pub fn new(every: usize, degree: usize, sequential: bool) -> Self {
        StabilityGuard { lp: None, every: every.max(1), degree, sequential, largest: 0.0 }
    }
}

impl Observer for StabilityGuard {
    fn looks_at(&self, step: usize) -> bool {
        step % self.every == 0
    }

    fn needs_consistent_interface(&self) -> bool {
        false
    }

    fn observe(&mut self, step: usize, _t: f64, sim: &mut System) -> Result<()> {
        if !self.looks_at(step) {
            return Ok(());
        }
        let lp = self.lp.get_or_insert_with(|| sim.find_loop());
        if lp.is_empty() {
            return Ok(());
        }
        let j = sim.loop_jacobian(lp)?;
        let (degree, sequential) = (self.degree, self.sequential);
        let gain = j
            .complex_eigenvalues()
            .iter()
            .map(|&l| growth_per_step(if sequential { l * l } else { l }, degree))
            .fold(0.0, crate::interface::nan_max);
        self.largest = self.largest.max(gain);
        if gain.is_nan() || gain >= 1.0 {
            let through = lp.connections.iter().map(|&c| sim.connections()[c].to.name.clone()).collect::<Vec<_>>();
            let through = if through.len() > 4 {
                format!("{}, … ({} connections)", through[..4].join(", "), through.len())
            } else {
                through.join(", ")
            };
            return Err(Error::Unstable { gain, through });
        }
        Ok(())
    }
}
