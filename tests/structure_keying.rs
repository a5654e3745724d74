//! FMUs keyed by their structure (issue 22): the FMU cache holds one FMU pair per structure (bridge
//! model, mesh and modes kept, train model and contacts, partition), and every scenario of that
//! structure runs on it with its own values set as parameters. That pair, so set, answers every
//! call as the FMUs `vbi fmu` writes for the scenario itself do (their start values are the
//! scenario's), bit for bit: in initialization mode, after every step, on every shipped scenario
//! and on a train standing on the bridge.

use std::path::Path;

use vbi::coupled::ScenarioFmus;
use vbi_cosim::{Instance, Simulator};
use vbi_scenario::Scenario;

/// Every real variable of both instances, as bits.
fn all_values(a: &mut dyn Simulator, b: &mut dyn Simulator) -> (Vec<u64>, Vec<u64>) {
    let vrs: Vec<u32> = a.description().variables.iter().filter(|v| v.is_real).map(|v| v.value_reference).collect();
    let (mut x, mut y) = (vec![0.0; vrs.len()], vec![0.0; vrs.len()]);
    a.get_real(&vrs, &mut x).unwrap();
    b.get_real(&vrs, &mut y).unwrap();
    (x.iter().map(|v| v.to_bits()).collect(), y.iter().map(|v| v.to_bits()).collect())
}

/// The structure's FMU `which` with the scenario's parameters against the scenario's own FMU: the
/// same inputs (a wheel load and a rail displacement that grow), the same answers.
fn agree(s: &Scenario, name: &str, standing: Option<f64>) {
    let fmus = ScenarioFmus::new(s).unwrap();
    let files = fmus.archives().unwrap();
    let own = ScenarioFmus::from_files(&files[0], &files[1], fmus.contacts).unwrap();
    for which in 0..2 {
        let mut keyed = fmus.instance(which, "keyed", false).unwrap();
        let mut alone = Instance::new(own.fmu(which), "alone", false).unwrap();
        let d = keyed.description().clone();
        let vr = |n: &str| d.variable(n).map(|v| v.value_reference).ok();
        if let Some(start) = standing {
            for (n, v) in [("speed", 0.0), ("start", start)] {
                if let Some(r) = vr(n) {
                    keyed.set_real(&[r], &[v]).unwrap();
                    alone.set_real(&[r], &[v]).unwrap();
                }
            }
        }
        let inputs: Vec<u32> = ["contact[1].force", "contact[1].u", "contact[1].x"]
            .iter()
            .filter_map(|n| d.variable(n).ok())
            .filter(|v| v.causality == "input")
            .map(|v| v.value_reference)
            .collect();
        for instance in [&mut keyed, &mut alone] {
            instance.enter_initialization(0.0, Some(1.0)).unwrap();
        }
        let (x, y) = all_values(&mut keyed, &mut alone);
        assert_eq!(x, y, "{name}, FMU {which}: in initialization mode");
        for instance in [&mut keyed, &mut alone] {
            instance.exit_initialization().unwrap();
        }
        for k in 0..20 {
            let t = k as f64 * 1e-3;
            let values: Vec<f64> = inputs.iter().map(|_| 1e-3 * (k + 1) as f64).collect();
            for instance in [&mut keyed, &mut alone] {
                if !inputs.is_empty() {
                    instance.set_real(&inputs, &values).unwrap();
                }
                instance.do_step(t, 1e-3).unwrap();
            }
            let (x, y) = all_values(&mut keyed, &mut alone);
            assert_eq!(x, y, "{name}, FMU {which}: after step {}", k + 1);
        }
    }
}

#[test]
fn the_structure_s_fmus_with_a_scenario_s_parameters_are_that_scenario_s_fmus() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut files: Vec<_> = std::fs::read_dir(&folder).unwrap().flatten().map(|e| e.path()).collect();
    files.sort();
    for path in files.iter().filter(|p| p.extension().is_some_and(|e| e == "toml")) {
        let s = Scenario::load(path).unwrap();
        agree(&s, &path.display().to_string(), None);
    }
    // A train standing on the bridge, whose weight is there in initialization mode: the masses,
    // springs and gravity a master sets must act at once.
    let text = "[bridge]\nlength = 10.0\nEI = 3.2e7\nmass_per_length = 2000.0\n[train]\nspeed = 1e-6\n\
                [[train.vehicle]]\nmass = 2000.0\nstiffness = 2e4\n[[train.vehicle]]\noffset = 5.5\nmass = 1500.0\n\
                stiffness = 3e4\ndamping = 100.0\nunsprung_mass = 300.0\n[run]\nunsprung = \"vehicle\"\nend = 1.0\n";
    agree(&Scenario::parse(text, "standing").unwrap(), "standing", Some(6.0));
}

