//! The table of limits in docs/hardening.md (issue 26: size limits stated in one place) is the code's: every
//! row names a constant and gives its value, and every constant of the table is there.

use std::path::Path;

/// The constants of the table, by the name the documentation gives them.
fn constants() -> Vec<(&'static str, f64)> {
    use vbi_scenario::bridge_files as files;
    vec![
        ("vbi_scenario::MAX_CONTACTS", vbi_scenario::MAX_CONTACTS as f64),
        ("vbi_scenario::MAX_MODES", vbi_scenario::MAX_MODES as f64),
        ("vbi_scenario::MAX_POINTS", vbi_scenario::MAX_POINTS as f64),
        ("vbi_scenario::MAX_STEPS", vbi_scenario::MAX_STEPS),
        ("vbi_scenario::MAX_CONTACT_FORCE", vbi_scenario::MAX_CONTACT_FORCE),
        ("vbi_scenario::MAX_CONTACT_POSITION", vbi_scenario::MAX_CONTACT_POSITION),
        ("vbi_cosim::simulate::MAX_STEPS", vbi_cosim::simulate::MAX_STEPS),
        ("vbi_cosim::import::fmu::MAX_UNPACKED_BYTES", vbi_cosim::import::fmu::MAX_UNPACKED_BYTES as f64),
        ("vbi_cosim::import::fmu::MAX_ENTRIES", vbi_cosim::import::fmu::MAX_ENTRIES as f64),
        ("vbi_cosim::import::fmu::MAX_XML_BYTES", vbi_cosim::import::fmu::MAX_XML_BYTES as f64),
        ("vbi_bridge_files::MAX_FILE_BYTES", files::MAX_FILE_BYTES as f64),
        ("vbi_bridge_files::modes::MAX_STATIONS", files::modes::MAX_STATIONS as f64),
        ("vbi_bridge_files::modes::MAX_MODES", files::modes::MAX_MODES as f64),
        ("vbi_bridge_files::modes::MAX_VALUES", files::modes::MAX_VALUES as f64),
        ("vbi_bridge_files::frame::MAX_NODES", files::frame::MAX_NODES as f64),
        ("vbi_bridge_files::frame::MAX_PLANE_NODES", files::frame::MAX_PLANE_NODES as f64),
        ("vbi_bridge_files::frame::MAX_MEMBERS", files::frame::MAX_MEMBERS as f64),
        ("vbi::accelerations::MAX_RECORD_BYTES", vbi::accelerations::MAX_RECORD_BYTES as f64),
        ("vbi_comfort::MAX_SAMPLES", vbi_comfort::MAX_SAMPLES as f64),
        ("vbi_comfort::MAX_INTERVAL", vbi_comfort::MAX_INTERVAL),
        ("vbi_comfort::MAX_ACCELERATION", vbi_comfort::MAX_ACCELERATION),
        ("vbi_track::spec::MAX_SEED", vbi_scenario::track::spec::MAX_SEED as f64),
    ]
}

#[test]
fn the_readme_states_every_limit_as_the_code_has_it() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/hardening.md")).unwrap();
    let table = readme.split("## Limits").nth(1).expect("docs/hardening.md has a Limits section");
    let table = table.split("\n## ").next().unwrap();
    let rows: Vec<(String, f64)> = table
        .lines()
        .filter_map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            let name = cells.get(1)?.strip_prefix('`')?.strip_suffix('`')?;
            Some((name.to_string(), cells.get(2)?.parse().ok()?))
        })
        .collect();
    let code = constants();
    for (name, value) in &rows {
        let known = code
            .iter()
            .find(|(n, _)| n == name)
            .unwrap_or_else(|| panic!("docs/hardening.md names {name}, not in the table's code"));
        assert_eq!(*value, known.1, "{name}: docs/hardening.md {value}, code {}", known.1);
    }
    for (name, _) in &code {
        assert!(rows.iter().any(|(n, _)| n == name), "docs/hardening.md's limits leave out {name}");
    }
}
