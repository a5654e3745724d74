//! The scenario's tables and keys, with their defaults.

use serde::{Deserialize, Serialize};

/// A whole scenario file.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Free text describing the case (its source in the thesis, say).
    #[serde(default)]
    pub description: Option<String>,
    /// `[bridge]`.
    pub bridge: Bridge,
    /// `[train]`.
    pub train: Train,
    /// `[run]`.
    #[serde(default)]
    pub run: Run,
    /// `[reference]`: settings of the independent reference solution.
    #[serde(default)]
    pub reference: ReferenceSettings,
    /// `[track]`: the rail the train rides on (irregularities, shapes at the bridge's ends, wheel
    /// defects) and the approach track it starts on; without it a smooth rail from x = 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track: Option<vbi_track::Track>,
}

/// Which bridge model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BridgeModel {
    /// A simply supported Euler–Bernoulli beam by modal superposition.
    #[default]
    Beam,
    /// The 2D tied-arch model of the Kuilenburgse spoorbrug (thesis App. M).
    Arch2d,
    /// The 3D tied-arch model (thesis App. N).
    Arch3d,
    /// The user's own bridge as imported modes (`modes_file`).
    Modes,
    /// The user's own bridge as a plane or space frame (`frame_file`).
    Frame,
}

/// `[bridge]`.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Bridge {
    /// `model`: beam | arch2d | arch3d | modes | frame.
    #[serde(default)]
    pub model: BridgeModel,
    /// `modes_file` (`model = "modes"`): the modes file, relative to the scenario's folder. Read
    /// when the scenario is loaded into [`Bridge::modes_data`]; never written back (the data is).
    #[serde(default, skip_serializing)]
    pub modes_file: Option<String>,
    /// `frame_file` (`model = "frame"`): the frame file, relative to the scenario's folder, TOML or
    /// JSON. Read into [`Bridge::frame_data`]; never written back.
    #[serde(default, skip_serializing)]
    pub frame_file: Option<String>,
    /// `[bridge.modes_data]`: the modes file's contents, read from `modes_file` or given inline (an
    /// FMU's configuration carries them so).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes_data: Option<vbi_bridge_files::ModesFile>,
    /// `[bridge.frame_data]`: the frame file's contents, read from `frame_file` or given inline.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame_data: Option<vbi_bridge_files::FrameFile>,
    /// `points`: positions along the track, m, where the Bridge FMU outputs `point[k].u` and
    /// `point[k].a` (k from 1).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub points: Vec<f64>,
    /// `length`, m (beam).
    pub length: Option<f64>,
    /// `EI`, N m² (beam); or give `E` and `I`.
    #[serde(rename = "EI")]
    pub bending_stiffness: Option<f64>,
    /// `E`, Young's modulus, N/m².
    #[serde(rename = "E")]
    pub youngs_modulus: Option<f64>,
    /// `I`, second moment of area, m⁴.
    #[serde(rename = "I")]
    pub second_moment: Option<f64>,
    /// `mass_per_length`, kg/m (beam).
    pub mass_per_length: Option<f64>,
    /// `modes`: modes kept by modal models (default 10; written out only when not the default, so
    /// that a scenario with `max_frequency` reads back without the conflict).
    #[serde(default = "default_modes", skip_serializing_if = "is_default_modes")]
    pub modes: usize,
    /// `max_frequency`, Hz (finite-element models): keep every mode up to it instead of the lowest
    /// `modes`.
    pub max_frequency: Option<f64>,
    /// `damping_ratio`: modal damping ratio (default 0).
    #[serde(default)]
    pub damping_ratio: f64,
    /// `rayleigh = [a_M, a_K]`: Rayleigh damping C = a_M M + a_K K (1/s, s) instead of one ratio, so
    /// that mode n has ζ_n = a_M / 2ω_n + a_K ω_n / 2 (Chopra §11.4; the full system's HHT uses C).
    /// Exactly two values.
    #[serde(default, deserialize_with = "two_values")]
    pub rayleigh: Option<[f64; 2]>,
    /// `integrator`: modal | hht (finite-element models; default modal).
    #[serde(default)]
    pub integrator: Integrator,
    /// `hht_alpha`: HHT-α's α in [−1/3, 0] (with `integrator = "hht"`; default
    /// [`THESIS_HHT_ALPHA`]).
    pub hht_alpha: Option<f64>,
}

/// How the Bridge FMU integrates a finite-element bridge in time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Integrator {
    /// Modal superposition of the kept modes, each mode's step exact (thesis App. D.3).
    #[default]
    Modal,
    /// HHT-α on the full finite-element system (Hilber, Hughes & Taylor 1977; the thesis's Ansys
    /// runs, App. L.1).
    Hht,
}

