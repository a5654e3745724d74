//! Solves the thesis's 25 m single-mass case (App. E.1.3) with 10 modes and prints its peaks.
//!
//! Run: `cargo run --release -p vbi-reference --example thesis_case`.

use vbi_reference::{Beam, Crossing, GRAVITY, SolveOptions, SprungMass, peak, solve};

fn main() {
    let crossing = Crossing::of_masses(
        Beam {
            table: None,
            length: 25.0,
            bending_stiffness: 2.87e9 * 2.90,
            mass_per_length: 2303.0,
            damping_ratio: 0.0,
            modes: 10,
        },
        27.78,
        GRAVITY,
        vec![SprungMass::new(0.0, 5750.0, 1.595e6, 0.0)],
        vec![],
    );
    let solution = solve(&crossing, &SolveOptions::new(1e-3, 1.8)).expect("the thesis case solves");
    println!("peak midspan deflection {:.6e} m", peak(&solution.midspan_u));
    println!("peak vehicle acceleration {:.6e} m/s²", peak(&solution.bodies[0].a));
    println!("{:?}", solution.statistics);
}
