//! DOP853: an adaptive explicit Runge–Kutta integrator of order 8 with error control and a 7th-order
//! dense output (Hairer, Nørsett, Wanner, *Solving ODEs I*, §II.10).
//!
//! Written for the reference solutions: it integrates over one interval at a time (the caller splits
//! the time axis at the events where a vehicle enters or leaves the span, so no step crosses a jump in
//! the right-hand side) and hands out the solution at requested sample times by the dense output.

#[allow(clippy::excessive_precision)] // the published digits, kept as printed
mod tableau;

use tableau::{A, C, D, E3, E5, STAGES, STAGES_EXTENDED};

/// A system of first-order ODEs y' = f(t, y).
pub trait OdeSystem {
    /// The length of the state vector.
    fn dimension(&self) -> usize;
    /// Writes f(t, y) into `dydt`.
    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]);
}

/// Error tolerances: a component's local error must stay below `atol + rtol · |y|`. (With atol = 0
/// the test is purely relative and cannot start from a state that is zero.)
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance, in the units of the state.
    pub atol: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances { rtol: 1e-10, atol: 1e-14 }
    }
}

/// Why an integration stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// The error estimate became NaN or infinite (a NaN parameter, or a blow-up).
    #[error("the solution is not finite at t = {t} s")]
    NotFinite {
        /// Time of the failed step.
        t: f64,
    },
    /// The step size fell below the resolution of t: the problem is too stiff for the tolerance.
    #[error("step size {h:e} s too small at t = {t} s")]
    StepTooSmall {
        /// Time of the failed step.
        t: f64,
        /// The step size that was refused.
        h: f64,
    },
    /// More steps than allowed.
    #[error("more than {max_steps} steps needed before t = {t} s")]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// The limit.
        max_steps: usize,
    },
}

/// Counters of the work done.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Statistics {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Evaluations of the right-hand side.
    pub evaluations: usize,
}

const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;
/// Step-size exponent −1/(q+1) for the error estimator of order q = 7.
const ERROR_EXPONENT: f64 = -1.0 / 8.0;

/// The integrator with its work space; reuse it across intervals to keep the step size.
pub struct Dop853 {
    tolerances: Tolerances,
    max_steps: usize,
    n: usize,
    /// Stage derivatives, `STAGES_EXTENDED` rows of n.
    k: Vec<f64>,
    y_stage: Vec<f64>,
    y_new: Vec<f64>,
    /// Dense-output coefficients, 7 rows of n.
    dense: Vec<f64>,
    h_next: Option<f64>,
    stats: Statistics,
    /// Error-scale groups: ranges of components that share one magnitude (see [`Dop853::with_groups`]).
    groups: Vec<std::ops::Range<usize>>,
    /// Per-component weights of the error groups.
    weights: Vec<f64>,
    /// Per-component error scale of the current step.
    scale: Vec<f64>,
    /// Error estimates of the current step (scratch).
    err5: Vec<f64>,
    err3: Vec<f64>,
}

impl Dop853 {
    /// An integrator for systems of dimension `n`.
    pub fn new(tolerances: Tolerances, n: usize) -> Self {
        Dop853 {
            tolerances,
            max_steps: 50_000_000,
            n,
            k: vec![0.0; STAGES_EXTENDED * n],
            y_stage: vec![0.0; n],
            y_new: vec![0.0; n],
            dense: vec![0.0; 7 * n],
            h_next: None,
            stats: Statistics::default(),
            groups: (0..n).map(|i| i..i + 1).collect(),
            weights: vec![1.0; n],
            scale: vec![0.0; n],
            err5: vec![0.0; n],
            err3: vec![0.0; n],
        }
    }

    /// Starts with step size `h` instead of Hairer's estimate (which depends on the scale of the
    /// state, so that a scaled problem would take different steps).
    pub fn with_initial_step(mut self, h: f64) -> Self {
        assert!(h > 0.0 && h.is_finite(), "initial step must be > 0");
        self.h_next = Some(h);
        self
    }

    /// Measures the error of groups of components against the group's largest weighted magnitude:
    /// scale_i = w_i · (atol + rtol · max_{j in group} max(|y_j|, |y_new_j|) / w_j). By default every
    /// component is its own group with weight 1 (the usual mixed error test). For a beam's modes, one
    /// group of all q_n (weight 1) and q̇_n (weight ω_n) measures the error in the energy norm of the
    /// deflection they sum to, instead of each mode's own, much smaller, amplitude. Components in no
    /// group are scaled by themselves.
    pub fn with_error_groups(mut self, groups: Vec<std::ops::Range<usize>>, weights: Vec<f64>) -> Self {
        assert_eq!(weights.len(), self.n, "one weight per component");
        assert!(weights.iter().all(|w| *w > 0.0 && w.is_finite()), "weights must be > 0");
        let mut covered = vec![false; self.n];
        for g in &groups {
            assert!(g.end <= self.n, "group {g:?} outside the state");
            for c in g.clone() {
                assert!(!covered[c], "component {c} in two groups");
                covered[c] = true;
            }
        }
        self.groups = groups;
        self.groups.extend((0..self.n).filter(|&i| !covered[i]).map(|i| i..i + 1));
        self.weights = weights;
        self
    }

