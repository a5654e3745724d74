//! The mode shapes of a finite-element bridge along its track: each mode's vertical displacement v
//! and rotation θ = dv/dx at the track's nodes, interpolated between them by the cubic Hermite shape
//! functions of the Euler–Bernoulli element (Przemieniecki §5.3), so that a contact anywhere on the
//! track reads the element's own displacement field, with no snapping to nodes.
//!
//! The modal force of a moving contact over a part of a step, Q_n(σ) = F(σ) φ_n(x + ẋσ), is a
//! polynomial of degree 5 in σ while the contact stays in one element (a cubic times a quadratic):
//! its coefficients are then exact. A part in which the contact crosses nodes gets the L² projection
//! of the piecewise quintic onto degree 5 (Legendre moments by 6-point Gauss on each piece, exact):
//! the step's error is then the product of the forcing's and the mode's impulse response's distances
//! from degree 5 (Galerkin orthogonality), and the impulse J = ∫Q dσ and the first five moments are
//! kept exactly.

use crate::modal_step::FORCE_TERMS;
use crate::modes::Modes;

/// Mode shapes along a track of nodes x₀ < x₁ < … (the first at 0, the last at the span).
#[derive(Clone, Debug, PartialEq)]
pub struct TrackModes {
    nodes: Vec<f64>,
    /// Per node, per mode: v then θ.
    values: Vec<f64>,
    omega: Vec<f64>,
    wavenumber: f64,
    /// Σ_n over the modes of the products of the nodal values (2 per node: v, θ), row-major: the
    /// kept modes' flexibility along the track, from which Σ_n φ_n(x) φ_n(y) costs 16 products.
    products: Vec<f64>,
    /// The values again, per node: every mode's v, then every mode's θ.
    split: Vec<f64>,
    /// Each mode's own damping ratio, where it has one (imported modes).
    damping: Vec<Option<f64>>,
}

/// Gauss–Legendre points on [−1, 1] and weights, 6 points (exact to degree 11).
const GAUSS6: [(f64, f64); 6] = [
    (-0.932_469_514_203_152, 0.171_324_492_379_170),
    (-0.661_209_386_466_264_5, 0.360_761_573_048_138_6),
    (-0.238_619_186_083_196_9, 0.467_913_934_572_691),
    (0.238_619_186_083_196_9, 0.467_913_934_572_691),
    (0.661_209_386_466_264_5, 0.360_761_573_048_138_6),
    (0.932_469_514_203_152, 0.171_324_492_379_170),
];

/// The shifted Legendre polynomials P_j(2s − 1) on [0, 1] as coefficients of s^k.
const SHIFTED_LEGENDRE: [[f64; FORCE_TERMS]; FORCE_TERMS] = [
    [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [-1.0, 2.0, 0.0, 0.0, 0.0, 0.0],
    [1.0, -6.0, 6.0, 0.0, 0.0, 0.0],
    [-1.0, 12.0, -30.0, 20.0, 0.0, 0.0],
    [1.0, -20.0, 90.0, -140.0, 70.0, 0.0],
    [-1.0, 30.0, -210.0, 560.0, -630.0, 252.0],
];

/// Σ a_i b_i in four interleaved partial sums (vectorisable, and the same order every run).
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut lanes = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca.remainder().iter().zip(cb.remainder()).map(|(x, y)| x * y).sum();
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            lanes[l] += x[l] * y[l];
        }
    }
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail
}

/// A Hermite row (N or one of its derivatives) applied to an element's nodal values (v₁, θ₁, v₂, θ₂).
fn combine(row: &[f64; 4], d: &[f64; 4]) -> f64 {
    row[0] * d[0] + row[1] * d[1] + row[2] * d[2] + row[3] * d[3]
}

