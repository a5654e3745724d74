//! `vbi verify --quick --out target/verification` (issue 12), the report's quick subset run once by
//! the test command (`scripts/test`; with `scripts/test --full`, `VBI_VERIFY_FULL=1` runs the whole
//! report instead, so that no study runs twice in one command): report.md with its plots, and report.json with
//! every figure's value, reference, tolerance, source and pass, and an exit status of 0 only when no
//! figure fails (each holds, or is a known difference from the thesis with its cause); an output
//! directory that is a file is refused.

use std::process::Command;

/// Whether the whole report is asked for (the long tier).
fn full() -> bool {
    std::env::var_os("VBI_VERIFY_FULL").is_some_and(|v| v == "1")
}

fn verify(out: &std::path::Path, cache: &std::path::Path) -> std::process::Output {
    let quick: &[&str] = if full() { &[] } else { &["--quick"] };
    let mut command = Command::new(env!("CARGO_BIN_EXE_vbi"));
    command.arg("verify").args(quick).arg("--out").arg(out).env("VBI_CACHE_DIR", cache);
    command.output().unwrap()
}

/// The FMU cache's entries by kind: (Vehicle, Bridge, library copies).
fn entries(cache: &std::path::Path) -> (usize, usize, usize) {
    let names: Vec<String> =
        std::fs::read_dir(cache).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    let count = |prefix: &str| names.iter().filter(|n| n.starts_with(prefix)).count();
    (count("Vehicle-"), count("Bridge-"), count("lib-"))
}

/// The structures the quick report runs, one FMU pair each: App. E.1.3's beam with one mass (the
/// convergence, modes, rings and interoperability studies); K.2's two masses on the 25 m beam with
/// one mode; the VIRM-6 on the 25 m beam as 1-DOF, 2-DOF and coach models with the wheelsets on the
/// bridge (rings, energy) and on the vehicle (energy); over the 2D arch the three models with modes
/// to 30 Hz (passages) and the coaches with modes to 15 and 60 Hz (the cut-off study).
const QUICK_STRUCTURES: usize = 13;

/// Whether a figure holds, computed here from its value, reference and tolerance (report.rs's rule,
/// written again: a figure's verdict must follow from what it shows).
fn holds(f: &serde_json::Value) -> bool {
    let (value, reference) = (f["value"].as_f64(), f["reference"].as_f64());
    let (Some(value), Some(reference)) = (value, reference) else { return false };
    let t = f["tolerance"]["value"].as_f64().unwrap_or(f64::NAN);
    value.is_finite()
        && reference.is_finite()
        && match f["tolerance"]["kind"].as_str() {
            Some("absolute") => (value - reference).abs() <= t,
            Some("relative") => (value - reference).abs() <= t * reference.abs(),
            Some("atleast") => value >= reference,
            other => panic!("{}: tolerance kind {other:?}", f["id"]),
        }
}

/// The quick report's known differences from the thesis, each with its cause in the report
/// (docs/bridges.md): a change to this list is a change of what the report finds.
const KNOWN: [&str; 6] = [
    "rings.coach.pitch",
    "passages.arch2d.coach.body",
    "thesis.arch2d.f1",
    "thesis.arch2d.f3",
    "thesis.arch2d.antisymmetric-ansys",
    "passages.arch2d.coach-over-2dof",
];

/// The full report's, beyond the quick one's: the 3D passages.
const KNOWN_IN_FULL: [&str; 4] = [
    "passages.arch3d.1dof.forty-percent",
    "passages.arch3d.2dof.body",
    "passages.arch3d.2dof.forty-percent",
    "passages.arch3d.coach.forty-percent",
];

#[test]
fn the_quick_report_is_written_and_no_figure_fails() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/verification");
    let cache = tempfile::tempdir().unwrap();
    let out = verify(&dir, cache.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    assert_eq!(json["quick"], !full());
    let figures: Vec<&serde_json::Value> =
        json["sections"].as_array().unwrap().iter().flat_map(|s| s["figures"].as_array().unwrap()).collect();
    for f in &figures {
        for key in ["id", "what", "value", "reference", "tolerance", "source", "pass"] {
            assert!(!f[key].is_null(), "{} has no {key}", f["id"]);
        }
        assert_eq!(f["pass"].as_bool(), Some(holds(f)), "{}: its pass does not follow from its numbers", f["id"]);
    }
    // A figure fails unless it holds or is a known difference from the thesis, with its cause.
    let failing: Vec<&str> = figures
        .iter()
        .filter(|f| f["pass"] != true && f["known_difference"].as_str().is_none_or(str::is_empty))
        .map(|f| f["id"].as_str().unwrap())
        .collect();
    assert!(out.status.success() == failing.is_empty(), "exit status and figures disagree: {failing:?}\n{stderr}");
    assert!(failing.is_empty(), "{failing:?}\n{stderr}");
    let mut known: Vec<&str> =
        figures.iter().filter(|f| f["pass"] != true).map(|f| f["id"].as_str().unwrap()).collect();
    known.sort_unstable();
    let mut expected = KNOWN.to_vec();
    if full() {
        expected.extend(KNOWN_IN_FULL);
    }
    expected.sort_unstable();
    assert_eq!(known, expected, "the known differences changed");
    // Every study of the quick subset is there, each with figures of its own.
    for study in [
        "convergence.e13.",
        "convergence.k2",
        "thesis.",
        "modes.",
        "passages.arch2d.",
        "rings.",
        "energy.",
        "mesh.",
        "interop.",
    ] {
        assert!(figures.iter().any(|f| f["id"].as_str().unwrap().starts_with(study)), "no figure of {study}*");
    }
    // The orders of every scheme and degree on App. E.1.3 are their degree plus one.
    for degree in 0..=2 {
        let id = format!("convergence.e13.gauss-seidel-vehicle.degree{degree}.midspan-order");
        let f = figures.iter().find(|f| f["id"] == id.as_str()).unwrap_or_else(|| panic!("no {id}"));
        assert!((f["value"].as_f64().unwrap() - (degree + 1) as f64).abs() <= 0.15, "{f}");
    }
    // One FMU pair per structure, one copy of each library.
    let (vehicles, bridges, libraries) = entries(cache.path());
    println!("the report packaged {vehicles} Vehicle and {bridges} Bridge FMUs, {libraries} library copies");
    assert_eq!((vehicles, bridges, libraries), (vehicles, vehicles, 2));
    if !full() {
        assert_eq!(vehicles, QUICK_STRUCTURES, "the quick report's structures");
    }
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(md.contains("none fails") && md.contains("](plots/convergence-e13.svg)"), "{md}");
    let svg = std::fs::read_to_string(dir.join("plots/convergence-e13.svg")).unwrap();
    assert!(svg.starts_with("<svg"), "an SVG");
    for degree in 0..=2 {
        for scheme in ["Jacobi", "Gauss–Seidel, vehicle first", "implicit, IQN-ILS"] {
            assert!(svg.contains(&format!("{scheme}, degree {degree}")), "no line of {scheme}, degree {degree}");
        }
    }
}

#[test]
fn an_output_directory_that_is_a_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("taken");
    std::fs::write(&file, "an input").unwrap();
    let cache = tempfile::tempdir().unwrap();
    let out = verify(&file, cache.path());
    assert!(!out.status.success());
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "an input", "nothing overwrites it");
    assert!(String::from_utf8_lossy(&out.stderr).contains("taken"), "{}", String::from_utf8_lossy(&out.stderr));
}
