//! The vbi scenario file (TOML): the bridge, the train and how to run them.
//!
//! The keys are a contract (../shared/DESIGN.md, "Scenario file"); this crate parses them, fills in
//! the defaults and refuses unknown keys and non-physical values with a message that names the key.

mod consist;
mod file;
mod structure;
mod validate;

pub use validate::{
    MAX_CONTACT_FORCE, MAX_CONTACT_POSITION, MAX_CONTACTS, MAX_MODES, MAX_POINTS, MAX_RAIL_INPUT, MAX_STEPS, number,
};
/// The files a user's own bridge comes in.
pub use vbi_bridge_files as bridge_files;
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
    /// Parses and validates a scenario from TOML text; `origin` names it in error messages, and
    /// a `modes_file` or `frame_file` is read relative to the working directory.
    pub fn parse(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        Scenario::parse_in(text, origin, Path::new("."))
    }

    /// [`Scenario::parse`] with the bridge's files read relative to `folder` (the scenario's).
    pub fn parse_in(text: &str, origin: &str, folder: &Path) -> Result<Scenario, ScenarioError> {
        let mut scenario: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Syntax {
            origin: origin.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        let invalid =
            |key: &str, reason: String| ScenarioError::Invalid { origin: origin.to_string(), key: key.into(), reason };
        scenario.read_bridge_files(folder).map_err(|(key, reason)| invalid(&key, reason))?;
        let table: Option<toml::Table> = toml::from_str(text).ok();
        let given = |key: &str| table.as_ref().and_then(|t| t.get("bridge")).and_then(|b| b.get(key)).is_some();
        // Keys that would be ignored are refused: the cut-off keeps all modes up to it, and HHT-α
        // integrates the full system (it keeps no modes).
        if given("modes") && given("max_frequency") {
            return Err(invalid(
                "bridge.modes",
                "give modes (the lowest N) or max_frequency (every mode up to it), not both".into(),
            ));
        }
        if scenario.bridge.integrator == Integrator::Hht
            && let Some(key) = ["modes", "max_frequency"].into_iter().find(|k| given(k))
        {
            return Err(invalid(
                &format!("bridge.{key}"),
                "integrator = \"hht\" integrates the full system and keeps no modes: remove it".into(),
            ));
        }
        // Imported modes: all of the file's unless `modes` or `max_frequency` says otherwise.
        if let Some(data) = &scenario.bridge.modes_data
            && scenario.bridge.model == BridgeModel::Modes
            && !given("modes")
            && !given("max_frequency")
        {
            scenario.bridge.modes = data.modes.len();
        }
        // HHT-α's full system has no place for the wheelsets: unless `[run] unsprung` says
        // otherwise, the vehicle carries them.
        let unsprung_given = || table.as_ref().and_then(|t| t.get("run")).and_then(|r| r.get("unsprung")).is_some();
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

    /// Reads, parses and validates a scenario file (its bridge's files relative to its folder).
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let origin = path.display().to_string();
        let text =
            std::fs::read_to_string(path).map_err(|source| ScenarioError::Io { path: origin.clone(), source })?;
        Scenario::parse_in(&text, &origin, Scenario::folder_of(path))
    }

    /// The folder a scenario file's bridge files are read from: the file's own.
    pub fn folder_of(path: &Path) -> &Path {
        path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."))
    }

    /// A text that configures the same scenario anywhere: `original` itself (its comments kept)
    /// unless the bridge comes from a file, else the scenario written out with the file's data
    /// inline.
    pub fn self_contained_text(&self, original: &str) -> String {
        if self.bridge.modes_file.is_none() && self.bridge.frame_file.is_none() {
            return original.to_string();
        }
        self.to_toml().unwrap_or_else(|e| format!("# unwritable scenario: {e}"))
    }

    /// The files reading the scenario file `path` reads: itself, and the modes or frame file its
    /// `[bridge]` names (from the file's keys, before any check, so that a command can keep its
    /// outputs off them first).
    pub fn files_read_by(path: &Path) -> Vec<std::path::PathBuf> {
        let mut files = vec![path.to_path_buf()];
        let table: Option<toml::Table> = std::fs::read_to_string(path).ok().and_then(|t| toml::from_str(&t).ok());
        if let Some(bridge) = table.as_ref().and_then(|t| t.get("bridge")).and_then(|b| b.as_table()) {
            for key in ["modes_file", "frame_file"] {
                if let Some(name) = bridge.get(key).and_then(|v| v.as_str()) {
                    files.push(Scenario::folder_of(path).join(name));
                }
            }
        }
        files
    }

    /// Reads `modes_file` and `frame_file` (relative to `folder`) into the bridge's data; a file
    /// given beside the same data inline is refused, and a bad file names the key, the mode, the
    /// station or the member.
    fn read_bridge_files(&mut self, folder: &Path) -> Result<(), (String, String)> {
        let b = &mut self.bridge;
        if let Some(name) = b.modes_file.clone() {
            if b.modes_data.is_some() {
                return Err(("bridge.modes_file".into(), "give modes_file or [bridge.modes_data], not both".into()));
            }
            let file = vbi_bridge_files::ModesFile::read(&folder.join(&name))
                .map_err(|e| ("bridge.modes_file".to_string(), e))?;
            b.modes_data = Some(file);
        }
        if let Some(name) = b.frame_file.clone() {
            if b.frame_data.is_some() {
                return Err(("bridge.frame_file".into(), "give frame_file or [bridge.frame_data], not both".into()));
            }
            let file = vbi_bridge_files::FrameFile::read(&folder.join(&name))
                .map_err(|e| ("bridge.frame_file".to_string(), e))?;
            b.frame_data = Some(file);
        }
        Ok(())
    }
}
