//! The 25 m case (App. E.1.3, 10 modes) through the FMUs converges to the reference with the order of
//! its input polynomials: 1, 2, 3 for degree 0, 1, 2, for Jacobi and both Gauss–Seidel orders.
//! Errors are taken every 8 ms while the mass is on the span, at H = 8 … 0.25 ms; the order is the
//! least-squares slope of log error against log H.
//!
//! The vehicle acceleration is an output with direct feedthrough from the rail under the wheel; it is
//! third order with degree 2 only because the master makes the interface consistent at each
//! communication point (`System::make_consistent`). Read after a step on extrapolated rail inputs it
//! would carry their extrapolation error, in which mode 10 (478 Hz, ω₁₀ H = 0.75 … 24) is not yet
//! asymptotic: slope 2.48 (measured before that change).

use vbi::coupled::{ScenarioFmus, system_factory};
use vbi_cosim::acceleration::IqnIls;
use vbi_cosim::observer::Observer;
use vbi_cosim::scheme::{CouplingScheme, GaussSeidel, Implicit, Jacobi, SchemeFactory};
use vbi_cosim::{System, simulate};
use vbi_scenario::Scenario;
use vbi_verification::cosim_convergence::{ErrorRow, Study, observed_order};

const STEPS: [f64; 6] = [8e-3, 4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4];

fn scenario() -> Scenario {
    Scenario::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/thesis-e1-single-25m.toml")))
        .unwrap()
}

fn study() -> Study {
    let s = scenario();
    Study::new(&s, 8e-3, system_factory(&s).unwrap()).unwrap()
}

fn study_rows(study: &Study, make: &dyn Fn() -> Box<dyn CouplingScheme>) -> Vec<ErrorRow> {
    STEPS.iter().map(|&h| study.errors(make().as_mut(), h).unwrap()).collect()
}

#[test]
fn explicit_schemes_converge_with_the_order_of_their_polynomials() {
    let mut study = study();
    study.until = 25.0 / 27.78;
    for degree in 0..=2usize {
        let schemes: [(&str, SchemeFactory); 4] = [
            ("jacobi", Box::new(move || Box::new(Jacobi { degree }))),
            ("gauss-seidel vehicle first", Box::new(move || Box::new(GaussSeidel::two(degree, 0)))),
            ("gauss-seidel bridge first", Box::new(move || Box::new(GaussSeidel::two(degree, 1)))),
            (
                "implicit iqn-ils",
                Box::new(move || Box::new(Implicit::new(degree, Box::new(IqnIls::new(0.5, 8)), 1e-12, 50))),
            ),
        ];
        for (name, make) in schemes.iter() {
            let rows = study_rows(&study, make.as_ref());
            let (pu, pa) =
                (observed_order(&rows, |r| r.midspan_error), observed_order(&rows, |r| r.acceleration_error));
            println!(
                "{name}, degree {degree}: order {pu:.3} (midspan), {pa:.3} (acceleration); errors {:?}",
                rows.iter().map(|r| (r.midspan_error, r.acceleration_error)).collect::<Vec<_>>()
            );
            let expected = (degree + 1) as f64;
            assert!(
                (pu - expected).abs() <= 0.15 && (pa - expected).abs() <= 0.15,
                "{name}, degree {degree}: {pu:.2} / {pa:.2}"
            );
        }
    }
}

/// Implicit coupling with IQN-ILS: every step converges to 1e-12 in at most 4 iterations on average,
/// is more accurate than Gauss–Seidel of the same degree (either order) at the same step, and closes
/// the interface energy balance (vehicle-side and bridge-side work agree to 1e-9 of the work).
#[test]
fn implicit_iqn_ils_converges_and_closes_the_energy_balance() {
    let mut study = study();
    study.until = 25.0 / 27.78;
    for degree in [1usize, 2] {
        let implicit =
            study.errors(&mut Implicit::new(degree, Box::new(IqnIls::new(0.5, 8)), 1e-12, 50), 1e-3).unwrap();
        let explicit = study.errors(&mut GaussSeidel::two(degree, 0), 1e-3).unwrap();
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
        let other_order = study.errors(&mut GaussSeidel::two(degree, 1), 1e-3).unwrap();
        assert!(implicit.midspan_error < other_order.midspan_error, "bridge first {:e}", other_order.midspan_error);
        let (residual, scale) = (implicit.energy_residual, implicit.energy_scale);
        assert!(residual <= 1e-9 * scale, "energy residual {residual:e} of {scale:e}");
        let gs_residual = explicit.energy_residual;
        assert!(gs_residual > 100.0 * residual, "explicit {gs_residual:e} vs implicit {residual:e}");
    }
}

