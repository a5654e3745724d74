//! The reference problem of a scenario: a beam with the scenario's train — 1-DOF sprung masses and
//! moving forces, or a preset consist as 1-DOF, 2-DOF or full-coach vehicles.

use vbi_reference::{
    Beam, CoachBogie, Crossing, FullCoach, ModeTable, MovingForce, SolveOptions, SprungMass, Suspension, Tolerances,
    TwoDofBogie,
};
use vbi_scenario::{Bogie, BridgeModel, Consist, Scenario, TrainModel};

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
/// `bridge.model = "beam"` or `"modes"` (the modes file's tabulated shapes) with any train.
pub fn reference_problem(scenario: &Scenario) -> Result<(Crossing, SolveOptions), NotCovered> {
    let b = &scenario.bridge;
    if !matches!(b.model, BridgeModel::Beam | BridgeModel::Modes) {
        return Err(NotCovered {
            key: "bridge.model".into(),
            reason: "the reference covers the simply supported beam and imported modes (model = \"beam\" or \"modes\")"
                .into(),
        });
    }
    if b.rayleigh.is_some() {
        return Err(NotCovered {
            key: "bridge.rayleigh".into(),
            reason: "the reference takes one modal damping ratio for every mode (damping_ratio)".into(),
        });
    }
    if scenario.train.model == TrainModel::CoachAxles {
        return Err(NotCovered {
            key: "train.model".into(),
            reason: "the reference covers one contact per bogie (1dof, 2dof, coach), not coach-axles".into(),
        });
    }
    if scenario.track.as_ref().is_some_and(|t| !t.is_smooth()) {
        return Err(NotCovered {
            key: "track".into(),
            reason: "the reference rides a smooth rail: no irregularity, harmonic, transition or wheel defect".into(),
        });
    }
    let missing = |key: &str| NotCovered { key: key.into(), reason: "is required".into() };
    let beam = match &b.modes_data {
        Some(data) if b.model == BridgeModel::Modes => {
            let (count, max_frequency) = b.cut_off();
            let table = mode_table(data, count, max_frequency)?;
            Beam {
                length: table.span(),
                bending_stiffness: 1.0,
                mass_per_length: 1.0,
                damping_ratio: b.damping_ratio,
                modes: table.modes(),
                table: Some(std::sync::Arc::new(table)),
            }
        }
        _ => Beam {
            table: None,
            length: b.length.ok_or_else(|| missing("bridge.length"))?,
            bending_stiffness: b.ei().ok_or_else(|| missing("bridge.EI"))?,
            mass_per_length: b.mass_per_length.ok_or_else(|| missing("bridge.mass_per_length"))?,
            damping_ratio: b.damping_ratio,
            modes: b.modes,
        },
    };
    let crossing = Crossing::of_masses(
        beam,
        scenario.train.speed_ms(),
        scenario.run.gravity,
        vec![],
        scenario.train.force.iter().map(|f| MovingForce { offset: f.offset, force: f.force }).collect(),
    );
    let crossing = Crossing { points: b.points.clone(), ..crossing };
    let crossing = match scenario.consist() {
        None => Crossing {
            masses: scenario
                .train
                .vehicle
                .iter()
                .map(|v| SprungMass {
                    unsprung_mass: v.unsprung_mass,
                    ..SprungMass::new(v.offset, v.mass, v.stiffness, v.damping)
                })
                .collect(),
            ..crossing
        },
        Some(consist) => with_consist(crossing, &consist, scenario.train.model),
    };
    let options = SolveOptions {
        step: scenario.run.step,
        end: scenario.end_time(),
        tolerances: Tolerances { rtol: scenario.reference.rtol, atol: scenario.reference.atol },
    };
    Ok((crossing, options))
}

/// The modes of a modes file the cut-off keeps (the lowest `modes`, none above `max_frequency`), as
/// the reference's own table.
fn mode_table(
    data: &vbi_scenario::bridge_files::ModesFile,
    modes: usize,
    max_frequency: Option<f64>,
) -> Result<ModeTable, NotCovered> {
    let kept: Vec<_> = data
        .kept(modes, max_frequency)
        .map(|m| (m.shape.clone(), m.slope.clone(), m.frequency_hz, m.damping_ratio))
        .collect();
    let mut stations = data.stations.clone();
    let last = stations.len() - 1;
    stations[last] = data.length;
    ModeTable::new(stations, kept).map_err(|e| NotCovered { key: "bridge.modes_file".into(), reason: e.to_string() })
}

/// The consist's vehicles as the train model has them (thesis App. C.3): a 1-DOF sprung mass per bogie
/// (half the body on the secondary suspension, frame and wheelsets unsprung), a 2-DOF bogie per bogie,
/// or a full coach per coach.
fn with_consist(crossing: Crossing, consist: &Consist, model: TrainModel) -> Crossing {
    let suspension = |s: vbi_scenario::Suspension| Suspension { stiffness: s.stiffness, damping: s.damping };
    let coach_bogie = |b: &Bogie| CoachBogie {
        frame_mass: b.frame_mass,
        wheelset_mass: b.wheelset_mass,
        primary: suspension(b.primary),
        secondary: suspension(b.secondary),
    };
    let halves = || consist.coaches.iter().flat_map(|c| c.bogies.iter().map(move |b| (0.5 * c.body_mass, b)));
    match model {
        TrainModel::OneDof => Crossing {
            masses: halves()
                .map(|(body, b)| SprungMass {
                    unsprung_mass: b.frame_mass + b.wheelset_mass,
                    ..SprungMass::new(b.offset, body, b.secondary.stiffness, b.secondary.damping)
                })
                .collect(),
            ..crossing
        },
        TrainModel::TwoDof => Crossing {
            bogies: halves()
                .map(|(body, b)| TwoDofBogie {
                    offset: b.offset,
                    body_mass: body,
                    frame_mass: b.frame_mass,
                    wheelset_mass: b.wheelset_mass,
                    primary: suspension(b.primary),
                    secondary: suspension(b.secondary),
                })
                .collect(),
            ..crossing
        },
        TrainModel::Coach | TrainModel::CoachAxles => Crossing {
            coaches: consist
                .coaches
                .iter()
                .map(|c| FullCoach {
                    offset: c.bogies[0].offset,
                    body_mass: c.body_mass,
                    pitch_inertia: c.pitch_inertia,
                    half_bogie_distance: 0.5 * (c.bogies[1].offset - c.bogies[0].offset),
                    bogies: [coach_bogie(&c.bogies[0]), coach_bogie(&c.bogies[1])],
                })
                .collect(),
            ..crossing
        },
    }
}
