//! The Sturm-sequence count: how many eigenvalues of K φ = λ M φ lie below σ is the number of
//! negative pivots of the LDLᵀ factorisation of K − σM (Sylvester's law of inertia; Bathe, *Finite
//! Element Procedures*, §11.4.3). The factorisation is banded, without pivoting, in an ordering of the
//! degrees of freedom given by the caller (along the bridge, its bandwidth is about one panel's
//! degrees of freedom).

/// A symmetric banded matrix: row i holds the entries (i, i − b) … (i, i) (lower band, row-major).
struct Band {
    n: usize,
    b: usize,
    values: Vec<f64>,
}

impl Band {
    fn at(&mut self, i: usize, j: usize) -> &mut f64 {
        // j ≤ i, i − j ≤ b
        &mut self.values[i * (self.b + 1) + (self.b + j - i)]
    }

    fn get(&self, i: usize, j: usize) -> f64 {
        self.values[i * (self.b + 1) + (self.b + j - i)]
    }
}

/// The number of negative pivots of LDLᵀ of the symmetric matrix given by its entries (row, column,
/// value; both triangles, duplicates summed; the lower one in the order `position[dof]` is used);
/// Err if a pivot is zero (σ at an eigenvalue: shift it a little).
pub fn negative_pivots(n: usize, entries: &[(usize, usize, f64)], position: &[usize]) -> Result<usize, String> {
    let mut b = 0;
    for &(r, c, _) in entries {
        b = b.max(position[r].abs_diff(position[c]));
    }
    let mut a = Band { n, b, values: vec![0.0; n * (b + 1)] };
    for &(r, c, v) in entries {
        let (i, j) = (position[r], position[c]);
        if i >= j {
            *a.at(i, j) += v;
        }
    }
    let mut negative = 0;
    // Row-by-row LDLᵀ: L_ij = (A_ij − Σ_k L_ik D_k L_jk) / D_j, D_i = A_ii − Σ_k L_ik² D_k.
    let mut d = vec![0.0; a.n];
    for i in 0..a.n {
        let start = i.saturating_sub(a.b);
        for j in start..i {
            let from = j.saturating_sub(a.b).max(start);
            let mut s = a.get(i, j);
            for (k, dk) in d.iter().enumerate().take(j).skip(from) {
                s -= a.get(i, k) * dk * a.get(j, k);
            }
            *a.at(i, j) = s / d[j];
        }
        let mut s = a.get(i, i);
        for (k, dk) in d.iter().enumerate().take(i).skip(start) {
            let l = a.get(i, k);
            s -= l * l * dk;
        }
        if s == 0.0 || !s.is_finite() {
            return Err(format!("pivot {i} of K − σM is {s}: σ is at an eigenvalue"));
        }
        d[i] = s;
        if s < 0.0 {
            negative += 1;
        }
    }
    Ok(negative)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// diag(1, 2, 3, 4) shifted by 2.5 has two negative pivots; a full 3×3 with eigenvalues 1, 2, 4
    /// shifted by 3 has two.
    #[test]
    fn counts_eigenvalues_below_the_shift() {
        let diag: Vec<(usize, usize, f64)> = (0..4).map(|i| (i, i, i as f64 + 1.0 - 2.5)).collect();
        assert_eq!(negative_pivots(4, &diag, &[0, 1, 2, 3]), Ok(2));
        // Q diag(1, 2, 4) Qᵀ with a rotation in the (0, 2) plane, minus 3 I.
        let (c, s) = (0.6f64, 0.8f64);
        let a = [
            [c * c * 1.0 + s * s * 4.0 - 3.0, 0.0, c * s * (4.0 - 1.0)],
            [0.0, 2.0 - 3.0, 0.0],
            [c * s * (4.0 - 1.0), 0.0, s * s * 1.0 + c * c * 4.0 - 3.0],
        ];
        let entries: Vec<(usize, usize, f64)> =
            (0..3).flat_map(|i| (0..3).map(move |j| (i, j))).map(|(i, j)| (i, j, a[i][j])).collect();
        assert_eq!(negative_pivots(3, &entries, &[0, 1, 2]), Ok(2));
        assert_eq!(negative_pivots(3, &entries, &[2, 0, 1]), Ok(2));
    }
}
