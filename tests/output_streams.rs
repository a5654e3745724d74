//! Every command that prints, when its standard output fails (issue 26, class 2): a closed pipe
//! (`vbi … | head -1`) ends it quietly by SIGPIPE, as other command-line tools end, with nothing on
//! standard error; a full device (`> /dev/full`) gives a message and exit code 1; neither panics.
//! And a `--count` no scenario could keep is refused before any work.

use std::os::fd::FromRawFd;
use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Command, Stdio};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The printing commands, each with arguments that make it print.
fn commands(dir: &Path) -> Vec<Vec<String>> {
    let demo = root().join("scenarios/demo.toml").display().to_string();
    let csv = dir.join("reference.csv");
    let made = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args(["reference", &demo, "--quiet", "--out"])
        .arg(&csv)
        .status()
        .unwrap();
    assert!(made.success());
    let csv = csv.display().to_string();
    [
        vec!["modes", &demo, "--count", "50"],
        vec!["reference", &demo, "--quiet"],
        vec!["run", &demo, "--quiet"],
        vec!["comfort", &csv],
        vec!["verify", "matlab"],
        vec!["completions", "bash"],
        vec!["man"],
        vec!["check", &demo],
    ]
    .into_iter()
    .map(|a| a.into_iter().map(String::from).collect())
    .collect()
}

/// The writing end of a pipe nobody reads: its reading end closed (both ends close on exec, so no
/// other child inherits them).
fn closed_pipe() -> Stdio {
    let mut ends = [0; 2];
    // SAFETY: pipe fills the two descriptors it is given; the reading end is closed at once and the
    // writing end handed to Stdio, which owns it from then on.
    unsafe {
        assert_eq!(libc::pipe2(ends.as_mut_ptr(), libc::O_CLOEXEC), 0, "pipe");
        libc::close(ends[0]);
        Stdio::from(std::os::fd::OwnedFd::from_raw_fd(ends[1]))
    }
}

/// The tests of this file one at a time: a child that another test spawns while a pipe is being made
/// here can hold the pipe's reading end open, and the writer never sees it closed.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

#[test]
fn a_closed_pipe_ends_every_printing_command_quietly_and_a_full_device_fails_it() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let dir = tempfile::tempdir().unwrap();
    for args in commands(dir.path()) {
        // A pipe whose reading end is closed before the child starts: its first write meets a closed
        // pipe (a reader closed after the spawn races a child that writes little and fast).
        let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
            .args(&args)
            .current_dir(root())
            .stdout(closed_pipe())
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.signal(), Some(libc::SIGPIPE), "{args:?}: {:?}\n{stderr}", out.status);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
    for args in commands(dir.path()) {
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let out =
            Command::new(env!("CARGO_BIN_EXE_vbi")).args(&args).current_dir(root()).stdout(full).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains("No space left on device") && !stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

#[test]
fn a_mode_count_no_scenario_keeps_is_refused_and_the_arch_lists_its_modes_to_a_cut_off() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let demo = root().join("scenarios/demo.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .arg("modes")
        .arg(&demo)
        .args(["--count", "18446744073709551615"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--count") && !stderr.contains("panicked"), "{stderr}");
    // With --max-frequency and no --count: every mode up to it (44 for the 2D arch at 30 Hz), not a
    // refusal over a default the user never gave.
    let arch = root().join("scenarios/virm6-coach-arch2d.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .arg("modes")
        .arg(&arch)
        .args(["--max-frequency", "30", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let f = v["frequencies_hz"].as_array().unwrap();
    assert!(f.len() > 10 && f.iter().all(|x| x.as_f64().unwrap() <= 30.0), "{f:?}");
}
