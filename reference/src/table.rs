//! Tabulated modes (a modes file's): mode shapes given at stations along the span, mass-normalised,
//! read as cubics between the stations: Hermite on the given slopes, or the not-a-knot cubic
//! spline through the values, here by its moments M_i = φ''(x_i) (Ahlberg, Nilson & Walsh, *The
//! Theory of Splines*, 1967, ch. 2; a derivation of its own, not the Bridge FMU's slopes).

use crate::error::ParameterError;

/// One mode as tabulated: values, slopes if given, frequency (Hz), own damping ratio if any.
pub type TabulatedMode = (Vec<f64>, Option<Vec<f64>>, f64, Option<f64>);

/// Modes tabulated along the span.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeTable {
    stations: Vec<f64>,
    /// Per mode: values and slopes at the stations.
    shapes: Vec<(Vec<f64>, Vec<f64>)>,
    omegas: Vec<f64>,
    damping: Vec<Option<f64>>,
}

impl ModeTable {
    /// From stations (ascending from 0 to the span), per mode its values, its slopes if given, its
    /// natural frequency (Hz) and its own damping ratio if any.
    pub fn new(stations: Vec<f64>, modes: Vec<TabulatedMode>) -> Result<Self, ParameterError> {
        let n = stations.len();
        if n < 2
            || stations[0] != 0.0
            || stations.windows(2).any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            return Err(ParameterError::new("stations", "must rise from 0, two or more"));
        }
        let mut table = ModeTable { stations, shapes: vec![], omegas: vec![], damping: vec![] };
        for (k, (values, slopes, frequency, damping)) in modes.into_iter().enumerate() {
            if values.len() != n
                || slopes.as_ref().is_some_and(|s| s.len() != n)
                || frequency.is_nan()
                || frequency <= 0.0
            {
                return Err(ParameterError::new(
                    format!("modes[{k}]"),
                    "needs a value (and slope) per station and a positive frequency",
                ));
            }
            let slopes = slopes.unwrap_or_else(|| table.spline_slopes(&values));
            table.shapes.push((values, slopes));
            table.omegas.push(2.0 * std::f64::consts::PI * frequency);
            table.damping.push(damping);
        }
        if table.omegas.is_empty() {
            return Err(ParameterError::new("modes", "none"));
        }
        Ok(table)
    }

    /// The span, m.
    pub fn span(&self) -> f64 {
        self.stations[self.stations.len() - 1]
    }

    /// Modes.
    pub fn modes(&self) -> usize {
        self.omegas.len()
    }

    /// ω of mode n (from 1), rad/s.
    pub fn circular_frequency(&self, n: usize) -> f64 {
        self.omegas[n - 1]
    }

    /// Mode n's (from 1) own damping ratio.
    pub fn damping(&self, n: usize) -> Option<f64> {
        self.damping[n - 1]
    }

    /// The times a contact moving at `speed` from `start` (its position at t = 0) passes the
    /// stations, where the Hermite cubics' second derivative may jump.
    pub fn crossings(&self, start: f64, speed: f64) -> impl Iterator<Item = f64> + '_ {
        self.stations.iter().map(move |x| (x - start) / speed)
    }

    /// φ_n, φ_n', φ_n'' of mode n (from 1) at x on the span.
    pub fn shape(&self, n: usize, x: f64) -> [f64; 3] {
        let s = &self.stations;
        let i = s.partition_point(|&p| p <= x).clamp(1, s.len() - 1) - 1;
        let h = s[i + 1] - s[i];
        let t = (x - s[i]) / h;
        let (y, d) = (&self.shapes[n - 1].0, &self.shapes[n - 1].1);
        let (y0, y1, d0, d1) = (y[i], y[i + 1], d[i] * h, d[i + 1] * h);
        // The cubic in t from its end values and end slopes (per unit t).
        let c2 = 3.0 * (y1 - y0) - 2.0 * d0 - d1;
        let c3 = 2.0 * (y0 - y1) + d0 + d1;
        let value = y0 + t * (d0 + t * (c2 + t * c3));
        let slope = (d0 + t * (2.0 * c2 + 3.0 * t * c3)) / h;
        let curvature = (2.0 * c2 + 6.0 * t * c3) / (h * h);
        [value, slope, curvature]
    }

    /// The not-a-knot spline's slopes through `y` at the stations: its moments from the tridiagonal
    /// system of C² continuity, M₀ and M_N eliminated by the not-a-knot conditions (φ''' continuous
    /// at x₁ and x_{N−1}); two stations give the line, three the parabola.
    fn spline_slopes(&self, y: &[f64]) -> Vec<f64> {
        let x = &self.stations;
        let n = x.len() - 1;
        let h: Vec<f64> = (0..n).map(|i| x[i + 1] - x[i]).collect();
        let delta: Vec<f64> = (0..n).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
        let mut m = vec![0.0; n + 1];
        if n == 2 {
            // The parabola: one constant second derivative.
            let c = 2.0 * (delta[1] - delta[0]) / (h[0] + h[1]);
            m = vec![c; 3];
        } else if n > 2 {
            // Unknowns M_1 … M_{n−1}: rows i = 1 … n−1 of
            // h_{i−1} M_{i−1} + 2 (h_{i−1} + h_i) M_i + h_i M_{i+1} = 6 (δ_i − δ_{i−1}).
            let k = n - 1;
            let (mut a, mut b, mut c, mut r) = (vec![0.0; k], vec![0.0; k], vec![0.0; k], vec![0.0; k]);
            for j in 0..k {
                let i = j + 1;
                a[j] = h[i - 1];
                b[j] = 2.0 * (h[i - 1] + h[i]);
                c[j] = h[i];
                r[j] = 6.0 * (delta[i] - delta[i - 1]);
            }
            // M₀ = (1 + h₀/h₁) M₁ − (h₀/h₁) M₂, and the mirror at the far end.
            let (p, q) = (h[0] / h[1], h[n - 1] / h[n - 2]);
            b[0] += a[0] * (1.0 + p);
            c[0] -= a[0] * p;
            b[k - 1] += c[k - 1] * (1.0 + q);
            a[k - 1] -= c[k - 1] * q;
            if k == 1 {
                m[1] = r[0] / b[0];
            } else {
                for j in 1..k {
                    let w = a[j] / b[j - 1];
                    b[j] -= w * c[j - 1];
                    r[j] -= w * r[j - 1];
                }
                m[k] = r[k - 1] / b[k - 1];
                for j in (0..k - 1).rev() {
                    m[j + 1] = (r[j] - c[j] * m[j + 2]) / b[j];
                }
            }
            m[0] = (1.0 + p) * m[1] - p * m[2];
            m[n] = (1.0 + q) * m[n - 1] - q * m[n - 2];
        }
        let mut slopes: Vec<f64> = (0..n).map(|i| delta[i] - h[i] * (2.0 * m[i] + m[i + 1]) / 6.0).collect();
        slopes.push(delta[n - 1] + h[n - 1] * (m[n - 1] + 2.0 * m[n]) / 6.0);
        slopes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The spline through a cubic is that cubic (not-a-knot), on uneven stations.
    #[test]
    fn a_cubic_is_its_own_spline() {
        let x = vec![0.0, 0.7, 1.5, 2.0, 3.1, 4.0];
        let f = |x: f64| [1.0 - 2.0 * x + 0.5 * x * x - 0.3 * x.powi(3), -2.0 + x - 0.9 * x * x, 1.0 - 1.8 * x];
        let y: Vec<f64> = x.iter().map(|&x| f(x)[0]).collect();
        let table = ModeTable::new(x, vec![(y, None, 1.0, None)]).unwrap();
        for x in [0.0, 0.3, 1.9, 2.5, 3.99, 4.0] {
            let (got, want) = (table.shape(1, x), f(x));
            for d in 0..3 {
                assert!((got[d] - want[d]).abs() < 1e-11, "at {x}, derivative {d}: {} vs {}", got[d], want[d]);
            }
        }
    }
}
