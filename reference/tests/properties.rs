//! Property-based invariants of the reference over random parameters.

mod common;

use common::relative_difference;
use proptest::prelude::*;
use vbi_reference::{Beam, Crossing, MovingForce, Solution, SolveOptions, SprungMass, Tolerances, solve};

fn beam() -> impl Strategy<Value = Beam> {
    (10.0..60.0f64, 1e9..5e10f64, 1000.0..10000.0f64, 0.0..0.05f64, 1..5usize).prop_map(
        |(length, ei, m, zeta, modes)| Beam {
            table: None,
            length,
            bending_stiffness: ei,
            mass_per_length: m,
            damping_ratio: zeta,
            modes,
        },
    )
}

fn masses() -> impl Strategy<Value = Vec<SprungMass>> {
    prop::collection::vec(
        (0.0..30.0f64, 1000.0..40000.0f64, 2e5..5e6f64, 0.0..5e4f64)
            .prop_map(|(offset, mass, stiffness, damping)| SprungMass::new(offset, mass, stiffness, damping)),
        1..4,
    )
}

fn forces() -> impl Strategy<Value = Vec<MovingForce>> {
    prop::collection::vec((0.0..30.0f64, -2e5..2e5f64).prop_map(|(offset, force)| MovingForce { offset, force }), 1..4)
}

/// Solves to the clearing time (at most 4 s) with a negligible atol.
fn run(crossing: &Crossing, rtol: f64) -> Solution {
    let end = crossing.clearing_time().min(4.0);
    solve(crossing, &SolveOptions { step: end / 400.0, end, tolerances: Tolerances { rtol, atol: 1e-20 } }).unwrap()
}

/// What a tolerance allows between two runs: the local error per step is at most rtol (in the norm of
/// the integrator), so each run's global error is at most about (accepted steps) × rtol; a factor 10
/// covers the RMS-to-max conversion over the components, and a factor 2 that the two runs compared
/// take different steps, so both errors count (a case at 1.03× the single-run bound was found). The beam's acceleration is ω_n² q_n, and the energy-norm
/// error test lets mode n's acceleration err by (ω_n/ω_1)² more than the deflection.
fn allowed(s: &Solution, beam: &Beam, rtol: f64) -> (f64, f64) {
    let displacement = 2.0 * 10.0 * s.statistics.accepted as f64 * rtol;
    let modes = (beam.modes * beam.modes) as f64;
    (displacement, displacement * modes * modes)
}

