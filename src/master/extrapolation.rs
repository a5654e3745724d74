//! Input polynomials from output samples at communication points: the value and first two time
//! derivatives at the start of a step of the polynomial through the most recent samples (Newton's
//! divided differences, any spacing). Through past samples only it extrapolates (Jacobi, the first
//! FMU of Gauss–Seidel); with the sample at the step's end it interpolates (the second FMU).

/// The last few (t, value) samples of one signal, newest last.
#[derive(Clone, Debug, Default)]
pub struct History {
    samples: [(f64, f64); 4],
    len: usize,
}

impl History {
    /// Adds a sample (a repeated time replaces the newest).
    pub fn push(&mut self, t: f64, value: f64) {
        if self.len > 0 && self.samples[self.len - 1].0 == t {
            self.samples[self.len - 1].1 = value;
            return;
        }
        if self.len == self.samples.len() {
            self.samples.rotate_left(1);
            self.len -= 1;
        }
        self.samples[self.len] = (t, value);
        self.len += 1;
    }

    /// Drops samples after time t (after a rollback).
    pub fn truncate_after(&mut self, t: f64) {
        while self.len > 0 && self.samples[self.len - 1].0 > t {
            self.len -= 1;
        }
    }

    /// The sample value at time t (the newest at or before t).
    pub fn value_at(&self, t: f64) -> f64 {
        self.samples[..self.len].iter().rev().find(|(ts, _)| *ts <= t).map_or(0.0, |(_, v)| *v)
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
        if self.len == 0 { 0.0 } else { self.samples[self.len - 1].1 }
    }

    /// Value, first and second derivative at `t0` of the polynomial of degree ≤ `degree` through the
    /// newest degree + 1 samples (fewer if fewer exist).
    pub fn taylor(&self, t0: f64, degree: usize) -> [f64; 3] {
        let n = (degree + 1).min(self.len);
        if n == 0 {
            return [0.0; 3];
        }
        let (mut x, mut y) = ([0.0; 3], [0.0; 3]);
        for k in 0..n {
            (x[k], y[k]) = self.samples[self.len - 1 - k];
        }
        // Newton coefficients a0, a1, a2 on nodes x0, x1 (newest first).
        let a0 = y[0];
        let a1 = if n > 1 { (y[0] - y[1]) / (x[0] - x[1]) } else { 0.0 };
        let a2 = if n > 2 {
            let d12 = (y[1] - y[2]) / (x[1] - x[2]);
            (a1 - d12) / (x[0] - x[2])
        } else {
            0.0
        };
        let (u, w) = (t0 - x[0], if n > 1 { t0 - x[1] } else { 0.0 });
        [a0 + a1 * u + a2 * u * w, a1 + a2 * (u + w), 2.0 * a2]
    }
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
