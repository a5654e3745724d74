//! Every scenario in scenarios/ parses, validates and maps onto the reference as its text says.

use std::path::Path;

use vbi_scenario::Scenario;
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
            // Presets carry unsprung masses and multi-DOF vehicles, which the reference does not cover.
            if s.train.preset.is_none() {
                reference_problem(&s).unwrap();
            } else {
                assert!(reference_problem(&s).unwrap_err().to_string().contains("train.preset"));
            }
            count += 1;
        }
    }
    assert!(count >= 6);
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