impl TrackModes {
    /// From the track's node positions (ascending, from 0), the shapes (per node, per mode: v, θ)
    /// and the circular frequencies (rad/s, one per mode).
    pub fn new(nodes: Vec<f64>, values: Vec<f64>, omega: Vec<f64>) -> Result<Self, String> {
        let modes = omega.len();
        if nodes.len() < 2
            || nodes[0] != 0.0
            || nodes.windows(2).any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            return Err("the track's nodes must rise from x = 0, at least two of them".into());
        }
        if values.len() != 2 * modes * nodes.len() {
            return Err(format!("{} shape values for {} nodes and {modes} modes", values.len(), nodes.len()));
        }
        if modes == 0 || omega.iter().chain(&values).any(|v| !v.is_finite()) || omega.iter().any(|w| *w <= 0.0) {
            return Err("the track's modes need positive finite frequencies and finite shapes".into());
        }
        // Each mode's largest θ/v: the wavenumber of a sine (θ = βv); the step's parts keep
        // β v h at most one radian for the fastest. No mode's wave is shorter than an element (a
        // mode whose nodes all sit at the mesh's nodes has v ≈ 0 there and θ ≠ 0): at most 2π/l.
        let shortest = nodes.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
        let wavenumber = (0..modes)
            .map(|n| {
                let (mut v, mut t) = (0.0f64, 0.0f64);
                for k in 0..nodes.len() {
                    v = v.max(values[2 * (k * modes + n)].abs());
                    t = t.max(values[2 * (k * modes + n) + 1].abs());
                }
                let v = v.max(t * shortest / (2.0 * std::f64::consts::PI));
                if v > 0.0 { t / v } else { 0.0 }
            })
            .fold(0.0, f64::max);
        let dofs = 2 * nodes.len();
        let table = faer::Mat::<f64>::from_fn(dofs, modes, |r, n| values[2 * ((r / 2) * modes + n) + r % 2]);
        let mut products = faer::Mat::<f64>::zeros(dofs, dofs);
        faer::linalg::matmul::matmul(
            products.as_mut(),
            faer::Accum::Replace,
            table.as_ref(),
            table.transpose(),
            1.0,
            faer::Par::Seq,
        );
        let products = (0..dofs * dofs).map(|i| products[(i / dofs, i % dofs)]).collect();
        let split = (0..nodes.len())
            .flat_map(|k| (0..2).flat_map(move |s| (0..modes).map(move |n| (k, s, n))))
            .map(|(k, s, n)| values[2 * (k * modes + n) + s])
            .collect();
        Ok(TrackModes { damping: vec![None; modes], nodes, values, omega, wavenumber, products, split })
    }

    /// The element under x and its Hermite rows N, N', N'' over (v_a, θ_a, v_b, θ_b).
    pub fn weights(&self, x: f64) -> (usize, [[f64; 4]; 3]) {
        let e = self.element(x);
        let [h0, h1, h2, _] = self.hermite(e, x);
        (e, [h0, h1, h2])
    }

    /// Node k's (v, θ) of Σ_n c_n φ_n for each of the three coefficient vectors c.
    pub fn at_node(&self, k: usize, c: [&[f64]; 3]) -> [[f64; 2]; 3] {
        let modes = self.modes();
        let (v, t) = self.split[2 * k * modes..2 * (k + 1) * modes].split_at(modes);
        // One pass, four lanes for each of the six sums.
        let mut lanes = [[0.0f64; 4]; 6];
        let whole = modes / 4 * 4;
        let (v, t, c0, c1, c2) = (&v[..modes], &t[..modes], &c[0][..modes], &c[1][..modes], &c[2][..modes]);
        let mut i = 0;
        while i < whole {
            for l in 0..4 {
                let (vi, ti) = (v[i + l], t[i + l]);
                let (a, b, d) = (c0[i + l], c1[i + l], c2[i + l]);
                lanes[0][l] += a * vi;
                lanes[1][l] += a * ti;
                lanes[2][l] += b * vi;
                lanes[3][l] += b * ti;
                lanes[4][l] += d * vi;
                lanes[5][l] += d * ti;
            }
            i += 4;
        }
        let sum = |j: usize, tail: f64| (lanes[j][0] + lanes[j][1]) + (lanes[j][2] + lanes[j][3]) + tail;
        let tail = |c: &[f64], x: &[f64]| (whole..modes).map(|n| c[n] * x[n]).sum::<f64>();
        [
            [sum(0, tail(c[0], v)), sum(1, tail(c[0], t))],
            [sum(2, tail(c[1], v)), sum(3, tail(c[1], t))],
            [sum(4, tail(c[2], v)), sum(5, tail(c[2], t))],
        ]
    }

    /// Σ_n c_n φ_n(x).
    pub fn sum_at(&self, x: f64, c: &[f64]) -> f64 {
        let (e, [h0, _, _]) = self.weights(x);
        let modes = self.modes();
        let nodal = &self.split[2 * e * modes..2 * (e + 2) * modes];
        let d: [f64; 4] = std::array::from_fn(|r| dot(&nodal[r * modes..(r + 1) * modes], c));
        combine(&h0, &d)
    }

    /// Σ_n φ_n(x) φ_n(y) over the kept modes (x, y on the track).
    pub fn flexibility(&self, x: f64, y: f64) -> f64 {
        let (ex, ey) = (self.element(x), self.element(y));
        let (hx, hy) = (self.hermite(ex, x)[0], self.hermite(ey, y)[0]);
        let dofs = 2 * self.nodes.len();
        let mut sum = 0.0;
        for (r, wx) in hx.iter().enumerate() {
            let row = &self.products[(2 * ex + r) * dofs + 2 * ey..(2 * ex + r) * dofs + 2 * ey + 4];
            sum += wx * combine(&hy, &[row[0], row[1], row[2], row[3]]);
        }
        sum
    }

    /// Only the modes whose largest track displacement is at least `share` of the largest of all
    /// (the others are hardly loaded by, and hardly felt under, a contact on the track).
    pub fn moving_the_track(&self, share: f64) -> Result<Self, String> {
        let modes = self.modes();
        let largest =
            |n: usize| (0..self.nodes.len()).map(|k| self.values[2 * (k * modes + n)].abs()).fold(0.0, f64::max);
        let sizes: Vec<f64> = (0..modes).map(largest).collect();
        let top = sizes.iter().copied().fold(0.0, f64::max);
        let kept: Vec<usize> = (0..modes).filter(|&n| sizes[n] >= share * top).collect();
        let values = (0..self.nodes.len())
            .flat_map(|k| kept.iter().flat_map(move |&n| [2 * (k * modes + n), 2 * (k * modes + n) + 1]))
            .map(|i| self.values[i])
            .collect();
        let track = TrackModes::new(self.nodes.clone(), values, kept.iter().map(|&n| self.omega[n]).collect())?;
        Ok(track.with_damping(kept.iter().map(|&n| self.damping[n]).collect()))
    }

    /// The same modes with their own damping ratios (one entry per mode; none: the bridge's).
    pub fn with_damping(mut self, damping: Vec<Option<f64>>) -> Self {
        if damping.len() == self.omega.len() {
            self.damping = damping;
        }
        self
    }

    /// Mode n's (from 0) own damping ratio, if it has one.
    pub fn damping(&self, n: usize) -> Option<f64> {
        self.damping[n]
    }

    /// The track's nodes, m from x = 0.
    pub fn stations(&self) -> &[f64] {
        &self.nodes
    }

    /// Mode n's (from 0) displacement and slope at node k.
    pub fn nodal(&self, k: usize, n: usize) -> [f64; 2] {
        let i = 2 * (k * self.modes() + n);
        [self.values[i], self.values[i + 1]]
    }

    /// The shapes of `modes` along the track's nodes `track` (ascending x, the first at x = 0): at
    /// each node its vertical displacement and its rotation about the track's horizontal normal,
    /// degrees of freedom `[v, θ]` of the node's `per_node`.
    pub fn along(
        modes: &Modes,
        track: &[usize],
        x: impl Fn(usize) -> f64,
        per_node: usize,
        [v, theta]: [usize; 2],
    ) -> Result<Self, String> {
        let origin = track.first().map(|&k| x(k)).ok_or("a track needs nodes")?;
        let count = modes.omega.len();
        let values = track.iter().flat_map(|&k| (0..count).flat_map(move |n| [(k, n, v), (k, n, theta)]));
        let values = values.map(|(k, n, d)| modes.shapes[(per_node * k + d, n)]).collect();
        TrackModes::new(track.iter().map(|&k| x(k) - origin).collect(), values, modes.omega.clone())
    }

    /// Track nodes.
    pub fn nodes(&self) -> usize {
        self.nodes.len()
    }

    /// Modes kept.
    pub fn modes(&self) -> usize {
        self.omega.len()
    }

    /// ω_n, rad/s (n from 0).
    pub fn omega(&self, n: usize) -> f64 {
        self.omega[n]
    }

    /// The track's length, m (its last node).
    pub fn span(&self) -> f64 {
        self.nodes[self.nodes.len() - 1]
    }

    /// The largest wavenumber of a mode along the track, rad/m.
    pub fn wavenumber(&self) -> f64 {
        self.wavenumber
    }

    /// The element holding x (the first or the last for x off the track).
    fn element(&self, x: f64) -> usize {
        self.nodes.partition_point(|&node| node <= x).clamp(1, self.nodes.len() - 1) - 1
    }

    /// The Hermite functions of element e and their first three x-derivatives at x (the element's
    /// polynomial, also outside it), as rows N, N', N'', N''' over (v_a, θ_a, v_b, θ_b).
    fn hermite(&self, e: usize, x: f64) -> [[f64; 4]; 4] {
        let l = self.nodes[e + 1] - self.nodes[e];
        let s = (x - self.nodes[e]) / l;
        let (s2, s3) = (s * s, s * s * s);
        [
            [1.0 - 3.0 * s2 + 2.0 * s3, l * (s - 2.0 * s2 + s3), 3.0 * s2 - 2.0 * s3, l * (s3 - s2)],
            [(6.0 * s2 - 6.0 * s) / l, 1.0 - 4.0 * s + 3.0 * s2, (6.0 * s - 6.0 * s2) / l, 3.0 * s2 - 2.0 * s],
            [(12.0 * s - 6.0) / (l * l), (6.0 * s - 4.0) / l, (6.0 - 12.0 * s) / (l * l), (6.0 * s - 2.0) / l],
            [12.0 / l.powi(3), 6.0 / (l * l), -12.0 / l.powi(3), 6.0 / (l * l)],
        ]
    }

    /// Calls `f(n, φ, φ', φ'')` for each mode n at x (x on the track).
    pub fn for_each(&self, x: f64, mut f: impl FnMut(usize, f64, f64, f64)) {
        let e = self.element(x);
        let h = self.hermite(e, x);
        let modes = self.modes();
        let (a, b) = (&self.values[2 * e * modes..], &self.values[2 * (e + 1) * modes..]);
        for n in 0..modes {
            let d = [a[2 * n], a[2 * n + 1], b[2 * n], b[2 * n + 1]];
            f(n, combine(&h[0], &d), combine(&h[1], &d), combine(&h[2], &d));
        }
    }

    /// Calls `f(n, t)` with the Taylor coefficients t_j (j ≤ 3) in σ of element e's cubic of mode n
    /// along x + ẋσ.
    fn for_each_cubic(&self, e: usize, x: f64, speed: f64, mut f: impl FnMut(usize, [f64; 4])) {
        let h = self.hermite(e, x);
        let scale = [1.0, speed, speed * speed / 2.0, speed.powi(3) / 6.0];
        let modes = self.modes();
        let (a, b) = (&self.values[2 * e * modes..], &self.values[2 * (e + 1) * modes..]);
        for n in 0..modes {
            let d = [a[2 * n], a[2 * n + 1], b[2 * n], b[2 * n + 1]];
            f(n, std::array::from_fn(|r| scale[r] * combine(&h[r], &d)));
        }
    }

    /// Adds to each mode's forcing coefficients (of σ^j over a part of length `part`) those of
    /// −F(σ) φ_n(x + ẋσ) · `scale`, with F(σ) = g₀ + g₁σ + g₂σ² (module docs).
    pub fn add_forcing(
        &self,
        x: f64,
        speed: f64,
        part: f64,
        g: [f64; 3],
        scale: f64,
        coefficients: &mut [[f64; FORCE_TERMS]],
    ) {
        let product = |t: &[f64; 4]| {
            let mut p = [0.0; FORCE_TERMS];
            for (i, ti) in t.iter().enumerate() {
                for (j, gj) in g.iter().enumerate() {
                    p[i + j] += ti * gj;
                }
            }
            p
        };
        let end = x + speed * part;
        let (first, last) = (self.element(x.min(end)), self.element(x.max(end)));
        if first == last || speed == 0.0 || part <= 0.0 {
            // Within one element the coefficients are W d_n, d_n the mode's nodal values and W (6 × 4)
            // the product of F(σ) with the element's Taylor rows.
            let e = self.element(x + 0.5 * speed * part);
            let h = self.hermite(e, x);
            let taylor = [1.0, speed, speed * speed / 2.0, speed.powi(3) / 6.0];
            let mut w = [[0.0; 4]; FORCE_TERMS];
            for (i, (row, t)) in h.iter().zip(taylor).enumerate() {
                for (j, gj) in g.iter().enumerate() {
                    for (wc, hc) in w[i + j].iter_mut().zip(row) {
                        *wc -= scale * t * gj * hc;
                    }
                }
            }
            let modes = self.modes();
            let (a, b) = (
                &self.split[2 * e * modes..2 * (e + 1) * modes],
                &self.split[2 * (e + 1) * modes..2 * (e + 2) * modes],
            );
            let ((va, ta), (vb, tb)) = (a.split_at(modes), b.split_at(modes));
            let nodal = va.iter().zip(ta).zip(vb).zip(tb);
            for (c, (((va, ta), vb), tb)) in coefficients.iter_mut().zip(nodal) {
                let d = [*va, *ta, *vb, *tb];
                for (ck, wk) in c.iter_mut().zip(&w) {
                    *ck += combine(wk, &d);
                }
            }
            return;
        }
        // Pieces between the node crossings, in σ ascending; each piece's moments, projected.
        let count = last - first;
        let crossing = |i: usize| (self.nodes[if speed > 0.0 { first + 1 + i } else { last - i }] - x) / speed;
        let (mut next, mut s0) = (0, 0.0);
        while s0 < part {
            let mut s1 = part;
            while next < count {
                let s = crossing(next);
                next += 1;
                if s > s0 && s < part {
                    s1 = s;
                    break;
                }
            }
            let e = self.element(x + speed * 0.5 * (s0 + s1));
            let gauss: [(f64, f64, [f64; FORCE_TERMS]); 6] = std::array::from_fn(|i| {
                let (t, w) = GAUSS6[i];
                let sigma = s0 + 0.5 * (t + 1.0) * (s1 - s0);
                let u = sigma / part;
                let p = SHIFTED_LEGENDRE.map(|row| row.iter().rev().fold(0.0, |acc, c| acc * u + c));
                (sigma, 0.5 * w * (s1 - s0), p)
            });
            self.for_each_cubic(e, x, speed, |n, t| {
                let p = product(&t);
                let mut moments = [0.0; FORCE_TERMS];
                for (sigma, weight, legendre) in &gauss {
                    let value = p.iter().rev().fold(0.0, |acc, c| acc * sigma + c) * weight;
                    for (m, l) in moments.iter_mut().zip(legendre) {
                        *m += value * l;
                    }
                }
                // Legendre coefficients a_j = (2j + 1) μ_j / part, then powers of σ.
                for (j, mj) in moments.iter().enumerate() {
                    let a = (2 * j + 1) as f64 * mj / part;
                    for (k, c) in coefficients[n].iter_mut().enumerate() {
                        let t = SHIFTED_LEGENDRE[j][k];
                        if t != 0.0 {
                            *c -= scale * a * t / part.powi(k as i32);
                        }
                    }
                }
            });
            s0 = s1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One mode of a track of three nodes at 0, 1, 3 with the values of v = sin(x/2) and its slope.
    fn sine_track() -> TrackModes {
        let nodes = vec![0.0, 1.0, 3.0];
        let values = nodes.iter().flat_map(|&x: &f64| [(x / 2.0).sin(), 0.5 * (x / 2.0).cos()]).collect();
        TrackModes::new(nodes, values, vec![1.0]).unwrap()
    }

    /// The interpolation reproduces the nodal values and slopes, and is C¹ across a node.
    #[test]
    fn hermite_interpolation_meets_the_nodes() {
        let track = sine_track();
        for x in [0.0, 1.0, 3.0] {
            track.for_each(x, |_, v, t, _| {
                assert!((v - (x / 2.0).sin()).abs() < 1e-15 && (t - 0.5 * (x / 2.0).cos()).abs() < 1e-15)
            });
        }
        let (mut left, mut right) = ((0.0, 0.0), (0.0, 0.0));
        track.for_each(1.0 - 1e-9, |_, v, t, _| left = (v, t));
        track.for_each(1.0 + 1e-9, |_, v, t, _| right = (v, t));
        assert!((left.0 - right.0).abs() < 1e-8 && (left.1 - right.1).abs() < 1e-8);
    }

    /// A constant force crossing a node: the projection keeps the impulse ∫F φ dσ exactly (against
    /// a fine midpoint sum of the interpolated shape), and within one element the coefficients are
    /// the exact polynomial.
    #[test]
    fn projection_keeps_the_impulse() {
        let track = sine_track();
        let (x, speed, part) = (0.6, 2.0, 0.4);
        let mut c = vec![[0.0; FORCE_TERMS]];
        track.add_forcing(x, speed, part, [3.0, 0.0, 0.0], 1.0, &mut c);
        let impulse: f64 = (0..FORCE_TERMS).map(|k| c[0][k] * part.powi(k as i32 + 1) / (k + 1) as f64).sum();
        let samples = 200_000;
        let mut exact = 0.0;
        for i in 0..samples {
            let sigma = (i as f64 + 0.5) / samples as f64 * part;
            track.for_each(x + speed * sigma, |_, v, _, _| exact -= 3.0 * v * part / samples as f64);
        }
        assert!((impulse - exact).abs() < 1e-9 * exact.abs(), "{impulse} vs {exact}");
        let mut inside = vec![[0.0; FORCE_TERMS]];
        track.add_forcing(1.2, speed, 0.3, [3.0, 1.0, 0.5], 1.0, &mut inside);
        for sigma in [0.0f64, 0.1, 0.3] {
            let poly: f64 = (0..FORCE_TERMS).map(|k| inside[0][k] * sigma.powi(k as i32)).sum();
            let mut direct = 0.0;
            track.for_each(1.2 + speed * sigma, |_, v, _, _| direct = -(3.0 + sigma + 0.5 * sigma * sigma) * v);
            assert!((poly - direct).abs() < 1e-13, "σ {sigma}: {poly} vs {direct}");
        }
    }
}
