//! The second method of issue 10: HHT-α (Hilber, Hughes & Taylor, Earthq. Eng. Struct. Dyn. 5,
//! 1977; the thesis's Ansys runs, App. L.1) on the full system of a finite-element bridge, its
//! effective matrix factorised once (faer's sparse Cholesky), under forces moving along the track:
//! the check of the modal superposition, and of what the thesis's numerical damping takes away.
//!
//! With α ∈ [−1/3, 0], β = (1 − α)²/4, γ = 1/2 − α (unconditionally stable, second order):
//! M a₁ + (1 + α)(C v₁ + K u₁) − α (C v₀ + K u₀) = (1 + α) F₁ − α F₀, with Newmark's
//! u₁ = u₀ + h v₀ + h² ((1/2 − β) a₀ + β a₁), v₁ = v₀ + h ((1 − γ) a₀ + γ a₁), and Rayleigh damping
//! C = a_M M + a_K K.

use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};

use crate::fe::Model;
use crate::modes::Modes;
use crate::space::lanczos::Csr;
use crate::track::TrackModes;

/// A bridge's free degrees of freedom with K and M on them, and the track's nodal degrees of
/// freedom as unit "modes" (so that the track's Hermite interpolation gives consistent nodal loads
/// and displacements under a point anywhere along it).
pub struct FullSystem {
    /// Free degrees of freedom.
    pub(crate) n: usize,
    /// K's entries (row, column, value) on them.
    pub(crate) k: Vec<(usize, usize, f64)>,
    /// M's entries.
    pub(crate) m: Vec<(usize, usize, f64)>,
    /// K in compressed rows, for its products.
    pub(crate) k_rows: Csr,
    /// M in compressed rows.
    pub(crate) m_rows: Csr,
    /// One pseudo-mode per track degree of freedom (v, θ of each track node).
    track: TrackModes,
    /// The free index of each pseudo-mode's degree of freedom (None where it is fixed).
    pub(crate) index: Vec<Option<usize>>,
}

/// Constant forces moving along the track at one speed: force i (N, downward) at x = v t − offset_i.
#[derive(Clone, Debug)]
pub struct MovingForces {
    /// Distance behind the first, m.
    pub offsets: Vec<f64>,
    /// N, downward positive.
    pub forces: Vec<f64>,
    /// m/s.
    pub speed: f64,
}

/// The integration: α, Rayleigh coefficients (a_M 1/s, a_K s), step, s.
#[derive(Clone, Copy, Debug)]
pub struct Hht {
    /// α ∈ [−1/3, 0]: 0 is the trapezoidal rule (no numerical damping).
    pub alpha: f64,
    /// C = a_M M + a_K K.
    pub rayleigh: [f64; 2],
    /// Step, s.
    pub step: f64,
}

impl Model {
    /// The full system of this frame, with the track along `track` (node indices).
    pub fn full_system(&self, track: &[usize]) -> Result<FullSystem, String> {
        let (dofs, per_node, along, free, k, m) = match self {
            Model::Plane(f) => {
                let (k, m) = f.assemble();
                let free = f.free(&k);
                let (ke, me) = (crate::frame::entries_on(&k, &free), crate::frame::entries_on(&m, &free));
                (f.dofs(), 3, [1, 2], free, ke, me)
            }
            Model::Space(f) => {
                let (free, k, m) = f.free_matrices()?;
                (f.dofs(), 6, [1, 5], free, k, m)
            }
        };
        let mut position = vec![None; dofs];
        for (i, &d) in free.iter().enumerate() {
            position[d] = Some(i);
        }
        let count = 2 * track.len();
        let mut shapes = nalgebra::DMatrix::zeros(dofs, count);
        let mut index = Vec::with_capacity(count);
        for (j, &node) in track.iter().enumerate() {
            for (s, d) in along.iter().enumerate() {
                shapes[(per_node * node + d, 2 * j + s)] = 1.0;
                index.push(position[per_node * node + d]);
            }
        }
        let unit = Modes { omega: vec![1.0; count], shapes };
        let track = self.track_modes(&unit, track)?;
        let n = free.len();
        let (k_rows, m_rows) = (Csr::new(n, &k), Csr::new(n, &m));
        Ok(FullSystem { n, k, m, k_rows, m_rows, track, index })
    }
}

impl FullSystem {
    /// The track's length, m.
    pub fn span(&self) -> f64 {
        self.track.span()
    }

    /// Whether a load at x acts on the span.
    pub(crate) fn loads(&self, x: f64) -> bool {
        (0.0..=self.span()).contains(&x)
    }

    /// The element under x (its pseudo-modes 2e … 2e + 3) and its Hermite rows N, N', N''.
    pub(crate) fn element(&self, x: f64) -> (usize, [[f64; 4]; 3]) {
        self.track.weights(x)
    }

    /// The four free indices (None where fixed) of the element under x, and its Hermite rows.
    fn element_at(&self, x: f64) -> ([Option<usize>; 4], [[f64; 4]; 3]) {
        let (e, rows) = self.track.weights(x);
        (std::array::from_fn(|c| self.index[2 * e + c]), rows)
    }

    /// The rail under a contact at x moving at `speed` (u, total du/dt and d²u/dt²) from the
    /// displacements, velocities and accelerations; zero where the rail is the ground's
    /// ([`crate::beam::rail_on_span`]).
    pub(crate) fn rail(&self, x: f64, speed: f64, [u, v, a]: [&[f64]; 3]) -> [f64; 3] {
        if !crate::beam::rail_on_span(x, self.span()) {
            return [0.0; 3];
        }
        let (dofs, [h0, h1, h2]) = self.element_at(x);
        let at =
            |w: &[f64], row: &[f64; 4]| -> f64 { dofs.iter().zip(row).filter_map(|(d, r)| d.map(|i| w[i] * r)).sum() };
        let s = speed;
        [at(u, &h0), at(v, &h0) + s * at(u, &h1), at(a, &h0) + 2.0 * s * at(v, &h1) + s * s * at(u, &h2)]
    }

