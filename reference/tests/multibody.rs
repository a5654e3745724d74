//! The multi-body vehicles (2-DOF bogies, full coaches, unsprung masses) checked along paths that do
//! not share their equations: the energy balance, a coach that splits exactly into two bogies, and a
//! stiff spring that makes a sprung mass follow the rail like an unsprung one.

mod common;

use common::{beam_25m, relative_difference};
use vbi_reference::{
    CoachBogie, Crossing, FullCoach, GRAVITY, MovingForce, SolveOptions, SprungMass, Suspension, Tolerances,
    TwoDofBogie, solve,
};

/// The VIRM motor bogie of Table C.3 with a dampers' scale (0 removes them).
fn motor_bogie(damping: f64) -> CoachBogie {
    CoachBogie {
        frame_mass: 8620.0,
        wheelset_mass: 2400.0,
        primary: Suspension { stiffness: 5.0e6, damping: 103_804.0 * damping },
        secondary: Suspension { stiffness: 920_000.0, damping: 81_670.0 * damping },
    }
}

fn two_dof(offset: f64, body_mass: f64, b: &CoachBogie) -> TwoDofBogie {
    TwoDofBogie {
        offset,
        body_mass,
        frame_mass: b.frame_mass,
        wheelset_mass: b.wheelset_mass,
        primary: b.primary,
        secondary: b.secondary,
    }
}

fn coach(offset: f64, pitch_inertia: f64, damping: f64) -> FullCoach {
    FullCoach {
        offset,
        body_mass: 51_500.0,
        pitch_inertia,
        half_bogie_distance: 10.0,
        bogies: [motor_bogie(damping), motor_bogie(damping)],
    }
}

fn crossing(damping_ratio: f64, damping: f64) -> Crossing {
    let b = motor_bogie(damping);
    Crossing {
        beam: beam_25m(10, damping_ratio),
        speed: 125.0 / 3.6,
        gravity: GRAVITY,
        masses: vec![SprungMass {
            unsprung_mass: 11_020.0,
            ..SprungMass::new(3.0, 25_750.0, 920_000.0, 81_670.0 * damping)
        }],
        bogies: vec![two_dof(9.0, 25_750.0, &b)],
        coaches: vec![coach(14.0, 3_091_341.0, damping)],
        forces: vec![MovingForce { offset: 6.0, force: 8.0e4 }],
        points: vec![],
    }
}

fn options(c: &Crossing, rtol: f64) -> SolveOptions {
    SolveOptions { step: 1e-3, end: c.clearing_time() + 0.3, tolerances: Tolerances { rtol, atol: 1e-16 } }
}

/// (residual accumulated between events, largest drive work), both relative to the largest stored
/// energy or work. A wheelset entering or leaving the span changes its velocity at once by v ∂w/∂x at
/// the support (the rail has a kink there); the impulse that would cause the jump of ½ m_w ẇ² is not
/// modelled (as in D.48), so the balance is summed over the sample intervals without an event.
fn energy_residual(c: &Crossing, rtol: f64) -> (f64, f64) {
    let o = options(c, rtol);
    let s = solve(c, &o).unwrap();
    let e = &s.energy;
    let n = s.time.len();
    let events = c.event_times(o.end);
    let scale = (0..n).map(|k| e.stored(k).abs().max(e.drive_work[k].abs())).fold(0.0, f64::max);
    let mut drift = 0.0f64;
    let mut worst = 0.0f64;
    for k in 1..n {
        if !events.iter().any(|&t| t > s.time[k - 1] && t <= s.time[k]) {
            drift += e.residual(k) - e.residual(k - 1);
            worst = worst.max(drift.abs());
        }
    }
    let drift = worst;
    let work = e.drive_work.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    (drift / scale, work / scale)
}

/// Undamped, every model with unsprung masses on the span together: the energy, written from the
/// kinetic and strain energies (with ½ m_w ẇ² of each wheelset), changes only by the work of the
/// horizontal motion. A partial instead of a total rail acceleration under the wheelsets, or a
/// missing mass-matrix term, leaves a residual of the order of the drive work.
#[test]
fn undamped_multibody_energy_balance_closes() {
    for rtol in [1e-8, 1e-11] {
        let (residual, work) = energy_residual(&crossing(0.0, 0.0), rtol);
        assert!(residual < 100.0 * rtol, "rtol {rtol}: residual {residual:e}");
        assert!(work > 1e-3, "drive work only {work:e} of the stored energy");
    }
}

/// With the beam's modal damping and the VIRM's dampers, the dissipated energy closes it too.
#[test]
fn damped_multibody_energy_balance_closes() {
    let (residual, _) = energy_residual(&crossing(0.02, 1.0), 1e-11);
    assert!(residual < 1e-9, "residual {residual:e}");
}

