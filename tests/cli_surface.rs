//! The command line's surface (issue 25): `--json` summaries that agree with the CSVs they summarise,
//! one spelling for output folders (`--out`, with the old `--out-dir` kept), shell completions and
//! manual pages made from the same definition as `--help`, and `-q` silencing what is not data.

use std::process::Command;

/// (exit code, stdout, stderr) of `vbi ARGS`.
fn vbi(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vbi")).args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The largest |value| of a CSV column and the time of its first occurrence.
fn column_peak(csv: &std::path::Path, name: &str) -> (f64, f64) {
    let mut reader = csv::Reader::from_path(csv).unwrap();
    let index = reader.headers().unwrap().iter().position(|h| h == name).unwrap();
    let mut peak = (0.0f64, 0.0);
    for row in reader.records() {
        let row = row.unwrap();
        let (t, v): (f64, f64) = (row[0].parse().unwrap(), row[index].parse().unwrap());
        if v.abs() > peak.0 {
            peak = (v.abs(), t);
        }
    }
    peak
}

const DEMO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/demo.toml");

#[test]
fn the_json_summaries_agree_with_their_csv() {
    let dir = tempfile::tempdir().unwrap();
    for command in ["run", "reference"] {
        let csv = dir.path().join(format!("{command}.csv"));
        let (code, out, err) = vbi(&[command, DEMO, "--out", csv.to_str().unwrap(), "--json"]);
        assert_eq!(code, Some(0), "{command}: {err}");
        let json: serde_json::Value = serde_json::from_str(&out).unwrap_or_else(|e| panic!("{command}: {e}: {out}"));
        let (peak, time) = column_peak(&csv, "bridge.midspan.u");
        let (value, at) = match command {
            "run" => (&json["peaks"]["bridge.midspan.u"]["value"], &json["peaks"]["bridge.midspan.u"]["time"]),
            _ => (&json["midspan_u_peak"], &json["midspan_u_peak_time"]),
        };
        // The CSV holds the values as printed (shortest round trip): equal to the bit.
        assert_eq!(value.as_f64(), Some(peak), "{command}: {json}");
        assert_eq!(at.as_f64(), Some(time), "{command}: {json}");
    }
    let run: serde_json::Value = {
        let csv = dir.path().join("run.csv");
        serde_json::from_str(&vbi(&["run", DEMO, "--out", csv.to_str().unwrap(), "--json"]).1).unwrap()
    };
    // 1.8 s of 1 ms steps (demo.toml).
    assert_eq!(run["steps"].as_u64(), Some(1800), "{run}");
    // The CSV on standard output leaves no place for the JSON: --json needs --out.
    let (code, out, err) = vbi(&["run", DEMO, "--json"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(out.is_empty() && err.contains("--out"), "{err}");
}

#[test]
fn output_folders_are_named_by_out_and_the_old_spelling_still_works() {
    let dir = tempfile::tempdir().unwrap();
    for (option, folder) in [("--out", "a"), ("--out-dir", "b")] {
        let target = dir.path().join(folder);
        let (code, out, err) = vbi(&["fmu", DEMO, option, target.to_str().unwrap()]);
        assert_eq!(code, Some(0), "{option}: {err}");
        assert!(out.contains("Vehicle.fmu") && target.join("Bridge.fmu").is_file(), "{out}");
    }
    let (code, out, err) = vbi(&["-q", "fmu", DEMO, "--out", dir.path().join("c").to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.is_empty() && err.is_empty(), "-q: {out}{err}");
}

#[test]
fn completions_and_manual_pages_list_every_command() {
    let (_, help, _) = vbi(&["--help"]);
    let commands: Vec<&str> = help
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .collect();
    assert!(commands.contains(&"check") && commands.contains(&"man") && commands.len() >= 14, "{commands:?}");
    for shell in ["bash", "zsh", "fish"] {
        let (code, script, err) = vbi(&["completions", shell]);
        assert_eq!(code, Some(0), "{shell}: {err}");
        for command in &commands {
            assert!(script.contains(command), "{shell}: no `{command}`");
        }
        assert!(script.contains("gauss-seidel"), "{shell}: the coupling's values");
    }
    let (code, page, _) = vbi(&["man"]);
    assert_eq!(code, Some(0));
    assert!(page.contains(".TH vbi 1") && page.contains(env!("CARGO_PKG_VERSION")), "{}", &page[..200]);
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = vbi(&["man", "--out", dir.path().to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    for command in &commands {
        let page = dir.path().join(format!("vbi-{command}.1"));
        assert!(page.is_file(), "no {}", page.display());
    }
}
