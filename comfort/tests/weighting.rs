//! The weightings against the standards: the analog Wk against ISO 2631-1:1997 Table 3 (its values
//! at the one-third-octave centres, to their three digits), and the digital weighting of sines
//! against the analog |H| at every centre from 0.5 to 80 Hz up to a quarter of the sampling rate.

use vbi_comfort::measures::rms;
use vbi_comfort::weighting::{WB_EN12299, WB_ISO, WK, Weighting};

/// One-third-octave centres, 0.5 to 80 Hz (nominal, as the standards' tables print them).
const CENTRES: [f64; 23] = [
    0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0,
    63.0, 80.0,
];

/// ISO 2631-1:1997 Table 3, Wk (factor × 1000), band limiting included, at the nominal centres.
const WK_TABLE: [f64; 23] = [
    418.0, 459.0, 477.0, 482.0, 484.0, 494.0, 531.0, 631.0, 804.0, 967.0, 1039.0, 1054.0, 1036.0, 988.0, 902.0, 768.0,
    636.0, 513.0, 405.0, 314.0, 246.0, 186.0, 132.0,
];

#[test]
fn wk_is_the_standards_table() {
    for (f, table) in CENTRES.iter().zip(WK_TABLE) {
        // At the nominal centres, to the table's three digits: its rounding and 0.1 %.
        let ours = 1000.0 * WK.magnitude(*f);
        assert!((ours - table).abs() <= 0.5 + 1e-3 * table, "{f} Hz: {ours:.2} vs {table}");
    }
}

/// The weighted RMS of a unit sine after its start-up transient, over its steady part.
fn weighted_sine_rms(w: &Weighting, f: f64, fs: f64) -> f64 {
    let dt = 1.0 / fs;
    let n = (60.0 * fs) as usize;
    let a: Vec<f64> = (0..n).map(|k| (2.0 * std::f64::consts::PI * f * k as f64 * dt).sin()).collect();
    let out = w.apply(&a, dt);
    // 20 s for the 0.4 Hz band limit to settle, then whole periods.
    let start = (20.0 * fs) as usize;
    let periods = ((n - start) as f64 * dt * f).floor();
    let end = start + (periods / f * fs).round() as usize;
    rms(&out[start..end])
}

#[test]
fn the_digital_weightings_follow_the_analog_ones_within_one_percent() {
    for w in [WB_ISO, WK, WB_EN12299] {
        for fs in [1000.0, 64.0] {
            for &f in CENTRES.iter().filter(|f| **f <= fs / 4.0) {
                let expected = w.magnitude(f) / 2f64.sqrt();
                let ours = weighted_sine_rms(&w, f, fs);
                assert!((ours / expected - 1.0).abs() < 0.01, "{} at {f} Hz, fs {fs}: {ours} vs {expected}", w.name);
            }
        }
    }
}

/// Wb and Wk differ where ISO 2631-1 says (primarily below 4 Hz, thesis App. P.1.2), and the two Wb
/// parameter sets differ from each other.
#[test]
fn wb_differs_from_wk_below_four_hertz() {
    let gap = |f: f64| (WB_ISO.magnitude(f) / WK.magnitude(f) - 1.0).abs();
    assert!(gap(1.0) > 0.1 && gap(2.0) > 0.05, "{} {}", gap(1.0), gap(2.0));
    assert!(gap(6.3) < 0.1);
    assert!((WB_ISO.magnitude(5.0) / WB_EN12299.magnitude(5.0) - 1.0).abs() > 0.01);
}
