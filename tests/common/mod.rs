//! Helpers shared by the end-to-end tests.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

/// Builds a cargo target of the workspace in the test profile (`cargo test --test X` alone does not
/// build other packages or examples): `args` are e.g. `["-p", "vbi-faulty-fmu"]`. The whole
/// workspace is built (`-p` only says what the caller needs): one package alone resolves other
/// features and would rebuild its dependencies, and the FMU libraries beside them.
pub fn cargo_build(args: &[&str]) {
    let mut rest = Vec::new();
    let mut given = args.iter();
    while let Some(&arg) = given.next() {
        if arg == "-p" {
            given.next();
        } else {
            rest.push(arg);
        }
    }
    let status = Command::new(env!("CARGO"))
        .arg("build")
        .arg("--quiet")
        .args(["--profile", profile(), "--workspace", "--exclude", "vbi-python"])
        .args(&rest)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .status()
        .expect("cargo runs");
    assert!(status.success(), "cargo build {args:?} failed");
}

/// The cargo profile this test executable was built in (`target/<dir>/deps/`): `release`, or `dev`
/// for `target/debug`.
pub fn profile() -> &'static str {
    let exe = std::env::current_exe().expect("test executable");
    let dir = exe.parent().and_then(|p| p.parent()).and_then(|p| p.file_name()).and_then(|n| n.to_str());
    match dir {
        Some("release") => "release",
        _ => "dev",
    }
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

/// A copy of the zip archive `from` (an .fmu or .ssp) at `to`, each entry's bytes passed through
/// `edit(name, bytes)`.
pub fn rewritten(from: &std::path::Path, to: &std::path::Path, edit: impl Fn(&str, Vec<u8>) -> Vec<u8>) {
    use std::io::{Read, Write};
    let mut archive = zip::ZipArchive::new(std::fs::File::open(from).unwrap()).unwrap();
    let mut writer = zip::ZipWriter::new(std::fs::File::create(to).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).unwrap();
        let name = entry.name().to_string();
        let mut data = Vec::new();
        entry.read_to_end(&mut data).unwrap();
        let data = edit(&name, data);
        writer.start_file(name.as_str(), options).unwrap();
        writer.write_all(&data).unwrap();
    }
    writer.finish().unwrap();
}

/// A copy of the zip archive `from` at `to` with entry `name`'s text `edit`ed.
pub fn with_entry_edited(from: &std::path::Path, to: &std::path::Path, name: &str, edit: impl Fn(String) -> String) {
    rewritten(
        from,
        to,
        |entry, data| if entry == name { edit(String::from_utf8(data).unwrap()).into_bytes() } else { data },
    );
}

/// A logger that drops every message.
unsafe extern "C" fn quiet(
    _: *mut std::ffi::c_void,
    _: *const std::ffi::c_char,
    _: vbi_fmi2::ffi::Fmi2Status,
    _: *const std::ffi::c_char,
    _: *const std::ffi::c_char,
) {
}

/// An instance of M for `config` through the layer the shared libraries export, initialized
/// (fmi2SetupExperiment at 0, through initialization mode), logging nowhere.
pub fn initialized_instance<M: vbi_fmi2::Model>(config: &str) -> vbi_fmi2::ffi::Fmi2Component {
    use std::ffi::{c_char, c_void};
    use vbi_fmi2::entry;
    use vbi_fmi2::ffi::{Fmi2CallbackFunctions, Fmi2Status};
    use vbi_fmi2::instance::{Instance, Logger};
    let callbacks = Fmi2CallbackFunctions {
        // SAFETY: the layer calls the logger with the fixed arguments only (no variadic ones).
        logger: Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char),
                vbi_fmi2::ffi::Fmi2CallbackLogger,
            >(quiet)
        }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let model = M::from_config(config).unwrap();
    let guid = vbi_fmi2::guid::guid(M::IDENTIFIER, config);
    let c = Box::into_raw(Box::new(Instance::new("test".into(), Logger::new(&callbacks), false, model).with_guid(guid)))
        as vbi_fmi2::ffi::Fmi2Component;
    assert_eq!(entry::setup_experiment::<M>(c, 0.0), Fmi2Status::Ok);
    assert_eq!(entry::enter_initialization_mode::<M>(c), Fmi2Status::Ok);
    assert_eq!(entry::exit_initialization_mode::<M>(c), Fmi2Status::Ok);
    c
}

/// fmi2GetFMUstate then fmi2SerializeFMUstate of an instance of M: the state's bytes.
pub fn serialized_state<M: vbi_fmi2::Model>(c: vbi_fmi2::ffi::Fmi2Component) -> Vec<u8> {
    use vbi_fmi2::entry;
    use vbi_fmi2::ffi::Fmi2Status;
    let (mut state, mut size) = (std::ptr::null_mut(), 0usize);
    unsafe {
        assert_eq!(entry::get_fmu_state::<M>(c, &mut state), Fmi2Status::Ok);
        assert_eq!(entry::serialized_fmu_state_size::<M>(c, state, &mut size), Fmi2Status::Ok);
        let mut bytes = vec![0 as std::ffi::c_char; size];
        assert_eq!(entry::serialize_fmu_state::<M>(c, state, bytes.as_mut_ptr(), size), Fmi2Status::Ok);
        entry::free_fmu_state::<M>(c, &mut state);
        bytes.into_iter().map(|b| b as u8).collect()
    }
}

/// The seed every property test draws its cases from unless `PROPTEST_RNG_SEED` gives another, so
/// that every run (CI's among them) tries the same cases.
pub const PROPTEST_SEED: u64 = 0x7669_6b6f_6d65_6e16;

/// The property tests' configuration: `PROPTEST_CASES` cases (default `default_cases`), the seed
/// [`PROPTEST_SEED`] unless `PROPTEST_RNG_SEED` gives one, and failures persisted beside the test's
/// source (`tests/NAME.proptest-regressions`), whose cases are replayed before any new one. The seed
/// is printed, so that a failing test names the seed that reruns it beside proptest's shrunk input.
pub fn proptest_config(default_cases: u32) -> proptest::test_runner::Config {
    use proptest::test_runner::{Config, FileFailurePersistence, RngSeed};
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(default_cases);
    let persistence = FileFailurePersistence::SourceParallel("proptest-regressions");
    let mut config = Config { cases, failure_persistence: Some(Box::new(persistence)), ..Config::default() };
    if config.rng_seed == RngSeed::Random {
        config.rng_seed = RngSeed::Fixed(PROPTEST_SEED);
    }
    eprintln!("proptest: {cases} cases, seed {} (rerun with PROPTEST_RNG_SEED={})", config.rng_seed, config.rng_seed);
    config
}
