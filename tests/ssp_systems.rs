//! SSP systems that are not what they say (issue 13, classes 3 and 7): two components of one name, a
//! component whose FMU lies outside the archive (`../…` or an absolute path, even one that exists),
//! a component joined to itself, an input fed twice, a connection to an unknown element, no
//! components. Each is refused with a message that names the archive and the fault; none panics, and
//! the archive they were made from runs. With --allow-outside-fmus a component outside the archive is
//! loaded, with a note naming it, and runs as the archive's own.

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

fn vbi(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vbi")).args(args).env("RUST_BACKTRACE", "0").output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// The .ssp of the App. E.1.3 case, as `vbi run --ssp` writes it.
fn base_ssp(dir: &Path) -> PathBuf {
    let scenario = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/thesis-e1-single-25m.toml");
    let (ssp, csv) = (dir.join("base.ssp"), dir.join("base.csv"));
    let (ok, err) = vbi(&["run", scenario, "--quiet", "--out", csv.to_str().unwrap(), "--ssp", ssp.to_str().unwrap()]);
    assert!(ok, "{err}");
    ssp
}

/// A copy of `ssp` whose SystemStructure.ssd is `edit`ed.
fn edited(ssp: &Path, out: &Path, edit: impl Fn(String) -> String) {
    common::with_entry_edited(ssp, out, "SystemStructure.ssd", edit);
}

/// The archive's Bridge.fmu, copied out to `to`.
fn bridge_fmu_of(ssp: &Path, to: &Path) {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(ssp).unwrap()).unwrap();
    let mut bytes = Vec::new();
    archive.by_name("resources/Bridge.fmu").unwrap().read_to_end(&mut bytes).unwrap();
    std::fs::write(to, bytes).unwrap();
}

/// The text between the first `<tag` and its closing `</tag>` (inclusive), removed.
fn without(ssd: &str, tag: &str) -> String {
    let (open, close) = (format!("<{tag}"), format!("</{tag}>"));
    let start = ssd.find(&open).unwrap();
    let end = ssd[start..].find(&close).unwrap() + start + close.len();
    format!("{}{}", &ssd[..start], &ssd[end..])
}

fn connection(from: &str, output: &str, to: &str, input: &str) -> String {
    format!(
        "<ssd:Connection startElement=\"{from}\" startConnector=\"{output}\" endElement=\"{to}\" endConnector=\"{input}\"/>"
    )
}

/// A connection added before the closing tag of the connections.
fn with_connection(ssd: String, extra: &str) -> String {
    ssd.replacen("</ssd:Connections>", &format!("{extra}\n</ssd:Connections>"), 1)
}

