//! A finite-element bridge's frame, plane (2D) or space (3D): its size, mass, modes, their shapes
//! along the track, and what each mode mostly does.

use crate::frame::Frame;
use crate::modes::Modes;
use crate::space::SpaceFrame;
use crate::space::lanczos::Csr;
use crate::track::TrackModes;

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
    /// by the inertia of K − σM at the cut-off).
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
            Model::Space(f) => TrackModes::along(modes, track, |k| f.nodes[k][0], 6, [1, 5]),
        }
    }
}

/// What a mode mostly does, from the share of its kinetic energy (φᵀMφ = 1) in each direction of
/// translation: `vertical`, `lateral` (across the bridge), `longitudinal`, or `mixed` when no
/// direction holds half of it; a vertical mode of the space frame whose vertical motion is mostly
/// antisymmetric about the bridge's axis is `torsion`, and one whose translations hold under half of
/// its kinetic energy `local` (members twisting about themselves).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Mostly vertical (y).
    Vertical,
    /// Mostly across the bridge (z).
    Lateral,
    /// Mostly along it (x).
    Longitudinal,
    /// Mostly vertical, the two sides of the deck in opposition (the space frame).
    Torsion,
    /// Mostly rotation of members about themselves, translations holding under half of the
    /// kinetic energy (the longitudinal girders' local torsion between the cross girders).
    Local,
    /// No direction holds half of the energy.
    Mixed,
}

impl Kind {
    /// Its name.
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Vertical => "vertical",
            Kind::Lateral => "lateral",
            Kind::Longitudinal => "longitudinal",
            Kind::Torsion => "torsion",
            Kind::Local => "local",
            Kind::Mixed => "mixed",
        }
    }
}

/// A mode's kind and its effective mass in vertical translation, kg: Γ² with Γ = φᵀ M r and r the
/// unit vertical displacement of every node (Chopra, *Dynamics of Structures*, §13.2.5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeInfo {
    /// What it mostly does.
    pub kind: Kind,
    /// Effective vertical mass, kg.
    pub vertical_mass: f64,
}

impl Model {
    /// Kinds and effective vertical masses of `modes`.
    pub fn describe(&self, modes: &Modes) -> Result<Vec<ModeInfo>, String> {
        let (per_node, translations, mass) = match self {
            Model::Plane(f) => {
                let (_, m) = f.assemble();
                let all: Vec<usize> = (0..f.dofs()).collect();
                let entries = crate::frame::entries_on(&m, &all);
                (3, 2, Csr::new(f.dofs(), &entries))
            }
            Model::Space(f) => {
                let (_, m) = f.assemble()?;
                (6, 3, Csr::new(f.dofs(), &m))
            }
        };
        let n = self.dofs();
        // The space frame's mirror image of each node about the bridge's axis (z = width / 2).
        let mirror: Option<Vec<Option<usize>>> = match self {
            Model::Plane(_) => None,
            Model::Space(f) => {
                let key = |p: [f64; 3]| p.map(|v| (v * 1e6).round() as i64);
                let width = f.nodes.iter().map(|p| p[2]).fold(f64::NEG_INFINITY, f64::max)
                    + f.nodes.iter().map(|p| p[2]).fold(f64::INFINITY, f64::min);
                let index: std::collections::HashMap<[i64; 3], usize> =
                    f.nodes.iter().enumerate().map(|(k, p)| (key(*p), k)).collect();
                Some(f.nodes.iter().map(|p| index.get(&key([p[0], p[1], width - p[2]])).copied()).collect())
            }
        };
        let mut info = Vec::with_capacity(modes.omega.len());
        let (mut phi, mut m_phi) = (vec![0.0; n], vec![0.0; n]);
        let (mut part, mut m_part) = (vec![0.0; n], vec![0.0; n]);
        // The kinetic energy of the vertical motion alone, and of its part antisymmetric about the axis.
        let vertical_energy = |phi: &[f64], anti: bool, part: &mut Vec<f64>, m_part: &mut Vec<f64>| -> f64 {
            part.iter_mut().for_each(|v| *v = 0.0);
            if let Some(mirror) = &mirror {
                for (k, m) in mirror.iter().enumerate() {
                    let d = per_node * k + 1;
                    part[d] = match (anti, m) {
                        (false, _) => phi[d],
                        (true, Some(j)) => 0.5 * (phi[d] - phi[per_node * j + 1]),
                        (true, None) => phi[d],
                    };
                }
            }
            mass.apply(part, m_part);
            part.iter().zip(m_part.iter()).map(|(a, b)| a * b).sum()
        };
        for col in 0..modes.omega.len() {
            phi.iter_mut().enumerate().for_each(|(d, v)| *v = modes.shapes[(d, col)]);
            mass.apply(&phi, &mut m_phi);
            // Kinetic energy by direction of translation (x, y[, z]) and Γ = Σ over the vertical dofs.
            let mut share = [0.0; 3];
            let mut gamma = 0.0;
            for d in 0..n {
                let direction = d % per_node;
                if direction < translations {
                    share[direction] += phi[d] * m_phi[d];
                }
                if direction == 1 {
                    gamma += m_phi[d];
                }
            }
            let total: f64 = share.iter().sum();
            // φᵀMφ = 1: what the translations do not hold, the rotations do.
            let kind = match (0..3).find(|&k| share[k] > 0.5 * total) {
                _ if total < 0.5 => Kind::Local,
                Some(0) => Kind::Longitudinal,
                Some(1)
                    if mirror.is_some() && {
                        let all = vertical_energy(&phi, false, &mut part, &mut m_part);
                        vertical_energy(&phi, true, &mut part, &mut m_part) > 0.5 * all
                    } =>
                {
                    Kind::Torsion
                }
                Some(1) => Kind::Vertical,
                Some(2) => Kind::Lateral,
                _ => Kind::Mixed,
            };
            info.push(ModeInfo { kind, vertical_mass: gamma * gamma });
        }
        Ok(info)
    }
}
