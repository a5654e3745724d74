//! The Bridge FMU's second method (`integrator = "hht"`): HHT-α on a finite-element bridge's full
//! system ([`crate::hht`]'s equations), one communication step at a time.
//!
//! The step from t₀ to t₁ = t₀ + h needs the loads at t₁, which are the inputs at the next
//! communication point: the step is held open until then. With a₁ = S⁻¹ (r + c N F) (S the effective
//! matrix, r what the state at t₀ gives, N the loads' Hermite weights, c = 1 + α), the end state is
//! affine in the loads, and so are the rails under the contacts: u = u_free + G F (and v, a), as for
//! the modal superposition's accelerations ([`crate::rails`]), but with the displacements and
//! velocities fed through as well. The step closes (is committed) when the next one starts, with
//! the loads then set. Before the first step the point is t₀ itself: M a₀ = N F − C v₀ − K u₀.
//!
//! G_ij = N_iᵀ S⁻¹ N_j needs S⁻¹ only on the track's degrees of freedom: that table is solved once
//! per step length, and G then costs 16 products an entry (as the modal track's flexibility does).

use std::sync::Arc;

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, SymbolicSparseColMat, Triplet};
use faer::{Mat, Side};
use serde::{Deserialize, Serialize};

use crate::beam::ContactLoad;
use crate::hht::FullSystem;
use crate::track::dot;

/// Effective matrices kept for this many step lengths (a master's last step is often shorter).
const KEPT_FACTORS: usize = 4;

/// HHT-α on the full system, its pending step affine in the loads at the step's end.
#[derive(Clone, Serialize, Deserialize)]
pub struct DirectBridge {
    /// The system (the configuration's; not saved with the state).
    #[serde(skip)]
    system: Option<Arc<FullSystem>>,
    alpha: f64,
    rayleigh: [f64; 2],
    /// The state at the pending step's start: displacements, velocities, accelerations, nodal loads.
    u: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    f: Vec<f64>,
    /// The pending step's length, s (0 before the first step).
    h: f64,
    #[serde(skip)]
    work: Work,
}

/// What a pending step and the contacts' positions give, recomputed when they change.
#[derive(Clone, Default)]
struct Work {
    /// The effective matrices' common sparsity pattern, made once.
    pattern: Option<Arc<Pattern>>,
    /// The factors of the last step lengths used, by the length's bits, the most recent last.
    factors: Vec<(u64, Arc<Factor>)>,
    /// ũ, ṽ and the end accelerations without loads, valid for one pending step.
    predicted: Option<[Vec<f64>; 3]>,
    /// The outputs' split, valid for one point and the contacts' positions and speeds.
    response: Option<Response>,
}

/// The sparsity pattern every effective matrix M + c₁ M + c₂ K shares (the union of M's and K's),
/// its symbolic Cholesky factorisation, and M's and K's values on it.
struct Pattern {
    symbolic: SymbolicSparseColMat<usize>,
    llt: SymbolicLlt<usize>,
    m: Vec<f64>,
    k: Vec<f64>,
}

impl Pattern {
    fn of(s: &FullSystem) -> Result<Self, String> {
        // M's and K's entries on the union of their patterns: each with the other's as zeros.
        let on_union = |a: &[(usize, usize, f64)], b: &[(usize, usize, f64)]| {
            let triplets: Vec<Triplet<usize, usize, f64>> = (a.iter().map(|&(r, c, v)| Triplet::new(r, c, v)))
                .chain(b.iter().map(|&(r, c, _)| Triplet::new(r, c, 0.0)))
                .collect();
            SparseColMat::<usize, f64>::try_new_from_triplets(s.n, s.n, &triplets).map_err(|e| format!("{e:?}"))
        };
        let (m, k) = (on_union(&s.m, &s.k)?, on_union(&s.k, &s.m)?);
        let llt = SymbolicLlt::try_new(m.symbolic(), Side::Lower).map_err(|e| format!("{e:?}"))?;
        Ok(Pattern {
            symbolic: m.symbolic().to_owned().map_err(|e| format!("{e:?}"))?,
            llt,
            m: m.val().to_vec(),
            k: k.val().to_vec(),
        })
    }
}

