//! A second opinion on the comfort weightings: the Wb (ISO 2631-4 / ISO 8041-1 Table 3) and Wk
//! (ISO 2631-1) weighted RMS of a multi-tone record from `phonometry` (PyPI), whose
//! `apply_weighting` applies the standards' analog cascade in the frequency domain, against ours.
//!
//! phonometry needs Python 3.13 or newer. Where no such interpreter is on PATH (this project's
//! Debian 12 machines have 3.11, and neither Debian 12 nor PyPI provides a newer one), or where
//! phonometry cannot be installed, the test prints why and passes without comparing.

use std::path::Path;
use std::process::Command;

use vbi_comfort::measures::rms;
use vbi_comfort::weighting::{WB_ISO, WK};

/// The first interpreter on PATH of version 3.13 or newer.
fn python_313() -> Option<String> {
    ["python3.15", "python3.14", "python3.13", "python3"].into_iter().map(String::from).find(|exe| {
        let probe = "import sys; print(int(sys.version_info >= (3, 13)))";
        Command::new(exe).args(["-c", probe]).output().is_ok_and(|o| o.status.success() && o.stdout.starts_with(b"1"))
    })
}

/// A venv with phonometry and numpy under `dir`, or why not.
fn phonometry_python(dir: &Path) -> Result<std::path::PathBuf, String> {
    let exe = python_313().ok_or("no Python 3.13 or newer on PATH (phonometry needs it)")?;
    let venv = dir.join("venv");
    let made = Command::new(&exe).args(["-m", "venv"]).arg(&venv).output().map_err(|e| e.to_string())?;
    if !made.status.success() {
        return Err(format!("{exe} -m venv failed: {}", String::from_utf8_lossy(&made.stderr)));
    }
    let python = venv.join("bin/python");
    let pip = Command::new(&python).args(["-m", "pip", "install", "-q", "phonometry==3.2.0", "numpy"]).output();
    match pip {
        Ok(o) if o.status.success() => Ok(python),
        Ok(o) => Err(format!("pip install phonometry failed: {}", String::from_utf8_lossy(&o.stderr))),
        Err(e) => Err(e.to_string()),
    }
}

const SCRIPT: &str = r#"
import json, sys
import numpy as np
try:
    from phonometry.vibration.human.exposure import apply_weighting
except ImportError:
    from phonometry import apply_weighting
a = np.loadtxt(sys.argv[1])
fs = float(sys.argv[2])
print(json.dumps({name: float(np.sqrt(np.mean(apply_weighting(a, fs, name=name) ** 2))) for name in ("Wb", "Wk")}))
"#;

#[test]
fn weighted_rms_agrees_with_phonometry() {
    let dir = tempfile::tempdir().unwrap();
    // Tones at 0.8, 2, 5, 9, 16 and 40 Hz, whole periods over 100 s at 500 Hz (a circular record for
    // phonometry's FFT; ours pads with zeros, whose edge effect is below 0.3 % of the RMS here).
    let (fs, seconds) = (500.0, 100.0);
    let n = (fs * seconds) as usize;
    let tones = [(0.8, 0.3), (2.0, 0.2), (5.0, 0.15), (9.0, 0.1), (16.0, 0.08), (40.0, 0.05)];
    let a: Vec<f64> = (0..n)
        .map(|k| tones.iter().map(|(f, amp)| amp * (2.0 * std::f64::consts::PI * f * k as f64 / fs).sin()).sum())
        .collect();
    let ours = [("Wb", rms(&WB_ISO.apply(&a, 1.0 / fs))), ("Wk", rms(&WK.apply(&a, 1.0 / fs)))];
    println!("ours: {ours:?}");
    let python = match phonometry_python(dir.path()) {
        Ok(p) => p,
        Err(why) => {
            println!("skipped: {why}");
            return;
        }
    };
    let record = dir.path().join("a.txt");
    std::fs::write(&record, a.iter().map(|v| format!("{v:e}\n")).collect::<String>()).unwrap();
    let out = Command::new(&python).args(["-c", SCRIPT]).arg(&record).arg(fs.to_string()).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let theirs: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for (name, ours) in ours {
        let other = theirs[name].as_f64().unwrap();
        println!("{name}: ours {ours:.6} m/s², phonometry {other:.6} m/s²");
        assert!((ours / other - 1.0).abs() < 0.005, "{name}: {ours} against {other}");
    }
}
