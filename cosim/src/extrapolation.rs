//! Input polynomials from output samples at communication points: the value and first two time
//! derivatives at the start of a step of the polynomial through the most recent samples (Newton's
//! form, any spacing). Through past samples only it extrapolates (Jacobi, the first FMU of
//! Gauss–Seidel); with the sample at the step's end it interpolates (the second FMU).
//!
//! The samples of one FMU's connected outputs are kept together, one row per communication point,
//! so that an FMU's outputs are read straight into a row and the polynomial weights, which depend on
//! the sample times only, are formed once for all of them.

/// The last few rows of samples of one FMU's connected outputs, newest last, in a ring.
#[derive(Clone, Debug, Default)]
pub struct SampleRing {
    times: [f64; 4],
    /// Row r holds columns `r * width .. (r + 1) * width`.
    values: Vec<f64>,
    width: usize,
    newest: usize,
    len: usize,
    /// Columns restarted at a discontinuity, with its time, while their rows since do not yet fill a
    /// polynomial of the highest degree: their polynomials use those rows only.
    restarted: Vec<(usize, f64)>,
}

impl SampleRing {
    /// A ring for `width` signals.
    pub fn new(width: usize) -> Self {
        SampleRing { values: vec![0.0; 4 * width], width, ..Default::default() }
    }

    /// Ring slot of the k-th newest row (0: the newest); k < len.
    #[inline(always)]
    fn slot(&self, k: usize) -> usize {
        (self.newest + 4 - k) & 3
    }

    /// The row for time t to be written: a new row, or the newest if it is at t already.
    pub fn row_at(&mut self, t: f64) -> &mut [f64] {
        if self.len == 0 || self.times[self.newest] != t {
            self.newest = (self.newest + 1) & 3;
            self.times[self.newest] = t;
            self.len = (self.len + 1).min(4);
            if !self.restarted.is_empty() {
                self.prune_restarts();
            }
        }
        let w = self.width;
        &mut self.values[self.newest * w..(self.newest + 1) * w]
    }

    /// The newest row, moved to time t and to be written (a sample just past a discontinuity takes
    /// the place of the one at it, so that no two rows lie closer than a step's fraction).
    pub fn newest_row_moved_to(&mut self, t: f64) -> &mut [f64] {
        if self.len == 0 {
            return self.row_at(t);
        }
        self.times[self.newest] = t;
        let w = self.width;
        &mut self.values[self.newest * w..(self.newest + 1) * w]
    }

    /// Drops rows after time t (after a rollback).
    pub fn truncate_after(&mut self, t: f64) {
        while self.len > 0 && self.times[self.newest] > t {
            self.newest = (self.newest + 3) & 3;
            self.len -= 1;
        }
    }

    /// Drops every row but the newest (after a discontinuity in every signal).
    pub fn keep_newest(&mut self) {
        self.len = self.len.min(1);
        self.restarted.clear();
    }

    /// Restarts the given columns at the newest row (after a discontinuity in those signals only):
    /// their polynomials reach back no further than it.
    pub fn restart_columns(&mut self, columns: &[usize]) {
        let t = self.newest_time();
        self.restarted.retain(|(c, _)| !columns.contains(c));
        self.restarted.extend(columns.iter().map(|&c| (c, t)));
    }

    /// The newest rows at or after time t, counted.
    fn rows_since(&self, t: f64) -> usize {
        (0..self.len).take_while(|&k| self.times[self.slot(k)] >= t).count()
    }

    /// Forgets restarts whose columns have rows enough since for any degree.
    fn prune_restarts(&mut self) {
        let (times, newest, len) = (self.times, self.newest, self.len);
        let rows_since = |t: f64| (0..len).take_while(|&k| times[(newest + 4 - k) & 3] >= t).count();
        self.restarted.retain(|&(_, t)| rows_since(t) < 3);
    }

    /// The time of the newest row (0 before any).
    pub fn newest_time(&self) -> f64 {
        if self.len == 0 { 0.0 } else { self.times[self.newest] }
    }

    /// Rows held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether it holds no row.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The newest value of signal `column` (0 before any sample).
    #[inline(always)]
    pub fn latest(&self, column: usize) -> f64 {
        if self.len == 0 { 0.0 } else { self.values[self.newest * self.width + column] }
    }

    /// (value at t0, value at t1) of signal `column` for the step [t0, t1]: the newest rows at or
    /// before each time.
    #[inline(always)]
    pub fn step_ends(&self, column: usize, t0: f64, t1: f64) -> (f64, f64) {
        let (s1, s0) = (self.newest, self.slot(1));
        if self.len >= 2 && self.times[s1] == t1 && self.times[s0] == t0 {
            (self.values[s0 * self.width + column], self.values[s1 * self.width + column])
        } else {
            (self.value_at(column, t0), self.value_at(column, t1))
        }
    }

