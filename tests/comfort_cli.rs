//! `vbi comfort` end to end: a results CSV with a sine of known amplitude gives the weighted RMS of
//! the analog Wb at its frequency and the verdicts of the tables, in the JSON keys of the contract;
//! a measurement with decimal commas and uneven samples is read and resampled; the HTML report has a
//! plot per record; bad input is refused by name, and the report never overwrites an input.

use std::path::Path;
use std::process::Command;

use vbi_comfort::weighting::WB_ISO;

fn vbi(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vbi")).args(args).output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A results CSV: `vehicle.body[1].a` a sine of amplitude 1.2 m/s² at 4 Hz and `vehicle.body[2].a`
/// one of 0.3 m/s² at 1 Hz, 30 s at 1 ms.
fn results(path: &Path) {
    let mut text = String::from("time,bridge.midspan.u,vehicle.body[1].a,vehicle.body[2].a\n");
    for k in 0..=30_000 {
        let t = k as f64 * 1e-3;
        let (a1, a2) =
            (1.2 * (2.0 * std::f64::consts::PI * 4.0 * t).sin(), 0.3 * (2.0 * std::f64::consts::PI * t).sin());
        text += &format!("{t},0,{a1},{a2}\n");
    }
    std::fs::write(path, text).unwrap();
}

#[test]
fn a_sine_gives_its_weighted_rms_and_the_tables_verdicts() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("results.csv");
    results(&csv);
    let (ok, out, err) = vbi(&["comfort", csv.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let keys = [
        "peak",
        "rms",
        "wb_rms",
        "wk_rms",
        "vdv",
        "mtvv",
        "crest_factor",
        "en12299_wb_rms",
        "en12299_p95",
        "eurocode_level",
    ];
    for column in ["vehicle.body[1].a", "vehicle.body[2].a"] {
        for key in keys {
            assert!(json[column].get(key).is_some(), "{column} has no `{key}`: {out}");
        }
    }
    let body1 = &json["vehicle.body[1].a"];
    // The first seconds carry the weighting's start-up from rest: 1 % covers it over 30 s.
    let expected = WB_ISO.magnitude(4.0) * 1.2 / 2f64.sqrt();
    assert!((body1["wb_rms"].as_f64().unwrap() / expected - 1.0).abs() < 0.01, "{body1}");
    assert!((body1["peak"].as_f64().unwrap() - 1.2).abs() < 1e-3);
    assert_eq!(body1["eurocode_level"], "good", "a peak of 1.2 m/s² (Table A2.9: ≤ 1.3)");
    assert_eq!(json["vehicle.body[2].a"]["eurocode_level"], "very good");
    // The table for a person names the columns and the verdicts.
    let (ok, out, _) = vbi(&["comfort", csv.to_str().unwrap(), "--column", "vehicle.body[2].a"]);
    assert!(
        ok && out.contains("vehicle.body[2].a") && !out.contains("vehicle.body[1].a") && out.contains("very good"),
        "{out}"
    );
}

#[test]
fn a_measurement_is_read_resampled_and_set_beside_a_simulation() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, measured) = (dir.path().join("results.csv"), dir.path().join("trip.txt"));
    results(&csv);
    // Decimal commas and uneven steps (15–16 ms), a 2 Hz sine of 0.5 m/s².
    let mut text = String::new();
    let mut t = 10.0;
    for k in 0..4000 {
        text += &format!("{};{}\n", t, 0.5 * (2.0 * std::f64::consts::PI * 2.0 * t).sin()).replace('.', ",");
        t += if k % 3 == 0 { 0.0160 } else { 0.0154 };
    }
    std::fs::write(&measured, text).unwrap();
    let (ok, out, err) = vbi(&["comfort", csv.to_str().unwrap(), measured.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let trip = &json["trip"];
    assert!((trip["dt"].as_f64().unwrap() - 0.0154).abs() < 1e-9, "resampled at the median step: {trip}");
    let expected = WB_ISO.magnitude(2.0) * 0.5 / 2f64.sqrt();
    assert!((trip["wb_rms"].as_f64().unwrap() / expected - 1.0).abs() < 0.02, "{trip}");
    assert!(json.get("results: vehicle.body[1].a").is_some(), "both files, named by file: {out}");
}

#[test]
fn the_report_has_a_plot_per_record_and_never_overwrites_an_input() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("results.csv");
    results(&csv);
    let report = dir.path().join("report");
    let (ok, out, err) = vbi(&["comfort", csv.to_str().unwrap(), "--report", report.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(out.contains("index.html"));
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert_eq!(html.matches("<svg").count(), 4, "a time history and a spectrum per column");
    assert!(
        html.contains("vehicle.body[2].a")
            && html.contains("Wb-weighted")
            && html.contains("largest above 0.3 Hz at 4.00 Hz")
    );
    // The page opens with the summary: every body point, the governing one marked. The 1.2 m/s²
    // sine at 4 Hz has both the larger peak and (Wb ≈ 1 there, 0.4 at 1 Hz) the larger Wb RMS.
    let summary = &html[html.find("<h2>Summary</h2>").expect("a summary")..html.find("<h2 id=").unwrap()];
    let marked: Vec<&str> = summary.lines().filter(|l| l.contains('★') && l.starts_with("<tr>")).collect();
    assert_eq!(marked.len(), 1, "{summary}");
    assert!(
        marked[0].contains("vehicle.body[1].a") && marked[0].contains("EN 1990 A2 (peak), ISO 2631-1"),
        "{summary}"
    );
    assert!(summary.contains("vehicle.body[2].a"), "{summary}");
    // The bridge's own response: the zero midspan column, and no deck acceleration to check.
    assert!(summary.contains("bridge.midspan.u"), "{summary}");
    // The spectra end where the energy does, above each sine's frequency (4 Hz, 1 Hz) but within
    // 2.5 times it, not at 40 Hz.
    let tops: Vec<f64> =
        html.split("energy below ").skip(1).map(|rest| rest.split(" Hz").next().unwrap().parse().unwrap()).collect();
    assert_eq!(tops.len(), 2);
    for (top, f) in tops.iter().zip([4.0, 1.0]) {
        assert!(*top > f && *top <= 2.5 * f, "the spectrum of the {f} Hz sine ends at {top} Hz");
    }
    // An input called index.html in the report's folder is not overwritten.
    let inside = report.join("index.html");
    std::fs::copy(&csv, &inside).unwrap();
    let before = std::fs::read(&inside).unwrap();
    let (ok, _, err) = vbi(&["comfort", inside.to_str().unwrap(), "--report", report.to_str().unwrap()]);
    assert!(!ok && err.contains("is an input of this command"), "{err}");
    assert_eq!(std::fs::read(&inside).unwrap(), before);
}

#[test]
fn bad_input_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.csv");
    let cases = [
        ("time,vehicle.body[1].a\n0,0\n0.001,nan\n", "row 3"),
        ("time,vehicle.body[1].a\n0,0\n0.001,x\n", "`vehicle.body[1].a` is `x`"),
        ("t,vehicle.body[1].a\n0,0\n", "first column must be `time`"),
        ("time,bridge.midspan.u\n0,0\n0.001,0\n", "no `vehicle.body[i].a` column"),
        ("time,vehicle.body[1].a\n0,0\n", "two or more"),
        ("1,5;0,1\n1,4;0,2\n", "do not increase"),
        ("1,5;0,1\nabc\n", "line 2"),
    ];
    for (text, expected) in cases {
        std::fs::write(&path, text).unwrap();
        let (ok, _, err) = vbi(&["comfort", path.to_str().unwrap()]);
        assert!(!ok && err.contains(expected) && err.contains("bad.csv"), "{text:?}: {err}");
    }
    std::fs::write(&path, "time,vehicle.body[1].a\n0,0\n0.001,1\n").unwrap();
    let (ok, _, err) = vbi(&["comfort", path.to_str().unwrap(), "--column", "vehicle.body[9].a"]);
    assert!(!ok && err.contains("no column `vehicle.body[9].a`"), "{err}");
    let (ok, _, err) = vbi(&["comfort", path.to_str().unwrap(), path.to_str().unwrap()]);
    assert!(!ok && err.contains("twice"), "{err}");
    std::fs::write(&path, "1,5;0,1\n1,6;0,2\n").unwrap();
    let (ok, _, err) = vbi(&["comfort", path.to_str().unwrap(), "--column", "x"]);
    assert!(!ok && err.contains("is a measurement"), "{err}");
    // Sampled every 0.1 s: too coarse for the weightings (10 Hz), refused rather than rated.
    let coarse = dir.path().join("coarse.csv");
    let text: String = std::iter::once("time,vehicle.body[1].a\n".to_string())
        .chain((0..600).map(|k| format!("{},{}\n", k as f64 * 0.1, 0.5 * (k as f64 * 0.1).sin())))
        .collect();
    std::fs::write(&coarse, text).unwrap();
    let (ok, _, err) = vbi(&["comfort", coarse.to_str().unwrap()]);
    assert!(!ok && err.contains("20 Hz"), "{err}");
}

#[test]
fn records_of_one_stem_are_named_by_their_folders() {
    // Two trips of one name in two folders (as measurements/bridge/trip_1.txt and
    // measurements/full/trip_1.txt): 2 Hz sines of 0.5 and 0.2 m/s², each keeps its own value.
    let dir = tempfile::tempdir().unwrap();
    let mut paths = vec![];
    for (folder, amplitude) in [("bridge", 0.5), ("full", 0.2)] {
        std::fs::create_dir(dir.path().join(folder)).unwrap();
        let path = dir.path().join(folder).join("trip_1.txt");
        let text: String = (0..4000)
            .map(|k| {
                let t = k as f64 * 0.01;
                format!("{t};{}\n", amplitude * (2.0 * std::f64::consts::PI * 2.0 * t).sin()).replace('.', ",")
            })
            .collect();
        std::fs::write(&path, text).unwrap();
        paths.push(path);
    }
    let (ok, out, err) = vbi(&["comfort", paths[0].to_str().unwrap(), paths[1].to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    for (name, amplitude) in [("bridge/trip_1", 0.5), ("full/trip_1", 0.2)] {
        let expected = WB_ISO.magnitude(2.0) * amplitude / 2f64.sqrt();
        let wb = json[name]["wb_rms"].as_f64().unwrap_or_else(|| panic!("no `{name}` in {out}"));
        assert!((wb / expected - 1.0).abs() < 0.02, "{name}: {wb} against {expected}");
    }
    // The same file twice is still refused.
    let (ok, _, err) = vbi(&["comfort", paths[0].to_str().unwrap(), paths[0].to_str().unwrap()]);
    assert!(!ok && err.contains("two records are called `trip_1`"), "{err}");
}
