//! A plane-frame finite-element model (issue 10, part 1): nodes, frame elements and axial links
//! ([`element`]), supports, assembly, the static solution and the modal analysis (K φ = ω² M φ by the
//! Cholesky reduction of M and a symmetric eigensolver, mass-normalised modes). Dense matrices: fit
//! for the 2D models of a few thousand degrees of freedom.

pub mod arch2d;
pub mod element;

use nalgebra::{DMatrix, DVector};

use element::Section;

pub use crate::modes::Modes;
use crate::track::TrackModes;

/// A member: a frame element or an axial-only link between two nodes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Member {
    /// Node indices.
    pub nodes: [usize; 2],
    /// Its section.
    pub section: Section,
    /// Axial only (a pin-jointed bar).
    pub link: bool,
}

/// A plane frame: nodes (x, y), members, and the fixed degrees of freedom (node, 0 = u | 1 = v | 2 = θ).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    /// Node coordinates, m.
    pub nodes: Vec<[f64; 2]>,
    /// Members.
    pub members: Vec<Member>,
    /// Supports: (node, degree of freedom) held at zero.
    pub fixed: Vec<(usize, usize)>,
    /// Lumped masses (node, kg), in both translations.
    pub masses: Vec<(usize, f64)>,
}

impl Frame {
    /// Degrees of freedom, 3 a node.
    pub fn dofs(&self) -> usize {
        3 * self.nodes.len()
    }

