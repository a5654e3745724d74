//! A space-frame finite-element model (issue 10, the 3D tied arch): nodes, frame elements with
//! torsion and axial links ([`element`]), sections from the thesis's dimensions ([`sections`]),
//! sparse assembly, the static solution (faer's sparse Cholesky) and the lowest modes by
//! spectrum slicing ([`slicing`]) by shift-and-invert Lanczos ([`lanczos`]) on LDLᵀ factorisations
//! whose inertia counts the modes ([`shifted`]).

pub mod arch3d;
pub mod element;
pub mod lanczos;
pub mod sections;
pub mod shifted;
pub mod slicing;

use faer::Side;
use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};

use element::SpaceSection;

use crate::modes::Modes;

/// A member: a frame element (with its depth direction) or an axial-only link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpaceMember {
    /// Node indices.
    pub nodes: [usize; 2],
    /// Its section.
    pub section: SpaceSection,
    /// The direction of the section's depth (local z once made normal to the member).
    pub depth: [f64; 3],
    /// Axial only (a pin-jointed bar).
    pub link: bool,
}

/// A space frame: nodes (x, y, z), members, and the fixed degrees of freedom (node, 0…5 for u, v,
/// w, θx, θy, θz).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SpaceFrame {
    /// Node coordinates, m.
    pub nodes: Vec<[f64; 3]>,
    /// Members.
    pub members: Vec<SpaceMember>,
    /// Supports.
    pub fixed: Vec<(usize, usize)>,
    /// Lumped masses (node, kg), in the three translations.
    pub masses: Vec<(usize, f64)>,
}

/// Matrix entries (row, column, value), duplicates to be summed.
pub type Entries = Vec<(usize, usize, f64)>;

impl SpaceFrame {
    /// Degrees of freedom, 6 a node.
    pub fn dofs(&self) -> usize {
        6 * self.nodes.len()
    }

    /// A member's length, m.
    pub fn length(&self, member: &SpaceMember) -> f64 {
        let (a, b) = (self.nodes[member.nodes[0]], self.nodes[member.nodes[1]]);
        ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt()
    }

    /// The total mass, kg (the members' and the lumped masses).
    pub fn mass(&self) -> f64 {
        let members: f64 = self.members.iter().map(|m| m.section.mass_per_length * self.length(m)).sum();
        members + self.masses.iter().map(|(_, m)| m).sum::<f64>()
    }

