//! The lowest modes of K φ = λ M φ (sparse, symmetric, M positive definite) by the shift-and-invert
//! Lanczos method in the M inner product (Ericsson & Ruhe, Math. Comp. 35, 1980; Bathe §11.5): with
//! σ below the lowest eigenvalue, K − σM is positive definite and factorised once by faer's sparse
//! Cholesky, and the Lanczos vectors of (K − σM)⁻¹M, fully re-orthogonalised, give the eigenvalues
//! closest above σ first, as λ = σ + 1/θ. A Sturm count ([`super::sturm`]) proves that none below the
//! cut-off is missed.

use faer::linalg::matmul::matmul;
use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Accum, Mat, Par, Side};

/// A sparse symmetric matrix in compressed rows, duplicates summed.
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

/// The lowest eigenpairs found.
pub struct Found {
    /// λ ascending, (rad/s)².
    pub values: Vec<f64>,
    /// Their M-normalised vectors.
    pub vectors: Vec<Vec<f64>>,
    /// Every converged Ritz value, ascending: the wanted ones and those found beyond them.
    pub converged: Vec<f64>,
}

/// The wanted lowest eigenpairs of K and M given as entries over n degrees of freedom, with the
/// shift σ (below the lowest eigenvalue).
pub fn lowest_modes(
    n: usize,
    k: &[(usize, usize, f64)],
    m: &[(usize, usize, f64)],
    sigma: f64,
    wanted: Wanted,
) -> Result<Found, String> {
    if n == 0 {
        return Err("no free degree of freedom".into());
    }
    let mass = Csr::new(n, m);
    let shifted: Vec<Triplet<usize, usize, f64>> = k
        .iter()
        .map(|&(r, c, v)| Triplet::new(r, c, v))
        .chain(m.iter().map(|&(r, c, v)| Triplet::new(r, c, -sigma * v)))
        .collect();
    let shifted = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &shifted).map_err(|e| format!("{e:?}"))?;
    let llt = shifted
        .sp_cholesky(Side::Lower)
        .map_err(|_| "K − σM is not positive definite: the shift is not below every mode (a mechanism?)")?;
    let solve = |x: &mut Mat<f64>| llt.solve_in_place(x.as_mut());
    let apply_mass = |x: &Mat<f64>, y: &mut Mat<f64>| {
        let (xs, mut ys): (Vec<f64>, Vec<f64>) = ((0..n).map(|i| x[(i, 0)]).collect(), vec![0.0; n]);
        mass.apply(&xs, &mut ys);
        for (i, v) in ys.into_iter().enumerate() {
            y[(i, 0)] = v;
        }
    };
    let wanted_count = wanted.count.min(n);
    // A deterministic start, passed once through the operator to damp the highest modes.
    let mut w = Mat::<f64>::from_fn(n, 1, |i, _| 1.0 + ((i * 7919) % 101) as f64 / 101.0);
    let mut mw = Mat::<f64>::zeros(n, 1);
    apply_mass(&w, &mut mw);
    solve(&mut mw);
    std::mem::swap(&mut w, &mut mw);
    apply_mass(&w, &mut mw);
    let norm = (w.col(0).transpose() * mw.col(0)).sqrt();
    // Lanczos vectors Q and P = M Q as the first `len` columns, room grown once per look.
    let mut q = Mat::<f64>::zeros(n, 1);
    let mut p = Mat::<f64>::zeros(n, 1);
    q.col_mut(0).copy_from(w.col(0) / norm);
    p.col_mut(0).copy_from(mw.col(0) / norm);
    let mut len = 1;
    let (mut alpha, mut beta): (Vec<f64>, Vec<f64>) = (vec![], vec![]);
    // Lanczos steps before the first look: twice the modes wanted; more by half until they converge.
    let mut target = (2 * wanted_count + 20).min(n);
    loop {
        if q.ncols() < target + 1 {
            for store in [&mut q, &mut p] {
                let mut grown = Mat::<f64>::zeros(n, target + 1);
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
        // Ritz values θ, largest first (λ = σ + 1/θ ascending); converged if the residual bound
        // |β s_last| is below 1e-10 θ.
        let mut order: Vec<usize> = (0..size).filter(|&i| theta[i] > 0.0).collect();
        order.sort_by(|&a, &b| theta[b].total_cmp(&theta[a]));
        let converged = |i: usize| (last * s_vectors[(size - 1, i)]).abs() <= 1e-10 * theta[i];
        let lambda = |i: usize| sigma + 1.0 / theta[i];
        let kept: Vec<usize> =
            order.iter().copied().take_while(|&i| lambda(i) <= wanted.max_eigenvalue).take(wanted_count).collect();
        let done = kept.iter().all(|&i| converged(i))
            && (kept.len() == wanted_count
                || order.get(kept.len()).is_some_and(|&i| converged(i) && lambda(i) > wanted.max_eigenvalue)
                || size == n
                || last == 0.0);
        if done {
            let values = kept.iter().map(|&i| lambda(i)).collect();
            let vectors = kept
                .iter()
                .map(|&i| {
                    let s = Mat::<f64>::from_fn(size, 1, |j, _| s_vectors[(j, i)]);
                    let mut x = Mat::<f64>::zeros(n, 1);
                    matmul(x.as_mut(), Accum::Replace, q.subcols(0, size), s.as_ref(), 1.0, Par::Seq);
                    (0..n).map(|r| x[(r, 0)]).collect()
                })
                .collect();
            let mut converged: Vec<f64> = order.iter().copied().filter(|&i| converged(i)).map(lambda).collect();
            converged.sort_by(f64::total_cmp);
            return Ok(Found { values, vectors, converged });
        }
        if size == n || last == 0.0 {
            return Err("the Lanczos iteration ended without converging the wanted modes".into());
        }
        target = (target + target / 2).min(n);
    }
}
