//! The vbi scenario file (TOML): the bridge, the train and how to run them.
//!
//! The keys are a contract (../shared/DESIGN.md, "Scenario file"); this crate parses them, fills in
//! the defaults and refuses unknown keys and non-physical values with a message that names the key.

mod consist;
mod file;
mod structure;
mod validate;

pub use validate::{MAX_CONTACTS, MAX_MODES, MAX_STEPS, number};
/// The `[track]` table's types and the rail they build.
pub use vbi_track as track;

pub use consist::{Bogie, Coach, Consist, FRAME_GYRATION_SQUARED, PRESETS, Suspension, VIRM_WHEELBASE, virm6};
pub use file::{
    Acceleration, Bridge, BridgeModel, Coupling, FirstFmu, Force, Integrator, KUILENBURG_SPAN, Run, Scenario,
    THESIS_HHT_ALPHA, Train, TrainModel, UnsprungSide, Vehicle,
};

use std::path::Path;

/// A scenario that could not be read, with the key or line at fault.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not valid TOML for a scenario (syntax, a wrong type, an unknown key).
    #[error("{origin}: {message}")]
    Syntax {
        /// The file, or "scenario" for a string.
        origin: String,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A value outside its allowed range, or a missing or conflicting key.
    #[error("{origin}: {key}: {reason}")]
    Invalid {
        /// The file, or "scenario" for a string.
        origin: String,
        /// The key, as a dotted path (e.g. `train.vehicle[2].mass`).
        key: String,
        /// What is wrong and what is allowed.
        reason: String,
    },
}

impl Scenario {
    /// Parses and validates a scenario from TOML text; `origin` names it in error messages.
    pub fn parse(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        let mut scenario: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Syntax {
            origin: origin.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        // HHT-α's full system has no place for the wheelsets: unless `[run] unsprung` says
        // otherwise, the vehicle carries them.
        let unsprung_given = || {
            let table: Option<toml::Table> = toml::from_str(text).ok();
            table.and_then(|t| t.get("run").and_then(|r| r.get("unsprung")).map(|_| ())).is_some()
        };
        if scenario.bridge.integrator == Integrator::Hht && !unsprung_given() {
            scenario.run.unsprung = UnsprungSide::Vehicle;
        }
        scenario.validate().map_err(|(key, reason)| ScenarioError::Invalid {
            origin: origin.to_string(),
            key,
            reason,
        })?;
        Ok(scenario)
    }

    /// Checks a scenario again (after keys were changed, e.g. by command-line overrides); `origin`
    /// names it in the error.
    pub fn check(&self, origin: &str) -> Result<(), ScenarioError> {
        self.validate().map_err(|(key, reason)| ScenarioError::Invalid { origin: origin.to_string(), key, reason })
    }

    /// Reads, parses and validates a scenario file.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let origin = path.display().to_string();
        let text =
            std::fs::read_to_string(path).map_err(|source| ScenarioError::Io { path: origin.clone(), source })?;
        Scenario::parse(&text, &origin)
    }
}
