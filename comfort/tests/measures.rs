//! The measures on signals with known answers.

use std::f64::consts::PI;

use vbi_comfort::measures::{block_rms, crest_factor, mtvv, percentile, rms, running_rms, vdv};
use vbi_comfort::spectrum::{amplitude, resample, welch};
use vbi_comfort::{assess, scales};

fn sine(amplitude: f64, f: f64, dt: f64, seconds: f64) -> Vec<f64> {
    (0..=(seconds / dt).round() as usize).map(|k| amplitude * (2.0 * PI * f * k as f64 * dt).sin()).collect()
}

#[test]
fn a_sine_has_its_rms_crest_factor_and_vdv() {
    let (a, dt, seconds) = (0.7, 1e-3, 10.0);
    let x = sine(a, 2.0, dt, seconds);
    assert!((rms(&x) / (a / 2f64.sqrt()) - 1.0).abs() < 1e-4);
    assert!((crest_factor(&x) - 2f64.sqrt()).abs() < 1e-4);
    // ∫ A⁴ sin⁴ = 3 A⁴ T / 8.
    let exact = (3.0 * a.powi(4) * seconds / 8.0).powf(0.25);
    assert!((vdv(&x, dt) / exact - 1.0).abs() < 1e-4, "{} vs {exact}", vdv(&x, dt));
}

#[test]
fn the_running_rms_and_mtvv_see_a_burst() {
    // 0.5 s of a 1 m/s² constant in 10 s of rest: the 1-s running RMS peaks at √0.5.
    let dt = 1e-3;
    let x: Vec<f64> = (0..10_000).map(|k| if (4000..4500).contains(&k) { 1.0 } else { 0.0 }).collect();
    assert!((mtvv(&x, dt) - 0.5f64.sqrt()).abs() < 1e-9);
    let r = running_rms(&x, dt, 1.0);
    assert_eq!(r[3999], 0.0);
    assert!((r[4999] - 0.5f64.sqrt()).abs() < 1e-9 && r[5600] == 0.0);
}

#[test]
fn five_second_blocks_and_their_95th_percentile() {
    // 20 s: blocks of rms 1, 2, 3, 4.
    let dt = 0.01;
    let x: Vec<f64> = (0..2000).map(|k| (k / 500 + 1) as f64).collect();
    let blocks = block_rms(&x, dt, 5.0);
    assert_eq!(blocks, vec![1.0, 2.0, 3.0, 4.0]);
    assert!((percentile(&blocks, 95.0) - 3.85).abs() < 1e-12);
    let ranks: Vec<f64> = (1..=101).map(f64::from).collect();
    assert_eq!(percentile(&ranks, 95.0), 96.0);
}

#[test]
fn spectra_find_a_sine_and_keep_the_variance() {
    let dt = 1e-3;
    let x = sine(0.3, 12.5, dt, 8.0 - dt);
    let s = amplitude(&x, dt);
    let at = s.frequency.iter().position(|f| (*f - 12.5).abs() < 1e-9).unwrap();
    assert!((s.value[at] - 0.3).abs() < 1e-3, "{}", s.value[at]);
    assert_eq!(s.peak_above(1.0), Some(12.5));
    // Welch: the PSD integrates to the variance (Parseval), here of a sine plus a slow drift.
    let y: Vec<f64> = x.iter().enumerate().map(|(k, v)| v + 0.05 * (k as f64 * dt * 0.37).sin()).collect();
    let p = welch(&y, dt, 2048);
    let df = p.frequency[1] - p.frequency[0];
    let integral: f64 = p.value.iter().sum::<f64>() * df;
    assert!((integral / (0.3f64.powi(2) / 2.0) - 1.0).abs() < 0.05, "{integral}");
    assert!((p.peak_above(1.0).unwrap() - 12.5).abs() < 2.0 * df);
}

#[test]
fn uneven_samples_are_resampled_linearly() {
    let t = [0.0, 0.01, 0.025, 0.03, 0.05, 0.06];
    let a: Vec<f64> = t.iter().map(|t| 3.0 * t - 1.0).collect();
    let (dt, even) = resample(&t, &a, None).unwrap();
    assert!((dt - 0.01).abs() < 1e-15);
    for (k, v) in even.iter().enumerate() {
        assert!((v - (3.0 * k as f64 * dt - 1.0)).abs() < 1e-12);
    }
    assert!(resample(&[0.0, 0.1, 0.05], &[1.0, 2.0, 3.0], None).unwrap_err().contains("do not increase"));
}

#[test]
fn the_verdicts_follow_their_tables() {
    assert_eq!(scales::eurocode_level(0.99), "very good");
    assert_eq!(scales::eurocode_level(1.3), "good");
    assert_eq!(scales::eurocode_level(1.31), "acceptable");
    assert_eq!(scales::eurocode_level(2.01), "not acceptable");
    assert_eq!(scales::iso2631_perception(0.3), "not uncomfortable");
    assert_eq!(scales::en12299_mean_comfort(2.5), "medium");
    assert_eq!(scales::deck_acceleration_limit(true), 3.5);
}

#[test]
fn an_assessment_refuses_what_is_not_a_signal() {
    assert!(assess(&[0.0], 1e-3).unwrap_err().contains("two or more"));
    assert!(assess(&[0.0, f64::NAN], 1e-3).unwrap_err().contains("sample 2"));
    assert!(assess(&[0.0, 1.0], 0.0).unwrap_err().contains("interval"));
    let x = sine(0.5, 3.15, 1e-3, 30.0);
    let v = assess(&x, 1e-3).unwrap();
    let expected = vbi_comfort::weighting::WB_ISO.magnitude(3.15) * v.rms;
    assert!((v.wb_rms / expected - 1.0).abs() < 0.02, "{v:?}: {expected}");
    assert_eq!(v.eurocode_level, "very good");
    assert!((v.en12299_n_mv - 6.0 * v.en12299_p95).abs() < 1e-12);
}
