//! Benchmark: the thesis's 25 m single-mass case (App. E.1.3) with 10 modes at rtol 1e-10, sampled
//! every millisecond. Prints the median wall time of repeated solves (target: under 10 ms), and the
//! same problem solved by SciPy's DOP853 (`scipy_peer.py`) in the same run, as a ratio, where a Python
//! with SciPy is found (`$VBI_PYTHON`, else `.venv/bin/python` in the workspace, else `python3`).
//!
//! Run: `cargo bench -p vbi-reference --bench crossing`.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use vbi_reference::{Beam, Crossing, GRAVITY, SolveOptions, SprungMass, Tolerances, solve};

fn case(modes: usize) -> Crossing {
    Crossing::of_masses(
        Beam {
            table: None,
            length: 25.0,
            bending_stiffness: 2.87e9 * 2.90,
            mass_per_length: 2303.0,
            damping_ratio: 0.0,
            modes,
        },
        27.78,
        GRAVITY,
        vec![SprungMass::new(0.0, 5750.0, 1.595e6, 0.0)],
        vec![],
    )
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

/// The peer's median time in ms and peak midspan deflection, if SciPy can be run.
fn scipy_peer(modes: usize, rtol: f64, atol: f64) -> Option<(f64, f64)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let python = std::env::var("VBI_PYTHON").ok().unwrap_or_else(|| {
        let venv = root.join(".venv/bin/python");
        if venv.exists() { venv.display().to_string() } else { "python3".into() }
    });
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/scipy_peer.py");
    let out = Command::new(&python)
        .arg(script)
        .args([modes.to_string(), rtol.to_string(), atol.to_string(), "3".into()])
        .output()
        .ok()?;
    if !out.status.success() {
        eprintln!(
            "SciPy peer not run ({python}): {}",
            String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or("")
        );
        return None;
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let mut it = text.split_whitespace().map(|v| v.parse::<f64>().ok());
    Some((it.next()??, it.next()??))
}

fn main() {
    println!("reference solve, 25 m beam, one sprung mass, 1.8 s sampled every 1 ms");
    println!("{:>6} {:>8} {:>8} {:>10} {:>8}", "modes", "rtol", "atol", "median ms", "steps");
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
        let options = SolveOptions { step: 1e-3, end: 1.8, tolerances: Tolerances { rtol, atol } };
        let (ms, steps) = median_ms(&case(modes), &options, if modes > 10 { 5 } else { 31 });
        println!("{modes:>6} {rtol:>8.0e} {atol:>8.0e} {ms:>10.3} {steps:>8}");
    }
    let options = SolveOptions { step: 1e-3, end: 1.8, tolerances: Tolerances { rtol: 1e-10, atol: 1e-14 } };
    let (ours, _) = median_ms(&case(10), &options, 31);
    let peak = vbi_reference::peak(&solve(&case(10), &options).expect("solves").midspan_u);
    match scipy_peer(10, 1e-10, 1e-14) {
        Some((theirs, their_peak)) => println!(
            "SciPy DOP853, same equations and tolerances (10 modes): {theirs:.1} ms, {:.0}x slower; \
             peak midspan deflection {their_peak:.9e} vs ours {peak:.9e}",
            theirs / ours
        ),
        None => println!("SciPy peer not available: `python3 -m venv .venv && .venv/bin/pip install scipy` to compare"),
    }
}
