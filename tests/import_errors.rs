//! Bad FMUs and bad connections are refused by the master with a message that names the cause.

mod common;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use vbi::coupled::ScenarioFmus;
use vbi_cosim::{Fmu, Instance, Simulator};
use vbi_scenario::Scenario;

fn scenario_text() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/thesis-e1-single-25m.toml")).unwrap()
}

/// Bridge.fmu for the scenario, written into `dir`.
fn bridge_fmu(dir: &Path) -> PathBuf {
    let libraries = vbi::package::fmu_libraries().unwrap();
    let (id, lib) = libraries.iter().find(|(id, _)| id == "Bridge").unwrap();
    vbi::package::package(id, lib, &scenario_text(), dir).unwrap()
}

/// A copy of `fmu` with some entries replaced.
fn rewrite(fmu: &Path, out: &Path, replace: &[(&str, Vec<u8>)]) {
    common::rewritten(fmu, out, |name, data| replace.iter().find(|(n, _)| *n == name).map_or(data, |(_, d)| d.clone()));
}

fn model_description(fmu: &Path) -> String {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut s = String::new();
    std::io::Read::read_to_string(&mut archive.by_name("modelDescription.xml").unwrap(), &mut s).unwrap();
    s
}

fn error_of<T, E: Into<anyhow::Error>>(r: Result<T, E>) -> String {
    let r = r.map_err(Into::into);
    match r {
        Ok(_) => panic!("accepted"),
        Err(e) => format!("{e:#}"),
    }
}

#[test]
fn a_malformed_model_description_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let good = bridge_fmu(dir.path());
    let bad = dir.path().join("bad.fmu");
    rewrite(&good, &bad, &[("modelDescription.xml", b"<fmiModelDescription fmiVersion=\"2.0\"".to_vec())]);
    assert!(error_of(Fmu::open(&bad)).contains("not a valid modelDescription.xml"));
    let no_guid = model_description(&good).replacen(" guid=\"", " guide=\"", 1);
    rewrite(&good, &bad, &[("modelDescription.xml", no_guid.into_bytes())]);
    assert!(error_of(Fmu::open(&bad)).contains("missing required attribute @guid"));
}

#[test]
fn a_guid_mismatch_fails_instantiation_with_the_fmus_message() {
    let dir = tempfile::tempdir().unwrap();
    let good = bridge_fmu(dir.path());
    let xml = model_description(&good);
    let guid = xml.split("guid=\"").nth(1).unwrap().split('"').next().unwrap().to_string();
    let bad = dir.path().join("bad.fmu");
    rewrite(
        &good,
        &bad,
        &[("modelDescription.xml", xml.replace(&guid, "{00000000-0000-0000-0000-000000000000}").into_bytes())],
    );
    let fmu = Fmu::open(&bad).unwrap();
    let e = error_of(Instance::new(&fmu, "bridge", false));
    assert!(e.contains("fmi2Instantiate failed") && e.contains("GUID mismatch"), "{e}");
}

#[test]
fn a_binary_without_a_needed_symbol_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let good = bridge_fmu(dir.path());
    // A library with every FMI function but fmi2DoStep.
    let all = [
        "GetTypesPlatform",
        "GetVersion",
        "SetDebugLogging",
        "Instantiate",
        "FreeInstance",
        "SetupExperiment",
        "EnterInitializationMode",
        "ExitInitializationMode",
        "Terminate",
        "Reset",
        "GetReal",
        "GetInteger",
        "GetBoolean",
        "GetString",
        "SetReal",
        "SetInteger",
        "SetBoolean",
        "SetString",
        "GetFMUstate",
        "SetFMUstate",
        "FreeFMUstate",
        "SerializedFMUstateSize",
        "SerializeFMUstate",
        "DeSerializeFMUstate",
        "GetDirectionalDerivative",
        "SetRealInputDerivatives",
        "GetRealOutputDerivatives",
        "CancelStep",
        "GetStatus",
        "GetRealStatus",
        "GetIntegerStatus",
        "GetBooleanStatus",
        "GetStringStatus",
    ];
    let source: String = all.iter().map(|f| format!("int fmi2{f}(void) {{ return 3; }}\n")).collect();
    let c = dir.path().join("partial.c");
    std::fs::write(&c, source).unwrap();
    let so = dir.path().join("partial.so");
    let status = Command::new("cc").args(["-shared", "-fPIC", "-o"]).arg(&so).arg(&c).status().expect("a C compiler");
    assert!(status.success());
    let bad = dir.path().join("bad.fmu");
    rewrite(&good, &bad, &[("binaries/linux64/Bridge.so", std::fs::read(&so).unwrap())]);
    let e = error_of(Fmu::open(&bad));
    assert!(e.contains("missing FMI function fmi2DoStep"), "{e}");
}

