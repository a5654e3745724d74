//! Accelerations of the implicit scheme's fixed-point iteration x ← G(x) (the preCICE menu):
//! constant under-relaxation, Aitken's dynamic relaxation, and interface quasi-Newton with an inverse
//! Jacobian from least squares (IQN-ILS, Degroote et al. 2009), reusing columns of past steps.

use nalgebra::{DMatrix, DVector};

/// Updates the guess from the fixed-point map's output.
pub trait Accelerator {
    /// A name for reports.
    fn name(&self) -> String;
    /// A new macro step begins.
    fn start_step(&mut self);
    /// New guess from the old one and G(old); `scale` makes the components comparable.
    fn update(&mut self, guess: &mut Vec<f64>, output: &[f64], scale: &[f64]);
}

/// x ← x + ω (G(x) − x).
pub struct Constant {
    /// ω in (0, 1].
    pub relaxation: f64,
}

impl Accelerator for Constant {
    fn name(&self) -> String {
        format!("constant relaxation {}", self.relaxation)
    }
    fn start_step(&mut self) {}
    fn update(&mut self, guess: &mut Vec<f64>, output: &[f64], _: &[f64]) {
        for (x, g) in guess.iter_mut().zip(output) {
            *x += self.relaxation * (g - *x);
        }
    }
}

/// Aitken's Δ² with the dynamic factor ω_k = −ω_{k−1} r_{k−1}·(r_k − r_{k−1}) / |r_k − r_{k−1}|².
pub struct Aitken {
    /// ω of the first iteration of each step.
    pub initial: f64,
    omega: f64,
    previous: Option<Vec<f64>>,
}

impl Aitken {
    /// Starting from ω = `initial`.
    pub fn new(initial: f64) -> Self {
        Aitken { initial, omega: initial, previous: None }
    }
}

impl Accelerator for Aitken {
    fn name(&self) -> String {
        "aitken".into()
    }
    fn start_step(&mut self) {
        self.omega = self.initial;
        self.previous = None;
    }
    fn update(&mut self, guess: &mut Vec<f64>, output: &[f64], scale: &[f64]) {
        let r: Vec<f64> = output.iter().zip(guess.iter()).zip(scale).map(|((g, x), s)| (g - x) / s).collect();
        if let Some(prev) = &self.previous {
            let (mut num, mut den) = (0.0, 0.0);
            for (a, b) in prev.iter().zip(&r) {
                num += a * (b - a);
                den += (b - a) * (b - a);
            }
            if den > 0.0 {
                self.omega = -self.omega * num / den;
            }
        }
        for ((x, ri), s) in guess.iter_mut().zip(&r).zip(scale) {
            *x += self.omega * ri * s;
        }
        self.previous = Some(r);
    }
}

/// IQN-ILS: x_{k+1} = G(x_k) + W α with α = argmin |V α + r_k|, V and W the differences of the scaled
/// residuals and outputs of earlier iterations (of this and the last `reuse` steps).
pub struct IqnIls {
    /// ω of a first iteration without columns.
    pub relaxation: f64,
    /// Steps whose columns are kept.
    pub reuse: usize,
    columns: Vec<Vec<(Vec<f64>, Vec<f64>)>>,
    last: Option<(Vec<f64>, Vec<f64>)>,
}

impl IqnIls {
    /// With first-iteration relaxation ω and columns of `reuse` past steps.
    pub fn new(relaxation: f64, reuse: usize) -> Self {
        IqnIls { relaxation, reuse, columns: vec![vec![]], last: None }
    }
}

impl Accelerator for IqnIls {
    fn name(&self) -> String {
        format!("iqn-ils, reuse {}", self.reuse)
    }

    fn start_step(&mut self) {
        self.last = None;
        if self.columns.last().is_some_and(|c| !c.is_empty()) {
            self.columns.push(vec![]);
        }
        while self.columns.len() > self.reuse + 1 {
            self.columns.remove(0);
        }
    }

    fn update(&mut self, guess: &mut Vec<f64>, output: &[f64], scale: &[f64]) {
        let n = guess.len();
        let r: Vec<f64> = (0..n).map(|i| (output[i] - guess[i]) / scale[i]).collect();
        let g: Vec<f64> = (0..n).map(|i| output[i] / scale[i]).collect();
        if let Some((r_old, g_old)) = &self.last {
            let dv: Vec<f64> = r.iter().zip(r_old).map(|(a, b)| a - b).collect();
            let dw: Vec<f64> = g.iter().zip(g_old).map(|(a, b)| a - b).collect();
            self.columns.last_mut().expect("a current step").push((dv, dw));
        }
        self.last = Some((r.clone(), g.clone()));
        let all: Vec<&(Vec<f64>, Vec<f64>)> = self.columns.iter().rev().flatten().take(n).collect();
        if all.is_empty() {
            for i in 0..n {
                guess[i] += self.relaxation * (output[i] - guess[i]);
            }
            return;
        }
        let v = DMatrix::from_fn(n, all.len(), |i, j| all[j].0[i]);
        let w = DMatrix::from_fn(n, all.len(), |i, j| all[j].1[i]);
        let rhs = -DVector::from_vec(r);
        // Columns that are (nearly) dependent are filtered by the pseudo-inverse.
        let svd = v.svd(true, true);
        let cutoff = 1e-12 * svd.singular_values.max();
        let alpha = svd.solve(&rhs, cutoff).unwrap_or_else(|_| DVector::zeros(all.len()));
        let correction = w * alpha;
        for i in 0..n {
            guess[i] = output[i] + correction[i] * scale[i];
        }
    }
}
