//! Helpers shared by the end-to-end tests.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

/// Builds a cargo target of the workspace in the test profile (`cargo test --test X` alone does not
/// build other packages or examples): `args` are e.g. `["-p", "vbi-faulty-fmu"]`.
pub fn cargo_build(args: &[&str]) {
    let status = Command::new(env!("CARGO"))
        .arg("build")
        .arg("--quiet")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .status()
        .expect("cargo runs");
    assert!(status.success(), "cargo build {args:?} failed");
}

/// A workspace library beside the FMU libraries of this profile, by its cargo name (e.g. `faulty`).
pub fn library(stem: &str) -> PathBuf {
    let (_, any) = vbi::package::fmu_libraries().unwrap().into_iter().next().unwrap();
    any.with_file_name(format!("{}{stem}{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX))
}

/// An example of this package, built.
pub fn example(name: &str) -> PathBuf {
    cargo_build(&["--example", name]);
    example_of_workspace(name)
}

/// An example of any workspace package, built before with `cargo_build(&["-p", P, "--example", name])`.
pub fn example_of_workspace(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("test executable");
    exe.parent().and_then(|p| p.parent()).expect("target/<profile>").join("examples").join(name)
}
