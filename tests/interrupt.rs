//! SIGINT or SIGTERM during a run (issue 13, class 4): the run stops at the next communication point,
//! says where, exits non-zero, and the CSV holds every row until then, each complete.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn a_signal_stops_the_run_with_complete_rows() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/virm6-coach-25m.toml");
    for signal in ["-INT", "-TERM"] {
        let csv = dir.path().join(format!("run{signal}.csv"));
        // 512 000 steps: far longer than the wait below.
        let child = Command::new(env!("CARGO_BIN_EXE_vbi"))
            .args(["run", scenario, "--step", "1e-5", "--quiet", "--out"])
            .arg(&csv)
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let started = Instant::now();
        while std::fs::read_to_string(&csv).map_or(0, |t| t.lines().count()) < 100 {
            assert!(started.elapsed() < Duration::from_secs(60), "no rows after 60 s");
            std::thread::sleep(Duration::from_millis(50));
        }
        let killed = Command::new("kill").args([signal, &child.id().to_string()]).status().unwrap();
        assert!(killed.success());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{signal}: exit 0");
        assert!(err.contains("interrupted by SIGINT or SIGTERM") && err.contains("at t = "), "{signal}: {err}");
        let text = std::fs::read_to_string(&csv).unwrap();
        let mut lines = text.lines();
        let width = lines.next().unwrap().split(',').count();
        let rows: Vec<&str> = lines.collect();
        assert!(rows.len() >= 99 && text.ends_with('\n'), "{signal}: {} rows", rows.len());
        for row in &rows {
            let values: Vec<f64> = row.split(',').map(|v| v.parse().unwrap()).collect();
            assert_eq!(values.len(), width, "{signal}: a cut row");
        }
    }
}
