//! The beam model under a moving constant force, stepped as an FMU would be, against Frýba's series
//! (the independent reference crate).

use vbi_reference::fryba::{deflection, speed_for_parameter};
use vbi_reference::{Beam, MovingForce};
use vbi_structure::beam::{ContactLoad, ModalBeam, StepCache};

fn run(alpha: f64, zeta: f64, h: f64) -> f64 {
    run_with(alpha, zeta, h, 10)
}

fn run_with(alpha: f64, zeta: f64, h: f64, modes: usize) -> f64 {
    let reference = Beam {
        table: None,
        length: 25.0,
        bending_stiffness: 8.323e9,
        mass_per_length: 2303.0,
        damping_ratio: zeta,
        modes,
    };
    let speed = speed_for_parameter(&reference, alpha);
    let mut beam = ModalBeam::new(25.0, 8.323e9, 2303.0, zeta, modes);
    let mut cache = StepCache::default();
    let load = MovingForce { offset: 1.3, force: 1.0e5 };
    let steps = ((25.0 + 1.3) / speed / h) as usize + 300;
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    for k in 0..steps {
        let t = k as f64 * h;
        let contact =
            ContactLoad { x: speed * t - load.offset, speed, force: [load.force, 0.0, 0.0], unsprung_mass: 0.0 };
        beam.advance(0.0, h, &[contact], &mut cache).unwrap();
        let ours = beam.deflection(12.5);
        let exact = deflection(&reference, speed, std::slice::from_ref(&load), 12.5, t + h);
        worst = worst.max((ours - exact).abs());
        peak = peak.max(exact.abs());
    }
    worst / peak
}

/// Exact modal steps: the only error is the degree-5 expansion of sin(β_n x(τ)) over a step, of
/// relative size (β_n v h)⁶/720, so the midspan deflection matches the series to 1e-9 of its peak at
/// communication steps of a few ms, also when the force enters and leaves inside a step (offset 1.3 m
/// is not a multiple of the distance per step). At 10 ms and 72 m/s (β₁₀ v h = 0.9) it is 1e-7.
#[test]
fn matches_fryba_at_several_speeds_and_steps() {
    for (alpha, zeta, h, bound) in
        [(0.1, 0.0, 1e-3, 1e-9), (0.5, 0.0, 2e-3, 1e-9), (1.0, 0.02, 5e-4, 1e-9), (0.3, 0.01, 1e-2, 1e-6)]
    {
        let e = run(alpha, zeta, h);
        assert!(e < bound, "alpha {alpha}, zeta {zeta}, h {h}: {e:e}");
    }
}

/// The truncation error falls like h⁶: halving the step cuts it by at least 2⁵.
#[test]
fn expansion_error_is_sixth_order() {
    let (coarse, fine) = (run(0.3, 0.01, 1e-2), run(0.3, 0.01, 5e-3));
    assert!(coarse / fine > 32.0, "{coarse:e} / {fine:e}");
}

/// Where one step would break the expansion's bound (β_N v h up to 17: many modes, or a long step),
/// the beam advances in parts that keep it, so the deflection still matches the series: 1000 modes at
/// 1 ms (β_N v h ≈ 2.9), and 10 modes at 0.1 s and 0.25 s (β₁₀ v h ≈ 10, 25). Before, these gave
/// accelerations of thousands of m/s² with fmi2OK.
#[test]
fn long_steps_and_many_modes_keep_the_bound() {
    for (modes, h, bound) in [(1000, 1e-3, 1e-6), (10, 0.1, 1e-6), (10, 0.25, 1e-6)] {
        let e = run_with(0.3, 0.01, h, modes);
        assert!(e < bound, "{modes} modes, h {h}: {e:e}");
    }
}

/// Peak midspan acceleration of a force crossing the beam of `modes` modes at 100 km/h, stepped by h.
fn peak_acceleration(modes: usize, h: f64) -> f64 {
    use vbi_structure::beam::RailScratch;
    let speed = 100.0 / 3.6;
    let mut beam = ModalBeam::new(25.0, 8.323e9, 2303.0, 0.02, modes);
    let (mut cache, mut scratch, mut rails) = (StepCache::default(), RailScratch::default(), vec![]);
    let mut peak = 0.0f64;
    for k in 0..(25.0 / speed / h) as usize {
        let t = (k + 1) as f64 * h;
        let load = |t: f64| ContactLoad { x: speed * t, speed, force: [1.0e5, 0.0, 0.0], unsprung_mass: 0.0 };
        beam.advance(t - h, h, &[load(t - h)], &mut cache).unwrap();
        peak = peak.max(beam.rails_and_acceleration(&[load(t)], 12.5, &mut scratch, &mut rails).abs());
    }
    peak
}

/// The accelerations, which the high modes dominate, keep the bound too: with 1000 modes the peak
/// midspan acceleration at 1 ms is within 1 % of the one at 0.1 ms (it was 2.2e3 m/s² before the
/// beam advanced in parts).
#[test]
fn many_modes_give_the_converged_acceleration() {
    let (coarse, fine) = (peak_acceleration(1000, 1e-3), peak_acceleration(1000, 1e-4));
    assert!(fine.is_finite() && (coarse / fine - 1.0).abs() < 1e-2, "{coarse} at 1 ms, {fine} at 0.1 ms");
}

/// A step whose loads sweep the highest mode through more phase than a million parts of 1 can keep
/// within the expansion's bound is refused, and the beam is left as it was.
#[test]
fn a_step_beyond_the_expansion_is_refused_not_taken() {
    let mut beam = ModalBeam::new(25.0, 8.323e9, 2303.0, 0.0, 1000);
    let mut cache = StepCache::default();
    let contact = |speed: f64| ContactLoad { x: 3.0, speed, force: [1.0e5, 0.0, 0.0], unsprung_mass: 0.0 };
    // β_1000 = 125.7 /m: at 1e5 m/s over 0.1 s the phase is 1.3e6.
    let e = beam.advance(0.0, 0.1, &[contact(1e5)], &mut cache).unwrap_err();
    assert!(e.contains("phase") && e.contains("smaller step"), "{e}");
    assert!(beam.q.iter().chain(&beam.qd).all(|v| *v == 0.0), "the beam did not move");
    // Within the limit (phase 1.3e5, as many parts) the step is taken.
    beam.advance(0.0, 0.01, &[contact(1e5)], &mut cache).unwrap();
    assert!(beam.deflection(12.5).is_finite() && beam.deflection(12.5) != 0.0);
}