    /// The work done so far.
    pub fn statistics(&self) -> Statistics {
        self.stats
    }

    /// Integrates `y` from `t0` to `t1` (t1 > t0) in place. For each time in `samples` (ascending, in
    /// (t0, t1]) `on_sample(index, t, y(t))` is called with the dense-output value.
    pub fn integrate<S: OdeSystem>(
        &mut self,
        system: &mut S,
        t0: f64,
        y: &mut [f64],
        t1: f64,
        samples: &[f64],
        mut on_sample: impl FnMut(usize, f64, &[f64]),
    ) -> Result<(), IntegrationError> {
        let n = self.n;
        assert_eq!(y.len(), n, "state length");
        assert_eq!(system.dimension(), n, "system dimension");
        if t1 <= t0 {
            return Ok(());
        }
        if t1 - t0 < 10.0 * (next_up(t0.abs()) - t0.abs()) {
            // An interval below the resolution of t (two events a rounding error apart): nothing moves.
            for (i, &ts) in samples.iter().enumerate() {
                on_sample(i, ts, y);
            }
            return Ok(());
        }
        let mut t = t0;
        system.derivative(t, y, &mut self.k[..n]);
        self.stats.evaluations += 1;
        let mut h = match self.h_next {
            Some(h) => h,
            None => self.initial_step(system, t, y, t1 - t0),
        };
        let mut next_sample = 0;
        let mut rejected_last = false;
        while t < t1 {
            if self.stats.accepted + self.stats.rejected >= self.max_steps {
                return Err(IntegrationError::TooManySteps { t, max_steps: self.max_steps });
            }
            let min_step = 10.0 * (next_up(t) - t);
            if h < min_step {
                return Err(IntegrationError::StepTooSmall { t, h });
            }
            let mut t_new = t + h;
            if t_new >= t1 || t1 - t_new < min_step {
                t_new = t1;
            }
            let h_step = t_new - t;
            let error = self.attempt(system, t, y, h_step);
            if error.is_nan() || self.y_new.iter().any(|v| !v.is_finite()) {
                return Err(IntegrationError::NotFinite { t });
            }
            if error <= 1.0 {
                self.stats.accepted += 1;
                let mut factor =
                    if error == 0.0 { MAX_FACTOR } else { MAX_FACTOR.min(SAFETY * error.powf(ERROR_EXPONENT)) };
                if rejected_last {
                    factor = factor.min(1.0);
                }
                rejected_last = false;
                if next_sample < samples.len() && samples[next_sample] <= t_new {
                    self.prepare_dense(system, t, y, h_step);
                    while next_sample < samples.len() && samples[next_sample] <= t_new {
                        let ts = samples[next_sample];
                        if ts == t_new {
                            on_sample(next_sample, ts, &self.y_new);
                        } else {
                            self.dense_value(y, (ts - t) / h_step);
                            on_sample(next_sample, ts, &self.y_stage);
                        }
                        next_sample += 1;
                    }
                }
                y.copy_from_slice(&self.y_new);
                self.k.copy_within(STAGES * n..(STAGES + 1) * n, 0);
                t = t_new;
                // A step clipped to t1 says nothing new about the step size: keep the proposal.
                if t_new < t1 {
                    h = h_step * factor;
                }
            } else {
                self.stats.rejected += 1;
                rejected_last = true;
                h = h_step * MIN_FACTOR.max(SAFETY * error.powf(ERROR_EXPONENT));
            }
        }
        self.h_next = Some(h);
        Ok(())
    }

