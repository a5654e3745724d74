//! One output policy for every command that writes (issue 26, class 1): no output may be an input,
//! a link to one, or a file of the FMU cache, and a folder a command writes may not hold its input
//! where it writes. Each case is refused with a message naming the option, and the input keeps its
//! bytes. On 4c10fa7, `vbi reference s.toml --out s.toml` exited 0 with the scenario replaced by the
//! CSV, and `vbi fmu f/Vehicle.fmu --out-dir f` and `vbi run … --out <cache>/…` wrote over their
//! inputs and the cache.

use std::path::Path;
use std::process::Command;

const DEMO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/demo.toml");

/// Runs vbi with the FMU cache at `cache`; (success, stderr).
fn vbi(args: &[&str], cache: &Path) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vbi")).args(args).env("VBI_CACHE_DIR", cache).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn no_command_writes_over_its_input_or_the_cache() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    std::fs::create_dir_all(&cache).unwrap();
    let scenario = dir.path().join("s.toml");
    std::fs::copy(DEMO, &scenario).unwrap();
    let original = std::fs::read(&scenario).unwrap();
    let s = scenario.to_str().unwrap();
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink(&scenario, &link).unwrap();
    let fmus = dir.path().join("f");
    std::fs::create_dir_all(&fmus).unwrap();
    std::fs::copy(DEMO, fmus.join("Vehicle.fmu")).unwrap();
    let vehicle = fmus.join("Vehicle.fmu");
    let in_cache = cache.join("x.csv");
    let report = dir.path().join("report");
    std::fs::create_dir_all(&report).unwrap();
    let study = dir.path().join("study");
    std::fs::create_dir_all(&study).unwrap();
    let inside = study.join("sweep.csv");
    std::fs::copy(DEMO, &inside).unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["reference", s, "--out", s], "--out"),
        (vec!["reference", s, "--out", link.to_str().unwrap()], "--out"),
        (vec!["run", s, "--out", link.to_str().unwrap()], "--out"),
        (vec!["run", s, "--out", in_cache.to_str().unwrap()], "inside the FMU cache"),
        (vec!["fmu", vehicle.to_str().unwrap(), "--out-dir", fmus.to_str().unwrap()], "--out "),
        (vec!["fmu", s, "--out-dir", cache.to_str().unwrap()], "inside the FMU cache"),
        (vec!["demo", "--out", cache.to_str().unwrap()], "inside the FMU cache"),
        (vec!["profile", s, "--out", link.to_str().unwrap()], "--out"),
        (vec!["sweep", inside.to_str().unwrap(), "--speeds", "100:110:10", "--out", study.to_str().unwrap()], "--out"),
        (vec!["verify", "--quick", "--out", cache.to_str().unwrap()], "inside the FMU cache"),
    ];
    for (args, says) in &cases {
        let (ok, err) = vbi(args, &cache);
        assert!(!ok && err.contains(says), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    let csv = dir.path().join("r.csv");
    let (ok, err) = vbi(&["reference", s, "--out", csv.to_str().unwrap(), "--quiet"], &cache);
    assert!(ok, "{err}");
    std::os::unix::fs::symlink(&csv, report.join("index.html")).unwrap();
    let csv_bytes = std::fs::read(&csv).unwrap();
    let (ok, err) = vbi(&["comfort", csv.to_str().unwrap(), "--report", report.to_str().unwrap()], &cache);
    assert!(!ok && err.contains("--report"), "{err}");
    assert_eq!(std::fs::read(&csv).unwrap(), csv_bytes, "the record kept its bytes");
    assert_eq!(std::fs::read(&scenario).unwrap(), original, "the scenario kept its bytes");
    assert_eq!(std::fs::read(&inside).unwrap(), std::fs::read(DEMO).unwrap());
    assert!(!in_cache.exists());
    // Written whole: no temporary file is left beside an output.
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".part"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

/// Cache entries are checked by their hash when opened (issue 26, class 1): a library copy
/// overwritten with other bytes of the same size, or a modelDescription changed, is made again and
/// the run gives the same bytes as before. On 4c10fa7 only a missing part was made again, and a
/// damaged library was loaded.
#[test]
fn a_damaged_cache_entry_is_made_again() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let (a, b) = (dir.path().join("a.csv"), dir.path().join("b.csv"));
    let (ok, err) = vbi(&["run", DEMO, "--quiet", "--out", a.to_str().unwrap()], &cache);
    assert!(ok, "{err}");
    let mut damaged = 0;
    for entry in std::fs::read_dir(&cache).unwrap().filter_map(|e| e.ok()) {
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with("lib-") {
            for file in std::fs::read_dir(&path).unwrap().filter_map(|e| e.ok()) {
                if file.file_name().to_string_lossy().ends_with(std::env::consts::DLL_SUFFIX) {
                    let size = std::fs::metadata(file.path()).unwrap().len() as usize;
                    std::fs::write(file.path(), vec![0x5a; size]).unwrap();
                    damaged += 1;
                }
            }
        } else if name.starts_with("Bridge-") {
            let md = path.join("modelDescription.xml");
            let text = std::fs::read_to_string(&md).unwrap();
            std::fs::write(&md, text.replace("causality=\"output\"", "causality=\"input\"")).unwrap();
            damaged += 1;
        }
    }
    assert!(damaged >= 3, "{damaged} files damaged");
    let (ok, err) = vbi(&["run", DEMO, "--quiet", "--out", b.to_str().unwrap()], &cache);
    assert!(ok, "{err}");
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}
