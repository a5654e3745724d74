//! Range and consistency checks; each error names the key.

use crate::file::{BridgeModel, Scenario, TrainModel};

type Check = Result<(), (String, String)>;

/// The most macro steps a run may take (about 10 minutes at 5 µs per step).
pub const MAX_STEPS: f64 = 1e8;

/// The most beam modes a scenario may keep (the modal beam's expansion and the FMUs' memory are sized
/// by it).
pub const MAX_MODES: usize = 2000;

/// A number as a message shows it: positional where that is short, else with an exponent (1e-300,
/// not three hundred zeros).
pub fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&v.abs()) { format!("{v}") } else { format!("{v:e}") }
}

fn fail(key: impl Into<String>, reason: impl Into<String>) -> Check {
    Err((key.into(), reason.into()))
}

fn positive(key: &str, value: f64) -> Check {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        fail(key, format!("must be a number > 0, got {}", number(value)))
    }
}

fn non_negative(key: &str, value: f64) -> Check {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        fail(key, format!("must be a number >= 0, got {}", number(value)))
    }
}

fn required(key: &str, value: Option<f64>) -> Result<f64, (String, String)> {
    value.ok_or_else(|| (key.to_string(), "is required for bridge.model = \"beam\"".to_string()))
}

impl Scenario {
    /// Checks every value; the error is (dotted key, reason).
    pub(crate) fn validate(&self) -> Check {
        self.validate_bridge()?;
        self.validate_train()?;
        self.validate_run()?;
        self.validate_size()
    }

    /// What the keys imply: finite modal frequencies, and a run of a size that can finish (at most
    /// [`MAX_STEPS`] macro steps, so that neither a tiny step, nor a creeping speed with no `end`,
    /// nor a huge `end` makes a run that does not end or fills the disk).
    fn validate_size(&self) -> Check {
        let b = &self.bridge;
        if let (BridgeModel::Beam, Some(length), Some(ei), Some(m)) = (b.model, b.length, b.ei(), b.mass_per_length) {
            if !ei.is_finite() {
                return fail("bridge.EI", format!("E · I is not a finite number ({ei})"));
            }
            let omega = |n: f64| (n * std::f64::consts::PI / length).powi(2) * (ei / m).sqrt();
            let (first, last) = (omega(1.0), omega(b.modes as f64));
            if !(first.is_finite() && first > 0.0 && last.is_finite()) {
                return fail(
                    "bridge.length",
                    format!(
                        "the beam's modal frequencies are not finite numbers (ω₁ = {first:e}, ω_{} = {last:e} rad/s): check length, EI and mass_per_length",
                        b.modes
                    ),
                );
            }
        }
        let end = self.end_time();
        let steps = end / self.run.step;
        if !end.is_finite() || steps.is_nan() || steps > MAX_STEPS {
            let until = if self.run.end.is_some() {
                "run.end".to_string()
            } else {
                format!("when the last wheel leaves the bridge at train.speed {:e} m/s", self.train.speed_ms())
            };
            return fail(
                "run.step",
                format!(
                    "the run would take {steps:.3e} steps of {:e} s to reach t = {end:e} s ({until}), more than {MAX_STEPS:e}: give a larger run.step or an earlier run.end",
                    self.run.step
                ),
            );
        }
        Ok(())
    }

    fn validate_bridge(&self) -> Check {
        let b = &self.bridge;
        if b.bending_stiffness.is_some() && (b.youngs_modulus.is_some() || b.second_moment.is_some()) {
            return fail("bridge.EI", "give either EI or both E and I, not both");
        }
        if b.youngs_modulus.is_some() != b.second_moment.is_some() {
            let missing = if b.youngs_modulus.is_some() { "bridge.I" } else { "bridge.E" };
            return fail(missing, "E and I go together (or give EI)");
        }
        if b.model == BridgeModel::Beam {
            positive("bridge.length", required("bridge.length", b.length)?)?;
            if let (Some(e), Some(i)) = (b.youngs_modulus, b.second_moment) {
                positive("bridge.E", e)?;
                positive("bridge.I", i)?;
            } else {
                positive("bridge.EI", required("bridge.EI", b.bending_stiffness)?)?;
            }
            positive("bridge.mass_per_length", required("bridge.mass_per_length", b.mass_per_length)?)?;
        }
        if b.modes == 0 {
            return fail("bridge.modes", "must be at least 1, got 0");
        }
        if b.modes > MAX_MODES {
            return fail("bridge.modes", format!("must be at most {MAX_MODES}, got {}", b.modes));
        }
        non_negative("bridge.damping_ratio", b.damping_ratio)?;
        if b.damping_ratio >= 1.0 {
            return fail(
                "bridge.damping_ratio",
                format!("must be < 1 (underdamped modes), got {}", number(b.damping_ratio)),
            );
        }
        Ok(())
    }