/// The thesis's HHT-α: its APDL listings set Ansys's amplitude decay factor γ = 0.1 (App. L.4,
/// `gamma_d`; App. L.1's text says 0.01), which Ansys applies as α_f = γ, i.e. α = −γ (Ansys
/// `TINTP`).
pub const THESIS_HHT_ALPHA: f64 = -0.1;

/// The span of the Kuilenburgse spoorbrug, m (thesis App. M.1: 154.42 m between the bearings).
pub const KUILENBURG_SPAN: f64 = 154.42;

/// `[a, b]` and nothing else (a third value would otherwise be dropped without a word).
fn two_values<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<[f64; 2]>, D::Error> {
    match Option::<Vec<f64>>::deserialize(d)? {
        None => Ok(None),
        Some(v) if v.len() == 2 => Ok(Some([v[0], v[1]])),
        Some(v) => Err(serde::de::Error::custom(format!("takes two values [a_M, a_K], got {}", v.len()))),
    }
}

fn default_modes() -> usize {
    Bridge::DEFAULT_MODES
}

fn is_default_modes(modes: &usize) -> bool {
    *modes == default_modes()
}

impl Bridge {
    /// The modes kept when `modes` is not given.
    pub const DEFAULT_MODES: usize = 10;

    /// The length of track on the bridge, m: the beam's `length`, the arch's span, the modes file's
    /// length or the frame file's track (once read).
    pub fn span(&self) -> Option<f64> {
        match self.model {
            BridgeModel::Beam => self.length,
            BridgeModel::Arch2d | BridgeModel::Arch3d => Some(KUILENBURG_SPAN),
            BridgeModel::Modes => self.modes_data.as_ref().map(|m| m.length),
            BridgeModel::Frame => self.frame_data.as_ref().and_then(|f| {
                let (first, last) = (f.track.first()?, f.track.last()?);
                Some(f.nodes.get(*last)?.first()? - f.nodes.get(*first)?.first()?)
            }),
        }
    }

    /// The modes the bridge keeps, as (at most how many, up to which frequency in Hz): the lowest
    /// `modes`, or with `max_frequency` every mode up to it (at most [`crate::MAX_MODES`]).
    pub fn cut_off(&self) -> (usize, Option<f64>) {
        match self.max_frequency {
            Some(f) => (crate::MAX_MODES, Some(f)),
            None => (self.modes, None),
        }
    }

    /// Whether the bridge is a finite-element model (arches and frame files): its modes come from
    /// an eigensolution, and HHT-α can integrate its full system.
    pub fn is_finite_element(&self) -> bool {
        matches!(self.model, BridgeModel::Arch2d | BridgeModel::Arch3d | BridgeModel::Frame)
    }

    /// EI, from `EI` or from `E` · `I`.
    pub fn ei(&self) -> Option<f64> {
        self.bending_stiffness.or(match (self.youngs_modulus, self.second_moment) {
            (Some(e), Some(i)) => Some(e * i),
            _ => None,
        })
    }
}

/// Which vehicle model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
pub enum TrainModel {
    /// Each bogie a 1-DOF sprung mass (thesis App. C.3.2).
    #[default]
    #[serde(rename = "1dof")]
    OneDof,
    /// Each bogie a 2-DOF sprung mass (App. C.3.1).
    #[serde(rename = "2dof")]
    TwoDof,
    /// Full coaches with bounce and pitch (App. C.3.3).
    #[serde(rename = "coach")]
    Coach,
    /// The standard vertical coach: body bounce and pitch, two bogies each in bounce and pitch, and
    /// four wheelsets following the rail, one contact per axle (10 DOF with the wheelsets).
    #[serde(rename = "coach-axles")]
    CoachAxles,
}

/// `[train]`.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Train {
    /// `speed`, m/s.
    pub speed: Option<f64>,
    /// `speed_kmh`, km/h (instead of `speed`).
    pub speed_kmh: Option<f64>,
    /// `model`: 1dof | 2dof | coach | coach-axles.
    #[serde(default)]
    pub model: TrainModel,
    /// `preset`: a built-in train (e.g. `virm6`).
    pub preset: Option<String>,
    /// `[[train.vehicle]]`: explicit 1-DOF sprung masses.
    #[serde(default)]
    pub vehicle: Vec<Vehicle>,
    /// `[[train.force]]`: moving constant forces (no vehicle dynamics).
    #[serde(default)]
    pub force: Vec<Force>,
    /// `wheelbase`: the distance between a bogie's axles, m (`model = "coach-axles"`; default the
    /// preset's, [`crate::VIRM_WHEELBASE`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheelbase: Option<f64>,
}

impl Train {
    /// The speed in m/s (valid after validation).
    pub fn speed_ms(&self) -> f64 {
        self.speed.unwrap_or_else(|| self.speed_kmh.unwrap_or(f64::NAN) / 3.6)
    }
}

