//! The Kuilenburgse spoorbrug as a finite-element bridge, its 2D (thesis App. M) or 3D (App. N)
//! model: the frame, its modes up to a cut-off, and their shapes along the track, computed once per
//! process and shared by every instance that keeps the same modes (a speed study instantiates the
//! FMU once per case).

use std::sync::{Arc, Mutex, OnceLock};

pub use crate::fe::{Kind, ModeInfo, Model};
use crate::frame::arch2d;
use crate::modes::Modes;
use crate::space::arch3d;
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

/// The two finite-element models of the Kuilenburgse spoorbrug.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Arch {
    /// The plane frame of App. M (the 2D model).
    Plane,
    /// The space frame of App. N (the 3D model).
    Space,
}

/// Which modes a finite-element bridge keeps: the lowest `count`, or with `max_frequency` (Hz) all
/// up to it, at most `count`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kept {
    /// How many at most.
    pub count: usize,
    /// The cut-off, Hz.
    pub max_frequency: Option<f64>,
}

type Key = (Arch, Option<u64>, usize);
/// A bridge built once, or the reason it could not be.
type Slot = Arc<OnceLock<Result<Arc<FeBridge>, String>>>;
type Cache = Mutex<Vec<(Key, Slot)>>;

/// The slot of `key` in a cache, made empty if it has none (one per key, so that threads that
/// instantiate the same bridge at once build it once).
fn slot_of<K: PartialEq>(cache: &Mutex<Vec<(K, Slot)>>, key: K) -> Slot {
    let mut slots = cache.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    match slots.iter().find(|(k, _)| *k == key) {
        Some((_, slot)) => slot.clone(),
        None => {
            let slot = Slot::default();
            slots.push((key, slot.clone()));
            slot
        }
    }
}

/// The frame of a finite-element model, and its track's nodes (from x = 0): the 2D arch's girder,
/// the 3D arch's longitudinal girder at z = 7.15 m.
pub fn frame_of(arch: Arch) -> (Model, Vec<usize>) {
    match arch {
        Arch::Plane => {
            let frame = arch2d::kuilenburg(ARCH2D_GIRDER_ELEMENTS, 3, 3);
            let track = (0..=(arch2d::HANGERS + 1) * ARCH2D_GIRDER_ELEMENTS).collect();
            (Model::Plane(frame), track)
        }
        Arch::Space => {
            let (frame, track) = arch3d::kuilenburg(ARCH3D_GIRDER_ELEMENTS);
            (Model::Space(frame), track)
        }
    }
}

/// The bridge with the modes `kept`, built or from this process's cache: one slot per model and
/// modes kept, built once even when several threads instantiate it at the same time.
pub fn build(arch: Arch, kept: Kept) -> Result<Arc<FeBridge>, String> {
    static CACHE: OnceLock<Cache> = OnceLock::new();
    let key = (arch, kept.max_frequency.map(f64::to_bits), kept.count);
    slot_of(CACHE.get_or_init(Default::default), key).get_or_init(|| built(arch, kept)).clone()
}

/// Builds the bridge with the modes `kept`; an error names the cut-off as `max_frequency`.
fn built(arch: Arch, kept: Kept) -> Result<Arc<FeBridge>, String> {
    let (frame, track_nodes) = frame_of(arch);
    built_from(frame, &track_nodes, kept)
}

/// Builds the bridge of a frame with the modes `kept`.
fn built_from(frame: Model, track_nodes: &[usize], kept: Kept) -> Result<Arc<FeBridge>, String> {
    let modes = frame.modes(kept.count, kept.max_frequency).map_err(|e| format!("max_frequency: {e}"))?;
    if modes.omega.is_empty() {
        let Some(limit) = kept.max_frequency else {
            return Err("the frame has no mode (no mass where it can move)".into());
        };
        let first = frame.modes(1, None)?.frequencies().first().copied().unwrap_or(f64::NAN);
        return Err(format!("max_frequency: no mode below {limit} Hz (the first is at {first:.4} Hz)"));
    }
    if let Some(f) = modes.frequencies().into_iter().find(|f| !(f.is_finite() && *f <= 1e4)) {
        return Err(format!("a mode at {f:e} Hz: check the sections' stiffness and mass"));
    }
    let track = Arc::new(frame.track_modes(&modes, track_nodes)?.moving_the_track(TRACK_SHARE)?);
    Ok(Arc::new(FeBridge { mass: frame.mass(), frame, modes, track }))
}

/// The model's lowest natural frequency, Hz, computed once per process.
pub fn first_frequency(arch: Arch) -> Result<f64, String> {
    static PLANE: OnceLock<Result<f64, String>> = OnceLock::new();
    static SPACE: OnceLock<Result<f64, String>> = OnceLock::new();
    let slot = match arch {
        Arch::Plane => &PLANE,
        Arch::Space => &SPACE,
    };
    slot.get_or_init(|| {
        let (frame, _) = frame_of(arch);
        frame.modes(1, None)?.frequencies().first().copied().ok_or_else(|| "the frame has no mode".to_string())
    })
    .clone()
}

/// The full system of a finite-element model with its track (for HHT-α), built once per process.
pub fn full_system(arch: Arch) -> Result<Arc<crate::hht::FullSystem>, String> {
    type Slot = OnceLock<Result<Arc<crate::hht::FullSystem>, String>>;
    static PLANE: Slot = OnceLock::new();
    static SPACE: Slot = OnceLock::new();
    let slot = match arch {
        Arch::Plane => &PLANE,
        Arch::Space => &SPACE,
    };
    slot.get_or_init(|| {
        let (frame, track) = frame_of(arch);
        frame.full_system(&track).map(Arc::new)
    })
    .clone()
}

/// Slots of the frame files' bridges, by the file's text and the modes kept.
type FrameCache = Mutex<Vec<((String, Option<u64>, usize), Slot)>>;

/// The bridge of a frame file with the modes `kept`, built or from this process's cache (one slot
/// per file and modes kept).
pub fn build_frame(file: &vbi_bridge_files::FrameFile, kept: Kept) -> Result<Arc<FeBridge>, String> {
    static CACHE: OnceLock<FrameCache> = OnceLock::new();
    let text = file.to_toml()?;
    let key = (text, kept.max_frequency.map(f64::to_bits), kept.count);
    slot_of(CACHE.get_or_init(Default::default), key)
        .get_or_init(|| {
            let (frame, track) = crate::frame_file::model_of(file).map_err(|f| format!("frame_file: {f}"))?;
            built_from(frame, &track, kept).map_err(|e| format!("frame_file: {e}"))
        })
        .clone()
}

/// The full system of a frame file's model with its track (for HHT-α).
pub fn frame_full_system(file: &vbi_bridge_files::FrameFile) -> Result<Arc<crate::hht::FullSystem>, String> {
    let (frame, track) = crate::frame_file::model_of(file).map_err(|f| format!("frame_file: {f}"))?;
    frame.full_system(&track).map(Arc::new)
}
