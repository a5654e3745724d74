//! K − σM for any shift σ, factorised as LDLᵀ by faer's simplicial sparse factorisation (AMD
//! fill-reducing order, no pivoting), with its inertia: the number of negative pivots is the number
//! of eigenvalues of K φ = λ M φ below σ (Sylvester's law of inertia; Bathe, *Finite Element
//! Procedures*, §11.4.3). One symbolic analysis serves every shift.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMat, Triplet};
use faer::{MatMut, Par, Side};

/// K and M on one sparsity pattern (their union), analysed once for LDLᵀ factorisations of K − σM.
pub struct Pencil {
    k: SparseColMat<usize, f64>,
    m: Vec<f64>,
    symbolic: SymbolicCholesky<usize>,
}

/// K − σM factorised.
pub struct Shifted<'a> {
    pencil: &'a Pencil,
    values: Vec<f64>,
    /// The shift σ, (rad/s)².
    pub sigma: f64,
    /// How many eigenvalues lie below σ.
    pub below: usize,
    scratch: std::cell::RefCell<MemBuffer>,
}

impl Pencil {
    /// From (row, column, value) entries of K and M over n degrees of freedom (duplicates summed).
    pub fn new(n: usize, k: &[(usize, usize, f64)], m: &[(usize, usize, f64)]) -> Result<Self, String> {
        let on_pattern = |own: &[(usize, usize, f64)], other: &[(usize, usize, f64)]| {
            let triplets: Vec<Triplet<usize, usize, f64>> = own
                .iter()
                .map(|&(r, c, v)| Triplet::new(r, c, v))
                .chain(other.iter().map(|&(r, c, _)| Triplet::new(r, c, 0.0)))
                .collect();
            SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets).map_err(|e| format!("{e:?}"))
        };
        let (k, m) = (on_pattern(k, m)?, on_pattern(m, k)?);
        if k.symbolic().col_ptr() != m.symbolic().col_ptr() || k.symbolic().row_idx() != m.symbolic().row_idx() {
            return Err("K and M do not share one sparsity pattern".into());
        }
        // Simplicial: one right-hand side at a time is faster through it than through supernodes
        // here, and its D is read directly for the inertia.
        let threshold = SupernodalThreshold::FORCE_SIMPLICIAL;
        let params = CholeskySymbolicParams { supernodal_flop_ratio_threshold: threshold, ..Default::default() };
        let symbolic = factorize_symbolic_cholesky(k.symbolic(), Side::Lower, SymmetricOrdering::Amd, params)
            .map_err(|e| format!("the symbolic factorisation failed: {e:?}"))?;
        let m = m.val().to_vec();
        Ok(Pencil { k, m, symbolic })
    }

    /// Degrees of freedom.
    pub fn n(&self) -> usize {
        self.k.nrows()
    }

    /// K − σM factorised; Err if a pivot vanishes (σ at an eigenvalue, to round-off).
    pub fn shifted(&self, sigma: f64) -> Result<Shifted<'_>, String> {
        let values: Vec<f64> = self.k.val().iter().zip(&self.m).map(|(k, m)| k - sigma * m).collect();
        let matrix = faer::sparse::SparseColMatRef::new(self.k.symbolic(), &values);
        let mut factor = vec![0.0; self.symbolic.len_val()];
        let scratch = self.symbolic.factorize_numeric_ldlt_scratch::<f64>(Par::Seq, Default::default());
        let mut buffer = MemBuffer::try_new(scratch).map_err(|_| "out of memory for the factorisation")?;
        self.symbolic
            .factorize_numeric_ldlt(
                &mut factor,
                matrix,
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut buffer),
                Default::default(),
            )
            .map_err(|_| format!("K − σM is singular at σ = {sigma:e}: the shift is at an eigenvalue"))?;
        // The simplicial factor keeps D_j as the first entry of column j.
        let SymbolicCholeskyRaw::Simplicial(simplicial) = self.symbolic.raw() else {
            return Err("the factorisation is not simplicial".into());
        };
        let col_ptr = simplicial.col_ptr();
        let pivots: Vec<f64> = (0..self.n()).map(|j| factor[col_ptr[j]]).collect();
        // Without pivoting, a pivot tiny against the matrix's scale makes the count doubtful: σ is
        // then as good as at an eigenvalue (the caller moves it).
        let scale = matrix.val().iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let smallest = pivots.iter().fold(f64::INFINITY, |m, d| m.min(d.abs()));
        if smallest.is_nan() || smallest <= 1e-13 * scale {
            return Err(format!(
                "K − σM at σ = {sigma:e} has a pivot of {smallest:e} (scale {scale:e}): σ is at an eigenvalue"
            ));
        }
        let below = pivots.iter().filter(|d| **d < 0.0).count();
        let ldlt = faer::sparse::linalg::cholesky::LdltRef::new(&self.symbolic, &factor);
        let scratch = MemBuffer::try_new(ldlt.solve_in_place_scratch::<f64>(1, Par::Seq))
            .map_err(|_| "out of memory for the solves")?;
        Ok(Shifted { pencil: self, values: factor, sigma, below, scratch: std::cell::RefCell::new(scratch) })
    }
}

impl Shifted<'_> {
    /// x ← (K − σM)⁻¹ x (one column).
    pub fn solve(&self, x: MatMut<'_, f64>) {
        let symbolic = &self.pencil.symbolic;
        let ldlt = faer::sparse::linalg::cholesky::LdltRef::new(symbolic, &self.values);
        let mut buffer = self.scratch.borrow_mut();
        ldlt.solve_in_place_with_conj(faer::Conj::No, x, Par::Seq, MemStack::new(&mut buffer));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// K = diag(1, 2, 3, 4), M = I: two eigenvalues below 2.5, and the solve inverts K − 2.5 I.
    #[test]
    fn counts_and_solves() {
        let k: Vec<(usize, usize, f64)> = (0..4).map(|i| (i, i, i as f64 + 1.0)).collect();
        let m: Vec<(usize, usize, f64)> = (0..4).map(|i| (i, i, 1.0)).collect();
        let pencil = Pencil::new(4, &k, &m).unwrap();
        let shifted = pencil.shifted(2.5).unwrap();
        assert_eq!(shifted.below, 2);
        let mut x = faer::Mat::<f64>::from_fn(4, 1, |_, _| 1.0);
        shifted.solve(x.as_mut());
        for i in 0..4 {
            assert!((x[(i, 0)] - 1.0 / (i as f64 + 1.0 - 2.5)).abs() < 1e-14);
        }
        assert!(pencil.shifted(3.0).is_err());
        // Q diag(1, 2, 4) Qᵀ with a rotation in the (0, 2) plane, M = I: two below 3, one below 1.5.
        let (c, s) = (0.6f64, 0.8f64);
        let a = [[c * c + s * s * 4.0, 0.0, c * s * 3.0], [0.0, 2.0, 0.0], [c * s * 3.0, 0.0, s * s + c * c * 4.0]];
        let k: Vec<(usize, usize, f64)> =
            (0..3).flat_map(|i| (0..3).map(move |j| (i, j))).map(|(i, j)| (i, j, a[i][j])).collect();
        let m: Vec<(usize, usize, f64)> = (0..3).map(|i| (i, i, 1.0)).collect();
        let pencil = Pencil::new(3, &k, &m).unwrap();
        assert_eq!(pencil.shifted(3.0).unwrap().below, 2);
        assert_eq!(pencil.shifted(1.5).unwrap().below, 1);
        assert_eq!(pencil.shifted(4.5).unwrap().below, 3);
    }
}
