//! The simply supported Euler–Bernoulli beam by modal superposition (thesis App. D.3, eqs. D.11–D.14,
//! D.20), loaded by contacts moving along it. Plain Rust: no FFI.
//!
//! Over a step each contact moves at constant speed, x(τ) = x₀ + ẋ τ, and carries a force
//! F(τ) = F₀ + F₁ τ + F₂ τ² (downward positive). A contact loads the beam only while 0 ≤ x ≤ L; the
//! step is split at the exact times a contact enters or leaves. Within each part the modal force
//! Q_n(τ) = −Σ F(τ) sin(β_n x(τ)) is expanded to degree 5 in τ and each mode is advanced exactly
//! ([`crate::modal_step`]), so the only approximation is the truncation O((β_n ẋ h)⁶).
//!
//! The same modal superposition serves a finite-element bridge: its mass-normalised modes along the
//! track ([`TrackModes`]) take the place of the sines, with modal mass 1.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::modal_step::{FORCE_TERMS, ModeStep};
use crate::track::TrackModes;
use crate::wheelset_scratch::{InstantScratch, StepScratch};

/// A contact over one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactLoad {
    /// Position at the start of the step, m.
    pub x: f64,
    /// Speed, m/s.
    pub speed: f64,
    /// Force coefficients (F₀, F₁, F₂) of F(τ) = F₀ + F₁ τ + F₂ τ², N, downward positive.
    pub force: [f64; 3],
    /// Unsprung mass that rides on the rail at this contact, kg: its inertia m ẅ adds to the load
    /// (the wheelsets on the bridge side of the partition, [`crate::wheelsets`]).
    pub unsprung_mass: f64,
}

/// The rail under a contact: displacement and its total first and second time derivatives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rail {
    /// w(x, t), m.
    pub u: f64,
    /// dw/dt = ∂w/∂t + ẋ ∂w/∂x, m/s.
    pub v: f64,
    /// d²w/dt² = ∂²w/∂t² + 2ẋ ∂²w/∂x∂t + ẋ² ∂²w/∂x², m/s².
    pub a: f64,
}

/// Scratch space of [`ModalBeam::rails_and_acceleration`]: mode shapes per contact, generalised
/// forces and modal accelerations.
#[derive(Clone, Debug, Default)]
pub struct RailScratch {
    shapes: Vec<[f64; 3]>,
    force: Vec<f64>,
    qdd: Vec<f64>,
    instant: InstantScratch,
}

/// Whether the rail under a contact at x (moving toward larger x) on a span of `length` is the
/// span's, as the limit from before: a contact at a support, within rounding (1e-13 L), is still on
/// its old side, off the span at the left one and on it at the right one, so that a master that
/// stops at a wheel's entry or exit reads the rail the wheel ran on until then.
pub fn rail_on_span(x: f64, length: f64) -> bool {
    let tolerance = 1e-13 * length;
    x > tolerance && x <= length + tolerance
}

/// The beam and its modal state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModalBeam {
    /// Span L, m.
    pub length: f64,
    /// EI, N m².
    pub bending_stiffness: f64,
    /// Mass per length, kg/m.
    pub mass_per_length: f64,
    /// Modal damping ratio.
    pub damping_ratio: f64,
    /// Rayleigh damping C = a_M M + a_K K instead of one ratio: [a_M (1/s), a_K (s)], ζ_n = a_M / 2ω_n
    /// + a_K ω_n / 2 (Chopra §11.4).
    #[serde(default)]
    pub rayleigh: Option<[f64; 2]>,
    /// Modal coordinates q_n.
    pub q: Vec<f64>,
    /// Their rates q̇_n.
    pub qd: Vec<f64>,
    /// The mode shapes along the track of a finite-element bridge (none: the beam's sines). Not
    /// serialized: they follow from the configuration, and an instance keeps its own.
    #[serde(skip)]
    pub track: Option<Arc<TrackModes>>,
}

