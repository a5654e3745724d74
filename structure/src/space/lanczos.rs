//! Modes of K φ = λ M φ (sparse, symmetric, M positive semi-definite) by the shift-and-invert
//! Lanczos method in the M inner product (Ericsson & Ruhe, Math. Comp. 35, 1980; Bathe §11.5): K − σM
//! is factorised once ([`super::shifted`]), and the Lanczos vectors of (K − σM)⁻¹M, fully
//! re-orthogonalised, give the eigenvalues closest to σ first, as λ = σ + 1/θ. Two uses: the lowest
//! modes (σ below them all), and all modes in a window (lo, hi] with σ inside it, whose number the
//! inertia at lo and hi gives (spectrum slicing; Grimes, Lewis & Simon, SIAM J. Matrix Anal. Appl. 15,
//! 1994).

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par, Side};

use super::shifted::Shifted;

/// A sparse symmetric matrix in compressed rows, duplicates summed.
#[derive(Clone, Debug)]
pub struct Csr {
    n: usize,
    start: Vec<usize>,
    columns: Vec<usize>,
    values: Vec<f64>,
}

impl Csr {
    /// From (row, column, value) entries of an n × n matrix (duplicates summed; every index below n).
    pub fn new(n: usize, entries: &[(usize, usize, f64)]) -> Self {
        let mut sorted = entries.to_vec();
        sorted.sort_by_key(|e| (e.0, e.1));
        let (mut start, mut columns, mut values) = (vec![0; n + 1], Vec::new(), Vec::<f64>::new());
        let mut last = None;
        for (r, c, v) in sorted {
            if last == Some((r, c)) {
                if let Some(last) = values.last_mut() {
                    *last += v;
                }
            } else {
                columns.push(c);
                values.push(v);
                start[r + 1] = columns.len();
                last = Some((r, c));
            }
        }
        for r in 0..n {
            start[r + 1] = start[r + 1].max(start[r]);
        }
        Csr { n, start, columns, values }
    }

    /// y = A x.
    pub fn apply(&self, x: &[f64], y: &mut [f64]) {
        for (r, yr) in y.iter_mut().enumerate().take(self.n) {
            *yr = (self.start[r]..self.start[r + 1]).map(|k| self.values[k] * x[self.columns[k]]).sum();
        }
    }

    /// The diagonal.
    pub fn diagonal(&self) -> Vec<f64> {
        (0..self.n)
            .map(|r| (self.start[r]..self.start[r + 1]).filter(|&k| self.columns[k] == r).map(|k| self.values[k]).sum())
            .collect()
    }
}

/// Which modes: the lowest `count`, and only those with λ ≤ `max_eigenvalue`.
#[derive(Clone, Copy, Debug)]
pub struct Wanted {
    /// At most this many.
    pub count: usize,
    /// λ = ω² at most, (rad/s)².
    pub max_eigenvalue: f64,
}

/// The eigenpairs found.
pub struct Found {
    /// λ ascending, (rad/s)².
    pub values: Vec<f64>,
    /// Their M-normalised vectors.
    pub vectors: Vec<Vec<f64>>,
    /// Every converged Ritz value, ascending: the wanted ones and those found beyond them.
    pub converged: Vec<f64>,
}

/// A Ritz value λ = σ + 1/θ and whether its residual bound |β s_last| is below 1e-10 |θ|.
#[derive(Clone, Copy, Debug)]
struct Ritz {
    lambda: f64,
    converged: bool,
}

