//! Runs the Python tests of the FMUs (tests/python, pytest with fmpy) against this build's `vbi`.
//! The Python is `$VBI_PYTHON`, else the workspace's `.venv/bin/python` (made by `scripts/test`).

use std::path::Path;
use std::process::Command;

#[test]
fn fmpy_tests_pass() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let python = std::env::var("VBI_PYTHON").unwrap_or_else(|_| root.join(".venv/bin/python").display().to_string());
    let probe = Command::new(&python).args(["-c", "import fmpy, pytest, xdist, numpy"]).status();
    assert!(
        probe.is_ok_and(|s| s.success()),
        "no Python with fmpy, pytest, pytest-xdist and numpy at {python}: run `scripts/test` (it makes .venv), or set VBI_PYTHON"
    );
    let out = Command::new(&python)
        // Two workers: the two cores of the test machine.
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "-n", "2", "tests/python"])
        .env("VBI_BIN", env!("CARGO_BIN_EXE_vbi"))
        .current_dir(root)
        .output()
        .expect("pytest runs");
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    println!("{text}");
    assert!(out.status.success(), "pytest failed:\n{text}");
}
