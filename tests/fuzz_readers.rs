//! Fuzz targets (issue 13): the scenario parser, the modelDescription reader, the SSP reader, the
//! FMU states' deserialization, and (issues 24, 26) the modes and frame files' readers, the comfort
//! reader and the studies' case files, fed random bytes and random mutations of valid inputs (flipped,
//! inserted and deleted bytes, numbers replaced by extremes) by proptest, 256 cases each (more with
//! PROPTEST_CASES). Each input is accepted or refused with a message; nothing panics, no FMU call ends
//! in fmi2Fatal, and what is accepted keeps the reader's promises (a scenario that validates has a
//! finite run of bounded size; a system's connections name its components; a restored state steps
//! and answers finite values, or the FMU refuses).

mod common;

use std::ffi::c_char;
use std::io::Write;

use proptest::prelude::*;
use vbi_fmi2::Model;
use vbi_fmi2::entry;
use vbi_fmi2::ffi::{Fmi2Component, Fmi2Status};

/// One change to a byte string, at a position taken modulo its length.
#[derive(Clone, Debug)]
enum Mutation {
    Flip(usize, u8),
    Insert(usize, Vec<u8>),
    Delete(usize, usize),
    /// The number (digits, signs, dots, exponents) around the position replaced by an extreme.
    Extreme(usize, &'static str),
}

const EXTREMES: &[&str] = &[
    "1e308",
    "-1e308",
    "1e-320",
    "0",
    "-0",
    "nan",
    "inf",
    "-inf",
    "NaN",
    "1e999",
    "99999999999999999999999",
    "-1",
    "",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1u8..=255).prop_map(|(p, b)| Mutation::Flip(p, b)),
        (
            any::<usize>(),
            prop::collection::vec(prop::sample::select(b"[]=.,\"'<>/ \n-+e0123456789abxyz\\{}#&;".to_vec()), 1..6)
        )
            .prop_map(|(p, b)| Mutation::Insert(p, b)),
        (any::<usize>(), 1usize..40).prop_map(|(p, n)| Mutation::Delete(p, n)),
        (any::<usize>(), prop::sample::select(EXTREMES)).prop_map(|(p, e)| Mutation::Extreme(p, e)),
    ]
}

fn mutated(original: &[u8], mutations: &[Mutation]) -> Vec<u8> {
    let mut b = original.to_vec();
    for m in mutations {
        let n = b.len().max(1);
        match m {
            Mutation::Flip(p, x) => {
                if !b.is_empty() {
                    b[p % n] ^= x;
                }
            }
            Mutation::Insert(p, bytes) => {
                let at = p % (b.len() + 1);
                b.splice(at..at, bytes.iter().copied());
            }
            Mutation::Delete(p, k) => {
                let at = p % n;
                let end = (at + k).min(b.len());
                b.drain(at.min(b.len())..end);
            }
            Mutation::Extreme(p, e) => {
                let number = |c: u8| c.is_ascii_digit() || b"+-.eE".contains(&c);
                let mut at = p % n;
                while at < b.len() && !b[at].is_ascii_digit() {
                    at += 1;
                }
                if at < b.len() {
                    let (mut start, mut end) = (at, at);
                    while start > 0 && number(b[start - 1]) {
                        start -= 1;
                    }
                    while end < b.len() && number(b[end]) {
                        end += 1;
                    }
                    b.splice(start..end, e.bytes());
                }
            }
        }
    }
    b
}

fn scenario_texts() -> Vec<String> {
    let folder = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios");
    let mut texts: Vec<String> = std::fs::read_dir(folder)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect();
    texts.sort();
    texts
}

fn config() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/virm6-coach-25m.toml")).unwrap()
}

fn cases() -> ProptestConfig {
    common::proptest_config(256)
}

/// A small modes file with slopes on one mode and not on the other, its damping given once.
const MODES_FILE: &str = r#"{"description": "fuzz", "length": 20.0, "stations": [0.0, 5.0, 10.0, 15.0, 20.0], "modes": [{"frequency_hz": 4.5, "shape": [0.0, 0.0045, 0.0064, 0.0045, 0.0], "slope": [0.0014, 0.001, 0.0, -0.001, -0.0014], "damping_ratio": 0.02}, {"frequency_hz": 18.0, "shape": [0.0, 0.0064, 0.0, -0.0064, 0.0]}]}"#;

/// A results CSV of two body columns and a measurement file (`time;acceleration`), 2 s at 200 Hz.
fn records() -> [String; 2] {
    let mut csv = String::from("time,vehicle.body[1].a,vehicle.body[2].a\n");
    let mut measured = String::new();
    for k in 0..400 {
        let t = k as f64 * 0.005;
        let a = 0.3 * (std::f64::consts::TAU * 1.2 * t).sin();
        csv += &format!("{t},{a},{}\n", 0.5 * a);
        measured += &format!("{t};{a}\n");
    }
    [csv, measured]
}

