//! The 3D Kuilenburgse spoorbrug (App. N, 5093 free degrees of freedom) with every mode up to 30 Hz
//! (issue 10): assembly and modal analysis by spectrum slicing against SciPy's `eigsh` (ARPACK,
//! shift-invert, the same matrices and shift) timed in the same run; then one VIRM-6 coach passage at
//! 125 km/h with those modes, through the FMUs.
//!
//! Checked before the figures are printed: SciPy finds the same frequencies (to 1e-6), and the
//! passage's peak midspan deflection on the track line lies between the author's Ansys values on the
//! two sides of the deck (8.3 mm at z = 0, 16 mm at z = 10.3 m; App. L.3.3), its peak body
//! accelerations within 10 % of his 3D run with 2-DOF bogies (0.203 m/s²; our coach model and
//! bogies agree within 4 %, see docs/bridges.md), every output finite.
//!
//! Targets: the modal analysis at least 10× faster than `eigsh`; the passage under 1 s on this 2-core
//! machine. SciPy is skipped (and said so) without `.venv` or `VBI_PYTHON`.
//!
//! Run: `cargo bench --bench arch3d`.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

mod common;

use common::passage;
use vbi::coupled::ScenarioFmus;
use vbi_scenario::Scenario;
use vbi_structure::space::arch3d;

const CUT_OFF_HZ: f64 = 30.0;

/// Writes the entries as three little-endian files: rows, columns (u64) and values (f64).
fn write_entries(dir: &Path, name: &str, entries: &[(usize, usize, f64)]) {
    let rows: Vec<u8> = entries.iter().flat_map(|e| (e.0 as u64).to_le_bytes()).collect();
    let columns: Vec<u8> = entries.iter().flat_map(|e| (e.1 as u64).to_le_bytes()).collect();
    let values: Vec<u8> = entries.iter().flat_map(|e| e.2.to_le_bytes()).collect();
    std::fs::write(dir.join(format!("{name}_rows.bin")), rows).unwrap();
    std::fs::write(dir.join(format!("{name}_cols.bin")), columns).unwrap();
    std::fs::write(dir.join(format!("{name}_vals.bin")), values).unwrap();
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    // SAFETY: no other thread runs yet.
    unsafe { std::env::set_var("VBI_CACHE_DIR", dir.path().join("cache")) };

    // Assembly and modal analysis, fastest of three.
    let mut ours = f64::INFINITY;
    let mut modes = None;
    for _ in 0..3 {
        let start = Instant::now();
        let (frame, _) = arch3d::kuilenburg(vbi_structure::arch::ARCH3D_GIRDER_ELEMENTS);
        let found = frame.modes(vbi_scenario::MAX_MODES, CUT_OFF_HZ).unwrap();
        ours = ours.min(start.elapsed().as_secs_f64());
        modes = Some(found);
    }
    let frequencies = modes.unwrap().frequencies();
    let count = frequencies.len();
    println!(
        "3D arch, modes up to {CUT_OFF_HZ} Hz: {count} modes ({:.4}…{:.3} Hz), assembly and spectrum slicing in {ours:.2} s",
        frequencies[0],
        frequencies[count - 1]
    );

    let python = std::env::var("VBI_PYTHON").unwrap_or_else(|_| root.join(".venv/bin/python").display().to_string());
    if Path::new(&python).exists() || std::env::var("VBI_PYTHON").is_ok() {
        let (frame, _) = arch3d::kuilenburg(vbi_structure::arch::ARCH3D_GIRDER_ELEMENTS);
        let (free, k, m) = frame.free_matrices().unwrap();
        std::fs::write(dir.path().join("n.txt"), free.len().to_string()).unwrap();
        write_entries(dir.path(), "k", &k);
        write_entries(dir.path(), "m", &m);
        let sigma = -(std::f64::consts::TAU * 0.1).powi(2);
        let out = Command::new(&python)
            .arg(root.join("benches/eigsh_peer.py"))
            .args([dir.path().to_str().unwrap(), &count.to_string(), &sigma.to_string()])
            .output()
            .unwrap();
        assert!(out.status.success(), "eigsh peer: {}", String::from_utf8_lossy(&out.stderr));
        let peer: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let seconds = peer["seconds"].as_f64().unwrap();
        let theirs: Vec<f64> = peer["frequencies_hz"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        assert_eq!(theirs.len(), count);
        let worst = frequencies.iter().zip(&theirs).map(|(a, b)| (a / b - 1.0).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-6, "SciPy's frequencies differ from ours by up to {worst:e}");
        println!(
            "SciPy eigsh (shift-invert, k = {count}) on the same {n} × {n} matrices: {seconds:.1} s, the same frequencies to {worst:.1e}; ours {:.0}× faster (target 10×)",
            seconds / ours,
            n = free.len()
        );
    } else {
        println!("SciPy peer skipped: no {python} (run scripts/test once, or set VBI_PYTHON)");
    }

    let mut scenario = Scenario::load(&root.join("scenarios/virm6-coach-arch3d.toml")).unwrap();
    scenario.bridge.max_frequency = Some(CUT_OFF_HZ);
    let fmus = ScenarioFmus::new(&scenario).unwrap();
    // The first passage builds the modes (once a process); the next ones are timed.
    let (first, peaks) = passage(&fmus, &scenario);
    for (name, value) in &peaks {
        assert!(value.is_finite(), "{name}: {value}");
    }
    let peak = |name: &str| peaks.iter().find(|(n, _)| n == name).unwrap().1;
    let midspan = peak("bridge.midspan.u");
    assert!((8.3e-3..16e-3).contains(&midspan), "peak midspan {midspan} m");
    let bodies: Vec<f64> = (1..=12).map(|c| peak(&format!("vehicle.body[{c}].a"))).collect();
    let highest = bodies.iter().copied().fold(0.0, f64::max);
    assert!((highest / 0.203 - 1.0).abs() < 0.10, "peak body acceleration {highest} vs Ansys 0.203");
    let timed: Vec<f64> = (0..3).map(|_| passage(&fmus, &scenario).0).collect();
    let best = timed.iter().copied().fold(f64::INFINITY, f64::min);
    println!(
        "checked: peak midspan {:.2} mm on the track line (Ansys 8.3 and 16 mm on the two main girders), peak body acceleration {highest:.3} m/s² (Ansys 3D 2-DOF 0.203)",
        midspan * 1e3
    );
    println!(
        "VIRM-6 coach passage at 125 km/h over the 3D arch with {count} modes: {best:.2} s (first, with the modal analysis: {first:.2} s; target 1 s)"
    );
}
