//! The energy balance: stored energy (beam, springs, masses, gravity potential of the loads) changes by
//! the work of the prescribed horizontal motion, F v ∂w/∂x, less what the dampers dissipate.

mod common;

use common::{beam_25m, bogie};
use vbi_reference::{Crossing, GRAVITY, MovingForce, SolveOptions, Tolerances, solve};

fn worst_residual(crossing: &Crossing, rtol: f64) -> (f64, f64) {
    let options =
        SolveOptions { step: 1e-3, end: crossing.clearing_time() + 0.3, tolerances: Tolerances { rtol, atol: 1e-16 } };
    let s = solve(crossing, &options).unwrap();
    let e = &s.energy;
    let n = s.time.len();
    let scale = (0..n).map(|k| e.stored(k).abs().max(e.drive_work[k].abs())).fold(0.0, f64::max);
    let worst = (0..n).map(|k| e.residual(k).abs()).fold(0.0, f64::max);
    let work = e.drive_work.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    (worst / scale, work / scale)
}

fn train(damping_ratio: f64, damper: f64) -> Crossing {
    Crossing::of_masses(
        beam_25m(10, damping_ratio),
        33.0,
        GRAVITY,
        vec![bogie(0.0, damper), bogie(8.0, damper), bogie(19.5, damper)],
        vec![MovingForce { offset: 4.0, force: 8.0e4 }],
    )
}

/// Undamped: the balance closes to the integrator's tolerance, and the horizontal-motion work is not
/// negligible (the balance would not close without it).
#[test]
fn undamped_energy_balance_closes() {
    for rtol in [1e-8, 1e-11] {
        let (residual, work) = worst_residual(&train(0.0, 0.0), rtol);
        assert!(residual < 100.0 * rtol, "rtol {rtol}: residual {residual:e}");
        assert!(work > 1e-3, "drive work only {work:e} of the stored energy");
    }
}

/// Damped beam and dampers: the dissipated energy closes the balance as well.
#[test]
fn damped_energy_balance_closes() {
    let (residual, _) = worst_residual(&train(0.02, 3.0e4), 1e-11);
    assert!(residual < 1e-9, "residual {residual:e}");
}
