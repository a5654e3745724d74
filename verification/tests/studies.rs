//! Convergence in modes and the dynamic amplification of a moving force.

use vbi_reference::{Beam, SolveOptions};
use vbi_scenario::Scenario;
use vbi_verification::amplification::dynamic_amplification;
use vbi_verification::mode_convergence::mode_convergence;
use vbi_verification::scenario_reference::reference_problem;

fn thesis_case() -> (vbi_reference::Crossing, SolveOptions) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenarios/thesis-e1-single-25m.toml");
    let scenario = Scenario::load(std::path::Path::new(path)).unwrap();
    let (crossing, mut options) = reference_problem(&scenario).unwrap();
    options.step = 1e-4;
    (crossing, options)
}

/// The error of the peaks against 50 modes shrinks as modes are added; the first mode alone (the
/// thesis's choice) misses the peak vehicle acceleration by more than 10 %, the deflection by < 2 %.
#[test]
fn peaks_converge_in_modes() {
    let (crossing, options) = thesis_case();
    let rows = mode_convergence(&crossing, &options, &[1, 2, 5, 10, 20, 50]).unwrap();
    let last = rows[5];
    let err_u: Vec<f64> = rows.iter().map(|r| (r.peak_midspan_u / last.peak_midspan_u - 1.0).abs()).collect();
    let err_a: Vec<f64> = rows.iter().map(|r| (r.peak_body_a / last.peak_body_a - 1.0).abs()).collect();
    for k in 1..5 {
        assert!(err_u[k] < err_u[k - 1], "deflection: {err_u:?}");
        assert!(err_a[k] < err_a[k - 1], "acceleration: {err_a:?}");
    }
    assert!(err_a[0] > 0.10 && err_u[0] < 0.02, "one mode: {} / {}", err_a[0], err_u[0]);
    assert!(err_u[3] < 1e-3 && err_a[3] < 2e-3, "ten modes: {} / {}", err_u[3], err_a[3]);
}

/// Frýba's classic result for an undamped beam: the dynamic coefficient peaks at about 1.74 near
/// α ≈ 0.6 (Frýba 1999, §1.3: 1.743 at α = 0.618), and tends to 1 as α → 0.
#[test]
fn dynamic_amplification_reproduces_fryba() {
    let beam = Beam {
        table: None,
        length: 25.0,
        bending_stiffness: 8.323e9,
        mass_per_length: 2303.0,
        damping_ratio: 0.0,
        modes: 10,
    };
    let alphas: Vec<f64> = (1..=30).map(|k| 0.05 * k as f64).collect();
    let rows = dynamic_amplification(&beam, &alphas, 4000);
    let top = rows.iter().max_by(|a, b| a.overall.total_cmp(&b.overall)).unwrap();
    assert!((1.70..1.76).contains(&top.overall), "max {}", top.overall);
    assert!((0.5..0.7).contains(&top.alpha), "at alpha {}", top.alpha);
    let slow = dynamic_amplification(&beam, &[0.005], 4000)[0];
    assert!((slow.overall - 1.0).abs() < 0.02, "alpha 0.005: {}", slow.overall);
}
