//! Element matrices of the space frame: the Euler–Bernoulli frame element with St Venant torsion
//! (six degrees of freedom a node: u, v, w, θx, θy, θz) and the axial-only link, each with its
//! consistent mass, in the global axes (Przemieniecki, *Theory of Matrix Structural Analysis*, 1968,
//! §5.6 and §11.4).
//!
//! Local axes: x along the member, z the member's depth direction (its `depth` vector made normal to
//! x; the thesis's APDL orientation keypoints, App. N.2.1), y = z × x. Bending in the x–z plane (w,
//! θy = −dw/dx) uses I_y, the second moment about y (the strong axis when the depth is the section's
//! height); bending in the x–y plane (v, θz = dv/dx) uses I_z.

use nalgebra::{SMatrix, Vector3};

/// A 12×12 matrix over (u, v, w, θx, θy, θz) of both nodes.
pub type Matrix12 = SMatrix<f64, 12, 12>;

/// The section of a space-frame member.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpaceSection {
    /// Young's modulus, N/m².
    pub youngs_modulus: f64,
    /// Shear modulus, N/m².
    pub shear_modulus: f64,
    /// Area, m².
    pub area: f64,
    /// Second moment about the local y axis (bending in the x–z plane, the depth's), m⁴.
    pub iy: f64,
    /// Second moment about the local z axis, m⁴.
    pub iz: f64,
    /// St Venant torsion constant, m⁴.
    pub torsion: f64,
    /// Mass per length, kg/m.
    pub mass_per_length: f64,
}

/// The member's local axes as rows (x, y, z) in global coordinates, and its length; None if the
/// depth vector is parallel to the member.
pub fn axes(a: [f64; 3], b: [f64; 3], depth: [f64; 3]) -> Option<([Vector3<f64>; 3], f64)> {
    let d = Vector3::new(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    let length = d.norm();
    let x = d / length;
    let depth = Vector3::from(depth);
    let z = depth - x * x.dot(&depth);
    if z.norm() < 1e-9 * depth.norm() {
        return None;
    }
    let z = z.normalize();
    let y = z.cross(&x);
    Some(([x, y, z], length))
}

/// The rotation of the 12 degrees of freedom from global to local axes.
fn rotation(axes: &[Vector3<f64>; 3]) -> Matrix12 {
    let mut t = Matrix12::zeros();
    for block in 0..4 {
        for (r, axis) in axes.iter().enumerate() {
            for c in 0..3 {
                t[(3 * block + r, 3 * block + c)] = axis[c];
            }
        }
    }
    t
}

/// The planar beam's stiffness and consistent mass per EI and per m L on (v₁, θ₁, v₂, θ₂).
fn bending(l: f64) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
    let k = [
        [12.0 / l.powi(3), 6.0 / l.powi(2), -12.0 / l.powi(3), 6.0 / l.powi(2)],
        [6.0 / l.powi(2), 4.0 / l, -6.0 / l.powi(2), 2.0 / l],
        [-12.0 / l.powi(3), -6.0 / l.powi(2), 12.0 / l.powi(3), -6.0 / l.powi(2)],
        [6.0 / l.powi(2), 2.0 / l, -6.0 / l.powi(2), 4.0 / l],
    ];
    let m = [
        [156.0, 22.0 * l, 54.0, -13.0 * l],
        [22.0 * l, 4.0 * l * l, 13.0 * l, -3.0 * l * l],
        [54.0, 13.0 * l, 156.0, -22.0 * l],
        [-13.0 * l, -3.0 * l * l, -22.0 * l, 4.0 * l * l],
    ]
    .map(|row| row.map(|v| v / 420.0));
    (k, m)
}

/// Stiffness and consistent mass of a frame element from a to b with its depth direction, global
/// axes; None if the depth is along the member.
pub fn frame(a: [f64; 3], b: [f64; 3], depth: [f64; 3], s: &SpaceSection) -> Option<(Matrix12, Matrix12)> {
    let (axes, l) = axes(a, b, depth)?;
    let mut k = Matrix12::zeros();
    let mut m = Matrix12::zeros();
    let total = s.mass_per_length * l;
    // Axial and torsion: two-node bars.
    let polar = s.mass_per_length / s.area * (s.iy + s.iz);
    for (dof, stiffness, inertia) in
        [(0, s.youngs_modulus * s.area / l, total), (3, s.shear_modulus * s.torsion / l, polar * l)]
    {
        for (i, j, sign, share) in [(0, 0, 1.0, 2.0), (6, 6, 1.0, 2.0), (0, 6, -1.0, 1.0), (6, 0, -1.0, 1.0)] {
            k[(dof + i, dof + j)] = sign * stiffness;
            m[(dof + i, dof + j)] = inertia * share / 6.0;
        }
    }
    let (kb, mb) = bending(l);
    // x–y plane: (v, θz), θz = dv/dx, I_z. x–z plane: (w, θy), θy = −dw/dx, I_y.
    for (dofs, signs, ei) in [
        ([1, 5, 7, 11], [1.0, 1.0, 1.0, 1.0], s.youngs_modulus * s.iz),
        ([2, 4, 8, 10], [1.0, -1.0, 1.0, -1.0], s.youngs_modulus * s.iy),
    ] {
        for i in 0..4 {
            for j in 0..4 {
                k[(dofs[i], dofs[j])] = signs[i] * signs[j] * ei * kb[i][j];
                m[(dofs[i], dofs[j])] = signs[i] * signs[j] * total * mb[i][j];
            }
        }
    }
    let t = rotation(&axes);
    Some((t.transpose() * k * t, t.transpose() * m * t))
}

/// Stiffness and consistent mass of an axial-only link from a to b, global axes: EA/L along its
/// axis, the bar's translational mass ρAL/6 [2 1; 1 2] in each direction, rotations untouched.
pub fn link(a: [f64; 3], b: [f64; 3], s: &SpaceSection) -> (Matrix12, Matrix12) {
    let d = Vector3::new(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    let l = d.norm();
    let e = d / l;
    let mut k = Matrix12::zeros();
    let mut m = Matrix12::zeros();
    let total = s.mass_per_length * l;
    for i in 0..3 {
        for j in 0..3 {
            let kij = s.youngs_modulus * s.area / l * e[i] * e[j];
            k[(i, j)] = kij;
            k[(6 + i, 6 + j)] = kij;
            k[(i, 6 + j)] = -kij;
            k[(6 + i, j)] = -kij;
        }
        m[(i, i)] = total / 3.0;
        m[(6 + i, 6 + i)] = total / 3.0;
        m[(i, 6 + i)] = total / 6.0;
        m[(6 + i, i)] = total / 6.0;
    }
    (k, m)
}
