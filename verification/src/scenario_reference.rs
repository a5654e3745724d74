//! The reference problem of a scenario: a beam with 1-DOF sprung masses and moving forces.

use vbi_reference::{Beam, Crossing, MovingForce, SolveOptions, SprungMass, Tolerances};
use vbi_scenario::{BridgeModel, Scenario};

/// Why a scenario has no reference solution.
#[derive(Debug, thiserror::Error)]
#[error("{key}: {reason}")]
pub struct NotCovered {
    /// The key that puts the scenario outside the reference.
    pub key: String,
    /// Why.
    pub reason: String,
}

/// The crossing and solve options of a (validated) scenario, for the cases the reference covers:
/// `bridge.model = "beam"` with 1-DOF sprung masses and moving forces.
pub fn reference_problem(scenario: &Scenario) -> Result<(Crossing, SolveOptions), NotCovered> {
    let b = &scenario.bridge;
    if b.model != BridgeModel::Beam {
        return Err(NotCovered {
            key: "bridge.model".into(),
            reason: "the reference covers the simply supported beam only (model = \"beam\")".into(),
        });
    }
    if scenario.train.preset.is_some() {
        return Err(NotCovered {
            key: "train.preset".into(),
            reason: "the reference covers explicit 1-DOF sprung masses ([[train.vehicle]]) and moving forces only"
                .into(),
        });
    }
    if let Some(i) = scenario.train.vehicle.iter().position(|v| v.unsprung_mass != 0.0) {
        return Err(NotCovered {
            key: format!("train.vehicle[{}].unsprung_mass", i + 1),
            reason: "the reference has no unsprung (moving) masses".into(),
        });
    }
    let missing = |key: &str| NotCovered { key: key.into(), reason: "is required".into() };
    let crossing = Crossing {
        beam: Beam {
            length: b.length.ok_or_else(|| missing("bridge.length"))?,
            bending_stiffness: b.ei().ok_or_else(|| missing("bridge.EI"))?,
            mass_per_length: b.mass_per_length.ok_or_else(|| missing("bridge.mass_per_length"))?,
            damping_ratio: b.damping_ratio,
            modes: b.modes,
        },
        speed: scenario.train.speed_ms(),
        gravity: scenario.run.gravity,
        masses: scenario
            .train
            .vehicle
            .iter()
            .map(|v| SprungMass { offset: v.offset, mass: v.mass, stiffness: v.stiffness, damping: v.damping })
            .collect(),
        forces: scenario.train.force.iter().map(|f| MovingForce { offset: f.offset, force: f.force }).collect(),
    };
    let options = SolveOptions {
        step: scenario.run.step,
        end: scenario.end_time(),
        tolerances: Tolerances { rtol: scenario.reference.rtol, atol: scenario.reference.atol },
    };
    Ok((crossing, options))
}
