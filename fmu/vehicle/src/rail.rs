//! What the contacts ride on besides the bridge: the `[track]`'s rail (random irregularity,
//! harmonics, shapes at the bridge's ends) and the wheels' defects, seen by a contact at x moving at
//! speed v as r = z(x), ṙ = v z'(x), r̈ = v² z''(x). The rail is built from the configuration and the
//! parameters `track.seed`, `track.scale` and `track.span` when first read after they change.

use std::sync::Arc;

use serde::{Deserialize, Serialize};
use vbi_scenario::track::{Rail, Track};

/// The track of a Vehicle FMU and its parameters.
#[derive(Clone, Default, Serialize, Deserialize)]
pub struct TrackState {
    /// The configuration's `[track]`; none for a smooth rail.
    pub track: Option<Track>,
    /// The bridge's span, m (the exit's transition lies beyond it).
    pub span: f64,
    /// The work the profile has done on the train since the start, J: ∫ Σ F ṙ_profile dt by the
    /// trapezoidal rule over each step (the rail's profile is driven by the train's motion, not by
    /// the bridge: the energy output leaves its work out, so that the master's balance of the power
    /// through the interface closes, to the rule's O(h²), when the vehicle carries the wheelsets).
    pub work: f64,
    /// The value the master set for `track.seed`, as it was given (checked at initialization).
    seed: Option<f64>,
    /// The rail built for (seed, scale, span).
    #[serde(skip)]
    built: Option<(Key, Arc<Rail>)>,
}

type Key = (u64, u64, u64);

impl TrackState {
    /// For a configuration's track and span.
    pub fn new(track: Option<Track>, span: f64) -> Self {
        TrackState { track, span, work: 0.0, seed: None, built: None }
    }

    /// Whether the contacts ride on more than the bridge.
    pub fn active(&self) -> bool {
        self.track.as_ref().is_some_and(|t| !t.is_smooth())
    }

    fn key(&self) -> Option<Key> {
        self.track.as_ref().map(|t| (t.seed, t.scale.to_bits(), self.span.to_bits()))
    }

    /// `track.seed` as the master set it (or the configuration's).
    pub fn seed_parameter(&self) -> f64 {
        self.seed.unwrap_or_else(|| self.track.as_ref().map_or(0.0, |t| t.seed as f64))
    }

    /// Sets `track.seed`: a whole number from 0 to 2⁵³, checked when the rail is built.
    pub fn set_seed(&mut self, value: f64) {
        self.seed = Some(value);
    }

    /// Builds the rail for the current parameters (checked first); an error names the key.
    pub fn prepare(&mut self) -> Result<(), String> {
        let seed = self.seed;
        let Some(track) = &mut self.track else { return Ok(()) };
        if let Some(v) = seed {
            if !(v.fract() == 0.0 && (0.0..=vbi_scenario::track::spec::MAX_SEED as f64).contains(&v)) {
                return Err(format!("parameter `track.seed` must be a whole number from 0 to 2^53, got {v}"));
            }
            track.seed = v as u64;
        }
        track.validate().map_err(|(key, reason)| format!("`{key}`: {reason}"))?;
        if !(self.span.is_finite() && self.span > 0.0) {
            return Err(format!("parameter `track.span` must be a length > 0, got {}", self.span));
        }
        let key = (track.seed, track.scale.to_bits(), self.span.to_bits());
        if self.built.as_ref().map(|(k, _)| *k) != Some(key) {
            let rail = Rail::new(track, self.span)?;
            self.built = Some((key, Arc::new(rail)));
        }
        Ok(())
    }

    /// Whether a saved state's track is this configuration's (the same `[track]` but for the seed and
    /// the scale, which are parameters) with valid parameters and finite numbers.
    pub fn fits(&self, saved: &TrackState) -> Result<(), String> {
        let structure = |t: &Option<Track>| {
            t.clone().map(|mut t| {
                (t.seed, t.scale) = (0, 0.0);
                t
            })
        };
        if structure(&self.track) != structure(&saved.track) {
            return Err("its [track] is not this configuration's".into());
        }
        if !(saved.work.is_finite() && saved.span.is_finite()) || saved.seed.is_some_and(|v| !v.is_finite()) {
            return Err("a value of its track is not a finite number".into());
        }
        if let Some(t) = &saved.track {
            t.validate().map_err(|(key, reason)| format!("its `{key}`: {reason}"))?;
        }
        Ok(())
    }

    /// The rail a state restored from bytes shares with this instance when it was built for the same
    /// parameters (else it is built again when first read).
    pub fn keep(&self, restored: &mut TrackState) {
        if restored.key() == self.key() {
            restored.built = self.built.clone();
        }
    }

    /// The rail, built first if its parameters changed (before initialization, when outputs are read
    /// in initialization mode, or in a state restored from bytes); an error names the parameter.
    pub fn ensure(&mut self) -> Result<(), String> {
        if self.built.as_ref().map(|(k, _)| *k) != self.key()
            || self.seed.is_some_and(|v| Some(v) != self.track.as_ref().map(|t| t.seed as f64))
        {
            self.prepare()?;
        }
        Ok(())
    }

    fn rail(&mut self) -> Option<&Rail> {
        self.ensure().ok()?;
        self.built.as_ref().map(|(_, r)| r.as_ref())
    }

    /// [r, ṙ, r̈] under contact `i` (from 1) at x moving at `speed`.
    pub fn under(&mut self, i: usize, x: f64, speed: f64) -> [f64; 3] {
        if !self.active() {
            return [0.0; 3];
        }
        self.rail().map_or([0.0; 3], |rail| {
            let z = rail.under(i, x);
            [z[0], speed * z[1], speed * speed * z[2]]
        })
    }

    /// The profile under contact `i` over a step of length h from x at `speed`, as the value, first
    /// and second time derivative at the step's start of the parabolas through its values at the
    /// start, the middle and the end: for r ([0]) and for ṙ ([1]). Continuous from step to step, so
    /// that the vehicle's exact step sees no jump at the communication points.
    pub fn over_step(&mut self, i: usize, x: f64, speed: f64, h: f64) -> [[f64; 3]; 2] {
        if !self.active() {
            return [[0.0; 3]; 2];
        }
        let [a, m, b] = [0.0, 0.5, 1.0].map(|f| self.under(i, x + f * speed * h, speed));
        let parabola =
            |f0: f64, fm: f64, f1: f64| [f0, (-3.0 * f0 + 4.0 * fm - f1) / h, 4.0 * (f0 - 2.0 * fm + f1) / (h * h)];
        [parabola(a[0], m[0], b[0]), parabola(a[1], m[1], b[1])]
    }
}
