//! Spectrum slicing (Grimes, Lewis & Simon, SIAM J. Matrix Anal. Appl. 15, 1994): the modes below a
//! cut-off, found window by window. The inertia of K − λM at the window boundaries says how many
//! modes each window holds; windows are halved until each holds at most [`SLICE_MODES`], and each is
//! solved by a short shift-and-invert Lanczos run with its shift in the middle, the windows in
//! parallel. A long single-shift run would need a Krylov space about three times the number of modes
//! and re-orthogonalisation quadratic in it.

use rayon::prelude::*;

use super::lanczos::{self, Csr};
use super::shifted::Pencil;

/// At most this many modes a window: the Lanczos vectors of a window (a few megabytes for the 3D
/// arch) then stay close to the cache, and the factorisations are cheap (the 3D arch's L has 47 475
/// entries).
pub const SLICE_MODES: usize = 30;

/// All `count` eigenpairs with floor < λ ≤ top (the inertia at `top` is `count`, at `floor` zero),
/// λ ascending, vectors M-normalised.
pub fn all_below(
    pencil: &Pencil,
    mass: &Csr,
    floor: f64,
    top: f64,
    count: usize,
) -> Result<(Vec<f64>, Vec<Vec<f64>>), String> {
    if count == 0 {
        return Ok((vec![], vec![]));
    }
    let windows = windows(pencil, (floor, 0), (top, count))?;
    let solved: Vec<Result<lanczos::Found, String>> = windows
        .par_iter()
        .map(|&((lo, below_lo), (hi, below_hi))| {
            let shifted = shift_near(pencil, 0.5 * (lo + hi), hi - lo)?;
            lanczos::window(mass, &shifted, lo, hi, below_hi - below_lo)
        })
        .collect();
    let (mut values, mut vectors) = (Vec::with_capacity(count), Vec::with_capacity(count));
    for found in solved {
        let found = found?;
        values.extend(found.values);
        vectors.extend(found.vectors);
    }
    if values.len() != count {
        return Err(format!("the inertia counts {count} modes, the windows hold {}", values.len()));
    }
    Ok((values, vectors))
}

/// A window's ends: (λ, the number of modes below λ).
type Window = ((f64, usize), (f64, usize));

/// The windows between `lo` and `hi`, each holding at most [`SLICE_MODES`] modes (or too narrow to
/// halve), ascending; an inertia that does not grow with σ is an error.
fn windows(pencil: &Pencil, lo: (f64, usize), hi: (f64, usize)) -> Result<Vec<Window>, String> {
    let mut done = Vec::new();
    let mut pending = vec![(lo, hi)];
    while let Some((lo, hi)) = pending.pop() {
        let narrow = hi.0 - lo.0 <= 1e-9 * hi.0.abs().max(1.0);
        let inside = hi.1.checked_sub(lo.1).ok_or_else(|| {
            format!("the inertia falls from {} to {} modes between λ = {:e} and {:e}", lo.1, hi.1, lo.0, hi.0)
        })?;
        if inside <= SLICE_MODES || narrow {
            if hi.1 > lo.1 {
                done.push((lo, hi));
            }
            continue;
        }
        // Halve in frequency, where the modes of a frame spread more evenly than in λ.
        let f = |l: f64| l.max(0.0).sqrt();
        let mid_lambda = (0.5 * (f(lo.0) + f(hi.0))).powi(2);
        let shifted = shift_near(pencil, mid_lambda, hi.0 - lo.0)?;
        let mid = (shifted.sigma, shifted.below);
        pending.push((mid, hi));
        pending.push((lo, mid));
    }
    done.sort_by(|a, b| a.0.0.total_cmp(&b.0.0));
    // Halving leaves uneven neighbours: join them while the pair holds at most the limit.
    let mut joined: Vec<Window> = Vec::with_capacity(done.len());
    for w in done {
        match joined.last_mut() {
            Some(last) if last.1.0 == w.0.0 && w.1.1 <= last.0.1 + SLICE_MODES => last.1 = w.1,
            _ => joined.push(w),
        }
    }
    Ok(joined)
}

/// K − σM factorised for σ at `lambda`, or nudged by a small fraction of `width` if that is an
/// eigenvalue to round-off.
pub fn shift_near(pencil: &Pencil, lambda: f64, width: f64) -> Result<super::shifted::Shifted<'_>, String> {
    let mut last = String::new();
    for nudge in [0.0, 1e-7, -2e-7, 3e-6] {
        match pencil.shifted(lambda + nudge * width) {
            Ok(shifted) => return Ok(shifted),
            Err(e) => last = e,
        }
    }
    Err(last)
}

/// ‖Kφ − λMφ‖ / (‖Kφ‖ + |λ| ‖Mφ‖).
pub fn relative_residual(stiffness: &Csr, mass: &Csr, lambda: f64, phi: &[f64]) -> f64 {
    let (mut k, mut m) = (vec![0.0; phi.len()], vec![0.0; phi.len()]);
    stiffness.apply(phi, &mut k);
    mass.apply(phi, &mut m);
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let r: Vec<f64> = k.iter().zip(&m).map(|(k, m)| k - lambda * m).collect();
    norm(&r) / (norm(&k) + lambda.abs() * norm(&m)).max(f64::MIN_POSITIVE)
}
