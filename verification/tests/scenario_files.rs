//! Every scenario in scenarios/ parses, validates and maps onto the reference as its text says.

use std::path::Path;

use vbi_scenario::{BridgeModel, Scenario, TrainModel};
use vbi_verification::komen2016::script_inertia;
use vbi_verification::scenario_reference::reference_problem;

fn load(name: &str) -> Scenario {
    let path = format!("{}/../scenarios/{name}", env!("CARGO_MANIFEST_DIR"));
    Scenario::load(Path::new(&path)).unwrap()
}

#[test]
fn all_scenarios_load() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let s = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
            // The reference covers every scenario on the beam, with any train; it refuses the arches
            // by name (they are checked against the thesis's Ansys runs, tests/arch_passages.rs).
            if s.bridge.model == BridgeModel::Beam {
                let (c, _) = reference_problem(&s).unwrap();
                assert_eq!(c.vehicle_contacts().len() + c.forces.len(), s.contact_count(), "{}", path.display());
            } else {
                let refused = reference_problem(&s).err().map(|e| e.to_string()).unwrap_or_default();
                assert!(refused.contains("simply supported beam"), "{}: {refused}", path.display());
            }
            count += 1;
        }
    }
    assert!(count >= 9);
}

#[test]
fn thesis_cases_have_the_stated_data() {
    let (c, o) = reference_problem(&load("thesis-e1-single-25m.toml")).unwrap();
    assert_eq!(c.beam.bending_stiffness, 2.87e9 * 2.90);
    assert_eq!((c.beam.modes, c.masses.len(), o.end, o.step), (10, 1, 1.8, 1e-3));
    let (c, _) = reference_problem(&load("thesis-e1-single-25m-script-inertia.toml")).unwrap();
    assert!((c.beam.bending_stiffness / (2.87e9 * script_inertia()) - 1.0).abs() < 1e-15);
    for length in [25.0, 50.0, 75.0] {
        let (c, o) = reference_problem(&load(&format!("thesis-k2-two-{length}m.toml"))).unwrap();
        assert_eq!(c.beam.length, length);
        assert!((c.beam.bending_stiffness / (8.67e10 * script_inertia()) - 1.0).abs() < 1e-15);
        assert_eq!(c.masses[1].offset - c.masses[0].offset, 8.0);
        assert!((o.end - 2.0 * (length + 8.0) / 27.78).abs() < 1e-5);
    }
}

/// The VIRM-6 preset maps onto 12 contacts as each train model has them (App. C.3): 1-DOF masses with
/// the frame and wheelsets unsprung, 2-DOF bogies, or six coaches with bogies 20 m apart.
#[test]
fn the_virm6_preset_maps_onto_each_train_model() {
    let coach = load("virm6-coach-25m.toml");
    let (c, _) = reference_problem(&coach).unwrap();
    assert_eq!((c.coaches.len(), c.bogies.len(), c.masses.len()), (6, 0, 0));
    assert_eq!(c.coaches[0].half_bogie_distance, 10.0);
    assert_eq!(c.coaches[5].offset, 5.0 * 26.6);
    let with_model = |model: TrainModel| {
        let mut s = coach.clone();
        s.train.model = model;
        reference_problem(&s).unwrap().0
    };
    let two = with_model(TrainModel::TwoDof);
    assert_eq!(two.bogies.len(), 12);
    assert_eq!(
        (two.bogies[1].body_mass, two.bogies[1].frame_mass, two.bogies[1].wheelset_mass),
        (25_750.0, 8620.0, 2400.0)
    );
    let one = with_model(TrainModel::OneDof);
    assert_eq!(one.masses.len(), 12);
    assert_eq!(
        (one.masses[1].mass, one.masses[1].unsprung_mass, one.masses[1].stiffness),
        (25_750.0, 11_020.0, 920_000.0)
    );
    let contacts: Vec<f64> = c.vehicle_contacts().iter().map(|k| k.offset).collect();
    assert_eq!(contacts, coach.contact_offsets());
}
