//! Input polynomials from output samples at communication points: the value and first two time
//! derivatives at the start of a step of the polynomial through the most recent samples (Newton's
//! divided differences, any spacing). Through past samples only it extrapolates (Jacobi, the first
//! FMU of Gauss–Seidel); with the sample at the step's end it interpolates (the second FMU).

/// The last few (t, value) samples of one signal, in a ring (no shifting on a push).
#[derive(Clone, Debug, Default)]
pub struct History {
    samples: [(f64, f64); 4],
    newest: usize,
    len: usize,
}

impl History {
    /// The k-th newest sample (0: the newest); k < len.
    #[inline]
    fn nth_newest(&self, k: usize) -> (f64, f64) {
        self.samples[(self.newest + 4 - k) & 3]
    }

    /// Adds a sample (a repeated time replaces the newest).
    #[inline]
    pub fn push(&mut self, t: f64, value: f64) {
        if self.len > 0 && self.samples[self.newest].0 == t {
            self.samples[self.newest].1 = value;
            return;
        }
        self.newest = (self.newest + 1) & 3;
        self.samples[self.newest] = (t, value);
        self.len = (self.len + 1).min(4);
    }

    /// Drops samples after time t (after a rollback).
    pub fn truncate_after(&mut self, t: f64) {
        while self.len > 0 && self.samples[self.newest].0 > t {
            self.newest = (self.newest + 3) & 3;
            self.len -= 1;
        }
    }

    /// The sample value at time t (the newest at or before t).
    pub fn value_at(&self, t: f64) -> f64 {
        (0..self.len).map(|k| self.nth_newest(k)).find(|(ts, _)| *ts <= t).map_or(0.0, |(_, v)| v)
    }

    /// (value_at(t0), value_at(t1)) for the step [t0, t1] that ends at the newest sample.
    #[inline]
    pub fn step_ends(&self, t0: f64, t1: f64) -> (f64, f64) {
        if self.len >= 2 && self.samples[self.newest].0 == t1 && self.nth_newest(1).0 == t0 {
            (self.nth_newest(1).1, self.samples[self.newest].1)
        } else {
            (self.value_at(t0), self.value_at(t1))
        }
    }

    /// Samples held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether it holds no sample.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The newest value.
    pub fn latest(&self) -> f64 {
        if self.len == 0 { 0.0 } else { self.samples[self.newest].1 }
    }

    /// Value, first and second derivative at `t0` of the polynomial of degree ≤ `degree` through the
    /// newest degree + 1 samples (fewer if fewer exist).
    #[inline(always)]
    pub fn taylor(&self, t0: f64, degree: usize) -> [f64; 3] {
        self.taylor_with(&self.weights(t0, degree), t0, degree)
    }

    /// The weights of [`History::taylor`] at `t0` for this history's sample times; they serve every
    /// history sampled at the same times (all connections of a system are).
    pub fn weights(&self, t0: f64, degree: usize) -> TaylorWeights {
        let n = (degree + 1).min(self.len);
        let mut times = [0.0; 3];
        for (k, time) in times.iter_mut().enumerate().take(n) {
            *time = self.nth_newest(k).0;
        }
        let mut w = [[0.0; 3]; 3];
        if n >= 1 {
            w[0][0] = 1.0;
        }
        if n >= 2 {
            // Newton's form p = a0 + a1 u + a2 u v (u = t0 − x0, v = t0 − x1), a_j linear in the samples.
            let [x0, x1, x2] = times;
            let (u, v) = (t0 - x0, t0 - x1);
            let h01 = 1.0 / (x0 - x1);
            let a1 = [h01, -h01, 0.0];
            let a2 = if n == 3 {
                let (h12, h02) = (1.0 / (x1 - x2), 1.0 / (x0 - x2));
                [h02 * h01, -h02 * (h01 + h12), h02 * h12]
            } else {
                [0.0; 3]
            };
            for j in 0..3 {
                w[0][j] += a1[j] * u + a2[j] * u * v;
                w[1][j] = a1[j] + a2[j] * (u + v);
                w[2][j] = 2.0 * a2[j];
            }
        }
        TaylorWeights { times, n, w }
    }