/// A case file of a speed study (as `vbi sweep` writes it).
fn case() -> vbi_system::sweep::CaseResult {
    use vbi_system::sweep::{BodyPoint, CaseResult, Parameter, PointPeaks};
    CaseResult {
        index: 0,
        cases: 1,
        parameter: Parameter::SpeedKmh,
        value: 125.0,
        midspan_peak: 0.012,
        bodies: vec![
            BodyPoint { name: "vehicle.body[1].a".into(), peak: 0.14, wb_rms: 0.05 },
            BodyPoint { name: "vehicle.body[2].a".into(), peak: 0.11, wb_rms: 0.04 },
        ],
        peak: 0.14,
        governing: "vehicle.body[1].a".into(),
        wb_rms: 0.05,
        points: vec![PointPeaks { name: "bridge.point[1]".into(), u_peak: 0.011, a_peak: 0.3 }],
    }
}

fn frame_file() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/frames/viaduct-2span-pier.toml")).unwrap()
}

proptest! {
    #![proptest_config(cases())]

    /// A modes file is refused with a place, or read into track modes that keep its promises: finite
    /// shapes and frequencies, the file's length, its modes up to the cut-off.
    #[test]
    fn the_modes_file_reader_refuses_or_reads(edits in prop::collection::vec(mutation(), 1..8)) {
        let text = String::from_utf8_lossy(&mutated(MODES_FILE.as_bytes(), &edits)).into_owned();
        match vbi_scenario::bridge_files::ModesFile::parse(&text) {
            Err(fault) => prop_assert!(!fault.reason.is_empty()),
            Ok(file) => {
                let track = vbi_structure::imported::track_modes(&file, 2000, None);
                let track = track.map_err(|e| TestCaseError::fail(format!("a checked file failed: {e}")))?;
                prop_assert_eq!(track.modes(), file.modes.len());
                prop_assert!((track.span() - file.length).abs() <= 1e-9 * file.length);
                for n in 0..track.modes() {
                    prop_assert!(track.omega(n).is_finite() && track.omega(n) > 0.0);
                    for k in 0..track.nodes() {
                        prop_assert!(track.nodal(k, n).iter().all(|v| v.is_finite()), "{}", text);
                    }
                }
            }
        }
    }

    /// A record read for `vbi comfort` (a results CSV or a measurement file, mutated) is refused, or
    /// its samples are finite and evenly spaced; its assessment refuses a sample beyond 100 g, or
    /// gives finite measures.
    #[test]
    fn the_comfort_reader_refuses_or_reads(which in 0usize..2, edits in prop::collection::vec(mutation(), 1..8)) {
        let dir = tempfile::tempdir().unwrap();
        let name = if which == 0 { "run.csv" } else { "trip.txt" };
        let path = dir.path().join(name);
        std::fs::write(&path, mutated(records()[which].as_bytes(), &edits)).unwrap();
        if let Ok(records) = vbi::accelerations::read(&path, &[]) {
            for r in records {
                prop_assert!(r.dt.is_finite() && r.dt > 0.0 && r.start.is_finite(), "{}: dt {}", r.name, r.dt);
                prop_assert!(r.values.iter().all(|v| v.is_finite()), "{}", r.name);
                // The assessment refuses a sample beyond 100 g, or rates one within with finite measures.
                let within = r.values.iter().all(|v| v.abs() <= vbi_comfort::MAX_ACCELERATION);
                match r.assess() {
                    Ok(a) => {
                        prop_assert!(within, "a sample beyond 100 g was rated");
                        prop_assert!([a.peak, a.rms, a.wb_rms, a.vdv].iter().all(|v| v.is_finite() && *v >= 0.0));
                    }
                    Err(e) => prop_assert!(!e.to_string().is_empty()),
                }
            }
        }
    }

    /// A study's case file, mutated, is refused by the merge, or read back consistent: measures
    /// finite and not negative, the top-level peak its body points' largest.
    #[test]
    fn the_sweep_case_reader_refuses_or_reads(edits in prop::collection::vec(mutation(), 1..8)) {
        let dir = tempfile::tempdir().unwrap();
        let text = serde_json::to_string_pretty(&case()).unwrap();
        std::fs::write(vbi_system::sweep::case_file(dir.path(), 0), mutated(text.as_bytes(), &edits)).unwrap();
        if let Ok(cases) = vbi_system::sweep::read_cases(dir.path(), &[125.0]) {
            for c in cases {
                let top = c.bodies.iter().map(|b| b.peak).fold(0.0, f64::max);
                prop_assert!(c.peak == top && c.midspan_peak.is_finite() && c.midspan_peak >= 0.0);
                prop_assert!(c.points.iter().all(|p| p.u_peak.is_finite() && p.a_peak.is_finite() && p.u_peak >= 0.0));
            }
        }
    }

    /// A frame file is refused with a place, or becomes a model whose track starts at its first node
    /// and whose checks pass; nothing panics.
    #[test]
    fn the_frame_file_reader_refuses_or_builds(edits in prop::collection::vec(mutation(), 1..8)) {
        let text = String::from_utf8_lossy(&mutated(frame_file().as_bytes(), &edits)).into_owned();
        if let Ok(file) = vbi_scenario::bridge_files::FrameFile::parse(&text, false) {
            match vbi_structure::frame_file::model_of(&file) {
                Ok((model, track)) => {
                    prop_assert_eq!(track, file.track.clone());
                    prop_assert!(model.mass().is_finite() && model.mass() > 0.0);
                }
                Err(fault) => prop_assert!(!fault.reason.is_empty()),
            }
        }
    }

    #[test]
    fn the_scenario_parser_accepts_only_runnable_scenarios(which in 0usize..64, edits in prop::collection::vec(mutation(), 1..8)) {
        let texts = scenario_texts();
        let text = String::from_utf8_lossy(&mutated(texts[which % texts.len()].as_bytes(), &edits)).into_owned();
        if let Ok(s) = vbi_scenario::Scenario::parse(&text, "fuzz") {
            let (end, step) = (s.end_time(), s.run.step);
            prop_assert!(end.is_finite() && end > 0.0 && step > 0.0 && end / step <= vbi_scenario::MAX_STEPS, "{text}");
            prop_assert!(s.bridge.modes >= 1 && s.bridge.modes <= vbi_scenario::MAX_MODES);
        }
    }

    #[test]
    fn the_scenario_parser_survives_random_bytes(bytes in prop::collection::vec(any::<u8>(), 0..2000)) {
        let _ = vbi_scenario::Scenario::parse(&String::from_utf8_lossy(&bytes), "fuzz");
    }

    #[test]
    fn the_model_description_reader_refuses_or_reads(vehicle in any::<bool>(), edits in prop::collection::vec(mutation(), 1..8)) {
        let config = config();
        let xml = if vehicle {
            vbi_fmi2::description::model_description(&vehicle::VehicleFmu::from_config(&config).unwrap(), &config)
        } else {
            vbi_fmi2::description::model_description(&vbi_bridge_model::BridgeFmu::from_config(&config).unwrap(), &config)
        };
        let text = String::from_utf8_lossy(&mutated(xml.as_bytes(), &edits)).into_owned();
        match vbi_cosim::ModelDescription::parse(&text, "fuzz") {
            // What is read keeps the reader's promise: every output and every dependency it lists
            // is a declared variable's value reference.
            Ok(d) => {
                let declared = |vr: u32| d.variables.iter().any(|v| v.value_reference == vr);
                for (output, dependencies) in &d.output_dependencies {
                    prop_assert!(declared(*output), "output {output} is not declared");
                    if let vbi_cosim::import::description::Dependencies::Only(list) = dependencies {
                        prop_assert!(list.iter().all(|&vr| declared(vr)), "a dependency of {output} is not declared");
                    }
                }
            }
            // A refusal says why, and the unchanged description is never refused.
            Err(e) => {
                prop_assert!(text != xml, "the FMU's own description was refused: {e}");
                prop_assert!(e.to_string().starts_with("fuzz"), "the message does not name its origin: {e}");
            }
        }
    }

    #[test]
    fn the_ssp_reader_refuses_or_reads(edits in prop::collection::vec(mutation(), 1..8), whole in any::<bool>()) {
        let ssd = system_structure().to_ssd();
        let text = mutated(ssd.as_bytes(), &edits);
        if whole {
            // The archive itself mutated (its zip structure, not only the text in it).
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("fuzz.ssp");
            std::fs::write(&path, mutated(&zipped(ssd.as_bytes()), &edits)).unwrap();
            let _ = vbi_cosim::ssp::SystemStructure::read_ssp(&path);
        } else if let Ok(s) = vbi_cosim::ssp::SystemStructure::from_ssd(&String::from_utf8_lossy(&text), "fuzz") {
            for c in &s.connections {
                for (element, connector) in [&c.from, &c.to] {
                    let component = s.components.iter().find(|k| &k.name == element);
                    prop_assert!(component.is_some_and(|k| k.connectors.iter().any(|(n, _)| n == connector)));
                }
            }
        }
    }

    #[test]
    fn damaged_bridge_states_are_refused(edits in prop::collection::vec(mutation(), 1..6)) {
        restore::<vbi_bridge_model::BridgeFmu>(&edits, false)?;
    }

    #[test]
    fn damaged_vehicle_states_are_refused(edits in prop::collection::vec(mutation(), 1..6)) {
        restore::<vehicle::VehicleFmu>(&edits, false)?;
    }

    #[test]
    fn forged_bridge_states_are_refused_or_stay_finite(edits in prop::collection::vec(mutation(), 1..6)) {
        restore::<vbi_bridge_model::BridgeFmu>(&edits, true)?;
    }

    #[test]
    fn forged_vehicle_states_are_refused_or_stay_finite(edits in prop::collection::vec(mutation(), 1..6)) {
        restore::<vehicle::VehicleFmu>(&edits, true)?;
    }
}