    /// Checks the model: members between distinct existing nodes, of positive length and section,
    /// depth not along the member; supports on existing degrees of freedom.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.nodes.len();
        if let Some(k) = self.nodes.iter().position(|p| p.iter().any(|v| !v.is_finite())) {
            return Err(format!("node {k} has coordinates that are not finite numbers"));
        }
        for (k, m) in self.members.iter().enumerate() {
            let [a, b] = m.nodes;
            if a >= n || b >= n || a == b || self.length(m) <= 0.0 {
                return Err(format!("member {k} joins nodes {a} and {b} of {n}"));
            }
            let s = &m.section;
            let bending = m.link || (s.iy > 0.0 && s.iz > 0.0 && s.torsion > 0.0 && s.shear_modulus > 0.0);
            if !(s.youngs_modulus > 0.0 && s.area > 0.0 && s.mass_per_length >= 0.0 && bending) {
                return Err(format!("member {k} has a section that is not positive: {s:?}"));
            }
            if !m.link && element::axes(self.nodes[a], self.nodes[b], m.depth).is_none() {
                return Err(format!("member {k}: its depth direction is along the member"));
            }
        }
        if let Some((node, dof)) = self.fixed.iter().find(|(node, dof)| *node >= n || *dof > 5) {
            return Err(format!("support on node {node}, degree of freedom {dof}, which does not exist"));
        }
        if let Some((node, mass)) =
            self.masses.iter().find(|(node, mass)| *node >= n || !(*mass > 0.0 && mass.is_finite()))
        {
            return Err(format!("a lumped mass of {mass} kg on node {node} of {n}"));
        }
        Ok(())
    }

    /// Stiffness and mass entries over all degrees of freedom.
    pub fn assemble(&self) -> Result<(Entries, Entries), String> {
        self.validate()?;
        let (mut k, mut m) = (Vec::new(), Vec::new());
        for member in &self.members {
            let [a, b] = member.nodes;
            let (pa, pb) = (self.nodes[a], self.nodes[b]);
            let (ke, me) = if member.link {
                element::link(pa, pb, &member.section)
            } else {
                element::frame(pa, pb, member.depth, &member.section).ok_or("a member's depth is along it")?
            };
            let index = |i: usize| if i < 6 { 6 * a + i } else { 6 * b + i - 6 };
            for i in 0..12 {
                for j in 0..12 {
                    if ke[(i, j)] != 0.0 {
                        k.push((index(i), index(j), ke[(i, j)]));
                    }
                    if me[(i, j)] != 0.0 {
                        m.push((index(i), index(j), me[(i, j)]));
                    }
                }
            }
        }
        for &(node, mass) in &self.masses {
            m.extend((0..3).map(|d| (6 * node + d, 6 * node + d, mass)));
        }
        Ok((k, m))
    }

    /// The free degrees of freedom: not fixed, and with stiffness (a rotation only links touch has
    /// none).
    pub fn free(&self, k: &[(usize, usize, f64)]) -> Vec<usize> {
        let mut diagonal = vec![0.0; self.dofs()];
        for &(r, c, v) in k {
            if r == c {
                diagonal[r] += v;
            }
        }
        let mut fixed = vec![false; self.dofs()];
        for &(node, dof) in &self.fixed {
            fixed[6 * node + dof] = true;
        }
        (0..self.dofs()).filter(|&d| !fixed[d] && diagonal[d] > 0.0).collect()
    }

    /// The entries restricted to the free degrees of freedom, renumbered.
    fn restricted(&self, entries: &[(usize, usize, f64)], free: &[usize]) -> Entries {
        let mut index = vec![usize::MAX; self.dofs()];
        for (i, &d) in free.iter().enumerate() {
            index[d] = i;
        }
        entries
            .iter()
            .filter(|(r, c, _)| index[*r] != usize::MAX && index[*c] != usize::MAX)
            .map(|&(r, c, v)| (index[r], index[c], v))
            .collect()
    }

    /// The static displacements under nodal loads `f` (6 a node), all degrees of freedom.
    pub fn static_solution(&self, f: &[f64]) -> Result<Vec<f64>, String> {
        if f.len() != self.dofs() {
            return Err(format!("{} loads for {} degrees of freedom", f.len(), self.dofs()));
        }
        let (k, _) = self.assemble()?;
        let free = self.free(&k);
        let kf = self.restricted(&k, &free);
        let triplets: Vec<Triplet<usize, usize, f64>> = kf.iter().map(|&(r, c, v)| Triplet::new(r, c, v)).collect();
        let matrix = SparseColMat::<usize, f64>::try_new_from_triplets(free.len(), free.len(), &triplets)
            .map_err(|e| format!("{e:?}"))?;
        let llt = matrix.sp_cholesky(Side::Lower).map_err(
            |_| "the stiffness matrix is not positive definite: the frame is a mechanism (check the supports)",
        )?;
        let mut x = faer::Mat::<f64>::from_fn(free.len(), 1, |i, _| f[free[i]]);
        llt.solve_in_place(x.as_mut());
        let mut all = vec![0.0; self.dofs()];
        for (i, &d) in free.iter().enumerate() {
            all[d] = x[(i, 0)];
        }
        Ok(all)
    }

    /// The free degrees of freedom and K and M on them (entries renumbered to their order).
    pub fn free_matrices(&self) -> Result<(Vec<usize>, Entries, Entries), String> {
        let (k, m) = self.assemble()?;
        let free = self.free(&k);
        let (kf, mf) = (self.restricted(&k, &free), self.restricted(&m, &free));
        Ok((free, kf, mf))
    }

    /// The lowest modes, mass-normalised: all up to `max_frequency` Hz (refused if more than `count`
    /// lie below it), by spectrum slicing; or the lowest `count`, from one shift below them all. The
    /// inertia of K − λM proves the set complete: at the cut-off and at every slice boundary, or
    /// between the last mode kept and the next one found; a mismatch is an error. Every pair's
    /// residual ‖Kφ − λMφ‖ is checked.
    pub fn modes(&self, count: usize, max_frequency: f64) -> Result<Modes, String> {
        // A pool of its own, gone when done: no threads are left in a host that loaded the FMU. As
        // many threads as RAYON_NUM_THREADS says (a worker of a cluster held to its share), else the
        // machine's cores.
        let threads = crate::threads();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| format!("no threads for the modal analysis: {e}"))?;
        pool.install(|| self.modes_here(count, max_frequency))
    }

    /// [`SpaceFrame::modes`] on the current rayon pool.
    fn modes_here(&self, count: usize, max_frequency: f64) -> Result<Modes, String> {
        let (free, kf, mf) = self.free_matrices()?;
        let pencil = shifted::Pencil::new(free.len(), &kf, &mf)?;
        let mass = lanczos::Csr::new(free.len(), &mf);
        // A tenth of a hertz below zero: K − σM is positive definite unless the frame is a mechanism.
        let floor = -(std::f64::consts::TAU * 0.1).powi(2);
        if pencil.shifted(floor)?.below > 0 {
            return Err("the stiffness matrix is not positive semi-definite".into());
        }
        let (values, vectors) = if max_frequency.is_finite() {
            let top = slicing::shift_near(&pencil, (std::f64::consts::TAU * max_frequency).powi(2), 1e-3)?;
            let (top, n) = (top.sigma, top.below);
            if n > count {
                return Err(format!("{n} modes lie below {max_frequency} Hz, more than {count}"));
            }
            slicing::all_below(&pencil, &mass, floor, top, n)?
        } else {
            let wanted = count.min(free.len());
            if wanted == 0 {
                (vec![], vec![])
            } else {
                let shifted = pencil.shifted(floor)?;
                let wanted = lanczos::Wanted { count: wanted, max_eigenvalue: f64::INFINITY };
                let found = lanczos::lowest_modes(&mass, &shifted, wanted)?;
                // Just above the last mode kept (converged to 1e-10), every mode below must be among
                // those found (a member of a cluster the iteration missed would show here).
                let last = found.values[found.values.len() - 1];
                let shift = last + 1e-6 * last.abs().max(1.0);
                let expected = found.converged.iter().filter(|&&l| l < shift).count();
                let counted = pencil.shifted(shift)?.below;
                if counted != expected {
                    return Err(format!(
                        "the inertia counts {counted} modes below {:.6} Hz, the eigensolver {expected}",
                        shift.max(0.0).sqrt() / std::f64::consts::TAU
                    ));
                }
                (found.values, found.vectors)
            }
        };
        let stiffness = lanczos::Csr::new(free.len(), &kf);
        let residuals: Vec<f64> = {
            use rayon::prelude::*;
            values.par_iter().zip(&vectors).map(|(l, v)| slicing::relative_residual(&stiffness, &mass, *l, v)).collect()
        };
        for (lambda, residual) in values.iter().zip(residuals) {
            if residual.is_nan() || residual >= 1e-6 {
                return Err(format!(
                    "the mode at {:.4} Hz has a relative residual of {residual:e}",
                    lambda.max(0.0).sqrt() / std::f64::consts::TAU
                ));
            }
        }
        let mut shapes = nalgebra::DMatrix::zeros(self.dofs(), values.len());
        for (col, v) in vectors.iter().enumerate() {
            for (i, &d) in free.iter().enumerate() {
                shapes[(d, col)] = v[i];
            }
        }
        Ok(Modes { omega: values.iter().map(|l: &f64| l.max(0.0).sqrt()).collect(), shapes })
    }
}
