//! The finite-element bridges of a scenario (`bridge.model = "arch2d"` or `"arch3d"`): the frame, its modes up to
//! the scenario's cut-off, and their shapes along the track, computed once per process and shared by
//! every instance of the same configuration (a speed study instantiates the FMU once per case).

use std::sync::{Arc, Mutex, OnceLock};

use vbi_scenario::{Bridge, BridgeModel};

use crate::frame::{Frame, Modes, arch2d};
use crate::space::{SpaceFrame, arch3d};
use crate::track::TrackModes;

/// Girder elements per hanger spacing of the 2D arch in the Bridge FMU: 1.103 m elements, whose
/// frequencies and static deflections are those of the thesis's 50 to 0.1 % (`tests/arch2d.rs`).
pub const ARCH2D_GIRDER_ELEMENTS: usize = 10;

/// Longitudinal-girder elements per hanger spacing of the 3D arch in the Bridge FMU (1.103 m, as
/// the 2D model's girder; the thesis: 25).
pub const ARCH3D_GIRDER_ELEMENTS: usize = 10;

/// The modes kept in the Bridge FMU move the track by at least this share of the most any mode
/// moves it (mass-normalised): a train loads a mode by φ(x) and reads it by φ(x), so one moving the
/// track by less than 1e-3 of the others adds less than 1e-6 of their response under a wheel.
pub const TRACK_SHARE: f64 = 1e-3;

/// A built finite-element bridge: its frame, kept modes and their track shapes.
#[derive(Debug)]
pub struct FeBridge {
    /// The frame.
    pub frame: Model,
    /// The kept modes (all degrees of freedom).
    pub modes: Modes,
    /// Their shapes along the track.
    pub track: Arc<TrackModes>,
    /// The frame's total mass, kg.
    pub mass: f64,
}

type Key = (BridgeModel, Option<u64>, usize);
type Cache = Mutex<Vec<(Key, Arc<FeBridge>)>>;

/// A finite-element bridge's frame: plane (2D) or space (3D).
#[derive(Debug)]
pub enum Model {
    /// The plane frame of `arch2d`.
    Plane(Frame),
    /// The space frame of `arch3d`.
    Space(SpaceFrame),
}

impl Model {
    /// Degrees of freedom.
    pub fn dofs(&self) -> usize {
        match self {
            Model::Plane(f) => f.dofs(),
            Model::Space(f) => f.dofs(),
        }
    }

    /// Total mass, kg.
    pub fn mass(&self) -> f64 {
        match self {
            Model::Plane(f) => f.mass(),
            Model::Space(f) => f.mass(),
        }
    }

    /// The lowest modes: at most `count`, none above `max_frequency` Hz (the space frame's checked
    /// by a Sturm count at the cut-off).
    pub fn modes(&self, count: usize, max_frequency: Option<f64>) -> Result<Modes, String> {
        match (self, max_frequency) {
            (Model::Plane(f), Some(limit)) => f.modes_below(limit, count),
            (Model::Plane(f), None) => f.modes(count),
            (Model::Space(f), limit) => f.modes(count, limit.unwrap_or(f64::INFINITY)),
        }
    }

    /// The modes' shapes along the track's nodes: the vertical displacement and the rotation about
    /// the horizontal normal to the track (θ in the plane frame, θz in the space frame).
    pub fn track_modes(&self, modes: &Modes, track: &[usize]) -> Result<TrackModes, String> {
        match self {
            Model::Plane(f) => f.track_modes(modes, track),
            Model::Space(f) => {
                let origin = track.first().map(|&k| f.nodes[k][0]).ok_or("a track needs nodes")?;
                let x: Vec<f64> = track.iter().map(|&k| f.nodes[k][0] - origin).collect();
                let count = modes.omega.len();
                let values = track.iter().flat_map(|&k| (0..count).flat_map(move |n| [(k, n, 1), (k, n, 5)]));
                let values = values.map(|(k, n, d)| modes.shapes[(6 * k + d, n)]).collect();
                TrackModes::new(x, values, modes.omega.clone())
            }
        }
    }
}

/// The frame of a finite-element model, and its track's nodes (from x = 0): the 2D arch's girder,
/// the 3D arch's longitudinal girder at z = 7.15 m.
pub fn frame_of(model: BridgeModel) -> Result<(Model, Vec<usize>), String> {
    match model {
        BridgeModel::Arch2d => {
            let frame = arch2d::kuilenburg(ARCH2D_GIRDER_ELEMENTS, 3, 3);
            let track = (0..=(arch2d::HANGERS + 1) * ARCH2D_GIRDER_ELEMENTS).collect();
            Ok((Model::Plane(frame), track))
        }
        BridgeModel::Arch3d => {
            let (frame, track) = arch3d::kuilenburg(ARCH3D_GIRDER_ELEMENTS);
            Ok((Model::Space(frame), track))
        }
        BridgeModel::Beam => Err("the beam is modal, not a finite-element model".into()),
    }
}

/// The scenario's finite-element bridge, built or from this process's cache.
pub fn build(bridge: &Bridge) -> Result<Arc<FeBridge>, String> {
    static CACHE: OnceLock<Cache> = OnceLock::new();
    let key = (bridge.model, bridge.max_frequency.map(f64::to_bits), bridge.modes);
    let cache = CACHE.get_or_init(Default::default);
    if let Some((_, hit)) = cache.lock().map_err(|_| "the model cache is poisoned")?.iter().find(|(k, _)| *k == key) {
        return Ok(hit.clone());
    }
    let (frame, track_nodes) = frame_of(bridge.model)?;
    let count = if bridge.max_frequency.is_some() { vbi_scenario::MAX_MODES + 1 } else { bridge.modes };
    let modes = frame.modes(count, bridge.max_frequency)?;
    if modes.omega.len() > vbi_scenario::MAX_MODES {
        return Err(format!(
            "bridge.max_frequency: more than {} modes below {} Hz",
            vbi_scenario::MAX_MODES,
            bridge.max_frequency.unwrap_or_default()
        ));
    }
    if modes.omega.is_empty() {
        return Err("bridge.max_frequency: no mode below it".into());
    }
    let track = Arc::new(frame.track_modes(&modes, &track_nodes)?.moving_the_track(TRACK_SHARE)?);
    let built = Arc::new(FeBridge { mass: frame.mass(), frame, modes, track });
    cache.lock().map_err(|_| "the model cache is poisoned")?.push((key, built.clone()));
    Ok(built)
}
