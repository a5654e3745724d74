//! Benchmark: the thesis's 25 m single-mass case (App. E.1.3) with 10 modes at rtol 1e-10, sampled
//! every millisecond. Prints the median wall time of repeated solves. Target: under 10 ms.
//!
//! Run: `cargo bench -p vbi-reference --bench crossing`.

use std::time::Instant;

use vbi_reference::{Beam, Crossing, GRAVITY, SolveOptions, SprungMass, Tolerances, solve};

fn case(modes: usize) -> Crossing {
    Crossing {
        beam: Beam {
            length: 25.0,
            bending_stiffness: 2.87e9 * 2.90,
            mass_per_length: 2303.0,
            damping_ratio: 0.0,
            modes,
        },
        speed: 27.78,
        gravity: GRAVITY,
        masses: vec![SprungMass {
            offset: 0.0,
            mass: 5750.0,
            stiffness: 1.595e6,
            damping: 0.0,
        }],
        forces: vec![],
    }
}

fn median_ms(crossing: &Crossing, options: &SolveOptions, repeats: usize) -> (f64, usize) {
    let mut times = Vec::with_capacity(repeats);
    let mut steps = 0;
    for _ in 0..repeats {
        let start = Instant::now();
        let s = solve(crossing, options).expect("solves");
        times.push(start.elapsed().as_secs_f64() * 1e3);
        steps = s.statistics.accepted;
        std::hint::black_box(s);
    }
    times.sort_by(f64::total_cmp);
    (times[repeats / 2], steps)
}

fn main() {
    println!("reference solve, 25 m beam, one sprung mass, 1.8 s sampled every 1 ms");
    println!(
        "{:>6} {:>8} {:>8} {:>10} {:>8}",
        "modes", "rtol", "atol", "median ms", "steps"
    );
    for (modes, rtol, atol) in [
        (10, 1e-6, 1e-12),
        (10, 1e-4, 1e-12),
        (20, 1e-10, 1e-14),
        (10, 1e-10, 1e-14),
        (10, 1e-10, 1e-12),
        (10, 1e-8, 1e-12),
        (1, 1e-10, 1e-14),
        (50, 1e-10, 1e-14),
    ] {
        let options = SolveOptions {
            step: 1e-3,
            end: 1.8,
            tolerances: Tolerances { rtol, atol },
        };
        let (ms, steps) = median_ms(&case(modes), &options, if modes > 10 { 5 } else { 31 });
        println!("{modes:>6} {rtol:>8.0e} {atol:>8.0e} {ms:>10.3} {steps:>8}");
    }
}
