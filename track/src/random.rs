//! A random rail from a spectrum: the random-phase sum z(x) = Σ A_k cos(2π n_k x + φ_k) over the
//! discrete wavenumbers n_k = k / P of a period P inside the band, with A_k² / 2 the spectrum's
//! integral over the wavenumber cell around n_k (so that the variance is the band integral, exactly
//! up to the half cells at the band's edges) and φ_k uniform in [0, 2π) from a seeded ChaCha8
//! stream. Summed once by inverse FFT onto a grid of spacing dx, with its first and second
//! derivatives, and read between the nodes by quintic Hermite interpolation (value and three
//! derivatives, continuous to the second).

use std::f64::consts::PI;

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rustfft::FftPlannerScalar;
use rustfft::num_complex::Complex64;

use crate::spectrum::Spectrum;

/// Grid nodes per shortest wavelength.
pub const NODES_PER_WAVELENGTH: f64 = 16.0;

/// The shortest period of a random rail, m (a run longer than its period rides it again).
pub const MIN_PERIOD: f64 = 8192.0;

/// The most grid nodes a random rail takes (2²⁰: 24 MiB for the value and two derivatives).
pub const MAX_NODES: usize = 1 << 20;

/// A random rail sampled on a periodic grid.
#[derive(Clone, Debug, PartialEq)]
pub struct RandomRail {
    dx: f64,
    /// z, z', z'' at x = j dx, j = 0..N (periodic).
    samples: Vec<[f64; 3]>,
    variance: f64,
}

/// The period and the number of nodes for a band of wavelengths [λ₀, λ₁], m: the shortest power of
/// two of nodes at [`NODES_PER_WAVELENGTH`] per λ₀ that spans [`MIN_PERIOD`] and 16 λ₁.
pub fn grid_for(band: [f64; 2]) -> Result<(f64, usize), String> {
    let [short, long] = band;
    if !(short.is_finite() && long.is_finite() && short > 0.0 && short < long) {
        return Err(format!(
            "the band of wavelengths [{short}, {long}] m must be two positive lengths, shortest first"
        ));
    }
    let dx = short / NODES_PER_WAVELENGTH;
    let period = MIN_PERIOD.max(16.0 * long);
    let nodes = ((period / dx).ceil() as usize).next_power_of_two();
    if nodes > MAX_NODES {
        return Err(format!(
            "the band [{short}, {long}] m needs {nodes} grid nodes, more than {MAX_NODES}: shorten its longest wavelength or lengthen its shortest"
        ));
    }
    Ok((nodes as f64 * dx, nodes))
}

impl RandomRail {
    /// The rail of `spectrum` over the band of wavelengths `band` (m), its amplitudes times `scale`,
    /// from `seed`.
    pub fn generate(spectrum: Spectrum, band: [f64; 2], scale: f64, seed: u64) -> Result<RandomRail, String> {
        let (period, nodes) = grid_for(band)?;
        let dx = period / nodes as f64;
        let (n_low, n_high) = (1.0 / band[1], 1.0 / band[0]);
        let dn = 1.0 / period;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut value = vec![Complex64::default(); nodes];
        let mut variance = 0.0;
        for (k, z) in value.iter_mut().enumerate().take(nodes / 2).skip(1) {
            // One phase per wavenumber of the period, drawn also outside the band, so that a band's
            // phases do not depend on where it starts.
            let phase = 2.0 * PI * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            let n = k as f64 * dn;
            if n < n_low || n > n_high {
                continue;
            }
            // The cell [n − dn/2, n + dn/2] clipped to the band, in Ω = 2π n.
            let (a, b) = ((n - 0.5 * dn).max(n_low), (n + 0.5 * dn).min(n_high));
            let cell = spectrum.variance(2.0 * PI * a, 2.0 * PI * b) * scale * scale;
            variance += cell;
            *z = Complex64::from_polar((2.0 * cell).sqrt(), phase);
        }
        // The slope and the curvature: the coefficients times i w and −w², w = 2π k / P.
        let derivative = |power: i32| -> Vec<Complex64> {
            let i_w = |k: usize| Complex64::new(0.0, 2.0 * PI * k as f64 * dn);
            value.iter().enumerate().map(|(k, c)| c * i_w(k).powi(power)).collect()
        };
        let mut spectra = [derivative(0), derivative(1), derivative(2)];
        // The scalar planner: the same bits on every machine (no choice of SIMD at run time).
        let fft = FftPlannerScalar::new().plan_fft_inverse(nodes);
        for s in &mut spectra {
            fft.process(s);
        }
        let samples = (0..nodes).map(|j| [spectra[0][j].re, spectra[1][j].re, spectra[2][j].re]).collect();
        Ok(RandomRail { dx, samples, variance })
    }

