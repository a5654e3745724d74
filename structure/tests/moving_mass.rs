//! The beam model with wheelsets riding on it (the unsprung masses on the bridge side): a moving mass,
//! and a train of them, stepped as an FMU would be, against the reference crate's monolithic solution
//! (the same masses in its modal mass matrix, integrated by DOP853).

use vbi_reference::{Beam, Crossing, GRAVITY, SolveOptions, SprungMass, Tolerances, solve};
use vbi_structure::beam::{ContactLoad, ModalBeam, StepCache};

const SPEED: f64 = 125.0 / 3.6;

/// Moving masses (offset, mass) over the 25 m beam of App. E.1.3 with 10 modes.
fn masses() -> Vec<(f64, f64)> {
    vec![(0.0, 11_020.0), (6.6, 4_800.0), (20.0, 11_020.0)]
}

/// The reference: each mass as an unsprung mass under a negligible sprung one (1 g on 1 N/m).
fn reference(end: f64) -> vbi_reference::Solution {
    let beam = Beam {
        table: None,
        length: 25.0,
        bending_stiffness: 2.87e9 * 2.90,
        mass_per_length: 2303.0,
        damping_ratio: 0.0,
        modes: 10,
    };
    let riders = masses()
        .into_iter()
        .map(|(offset, m)| SprungMass { unsprung_mass: m, ..SprungMass::new(offset, 1e-3, 1.0, 0.0) })
        .collect();
    let crossing = Crossing::of_masses(beam, SPEED, GRAVITY, riders, vec![]);
    let options = SolveOptions { step: 1e-3, end, tolerances: Tolerances { rtol: 1e-12, atol: 1e-16 } };
    solve(&crossing, &options).unwrap()
}

/// Midspan deflection on the 1 ms grid stepped by h (a divisor of 1 ms).
fn stepped(h: f64, end: f64) -> Vec<f64> {
    let mut beam = ModalBeam::new(25.0, 2.87e9 * 2.90, 2303.0, 0.0, 10);
    let mut cache = StepCache::default();
    let per_sample = (1e-3 / h).round() as usize;
    let samples = (end / 1e-3).round() as usize;
    let mut out = vec![0.0];
    for k in 0..samples * per_sample {
        let t = k as f64 * h;
        let contacts: Vec<ContactLoad> = masses()
            .into_iter()
            .map(|(offset, m)| ContactLoad {
                x: SPEED * t - offset,
                speed: SPEED,
                force: [m * GRAVITY, 0.0, 0.0],
                unsprung_mass: m,
            })
            .collect();
        beam.advance(t, h, &contacts, &mut cache).unwrap();
        if (k + 1) % per_sample == 0 {
            out.push(beam.deflection(12.5));
        }
    }
    out
}

fn error(h: f64, reference: &[f64], end: f64) -> f64 {
    let ours = stepped(h, end);
    let peak = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    ours.iter().zip(reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / peak
}

/// The wheelsets' inertia is collocated by a quadratic at the Lobatto points of each step, so the
/// deflection converges with order 3 or more: at 1 ms it agrees with the monolithic reference to
/// 3e-5 of the peak (measured 1.2e-5), and halving the step gains at least 2³ (measured 12).
#[test]
fn moving_masses_agree_with_the_monolithic_reference() {
    let end = 1.5;
    let r = reference(end);
    let (coarse, fine) = (error(1e-3, &r.midspan_u, end), error(5e-4, &r.midspan_u, end));
    assert!(coarse < 3e-5, "error at 1 ms {coarse:e}");
    assert!(coarse / fine > 8.0, "1 ms {coarse:e}, 0.5 ms {fine:e}");
}

/// A heavy wheelset alone at steps far beyond the 10th mode's period (ω₁₀h = 6 and 12) stays bounded
/// and near the fine-step peak: the collocation interpolates the inertia, so it does not amplify the
/// fast modes as an extrapolation would.
#[test]
fn long_steps_stay_stable() {
    let peak = |h: f64| {
        let mut beam = ModalBeam::new(25.0, 2.87e9 * 2.90, 2303.0, 0.0, 10);
        let mut cache = StepCache::default();
        let mut peak = 0.0f64;
        for k in 0..(0.72 / h) as usize {
            let t = k as f64 * h;
            let c = ContactLoad {
                x: SPEED * t,
                speed: SPEED,
                force: [11_020.0 * GRAVITY, 0.0, 0.0],
                unsprung_mass: 11_020.0,
            };
            beam.advance(t, h, &[c], &mut cache).unwrap();
            peak = peak.max(beam.deflection(12.5).abs());
        }
        peak
    };
    let fine = peak(1.25e-4);
    for h in [2e-3, 4e-3] {
        let p = peak(h);
        assert!((p / fine - 1.0).abs() < 1e-2, "h {h}: peak {p:e} vs {fine:e}");
    }
}