    /// Adds the consistent nodal loads of a downward force `f` at x on the track to `rhs`.
    pub(crate) fn add_load(&self, x: f64, f: f64, rhs: &mut [f64]) {
        self.track.for_each(x, |j, phi, _, _| {
            if let Some(i) = self.index[j] {
                rhs[i] -= f * phi;
            }
        });
    }

    /// The displacement of the track at x.
    fn displacement(&self, x: f64, u: &[f64]) -> f64 {
        let mut w = 0.0;
        self.track.for_each(x, |j, phi, _, _| {
            if let Some(i) = self.index[j] {
                w += u[i] * phi;
            }
        });
        w
    }

    /// The track's displacement at `points` every step from t = 0 (at rest) to `end`, as
    /// `forces` pass (each acts while 0 ≤ x ≤ span).
    pub fn passage(
        &self,
        forces: &MovingForces,
        method: Hht,
        end: f64,
        points: &[f64],
    ) -> Result<Vec<Vec<f64>>, String> {
        let Hht { alpha, rayleigh: [a_m, a_k], step: h } = method;
        let steps = end / h;
        if !((-1.0 / 3.0..=0.0).contains(&alpha) && h > 0.0 && end > 0.0 && a_m >= 0.0 && a_k >= 0.0)
            || !(steps.is_finite() && steps <= 1e8)
        {
            return Err(format!(
                "HHT needs α in [−1/3, 0], a positive step and end (at most 1e8 steps), Rayleigh ≥ 0: {method:?}, end {end}"
            ));
        }
        if forces.offsets.len() != forces.forces.len()
            || forces.offsets.iter().chain(&forces.forces).any(|v| !v.is_finite())
        {
            return Err("the moving forces need one finite offset for each finite force".into());
        }
        if forces.offsets.iter().any(|o| *o < 0.0) {
            return Err("the moving forces start at rest off the span: offsets must not be negative".into());
        }
        let (beta, gamma) = ((1.0 - alpha).powi(2) / 4.0, 0.5 - alpha);
        let n = self.n;
        // S = M + (1 + α)(γ h C + β h² K) = (1 + (1 + α) γ h a_M) M + (1 + α)(γ h a_K + β h²) K.
        let (sm, sk) = (1.0 + (1.0 + alpha) * gamma * h * a_m, (1.0 + alpha) * (gamma * h * a_k + beta * h * h));
        let triplets: Vec<Triplet<usize, usize, f64>> = self
            .m
            .iter()
            .map(|&(r, c, v)| Triplet::new(r, c, sm * v))
            .chain(self.k.iter().map(|&(r, c, v)| Triplet::new(r, c, sk * v)))
            .collect();
        let s = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets).map_err(|e| format!("{e:?}"))?;
        let llt = s.sp_cholesky(Side::Lower).map_err(|_| "the effective matrix is not positive definite")?;
        let (k, m) = (&self.k_rows, &self.m_rows);
        let span = self.span();
        let loads = |t: f64, out: &mut Vec<f64>| {
            out.iter_mut().for_each(|v| *v = 0.0);
            for (offset, f) in forces.offsets.iter().zip(&forces.forces) {
                let x = forces.speed * t - offset;
                if (0.0..=span).contains(&x) {
                    self.add_load(x, *f, out);
                }
            }
        };
        let (mut u, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let (mut f0, mut f1) = (vec![0.0; n], vec![0.0; n]);
        let (mut ku, mut mv, mut kv, mut rhs) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], Mat::<f64>::zeros(n, 1));
        loads(0.0, &mut f0);
        let steps = steps.round() as usize;
        let mut out: Vec<Vec<f64>> = points.iter().map(|&x| vec![self.displacement(x, &u)]).collect();
        for step in 1..=steps {
            loads(step as f64 * h, &mut f1);
            // −α (C v₀ + K u₀) enters with a minus: rhs = (1+α)F₁ − αF₀ − (1+α)(C ṽ + K ũ) + α(C v₀ + K u₀).
            let tilde_u: Vec<f64> = (0..n).map(|i| u[i] + h * v[i] + h * h * (0.5 - beta) * a[i]).collect();
            let tilde_v: Vec<f64> = (0..n).map(|i| v[i] + h * (1.0 - gamma) * a[i]).collect();
            let combined_u: Vec<f64> = (0..n).map(|i| (1.0 + alpha) * tilde_u[i] - alpha * u[i]).collect();
            let combined_v: Vec<f64> = (0..n).map(|i| (1.0 + alpha) * tilde_v[i] - alpha * v[i]).collect();
            k.apply(&combined_u, &mut ku);
            m.apply(&combined_v, &mut mv);
            k.apply(&combined_v, &mut kv);
            for i in 0..n {
                rhs[(i, 0)] = (1.0 + alpha) * f1[i] - alpha * f0[i] - ku[i] - a_m * mv[i] - a_k * kv[i];
            }
            llt.solve_in_place(rhs.as_mut());
            for i in 0..n {
                a[i] = rhs[(i, 0)];
                u[i] = tilde_u[i] + beta * h * h * a[i];
                v[i] = tilde_v[i] + gamma * h * a[i];
            }
            if u.iter().any(|x| !x.is_finite()) {
                return Err(format!("the state is no longer finite at step {step}"));
            }
            std::mem::swap(&mut f0, &mut f1);
            for (series, &x) in out.iter_mut().zip(points) {
                series.push(self.displacement(x, &u));
            }
        }
        Ok(out)
    }
}
