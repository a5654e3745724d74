//! `vbi verify --quick --out DIR` (issue 12): the report's artefacts — report.md with its plots, and
//! report.json with every figure's value, reference, tolerance, source and pass — and an exit status
//! of 0 only when no figure fails (each holds, or is a known difference from the thesis with its
//! cause); an output directory that is a file is refused.

use std::process::Command;

fn verify(out: &std::path::Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_vbi")).args(["verify", "--quick", "--out"]).arg(out).output().unwrap()
}

#[test]
fn the_quick_report_is_written_and_no_figure_fails() {
    let dir = tempfile::tempdir().unwrap();
    let out = verify(dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("report.json")).unwrap()).unwrap();
    let figures: Vec<&serde_json::Value> =
        json["sections"].as_array().unwrap().iter().flat_map(|s| s["figures"].as_array().unwrap()).collect();
    // A figure fails unless it holds or is a known difference from the thesis, with its cause.
    let failing: Vec<&str> = figures
        .iter()
        .filter(|f| f["pass"] != true && f["known_difference"].as_str().is_none_or(str::is_empty))
        .map(|f| f["id"].as_str().unwrap())
        .collect();
    assert!(out.status.success() == failing.is_empty(), "exit status and figures disagree: {failing:?}\n{stderr}");
    assert!(failing.is_empty(), "{failing:?}\n{stderr}");
    let known: Vec<&str> = figures.iter().filter(|f| f["pass"] != true).map(|f| f["id"].as_str().unwrap()).collect();
    assert!(known.len() <= 5, "known differences grew: {known:?}");
    assert!(figures.len() >= 60, "{} figures", figures.len());
    for f in &figures {
        for key in ["id", "what", "value", "reference", "tolerance", "source", "pass"] {
            assert!(!f[key].is_null(), "{} has no {key}", f["id"]);
        }
    }
    // The orders of every scheme and degree on App. E.1.3 and K.2 are among them.
    for degree in 0..=2 {
        let id = format!("convergence.e13.gauss-seidel-vehicle.degree{degree}.midspan-order");
        let f = figures.iter().find(|f| f["id"] == id.as_str()).unwrap_or_else(|| panic!("no {id}"));
        assert!((f["value"].as_f64().unwrap() - (degree + 1) as f64).abs() <= 0.15, "{f}");
    }
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(md.contains("none fails") && md.contains("](plots/convergence-e13.svg)"), "{md}");
    let svg = std::fs::read_to_string(dir.path().join("plots/convergence-e13.svg")).unwrap();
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
    let out = verify(&file);
    assert!(!out.status.success());
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "an input", "nothing overwrites it");
    assert!(String::from_utf8_lossy(&out.stderr).contains("taken"), "{}", String::from_utf8_lossy(&out.stderr));
}
