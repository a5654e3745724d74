//! The random rails have their target spectra and variances, and a seed fixes a rail's bytes.

use std::f64::consts::PI;

use vbi_comfort::spectrum::welch;
use vbi_track::{RandomRail, Spectrum};

const BAND: [f64; 2] = [1.0, 120.0];
const DX: f64 = 0.125;
const SEEDS: u64 = 8;

/// Samples of one period at DX.
fn samples(rail: &RandomRail) -> Vec<f64> {
    let n = (rail.period() / DX) as usize;
    (0..n).map(|j| rail.at(j as f64 * DX)[0]).collect()
}

/// A Welch estimate (Hann, 1024 m segments, half overlap) of the one-sided PSD in cycles/m, averaged
/// over eight seeds, against the target 2π S(2π n) averaged over the same bins, in each whole octave
/// of the band 1–120 m: within 10 % for every family and class. (With some 1 900 segments' worth of
/// bins per octave and the spectra's curvature across a Hann main lobe far below that, the estimate's
/// own scatter is a few per cent.)
#[test]
fn welch_estimates_follow_the_spectra_in_octave_bands() {
    for spectrum in Spectrum::all() {
        let mut mean: Vec<f64> = Vec::new();
        let mut frequency = Vec::new();
        for seed in 0..SEEDS {
            let rail = RandomRail::generate(spectrum, BAND, 1.0, seed).unwrap();
            let w = welch(&samples(&rail), DX, 8192);
            if mean.is_empty() {
                mean = vec![0.0; w.value.len()];
                frequency = w.frequency.clone();
            }
            mean.iter_mut().zip(&w.value).for_each(|(m, v)| *m += v / SEEDS as f64);
        }
        let mut low = 1.0 / BAND[1];
        while 2.0 * low <= 1.0 / BAND[0] {
            let bins: Vec<usize> =
                (0..frequency.len()).filter(|&k| frequency[k] >= low && frequency[k] < 2.0 * low).collect();
            let estimate: f64 = bins.iter().map(|&k| mean[k]).sum::<f64>();
            let target: f64 = bins.iter().map(|&k| 2.0 * PI * spectrum.density(2.0 * PI * frequency[k])).sum::<f64>();
            let ratio = estimate / target;
            assert!(
                (ratio - 1.0).abs() < 0.10,
                "{}: octave from {low:.4} cycles/m: Welch / target = {ratio:.3}",
                spectrum.name()
            );
            low *= 2.0;
        }
    }
}

/// The variance over a period is the band integral ∫ S dΩ (to the half wavenumber cells at the band's
/// edges: below 1 %), for every family; and the scale goes with the amplitude.
#[test]
fn variance_is_the_band_integral() {
    for spectrum in Spectrum::all() {
        let rail = RandomRail::generate(spectrum, BAND, 1.0, 3).unwrap();
        let z = samples(&rail);
        let sample = z.iter().map(|v| v * v).sum::<f64>() / z.len() as f64;
        let integral = spectrum.variance(2.0 * PI / BAND[1], 2.0 * PI / BAND[0]);
        assert!((sample / integral - 1.0).abs() < 0.01, "{}: {sample:e} vs {integral:e}", spectrum.name());
        assert!((rail.variance() / integral - 1.0).abs() < 0.01);
        let doubled = RandomRail::generate(spectrum, BAND, 2.0, 3).unwrap();
        assert!((doubled.at(12.3)[0] - 2.0 * rail.at(12.3)[0]).abs() < 1e-15);
    }
}

/// The same seed gives the same bytes; another seed another rail, uncorrelated (their correlation
/// over a period below 0.2: with the band's long waves it scatters by some 0.05 from seed to seed).
#[test]
fn a_seed_fixes_the_rail() {
    let a = samples(&RandomRail::generate(Spectrum::GermanLow, BAND, 1.0, 42).unwrap());
    let b = samples(&RandomRail::generate(Spectrum::GermanLow, BAND, 1.0, 42).unwrap());
    let c = samples(&RandomRail::generate(Spectrum::GermanLow, BAND, 1.0, 43).unwrap());
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
    let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(p, q)| p * q).sum::<f64>();
    let correlation = dot(&a, &c) / (dot(&a, &a) * dot(&c, &c)).sqrt();
    assert!(correlation.abs() < 0.2, "{correlation}");
    assert_ne!(a, c);
}