/// Exact steps of each mode for the last full step length.
#[derive(Clone, Debug, Default)]
pub struct StepCache {
    pub(crate) h: f64,
    parameters: [f64; 6],
    pub(crate) steps: Vec<ModeStep>,
    /// The steps of h/2, for the wheelsets' collocation, and the h they belong to.
    pub(crate) half_steps: Vec<ModeStep>,
    pub(crate) half_for: Option<f64>,
    /// Scratch space: the cut times of a step, and the wheelsets' collocation.
    pub(crate) cuts: Vec<f64>,
    pub(crate) wheelsets: StepScratch,
    /// Forcing coefficients per mode (scratch).
    pub(crate) coefficients: Vec<[f64; FORCE_TERMS]>,
    /// The last other step size's steps and half steps (a step cut short at a discontinuity), so
    /// that the regular ones are not rebuilt after it, and whether the last step used them.
    pub(crate) odd: Option<(f64, Vec<ModeStep>, Vec<ModeStep>, bool)>,
}

/// Whether step size `b` is step size `a` up to rounding, so that a mode reuses the exact step it
/// made for `a`: 1e-12 relative, plus the rounding of a master's t_{k+1} − t_k at time `time` (8 ulp
/// of t), which grows with t.
pub fn same_step(a: f64, b: f64, time: f64) -> bool {
    let size = a.abs().max(b.abs());
    (a - b).abs() <= 1e-12 * size + 8.0 * f64::EPSILON * (time.abs() + size)
}

/// The largest phase β_N v h_part of the highest mode over one part of a step: the degree-5 expansion
/// of a moving force is then in error by at most 1/720 of it, and in the deflection by far less
/// (1e-7 of the midspan peak measured at 0.9, `structure/tests/moving_force.rs`).
pub const MAX_PHASE_PER_PART: f64 = 1.0;

/// The most parts one step is cut into.
pub const MAX_PARTS: f64 = 1e6;

impl StepCache {
    /// Puts back the steps [`ModalBeam::cached_steps`] took out for a step of length h.
    pub(crate) fn put_back(&mut self, h: f64, time: f64, steps: Vec<ModeStep>) {
        match self.odd.as_mut() {
            Some((ho, odd, _, _)) if !same_step(self.h, h, time) && same_step(*ho, h, time) => *odd = steps,
            _ => self.steps = steps,
        }
    }

    /// The half steps for a step of length h, if kept: (regular or odd slot).
    pub(crate) fn take_halves(&mut self, h: f64, time: f64) -> Option<Vec<ModeStep>> {
        if same_step(self.h, h, time) && self.half_for == Some(self.h) {
            return Some(std::mem::take(&mut self.half_steps));
        }
        match self.odd.as_mut() {
            Some((ho, _, half, _)) if same_step(*ho, h, time) && !half.is_empty() => Some(std::mem::take(half)),
            _ => None,
        }
    }

    /// Puts back half steps for a step of length h.
    pub(crate) fn put_back_halves(&mut self, h: f64, time: f64, half: Vec<ModeStep>) {
        match self.odd.as_mut() {
            Some((ho, _, odd_half, _)) if !same_step(self.h, h, time) && same_step(*ho, h, time) => *odd_half = half,
            _ => {
                self.half_steps = half;
                self.half_for = Some(self.h);
            }
        }
    }
}

impl ModalBeam {
    /// An unloaded beam with `modes` modes.
    pub fn new(length: f64, bending_stiffness: f64, mass_per_length: f64, damping_ratio: f64, modes: usize) -> Self {
        ModalBeam {
            length,
            bending_stiffness,
            mass_per_length,
            damping_ratio,
            rayleigh: None,
            q: vec![0.0; modes],
            qd: vec![0.0; modes],
            track: None,
        }
    }

    /// An unloaded finite-element bridge of the given track modes, with one modal damping ratio.
    pub fn on_track(track: Arc<TrackModes>, damping_ratio: f64) -> Self {
        let modes = track.modes();
        ModalBeam {
            length: track.span(),
            bending_stiffness: 0.0,
            mass_per_length: 0.0,
            damping_ratio,
            rayleigh: None,
            q: vec![0.0; modes],
            qd: vec![0.0; modes],
            track: Some(track),
        }
    }

    /// Modes kept.
    pub fn modes(&self) -> usize {
        self.q.len()
    }