/// A coach with I_v = m_v l_h² moves its two body points independently: ü_v ± l_h φ̈_v = −2 S_i / m_v
/// (D.50–D.51), so it is exactly two 2-DOF bogies with m_v / 2 each, 2 l_h apart (D.46–D.47).
#[test]
fn coach_with_point_inertia_is_two_bogies() {
    let lh = 10.0;
    let c = coach(0.0, 51_500.0 * lh * lh, 1.0);
    let beam = beam_25m(10, 0.0);
    let speed = 125.0 / 3.6;
    let as_coach = Crossing::of_masses(beam.clone(), speed, GRAVITY, vec![], vec![]);
    let as_coach = Crossing { coaches: vec![c.clone()], ..as_coach };
    let bogies = c.bogies.iter().enumerate().map(|(j, b)| two_dof(2.0 * lh * j as f64, 25_750.0, b)).collect();
    let as_bogies = Crossing { bogies, ..Crossing::of_masses(beam, speed, GRAVITY, vec![], vec![]) };
    let o = options(&as_coach, 1e-12);
    let (a, b) = (solve(&as_coach, &o).unwrap(), solve(&as_bogies, &o).unwrap());
    assert!(relative_difference(&a.midspan_u, &b.midspan_u) < 1e-8);
    for j in 0..2 {
        for (x, y) in [(&a.bodies[j].a, &b.bodies[j].a), (&a.bodies[j].contact_force, &b.bodies[j].contact_force)] {
            assert!(relative_difference(x, y) < 1e-8, "contact {}: {:e}", j + 1, relative_difference(x, y));
        }
    }
}

/// A light mass on a very stiff, well damped spring follows the rail, so it loads the beam as an
/// unsprung mass of the same size does (through the modal mass matrix and the convective rail
/// acceleration). The spring's 12 kHz against the beam's 3 modes (≤ 43 Hz) leaves a difference of
/// order (f_beam / f_spring)² ≈ 1e-5 at most; measured: 4e-8 of the midspan peak and 4e-7 of the body
/// acceleration's. Without the wheelset's inertia the midspan differs by 12 %.
#[test]
fn stiff_spring_approaches_the_unsprung_mass() {
    let (mass, omega) = (8000.0f64, 2.0 * std::f64::consts::PI * 12_000.0);
    let (k, c) = (mass * omega * omega, 2.0 * 0.7 * mass * omega);
    let beam = beam_25m(3, 0.0);
    let speed = 125.0 / 3.6;
    let carried = 20_000.0;
    // Both carry the same weight: a light body over the mass in question.
    let unsprung = SprungMass { unsprung_mass: mass, ..SprungMass::new(0.0, carried - mass, 1.0e6, 5.0e4) };
    let stiff = SprungMass::new(0.0, mass, k, c);
    let body = SprungMass::new(0.0, carried - mass, 1.0e6, 5.0e4);
    let a = Crossing::of_masses(beam.clone(), speed, GRAVITY, vec![unsprung], vec![]);
    // The light body rides on the stiff mass: a 2-DOF bogie with the stiff spring as primary.
    let b = Crossing {
        bogies: vec![TwoDofBogie {
            offset: 0.0,
            body_mass: body.mass,
            frame_mass: stiff.mass,
            wheelset_mass: 0.0,
            primary: Suspension { stiffness: k, damping: c },
            secondary: Suspension { stiffness: body.stiffness, damping: body.damping },
        }],
        ..Crossing::of_masses(beam, speed, GRAVITY, vec![], vec![])
    };
    let o = SolveOptions { step: 1e-3, end: a.clearing_time(), tolerances: Tolerances { rtol: 1e-10, atol: 1e-14 } };
    let (sa, sb) = (solve(&a, &o).unwrap(), solve(&b, &o).unwrap());
    let deflection = relative_difference(&sa.midspan_u, &sb.midspan_u);
    let body_a = relative_difference(&sa.bodies[0].a, &sb.bodies[0].a);
    assert!(deflection < 1e-6 && body_a < 1e-5, "midspan {deflection:e}, body acceleration {body_a:e}");
    // Leaving out the wheelset's inertia (its weight still carried) is visible at this tolerance.
    let weightless = SprungMass::new(0.0, carried, 1.0e6, 5.0e4);
    let sc = solve(&Crossing::of_masses(beam_25m(3, 0.0), speed, GRAVITY, vec![weightless], vec![]), &o).unwrap();
    let without = relative_difference(&sc.midspan_u, &sb.midspan_u);
    assert!(without > 1e-2, "without inertia {without:e}, with {deflection:e}");
}
