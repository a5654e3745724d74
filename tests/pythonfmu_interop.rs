//! A third-party FMU made with PythonFMU (from PyPI, built here) runs in the master with the same
//! results as fmpy's simulate_fmu. Needs the `.venv` of scripts/test (it installs pythonfmu).

mod common;

use std::path::Path;
use std::process::Command;

fn python() -> String {
    std::env::var("VBI_PYTHON").unwrap_or_else(|_| concat!(env!("CARGO_MANIFEST_DIR"), "/.venv/bin/python").to_string())
}

fn read_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(|s| s.trim().to_string()).collect();
    (header, lines.map(|l| l.split(',').map(|v| v.trim().parse().unwrap()).collect()).collect())
}

#[test]
fn a_pythonfmu_fmu_runs_in_the_master_as_in_fmpy() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let py = python();
    let probe = Command::new(&py).args(["-c", "import pythonfmu, fmpy"]).status();
    assert!(
        probe.is_ok_and(|s| s.success()),
        "no Python with pythonfmu and fmpy at {py}: run scripts/test, or set VBI_PYTHON"
    );
    let dir = tempfile::tempdir().unwrap();
    let built = Command::new(&py)
        .args(["-m", "pythonfmu", "build", "-f"])
        .arg(root.join("tests/pythonfmu/oscillator.py"))
        .arg("-d")
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(built.status.success(), "pythonfmu build: {}", String::from_utf8_lossy(&built.stderr));
    let fmu = dir.path().join("Oscillator.fmu");
    let script = format!(
        "from fmpy import simulate_fmu\nr = simulate_fmu(r'{}', stop_time=2.0, step_size=0.01, output_interval=0.01)\nprint('time,x,v')\nfor row in r: print(','.join(repr(float(v)) for v in row))",
        fmu.display()
    );
    let theirs = Command::new(&py).args(["-c", &script]).output().unwrap();
    assert!(theirs.status.success(), "{}", String::from_utf8_lossy(&theirs.stderr));
    // The FMU embeds Python but does not link libpython (a Python host provides it): a native host
    // preloads it, and points the interpreter to the virtual environment's site-packages.
    let query = "import site, sysconfig, os; print(site.getsitepackages()[0]); print(os.path.join(sysconfig.get_config_var('LIBDIR'), sysconfig.get_config_var('LDLIBRARY')))";
    let out = Command::new(&py).args(["-c", query]).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let mut lines = text.lines();
    let (site, libpython) = (lines.next().unwrap().to_string(), lines.next().unwrap().to_string());
    let exe = common::example("run_fmu");
    let ours = Command::new(exe)
        .arg(&fmu)
        .args(["0.01", "2.0"])
        .env("PYTHONPATH", site)
        .env("LD_PRELOAD", libpython)
        .output()
        .unwrap();
    assert!(ours.status.success(), "{}", String::from_utf8_lossy(&ours.stderr));
    let (h1, a) = read_csv(&String::from_utf8_lossy(&theirs.stdout));
    let (h2, b) = read_csv(&String::from_utf8_lossy(&ours.stdout));
    assert_eq!((h1, a.len()), (h2, b.len()));
    for (ra, rb) in a.iter().zip(&b) {
        for (x, y) in ra.iter().zip(rb) {
            assert!((x - y).abs() <= 1e-12, "fmpy {ra:?} vs vbi {rb:?}");
        }
    }
    let moved = a.iter().map(|r| r[1]).fold(f64::INFINITY, f64::min);
    assert!(moved < 0.0, "the oscillator swings through zero");
}