    /// β_1 = π/L (eq. D.13).
    pub(crate) fn beta1(&self) -> f64 {
        std::f64::consts::PI / self.length
    }

    /// ω_n = (nπ/L)² √(EI/m) (eq. D.11), n from 1; a finite-element bridge's own.
    pub fn circular_frequency(&self, n: usize) -> f64 {
        match &self.track {
            Some(track) => track.omega(n - 1),
            None => (n as f64 * self.beta1()).powi(2) * (self.bending_stiffness / self.mass_per_length).sqrt(),
        }
    }

    /// m L / 2 (eq. D.20); 1 for mass-normalised finite-element modes.
    pub fn modal_mass(&self) -> f64 {
        match &self.track {
            Some(_) => 1.0,
            None => self.mass_per_length * self.length / 2.0,
        }
    }

    /// The largest wavenumber of a kept mode along the track, rad/m: N π / L for the beam.
    fn max_wavenumber(&self) -> f64 {
        match &self.track {
            Some(track) => track.wavenumber(),
            None => self.beta1() * self.modes() as f64,
        }
    }

    /// Whether x is on the span.
    pub fn on_span(&self, x: f64) -> bool {
        (0.0..=self.length).contains(&x)
    }

    /// Whether the rail under a contact at x is the span's ([`rail_on_span`]).
    pub fn rail_on_span(&self, x: f64) -> bool {
        rail_on_span(x, self.length)
    }

    fn parameters(&self) -> [f64; 6] {
        // (Negative coefficients, never valid ones, stand for "none".)
        let [a_m, a_k] = self.rayleigh.unwrap_or([-1.0; 2]);
        [self.length, self.bending_stiffness, self.mass_per_length, self.damping_ratio, a_m, a_k]
    }

    /// Mode n's (from 1) damping ratio: an imported mode's own, else the one ratio, or Rayleigh's.
    pub fn damping(&self, n: usize) -> f64 {
        if let Some(own) = self.track.as_ref().and_then(|t| t.damping(n - 1)) {
            return own;
        }
        match self.rayleigh {
            Some([a_m, a_k]) => {
                let w = self.circular_frequency(n);
                a_m / (2.0 * w) + a_k * w / 2.0
            }
            None => self.damping_ratio,
        }
    }

    /// 2 ζ_n ω_n of mode n (from 1), 1/s.
    pub(crate) fn two_zeta_omega(&self, n: usize) -> f64 {
        2.0 * self.damping(n) * self.circular_frequency(n)
    }

    pub(crate) fn mode_steps(&self, h: f64) -> Vec<ModeStep> {
        (1..=self.modes()).map(|n| ModeStep::new(self.circular_frequency(n), self.damping(n), h)).collect()
    }