    /// One step of size h from (t, y) with k[0] = f(t, y): writes y_new and k[1..=12], and returns the
    /// scaled error norm (≤ 1 means acceptable).
    fn attempt<S: OdeSystem>(&mut self, system: &mut S, t: f64, y: &[f64], h: f64) -> f64 {
        let n = self.n;
        for s in 1..=STAGES {
            self.combine(y, h, s, s);
            if s == STAGES {
                self.y_new.copy_from_slice(&self.y_stage);
            }
            let (_, rest) = self.k.split_at_mut(s * n);
            system.derivative(t + C[s] * h, &self.y_stage, &mut rest[..n]);
        }
        self.stats.evaluations += STAGES;
        let tol = self.tolerances;
        for g in &self.groups {
            let magnitude = g.clone().fold(0.0f64, |m, i| m.max(y[i].abs().max(self.y_new[i].abs()) / self.weights[i]));
            for i in g.clone() {
                self.scale[i] = self.weights[i] * (tol.atol + tol.rtol * magnitude);
            }
        }
        self.err5.fill(0.0);
        self.err3.fill(0.0);
        add_stages(&mut self.err5, &self.k, &E5, 1.0);
        add_stages(&mut self.err3, &self.k, &E3, 1.0);
        let (mut err5, mut err3) = (0.0, 0.0);
        for i in 0..n {
            let (scale, e5, e3) = (self.scale[i], self.err5[i], self.err3[i]);
            if scale > 0.0 {
                err5 += (e5 / scale).powi(2);
                err3 += (e3 / scale).powi(2);
            } else if e5 != 0.0 || e3 != 0.0 {
                // atol = 0 and a component leaving zero: no step is small enough to be sure of it.
                return f64::INFINITY;
            }
        }
        if err5 == 0.0 && err3 == 0.0 {
            return 0.0;
        }
        h.abs() * err5 / ((err5 + 0.01 * err3) * n as f64).sqrt()
    }

    /// y_stage = y + h Σ_{j<stages} A[row][j] k_j.
    fn combine(&mut self, y: &[f64], h: f64, row: usize, stages: usize) {
        self.y_stage.copy_from_slice(y);
        add_stages(&mut self.y_stage, &self.k, &A[row][..stages], h);
    }

    /// Computes the three extra stages and the dense-output coefficients of the accepted step.
    fn prepare_dense<S: OdeSystem>(&mut self, system: &mut S, t: f64, y: &[f64], h: f64) {
        let n = self.n;
        for s in STAGES + 1..STAGES_EXTENDED {
            self.combine(y, h, s, s);
            let (_, rest) = self.k.split_at_mut(s * n);
            system.derivative(t + C[s] * h, &self.y_stage, &mut rest[..n]);
        }
        self.stats.evaluations += STAGES_EXTENDED - STAGES - 1;
        for i in 0..n {
            let dy = self.y_new[i] - y[i];
            let f_old = self.k[i];
            let f_new = self.k[STAGES * n + i];
            self.dense[i] = dy;
            self.dense[n + i] = h * f_old - dy;
            self.dense[2 * n + i] = 2.0 * dy - h * (f_new + f_old);
        }
        for (r, d) in D.iter().enumerate() {
            let row = &mut self.dense[(3 + r) * n..(4 + r) * n];
            row.fill(0.0);
            add_stages(row, &self.k, d, h);
        }
    }

    /// Writes the dense output at θ = (t − t_old)/h ∈ [0, 1] into y_stage.
    fn dense_value(&mut self, y_old: &[f64], theta: f64) {
        let n = self.n;
        for i in 0..n {
            let mut v = 0.0;
            for r in (0..7).rev() {
                v += self.dense[r * n + i];
                v *= if r % 2 == 0 { theta } else { 1.0 - theta };
            }
            self.y_stage[i] = y_old[i] + v;
        }
    }

    /// Hairer's starting step (Solving ODEs I, §II.4), with k[0] = f(t, y).
    fn initial_step<S: OdeSystem>(&mut self, system: &mut S, t: f64, y: &[f64], span: f64) -> f64 {
        let n = self.n;
        let tol = self.tolerances;
        let scale = |v: f64| tol.atol + tol.rtol * v.abs();
        let rms = |f: &dyn Fn(usize) -> f64| ((0..n).map(|i| f(i).powi(2)).sum::<f64>() / n as f64).sqrt();
        let d0 = rms(&|i| y[i] / scale(y[i]));
        let d1 = rms(&|i| self.k[i] / scale(y[i]));
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        let h0 = h0.min(span);
        for i in 0..n {
            self.y_stage[i] = y[i] + h0 * self.k[i];
        }
        let (_, rest) = self.k.split_at_mut(n);
        system.derivative(t + h0, &self.y_stage, &mut rest[..n]);
        self.stats.evaluations += 1;
        let d2 = rms(&|i| (self.k[n + i] - self.k[i]) / scale(y[i])) / h0;
        let h1 = if d1 <= 1e-15 && d2 <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(1.0 / 8.0) };
        (100.0 * h0).min(h1).min(span)
    }
}

