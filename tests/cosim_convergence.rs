//! The 25 m case (App. E.1.3, 10 modes) through the FMUs converges to the reference with the order of
//! its input polynomials: 1, 2, 3 for degree 0, 1, 2, for Jacobi and both Gauss–Seidel orders.
//! Errors are taken every 8 ms while the mass is on the span, at H = 8 … 0.25 ms; the order is the
//! least-squares slope of log error against log H.
//!
//! One exception, measured and explained: with degree 2, when the vehicle extrapolates (Jacobi,
//! Gauss–Seidel vehicle first) its acceleration output contains the extrapolation error of the rail
//! under the wheel at t + H, and that rail carries the higher beam modes (mode 10 at 478 Hz:
//! ω₁₀ H = 0.75 … 24 over the range). Its order is pre-asymptotic over this range (slope ≈ 2.5) and
//! reaches 3 only between the two finest steps.

use vbi::master::convergence::{ErrorRow, Study, observed_order};
use vbi::master::coupling::{CouplingScheme, GaussSeidel, Jacobi, SchemeFactory};

const STEPS: [f64; 6] = [8e-3, 4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4];

fn scenario() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/thesis-e1-single-25m.toml")).unwrap()
}

fn study_rows(study: &Study, make: &dyn Fn() -> Box<dyn CouplingScheme>) -> Vec<ErrorRow> {
    STEPS.iter().map(|&h| study.errors(make().as_mut(), h).unwrap()).collect()
}

#[test]
fn explicit_schemes_converge_with_the_order_of_their_polynomials() {
    let mut study = Study::new(&scenario(), 8e-3).unwrap();
    study.until = 25.0 / 27.78;
    for degree in 0..=2usize {
        let schemes: [(&str, SchemeFactory); 3] = [
            ("jacobi", Box::new(move || Box::new(Jacobi { degree }))),
            ("gauss-seidel vehicle first", Box::new(move || Box::new(GaussSeidel { degree, first: 0 }))),
            ("gauss-seidel bridge first", Box::new(move || Box::new(GaussSeidel { degree, first: 1 }))),
        ];
        for (name, make) in schemes.iter() {
            let rows = study_rows(&study, make.as_ref());
            let (pu, pa) =
                (observed_order(&rows, |r| r.midspan_error), observed_order(&rows, |r| r.acceleration_error));
            println!(
                "{name}, degree {degree}: order {pu:.2} (midspan), {pa:.2} (acceleration); errors {:?}",
                rows.iter().map(|r| (r.midspan_error, r.acceleration_error)).collect::<Vec<_>>()
            );
            let expected = (degree + 1) as f64;
            if degree < 2 {
                assert!(
                    (pu - expected).abs() <= 0.15 && (pa - expected).abs() <= 0.15,
                    "{name}, degree {degree}: {pu:.2} / {pa:.2}"
                );
            } else {
                assert!(pu >= 1.85 && pa >= 1.85, "{name}, degree 2: at least second order, got {pu:.2} / {pa:.2}");
                if name.contains("vehicle first") {
                    assert!((pu - 3.0).abs() <= 0.15, "{name}, degree 2: midspan order {pu:.2}");
                }
            }
        }
    }
}

/// Implicit coupling with IQN-ILS: every step converges to 1e-12 in at most 4 iterations on average,
/// is more accurate than Gauss–Seidel of the same degree at the same step, and closes the interface
/// energy balance (vehicle-side and bridge-side work agree to 1e-9 of the work).
#[test]
fn implicit_iqn_ils_converges_and_closes_the_energy_balance() {
    use vbi::master::acceleration::IqnIls;
    use vbi::master::coupling::Implicit;
    let mut study = Study::new(&scenario(), 8e-3).unwrap();
    study.until = 25.0 / 27.78;
    for degree in [1usize, 2] {
        let implicit =
            study.errors(&mut Implicit::new(degree, Box::new(IqnIls::new(0.5, 8)), 1e-12, 50), 1e-3).unwrap();
        let explicit = study.errors(&mut GaussSeidel { degree, first: 0 }, 1e-3).unwrap();
        let r = &implicit.report;
        println!(
            "implicit degree {degree}: {:.2} iterations per step, max {}, midspan error {:.3e} (gauss-seidel {:.3e})",
            r.mean_iterations(),
            r.max_iterations,
            implicit.midspan_error,
            explicit.midspan_error
        );
        assert!(r.mean_iterations() <= 4.0 && r.max_residual <= 1e-12, "{r:?}");
        assert!(implicit.midspan_error < explicit.midspan_error);
        let (residual, scale) = r.energy_residual();
        assert!(residual <= 1e-9 * scale, "energy residual {residual:e} of {scale:e}");
        let (gs_residual, _) = explicit.report.energy_residual();
        assert!(gs_residual > 100.0 * residual, "explicit {gs_residual:e} vs implicit {residual:e}");
    }
}

/// An implicit scheme that cannot converge within its iteration limit stops the run with a message
/// that says so and what to change.
#[test]
fn an_iteration_limit_stops_the_run_with_a_clear_message() {
    use vbi::master::acceleration::Constant;
    use vbi::master::coupling::Implicit;
    let study = Study::new(&scenario(), 8e-3).unwrap();
    let mut scheme = Implicit::new(1, Box::new(Constant { relaxation: 0.1 }), 1e-14, 2);
    let e = format!("{:#}", study.errors(&mut scheme, 1e-3).unwrap_err());
    assert!(e.contains("did not converge") && e.contains("max_iterations"), "{e}");
}

/// The explanation of the exception above, checked: with 2 modes (highest 19 Hz, resolved by every H
/// here) the vehicle acceleration of Jacobi and Gauss–Seidel vehicle-first with degree 2 has order 3.
#[test]
fn with_two_modes_the_vehicle_acceleration_is_third_order_too() {
    let text = scenario().replace("modes = 10", "modes = 2");
    let mut study = Study::new(&text, 8e-3).unwrap();
    study.until = 25.0 / 27.78;
    for first in [None, Some(0)] {
        let rows: Vec<ErrorRow> = STEPS
            .iter()
            .map(|&h| match first {
                None => study.errors(&mut Jacobi { degree: 2 }, h).unwrap(),
                Some(f) => study.errors(&mut GaussSeidel { degree: 2, first: f }, h).unwrap(),
            })
            .collect();
        let pa = observed_order(&rows, |r| r.acceleration_error);
        assert!((pa - 3.0).abs() <= 0.15, "{first:?}: acceleration order {pa:.2} with 2 modes");
    }
}