/// The wanted lowest eigenpairs, with K − σM factorised for a σ below the lowest eigenvalue.
pub fn lowest_modes(mass: &Csr, shifted: &Shifted, wanted: Wanted) -> Result<Found, String> {
    let count = wanted.count.min(mass.n);
    let pick = |ritz: &[Ritz], exhausted: bool| {
        // Above σ only (a θ ≤ 0 is round-off or a massless direction, not a mode).
        let above: Vec<usize> = (0..ritz.len()).filter(|&i| ritz[i].lambda > shifted.sigma).collect();
        let kept: Vec<usize> =
            above.iter().copied().take_while(|&i| ritz[i].lambda <= wanted.max_eigenvalue).take(count).collect();
        let next = above.get(kept.len()).map(|&i| ritz[i]);
        let beyond = next.is_some_and(|r| r.converged && r.lambda > wanted.max_eigenvalue);
        let done = kept.iter().all(|&i| ritz[i].converged) && (kept.len() == count || beyond || exhausted);
        done.then_some(kept)
    };
    iterate(mass, shifted, 2 * count + 20, 4 * count + 100, &pick).map_err(|e| format!("the lowest {count} modes: {e}"))
}

/// All `expected` eigenpairs with lo < λ ≤ hi, with K − σM factorised for a σ inside the window.
pub fn window(mass: &Csr, shifted: &Shifted, lo: f64, hi: f64, expected: usize) -> Result<Found, String> {
    let inside = |r: &Ritz| r.lambda > lo && r.lambda <= hi;
    let pick = |ritz: &[Ritz], _exhausted: bool| {
        let found: Vec<usize> = (0..ritz.len()).filter(|&i| inside(&ritz[i]) && ritz[i].converged).collect();
        (found.len() >= expected).then_some(found)
    };
    let hz = |l: f64| l.max(0.0).sqrt() / std::f64::consts::TAU;
    let window = format!("between {:.4} and {:.4} Hz", hz(lo), hz(hi));
    // Looks are cheap (a tridiagonal of a hundred): look early and often, stop soon after; a window
    // that needs more than four Lanczos vectors a mode is refused, not followed to n.
    let found = iterate(mass, shifted, expected + expected / 5 + 5, 4 * expected + 60, &pick)
        .map_err(|e| format!("the {expected} modes {window}: {e}"))?;
    if found.values.len() != expected {
        return Err(format!("the inertia counts {expected} modes {window}, the eigensolver {}", found.values.len()));
    }
    Ok(found)
}

/// Given the Ritz values ascending and whether the Krylov space is exhausted: the wanted ones, or
/// none yet.
type Pick<'a> = dyn Fn(&[Ritz], bool) -> Option<Vec<usize>> + 'a;