/// The effective matrix of one step length, factorised, and its inverse on the track's degrees of
/// freedom: column q (the track's pseudo-mode q, zero where it is fixed) solved when first asked
/// for, so that a step length used once (a step cut at a wheel's entry) solves only the columns
/// under the loads.
struct Factor {
    /// S = L Lᵀ.
    llt: Llt<usize, f64>,
    /// Column q of S⁻¹ at the track's pseudo-modes.
    columns: Vec<std::sync::OnceLock<Vec<f64>>>,
}

impl Factor {
    /// Solves the columns `wanted` not solved yet, all in one solve with as many right-hand sides.
    fn prepare(&self, s: &FullSystem, wanted: impl Iterator<Item = usize>) {
        let mut missing: Vec<usize> = wanted.filter(|&q| self.columns[q].get().is_none()).collect();
        missing.sort_unstable();
        missing.dedup();
        let mut units = Mat::<f64>::zeros(s.n, missing.len());
        for (j, &q) in missing.iter().enumerate() {
            if let Some(i) = s.index[q] {
                units[(i, j)] = 1.0;
            }
        }
        self.llt.solve_in_place(units.as_mut());
        for (j, &q) in missing.iter().enumerate() {
            let column = s.index.iter().map(|r| match (r, s.index[q]) {
                (Some(r), Some(_)) => units[(*r, j)],
                _ => 0.0,
            });
            let _ = self.columns[q].set(column.collect());
        }
    }

    /// S⁻¹ at the track's pseudo-modes for a unit load at pseudo-mode q.
    fn column(&self, s: &FullSystem, q: usize) -> &[f64] {
        self.columns[q].get_or_init(|| match s.index[q] {
            None => vec![0.0; s.index.len()],
            Some(i) => {
                let mut unit = Mat::<f64>::zeros(s.n, 1);
                unit[(i, 0)] = 1.0;
                self.llt.solve_in_place(unit.as_mut());
                s.index.iter().map(|r| r.map_or(0.0, |r| unit[(r, 0)])).collect()
            }
        })
    }
}

/// The outputs as free part plus gain, in the Bridge FMU's order: per contact u, v, a, then
/// midspan.u, quarter.u, midspan.a.
#[derive(Clone, Debug, Default)]
pub struct Response {
    /// The contacts (the gain's columns).
    pub contacts: usize,
    /// Without loads.
    pub free: Vec<f64>,
    /// Row-major, one row per output, one column per contact (m, m/s, m/s² per N).
    pub gain: Vec<f64>,
}

impl Response {
    /// Output k under the loads `f` (one per contact, N, downward).
    pub fn value(&self, k: usize, f: &[f64]) -> f64 {
        self.free[k] + self.gain_times(k, f)
    }

    /// Row k of the gain times `f` (one per contact; missing ones count as 0).
    pub fn gain_times(&self, k: usize, f: &[f64]) -> f64 {
        let n = self.contacts;
        self.gain[k * n..(k + 1) * n].iter().zip(f).map(|(g, f)| g * f).sum()
    }
}

impl DirectBridge {
    /// At rest, undeformed, on `system`, with α ∈ [−1/3, 0] and C = a_M M + a_K K.
    pub fn new(system: Arc<FullSystem>, alpha: f64, rayleigh: [f64; 2]) -> Result<Self, String> {
        if !(-1.0 / 3.0..=0.0).contains(&alpha) || rayleigh.iter().any(|c| !(*c >= 0.0 && c.is_finite())) {
            return Err(format!("HHT needs α in [−1/3, 0] and Rayleigh coefficients ≥ 0, got α {alpha}, {rayleigh:?}"));
        }
        let n = system.n;
        Ok(DirectBridge {
            system: Some(system),
            alpha,
            rayleigh,
            u: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            f: vec![0.0; n],
            h: 0.0,
            work: Work::default(),
        })
    }

    /// Without a system: for the variable table only (never stepped).
    pub fn describing() -> Self {
        DirectBridge {
            system: None,
            alpha: 0.0,
            rayleigh: [0.0; 2],
            u: vec![],
            v: vec![],
            a: vec![],
            f: vec![],
            h: 0.0,
            work: Work::default(),
        }
    }

    fn system(&self) -> Result<&FullSystem, String> {
        self.system
            .as_deref()
            .ok_or_else(|| "this HHT bridge has no system (a description's or an unrestored state)".into())
    }

    fn shared_system(&self) -> Result<Arc<FullSystem>, String> {
        self.system
            .clone()
            .ok_or_else(|| "this HHT bridge has no system (a description's or an unrestored state)".into())
    }