    /// Checks the model: members between distinct existing nodes of positive length, positive
    /// sections, supports on existing degrees of freedom.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.nodes.len();
        if let Some(k) = self.nodes.iter().position(|p| !(p[0].is_finite() && p[1].is_finite())) {
            return Err(format!("node {k} has coordinates that are not finite numbers"));
        }
        for (k, m) in self.members.iter().enumerate() {
            let [a, b] = m.nodes;
            if a >= n || b >= n || a == b {
                return Err(format!("member {k} joins nodes {a} and {b} of {n}"));
            }
            let (p, q) = (self.nodes[a], self.nodes[b]);
            if (q[0] - p[0]).hypot(q[1] - p[1]) <= 0.0 {
                return Err(format!("member {k} has no length"));
            }
            let s = &m.section;
            let bending_ok = m.link || s.second_moment > 0.0;
            if !(s.youngs_modulus > 0.0 && s.area > 0.0 && s.mass_per_length >= 0.0 && bending_ok) {
                return Err(format!("member {k} has a section that is not positive: {s:?}"));
            }
        }
        if let Some((node, dof)) = self.fixed.iter().find(|(node, dof)| *node >= n || *dof > 2) {
            return Err(format!("support on node {node}, degree of freedom {dof}, which does not exist"));
        }
        if let Some((node, mass)) =
            self.masses.iter().find(|(node, mass)| *node >= n || !(*mass > 0.0 && mass.is_finite()))
        {
            return Err(format!("a lumped mass of {mass} kg on node {node} of {n}"));
        }
        Ok(())
    }

    /// The total mass, kg (Σ mass per length × length, and the lumped masses).
    pub fn mass(&self) -> f64 {
        let members: f64 = self.members.iter().map(|m| m.section.mass_per_length * self.length(m)).sum();
        members + self.masses.iter().map(|(_, m)| m).sum::<f64>()
    }

    /// A member's length, m.
    pub fn length(&self, member: &Member) -> f64 {
        let (a, b) = (self.nodes[member.nodes[0]], self.nodes[member.nodes[1]]);
        (b[0] - a[0]).hypot(b[1] - a[1])
    }

    /// The consistent nodal loads (3 a node) of a load per unit length `q(x)` (global (qx, qy), N/m,
    /// taken at each element's middle) on the frame elements `on` selects.
    pub fn distributed_load(&self, on: impl Fn(usize) -> bool, q: impl Fn(f64) -> [f64; 2]) -> Vec<f64> {
        let mut f = vec![0.0; self.dofs()];
        for (_, member) in self.members.iter().enumerate().filter(|(k, m)| on(*k) && !m.link) {
            let [a, b] = member.nodes;
            let (pa, pb) = (self.nodes[a], self.nodes[b]);
            let fe = element::uniform_load(pa, pb, q(0.5 * (pa[0] + pb[0])));
            for i in 0..3 {
                f[3 * a + i] += fe[i];
                f[3 * b + i] += fe[i + 3];
            }
        }
        f
    }

    /// Global stiffness and mass matrices (all degrees of freedom).
    pub fn assemble(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.dofs();
        let (mut k, mut m) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        for member in &self.members {
            let [a, b] = member.nodes;
            let (pa, pb) = (self.nodes[a], self.nodes[b]);
            let (ke, me) = if member.link {
                element::link(pa, pb, &member.section)
            } else {
                element::frame(pa, pb, &member.section)
            };
            let index = |i: usize| if i < 3 { 3 * a + i } else { 3 * b + i - 3 };
            for i in 0..6 {
                for j in 0..6 {
                    k[(index(i), index(j))] += ke[(i, j)];
                    m[(index(i), index(j))] += me[(i, j)];
                }
            }
        }
        for &(node, mass) in &self.masses {
            for d in 0..2 {
                m[(3 * node + d, 3 * node + d)] += mass;
            }
        }
        (k, m)
    }

    /// The free degrees of freedom (not fixed, and with stiffness: a rotation that only links touch
    /// carries none).
    pub(crate) fn free(&self, k: &DMatrix<f64>) -> Vec<usize> {
        (0..self.dofs()).filter(|&d| !self.fixed.contains(&(d / 3, d % 3)) && k[(d, d)] > 0.0).collect()
    }

    /// The static displacements under nodal loads `f` (3 a node: Fx, Fy, M), all degrees of freedom.
    pub fn static_solution(&self, f: &[f64]) -> Result<DVector<f64>, String> {
        self.validate()?;
        if f.len() != self.dofs() {
            return Err(format!("{} loads for {} degrees of freedom", f.len(), self.dofs()));
        }
        let (k, _) = self.assemble();
        let free = self.free(&k);
        let kf = k.select_rows(&free).select_columns(&free);
        let ff = DVector::from_iterator(free.len(), free.iter().map(|&d| f[d]));
        let u = kf
            .cholesky()
            .ok_or("the stiffness matrix is not positive definite: the frame is a mechanism (check the supports)")?
            .solve(&ff);
        let mut all = DVector::zeros(self.dofs());
        for (i, &d) in free.iter().enumerate() {
            all[d] = u[i];
        }
        Ok(all)
    }

    /// The `count` lowest natural modes (all if fewer), by the Cholesky reduction of the inverse
    /// problem, K = L Lᵀ, C = L⁻¹ M L⁻ᵀ, C y = y / ω², φ = L⁻ᵀ y ω (Bathe, *Finite Element Procedures*,
    /// §10.2.5, with K and M in each other's place), with faer's dense Cholesky, triangular solves and
    /// symmetric eigensolver. The lowest modes are C's largest eigenvalues, so they keep their relative
    /// accuracy however fine the mesh (the reduction on M loses them as ε ω_max² / ω₁²: f₁ 56 % off
    /// for a beam of 500 elements); it is the highest that now err, as ε ω_n² / ω₁², which the
    /// models never keep (their cut-offs lie far below the mesh's highest modes).
    pub fn modes(&self, count: usize) -> Result<Modes, String> {
        self.modes_where(|_, index| index < count)
    }

    /// The modes up to `max_frequency` Hz: refused if more than `count` lie below it.
    pub fn modes_below(&self, max_frequency: f64, count: usize) -> Result<Modes, String> {
        let limit = 2.0 * std::f64::consts::PI * max_frequency;
        let modes = self.modes_where(|omega, index| omega <= limit && index <= count)?;
        if modes.omega.len() > count {
            return Err(format!("more than {count} modes lie below {max_frequency} Hz"));
        }
        Ok(modes)
    }

    /// The lowest modes while `keep(ω, index)` holds.
    fn modes_where(&self, keep: impl Fn(f64, usize) -> bool) -> Result<Modes, String> {
        use faer::{Mat, Side};
        self.validate()?;
        let (k, m) = self.assemble();
        let free = self.free(&k);
        let n = free.len();
        let kf = Mat::<f64>::from_fn(n, n, |i, j| k[(free[i], free[j])]);
        let mf = Mat::<f64>::from_fn(n, n, |i, j| m[(free[i], free[j])]);
        let llt = kf.llt(Side::Lower).map_err(
            |_| "the stiffness matrix is not positive definite: the frame is a mechanism (check the supports)",
        )?;
        let l = llt.L();
        // X = L⁻¹ M, then C = L⁻¹ Xᵀ = L⁻¹ M L⁻ᵀ.
        let mut x = mf;
        l.solve_lower_triangular_in_place(x.as_mut());
        let mut c = x.transpose().to_owned();
        l.solve_lower_triangular_in_place(c.as_mut());
        let c = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
        let eigen = c.self_adjoint_eigen(Side::Lower).map_err(|e| format!("the eigensolver failed: {e:?}"))?;
        // Ascending 1/ω²: the lowest modes last.
        let values = eigen.S().column_vector();
        let omega = |i: usize| -> f64 {
            let mu = values[n - 1 - i];
            if mu > 0.0 { mu.sqrt().recip() } else { f64::INFINITY }
        };
        let kept = (0..n).take_while(|&i| omega(i).is_finite() && keep(omega(i), i)).count();
        let mut y = Mat::<f64>::from_fn(n, kept, |r, col| eigen.U()[(r, n - 1 - col)] * omega(col));
        l.transpose().solve_upper_triangular_in_place(y.as_mut());
        let mut shapes = DMatrix::zeros(self.dofs(), kept);
        for col in 0..kept {
            for (i, &d) in free.iter().enumerate() {
                shapes[(d, col)] = y[(i, col)];
            }
        }
        Ok(Modes { omega: (0..kept).map(omega).collect(), shapes })
    }
}