/// The seed of the random cases: `PROPTEST_RNG_SEED` if set, else a fixed one.
fn seed() -> proptest::test_runner::RngSeed {
    std::env::var("PROPTEST_RNG_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .map_or(proptest::test_runner::RngSeed::Fixed(20161216), proptest::test_runner::RngSeed::Fixed)
}

/// The sampled response series of a solution.
fn responses(s: &Solution) -> Vec<&[f64]> {
    let mut all: Vec<&[f64]> = vec![&s.midspan_u, &s.quarter_u, &s.midspan_a];
    for b in &s.bodies {
        all.push(&b.u);
        all.push(&b.a);
    }
    all
}

fn scaled(v: &[f64], factor: f64) -> Vec<f64> {
    v.iter().map(|x| x * factor).collect()
}

proptest! {
    // A fixed seed: the same cases on every run, so that a result is reproducible (set
    // PROPTEST_RNG_SEED to draw others).
    #![proptest_config(ProptestConfig { rng_seed: seed(), ..ProptestConfig::with_cases(24) })]

    /// From rest, every response is caused by gravity: it is linear in g, to the tolerance.
    #[test]
    fn sprung_mass_response_is_linear_in_gravity(beam in beam(), masses in masses(), speed in 10.0..80.0f64, factor in 0.2..3.0f64) {
        let base = Crossing::of_masses(beam.clone(), speed, 9.81, masses, vec![]);
        let heavier = Crossing { gravity: 9.81 * factor, ..base.clone() };
        let (a, b) = (run(&base, 1e-11), run(&heavier, 1e-11));
        let (displacement, acceleration) = allowed(&a, &beam, 1e-11);
        let scaled_a = |v: &[f64]| scaled(v, factor);
        prop_assert!(relative_difference(&scaled_a(&a.midspan_u), &b.midspan_u) < displacement);
        prop_assert!(relative_difference(&scaled_a(&a.quarter_u), &b.quarter_u) < displacement);
        let da = relative_difference(&scaled_a(&a.midspan_a), &b.midspan_a);
        prop_assert!(da < acceleration, "midspan acceleration differs by {da:e}, allowed {acceleration:e} ({} steps)", a.statistics.accepted);
        for (ba, bb) in a.bodies.iter().zip(&b.bodies) {
            prop_assert!(relative_difference(&scaled_a(&ba.u), &bb.u) < displacement);
            prop_assert!(relative_difference(&scaled_a(&ba.a), &bb.a) < displacement);
        }
    }

    /// Without gravity nothing moves, exactly.
    #[test]
    fn no_response_without_gravity(beam in beam(), masses in masses(), speed in 10.0..80.0f64) {
        let s = solve(&Crossing::of_masses(beam, speed, 0.0, masses, vec![]), &SolveOptions::new(0.01, 1.0)).unwrap();
        prop_assert!(responses(&s).iter().all(|series| series.iter().all(|v| *v == 0.0)));
    }

    /// Moving forces: the deflection is linear in the force, and two trains of forces superpose, to the
    /// tolerance.
    #[test]
    fn moving_forces_are_linear_and_superpose(beam in beam(), first in forces(), second in forces(), speed in 10.0..80.0f64, factor in -3.0..3.0f64) {
        let crossing = |forces: Vec<MovingForce>| Crossing::of_masses(beam.clone(), speed, 9.81, vec![], forces);
        let end = crossing([first.clone(), second.clone()].concat()).clearing_time().min(4.0);
        let solve_with = |forces: Vec<MovingForce>| {
            solve(&crossing(forces), &SolveOptions { step: end / 400.0, end, tolerances: Tolerances { rtol: 1e-12, atol: 1e-20 } }).unwrap()
        };
        let a = solve_with(first.clone());
        let b = solve_with(second.clone());
        let both = solve_with([first.clone(), second].concat());
        let sum: Vec<f64> = a.midspan_u.iter().zip(&b.midspan_u).map(|(x, y)| x + y).collect();
        let tolerance = allowed(&both, &beam, 1e-12).0;
        prop_assert!(relative_difference(&both.midspan_u, &sum) < tolerance);
        let stronger: Vec<MovingForce> = first.iter().map(|f| MovingForce { force: f.force * factor, ..f.clone() }).collect();
        let c = solve_with(stronger);
        if factor.abs() > 1e-3 {
            prop_assert!(relative_difference(&c.midspan_u, &scaled(&a.midspan_u, factor)) < allowed(&a, &beam, 1e-12).0);
        }
    }

    /// Tightening the tolerance from 1e-8 to 1e-12 moves the displacements by less than what the
    /// coarse tolerance allows over the run (see `allowed`).
    #[test]
    fn refining_the_tolerance_changes_little(beam in beam(), masses in masses(), speed in 10.0..80.0f64) {
        let c = Crossing::of_masses(beam.clone(), speed, 9.81, masses, vec![]);
        let (coarse, fine) = (run(&c, 1e-8), run(&c, 1e-12));
        let (allowed, _) = allowed(&coarse, &beam, 1e-8);
        let mut d = relative_difference(&coarse.midspan_u, &fine.midspan_u);
        for (bc, bf) in coarse.bodies.iter().zip(&fine.bodies) {
            d = d.max(relative_difference(&bc.u, &bf.u));
        }
        prop_assert!(d < allowed, "{} vs {}", d, allowed);
    }

    /// The same input gives the same numbers, bit for bit.
    #[test]
    fn reproducible_bit_for_bit(beam in beam(), masses in masses(), speed in 10.0..80.0f64) {
        let c = Crossing::of_masses(beam, speed, 9.81, masses, vec![]);
        prop_assert_eq!(run(&c, 1e-9), run(&c, 1e-9));
    }

    /// A mass that has not reached the span leaves the beam at rest, and rests itself.
    #[test]
    fn nothing_happens_before_arrival(beam in beam(), speed in 10.0..80.0f64) {
        let offset = 2.0 * beam.length;
        let c = Crossing::of_masses(beam, speed, 9.81, vec![SprungMass::new(offset, 5000.0, 1e6, 1e3)], vec![]);
        let end = 0.99 * offset / speed;
        let s = solve(&c, &SolveOptions { step: end / 50.0, end, tolerances: Tolerances::default() }).unwrap();
        prop_assert!(responses(&s).iter().all(|series| series.iter().all(|v| *v == 0.0)));
    }
}
