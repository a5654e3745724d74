//! The moving-force ODE path (DOP853 over the modal equations) against Frýba's closed-form series.

mod common;

use common::{beam_25m, relative_difference, with_forces};
use vbi_reference::fryba::{deflection, speed_for_parameter};
use vbi_reference::{MovingForce, SolveOptions, Tolerances, solve};

fn compare(alpha: f64, damping_ratio: f64, forces: Vec<MovingForce>) -> f64 {
    let beam = beam_25m(5, damping_ratio);
    let speed = speed_for_parameter(&beam, alpha);
    let crossing = with_forces(beam.clone(), speed, forces.clone());
    let end = crossing.clearing_time() + 1.0;
    let options = SolveOptions { step: end / 2000.0, end, tolerances: Tolerances { rtol: 1e-13, atol: 1e-18 } };
    let s = solve(&crossing, &options).unwrap();
    let series: Vec<f64> = s.time.iter().map(|&t| deflection(&beam, speed, &forces, 0.5 * beam.length, t)).collect();
    let quarter: Vec<f64> = s.time.iter().map(|&t| deflection(&beam, speed, &forces, 0.25 * beam.length, t)).collect();
    relative_difference(&s.midspan_u, &series).max(relative_difference(&s.quarter_u, &quarter))
}

#[test]
fn one_force_at_several_speeds_undamped_and_damped() {
    for alpha in [0.05, 0.2, 0.5, 1.0, 1.3] {
        for zeta in [0.0, 0.02] {
            let d = compare(alpha, zeta, vec![MovingForce { offset: 0.0, force: 1.0e5 }]);
            assert!(d < 1e-8, "alpha {alpha}, zeta {zeta}: relative difference {d:e}");
        }
    }
}

#[test]
fn a_train_of_forces() {
    let forces = vec![
        MovingForce { offset: 0.0, force: 1.0e5 },
        MovingForce { offset: 2.5, force: 1.0e5 },
        MovingForce { offset: 17.0, force: -3.0e4 },
    ];
    let d = compare(0.35, 0.01, forces);
    assert!(d < 1e-8, "relative difference {d:e}");
}
