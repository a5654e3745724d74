//! Values that parse but are not physical (issue 13, class 5): every physical key at 1e±300 and beyond
//! its plausible range, and keys that are fine alone but not together (a beam that the train's weight
//! would bend past a tenth of its span), are refused by name before anything runs, in `vbi run` and
//! `vbi reference`; and the Bridge FMU given such parameters directly (as fmpy would) never answers
//! fmi2OK with a value that is not finite.

use std::process::Command;

use vbi_cosim::{Fmu, Instance, Simulator};

const BASE: &str = "[bridge]\nlength = 25.0\nE = 2.87e9\nI = 2.90\nmass_per_length = 2303.0\nmodes = 10\n\
[train]\nspeed = 27.78\n[[train.vehicle]]\noffset = 0.0\nmass = 5750.0\nstiffness = 1.595e6\ndamping = 1000.0\n\
unsprung_mass = 0.0\n[[train.force]]\noffset = 3.0\nforce = 1e5\n[run]\nstep = 0.001\ngravity = 9.81\n";

/// (exit code, stderr) of `vbi ARGS`.
fn vbi(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vbi")).args(args).env("RUST_BACKTRACE", "0").output().unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// BASE with the line `key = …` of `section` (the first after its header) set to `value`.
fn edited(section: &str, key: &str, value: &str) -> String {
    let start = BASE.find(section).unwrap();
    let at = start + BASE[start..].find(&format!("\n{key} = ")).unwrap() + 1;
    let end = at + BASE[at..].find('\n').unwrap();
    format!("{}{key} = {value}{}", &BASE[..at], &BASE[end..])
}

#[test]
fn the_base_case_runs() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("base.toml");
    std::fs::write(&path, BASE).unwrap();
    for command in ["run", "reference"] {
        let out = dir.path().join(format!("{command}.csv"));
        let (code, err) = vbi(&[command, path.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()]);
        assert_eq!(code, Some(0), "{command}: {err}");
    }
}

#[test]
fn values_beyond_the_physical_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    // (section, key, values, the key the message must name)
    let cases: &[(&str, &str, &[&str], &str)] = &[
        ("[bridge]", "length", &["1e300", "1e-300", "0.01", "2e4"], "bridge.length"),
        ("[bridge]", "E", &["1e300", "1e-300", "1e14"], "bridge.E"),
        ("[bridge]", "I", &["1e300", "1e-300"], "bridge.I"),
        ("[bridge]", "mass_per_length", &["1e300", "1e-300", "1e8"], "bridge.mass_per_length"),
        ("[train]", "speed", &["1e300", "1e-300", "2000"], "train.speed"),
        ("[train.vehicle]", "mass", &["1e300", "1e-300", "1e8"], "train.vehicle[1].mass"),
        ("[train.vehicle]", "stiffness", &["1e300", "1e-300", "1e13"], "train.vehicle[1].stiffness"),
        ("[train.vehicle]", "damping", &["1e300", "1e11"], "train.vehicle[1].damping"),
        ("[train.vehicle]", "unsprung_mass", &["1e300", "1e8"], "train.vehicle[1].unsprung_mass"),
        ("[train.vehicle]", "offset", &["1e300", "1e6"], "train.vehicle[1].offset"),
        ("[train.force]", "force", &["1e300", "-1e300", "2e9"], "train.force[1].force"),
        ("[train.force]", "offset", &["1e300"], "train.force[1].offset"),
        ("[run]", "gravity", &["1e300", "2000"], "run.gravity"),
        // Each within its range, but together a beam that the train would bend by 1.8e4 km.
        ("[bridge]", "I", &["1e-9"], "bridge.EI"),
    ];
    for (section, key, values, named) in cases {
        for value in *values {
            let path = dir.path().join("case.toml");
            std::fs::write(&path, edited(section, key, value)).unwrap();
            let out = dir.path().join("out.csv");
            for command in ["run", "reference"] {
                let (code, err) = vbi(&[command, path.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()]);
                let case = format!("{command}, {section} {key} = {value}");
                assert!(code.is_some_and(|c| c != 0), "{case}: exit {code:?}: {err}");
                assert!(err.contains(&format!("{named}:")), "{case}: the message names {named}: {err}");
                assert!(!err.contains("panicked"), "{case}: {err}");
            }
        }
    }
    // The reference's own tolerances: below double precision, or no tolerance at all.
    for (key, value) in [("rtol", "1e-300"), ("rtol", "0.5"), ("atol", "1e300")] {
        let path = dir.path().join("case.toml");
        std::fs::write(&path, format!("{BASE}[reference]\n{key} = {value}\n")).unwrap();
        let (code, err) = vbi(&["reference", path.to_str().unwrap(), "--quiet"]);
        assert!(code.is_some_and(|c| c != 0) && err.contains(&format!("reference.{key}:")), "{key} {value}: {err}");
    }
}

