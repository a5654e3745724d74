//! A short human-readable summary of a solution.

use std::fmt::Write;

use vbi_reference::{Solution, peak};

/// Index and value of the largest |x|.
fn argmax_abs(x: &[f64]) -> (usize, f64) {
    x.iter().enumerate().fold((0, 0.0), |(i, m), (j, v)| if v.abs() > m { (j, v.abs()) } else { (i, m) })
}

/// The figures of [`reference_summary`] as JSON.
pub fn reference_summary_json(s: &Solution) -> serde_json::Value {
    let t = |k: usize| s.time.get(k).copied().unwrap_or(0.0);
    let (k, u) = argmax_abs(&s.midspan_u);
    let bodies: Vec<serde_json::Value> = s
        .bodies
        .iter()
        .map(|b| {
            let (ka, a) = argmax_abs(&b.a);
            serde_json::json!({ "u_peak": peak(&b.u), "a_peak": a, "a_peak_time": t(ka) })
        })
        .collect();
    let st = s.statistics;
    serde_json::json!({
        "samples": s.time.len(),
        "end": t(s.time.len().saturating_sub(1)),
        "midspan_u_peak": u,
        "midspan_u_peak_time": t(k),
        "quarter_u_peak": peak(&s.quarter_u),
        "midspan_a_peak": peak(&s.midspan_a),
        "bodies": bodies,
        "energy_residual_j": energy_residual(s).0,
        "energy_residual_relative": energy_residual(s).1,
        "integrator": { "accepted": st.accepted, "rejected": st.rejected, "evaluations": st.evaluations },
    })
}

/// The worst energy-balance residual, J, and its ratio to the largest term.
fn energy_residual(s: &Solution) -> (f64, f64) {
    let e = &s.energy;
    let n = s.time.len();
    let scale = (0..n).map(|k| e.stored(k).abs().max(e.drive_work[k].abs())).fold(0.0, f64::max);
    let worst = (0..n).map(|k| e.residual(k).abs()).fold(0.0, f64::max);
    (worst, worst / scale.max(f64::MIN_POSITIVE))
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
    if !s.time.is_empty() {
        let (worst, relative) = energy_residual(s);
        let _ = writeln!(out, "energy balance: worst residual {worst:.3e} J ({relative:.3e} of the largest term)");
    }
    let st = s.statistics;
    let _ =
        writeln!(out, "integrator: {} steps ({} rejected), {} evaluations", st.accepted, st.rejected, st.evaluations);
    out
}
