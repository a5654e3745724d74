//! Runs that could never end, fill the disk, or exhaust memory are refused before anything runs
//! (issue 13, classes 2 and 3): too many macro steps (a tiny step, a huge end, a creeping train with no
//! end), too many modes, beams whose modal frequencies are not finite numbers. Each ends within a
//! deadline with a non-zero exit and a message naming the key; none hangs, panics or aborts.

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const BASE: &str = "[bridge]\nlength = LENGTH\nE = YOUNG\nI = 2.90\nmass_per_length = 2303.0\nmodes = MODES\n\
[train]\nspeed = SPEED\n[[train.vehicle]]\nmass = 5750.0\nstiffness = 1.595e6\n";

fn scenario(dir: &std::path::Path, name: &str, edits: &[(&str, &str)]) -> std::path::PathBuf {
    let mut text = BASE.to_string();
    for (key, default) in [("LENGTH", "25.0"), ("YOUNG", "2.87e9"), ("MODES", "10"), ("SPEED", "27.78")] {
        let value = edits.iter().find(|(k, _)| *k == key).map_or(default, |(_, v)| v);
        text = text.replace(key, value);
    }
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// (exit code, stderr) of `vbi ARGS`, killed (and the test failed) after 30 s.
fn vbi(args: &[&str]) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .env("RUST_BACKTRACE", "0")
        .spawn()
        .unwrap();
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
            return (status.code(), err);
        }
        if started.elapsed() > Duration::from_secs(30) {
            child.kill().unwrap();
            panic!("`vbi {}` still running after 30 s", args.join(" "));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn absurd_runs_are_refused_before_they_start() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    let out = out.to_str().unwrap();
    // (case, scenario edits, command-line options, the key the message must name)
    type Case<'a> = (&'a str, Vec<(&'a str, &'a str)>, Vec<&'a str>, &'a str);
    let cases: Vec<Case> = vec![
        ("modes", vec![("MODES", "1000000000")], vec![], "bridge.modes"),
        ("modes-just-over", vec![("MODES", "2001")], vec![], "bridge.modes"),
        ("tiny-step", vec![], vec!["--step", "1e-300"], "run.step"),
        ("huge-end", vec![], vec!["--end", "1e300"], "run.step"),
        ("creeping", vec![("SPEED", "1e-6")], vec![], "train.speed"),
        ("tiny-length", vec![("LENGTH", "1e-200")], vec![], "bridge.length"),
        ("huge-length", vec![("LENGTH", "1e200")], vec![], "bridge.length"),
        ("ei-overflows", vec![("YOUNG", "1e308")], vec![], "bridge.E:"),
    ];
    for (name, edits, options, key) in cases {
        let path = scenario(dir.path(), name, &edits);
        let path = path.to_str().unwrap();
        for command in ["run", "reference"] {
            if command == "reference" && !options.is_empty() {
                continue;
            }
            let mut args = vec![command, path, "--quiet", "--out", out];
            args.extend(&options);
            let (code, err) = vbi(&args);
            assert!(code.is_some_and(|c| c != 0), "{name}, {command}: exit {code:?}: {err}");
            assert!(err.contains(key), "{name}, {command}: the message names {key}: {err}");
            assert!(!err.contains("panicked"), "{name}, {command}: {err}");
        }
    }
}

/// The reference crate's own checks, for callers that build a crossing in code: a beam whose modal
/// frequencies are not finite, and an output grid of more samples than can be kept, are errors, not
/// panics.
#[test]
fn the_reference_library_refuses_what_it_cannot_solve() {
    use vbi_reference::{Beam, Crossing, GRAVITY, SolveOptions, SprungMass, solve};
    let beam = |length: f64| Beam {
        table: None,
        length,
        bending_stiffness: 8.3e9,
        mass_per_length: 2303.0,
        damping_ratio: 0.0,
        modes: 10,
    };
    let crossing = |length| {
        Crossing::of_masses(beam(length), 27.78, GRAVITY, vec![SprungMass::new(0.0, 5750.0, 1.595e6, 0.0)], vec![])
    };
    for length in [1e-200, 1e200] {
        let e = solve(&crossing(length), &SolveOptions::new(1e-3, 1.0)).unwrap_err().to_string();
        assert!(e.contains("length") && e.contains("modal frequencies"), "{e}");
    }
    let e = solve(&crossing(25.0), &SolveOptions::new(1e-300, 1.0)).unwrap_err().to_string();
    assert!(e.contains("step") && e.contains("samples"), "{e}");
}
