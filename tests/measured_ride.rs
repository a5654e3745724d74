//! `vbi ride` on the shipped `scenarios/kuilenburg-measured-ride.toml` against the thesis author's
//! in-train records (`../shared/reference-data/komen2016/measurements`): the shipped rail is what the
//! calibration on the ordinary-track records gives (nothing tuned to the bridge trips), and the
//! prediction of the bridge trips meets what it can be held to.

use std::path::Path;
use std::process::Command;

use serde_json::Value;

fn ride(seeds: &str) -> Value {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args(["ride", "scenarios/kuilenburg-measured-ride.toml", "--json", "--seeds", seeds, "--out"])
        .arg(dir.path())
        .current_dir(root)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(dir.path().join("index.html").is_file());
    serde_json::from_slice(&out.stdout).unwrap()
}

fn number(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

/// The calibration reads the two ordinary-track records as `vbi comfort` does (Wb RMS 0.196 and
/// 0.158 m/s², the figures), keeps the shape and scale the shipped scenario holds (its
/// printed four decimals), and the prediction over the bridge (eight seeds, apart from the
/// calibration's) puts the model's mean Wb RMS of the last coach within 30 % of the eight trips'
/// mean, every seed finite.
#[test]
fn the_shipped_rail_is_the_calibrated_one_and_predicts_the_bridge_trips() {
    let json = ride("1:8");
    let calibration = &json["calibration"];
    let records: Vec<f64> = calibration["records"].as_array().unwrap().iter().map(|r| number(&r["wb_rms"])).collect();
    assert!((records[0] - 0.196).abs() < 1e-3 && (records[1] - 0.158).abs() < 1e-3, "{records:?}");
    assert_eq!(calibration["spectrum"], json["scenario_irregularity"]);
    let (fitted, shipped) = (number(&calibration["scale"]), number(&json["scenario_scale"]));
    assert!((fitted - shipped).abs() <= 5e-5, "the calibration gives {fitted}, the scenario has {shipped}");
    let prediction = &json["prediction"];
    assert_eq!(prediction["trips"].as_array().unwrap().len(), 8);
    let seeds = prediction["seeds"].as_array().unwrap();
    assert_eq!(seeds.len(), 8);
    assert!(seeds.iter().all(|s| number(&s["wb_rms"]).is_finite() && number(&s["peak"]).is_finite()));
    let (model, measured) = (number(&prediction["wb_rms"][0]), number(&prediction["measured_wb_rms"]));
    println!("model mean Wb RMS {model:.4} m/s², measured mean {measured:.4} m/s²");
    assert!((model / measured - 1.0).abs() < 0.3, "{model} against {measured}");
}