/// BASE's system as an SSP (in a folder kept while it is open), and the bridge's index in it.
fn base_system() -> (tempfile::TempDir, vbi_cosim::ssp::SspSystem, usize) {
    let dir = tempfile::tempdir().unwrap();
    let scenario = vbi_scenario::Scenario::parse(BASE, "base").unwrap();
    let fmus = vbi::coupled::ScenarioFmus::new(&scenario).unwrap();
    let ssp = dir.path().join("system.ssp");
    fmus.write_ssp(&ssp, 1.0).unwrap();
    let system = vbi_cosim::ssp::SspSystem::open(&ssp).unwrap();
    let index = system.structure.components.iter().position(|c| c.name == "bridge").unwrap();
    (dir, system, index)
}

/// The Bridge FMU with parameters no scenario would pass, set through the FMI API: a beam of EI 1e300
/// and 1e-300 kg/m (ω infinite), a train at 1e300 m/s: each either refuses a call or answers finite
/// values, whatever is asked.
#[test]
fn the_bridge_fmu_never_answers_ok_with_values_that_are_not_finite() {
    let (_dir, system, index) = base_system();
    let fmu: &Fmu = &system.fmus[index];
    let vr = |name: &str| fmu.description.variable(name).unwrap().value_reference;
    let outputs: Vec<u32> = ["midspan.u", "midspan.a", "contact[1].u", "contact[1].a"].iter().map(|n| vr(n)).collect();
    for (name, value) in [("EI", 1e300), ("mass_per_length", 1e-300), ("speed", 1e300), ("length", 1e-300)] {
        let mut bridge = Instance::new(fmu, "bridge", false).unwrap();
        let mut answers = vec![];
        let mut run = || -> vbi_cosim::Result<()> {
            bridge.set_real(&[vr(name)], &[value])?;
            bridge.enter_initialization(0.0, Some(1.0))?;
            bridge.exit_initialization()?;
            bridge.set_real(&[vr("contact[1].x"), vr("contact[1].force")], &[3.0, 1e5])?;
            for k in 0..20 {
                bridge.do_step(k as f64 * 1e-3, 1e-3)?;
                let mut values = vec![0.0; outputs.len()];
                bridge.get_real(&outputs, &mut values)?;
                answers.extend(values);
            }
            Ok(())
        };
        let outcome = run();
        assert!(answers.iter().all(|v| v.is_finite()), "{name} = {value:e}: fmi2OK with {answers:?}");
        // Each of these ends in a refusal that says why (the state, or the step's phase).
        let e = outcome.expect_err("a beam that cannot be stepped is not stepped").to_string();
        assert!(e.contains("no longer finite") || e.contains("phase"), "{name} = {value:e}: {e}");
    }
}

/// The FMUs' inputs in their physical ranges (issue 26, class 6): the Bridge refuses a wheel load of
/// 1e12 N (it answered fmi2OK with a midspan of −76 m before) and a contact 1e9 m away, naming the
/// input; a step with ordinary inputs still runs.
#[test]
fn the_bridge_fmu_refuses_inputs_beyond_any_physical_load() {
    let (_dir, system, index) = base_system();
    let fmu: &Fmu = &system.fmus[index];
    let vr = |name: &str| fmu.description.variable(name).unwrap().value_reference;
    for (x, force, refused) in
        [(3.0, 1e5, None), (3.0, 1e12, Some("contact[1].force")), (1e9, 1e5, Some("contact[1].x"))]
    {
        let mut bridge = Instance::new(fmu, "bridge", false).unwrap();
        bridge.enter_initialization(0.0, Some(1.0)).unwrap();
        bridge.exit_initialization().unwrap();
        bridge.set_real(&[vr("contact[1].x"), vr("contact[1].force")], &[x, force]).unwrap();
        let stepped = bridge.do_step(0.0, 1e-3);
        match refused {
            None => stepped.unwrap(),
            Some(input) => {
                let e = stepped.expect_err("an absurd input is refused").to_string();
                assert!(e.contains(input), "{force:e} N at {x} m: {e}");
            }
        }
    }
}

/// Rayleigh damping that makes a kept mode overdamped (ζ ≥ 1) is refused, naming the mode, as a
/// `damping_ratio` of 1 is (issue 26, class 6); a light Rayleigh damping runs.
#[test]
fn rayleigh_damping_that_overdamps_a_kept_mode_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let with = |rayleigh: &str| {
        let path = dir.path().join("r.toml");
        std::fs::write(&path, BASE.replace("modes = 10\n", &format!("modes = 10\nrayleigh = {rayleigh}\n"))).unwrap();
        let out = dir.path().join("r.csv");
        vbi(&["run", path.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()])
    };
    let (code, stderr) = with("[0.05, 1e-4]");
    assert_eq!(code, Some(0), "{stderr}");
    // a_K = 0.05 s: mode 10 of the 25 m beam (ω ≈ 2.9e3 rad/s) has ζ ≈ 73.
    let (code, stderr) = with("[0.0, 0.05]");
    assert_ne!(code, Some(0));
    assert!(stderr.contains("bridge.rayleigh") && stderr.contains("not below 1"), "{stderr}");
}