fn system_structure() -> vbi_cosim::ssp::SystemStructure {
    use vbi_cosim::ssp::{Component, SspConnection, SystemStructure};
    let component = |name: &str, connectors: &[(&str, &str)]| Component {
        name: name.into(),
        source: format!("resources/{name}.fmu"),
        connectors: connectors.iter().map(|(n, k)| (n.to_string(), k.to_string())).collect(),
        parameters: vec![("speed".into(), 27.78)],
    };
    SystemStructure {
        name: "fuzz".into(),
        components: vec![
            component("vehicle", &[("contact[1].force", "output"), ("contact[1].u", "input")]),
            component("bridge", &[("contact[1].force", "input"), ("contact[1].u", "output")]),
        ],
        connections: vec![
            SspConnection {
                from: ("vehicle".into(), "contact[1].force".into()),
                to: ("bridge".into(), "contact[1].force".into()),
            },
            SspConnection {
                from: ("bridge".into(), "contact[1].u".into()),
                to: ("vehicle".into(), "contact[1].u".into()),
            },
        ],
        stop_time: Some(1.0),
        start_time: 0.0,
        step: Some(1e-3),
    }
}

fn zipped(ssd: &[u8]) -> Vec<u8> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    zip.start_file("SystemStructure.ssd", zip::write::SimpleFileOptions::default()).unwrap();
    zip.write_all(ssd).unwrap();
    zip.finish().unwrap().into_inner()
}