#[test]
fn systems_that_are_not_what_they_say_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let base = base_ssp(dir.path());
    let csv = dir.path().join("out.csv");
    let csv = csv.to_str().unwrap();
    let (ok, err) = vbi(&["run", base.to_str().unwrap(), "--quiet", "--out", csv]);
    assert!(ok, "the archive the cases are made from runs: {err}");

    // An FMU that exists, outside the archive: still not loaded.
    let outside = dir.path().join("Bridge.fmu");
    bridge_fmu_of(&base, &outside);
    let absolute = outside.display().to_string();
    type Edit = Box<dyn Fn(String) -> String>;
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "duplicate",
            Box::new(|s: String| s.replace("name=\"bridge\"", "name=\"vehicle\"")),
            "two components are called `vehicle`",
        ),
        ("parent", Box::new(|s: String| s.replace("resources/Bridge.fmu", "../Bridge.fmu")), "outside the archive"),
        (
            "parent-inside",
            Box::new(|s: String| s.replace("resources/Bridge.fmu", "resources/../../Bridge.fmu")),
            "outside the archive",
        ),
        ("absolute", Box::new(move |s: String| s.replace("resources/Bridge.fmu", &absolute)), "outside the archive"),
        (
            "itself",
            Box::new(|s| with_connection(s, &connection("bridge", "contact[1].u", "bridge", "contact[1].force"))),
            "joins a simulator to itself",
        ),
        (
            "twice",
            Box::new(|s| with_connection(s, &connection("bridge", "midspan.u", "vehicle", "contact[1].u"))),
            "is fed twice",
        ),
        (
            "unknown",
            Box::new(|s| with_connection(s, &connection("wagon", "x", "vehicle", "contact[1].u"))),
            "unknown element `wagon`",
        ),
        (
            "none",
            Box::new(|s: String| without(&without(&without(&s, "ssd:Component"), "ssd:Component"), "ssd:Connections")),
            "no components",
        ),
    ];
    for (name, edit, expected) in cases {
        let ssp = dir.path().join(format!("{name}.ssp"));
        edited(&base, &ssp, edit);
        let (ok, err) = vbi(&["run", ssp.to_str().unwrap(), "--quiet", "--out", csv]);
        assert!(!ok, "{name}: accepted");
        assert!(err.contains(expected), "{name}: {err}");
        assert!(err.contains(&format!("{name}.ssp")), "{name}: the message names the archive: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
}

/// A system of one component (the bridge alone, its inputs at their start values) runs: a system
/// need not be coupled to be run.
#[test]
fn a_system_of_one_component_runs() {
    let dir = tempfile::tempdir().unwrap();
    let base = base_ssp(dir.path());
    let ssp = dir.path().join("alone.ssp");
    edited(&base, &ssp, |s| without(&without(&s, "ssd:Component"), "ssd:Connections"));
    let csv = dir.path().join("alone.csv");
    let (ok, err) = vbi(&["run", ssp.to_str().unwrap(), "--quiet", "--out", csv.to_str().unwrap(), "--end", "0.1"]);
    assert!(ok, "{err}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let last = text.lines().last().unwrap();
    assert!(last.starts_with("0.1"), "the run reaches its end: {last}");
    assert!(
        last.split(',').skip(1).all(|v| v.parse::<f64>().unwrap() == 0.0),
        "an unloaded bridge stays at rest: {last}"
    );
}

/// The user may allow an FMU outside the archive: `../Bridge.fmu` beside the .ssp, or an absolute
/// path; the run then says so and gives the same numbers as the archive's own FMU.
#[test]
fn an_fmu_outside_the_archive_runs_when_allowed() {
    let dir = tempfile::tempdir().unwrap();
    let base = base_ssp(dir.path());
    let nested = dir.path().join("nested");
    std::fs::create_dir(&nested).unwrap();
    let outside = dir.path().join("Bridge.fmu");
    bridge_fmu_of(&base, &outside);
    let reference = dir.path().join("inside.csv");
    let (ok, err) = vbi(&["run", base.to_str().unwrap(), "--quiet", "--out", reference.to_str().unwrap()]);
    assert!(ok, "{err}");
    let absolute = outside.display().to_string();
    for (name, source) in [("parent", "../Bridge.fmu".to_string()), ("absolute", absolute)] {
        let ssp = nested.join(format!("{name}.ssp"));
        edited(&base, &ssp, |s| s.replace("resources/Bridge.fmu", &source));
        let csv = dir.path().join(format!("{name}.csv"));
        let (ok, err) = vbi(&["run", ssp.to_str().unwrap(), "--out", csv.to_str().unwrap(), "--allow-outside-fmus"]);
        assert!(ok, "{name}: {err}");
        assert!(err.contains("outside the archive") && err.contains(&source), "{name}: the run says so: {err}");
        assert_eq!(std::fs::read(&csv).unwrap(), std::fs::read(&reference).unwrap(), "{name}: the same numbers");
    }
}

/// The scenario's step goes into the archive as its DefaultExperiment's step (the Open Simulation
/// Platform's annotation), and `vbi run` of the archive takes it: the archive's run (in the
/// scenario's order, bridge first) equals the scenario's at 2 ms, row for row, with no --step given
/// (issue 25): to the bit until the wheel leaves the beam at 0.9 s, an event the scenario's run
/// steps to and the archive does not know of, and to rounding after it.
#[test]
fn the_archive_carries_its_step() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/thesis-e1-single-25m.toml");
    let (ssp, direct, from_ssp) = (dir.path().join("s.ssp"), dir.path().join("a.csv"), dir.path().join("b.csv"));
    let (ok, err) = vbi(&[
        "run",
        scenario,
        "--quiet",
        "--step",
        "0.002",
        "--out",
        direct.to_str().unwrap(),
        "--ssp",
        ssp.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let mut ssd = String::new();
    zip::ZipArchive::new(std::fs::File::open(&ssp).unwrap())
        .unwrap()
        .by_name("SystemStructure.ssd")
        .unwrap()
        .read_to_string(&mut ssd)
        .unwrap();
    assert!(ssd.contains("<osp:FixedStepAlgorithm baseStepSize=\"0.002\"/>"), "{ssd}");
    let (ok, err) = vbi(&[
        "run",
        ssp.to_str().unwrap(),
        "--quiet",
        "--order",
        "bridge,vehicle",
        "--out",
        from_ssp.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let column = |path: &Path| -> Vec<(f64, f64)> {
        let mut reader = csv::Reader::from_path(path).unwrap();
        let headers = reader.headers().unwrap().clone();
        let index = headers.iter().position(|h| h == "bridge.midspan.u").unwrap();
        let rows = reader.records().map(|r| r.unwrap());
        rows.map(|r| (r[0].parse().unwrap(), r[index].parse().unwrap())).collect()
    };
    let (a, b) = (column(&direct), column(&from_ssp));
    assert_eq!((a.len(), b.len()), (901, 901), "1.8 s in 2 ms steps and t = 0");
    let peak = a.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
    for (k, (a, b)) in a.iter().zip(&b).enumerate() {
        let same = if a.0 < 0.9 { a == b } else { a.0 == b.0 && (a.1 - b.1).abs() <= 1e-12 * peak };
        assert!(same, "row {k}: {a:?} from the scenario, {b:?} from the archive");
    }
}

/// An FMU unpacked into a folder whose name needs percent-encoding (a space, `%`, `#`) reads its
/// resources: the URI handed to fmi2Instantiate is built by a URL library and decoded by the FMU.
#[test]
fn an_fmu_in_a_folder_with_spaces_and_percent_signs_reads_its_resources() {
    use vbi_cosim::{Fmu, Instance, Simulator};
    let dir = tempfile::tempdir().unwrap();
    let ssp = base_ssp(dir.path());
    let fmu = dir.path().join("Bridge.fmu");
    bridge_fmu_of(&ssp, &fmu);
    let folder = dir.path().join("a b%20c #1");
    zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap().extract(&folder).unwrap();
    let unpacked = Fmu::open_unpacked(&folder).unwrap();
    assert!(unpacked.resource_uri().contains("a%20b%2520c%20%231"), "{}", unpacked.resource_uri());
    let mut bridge = Instance::new(&unpacked, "bridge", false).unwrap();
    bridge.enter_initialization(0.0, None).unwrap();
    bridge.exit_initialization().unwrap();
    bridge.do_step(0.0, 1e-3).unwrap();
}
