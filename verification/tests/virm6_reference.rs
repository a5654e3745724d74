//! The reference of the thesis's own train: the VIRM-6 (each train model) at 125 km/h over the 25 m
//! beam of App. E.1.3, converged in the integrator's tolerance and in the number of modes.

use std::path::Path;

use vbi_reference::{Solution, peak, solve};
use vbi_scenario::{Scenario, TrainModel};
use vbi_verification::scenario_reference::reference_problem;

fn solved(model: TrainModel, modes: usize, rtol: f64) -> Solution {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/virm6-coach-25m.toml");
    let mut s = Scenario::load(&path).unwrap();
    s.train.model = model;
    s.bridge.modes = modes;
    let (crossing, mut options) = reference_problem(&s).unwrap();
    options.tolerances.rtol = rtol;
    options.tolerances.atol = 1e-16;
    solve(&crossing, &options).unwrap()
}

/// Peak midspan deflection and every peak body acceleration.
fn peaks(s: &Solution) -> Vec<f64> {
    std::iter::once(peak(&s.midspan_u)).chain(s.bodies.iter().map(|b| peak(&b.a))).collect()
}

fn largest_change(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x / y - 1.0).abs()).fold(0.0, f64::max)
}

/// rtol 1e-10 (the scenarios' default) against 1e-12: the peaks agree to 1e-7 (measured ≤ 1e-8), the
/// 1-DOF bodies' to 1e-5 (1.2e-6: their accelerations jump where a wheel enters or leaves).
/// 10 modes (the scenario) against 40: the midspan peak within 1e-4 (measured 3e-5 coach, 4e-5
/// 1-DOF), the body peaks within 1e-3 for the coach and 2-DOF (1e-4 measured) and 5e-3 for the 1-DOF
/// (2.8e-3: its body sits on the secondary suspension straight over the rail, whose velocity the high
/// modes carry); 20 modes against 40 are at least three times closer still (measured 4–10).
#[test]
fn the_virm6_reference_is_converged_in_tolerance_and_modes() {
    let models = [(TrainModel::Coach, 1e-7, 1e-3), (TrainModel::TwoDof, 1e-7, 1e-3), (TrainModel::OneDof, 1e-5, 5e-3)];
    for (model, tolerance_bound, body_bound) in models {
        let fine = peaks(&solved(model, 10, 1e-12));
        assert_eq!(fine.len(), 13);
        assert!(largest_change(&peaks(&solved(model, 10, 1e-10)), &fine) < tolerance_bound, "{model:?}: tolerance");
        let (ten, twenty, forty) = (fine, peaks(&solved(model, 20, 1e-10)), peaks(&solved(model, 40, 1e-10)));
        assert!((ten[0] / forty[0] - 1.0).abs() < 1e-4, "{model:?}: midspan with 10 modes");
        assert!(largest_change(&ten[1..], &forty[1..]) < body_bound, "{model:?}: bodies with 10 modes");
        assert!(largest_change(&twenty, &forty) < largest_change(&ten, &forty) / 3.0, "{model:?}: 20 modes");
    }
}