impl Frame {
    /// The modes' shapes along a track of nodes on y = 0 (ascending x, the first at x = 0): each
    /// node's vertical displacement v and rotation θ = dv/dx.
    pub fn track_modes(&self, modes: &Modes, track: &[usize]) -> Result<TrackModes, String> {
        TrackModes::along(modes, track, |k| self.nodes[k][0], 3, [1, 2])
    }
}

/// A straight, simply supported beam along x of `elements` frame elements (pinned at x = 0, on a
/// roller at x = L): the FE counterpart of the modal beam, for checks and the mesh study of App. K.1.
pub fn simply_supported_beam(length: f64, section: Section, elements: usize) -> Frame {
    let nodes: Vec<[f64; 2]> = (0..=elements).map(|k| [length * k as f64 / elements as f64, 0.0]).collect();
    let members = (0..elements).map(|k| Member { nodes: [k, k + 1], section, link: false }).collect();
    Frame { nodes, members, fixed: vec![(0, 0), (0, 1), (elements, 1)], masses: vec![] }
}

/// The non-zero entries (row, column, value) of a dense matrix on the degrees of freedom `dofs`,
/// renumbered to their order there.
pub fn entries_on(a: &DMatrix<f64>, dofs: &[usize]) -> Vec<(usize, usize, f64)> {
    let mut entries = Vec::new();
    for (i, &r) in dofs.iter().enumerate() {
        for (j, &c) in dofs.iter().enumerate() {
            if a[(r, c)] != 0.0 {
                entries.push((i, j, a[(r, c)]));
            }
        }
    }
    entries
}
