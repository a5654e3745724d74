//! Values checked on the way out as on the way in (issue 26, class 4): `vbi comfort` refuses what is
//! no vehicle acceleration (a sample of 1e300 or 1e6 m/s², the time column, a displacement), leaves
//! out the zero body column of a bare moving force, and `vbi sweep merge` refuses case files whose
//! numbers are not a result (a negative or absurd peak, a 1000 m midspan, a top-level peak its body
//! points contradict). On 4c10fa7 each of these exited 0. And sizes are checked before the work.

use std::path::Path;
use std::process::Command;

const SINGLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/thesis-e1-single-25m.toml");

fn vbi(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vbi")).args(args).output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn measurement(dir: &Path, name: &str, spike: f64) -> String {
    let text: String = (0..2000)
        .map(|k| {
            let a = if k == 1000 { spike } else { 0.1 * (k as f64 * 0.05).sin() };
            let t = k as f64 / 64.0;
            format!("{};{}\n", format!("{t}").replace('.', ","), format!("{a}").replace('.', ","))
        })
        .collect();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn comfort_rates_only_accelerations() {
    let dir = tempfile::tempdir().unwrap();
    for spike in [1e300, 1e6] {
        let file = measurement(dir.path(), "spike.txt", spike);
        let (ok, _, err) = vbi(&["comfort", &file]);
        assert!(!ok && err.contains("not a vehicle's acceleration"), "{spike}: {err}");
    }
    let csv = dir.path().join("run.csv");
    let (ok, _, err) = vbi(&["reference", SINGLE, "--quiet", "--out", csv.to_str().unwrap()]);
    assert!(ok, "{err}");
    for column in ["time", "bridge.midspan.u", "vehicle.contact[1].force"] {
        let (ok, _, err) = vbi(&["comfort", csv.to_str().unwrap(), "--column", column]);
        assert!(!ok && err.contains("is not an acceleration"), "{column}: {err}");
    }
    // A bare moving force: its body column is zero and left out; with nothing else, nothing to rate.
    let forces = dir.path().join("force.toml");
    let text = std::fs::read_to_string(SINGLE).unwrap();
    let start = text.find("[[train.vehicle]]").unwrap();
    let end = text[start..].find("\n[").map_or(text.len(), |k| start + k);
    std::fs::write(&forces, format!("{}[[train.force]]\nforce = 56400.0\n{}", &text[..start], &text[end..])).unwrap();
    let out = dir.path().join("force.csv");
    let (ok, _, err) = vbi(&["run", forces.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()]);
    assert!(ok, "{err}");
    let (ok, _, err) = vbi(&["comfort", out.to_str().unwrap()]);
    assert!(!ok && err.contains("zero throughout") && err.contains("nothing to rate"), "{err}");
}

/// A change to a case file.
type Edit = Box<dyn Fn(&mut serde_json::Value)>;

#[test]
fn merge_refuses_case_files_that_are_no_result() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("study");
    let (ok, _, err) = vbi(&["sweep", SINGLE, "--speeds", "100:110:10", "--out", study.to_str().unwrap(), "--quiet"]);
    assert!(ok, "{err}");
    let file = study.join("case-000000.json");
    let original = std::fs::read_to_string(&file).unwrap();
    let case: serde_json::Value = serde_json::from_str(&original).unwrap();
    let edits: Vec<(&str, Edit)> = vec![
        ("not a finite number ≥ 0", Box::new(|c| c["peak"] = (-5.0).into())),
        ("not a finite number ≥ 0", Box::new(|c| c["bodies"][0]["wb_rms"] = (-0.1).into())),
        ("not those of its body points", Box::new(|c| c["peak"] = 1e9.into())),
        ("midspan deflection", Box::new(|c| c["midspan_peak"] = 1000.0.into())),
    ];
    for (says, edit) in edits {
        let mut c = case.clone();
        edit(&mut c);
        std::fs::write(&file, serde_json::to_string(&c).unwrap()).unwrap();
        let (ok, _, err) = vbi(&["sweep", "merge", study.to_str().unwrap()]);
        assert!(!ok && err.contains(says) && err.contains("case 0"), "{says}: {err}");
    }
    std::fs::write(&file, original).unwrap();
    let (ok, _, err) = vbi(&["sweep", "merge", study.to_str().unwrap()]);
    assert!(ok, "{err}");
}

/// Sizes checked before the work starts (issue 26, class 3): a train of more vehicles than a scenario
/// may have is refused by the parser (10⁶ light vehicles aborted on a 5.9 GB allocation on
/// 4c10fa7), a record file beyond 256 MiB is refused before it is read, and a bad line is quoted to
/// 80 characters, not whole.
#[test]
fn sizes_are_refused_before_the_work() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(SINGLE).unwrap();
    let many: String =
        (0..2001).map(|k| format!("[[train.vehicle]]\noffset = {k}.0\nmass = 1.0\nstiffness = 1.0\n")).collect();
    let start = text.find("[[train.vehicle]]").unwrap();
    let end = text[start..].find("\n[").map_or(text.len(), |k| start + k);
    let scenario = dir.path().join("many.toml");
    std::fs::write(&scenario, format!("{}{many}{}", &text[..start], &text[end..])).unwrap();
    let (ok, _, err) = vbi(&["run", scenario.to_str().unwrap(), "--quiet", "--out", "/dev/null"]);
    assert!(!ok && err.contains("more than the 2000 contacts"), "{err}");
    let big = dir.path().join("big.txt");
    let file = std::fs::File::create(&big).unwrap();
    file.set_len((256 << 20) + 1).unwrap();
    let (ok, _, err) = vbi(&["comfort", big.to_str().unwrap()]);
    assert!(!ok && err.contains("more than the 268435456"), "{err}");
    let long = dir.path().join("long.txt");
    std::fs::write(&long, format!("0,0;0,1\n{}\n", "x;".repeat(100_000))).unwrap();
    let (ok, _, err) = vbi(&["comfort", long.to_str().unwrap()]);
    assert!(!ok && err.contains("…") && err.len() < 1000, "{}", err.len());
}