    /// β and γ of α.
    fn newmark(&self) -> (f64, f64) {
        ((1.0 - self.alpha).powi(2) / 4.0, 0.5 - self.alpha)
    }

    /// The loads' coefficient c in S a₁ = r + c N F.
    fn load_factor(&self) -> f64 {
        if self.h > 0.0 { 1.0 + self.alpha } else { 1.0 }
    }

    /// The factorised S = M + (1 + α)(γ h C + β h² K) of the pending step (M before the first).
    fn factor(&mut self) -> Result<Arc<Factor>, String> {
        let key = self.h.to_bits();
        if let Some(at) = self.work.factors.iter().position(|(k, _)| *k == key) {
            // The most recently used last: the regular step's factor outlives the cut steps'.
            let used = self.work.factors.remove(at);
            self.work.factors.push(used.clone());
            return Ok(used.1);
        }
        let (beta, gamma) = self.newmark();
        let ([a_m, a_k], h, c) = (self.rayleigh, self.h, 1.0 + self.alpha);
        let (sm, sk) =
            if h > 0.0 { (1.0 + c * gamma * h * a_m, c * (gamma * h * a_k + beta * h * h)) } else { (1.0, 0.0) };
        let pattern = match &self.work.pattern {
            Some(p) => p.clone(),
            None => {
                let p = Arc::new(Pattern::of(self.system()?)?);
                self.work.pattern = Some(p.clone());
                p
            }
        };
        let values = pattern.m.iter().zip(&pattern.k).map(|(m, k)| sm * m + sk * k).collect();
        let matrix = SparseColMat::<usize, f64>::new(pattern.symbolic.clone(), values);
        let llt = Llt::try_new_with_symbolic(pattern.llt.clone(), matrix.as_ref(), Side::Lower)
            .map_err(|_| format!("HHT's effective matrix for the step {h} s is not positive definite"))?;
        let columns = (0..self.system()?.index.len()).map(|_| std::sync::OnceLock::new()).collect();
        let factor = Arc::new(Factor { llt, columns });
        if self.work.factors.len() == KEPT_FACTORS {
            self.work.factors.remove(0);
        }
        self.work.factors.push((key, factor.clone()));
        Ok(factor)
    }

    /// ũ, ṽ and the accelerations at the pending step's end without loads.
    fn predict(&mut self) -> Result<(), String> {
        if self.work.predicted.is_some() {
            return Ok(());
        }
        let llt = self.factor()?;
        let (beta, gamma) = self.newmark();
        let (h, alpha, [a_m, a_k]) = (self.h, self.alpha, self.rayleigh);
        let s = self.system()?;
        let n = s.n;
        let (k, m) = (&s.k_rows, &s.m_rows);
        let tilde_u: Vec<f64> = (0..n).map(|i| self.u[i] + h * self.v[i] + h * h * (0.5 - beta) * self.a[i]).collect();
        let tilde_v: Vec<f64> = (0..n).map(|i| self.v[i] + h * (1.0 - gamma) * self.a[i]).collect();
        // r = −α F₀ − (1 + α)(C ṽ + K ũ) + α (C v₀ + K u₀); before the first step r = −(C v₀ + K u₀).
        let (w_tilde, w_start) = if h > 0.0 { (1.0 + alpha, -alpha) } else { (1.0, 0.0) };
        let combined_u: Vec<f64> = (0..n).map(|i| w_tilde * tilde_u[i] + w_start * self.u[i]).collect();
        let combined_v: Vec<f64> = (0..n).map(|i| w_tilde * tilde_v[i] + w_start * self.v[i]).collect();
        // K ũ + a_K K ṽ in one product: K (ũ + a_K ṽ).
        let stiffness_part: Vec<f64> = (0..n).map(|i| combined_u[i] + a_k * combined_v[i]).collect();
        let (mut k_part, mut mv) = (vec![0.0; n], vec![0.0; n]);
        k.apply(&stiffness_part, &mut k_part);
        m.apply(&combined_v, &mut mv);
        let mut rhs = Mat::<f64>::from_fn(n, 1, |i, _| w_start * self.f[i] - k_part[i] - a_m * mv[i]);
        llt.llt.solve_in_place(rhs.as_mut());
        let free_a = (0..n).map(|i| rhs[(i, 0)]).collect();
        self.work.predicted = Some([tilde_u, tilde_v, free_a]);
        Ok(())
    }