    /// The period, m.
    pub fn period(&self) -> f64 {
        self.dx * self.samples.len() as f64
    }

    /// The grid spacing, m.
    pub fn spacing(&self) -> f64 {
        self.dx
    }

    /// Σ A_k² / 2: the variance of the rail over one period, m².
    pub fn variance(&self) -> f64 {
        self.variance
    }

    /// z, dz/dx, d²z/dx², d³z/dx³ at x (m, any sign; the rail repeats with its period).
    pub fn at(&self, x: f64) -> [f64; 4] {
        let n = self.samples.len();
        let s = (x / self.dx).rem_euclid(n as f64);
        let j = (s.floor() as usize).min(n - 1);
        let t = s - j as f64;
        let (p, q) = (self.samples[j], self.samples[(j + 1) % n]);
        let h = self.dx;
        // z(t) = Σ c_i t^i on [0, 1] with the value, slope and curvature at both ends (quintic Hermite).
        let (c0, c1, c2) = (p[0], h * p[1], 0.5 * h * h * p[2]);
        let a = q[0] - (c0 + c1 + c2);
        let b = h * q[1] - (c1 + 2.0 * c2);
        let c = h * h * q[2] - 2.0 * c2;
        let (c3, c4, c5) = (10.0 * a - 4.0 * b + 0.5 * c, -15.0 * a + 7.0 * b - c, 6.0 * a - 3.0 * b + 0.5 * c);
        let z = c0 + t * (c1 + t * (c2 + t * (c3 + t * (c4 + t * c5))));
        let z1 = c1 + t * (2.0 * c2 + t * (3.0 * c3 + t * (4.0 * c4 + t * 5.0 * c5)));
        let z2 = 2.0 * c2 + t * (6.0 * c3 + t * (12.0 * c4 + t * 20.0 * c5));
        let z3 = 6.0 * c3 + t * (24.0 * c4 + t * 60.0 * c5);
        [z, z1 / h, z2 / (h * h), z3 / (h * h * h)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At the nodes the interpolant is the FFT's value, slope and curvature; between them its slope
    /// is the derivative of its value (central difference).
    #[test]
    fn interpolation_is_consistent() {
        let r = RandomRail::generate(Spectrum::GermanHigh, [1.0, 120.0], 1.0, 7).unwrap();
        let dx = r.spacing();
        for j in [0usize, 5, 1000] {
            let at = r.at(j as f64 * dx);
            for (k, v) in r.samples[j].iter().enumerate() {
                assert!((at[k] - v).abs() <= 1e-12 * v.abs().max(1e-9), "node {j}, derivative {k}");
            }
        }
        let e = 1e-5;
        // Off the nodes: the third derivative is piecewise (continuous are the value, slope and curvature).
        for x in [0.3, 17.123, -4.7, 5000.01] {
            let (lo, mid, hi) = (r.at(x - e), r.at(x), r.at(x + e));
            for k in 0..3 {
                let fd = (hi[k] - lo[k]) / (2.0 * e);
                let scale = mid[k + 1].abs().max(1e-3 * (r.variance().sqrt()) * (2.0 * PI).powi(k as i32 + 1));
                assert!(
                    (fd - mid[k + 1]).abs() < 1e-4 * scale,
                    "x = {x}, derivative {}: {fd} vs {}",
                    k + 1,
                    mid[k + 1]
                );
            }
        }
    }
}