    /// Advances the beam by `h` under the contacts, from time `time` (for recognising a step size
    /// that differs from the last only by the rounding of a master's t_{k+1} − t_k); refuses a step
    /// that would need more than [`MAX_PARTS`] parts, and leaves the beam as it was.
    pub fn advance(
        &mut self,
        time: f64,
        h: f64,
        contacts: &[ContactLoad],
        cache: &mut StepCache,
    ) -> Result<(), String> {
        let parts = self.subdivisions(h, contacts)?;
        if contacts.iter().any(|c| c.unsprung_mass > 0.0) {
            self.advance_with_wheelsets(time, h, parts, contacts, cache);
            return Ok(());
        }
        let mut cuts = std::mem::take(&mut cache.cuts);
        let uniform = self.cuts_into(h, parts, contacts, &mut cuts);
        let mut coefficients = std::mem::take(&mut cache.coefficients);
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            // Parts of the uniform length reuse their steps; parts an entry or exit cuts get their own.
            if same_step(uniform, b - a, time + a) {
                let steps = self.cached_steps(time + a, uniform, cache);
                self.advance_part(a, b, contacts, &steps, &mut coefficients);
                cache.put_back(uniform, time + a, steps);
            } else {
                let steps = self.mode_steps(b - a);
                self.advance_part(a, b, contacts, &steps, &mut coefficients);
            }
        }
        cache.coefficients = coefficients;
        cache.cuts = cuts;
        Ok(())
    }

    /// The parts a step of length h is advanced in, so that the degree-5 expansion of each moving
    /// force keeps its error bound: β_N v h_part ≤ [`MAX_PHASE_PER_PART`]; a step that would need more
    /// than [`MAX_PARTS`] is refused (the promise is kept or the step is not taken).
    pub(crate) fn subdivisions(&self, h: f64, contacts: &[ContactLoad]) -> Result<usize, String> {
        let speed = contacts.iter().map(|c| c.speed.abs()).fold(0.0, f64::max);
        let phase = self.max_wavenumber() * speed * h;
        let parts = (phase / MAX_PHASE_PER_PART).ceil().max(1.0);
        if parts.is_nan() || parts > MAX_PARTS {
            return Err(format!(
                "a step of {} s at {} m/s moves the loads through a phase β_N v h = {phase:.3e} of the highest mode: \
                 more than {MAX_PARTS:e} parts of {MAX_PHASE_PER_PART} would be needed; take a smaller step or fewer modes",
                crate::number(h),
                crate::number(speed)
            ));
        }
        Ok(parts as usize)
    }

    /// The mode steps of a full step of length h, from the cache or new (taken out of the cache; the
    /// caller puts them back).
    pub(crate) fn cached_steps(&self, time: f64, h: f64, cache: &mut StepCache) -> Vec<ModeStep> {
        // A master computing h as t_{k+1} − t_k gets step sizes that differ in the last bits: reuse.
        let valid = cache.parameters == self.parameters() && cache.steps.len() == self.modes();
        if valid && !same_step(cache.h, h, time) {
            // Another size: an odd step (kept beside the regular one), or the new regular size once
            // it is used three times in a row.
            match cache.odd.take() {
                Some((ho, steps, half, used)) if same_step(ho, h, time) && steps.len() == self.modes() => {
                    if used {
                        cache.h = ho;
                        cache.steps = steps;
                        cache.half_steps = half;
                        cache.half_for = if cache.half_steps.is_empty() { None } else { Some(ho) };
                    } else {
                        cache.odd = Some((ho, steps, half, true));
                    }
                }
                _ => cache.odd = Some((h, self.mode_steps(h), vec![], false)),
            }
            if let Some((_, steps, _, _)) = cache.odd.as_mut() {
                return std::mem::take(steps);
            }
        } else if let Some(odd) = cache.odd.as_mut() {
            odd.3 = false;
        }
        if !same_step(cache.h, h, time) || !valid {
            *cache = StepCache {
                h,
                parameters: self.parameters(),
                steps: self.mode_steps(h),
                half_steps: vec![],
                half_for: None,
                cuts: std::mem::take(&mut cache.cuts),
                wheelsets: std::mem::take(&mut cache.wheelsets),
                coefficients: std::mem::take(&mut cache.coefficients),
                odd: None,
            };
        }
        std::mem::take(&mut cache.steps)
    }

    /// 0, the times inside (0, h) at which a contact enters or leaves the span, the ends of the `n`
    /// [`ModalBeam::subdivisions`], and h, ascending, into `cuts`; returns the subdivisions' length.
    pub(crate) fn cuts_into(&self, h: f64, n: usize, contacts: &[ContactLoad], cuts: &mut Vec<f64>) -> f64 {
        cuts.clear();
        cuts.extend([0.0, h]);
        cuts.extend((1..n).map(|k| h * k as f64 / n as f64));
        for c in contacts {
            if c.speed != 0.0 {
                for edge in [0.0, self.length] {
                    let tau = (edge - c.x) / c.speed;
                    // A cut within rounding of an end would leave a part too short to step accurately.
                    if tau > 1e-9 * h && tau < h * (1.0 - 1e-9) {
                        cuts.push(tau);
                    }
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        h / n as f64
    }

    /// One part [a, b] of the step, where no contact enters or leaves.
    fn advance_part(
        &mut self,
        a: f64,
        b: f64,
        contacts: &[ContactLoad],
        steps: &[ModeStep],
        coefficients: &mut Vec<[f64; FORCE_TERMS]>,
    ) {
        let mid = 0.5 * (a + b);
        coefficients.clear();
        coefficients.resize(self.modes(), [0.0; FORCE_TERMS]);
        for c in contacts.iter().filter(|c| self.on_span(c.x + c.speed * mid)) {
            // Position and force re-expanded about τ = a.
            let [f0, f1, f2] = c.force;
            let g = [f0 + f1 * a + f2 * a * a, f1 + 2.0 * f2 * a, f2];
            self.add_modal_forcing(c.x + c.speed * a, c.speed, b - a, g, coefficients);
        }
        for (n, step) in steps.iter().enumerate() {
            step.apply(&mut self.q[n], &mut self.qd[n], &coefficients[n]);
        }
    }

    /// Adds to each mode's forcing coefficients (Taylor terms in σ of q̈ forcing, per unit modal mass)
    /// those of a force g₀ + g₁ σ + g₂ σ² (downward) at x + ẋ σ over a part of length `part`.
    pub(crate) fn add_modal_forcing(
        &self,
        x: f64,
        speed: f64,
        part: f64,
        g: [f64; 3],
        coefficients: &mut [[f64; FORCE_TERMS]],
    ) {
        let inverse_mass = 1.0 / self.modal_mass();
        if let Some(track) = &self.track {
            track.add_forcing(x, speed, part, g, inverse_mass, coefficients);
            return;
        }
        let (s1, c1) = (self.beta1() * x).sin_cos();
        let kappa1 = self.beta1() * speed;
        let (mut s, mut co) = (s1, c1);
        for (n, coefficient) in coefficients.iter_mut().enumerate() {
            // Taylor terms of sin(φ + κσ): κ^j/j! · sin(φ + jπ/2).
            let k = kappa1 * (n + 1) as f64;
            let t = [s, k * co, -k * k / 2.0 * s, -k.powi(3) / 6.0 * co, k.powi(4) / 24.0 * s, k.powi(5) / 120.0 * co];
            for (j, cj) in coefficient.iter_mut().enumerate() {
                let mut p = 0.0;
                for (m, gm) in g.iter().enumerate().take(j + 1) {
                    p += gm * t[j - m];
                }
                *cj -= p * inverse_mass;
            }
            (s, co) = (s * c1 + co * s1, co * c1 - s * s1);
        }
    }

    /// Calls `f(n, φ_n, φ_n', φ_n'')` at x for n = 0.. (0-based): for the beam φ_n = sin β_n x by the
    /// rotation recurrence, for a finite-element bridge its track modes.
    pub(crate) fn for_each_mode(&self, x: f64, mut f: impl FnMut(usize, f64, f64, f64)) {
        if let Some(track) = &self.track {
            track.for_each(x, f);
            return;
        }
        let b1 = self.beta1();
        let (s1, c1) = (b1 * x).sin_cos();
        let (mut s, mut c) = (s1, c1);
        for n in 0..self.modes() {
            let beta = b1 * (n + 1) as f64;
            f(n, s, beta * c, -beta * beta * s);
            (s, c) = (s * c1 + c * s1, c * c1 - s * s1);
        }
    }

    /// Σ_n c_n φ_n(x) (0 off the span).
    pub fn modal_sum(&self, x: f64, c: &[f64]) -> f64 {
        if !self.on_span(x) {
            return 0.0;
        }
        let mut sum = 0.0;
        self.for_each_mode(x, |n, s, _, _| sum += c[n] * s);
        sum
    }

    /// φ_n at each of `xs` (zero where neither a load nor the rail is on the span: see
    /// [`ModalBeam::on_span`], [`ModalBeam::rail_on_span`]), point-major, into `out`.
    pub fn shapes_at(&self, xs: impl Iterator<Item = f64>, out: &mut Vec<f64>) {
        out.clear();
        for x in xs {
            let at = out.len();
            out.resize(at + self.modes(), 0.0);
            if self.on_span(x) || self.rail_on_span(x) {
                self.for_each_mode(x, |n, s, _, _| out[at + n] = s);
            }
        }
    }

    /// Deflection at x (0 off the span).
    pub fn deflection(&self, x: f64) -> f64 {
        if !self.on_span(x) {
            return 0.0;
        }
        if let Some(track) = &self.track {
            return track.sum_at(x, &self.q);
        }
        let mut w = 0.0;
        self.for_each_mode(x, |n, s, _, _| w += self.q[n] * s);
        w
    }

    /// The rails under the contacts (all zero off the span) into `rails`, and the acceleration at the
    /// fixed point x, from one evaluation of the modal accelerations and of each contact's mode
    /// shapes; with scratch space kept by the caller (no allocation once it is large enough).
    pub fn rails_and_acceleration(
        &self,
        contacts: &[ContactLoad],
        x: f64,
        scratch: &mut RailScratch,
        rails: &mut Vec<Rail>,
    ) -> f64 {
        let modes = self.modes();
        let RailScratch { shapes, force, qdd, instant } = scratch;
        shapes.clear();
        for c in contacts {
            // The load acts on the span, the rail is read from it (they differ within rounding of a support).
            if self.rail_on_span(c.x) || self.on_span(c.x) {
                self.for_each_mode(c.x, |_, s, d, dd| shapes.push([s, d, dd]));
            } else {
                shapes.resize(shapes.len() + modes, [0.0; 3]);
            }
        }
        if contacts.iter().any(|c| c.unsprung_mass > 0.0) {
            self.modal_accelerations(contacts, qdd, instant);
        } else {
            force.clear();
            force.resize(modes, 0.0);
            for (c, shape) in contacts.iter().zip(shapes.chunks_exact(modes)) {
                if self.on_span(c.x) {
                    for (f, [s, _, _]) in force.iter_mut().zip(shape) {
                        *f -= c.force[0] * s;
                    }
                }
            }
            qdd.clear();
            qdd.extend((0..modes).map(|n| {
                let w = self.circular_frequency(n + 1);
                force[n] / self.modal_mass() - self.two_zeta_omega(n + 1) * self.qd[n] - w * w * self.q[n]
            }));
        }
        let mut at_x = 0.0;
        self.for_each_mode(x, |n, s, _, _| at_x += qdd[n] * s);
        rails.clear();
        rails.extend(contacts.iter().zip(shapes.chunks_exact(modes)).map(|(c, shape)| {
            if !self.rail_on_span(c.x) {
                return Rail::default();
            }
            let (mut w, mut w_t, mut w_x, mut w_tt, mut w_xt, mut w_xx) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            for (n, [s, d, dd]) in shape.iter().enumerate() {
                w += self.q[n] * s;
                w_t += self.qd[n] * s;
                w_x += self.q[n] * d;
                w_tt += qdd[n] * s;
                w_xt += self.qd[n] * d;
                w_xx += self.q[n] * dd;
            }
            let v = c.speed;
            Rail { u: w, v: w_t + v * w_x, a: w_tt + 2.0 * v * w_xt + v * v * w_xx }
        }));
        at_x
    }
}

impl ModalBeam {
    /// Its kept modes as mass-normalised track modes: a finite-element or imported track's own;
    /// the beam's sines φ_n = sin(nπx/L) / √(m L / 2) (eq. D.12 over the modal mass, eq. D.20) and
    /// their slopes at `elements` + 1 equal stations, each with its damping ratio.
    pub fn as_track_modes(&self, elements: usize) -> Result<TrackModes, String> {
        if let Some(track) = &self.track {
            return Ok(TrackModes::clone(track));
        }
        let elements = elements.max(1);
        let nodes: Vec<f64> = (0..=elements).map(|k| self.length * k as f64 / elements as f64).collect();
        let scale = self.modal_mass().sqrt().recip();
        let mut values = Vec::with_capacity(2 * nodes.len() * self.modes());
        for &x in &nodes {
            self.for_each_mode(x, |_, s, d, _| values.extend([scale * s, scale * d]));
        }
        let omega = (1..=self.modes()).map(|n| self.circular_frequency(n)).collect();
        let track = TrackModes::new(nodes, values, omega)?;
        Ok(track.with_damping((1..=self.modes()).map(|n| Some(self.damping(n))).collect()))
    }
}