    /// The outputs' free part and gain for contacts at their positions and speeds (loads ignored)
    /// and the section outputs `sections` (place, and 0 for the displacement or 2 for the
    /// acceleration); computed once per point and positions.
    pub fn response(&mut self, contacts: &[ContactLoad], sections: &[(f64, usize)]) -> Result<&Response, String> {
        if self.work.response.is_none() {
            self.predict()?;
            let factor = self.factor()?;
            let (c, count) = (self.load_factor(), contacts.len());
            let (beta, gamma) = self.newmark();
            let h = self.h;
            let s = self.system()?;
            let Some([tilde_u, tilde_v, free_a]) = &self.work.predicted else { unreachable!("predicted above") };
            // The displacement and velocity per unit end acceleration (none before the first step).
            let (du, dv) = if h > 0.0 { (beta * h * h, gamma * h) } else { (0.0, 0.0) };
            let (free_u, free_v): (Vec<f64>, Vec<f64>) =
                (0..s.n).map(|i| (tilde_u[i] + du * free_a[i], tilde_v[i] + dv * free_a[i])).unzip();
            // The loads' elements and weights: −c N_j (a downward load), none off the span.
            let columns: Vec<Option<(usize, [f64; 4])>> = contacts
                .iter()
                .map(|l| s.loads(l.x).then(|| s.element(l.x)).map(|(e, [h0, _, _])| (e, h0.map(|w| -c * w))))
                .collect();
            factor.prepare(s, columns.iter().flatten().flat_map(|(f, _)| 2 * f..2 * f + 4));
            let gains = |x: f64, speed: f64| -> Vec<[f64; 3]> {
                let (e, rows) = s.element(x);
                columns
                    .iter()
                    .map(|column| {
                        let Some((f, load)) = column else { return [0.0; 3] };
                        // The end acceleration at the reading element's four degrees of freedom.
                        let loaded: [&[f64]; 4] = std::array::from_fn(|b| factor.column(s, 2 * f + b));
                        let y: [f64; 4] =
                            std::array::from_fn(|a| loaded.iter().zip(load).map(|(t, w)| t[2 * e + a] * w).sum());
                        let [n0, n1, n2] = rows.map(|r| r.iter().zip(&y).map(|(w, y)| w * y).sum::<f64>());
                        [du * n0, dv * n0 + speed * du * n1, n0 + 2.0 * speed * dv * n1 + speed * speed * du * n2]
                    })
                    .collect()
            };
            let rows = 3 * count + sections.len();
            let mut response =
                Response { contacts: count, free: Vec::with_capacity(rows), gain: Vec::with_capacity(rows * count) };
            for contact in contacts {
                response.free.extend(s.rail(contact.x, contact.speed, [&free_u, &free_v, free_a]));
                let on = crate::beam::rail_on_span(contact.x, s.span());
                let g = if on { gains(contact.x, contact.speed) } else { vec![[0.0; 3]; count] };
                for r in 0..3 {
                    response.gain.extend(g.iter().map(|g| g[r]));
                }
            }
            for &(x, r) in sections {
                response.free.push(s.rail(x, 0.0, [&free_u, &free_v, free_a])[r]);
                response.gain.extend(gains(x, 0.0).iter().map(|g| g[r]));
            }
            self.work.response = Some(response);
        }
        Ok(self.work.response.as_ref().unwrap_or_else(|| unreachable!("computed above")))
    }

    /// Forgets the response (a contact's position or speed changed).
    pub fn moved(&mut self) {
        self.work.response = None;
    }

    /// The pending step's end state (u, v, a) and nodal loads under the loads now set on `contacts`.
    fn end_state(&mut self, contacts: &[ContactLoad]) -> Result<([Vec<f64>; 3], Vec<f64>), String> {
        self.predict()?;
        let llt = self.factor()?;
        let c = self.load_factor();
        let s = self.shared_system()?;
        let mut loads = vec![0.0; s.n];
        for contact in contacts.iter().filter(|l| s.loads(l.x)) {
            s.add_load(contact.x, contact.force[0], &mut loads);
        }
        let mut rhs = Mat::<f64>::from_fn(s.n, 1, |i, _| c * loads[i]);
        llt.llt.solve_in_place(rhs.as_mut());
        let (beta, gamma) = self.newmark();
        let (du, dv) = if self.h > 0.0 { (beta * self.h * self.h, gamma * self.h) } else { (0.0, 0.0) };
        let Some([mut u, mut v, mut a]) = self.work.predicted.clone() else { unreachable!("predicted above") };
        for i in 0..s.n {
            a[i] += rhs[(i, 0)];
            u[i] += du * a[i];
            v[i] += dv * a[i];
        }
        Ok(([u, v, a], loads))
    }

