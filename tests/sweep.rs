//! `vbi sweep` (issue 11, parts 4 and 5): each case equals `vbi run` of its scenario and `vbi comfort`
//! of that run bit for bit; shards run apart (by hand, or as processes on a local Dask cluster) and
//! merged give the same bytes as one machine; a shard run again skips its cases; an incomplete or
//! mixed study is refused by merge; damping studies reach the FMUs.

use std::path::Path;
use std::process::Command;

const VIRM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/virm6-coach-25m.toml");

fn vbi(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vbi")).args(args).output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn case(dir: &Path, index: usize) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join(format!("case-{index:06}.json"))).unwrap()).unwrap()
}

#[test]
fn a_case_is_the_run_of_its_scenario() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("study");
    let (ok, out, err) = vbi(&["sweep", VIRM, "--speeds", "100:130:30", "--out", study.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(out.contains("2 cases of speed") && out.contains("governed by vehicle.body["), "{out}");
    // The same speed through `vbi run` and `vbi comfort`.
    let scenario = dir.path().join("at130.toml");
    std::fs::write(&scenario, std::fs::read_to_string(VIRM).unwrap().replace("speed_kmh = 125.0", "speed_kmh = 130.0"))
        .unwrap();
    let csv = dir.path().join("at130.csv");
    let (ok, _, err) = vbi(&["run", scenario.to_str().unwrap(), "--quiet", "--out", csv.to_str().unwrap()]);
    assert!(ok, "{err}");
    let (ok, json, err) = vbi(&["comfort", csv.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    let comfort: serde_json::Value = serde_json::from_str(&json).unwrap();
    let c = case(&study, 1);
    assert_eq!(c["value"], 130.0);
    let bodies = c["bodies"].as_array().unwrap();
    assert_eq!(bodies.len(), 12);
    for b in bodies {
        let name = b["name"].as_str().unwrap();
        assert_eq!(b["peak"], comfort[name]["peak"], "{name}");
        assert_eq!(b["wb_rms"], comfort[name]["wb_rms"], "{name}");
    }
    let table = std::fs::read_to_string(study.join("sweep.csv")).unwrap();
    assert_eq!(table.lines().count(), 3, "a header and a row per case");
    assert!(std::fs::read_to_string(study.join("sweep.svg")).unwrap().starts_with("<svg"));
}

/// A study over the rail's seeds (a random rail, 100 m of run-in): each case is `vbi run` and `vbi
/// comfort` of its seed's scenario bit for bit (the comfort of the passage from t = 0), the
/// distribution in `seeds.csv` is that of the cases, and the same study as many small shards on a
/// local Dask cluster is the same table.
#[test]
fn a_study_over_seeds_is_its_runs_and_their_distribution() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("rough.toml");
    let text = std::fs::read_to_string(VIRM).unwrap() + "\n[track]\nirregularity = \"german-low\"\nrun_in = 100.0\n";
    std::fs::write(&scenario, &text).unwrap();
    let study = dir.path().join("seeds");
    let (ok, out, err) =
        vbi(&["sweep", scenario.to_str().unwrap(), "--seeds", "3:6", "--out", study.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(out.contains("over 4 seeds"), "{out}");
    let with_seed = dir.path().join("seed5.toml");
    std::fs::write(&with_seed, text.replace("run_in = 100.0", "run_in = 100.0\nseed = 5")).unwrap();
    let csv = dir.path().join("seed5.csv");
    let (ok, _, err) = vbi(&["run", with_seed.to_str().unwrap(), "--quiet", "--out", csv.to_str().unwrap()]);
    assert!(ok, "{err}");
    let (ok, json, err) = vbi(&["comfort", csv.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    let comfort: serde_json::Value = serde_json::from_str(&json).unwrap();
    let c = case(&study, 2);
    assert_eq!(c["value"], 5.0);
    let mut peaks = vec![vec![]; 12];
    for k in 0..4 {
        for (b, body) in case(&study, k)["bodies"].as_array().unwrap().iter().enumerate() {
            peaks[b].push(body["peak"].as_f64().unwrap());
        }
    }
    for b in c["bodies"].as_array().unwrap() {
        let name = b["name"].as_str().unwrap();
        assert_eq!(b["peak"], comfort[name]["peak"], "{name}");
        assert_eq!(b["wb_rms"], comfort[name]["wb_rms"], "{name}");
    }
    let table = std::fs::read_to_string(study.join("seeds.csv")).unwrap();
    let row = table.lines().find(|l| l.starts_with("vehicle.body[1].a,peak,")).unwrap();
    let mean: f64 = row.split(',').nth(2).unwrap().parse().unwrap();
    assert!((mean - peaks[0].iter().sum::<f64>() / 4.0).abs() <= 1e-15 * mean, "{row}");
    let python = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python");
    let dask = dir.path().join("dask");
    let out = Command::new(&python)
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/sweep-dask.py"))
        .args(["--vbi", env!("CARGO_BIN_EXE_vbi"), scenario.to_str().unwrap(), "seeds", "3:6", dask.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("4 shards done"),
        "eight per worker thread, one per case at most"
    );
    assert_eq!(table, std::fs::read_to_string(dask.join("seeds.csv")).unwrap());
}

#[test]
fn shards_merged_are_one_machine_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let (one, apart) = (dir.path().join("one"), dir.path().join("apart"));
    let range = "90:140:10";
    let (ok, _, err) = vbi(&["sweep", VIRM, "--speeds", range, "--out", one.to_str().unwrap(), "--quiet"]);
    assert!(ok, "{err}");
    let shard = |k: &str| vbi(&["sweep", VIRM, "--speeds", range, "--shard", k, "--out", apart.to_str().unwrap()]);
    for k in ["1/3", "2/3"] {
        let (ok, _, err) = shard(k);
        assert!(ok, "{k}: {err}");
    }
    // Shard 3 missing: merge names what is missing.
    let (ok, _, err) = vbi(&["sweep", "merge", apart.to_str().unwrap()]);
    assert!(!ok && err.contains("2 of 6 cases are missing (e.g. 2, 5)"), "{err}");
    // A temporary file of a killed writer is no case.
    std::fs::write(apart.join(".case-000002.json.999"), "{\"index\": 2, \"cas").unwrap();
    let (ok, _, err) = shard("3/3");
    assert!(ok, "{err}");
    let (ok, _, err) = vbi(&["sweep", "merge", apart.to_str().unwrap(), "--quiet"]);
    assert!(ok, "{err}");
    let read = |d: &Path| std::fs::read(d.join("sweep.csv")).unwrap();
    assert_eq!(read(&one), read(&apart), "merged shards give the one machine's table");
    // A shard run again skips what it wrote.
    let (ok, _, err) = shard("1/3");
    assert!(ok && err.contains("0 cases run") && err.contains("2 already written, skipped"), "{err}");
    // Another study into the same folder is refused.
    let (ok, _, err) = vbi(&["sweep", VIRM, "--speeds", "90:150:10", "--out", apart.to_str().unwrap()]);
    assert!(!ok && err.contains("another study"), "{err}");
    // So are a case there twice (a copied file), and a damaged case.
    std::fs::copy(apart.join("case-000001.json"), apart.join("case-000001 copy.json")).unwrap();
    let (ok, _, err) = vbi(&["sweep", "merge", apart.to_str().unwrap()]);
    assert!(!ok && err.contains("case 1 is there twice"), "{err}");
    std::fs::remove_file(apart.join("case-000001 copy.json")).unwrap();
    std::fs::write(apart.join("case-000009.json"), "not json").unwrap();
    let (ok, _, err) = vbi(&["sweep", "merge", apart.to_str().unwrap()]);
    assert!(!ok && err.contains("case-000009.json"), "{err}");

    // The same shards as processes on a local Dask cluster (scripts/sweep-dask.py).
    let python = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python");
    let has_dask =
        Command::new(&python).args(["-c", "import dask.distributed"]).output().is_ok_and(|o| o.status.success());
    assert!(has_dask, "{} has no dask.distributed: scripts/test makes .venv with it", python.display());
    let dask = dir.path().join("dask");
    let out = Command::new(&python)
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/sweep-dask.py"))
        .args(["--vbi", env!("CARGO_BIN_EXE_vbi"), VIRM, "speeds", range, dask.to_str().unwrap(), "4"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("4 shards done"));
    assert_eq!(read(&one), read(&dask), "the Dask cluster's merged table is the one machine's");
}

#[test]
fn damping_studies_reach_the_fmus() {
    let dir = tempfile::tempdir().unwrap();
    let (speed, damping, secondary) =
        (dir.path().join("speed"), dir.path().join("damping"), dir.path().join("secondary"));
    let run = |args: &[&str]| {
        let (ok, _, err) = vbi(args);
        assert!(ok, "{args:?}: {err}");
    };
    run(&["sweep", VIRM, "--speeds", "125:125:1", "--out", speed.to_str().unwrap(), "--quiet"]);
    // The preset's own ratio, 0.25, is the scenario as it is.
    run(&["sweep", VIRM, "--damping", "0.25:0.25:1", "--out", damping.to_str().unwrap(), "--quiet"]);
    assert_eq!(case(&speed, 0)["bodies"], case(&damping, 0)["bodies"]);
    // No secondary damping: the bodies ride on undamped springs, and move more.
    run(&["sweep", VIRM, "--secondary-damping", "0:0.25:0.25", "--out", secondary.to_str().unwrap(), "--quiet"]);
    let (undamped, damped) = (case(&secondary, 0), case(&secondary, 1));
    assert_eq!(damped["bodies"], case(&speed, 0)["bodies"]);
    assert!(undamped["wb_rms"].as_f64().unwrap() > 1.2 * damped["wb_rms"].as_f64().unwrap(), "{undamped} {damped}");
    // A damping study needs a preset; a range must be one.
    let single = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/thesis-e1-single-25m.toml");
    let out = dir.path().join("x");
    let one_dof = dir.path().join("virm-1dof.toml").to_str().unwrap().to_string();
    std::fs::write(&one_dof, std::fs::read_to_string(VIRM).unwrap().replace("model = \"coach\"", "model = \"1dof\""))
        .unwrap();
    for (args, expected) in [
        (vec!["sweep", single, "--damping", "0:0.2:0.1", "--out", out.to_str().unwrap()], "needs a preset"),
        (vec!["sweep", &one_dof, "--damping", "0:0.2:0.1", "--out", out.to_str().unwrap()], "2dof or coach model"),
        (vec!["sweep", VIRM, "--speeds", "300:50:1", "--out", out.to_str().unwrap()], "A ≤ B"),
        (vec!["sweep", VIRM, "--speeds", "50:300", "--out", out.to_str().unwrap()], "A:B:STEP"),
        (vec!["sweep", VIRM, "--speeds", "50:300:1", "--shard", "4/3", "--out", out.to_str().unwrap()], "1 ≤ K ≤ N"),
        (vec!["sweep", VIRM, "--speeds", "1:5000:1", "--out", out.to_str().unwrap()], "train.speed_kmh"),
        (vec!["sweep", VIRM, "--out", out.to_str().unwrap()], "give one of --speeds"),
    ] {
        let (ok, _, err) = vbi(&args);
        assert!(!ok && err.contains(expected), "{args:?}: {err}");
    }
}
