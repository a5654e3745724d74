//! What of a scenario fixes its FMUs' structure (their variables, sizes and equations' form), as
//! opposed to what only changes numbers, which reaches the FMUs as FMI parameters.

use crate::file::{BridgeModel, ReferenceSettings, Run, Scenario};

/// The canonical values a structure puts where a scenario has a number that is an FMU parameter.
/// They only need to pass validation: every one is set again before an FMU is initialized.
mod canonical {
    pub const SPEED: f64 = 1.0;
    pub const LENGTH: f64 = 25.0;
    pub const BENDING_STIFFNESS: f64 = 1e12;
    pub const MASS_PER_LENGTH: f64 = 1e4;
    pub const MASS: f64 = 1.0;
    pub const STIFFNESS: f64 = 1.0;
    pub const FORCE: f64 = 1.0;
    pub const END: f64 = 1.0;
}

impl Scenario {
    /// The scenario's structure: the same bridge model, mesh and modes kept, train model, units and
    /// contacts (with their offsets), wheelset partition, Rayleigh damping and HHT-α, with every value
    /// that is an FMU parameter (speed, the beam's length, EI and mass, the modal damping ratio, the
    /// vehicles' masses, springs and dampers, the forces, gravity) and what the FMUs take no number
    /// from (`description`, `[reference]`, the master's `[run]` keys: the FMUs' DefaultExperiment then
    /// shows the canonical step and end, and a master passes its own through fmi2SetupExperiment and
    /// fmi2DoStep) set to fixed canonical values; of `[track]`, the seed, the scale and the run-in.
    /// Whether a contact carries an unsprung mass is structure (it decides which outputs depend on
    /// which inputs); its size is a parameter. Two scenarios of one structure share one FMU pair.
    pub fn structure(&self) -> Scenario {
        let mut s = self.clone();
        s.description = None;
        s.reference = ReferenceSettings::default();
        s.run = Run { unsprung: self.run.unsprung, end: Some(canonical::END), ..Run::default() };
        let b = &mut s.bridge;
        if b.model == BridgeModel::Beam {
            b.length = Some(canonical::LENGTH);
            b.bending_stiffness = Some(canonical::BENDING_STIFFNESS);
            (b.youngs_modulus, b.second_moment) = (None, None);
            b.mass_per_length = Some(canonical::MASS_PER_LENGTH);
        }
        b.damping_ratio = 0.0;
        // A bridge file's data travels inline: its path is not structure.
        (b.modes_file, b.frame_file) = (None, None);

        let t = &mut s.train;
        (t.speed, t.speed_kmh) = (Some(canonical::SPEED), None);
        for v in &mut t.vehicle {
            (v.mass, v.stiffness, v.damping) = (canonical::MASS, canonical::STIFFNESS, 0.0);
            v.unsprung_mass = if v.unsprung_mass > 0.0 { canonical::MASS } else { 0.0 };
        }
        for f in &mut t.force {
            f.force = canonical::FORCE;
        }
        // The seed and the scale of a random rail are the Vehicle FMU's parameters; the run-in is the
        // master's.
        if let Some(track) = &mut s.track {
            (track.seed, track.scale, track.run_in) = (1, 1.0, None);
        }
        s
    }

    /// The structure text of an FMU's configuration text (a scenario); the text itself when it is no
    /// scenario (the FMU then refuses it when it is built).
    pub fn structure_of(config: &str) -> String {
        Scenario::parse(config, "config.toml").map_or_else(|_| config.to_string(), |s| s.structure_text())
    }

    /// [`Scenario::structure`] as the TOML text an FMU is configured with.
    pub fn structure_text(&self) -> String {
        self.structure().to_toml().unwrap_or_else(|e| format!("# unwritable structure: {e}"))
    }

    /// The scenario as TOML that reads back as it: with `integrator = "hht"`, which keeps no modes,
    /// without `modes` and `max_frequency` (a reader refuses them beside it), and `modes` only when
    /// it is not the default.
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        let mut s = self.clone();
        if s.bridge.integrator == crate::file::Integrator::Hht {
            (s.bridge.modes, s.bridge.max_frequency) = (crate::file::Bridge::DEFAULT_MODES, None);
        }
        toml::to_string(&s)
    }
}
