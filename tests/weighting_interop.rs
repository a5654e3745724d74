//! A second opinion on the comfort weightings: SciPy simulates the standards' analog filters (ISO
//! 2631-1:1997 eqs. A.1–A.5 with Table A.2's Wk, ISO 2631-4:2001 Table A.1's Wb) in the time domain
//! (`scipy.signal.lsim` of the product of the four transfer functions, written here from the
//! standards' formulas), on a multi-tone record; ours applies H(j2πf) to the record's spectrum. The
//! weighted RMS of the steady part must agree. SciPy comes from the test environment `.venv` that
//! `scripts/test` makes: without it the test fails, it does not skip.

use std::path::Path;
use std::process::Command;

use vbi_comfort::measures::rms;
use vbi_comfort::weighting::{WB_ISO, WK};

const SCRIPT: &str = r#"
import json, sys
import numpy as np
from scipy import signal
a = np.loadtxt(sys.argv[1])
fs = float(sys.argv[2])
t = np.arange(len(a)) / fs
# (f1, f2, f3, f4, Q4, f5, Q5, f6, Q6, K): ISO 2631-1 Table A.2 (Wk), ISO 2631-4 Table A.1 (Wb).
TABLE = {"Wk": (0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0),
         "Wb": (0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024)}
def weighting(f1, f2, f3, f4, q4, f5, q5, f6, q6, k):
    w = lambda f: 2 * np.pi * f
    q1 = 1 / np.sqrt(2)
    factors = [
        ([1, 0, 0], [1, w(f1) / q1, w(f1) ** 2]),              # high pass (A.1)
        ([w(f2) ** 2], [1, w(f2) / q1, w(f2) ** 2]),          # low pass (A.2)
        ([1 / w(f3), 1], [1 / w(f4) ** 2, 1 / (q4 * w(f4)), 1]),  # a-v transition (A.3)
        ([1, w(f5) / q5, w(f5) ** 2], [1, w(f6) / q6, w(f6) ** 2]),  # upward step (A.4)
    ]
    num, den = np.array([k]), np.array([1.0])
    for n, d in factors:
        num, den = np.polymul(num, n), np.polymul(den, d)
    return num, den
steady = t >= float(sys.argv[3])
out = {}
for name, p in TABLE.items():
    _, y, _ = signal.lsim(weighting(*p), a, t)
    out[name] = float(np.sqrt(np.mean(y[steady] ** 2)))
print(json.dumps(out))
"#;

#[test]
fn weighted_rms_agrees_with_scipy_s_time_domain_filters() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let python = root.join(".venv/bin/python");
    assert!(python.exists(), "{} is missing: scripts/test makes it (numpy, scipy)", python.display());
    let dir = tempfile::tempdir().unwrap();
    // Tones from 0.8 to 40 Hz over 100 s at 2 kHz (fine enough that lsim's first-order hold leaves
    // below 0.1 % at 40 Hz); the first 40 s let the 0.4 Hz band limit's transient die out (below
    // 1e-4 of the tones by then) in both.
    let (fs, seconds, settled) = (2000.0, 100.0, 40.0);
    let n = (fs * seconds) as usize;
    let tones = [(0.8, 0.3), (2.0, 0.2), (5.0, 0.15), (9.0, 0.1), (16.0, 0.08), (40.0, 0.05)];
    let a: Vec<f64> = (0..n)
        .map(|k| tones.iter().map(|(f, amp)| amp * (2.0 * std::f64::consts::PI * f * k as f64 / fs).sin()).sum())
        .collect();
    let first = (settled * fs) as usize;
    let ours = [("Wb", rms(&WB_ISO.apply(&a, 1.0 / fs)[first..])), ("Wk", rms(&WK.apply(&a, 1.0 / fs)[first..]))];
    let record = dir.path().join("a.txt");
    std::fs::write(&record, a.iter().map(|v| format!("{v:e}\n")).collect::<String>()).unwrap();
    let out = Command::new(&python)
        .args(["-c", SCRIPT])
        .arg(&record)
        .arg(fs.to_string())
        .arg(settled.to_string())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let theirs: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for (name, ours) in ours {
        let other = theirs[name].as_f64().unwrap();
        println!("{name}: ours {ours:.6} m/s², SciPy {other:.6} m/s²");
        // 0.2 %: the hold's error at the highest tone, with margin; a wrong factor moves it by
        // several percent.
        assert!((ours / other - 1.0).abs() < 2e-3, "{name}: {ours} against {other}");
    }
}
