//! Messages that name the file and read well (issue 13, class 9): an SSP archive is recognised by
//! its extension in any case, a file that is not a zip says so with its name, numbers in refusals
//! are written with an exponent where positional would be long, and swapped FMU libraries are named
//! as such.

use std::process::Command;

fn vbi(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vbi")).args(args).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn an_ssp_in_capitals_that_is_no_zip_is_named() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["system.SSP", "system.Ssp"] {
        let path = dir.path().join(name);
        std::fs::write(&path, "[bridge]\nlength = 25.0\n").unwrap();
        let (ok, err) = vbi(&["run", path.to_str().unwrap(), "--quiet"]);
        assert!(!ok && err.contains(name) && err.contains("not a zip archive"), "{err}");
        assert!(!err.contains("UTF-8"), "{err}");
    }
}

#[test]
fn tiny_and_huge_numbers_are_written_with_an_exponent() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.toml");
    for (value, shown) in [("-1e-300", "-1e-300"), ("-3e200", "-3e200"), ("-2.5", "-2.5")] {
        let text = format!(
            "[bridge]\nlength = 25.0\nEI = 8.3e9\nmass_per_length = {value}\n[train]\nspeed = 27.78\n[[train.force]]\nforce = 1e5\n"
        );
        std::fs::write(&path, text).unwrap();
        let (ok, err) = vbi(&["reference", path.to_str().unwrap(), "--quiet"]);
        assert!(!ok && err.contains("bridge.mass_per_length") && err.contains(&format!("got {shown}")), "{err}");
        assert!(err.len() < 300, "{err}");
    }
}

/// Vehicle and Bridge libraries swapped in VBI_FMU_LIB_DIR: the message says which library is which
/// model, not that an FMU lacks a binary.
#[test]
fn swapped_fmu_libraries_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let libraries = vbi::package::fmu_libraries().unwrap();
    let find = |id: &str| libraries.iter().find(|(i, _)| i == id).unwrap().1.clone();
    let (vehicle, bridge) = (find("Vehicle"), find("Bridge"));
    std::fs::copy(&bridge, dir.path().join(vehicle.file_name().unwrap())).unwrap();
    std::fs::copy(&vehicle, dir.path().join(bridge.file_name().unwrap())).unwrap();
    let scenario = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/thesis-e1-single-25m.toml");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args(["run", scenario, "--quiet", "--out"])
        .arg(dir.path().join("out.csv"))
        .env("VBI_FMU_LIB_DIR", dir.path())
        .env("VBI_CACHE_DIR", dir.path().join("cache"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{err}");
    assert!(
        err.contains("swapped") && (err.contains("is the `Bridge` model") || err.contains("is the `Vehicle` model")),
        "{err}"
    );
}