#[test]
fn a_connection_to_a_variable_that_does_not_exist_is_refused() {
    let text = scenario_text();
    let fmus = ScenarioFmus::new(&Scenario::parse(&text, "s").unwrap()).unwrap();
    let sim = fmus.system(false).unwrap();
    let e = error_of(ScenarioFmus::columns(&sim, &["bridge.midspan.w".into()]));
    assert!(e.contains("has no variable `midspan.w`"), "{e}");
    let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args(["run", "scenarios/thesis-e1-single-25m.toml", "--quiet", "--variables", "bridge.nothing"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("has no variable `nothing`"));
}

#[test]
fn the_master_refuses_calls_out_of_order() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::open(&bridge_fmu(dir.path())).unwrap();
    let mut i = Instance::new(&fmu, "bridge", false).unwrap();
    let e = error_of(i.do_step(0.0, 1e-3));
    assert!(e.contains("not allowed while Instantiated"), "{e}");
}

/// An FMU that returns fmi2Error in the middle of a run stops it with the FMU's own message, and the
/// rows recorded until then are on disk.
#[test]
fn an_fmu_error_mid_run_stops_with_its_message_and_keeps_the_record() {
    use vbi_cosim::observer::Recorder;
    use vbi_cosim::scheme::GaussSeidel;
    use vbi_cosim::simulate;
    common::cargo_build(&["-p", "vbi-faulty-fmu"]);
    let dir = tempfile::tempdir().unwrap();
    let libraries = vbi::package::fmu_libraries().unwrap();
    let (_, vehicle_lib) = libraries.iter().find(|(id, _)| id == "Vehicle").unwrap();
    let faulty_lib =
        vehicle_lib.with_file_name(format!("{}faulty{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX));
    let text = scenario_text();
    let vehicle = vbi::package::package("Vehicle", vehicle_lib, &text, dir.path()).unwrap();
    let faulty_dir = dir.path().join("faulty");
    let bridge = vbi::package::package("Bridge", &faulty_lib, &text, &faulty_dir).unwrap();
    let fmus = ScenarioFmus::from_files(&vehicle, &bridge, 1).unwrap();
    let csv = dir.path().join("partial.csv");
    let sink: Box<dyn Write + Send> = Box::new(std::fs::File::create(&csv).unwrap());
    let mut sim = fmus.system(false).unwrap();
    let columns = ScenarioFmus::columns(&sim, &fmus.default_column_names()).unwrap();
    let mut recorder = Recorder::to_csv(columns, 1, sink).unwrap();
    let outcome = simulate(&mut sim, &mut GaussSeidel::two(1, 0), 1e-3, 1.8, &mut [&mut recorder], |_, _| {});
    let kind = outcome.as_ref().err().map(|e| e.root().to_string());
    let e = error_of(outcome);
    assert!(e.contains("fmi2DoStep returned fmi2Error") && e.contains("injected fault at t = 0.5"), "{e}");
    assert!(kind.is_some_and(|k| k.starts_with("bridge: fmi2DoStep")), "the error names the FMU");
    recorder.finish().unwrap();
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count();
    assert_eq!(rows, 1 + 501, "header and the rows for t = 0 … 0.5 s");
}
