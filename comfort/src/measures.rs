//! Measures of a (weighted) acceleration record sampled at interval dt, each with its source.

/// Root mean square, √(mean a²) (ISO 2631-1:1997 eq. 1).
pub fn rms(a: &[f64]) -> f64 {
    if a.is_empty() {
        return 0.0;
    }
    (a.iter().map(|v| v * v).sum::<f64>() / a.len() as f64).sqrt()
}

/// The largest magnitude.
pub fn peak(a: &[f64]) -> f64 {
    a.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Crest factor, peak / RMS of the weighted acceleration (ISO 2631-1:1997 6.2.1: the basic RMS
/// method holds up to 9). 0 for a record at rest.
pub fn crest_factor(a: &[f64]) -> f64 {
    let r = rms(a);
    if r > 0.0 { peak(a) / r } else { 0.0 }
}

/// Vibration dose value, (∫ a⁴ dt)^¼ in m/s^1.75 (ISO 2631-1:1997 eq. 5), by the trapezoidal
/// rule over the samples.
pub fn vdv(a: &[f64], dt: f64) -> f64 {
    let fourth: Vec<f64> = a.iter().map(|v| v.powi(4)).collect();
    trapezoid(&fourth, dt).powf(0.25)
}

fn trapezoid(y: &[f64], dt: f64) -> f64 {
    match y.len() {
        0 | 1 => 0.0,
        n => dt * (y.iter().sum::<f64>() - 0.5 * (y[0] + y[n - 1])),
    }
}

/// The running RMS with linear integration over the last τ seconds at every sample,
/// √(1/τ ∫_{t−τ}^t a² dt) (ISO 2631-1:1997 eq. 2; before τ has passed the signal is taken as 0
/// before its start, so the value is still divided by τ).
pub fn running_rms(a: &[f64], dt: f64, tau: f64) -> Vec<f64> {
    let window = ((tau / dt).round() as usize).max(1);
    let mut sum = 0.0;
    let mut out = Vec::with_capacity(a.len());
    for (i, v) in a.iter().enumerate() {
        sum += v * v;
        if i >= window {
            sum -= a[i - window] * a[i - window];
        }
        out.push((sum.max(0.0) / window as f64).sqrt());
    }
    out
}

/// Maximum transient vibration value, the largest 1-s running RMS (ISO 2631-1:1997 eq. 3, τ = 1 s).
pub fn mtvv(a: &[f64], dt: f64) -> f64 {
    running_rms(a, dt, 1.0).into_iter().fold(0.0, f64::max)
}

/// RMS values of consecutive blocks of `seconds` (EN 12299:2009 eq. 1 with T = 5 s, the Mean
/// Comfort method's a_ZP values; thesis eq. P.1). A remainder shorter than a block is no block (the
/// sliding values of [`running_rms`] cover it); a record shorter than one block is one block. The
/// standard's Mean Comfort takes 5-minute zones: over a crossing of seconds, N_MV,z from these is an
/// indication, not the standard's measure.
pub fn block_rms(a: &[f64], dt: f64, seconds: f64) -> Vec<f64> {
    let block = ((seconds / dt).round() as usize).max(1);
    if a.len() < block {
        return vec![rms(a)];
    }
    a.chunks_exact(block).map(rms).collect()
}

/// The p-th percentile (0 ≤ p ≤ 100) by linear interpolation between order statistics (the
/// definition EN 12299 uses is not in a source read here; this is Hyndman & Fan's type 7).
pub fn percentile(values: &[f64], p: f64) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let x = p / 100.0 * (v.len() - 1) as f64;
    let (i, frac) = (x.floor() as usize, x - x.floor());
    if i + 1 < v.len() { v[i] + frac * (v[i + 1] - v[i]) } else { v[i] }
}