/// out += h Σ_j c_j k_j over the stages with c_j ≠ 0 (`k` holds the stages one after the other).
/// Compiled also for wider vector units, chosen at run time; the arithmetic is the same in each (no
/// reassociation, no fused multiply-add), so the results are too.
#[multiversion::multiversion(targets("x86_64+avx512f+avx2", "x86_64+avx2", "aarch64+neon"))]
fn add_stages(out: &mut [f64], k: &[f64], coefficients: &[f64], h: f64) {
    let n = out.len();
    for (j, &c) in coefficients.iter().enumerate() {
        if c != 0.0 {
            let hc = h * c;
            for (o, kj) in out.iter_mut().zip(&k[j * n..(j + 1) * n]) {
                *o += hc * kj;
            }
        }
    }
}

/// The next representable f64 above a finite x.
fn next_up(x: f64) -> f64 {
    let bits = x.to_bits();
    if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(bits + 1)
    } else {
        f64::from_bits(bits - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y'' = −ω² y as a first-order system.
    struct Oscillator(f64);
    impl OdeSystem for Oscillator {
        fn dimension(&self) -> usize {
            2
        }
        fn derivative(&mut self, _t: f64, y: &[f64], d: &mut [f64]) {
            d[0] = y[1];
            d[1] = -self.0 * self.0 * y[0];
        }
    }

    fn solve(tol: f64, samples: &[f64]) -> (Vec<f64>, Statistics) {
        let mut dop = Dop853::new(Tolerances { rtol: tol, atol: tol }, 2);
        let mut y = [1.0, 0.0];
        let mut out = vec![0.0; samples.len()];
        dop.integrate(&mut Oscillator(2.0), 0.0, &mut y, 10.0, samples, |i, _, v| out[i] = v[0]).unwrap();
        (out, dop.statistics())
    }

    #[test]
    fn oscillator_meets_tolerance_at_steps_and_between() {
        let samples: Vec<f64> = (1..=100).map(|k| k as f64 * 0.1).collect();
        for tol in [1e-6, 1e-9, 1e-12] {
            let (out, _) = solve(tol, &samples);
            let worst = samples.iter().zip(&out).map(|(t, v)| (v - (2.0 * t).cos()).abs()).fold(0.0, f64::max);
            // Global error over ~3 periods stays within a small multiple of the local tolerance.
            assert!(worst < 50.0 * tol, "tol {tol}: error {worst}");
        }
    }

    /// The work grows like tol^(−1/8) for an 8th-order method: a factor 1e-8 in tolerance costs about
    /// 10× the steps (a 4th-order method would need 100×).
    #[test]
    fn step_count_reflects_order_eight() {
        let (_, coarse) = solve(1e-5, &[]);
        let (_, fine) = solve(1e-13, &[]);
        let ratio = fine.accepted as f64 / coarse.accepted as f64;
        assert!(ratio > 5.0 && ratio < 20.0, "ratio {ratio}");
    }

    /// Dense output is of order 7: with a fixed number of steps, halving h cuts the interpolation error
    /// by about 2^8 (local error of the interpolant O(h^8)).
    #[test]
    fn dense_output_order() {
        struct Exp;
        impl OdeSystem for Exp {
            fn dimension(&self) -> usize {
                1
            }
            fn derivative(&mut self, t: f64, _y: &[f64], d: &mut [f64]) {
                d[0] = (3.0 * t).cos();
            }
        }
        let error = |h: f64| {
            let mut dop = Dop853::new(Tolerances { rtol: 1.0, atol: 1.0 }, 1);
            dop.h_next = Some(h);
            // A loose tolerance keeps the given step: the one step covers [0, h].
            let mut y = [0.0];
            let mut v = 0.0;
            dop.integrate(&mut Exp, 0.0, &mut y, h, &[0.37 * h], |_, _, s| v = s[0]).unwrap();
            (v - (3.0 * 0.37 * h).sin() / 3.0).abs()
        };
        let (e1, e2) = (error(1.0), error(0.5));
        let order = (e1 / e2).log2();
        assert!(order > 7.5, "local interpolation order {order} ({e1:e}, {e2:e})");
    }

    #[test]
    fn nan_is_reported() {
        struct Bad;
        impl OdeSystem for Bad {
            fn dimension(&self) -> usize {
                1
            }
            fn derivative(&mut self, _t: f64, _y: &[f64], d: &mut [f64]) {
                d[0] = f64::NAN;
            }
        }
        let mut dop = Dop853::new(Tolerances::default(), 1);
        let r = dop.integrate(&mut Bad, 0.0, &mut [0.0], 1.0, &[], |_, _, _| {});
        assert!(matches!(r, Err(IntegrationError::NotFinite { .. })));
    }
}
