//! Spectra of sampled signals: the single-sided amplitude spectrum and the power spectral density by
//! Welch's method (Hann window, segments overlapping by half), and uneven samples resampled first.

use std::f64::consts::PI;

use rustfft::FftPlannerScalar;
use rustfft::num_complex::Complex64;

/// A spectrum: frequencies (Hz) and values.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Spectrum {
    /// Frequencies, Hz, from 0 up to the Nyquist frequency.
    pub frequency: Vec<f64>,
    /// Amplitude (the signal's unit) or power spectral density (unit²/Hz).
    pub value: Vec<f64>,
}

impl Spectrum {
    /// The frequency of the largest value above `from` Hz (None if there is none).
    pub fn peak_above(&self, from: f64) -> Option<f64> {
        self.frequency
            .iter()
            .zip(&self.value)
            .filter(|(f, _)| **f > from)
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(f, _)| *f)
    }
}

/// The periodic Hann window of n points, w_k = ½ (1 − cos 2πk/n).
pub fn hann(n: usize) -> Vec<f64> {
    (0..n).map(|k| 0.5 * (1.0 - (2.0 * PI * k as f64 / n as f64).cos())).collect()
}

fn fft(x: &[f64]) -> Vec<Complex64> {
    let mut buffer: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    // The scalar planner: the same bits on every machine.
    FftPlannerScalar::<f64>::new().plan_fft_forward(buffer.len()).process(&mut buffer);
    buffer
}

/// The single-sided amplitude spectrum of `a` (interval dt) with a Hann window, scaled by the
/// window's coherent gain so that a sine of amplitude A shows a peak of A at its frequency (when
/// that falls on a bin; the mean is removed first).
pub fn amplitude(a: &[f64], dt: f64) -> Spectrum {
    let n = a.len();
    if n < 2 {
        return Spectrum::default();
    }
    let mean = a.iter().sum::<f64>() / n as f64;
    let w = hann(n);
    let gain: f64 = w.iter().sum::<f64>();
    let x: Vec<f64> = a.iter().zip(&w).map(|(v, w)| (v - mean) * w).collect();
    let spectrum = fft(&x);
    let half = n / 2;
    let frequency = (0..=half).map(|k| k as f64 / (n as f64 * dt)).collect();
    let value = (0..=half)
        .map(|k| {
            let one_sided = if k == 0 || (n % 2 == 0 && k == half) { 1.0 } else { 2.0 };
            one_sided * spectrum[k].norm() / gain
        })
        .collect();
    Spectrum { frequency, value }
}

/// The power spectral density of `a` (interval dt) by Welch's method: Hann-windowed segments of
/// `segment` samples overlapping by half, each with its mean removed, periodograms averaged
/// (single-sided, unit²/Hz, so that its integral over frequency is the variance). A record shorter
/// than a segment is one segment.
pub fn welch(a: &[f64], dt: f64, segment: usize) -> Spectrum {
    let m = segment.min(a.len());
    if m < 2 {
        return Spectrum::default();
    }
    let w = hann(m);
    let energy: f64 = w.iter().map(|v| v * v).sum();
    let step = (m / 2).max(1);
    let half = m / 2;
    let mut sum = vec![0.0; half + 1];
    let mut count = 0;
    let mut start = 0;
    while start + m <= a.len() {
        let part = &a[start..start + m];
        let mean = part.iter().sum::<f64>() / m as f64;
        let x: Vec<f64> = part.iter().zip(&w).map(|(v, w)| (v - mean) * w).collect();
        for (k, c) in fft(&x).iter().take(half + 1).enumerate() {
            let one_sided = if k == 0 || (m % 2 == 0 && k == half) { 1.0 } else { 2.0 };
            sum[k] += one_sided * c.norm_sqr() * dt / energy;
        }
        count += 1;
        start += step;
    }
    let frequency = (0..=half).map(|k| k as f64 / (m as f64 * dt)).collect();
    Spectrum { frequency, value: sum.into_iter().map(|s| s / count as f64).collect() }
}

/// Samples at uneven times resampled onto the even grid t₀ + k dt by linear interpolation, with dt
/// the median interval unless given (measurements need this before any FFT or weighting). Times
/// must not decrease (a repeated time's last sample is the one interpolated from); at most
/// [`crate::MAX_SAMPLES`] samples result.
pub fn resample(t: &[f64], a: &[f64], dt: Option<f64>) -> Result<(f64, Vec<f64>), String> {
    if t.len() != a.len() || t.len() < 2 {
        return Err(format!("{} times and {} values: need two or more of each, as many", t.len(), a.len()));
    }
    if let Some(k) = t.windows(2).position(|w| w[1] < w[0] || w[1].is_nan() || w[0].is_nan()) {
        return Err(format!("the times do not increase at sample {} ({} after {})", k + 2, t[k + 1], t[k]));
    }
    let dt = match dt {
        Some(d) => d,
        None => {
            let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).filter(|d| *d > 0.0).collect();
            steps.sort_by(f64::total_cmp);
            *steps.get(steps.len() / 2).ok_or("every time is the same")?
        }
    };
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(format!("the interval {dt} s is not a positive number"));
    }
    let span = t[t.len() - 1] - t[0];
    let count = (span / dt).floor() + 1.0;
    if count > crate::MAX_SAMPLES as f64 {
        return Err(format!(
            "{count:e} samples of {dt:e} s over {span:e} s is more than {:e}: is a time wrong?",
            crate::MAX_SAMPLES as f64
        ));
    }
    let count = count as usize;
    let mut out = Vec::with_capacity(count);
    let mut j = 0;
    for k in 0..count {
        let time = t[0] + k as f64 * dt;
        while j + 2 < t.len() && t[j + 1] <= time {
            j += 1;
        }
        let (t0, t1) = (t[j], t[j + 1]);
        let value = if t1 > t0 { a[j] + (a[j + 1] - a[j]) * (time - t0) / (t1 - t0) } else { a[j] };
        out.push(value);
    }
    Ok((dt, out))
}