/// Lanczos steps on (K − σM)⁻¹M until `pick` (given the Ritz values ascending and whether the Krylov
/// space is exhausted) names the wanted ones; `first_look` steps before it is first asked, then an
/// eighth as many again (at least four) each time, `max_steps` at most.
fn iterate(mass: &Csr, shifted: &Shifted, first_look: usize, max_steps: usize, pick: &Pick) -> Result<Found, String> {
    let n = mass.n;
    if n == 0 {
        return Err("no free degree of freedom".into());
    }
    let sigma = shifted.sigma;
    let solve = |x: &mut Mat<f64>| shifted.solve(x.as_mut());
    let apply_mass = |x: &Mat<f64>, y: &mut Mat<f64>| {
        let xs = x.col(0).try_as_col_major().map(|c| c.as_slice());
        let ys = y.col_mut(0).try_as_col_major_mut().map(|c| c.as_slice_mut());
        if let (Some(xs), Some(ys)) = (xs, ys) {
            mass.apply(xs, ys);
        }
    };
    // A deterministic start, passed once through the operator (into its range, damping far modes).
    let mut w = Mat::<f64>::from_fn(n, 1, |i, _| 1.0 + ((i * 7919) % 101) as f64 / 101.0);
    let mut mw = Mat::<f64>::zeros(n, 1);
    apply_mass(&w, &mut mw);
    solve(&mut mw);
    std::mem::swap(&mut w, &mut mw);
    apply_mass(&w, &mut mw);
    let norm = (w.col(0).transpose() * mw.col(0)).sqrt();
    if !(norm > 0.0 && norm.is_finite()) {
        return Err("the Lanczos start vector vanished (no mass on the free degrees of freedom?)".into());
    }
    // Lanczos vectors Q and P = M Q as the first `len` columns.
    let mut q = Mat::<f64>::zeros(n, 1);
    let mut p = Mat::<f64>::zeros(n, 1);
    q.col_mut(0).copy_from(w.col(0) / norm);
    p.col_mut(0).copy_from(mw.col(0) / norm);
    let mut len = 1;
    let (mut alpha, mut beta): (Vec<f64>, Vec<f64>) = (vec![], vec![]);
    let mut target = first_look.min(max_steps).min(n);
    loop {
        if q.ncols() < target + 1 {
            // Room for twice the columns at least: few copies however often it looks.
            let room = (target + 1).max(2 * q.ncols()).min(n + 1);
            for store in [&mut q, &mut p] {
                let mut grown = Mat::<f64>::zeros(n, room);
                grown.subcols_mut(0, len).copy_from(store.subcols(0, len));
                *store = grown;
            }
        }
        while alpha.len() < target {
            let j = alpha.len();
            w.col_mut(0).copy_from(p.col(j));
            solve(&mut w);
            let a = p.col(j).transpose() * w.col(0);
            alpha.push(a);
            // Full re-orthogonalisation in the M inner product, twice (classical Gram–Schmidt).
            for _ in 0..2 {
                let mut c = Mat::<f64>::zeros(j + 1, 1);
                matmul(c.as_mut(), Accum::Replace, p.subcols(0, j + 1).transpose(), w.as_ref(), 1.0, Par::Seq);
                matmul(w.as_mut(), Accum::Add, q.subcols(0, j + 1), c.as_ref(), -1.0, Par::Seq);
            }
            apply_mass(&w, &mut mw);
            let b = (w.col(0).transpose() * mw.col(0)).max(0.0).sqrt();
            if b <= 1e-14 * a.abs() || alpha.len() == n {
                beta.push(0.0);
                break;
            }
            beta.push(b);
            q.col_mut(len).copy_from(w.col(0) / b);
            p.col_mut(len).copy_from(mw.col(0) / b);
            len += 1;
        }
        let size = alpha.len();
        let t = Mat::<f64>::from_fn(size, size, |i, j| match i.abs_diff(j) {
            0 => alpha[i],
            1 => beta[i.min(j)],
            _ => 0.0,
        });
        let evd = t.self_adjoint_eigen(Side::Lower).map_err(|e| format!("the eigensolver failed: {e:?}"))?;
        let (theta, s_vectors) = (evd.S().column_vector(), evd.U());
        let last = beta[size - 1];
        let mut order: Vec<usize> = (0..size).filter(|&i| theta[i] != 0.0).collect();
        let lambda = |i: usize| sigma + 1.0 / theta[i];
        order.sort_by(|&a, &b| lambda(a).total_cmp(&lambda(b)));
        let ritz: Vec<Ritz> = order
            .iter()
            .map(|&i| Ritz {
                lambda: lambda(i),
                converged: (last * s_vectors[(size - 1, i)]).abs() <= 1e-10 * theta[i].abs(),
            })
            .collect();
        let exhausted = size == n || last == 0.0;
        if let Some(kept) = pick(&ritz, exhausted) {
            let values = kept.iter().map(|&r| ritz[r].lambda).collect();
            let vectors = kept
                .iter()
                .map(|&r| {
                    let i = order[r];
                    let s = Mat::<f64>::from_fn(size, 1, |j, _| s_vectors[(j, i)]);
                    let mut x = Mat::<f64>::zeros(n, 1);
                    matmul(x.as_mut(), Accum::Replace, q.subcols(0, size), s.as_ref(), 1.0, Par::Seq);
                    (0..n).map(|r| x[(r, 0)]).collect()
                })
                .collect();
            let converged = ritz.iter().filter(|r| r.converged).map(|r| r.lambda).collect();
            return Ok(Found { values, vectors, converged });
        }
        if exhausted {
            return Err("the Lanczos iteration ended without converging the wanted modes".into());
        }
        if size >= max_steps.min(n) {
            return Err(format!("not converged in {size} Lanczos steps"));
        }
        target = (target + (target / 8).max(4)).min(max_steps).min(n);
    }
}