    /// Closes the pending step with the loads now set on `contacts`, and opens one of length `h`.
    pub fn step(&mut self, contacts: &[ContactLoad], h: f64) -> Result<(), String> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(format!("HHT needs a positive finite step, got {h}"));
        }
        let ([u, v, a], loads) = self.end_state(contacts)?;
        // Committed only when finite: a failed step leaves the state and the open step as they were.
        if u.iter().chain(&v).chain(&a).any(|x| !x.is_finite()) {
            return Err("HHT's state is no longer finite".into());
        }
        (self.u, self.v, self.a, self.f) = (u, v, a, loads);
        self.work.predicted = None;
        self.h = h;
        self.work.response = None;
        Ok(())
    }

    /// The kinetic and strain energy ½ vᵀ M v + ½ uᵀ K u, J, at the pending step's end under the
    /// loads now set on `contacts` (one solve with the effective matrix).
    pub fn energy(&mut self, contacts: &[ContactLoad]) -> Result<f64, String> {
        let ([u, v, _], _) = self.end_state(contacts)?;
        let (ku, mv) = self.stiffness_and_mass_times(&u, &v)?;
        Ok(0.5 * (dot(&u, &ku) + dot(&v, &mv)))
    }

    /// The energy's derivative along load changes `seed` (one per contact, N): with δa = S⁻¹ c N δF,
    /// δE = uᵀK (β h² δa) + vᵀM (γ h δa) (before the first step the state does not move).
    pub fn energy_derivative(&mut self, contacts: &[ContactLoad], seed: &[f64]) -> Result<f64, String> {
        let ([u, v, _], _) = self.end_state(contacts)?;
        let (ku, mv) = self.stiffness_and_mass_times(&u, &v)?;
        let llt = self.factor()?;
        let c = self.load_factor();
        let s = self.shared_system()?;
        let mut loads = vec![0.0; s.n];
        for (contact, ds) in contacts.iter().zip(seed).filter(|(l, _)| s.loads(l.x)) {
            s.add_load(contact.x, *ds, &mut loads);
        }
        let mut da = Mat::<f64>::from_fn(s.n, 1, |i, _| c * loads[i]);
        llt.llt.solve_in_place(da.as_mut());
        let (beta, gamma) = self.newmark();
        let (du, dv) = if self.h > 0.0 { (beta * self.h * self.h, gamma * self.h) } else { (0.0, 0.0) };
        Ok((0..s.n).map(|i| (du * ku[i] + dv * mv[i]) * da[(i, 0)]).sum())
    }

    /// K u and M v.
    fn stiffness_and_mass_times(&self, u: &[f64], v: &[f64]) -> Result<(Vec<f64>, Vec<f64>), String> {
        let s = self.system()?;
        let (mut ku, mut mv) = (vec![0.0; s.n], vec![0.0; s.n]);
        s.k_rows.apply(u, &mut ku);
        s.m_rows.apply(v, &mut mv);
        Ok((ku, mv))
    }

    /// Keeps the configuration's system and parameters in a restored state.
    pub fn keep_configuration(&self, restored: &mut Self) {
        restored.system = self.system.clone();
        restored.alpha = self.alpha;
        restored.rayleigh = self.rayleigh;
    }

    /// Why a saved state does not fit this bridge, if it does not.
    pub fn fits(&self, saved: &Self) -> Result<(), String> {
        let n = self.system()?.n;
        for (what, v) in
            [("displacements", &saved.u), ("velocities", &saved.v), ("accelerations", &saved.a), ("loads", &saved.f)]
        {
            if v.len() != n {
                return Err(format!("it has {} HHT {what}, this bridge {n}", v.len()));
            }
        }
        if saved.u.iter().chain(&saved.v).chain(&saved.a).chain(&saved.f).chain([&saved.h]).any(|x| !x.is_finite())
            || saved.h < 0.0
        {
            return Err("a value of its HHT state is not a finite number".into());
        }
        Ok(())
    }
}
