//! Element matrices of the plane frame: the Euler–Bernoulli frame element (axial and bending, three
//! degrees of freedom a node: u, v, θ) and the axial-only link (a pin-jointed bar, for hangers and
//! bracing), each with its consistent mass, in the global axes (Przemieniecki, *Theory of Matrix
//! Structural Analysis*, 1968, §5.3 and §11.3; Cook et al., *Concepts and Applications of FEA*, 4th
//! ed., eqs. 2.3-5 and 11.3-4).

use nalgebra::{SMatrix, SVector};

/// A 6×6 matrix over the element's degrees of freedom (u₁, v₁, θ₁, u₂, v₂, θ₂).
pub type Matrix6 = SMatrix<f64, 6, 6>;

/// The section of a member: E (N/m²), A (m²), I (m⁴), and mass per length (kg/m, which may include
/// non-structural mass such as ballast and rails).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// Young's modulus, N/m².
    pub youngs_modulus: f64,
    /// Area, m².
    pub area: f64,
    /// Second moment of area about the bending axis, m⁴.
    pub second_moment: f64,
    /// Mass per length, kg/m.
    pub mass_per_length: f64,
}

/// The rotation from global to local axes of a member from (x₁, y₁) to (x₂, y₂), and its length.
fn rotation(a: [f64; 2], b: [f64; 2]) -> (Matrix6, f64) {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let length = dx.hypot(dy);
    let (c, s) = (dx / length, dy / length);
    let mut t = Matrix6::zeros();
    for k in [0, 3] {
        t[(k, k)] = c;
        t[(k, k + 1)] = s;
        t[(k + 1, k)] = -s;
        t[(k + 1, k + 1)] = c;
        t[(k + 2, k + 2)] = 1.0;
    }
    (t, length)
}

/// Stiffness and consistent mass of a frame element from node a to node b, global axes.
pub fn frame(a: [f64; 2], b: [f64; 2], section: &Section) -> (Matrix6, Matrix6) {
    let (t, l) = rotation(a, b);
    let (ea, ei) = (section.youngs_modulus * section.area, section.youngs_modulus * section.second_moment);
    let mut k = Matrix6::zeros();
    let axial = ea / l;
    k[(0, 0)] = axial;
    k[(3, 3)] = axial;
    k[(0, 3)] = -axial;
    k[(3, 0)] = -axial;
    let bending = [
        [12.0 / l.powi(3), 6.0 / l.powi(2), -12.0 / l.powi(3), 6.0 / l.powi(2)],
        [6.0 / l.powi(2), 4.0 / l, -6.0 / l.powi(2), 2.0 / l],
        [-12.0 / l.powi(3), -6.0 / l.powi(2), 12.0 / l.powi(3), -6.0 / l.powi(2)],
        [6.0 / l.powi(2), 2.0 / l, -6.0 / l.powi(2), 4.0 / l],
    ];
    let bending_dofs = [1, 2, 4, 5];
    let m_total = section.mass_per_length * l;
    let mut m = Matrix6::zeros();
    m[(0, 0)] = m_total / 3.0;
    m[(3, 3)] = m_total / 3.0;
    m[(0, 3)] = m_total / 6.0;
    m[(3, 0)] = m_total / 6.0;
    let consistent = [
        [156.0, 22.0 * l, 54.0, -13.0 * l],
        [22.0 * l, 4.0 * l * l, 13.0 * l, -3.0 * l * l],
        [54.0, 13.0 * l, 156.0, -22.0 * l],
        [-13.0 * l, -3.0 * l * l, -22.0 * l, 4.0 * l * l],
    ];
    for (i, &r) in bending_dofs.iter().enumerate() {
        for (j, &c) in bending_dofs.iter().enumerate() {
            k[(r, c)] = ei * bending[i][j];
            m[(r, c)] = m_total / 420.0 * consistent[i][j];
        }
    }
    (t.transpose() * k * t, t.transpose() * m * t)
}

/// Stiffness and consistent mass of an axial-only link (a pin-jointed bar) from a to b, global axes
/// (rotations untouched): EA/L along its axis, and the bar's translational mass ρAL/6 [2 1; 1 2] in
/// both directions.
pub fn link(a: [f64; 2], b: [f64; 2], section: &Section) -> (Matrix6, Matrix6) {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l = dx.hypot(dy);
    let axis = SVector::<f64, 6>::from_column_slice(&[-dx / l, -dy / l, 0.0, dx / l, dy / l, 0.0]);
    let k = axis * axis.transpose() * (section.youngs_modulus * section.area / l);
    let m_total = section.mass_per_length * l;
    let mut m = Matrix6::zeros();
    for d in [0, 1] {
        m[(d, d)] = m_total / 3.0;
        m[(d + 3, d + 3)] = m_total / 3.0;
        m[(d, d + 3)] = m_total / 6.0;
        m[(d + 3, d)] = m_total / 6.0;
    }
    (k, m)
}

/// The consistent nodal loads of a load `q` per unit length (N/m, global components (qx, qy))
/// spread uniformly along a frame element from a to b: axially qₐL/2 at each end, transversely
/// q_t L/2 and ±q_t L²/12 (Przemieniecki §5.8), in the global axes.
pub fn uniform_load(a: [f64; 2], b: [f64; 2], q: [f64; 2]) -> SVector<f64, 6> {
    let (t, l) = rotation(a, b);
    let (axial, transverse) = (t[(0, 0)] * q[0] + t[(0, 1)] * q[1], t[(1, 0)] * q[0] + t[(1, 1)] * q[1]);
    let local = SVector::<f64, 6>::from_column_slice(&[
        axial * l / 2.0,
        transverse * l / 2.0,
        transverse * l * l / 12.0,
        axial * l / 2.0,
        transverse * l / 2.0,
        -transverse * l * l / 12.0,
    ]);
    t.transpose() * local
}