    /// [`History::taylor`] with weights made at (t0, degree) for another history: used when the
    /// sample times are the same, else the polynomial is formed afresh.
    #[inline(always)]
    pub fn taylor_with(&self, weights: &TaylorWeights, t0: f64, degree: usize) -> [f64; 3] {
        let (n, x, w) = (weights.n, &weights.times, &weights.w);
        let same = (degree + 1).min(self.len) == n;
        let (s0, s1, s2) = (self.samples[self.newest], self.nth_newest(1), self.nth_newest(2));
        match n {
            1 if same && s0.0 == x[0] => [s0.1, 0.0, 0.0],
            2 if same && s0.0 == x[0] && s1.0 == x[1] => {
                [w[0][0] * s0.1 + w[0][1] * s1.1, w[1][0] * s0.1 + w[1][1] * s1.1, 0.0]
            }
            3 if same && s0.0 == x[0] && s1.0 == x[1] && s2.0 == x[2] => {
                let y = [s0.1, s1.1, s2.1];
                let dot = |r: &[f64; 3]| r[0] * y[0] + r[1] * y[1] + r[2] * y[2];
                [dot(&w[0]), dot(&w[1]), dot(&w[2])]
            }
            0 if self.len == 0 => [0.0; 3],
            _ => self.taylor_at_own_times(t0, degree),
        }
    }

    #[cold]
    fn taylor_at_own_times(&self, t0: f64, degree: usize) -> [f64; 3] {
        self.taylor_with(&self.weights(t0, degree), t0, degree)
    }
}

/// The value and the first two derivatives at a time t0 as linear combinations of the newest samples
/// (`w[order][k]` for the k-th newest), for given sample times.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TaylorWeights {
    times: [f64; 3],
    n: usize,
    w: [[f64; 3]; 3],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomials_are_reproduced_exactly() {
        let p = |t: f64| 1.0 + 2.0 * t - 3.0 * t * t;
        let mut h = History::default();
        for t in [0.0, 0.1, 0.25, 0.3] {
            h.push(t, p(t));
        }
        let [v, d1, d2] = h.taylor(0.3, 2);
        assert!((v - p(0.3)).abs() < 1e-12 && (d1 - (2.0 - 6.0 * 0.3)).abs() < 1e-10 && (d2 + 6.0).abs() < 1e-9);
        // Interpolation: expand at an interior node.
        let [v, d1, _] = h.taylor(0.25, 2);
        assert!((v - p(0.25)).abs() < 1e-12 && (d1 - (2.0 - 6.0 * 0.25)).abs() < 1e-10);
        assert_eq!(h.taylor(0.3, 0), [p(0.3), 0.0, 0.0]);
    }

    #[test]
    fn weights_of_one_history_serve_another_sampled_at_the_same_times() {
        let times = [0.0, 0.1, 0.25, 0.3];
        let (mut a, mut b, mut c) = (History::default(), History::default(), History::default());
        for (k, &t) in times.iter().enumerate() {
            a.push(t, (3.0 * t).sin());
            b.push(t, 1.0 + t * t - 4.0 * t);
            c.push(t + if k == 3 { 1e-3 } else { 0.0 }, 1.0 + t * t - 4.0 * t);
        }
        for degree in 0..=2 {
            let w = a.weights(0.3, degree);
            assert_eq!(b.taylor_with(&w, 0.3, degree), b.taylor(0.3, degree));
            // Other times: formed afresh, not with the wrong weights.
            assert_eq!(c.taylor_with(&w, 0.3, degree), c.taylor(0.3, degree));
        }
        assert_ne!(c.taylor(0.3, 2), b.taylor(0.3, 2));
    }

    #[test]
    fn fewer_samples_lower_the_degree() {
        let mut h = History::default();
        h.push(0.0, 5.0);
        assert_eq!(h.taylor(0.0, 2), [5.0, 0.0, 0.0]);
        h.push(1.0, 7.0);
        assert_eq!(h.taylor(1.0, 2), [7.0, 2.0, 0.0]);
        h.truncate_after(0.5);
        assert_eq!(h.latest(), 5.0);
    }
}