/// Scenarios that differ in values only share one FMU pair; one that differs in structure has its
/// own; and a scenario of another structure is refused by FMUs not made for it.
#[test]
fn the_cache_holds_one_entry_per_structure() {
    let cache = tempfile::tempdir().unwrap();
    let run = |text: &str| {
        let path = cache.path().join("s.toml");
        std::fs::write(&path, text).unwrap();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_vbi"))
            .args(["run", path.to_str().unwrap(), "--quiet", "--out"])
            .arg(cache.path().join("out.csv"))
            .env("VBI_CACHE_DIR", cache.path().join("cache"))
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    };
    let base = "[bridge]\nlength = 25.0\nEI = 8.3e9\nmass_per_length = 2303.0\n[train]\nspeed = 27.0\n\
                [[train.vehicle]]\nmass = 5750.0\nstiffness = 1.595e6\n[run]\nend = 0.2\n";
    run(base);
    run(&base
        .replace("speed = 27.0", "speed = 33.0")
        .replace("5750.0", "9000.0")
        .replace("end = 0.2", "end = 0.3\nstep = 5e-4"));
    run(&format!(
        "description = \"another\"\n{}",
        base.replace("length = 25.0", "length = 40.0\ndamping_ratio = 0.02")
    ));
    let entries = |prefix: &str| {
        std::fs::read_dir(cache.path().join("cache"))
            .unwrap()
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().starts_with(prefix))
            .count()
    };
    assert_eq!(
        (entries("Vehicle-"), entries("Bridge-"), entries("lib-")),
        (1, 1, 2),
        "one pair, one copy of each library"
    );
    run(&base.replace("mass_per_length = 2303.0", "mass_per_length = 2303.0\nmodes = 20"));
    assert_eq!((entries("Vehicle-"), entries("Bridge-")), (2, 2), "20 modes are another structure");
    let a = Scenario::parse(base, "a").unwrap();
    let b = Scenario::parse(&base.replace("mass_per_length = 2303.0", "mass_per_length = 2303.0\nmodes = 20"), "b")
        .unwrap();
    let fmus = ScenarioFmus::new(&a).unwrap();
    let refused = fmus.system_for(&b, false).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(refused.contains("not of the structure"), "{refused}");
}

/// A 251-case speed study packages one FMU pair: every case's speed reaches the same FMUs as a
/// parameter.
#[test]
fn a_sweep_of_251_speeds_packages_one_pair() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/thesis-e1-single-25m.toml");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_vbi"))
        .arg("sweep")
        .arg(&scenario)
        .args(["--speeds", "50:300:1", "--quiet", "--out"])
        .arg(dir.path().join("study"))
        .env("VBI_CACHE_DIR", dir.path().join("cache"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let cases = std::fs::read_to_string(dir.path().join("study/sweep.csv")).unwrap().lines().count() - 1;
    assert_eq!(cases, 251);
    let names: Vec<String> = std::fs::read_dir(dir.path().join("cache"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .collect();
    let count = |prefix: &str| names.iter().filter(|n| n.starts_with(prefix)).count();
    assert_eq!((count("Vehicle-"), count("Bridge-"), count("lib-")), (1, 1, 2), "{names:?}");
}

/// The cache bounded to nothing keeps only the pair a run uses (both its libraries among them, so
/// that the run still opens them); an entry whose library copy was removed is made again; `vbi cache
/// clean` empties it and `vbi cache info` counts what it holds.
#[test]
fn the_cache_prunes_repairs_and_cleans() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let vbi = |args: &[&str], limit: &str| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_vbi"))
            .args(args)
            .env("VBI_CACHE_DIR", &cache)
            .env("VBI_CACHE_MAX_MB", limit)
            .output()
            .unwrap();
        assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let base = "[bridge]\nlength = 25.0\nEI = 8.3e9\nmass_per_length = 2303.0\n[train]\nspeed = 27.0\n\
                [[train.vehicle]]\nmass = 5750.0\nstiffness = 1.595e6\n[run]\nend = 0.2\n";
    let run = |text: &str, limit: &str| {
        let path = dir.path().join("s.toml");
        std::fs::write(&path, text).unwrap();
        let out = dir.path().join("out.csv");
        vbi(&["run", path.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()], limit);
    };
    let folders = || -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(&cache)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| !n.starts_with('.'))
            .collect();
        names.sort();
        names
    };
    run(base, "1024");
    let first = folders();
    run(&base.replace("mass_per_length = 2303.0", "mass_per_length = 2303.0\nmodes = 20"), "0");
    let second = folders();
    assert_eq!(second.len(), 4, "{second:?}");
    assert!(second.iter().filter(|n| n.starts_with("lib-")).count() == 2, "both libraries kept: {second:?}");
    assert!(first.iter().filter(|n| !n.starts_with("lib-")).all(|n| !second.contains(n)), "{first:?} {second:?}");
    // A library copy removed by hand: its entries are made again on the next run.
    for lib in second.iter().filter(|n| n.starts_with("lib-")) {
        std::fs::remove_dir_all(cache.join(lib)).unwrap();
    }
    run(base, "1024");
    assert_eq!(folders().iter().filter(|n| n.starts_with("lib-")).count(), 2);
    let info = vbi(&["cache"], "1024");
    assert!(info.contains("library copies"), "{info}");
    let cleaned = vbi(&["cache", "clean"], "1024");
    assert!(cleaned.starts_with("removed "), "{cleaned}");
    assert!(folders().is_empty(), "{:?}", folders());
}