/// An implicit scheme that cannot converge within its iteration limit stops the run with a message
/// that says so and what to change.
#[test]
fn an_iteration_limit_stops_the_run_with_a_clear_message() {
    use vbi_cosim::acceleration::Constant;
    let study = study();
    let mut scheme = Implicit::new(1, Box::new(Constant { relaxation: 0.1 }), 1e-14, 2);
    let e = format!("{:#}", study.errors(&mut scheme, 1e-3).unwrap_err());
    assert!(e.contains("did not converge") && e.contains("max_iterations"), "{e}");
}

/// Records the largest |input − its source output| over all connections at every communication point,
/// relative to the output (0 where both are 0).
struct CouplingConditions {
    worst: f64,
}

impl Observer for CouplingConditions {
    fn observe(&mut self, step: usize, _t: f64, sim: &mut System) -> vbi_cosim::Result<()> {
        if step == 0 {
            return Ok(());
        }
        for c in 0..sim.connections().len() {
            let (from, to) = (sim.connections()[c].from.clone(), sim.connections()[c].to.clone());
            let (mut source, mut input) = ([0.0], [0.0]);
            sim.simulator_mut(from.instance).get_real(&[from.vr], &mut source)?;
            sim.simulator_mut(to.instance).get_real(&[to.vr], &mut input)?;
            let scale = source[0].abs().max(input[0].abs());
            if scale > 0.0 {
                self.worst = self.worst.max((source[0] - input[0]).abs() / scale);
            }
        }
        Ok(())
    }
}

/// At every communication point of the explicit schemes each input holds its source's output (the
/// coupling conditions) to rounding (8 ulp: the sweeps leave a change within 4 ulp unset, such as a
/// position the other FMU computes in its last bit differently from the bridge's own, and an output
/// re-evaluated there may differ by as much again), so that outputs with feedthrough are read
/// consistent.
#[test]
fn explicit_schemes_meet_the_coupling_conditions_at_communication_points() {
    let fmus = ScenarioFmus::new(&scenario()).unwrap();
    let schemes: [Box<dyn CouplingScheme>; 3] =
        [Box::new(Jacobi { degree: 2 }), Box::new(GaussSeidel::two(2, 0)), Box::new(GaussSeidel::two(1, 1))];
    for mut scheme in schemes {
        let mut sim = fmus.system(false).unwrap();
        let mut check = CouplingConditions { worst: 0.0 };
        simulate(&mut sim, scheme.as_mut(), 1e-3, 0.3, &mut [&mut check], |_, _| {}).unwrap();
        assert!(check.worst <= 8.0 * f64::EPSILON, "{}: {:e}", scheme.name(), check.worst);
    }
}

/// Making the interface consistent for observers does not change the trajectory: recording every
/// step or every 5th gives the same numbers, bit for bit, where both record.
#[test]
fn what_is_recorded_does_not_change_the_results() {
    use vbi_cosim::observer::Recorder;
    let fmus = ScenarioFmus::new(&scenario()).unwrap();
    for first in [None, Some(0)] {
        let rows = |every: usize| {
            let mut sim = fmus.system(false).unwrap();
            let columns = ScenarioFmus::columns(&sim, &fmus.default_column_names()).unwrap();
            let mut recorder = Recorder::in_memory(columns, every);
            let mut scheme: Box<dyn CouplingScheme> = match first {
                None => Box::new(Jacobi { degree: 2 }),
                Some(f) => Box::new(GaussSeidel::two(2, f)),
            };
            simulate(&mut sim, scheme.as_mut(), 1e-3, 0.5, &mut [&mut recorder], |_, _| {}).unwrap();
            recorder.rows().map(|r| r.to_vec()).collect::<Vec<_>>()
        };
        let (all, fifth) = (rows(1), rows(5));
        assert_eq!(fifth.len(), 101);
        for (k, row) in fifth.iter().enumerate() {
            assert_eq!(row, &all[5 * k], "{first:?}: row at t = {}", row[0]);
        }
    }
}