    /// The value of signal `column` in the newest row at or before t (0 if none).
    #[inline(always)]
    pub fn value_at(&self, column: usize, t: f64) -> f64 {
        (0..self.len)
            .map(|k| self.slot(k))
            .find(|&s| self.times[s] <= t)
            .map_or(0.0, |s| self.values[s * self.width + column])
    }

    /// The weights of the polynomial of degree ≤ `degree` through the newest degree + 1 rows (fewer
    /// if fewer exist), for its value and first two derivatives at t0.
    pub fn weights(&self, t0: f64, degree: usize) -> TaylorWeights {
        self.weights_of_rows(t0, (degree + 1).min(self.len))
    }

    /// The weights of the polynomial through the newest n rows (n ≤ 3, n ≤ rows held).
    fn weights_of_rows(&self, t0: f64, n: usize) -> TaylorWeights {
        let mut slots = [0; 3];
        let mut x = [0.0; 3];
        for k in 0..n {
            slots[k] = self.slot(k);
            x[k] = self.times[slots[k]];
        }
        let mut w = [[0.0; 3]; 3];
        if n >= 1 {
            w[0][0] = 1.0;
        }
        if n >= 2 {
            // Newton's form p = a0 + a1 u + a2 u v (u = t0 − x0, v = t0 − x1), a_j linear in the samples.
            let (u, v) = (t0 - x[0], t0 - x[1]);
            let h01 = 1.0 / (x[0] - x[1]);
            let a1 = [h01, -h01, 0.0];
            let a2 = if n == 3 {
                let (h12, h02) = (1.0 / (x[1] - x[2]), 1.0 / (x[0] - x[2]));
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
        TaylorWeights { n, t0, offsets: slots.map(|s| s * self.width), w }
    }

    /// The weights for `column`: `weights`, or fewer rows if the column restarted since its oldest.
    fn column_weights(&self, weights: &TaylorWeights, column: usize) -> Option<TaylorWeights> {
        let &(_, since) = self.restarted.iter().find(|(c, _)| *c == column)?;
        let n = self.rows_since(since).clamp(1, weights.n.max(1));
        (n < weights.n).then(|| self.weights_of_rows(weights.t0, n))
    }

    /// Value, first and second derivative of signal `column` with weights from [`SampleRing::weights`].
    #[inline(always)]
    pub fn taylor(&self, weights: &TaylorWeights, column: usize) -> [f64; 3] {
        if let Some(own) = self.column_weights(weights, column) {
            return self.taylor(&own, column);
        }
        let (o, w) = (&weights.offsets, &weights.w);
        let y = |k: usize| self.values[o[k] + column];
        match weights.n {
            0 => [0.0; 3],
            1 => [y(0), 0.0, 0.0],
            2 => {
                let (y0, y1) = (y(0), y(1));
                [w[0][0] * y0 + w[0][1] * y1, w[1][0] * y0 + w[1][1] * y1, 0.0]
            }
            _ => {
                let (y0, y1, y2) = (y(0), y(1), y(2));
                let dot = |r: &[f64; 3]| r[0] * y0 + r[1] * y1 + r[2] * y2;
                [dot(&w[0]), dot(&w[1]), dot(&w[2])]
            }
        }
    }

    /// [`SampleRing::taylor`] for many signals: for each (j, c, column) of `slots`, the polynomial of
    /// signal `column` into `sent[c]` and its value and derivatives into `out[0][j]`, `out[1][j]`,
    /// `out[2][j]` (one pass, the rows and weights fetched once).
    pub fn taylor_into(
        &self,
        weights: &TaylorWeights,
        slots: &[crate::wiring::InputSlot],
        sent: &mut [[f64; 3]],
        out: [&mut [f64]; 3],
    ) {
        let [values, first, second] = out;
        let (o, w, width) = (&weights.offsets, &weights.w, self.width);
        let row = |k: usize| &self.values[o[k]..o[k] + width];
        let mut put = |j: usize, c: usize, p: [f64; 3]| {
            // Element by element: a whole-array copy through the stack stalls store forwarding.
            let s = &mut sent[c];
            (s[0], s[1], s[2]) = (p[0], p[1], p[2]);
            (values[j], first[j], second[j]) = (p[0], p[1], p[2]);
        };
        match weights.n {
            0 => slots.iter().for_each(|&(j, c, _)| put(j, c, [0.0; 3])),
            1 => {
                let r0 = row(0);
                slots.iter().for_each(|&(j, c, col)| put(j, c, [r0[col], 0.0, 0.0]));
            }
            2 => {
                let (r0, r1) = (row(0), row(1));
                for &(j, c, col) in slots {
                    let (y0, y1) = (r0[col], r1[col]);
                    put(j, c, [w[0][0] * y0 + w[0][1] * y1, w[1][0] * y0 + w[1][1] * y1, 0.0]);
                }
            }
            _ => {
                let (r0, r1, r2) = (row(0), row(1), row(2));
                for &(j, c, col) in slots {
                    let (y0, y1, y2) = (r0[col], r1[col], r2[col]);
                    let dot = |r: &[f64; 3]| r[0] * y0 + r[1] * y1 + r[2] * y2;
                    put(j, c, [dot(&w[0]), dot(&w[1]), dot(&w[2])]);
                }
            }
        }
        for &(column, _) in &self.restarted {
            for &(j, c, _) in slots.iter().filter(|(_, _, col)| *col == column) {
                let p = self.taylor(weights, column);
                put(j, c, p);
            }
        }
    }
}

/// The value and the first two derivatives at a time t0 as linear combinations of the newest rows
/// of one [`SampleRing`] (`w[order][k]` for the k-th newest, at `offsets[k]`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TaylorWeights {
    n: usize,
    t0: f64,
    offsets: [usize; 3],
    w: [[f64; 3]; 3],
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(times: &[f64], signals: &[&dyn Fn(f64) -> f64]) -> SampleRing {
        let mut r = SampleRing::new(signals.len());
        for &t in times {
            for (v, f) in r.row_at(t).iter_mut().zip(signals) {
                *v = f(t);
            }
        }
        r
    }

    #[test]
    fn polynomials_are_reproduced_exactly() {
        let p = |t: f64| 1.0 + 2.0 * t - 3.0 * t * t;
        let q = |t: f64| 4.0 - t;
        let r = ring(&[0.0, 0.1, 0.25, 0.3], &[&p, &q]);
        let w = r.weights(0.3, 2);
        let [v, d1, d2] = r.taylor(&w, 0);
        assert!((v - p(0.3)).abs() < 1e-12 && (d1 - (2.0 - 6.0 * 0.3)).abs() < 1e-10 && (d2 + 6.0).abs() < 1e-9);
        let [v, d1, d2] = r.taylor(&w, 1);
        assert!((v - q(0.3)).abs() < 1e-12 && (d1 + 1.0).abs() < 1e-10 && d2.abs() < 1e-9);
        // Interpolation: expand at an interior node.
        let [v, d1, _] = r.taylor(&r.weights(0.25, 2), 0);
        assert!((v - p(0.25)).abs() < 1e-12 && (d1 - (2.0 - 6.0 * 0.25)).abs() < 1e-10);
        assert_eq!(r.taylor(&r.weights(0.3, 0), 0), [p(0.3), 0.0, 0.0]);
    }

    #[test]
    fn many_signals_at_once_as_one_by_one() {
        let (p, q) = (|t: f64| (2.0 * t).cos(), |t: f64| t * t * t);
        let r = ring(&[0.0, 0.1, 0.25, 0.3], &[&p, &q]);
        for degree in 0..=2 {
            let w = r.weights(0.31, degree);
            let mut sent = vec![[9.0; 3]; 3];
            let (mut v, mut d1, mut d2) = (vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]);
            r.taylor_into(&w, &[(0, 2, 1), (1, 0, 0)], &mut sent, [&mut v, &mut d1, &mut d2]);
            assert_eq!((sent[2], sent[0], sent[1]), (r.taylor(&w, 1), r.taylor(&w, 0), [9.0; 3]));
            assert_eq!([v[0], d1[0], d2[0]], r.taylor(&w, 1));
        }
    }

    #[test]
    fn fewer_samples_lower_the_degree() {
        let mut r = SampleRing::new(1);
        r.row_at(0.0)[0] = 5.0;
        assert_eq!(r.taylor(&r.weights(0.0, 2), 0), [5.0, 0.0, 0.0]);
        r.row_at(1.0)[0] = 7.0;
        assert_eq!(r.taylor(&r.weights(1.0, 2), 0), [7.0, 2.0, 0.0]);
        r.truncate_after(0.5);
        assert_eq!((r.len(), r.latest(0)), (1, 5.0));
    }

    #[test]
    fn a_repeated_time_replaces_the_newest_row_and_old_rows_drop_out() {
        let mut r = SampleRing::new(1);
        for (k, t) in [0.0, 1.0, 2.0, 3.0, 4.0].into_iter().enumerate() {
            r.row_at(t)[0] = k as f64;
        }
        r.row_at(4.0)[0] = 9.0;
        assert_eq!((r.len(), r.latest(0), r.value_at(0, 3.5), r.value_at(0, 0.5)), (4, 9.0, 3.0, 0.0));
        assert_eq!(r.step_ends(0, 3.0, 4.0), (3.0, 9.0));
    }
}