/// An initialized instance of M for the VIRM-6 configuration, stepped 20 ms with loads on.
fn stepped<M: Model>() -> Fmi2Component {
    let c = common::initialized_instance::<M>(&config());
    for k in 0..20 {
        assert_eq!(entry::do_step::<M>(c, k as f64 * 1e-3, 1e-3), Fmi2Status::Ok);
    }
    c
}

/// A serialized state of M mutated (damaged), and, if `reseal`, given a matching checksum again (a
/// forged state, past the integrity check, that tests the decoding and what the FMU does with its
/// values). A damaged state that differs from the good one is refused with fmi2Error. A forged one
/// is refused (fmi2Error) or, if accepted, the instance set to it steps and answers every variable
/// with finite values or refuses. No call ends in fmi2Fatal.
fn restore<M: Model>(edits: &[Mutation], reseal: bool) -> Result<(), TestCaseError> {
    use sha2::{Digest, Sha256};
    let c = stepped::<M>();
    let good = common::serialized_state::<M>(c);
    let (tag, digest) = (8, 32);
    let bytes = if reseal {
        let mut body = good[..tag].to_vec();
        body.extend(mutated(&good[tag..good.len() - digest], edits));
        let sum = Sha256::digest(&body);
        body.extend_from_slice(&sum);
        body
    } else {
        mutated(&good, edits)
    };
    let data: Vec<c_char> = bytes.iter().map(|&b| b as c_char).collect();
    let mut state = std::ptr::null_mut();
    let status = unsafe { entry::deserialize_fmu_state::<M>(c, data.as_ptr(), data.len(), &mut state) };
    prop_assert_ne!(status, Fmi2Status::Fatal);
    if !reseal && bytes != good {
        prop_assert_eq!(status, Fmi2Status::Error, "a damaged state passed the integrity check");
    }
    if status == Fmi2Status::Ok && bytes != good {
        let restored = unsafe { entry::set_fmu_state::<M>(c, state) };
        prop_assert_ne!(restored, Fmi2Status::Fatal);
        if restored == Fmi2Status::Ok {
            let n = M::from_config(&config()).unwrap().variables().len() as u32;
            let vrs: Vec<u32> = (0..n).collect();
            let mut values = vec![0.0; vrs.len()];
            for t in [0.02, 0.021] {
                let stepped = entry::do_step::<M>(c, t, 1e-3);
                prop_assert_ne!(stepped, Fmi2Status::Fatal);
                let got = unsafe { entry::get_real::<M>(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
                prop_assert_ne!(got, Fmi2Status::Fatal);
                if got == Fmi2Status::Ok {
                    prop_assert!(values.iter().all(|v| v.is_finite()));
                }
            }
        }
    }
    unsafe {
        if !state.is_null() {
            entry::free_fmu_state::<M>(c, &mut state);
        }
        entry::free_instance::<M>(c);
    }
    Ok(())
}
