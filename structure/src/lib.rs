//! The structural models, plain Rust with no FMI and no scenario: a simply supported
//! Euler–Bernoulli beam by modal superposition under moving contacts ([`beam`]), each mode advanced
//! exactly over a step ([`modal_step`]), with the wheelsets' inertia when they ride on the bridge
//! ([`wheelsets`]) and the rail outputs as a free part plus a gain in the loads ([`rails`]); plane
//! ([`frame`]) and space frames ([`space`]) with their sections and eigen solvers (Sturm counts,
//! spectrum slicing), whose modes along the track ([`track`], [`modes`]) the same modal
//! superposition steps; the two finite-element models of the Kuilenburgse spoorbrug ([`arch`]); and
//! HHT-α on a frame's full system ([`hht`]), stepped one communication step at a time with its end
//! loads still open ([`direct`]).

pub mod arch;
pub mod beam;
pub mod direct;
pub mod fe;
pub mod frame;
pub mod frame_file;
pub mod hht;
pub mod imported;
pub mod modal_step;
pub mod modes;
pub mod rails;
pub mod space;
pub mod track;
pub mod wheelset_scratch;
pub mod wheelsets;

/// A number as a message shows it: positional where that is short, else with an exponent (1e-300,
/// not three hundred zeros).
pub fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e7).contains(&v.abs()) { format!("{v}") } else { format!("{v:e}") }
}

/// The threads a pool of this crate takes: `RAYON_NUM_THREADS` when it is a whole number ≥ 1 (as
/// rayon's own global pool reads it), else the machine's available parallelism.
pub fn threads() -> usize {
    std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
        .filter(|&n| n >= 1)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}
