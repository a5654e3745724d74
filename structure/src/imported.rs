//! Imported modes (a modes file, [`vbi_bridge_files::modes`]) as the track's modes, and any
//! bridge's track modes written back as a modes file.
//!
//! With slopes, the shapes between stations are the cubic Hermite interpolants of the values and
//! slopes, exactly as a finite-element track's ([`crate::track`]); without them, the not-a-knot
//! cubic spline through the values (de Boor, *A Practical Guide to Splines*, 2001, ch. IV), whose
//! slopes at the stations then feed the same Hermite cubics (a cubic spline is the Hermite cubic of
//! its own slopes).

use vbi_bridge_files::{Mode, ModesFile};

use crate::track::TrackModes;

/// The modes of a checked modes file kept by the cut-off: the lowest `count`, and with
/// `max_frequency` (Hz) only those up to it. An error when none is kept.
pub fn track_modes(file: &ModesFile, count: usize, max_frequency: Option<f64>) -> Result<TrackModes, String> {
    file.check().map_err(|f| f.to_string())?;
    let kept: Vec<&Mode> = file.kept(count, max_frequency).collect();
    if kept.is_empty() {
        return Err(format!(
            "max_frequency: no mode of the file is at or below {} Hz (the first is at {} Hz)",
            max_frequency.unwrap_or_default(),
            file.modes[0].frequency_hz
        ));
    }
    let stations = &file.stations;
    let slopes: Vec<Vec<f64>> =
        kept.iter().map(|m| m.slope.clone().unwrap_or_else(|| spline_slopes(stations, &m.shape))).collect();
    let count = kept.len();
    let mut values = Vec::with_capacity(2 * count * stations.len());
    for k in 0..stations.len() {
        for (m, slope) in kept.iter().zip(&slopes) {
            values.extend([m.shape[k], slope[k]]);
        }
    }
    let omega = kept.iter().map(|m| std::f64::consts::TAU * m.frequency_hz).collect();
    // The last station is the length within 1e-9 (the file's check): the track ends there.
    let mut nodes = stations.clone();
    let last = nodes.len() - 1;
    nodes[last] = file.length;
    Ok(TrackModes::new(nodes, values, omega)?.with_damping(kept.iter().map(|m| m.damping_ratio).collect()))
}

/// The slopes at the stations of the not-a-knot cubic spline through `y` (two stations: the line;
/// three: the parabola), by the tridiagonal system of the slopes' C² continuity.
pub fn spline_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let d: Vec<f64> = y.windows(2).zip(&h).map(|(w, h)| (w[1] - w[0]) / h).collect();
    match n {
        0 | 1 => return vec![0.0; n],
        2 => return vec![d[0]; 2],
        3 => {
            // The parabola through three points.
            let c = (d[1] - d[0]) / (h[0] + h[1]);
            return vec![d[0] - c * h[0], d[0] + c * h[0], d[1] + c * h[1]];
        }
        _ => {}
    }
    // Rows: (sub, diag, sup) · s = rhs.
    let (mut sub, mut diag, mut sup, mut rhs) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    // Not-a-knot at the left: s₀'s cubic and s₁'s share their third derivative.
    diag[0] = h[1];
    sup[0] = h[0] + h[1];
    rhs[0] = ((h[0] + 2.0 * (h[0] + h[1])) * h[1] * d[0] + h[0] * h[0] * d[1]) / (h[0] + h[1]);
    for i in 1..n - 1 {
        sub[i] = h[i];
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        sup[i] = h[i - 1];
        rhs[i] = 3.0 * (h[i] * d[i - 1] + h[i - 1] * d[i]);
    }
    let (a, b) = (h[n - 2], h[n - 3]);
    sub[n - 1] = a + b;
    diag[n - 1] = b;
    rhs[n - 1] = (a * a * d[n - 3] + (2.0 * (a + b) + a) * b * d[n - 2]) / (a + b);
    solve_tridiagonal(&sub, &mut diag, &sup, &mut rhs);
    rhs
}

/// Solves the tridiagonal system in place (Thomas's elimination; the spline's rows are diagonally
/// dominant but the two ends, whose elimination is exact in exact arithmetic).
fn solve_tridiagonal(sub: &[f64], diag: &mut [f64], sup: &[f64], rhs: &mut [f64]) {
    let n = rhs.len();
    for i in 1..n {
        let w = sub[i] / diag[i - 1];
        diag[i] -= w * sup[i - 1];
        rhs[i] -= w * rhs[i - 1];
    }
    rhs[n - 1] /= diag[n - 1];
    for i in (0..n - 1).rev() {
        rhs[i] = (rhs[i] - sup[i] * rhs[i + 1]) / diag[i];
    }
}

/// A bridge's track modes as a modes file: the track's nodes as the stations, with the slopes
/// (so that an import gives the same cubics) and each mode's damping ratio `damping(n)`.
pub fn modes_file_of(track: &TrackModes, description: String, damping: impl Fn(usize) -> Option<f64>) -> ModesFile {
    let stations = track.stations().to_vec();
    let modes = (0..track.modes())
        .map(|n| Mode {
            frequency_hz: track.omega(n) / std::f64::consts::TAU,
            shape: (0..stations.len()).map(|k| track.nodal(k, n)[0]).collect(),
            slope: Some((0..stations.len()).map(|k| track.nodal(k, n)[1]).collect()),
            damping_ratio: damping(n),
        })
        .collect();
    ModesFile { description: Some(description), length: track.span(), stations, modes }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The spline's slopes of a sine converge at fourth order inside (third at the ends), and a
    /// cubic is reproduced exactly (not-a-knot holds cubics).
    #[test]
    fn spline_slopes_of_a_sine_and_a_cubic() {
        let error = |n: usize| {
            let x: Vec<f64> = (0..=n).map(|k| 10.0 * k as f64 / n as f64).collect();
            let y: Vec<f64> = x.iter().map(|x| (0.3 * x).sin()).collect();
            let s = spline_slopes(&x, &y);
            x.iter().zip(&s).map(|(x, s)| (s - 0.3 * (0.3 * x).cos()).abs()).fold(0.0, f64::max)
        };
        let (coarse, fine) = (error(20), error(40));
        assert!(coarse < 1e-4 && coarse / fine > 7.0, "{coarse:e} {fine:e}");
        let x = [0.0, 0.7, 1.5, 2.0, 3.1, 4.0];
        let y: Vec<f64> = x.iter().map(|x| 1.0 - 2.0 * x + 0.5 * x * x - 0.3 * x * x * x).collect();
        for (x, s) in x.iter().zip(spline_slopes(&x, &y)) {
            let exact = -2.0 + x - 0.9 * x * x;
            assert!((s - exact).abs() < 1e-12, "at {x}: {s} vs {exact}");
        }
    }
}