    fn validate_train(&self) -> Check {
        let t = &self.train;
        match (t.speed, t.speed_kmh) {
            (Some(_), Some(_)) => {
                return fail("train.speed", "give either speed (m/s) or speed_kmh, not both");
            }
            (None, None) => return fail("train.speed", "is required (m/s), or give speed_kmh"),
            (Some(v), None) => positive("train.speed", v)?,
            (None, Some(v)) => positive("train.speed_kmh", v)?,
        }
        if let Some(preset) = &t.preset {
            if !crate::consist::PRESETS.contains(&preset.as_str()) {
                return fail(
                    "train.preset",
                    format!("unknown preset `{preset}`; built in: {}", crate::consist::PRESETS.join(", ")),
                );
            }
            if !t.vehicle.is_empty() || !t.force.is_empty() {
                return fail(
                    "train.preset",
                    "a preset replaces [[train.vehicle]] and [[train.force]]: give one or the other",
                );
            }
            return Ok(());
        }
        if t.model != TrainModel::OneDof {
            return fail(
                "train.model",
                "[[train.vehicle]] entries are 1-DOF sprung masses; 2dof and coach models need a preset (e.g. preset = \"virm6\")",
            );
        }
        if t.vehicle.is_empty() && t.force.is_empty() {
            return fail("train", "has nothing on it: add [[train.vehicle]] or [[train.force]] entries");
        }
        for (i, v) in t.vehicle.iter().enumerate() {
            let key = |k: &str| format!("train.vehicle[{}].{k}", i + 1);
            non_negative(&key("offset"), v.offset)?;
            positive(&key("mass"), v.mass)?;
            positive(&key("stiffness"), v.stiffness)?;
            non_negative(&key("damping"), v.damping)?;
            non_negative(&key("unsprung_mass"), v.unsprung_mass)?;
        }
        for (i, f) in t.force.iter().enumerate() {
            let key = |k: &str| format!("train.force[{}].{k}", i + 1);
            non_negative(&key("offset"), f.offset)?;
            if !f.force.is_finite() {
                return fail(key("force"), format!("must be a finite number, got {}", number(f.force)));
            }
        }
        Ok(())
    }

    fn validate_run(&self) -> Check {
        self.run.validate()?;
        positive("reference.rtol", self.reference.rtol)?;
        positive("reference.atol", self.reference.atol)
    }
}

impl crate::file::Run {
    /// Checks the `[run]` keys; the error is (dotted key, reason).
    pub fn validate(&self) -> Check {
        let r = self;
        positive("run.step", r.step)?;
        if let Some(end) = r.end {
            positive("run.end", end)?;
            if end < r.step {
                return fail("run.end", format!("must be at least one step ({} s), got {end}", r.step));
            }
        }
        if r.extrapolation > 2 {
            return fail("run.extrapolation", format!("must be 0, 1 or 2, got {}", r.extrapolation));
        }
        positive("run.relaxation", r.relaxation)?;
        if r.relaxation > 1.0 {
            return fail("run.relaxation", format!("must be in (0, 1], got {}", number(r.relaxation)));
        }
        positive("run.tolerance", r.tolerance)?;
        if r.max_iterations == 0 {
            return fail("run.max_iterations", "must be at least 1, got 0");
        }
        if let Some(order) = &r.order {
            if let Some((k, name)) = order.iter().enumerate().find(|(k, n)| order[..*k].contains(n)) {
                return fail(format!("run.order[{}]", k + 1), format!("names `{name}` twice"));
            }
        }
        non_negative("run.gravity", r.gravity)
    }
}

impl Scenario {
    /// The end time: `run.end`, or when the last contact has left the bridge.
    pub fn end_time(&self) -> f64 {
        self.run.end.unwrap_or_else(|| {
            let last = self.contact_offsets().into_iter().fold(0.0, f64::max);
            (last + self.bridge.length.unwrap_or(0.0)) / self.train.speed_ms()
        })
    }
}
