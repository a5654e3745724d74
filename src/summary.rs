//! A short human-readable summary of a solution.

use std::fmt::Write;

use vbi_reference::{Solution, peak};

/// Index and value of the largest |x|.
fn argmax_abs(x: &[f64]) -> (usize, f64) {
    x.iter().enumerate().fold((0, 0.0), |(i, m), (j, v)| if v.abs() > m { (j, v.abs()) } else { (i, m) })
}

/// Peaks with their times, the energy balance and the integrator's work.
pub fn reference_summary(s: &Solution) -> String {
    let mut out = String::new();
    let (k, u) = argmax_abs(&s.midspan_u);
    let t = |k: usize| s.time.get(k).copied().unwrap_or(0.0);
    let _ = writeln!(out, "samples: {} over {:.4} s", s.time.len(), t(s.time.len().saturating_sub(1)));
    let _ = writeln!(out, "peak midspan deflection: {:.6e} m at t = {:.4} s", u * s.midspan_u[k].signum(), t(k));
    let _ = writeln!(out, "peak quarter-span deflection: {:.6e} m", peak(&s.quarter_u));
    let _ = writeln!(out, "peak midspan acceleration: {:.6e} m/s²", peak(&s.midspan_a));
    for (i, b) in s.bodies.iter().enumerate() {
        let (ka, a) = argmax_abs(&b.a);
        let _ = writeln!(
            out,
            "vehicle {}: peak |u| {:.6e} m, peak |a| {:.6e} m/s² at t = {:.4} s",
            i + 1,
            peak(&b.u),
            a,
            t(ka)
        );
    }
    let n = s.time.len();
    if n > 0 {
        let e = &s.energy;
        let scale = (0..n).map(|k| e.stored(k).abs().max(e.drive_work[k].abs())).fold(0.0, f64::max);
        let worst = (0..n).map(|k| e.residual(k).abs()).fold(0.0, f64::max);
        let _ = writeln!(
            out,
            "energy balance: worst residual {worst:.3e} J ({:.3e} of the largest term)",
            worst / scale.max(f64::MIN_POSITIVE)
        );
    }
    let st = s.statistics;
    let _ =
        writeln!(out, "integrator: {} steps ({} rejected), {} evaluations", st.accepted, st.rejected, st.evaluations);
    out
}
