//! Options that must not be ignored or taken unchecked (issue 13, class 6): steps and ends that are
//! not numbers, not positive or shorter than a step, `--every 0`, an SSP stopTime of NaN, 0 or 1e300
//! are refused by name; `--variables` and `--every` hold for a .ssp run as for a scenario, `--ssp`
//! of a .ssp is refused; and an end that is not a multiple of the step is reached, with its row.

mod common;

use std::path::Path;
use std::process::Command;

const SCENARIO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/thesis-e1-single-25m.toml");

fn vbi(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vbi")).args(args).env("RUST_BACKTRACE", "0").output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// (header, rows) of a CSV.
fn csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    (header, lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect())
}

#[test]
fn unchecked_steps_and_ends_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    let out = out.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["--step", "nan"], "run.step"),
        (&["--step", "inf"], "run.step"),
        (&["--step=-1"], "run.step"),
        (&["--step", "0"], "run.step"),
        (&["--end", "0"], "run.end"),
        (&["--end=-1"], "run.end"),
        (&["--end", "nan"], "run.end"),
        (&["--step", "1", "--end", "0.5"], "run.end"),
        (&["--every", "0"], "--every"),
        (&["--extrapolation", "3"], "--extrapolation"),
    ];
    for (options, named) in cases {
        let mut args = vec!["run", SCENARIO, "--quiet", "--out", out];
        args.extend(*options);
        let (ok, err) = vbi(&args);
        assert!(!ok, "{options:?}: accepted");
        assert!(err.contains(named), "{options:?}: the message names {named}: {err}");
    }
}

#[test]
fn an_end_that_is_no_multiple_of_the_step_is_reached() {
    let dir = tempfile::tempdir().unwrap();
    let (ours, reference) = (dir.path().join("ours.csv"), dir.path().join("reference.csv"));
    for every in ["1", "7"] {
        let args = ["--step", "0.0007", "--end", "0.9", "--every", every];
        let (ok, err) = vbi(&[&["run", SCENARIO, "--quiet", "--out", ours.to_str().unwrap()], &args[..]].concat());
        assert!(ok, "{err}");
        let (header, rows) = csv(&ours);
        let last = rows.last().unwrap();
        assert_eq!(last[0], 0.9, "--every {every}: the last row is at the end, not at 1285 · 0.7 ms = 0.8995 s");
        // The row at the end is the physics there: the reference's own sample at 0.9 s.
        let text = std::fs::read_to_string(SCENARIO).unwrap().replace("step = 0.001", "step = 0.0007");
        let edited = dir.path().join("scenario.toml");
        std::fs::write(&edited, text.replace("end = 1.8", "end = 0.9")).unwrap();
        let (ok, err) = vbi(&["reference", edited.to_str().unwrap(), "--quiet", "--out", reference.to_str().unwrap()]);
        assert!(ok, "{err}");
        let (reference_header, reference_rows) = csv(&reference);
        let column = |h: &[String]| h.iter().position(|n| n == "bridge.midspan.u").unwrap();
        let theirs = reference_rows.last().unwrap();
        assert_eq!(theirs[0], 0.9, "the reference samples the end too");
        let peak = reference_rows.iter().map(|r| r[column(&reference_header)].abs()).fold(0.0, f64::max);
        let gap = (last[column(&header)] - theirs[column(&reference_header)]).abs();
        assert!(gap < 1e-3 * peak, "--every {every}: midspan at 0.9 s off by {gap:e} of a peak {peak:e}");
    }
}

#[test]
fn an_ssp_run_takes_its_options_or_refuses_them() {
    let dir = tempfile::tempdir().unwrap();
    let (ssp, out) = (dir.path().join("system.ssp"), dir.path().join("out.csv"));
    let (ssp, out) = (ssp.to_str().unwrap(), out.to_str().unwrap());
    let (ok, err) = vbi(&["run", SCENARIO, "--quiet", "--out", out, "--ssp", ssp]);
    assert!(ok, "{err}");
    // --variables and --every are honoured.
    let (ok, err) = vbi(&["run", ssp, "--quiet", "--out", out, "--variables", "bridge.midspan.u", "--every", "10"]);
    assert!(ok, "{err}");
    let (header, rows) = csv(Path::new(out));
    assert_eq!(header, ["time", "bridge.midspan.u"]);
    assert_eq!(rows.len(), 1 + 1800 / 10, "t = 0 and every 10th of 1800 steps");
    // --ssp of a system is refused, and so is a variable the system does not have.
    let (ok, err) = vbi(&["run", ssp, "--quiet", "--out", out, "--ssp", &format!("{ssp}.copy.ssp")]);
    assert!(!ok && err.contains("--ssp"), "{err}");
    let (ok, err) = vbi(&["run", ssp, "--quiet", "--out", out, "--variables", "bridge.nothing"]);
    assert!(!ok && err.contains("bridge.nothing"), "{err}");
    // A stopTime that is not a positive number a run can reach.
    for stop in ["NaN", "0", "1e300", "-1"] {
        let bad = dir.path().join(format!("stop-{stop}.ssp"));
        common::with_entry_edited(Path::new(ssp), &bad, "SystemStructure.ssd", |s| {
            let at = s.find("stopTime=\"").unwrap() + "stopTime=\"".len();
            let end = at + s[at..].find('"').unwrap();
            format!("{}{stop}{}", &s[..at], &s[end..])
        });
        let (ok, err) = vbi(&["run", bad.to_str().unwrap(), "--quiet", "--out", out]);
        assert!(!ok && err.contains("stopTime"), "stopTime {stop}: {err}");
    }
}

/// Command-line options are checked with the file's values by the same code (issue 26, class 5): a
/// creeping train with no `end` in its file runs with `--end 1` (on 4c10fa7 it was refused, though
/// the same end written in the file runs, to the same bytes), and is still refused without it or with
/// a bad one.
#[test]
fn an_end_on_the_command_line_is_as_good_as_one_in_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(SCENARIO).unwrap().replace("speed = 27.78", "speed = 1e-6");
    let text = match text.find("end = ") {
        Some(k) => {
            let line_end = text[k..].find('\n').map_or(text.len(), |e| k + e + 1);
            format!("{}{}", &text[..k], &text[line_end..])
        }
        None => text,
    };
    let creeping = dir.path().join("creeping.toml");
    std::fs::write(&creeping, &text).unwrap();
    let in_file = dir.path().join("in_file.toml");
    std::fs::write(&in_file, text.replace("[run]\n", "[run]\nend = 1.0\n")).unwrap();
    let (a, b) = (dir.path().join("a.csv"), dir.path().join("b.csv"));
    let (ok, err) = vbi(&["run", creeping.to_str().unwrap(), "--quiet", "--out", a.to_str().unwrap()]);
    assert!(!ok && err.contains("run.step"), "{err}");
    let (ok, err) = vbi(&["run", creeping.to_str().unwrap(), "--quiet", "--end", "-1", "--out", a.to_str().unwrap()]);
    assert!(!ok && err.contains("run.end"), "{err}");
    let (ok, err) = vbi(&["run", creeping.to_str().unwrap(), "--quiet", "--end", "1", "--out", a.to_str().unwrap()]);
    assert!(ok, "{err}");
    let (ok, err) = vbi(&["run", in_file.to_str().unwrap(), "--quiet", "--out", b.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}