/// `[[train.vehicle]]`: one 1-DOF sprung mass.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// `offset`: m behind the first vehicle.
    #[serde(default)]
    pub offset: f64,
    /// `mass`, kg.
    pub mass: f64,
    /// `stiffness`, N/m.
    pub stiffness: f64,
    /// `damping`, N s/m (default 0).
    #[serde(default)]
    pub damping: f64,
    /// `unsprung_mass`: mass under the spring that follows the rail, kg (default 0).
    #[serde(default)]
    pub unsprung_mass: f64,
}

/// `[[train.force]]`: a constant force moving with the train, downward positive.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Force {
    /// `offset`: m behind the first vehicle.
    #[serde(default)]
    pub offset: f64,
    /// `force`, N (downward positive).
    pub force: f64,
}

/// `coupling`: the co-simulation scheme.
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Coupling {
    /// Both FMUs step in parallel on extrapolated inputs.
    Jacobi,
    /// One FMU steps first, the other uses its new outputs.
    #[default]
    GaussSeidel,
    /// Each macro step iterated to convergence with rollback.
    Implicit,
}

/// `first`: which FMU steps first in Gauss–Seidel.
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FirstFmu {
    /// The vehicle.
    Vehicle,
    /// The bridge, the default: the vehicle, whose wheel loads respond at once to the rail through
    /// its primary suspension, then steps on rail inputs interpolated through the bridge's new
    /// samples (with the vehicle first, extrapolated rail velocities of degree 2 make the VIRM-6
    /// unstable).
    #[default]
    Bridge,
}

/// `acceleration`: how the implicit scheme's fixed-point iteration is accelerated.
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Acceleration {
    /// Constant under-relaxation.
    Constant,
    /// Aitken's dynamic relaxation.
    Aitken,
    /// Interface quasi-Newton with inverse Jacobian from a least-squares model.
    #[default]
    IqnIls,
}

/// `[run]`.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct Run {
    /// `step`: macro (communication) step and output interval, s.
    pub step: f64,
    /// `end`, s; default: when the last vehicle has left the bridge.
    pub end: Option<f64>,
    /// `coupling`.
    pub coupling: Coupling,
    /// `extrapolation`: degree of input extrapolation, 0 | 1 | 2.
    pub extrapolation: u8,
    /// `first`.
    pub first: FirstFmu,
    /// `acceleration`.
    pub acceleration: Acceleration,
    /// `relaxation`: (initial) relaxation factor of the implicit scheme, in (0, 1].
    pub relaxation: f64,
    /// `tolerance`: convergence tolerance of the implicit scheme.
    pub tolerance: f64,
    /// `max_iterations` of the implicit scheme per macro step.
    pub max_iterations: usize,
    /// `interface_jacobian`: explicit schemes close the interface's algebraic loops at every
    /// communication point with the interface Jacobian (default true).
    pub interface_jacobian: bool,
    /// `reuse`: IQN-ILS keeps the columns of this many past steps (default 8).
    pub reuse: usize,
    /// `order`: Gauss–Seidel stepping order by component name (systems from SSP; a scenario names
    /// its first FMU with `first`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub order: Option<Vec<String>>,
    /// `gravity`, m/s² (default 9.81).
    pub gravity: f64,
    /// `unsprung`: which FMU carries the unsprung masses (wheelsets) that follow the rail (default
    /// bridge; vehicle with `integrator = "hht"`).
    pub unsprung: UnsprungSide,
}

/// `[run] unsprung`: the partition of the unsprung masses.
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum UnsprungSide {
    /// The Bridge FMU (the default, but with `integrator = "hht"`): their inertia loads the beam there, and no acceleration crosses
    /// the interface.
    #[default]
    Bridge,
    /// The Vehicle FMU: its wheel load includes m ẅ of the rail acceleration it receives (an algebraic
    /// loop through the bridge's acceleration, which the interface Jacobian closes).
    Vehicle,
}

impl Default for Run {
    fn default() -> Self {
        Run {
            step: 0.001,
            end: None,
            coupling: Coupling::default(),
            extrapolation: 1,
            first: FirstFmu::default(),
            acceleration: Acceleration::default(),
            relaxation: 0.5,
            tolerance: 1e-10,
            max_iterations: 50,
            interface_jacobian: true,
            reuse: 8,
            order: None,
            gravity: 9.81,
            unsprung: UnsprungSide::default(),
        }
    }
}

/// `[reference]`: tolerances of the reference solution's integrator.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReferenceSettings {
    /// `rtol`: relative tolerance (default 1e-10).
    pub rtol: f64,
    /// `atol`: absolute tolerance (default 1e-14, in m and m/s).
    pub atol: f64,
}

impl Default for ReferenceSettings {
    fn default() -> Self {
        ReferenceSettings { rtol: 1e-10, atol: 1e-14 }
    }
}
