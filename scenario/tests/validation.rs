//! Bad scenarios are refused with a message that names the key and says why.

use vbi_scenario::{Coupling, Scenario, ScenarioError};

const GOOD: &str = r#"
[bridge]
length = 25.0
EI = 8.323e9
mass_per_length = 2303.0

[train]
speed = 27.78

[[train.vehicle]]
mass = 5750.0
stiffness = 1.595e6
"#;

fn error_of(text: &str) -> String {
    match Scenario::parse(text, "test.toml") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn assert_refused(text: &str, key: &str, why: &str) {
    let message = error_of(text);
    assert!(message.contains(key) && message.contains(why), "message `{message}` should name `{key}` and say `{why}`");
}

#[test]
fn the_minimal_scenario_takes_the_defaults() {
    let s = Scenario::parse(GOOD, "test.toml").unwrap();
    assert_eq!((s.bridge.modes, s.bridge.damping_ratio), (10, 0.0));
    assert_eq!(
        (s.run.step, s.run.coupling, s.run.extrapolation, s.run.gravity),
        (0.001, Coupling::GaussSeidel, 1, 9.81)
    );
    assert!((s.end_time() - 25.0 / 27.78).abs() < 1e-12, "ends when the last vehicle has left");
    assert_eq!(s.train.vehicle[0].damping, 0.0);
}

#[test]
fn negative_mass() {
    assert_refused(&GOOD.replace("mass = 5750.0", "mass = -5750.0"), "train.vehicle[1].mass", "> 0");
}

#[test]
fn zero_length() {
    assert_refused(&GOOD.replace("length = 25.0", "length = 0.0"), "bridge.length", "> 0");
}

#[test]
fn no_modes() {
    assert_refused(&GOOD.replace("[train]", "modes = 0\n\n[train]"), "bridge.modes", "at least 1");
}

#[test]
fn unknown_key_is_named_with_its_line() {
    let message = error_of(&GOOD.replace("length = 25.0", "lenght = 25.0"));
    assert!(message.contains("lenght") && message.contains("line"), "{message}");
}

#[test]
fn unknown_table_is_named() {
    assert!(error_of(&format!("{GOOD}\n[runn]\nstep = 0.1\n")).contains("runn"));
}

#[test]
fn missing_required_value() {
    assert_refused(&GOOD.replace("mass_per_length = 2303.0", ""), "bridge.mass_per_length", "required");
    assert_refused(&GOOD.replace("speed = 27.78", ""), "train.speed", "required");
}

#[test]
fn wrong_type_and_syntax() {
    assert!(error_of(&GOOD.replace("length = 25.0", "length = \"long\"")).contains("length"));
    assert!(error_of(&GOOD.replace("length = 25.0", "length = ")).contains("line"));
}

#[test]
fn nan_and_conflicts() {
    assert_refused(&GOOD.replace("EI = 8.323e9", "EI = nan"), "bridge.EI", "> 0");
    assert_refused(&GOOD.replace("EI = 8.323e9", "EI = 8.323e9\nE = 2.87e9\nI = 2.9"), "bridge.EI", "not both");
    assert_refused(&GOOD.replace("speed = 27.78", "speed = 27.78\nspeed_kmh = 100.0"), "train.speed", "not both");
    assert_refused(&GOOD.replace("EI = 8.323e9", "E = 2.87e9"), "bridge.I", "together");
}

#[test]
fn run_settings_out_of_range() {
    assert_refused(&format!("{GOOD}\n[run]\nextrapolation = 3\n"), "run.extrapolation", "0, 1 or 2");
    assert_refused(&format!("{GOOD}\n[run]\nstep = -0.001\n"), "run.step", "> 0");
    assert_refused(&format!("{GOOD}\n[run]\ncoupling = \"magic\"\n"), "magic", "");
    assert_refused(&format!("{GOOD}\n[run]\nrelaxation = 1.5\n"), "run.relaxation", "(0, 1]");
}

#[test]
fn damping_ratio_must_be_underdamped() {
    assert_refused(&GOOD.replace("[train]", "damping_ratio = 1.0\n\n[train]"), "bridge.damping_ratio", "< 1");
}

#[test]
fn empty_train_and_unknown_preset() {
    let empty = GOOD.split("[[train.vehicle]]").next().unwrap();
    assert_refused(empty, "train", "nothing on it");
    assert_refused(&GOOD.replace("speed = 27.78", "speed = 27.78\npreset = \"ice3\""), "train.preset", "ice3");
}

#[test]
fn a_missing_file_is_named() {
    let e = Scenario::load(std::path::Path::new("/nonexistent/scenario.toml")).unwrap_err();
    assert!(matches!(e, ScenarioError::Io { .. }) && e.to_string().contains("/nonexistent/scenario.toml"));
}

/// The tied arches are the Kuilenburgse spoorbrug from the thesis's data: beam keys are refused by
/// name, `max_frequency` is theirs (positive, in range), and a run ends when the last wheel leaves
/// the arch's 154.42 m.
#[test]
fn arch_keys() {
    let arch = GOOD
        .replace("length = 25.0\nEI = 8.323e9\nmass_per_length = 2303.0", "model = \"arch2d\"\nmax_frequency = 30.0");
    let s = Scenario::parse(&arch, "test.toml").unwrap();
    assert_eq!(s.bridge.max_frequency, Some(30.0));
    assert!((s.end_time() - 154.42 / 27.78).abs() < 1e-12);
    assert_refused(
        &arch.replace("max_frequency", "length = 25.0\nmax_frequency"),
        "bridge.length",
        "no beam properties",
    );
    assert_refused(&arch.replace("max_frequency = 30.0", "max_frequency = -1.0"), "bridge.max_frequency", "> 0");
    assert_refused(&arch.replace("max_frequency = 30.0", "max_frequency = 1e9"), "bridge.max_frequency", "Hz");
    assert_refused(
        &GOOD.replace("[train]", "max_frequency = 30.0\n\n[train]"),
        "bridge.max_frequency",
        "finite-element",
    );
}

/// Rayleigh damping: two non-negative coefficients, in range, and not beside a damping ratio.
#[test]
fn rayleigh_keys() {
    let with = |line: &str| GOOD.replace("[train]", &format!("{line}\n\n[train]"));
    let s = Scenario::parse(&with("rayleigh = [0.5, 0.004]"), "test.toml").unwrap();
    assert_eq!(s.bridge.rayleigh, Some([0.5, 0.004]));
    assert_refused(&with("rayleigh = [-0.5, 0.004]"), "bridge.rayleigh", ">= 0");
    assert_refused(&with("rayleigh = [0.5, 5.0]"), "bridge.rayleigh", "at most");
    assert_refused(&with("rayleigh = [0.5, 0.004]\ndamping_ratio = 0.02"), "bridge.rayleigh", "not both");
    // A third value is refused, not dropped (issue 26, class 6).
    assert_refused(&with("rayleigh = [0.1, 0.001, 3]"), "rayleigh", "two values");
    assert_refused(&with("rayleigh = [0.1]"), "rayleigh", "two values");
}

/// A step longer than the whole run is refused, whether the run ends at `run.end` or when the last
/// wheel leaves the bridge (it ran as one step of 9 s on a passage of 0.93 s; issue 26, class 6).
#[test]
fn a_step_longer_than_the_run_is_refused() {
    assert_refused(&format!("{GOOD}\n[run]\nstep = 9.0\n"), "run.step", "longer than the run");
    assert_refused(&format!("{GOOD}\n[run]\nstep = 0.5\nend = 0.1\n"), "run.end", "at least one step");
    assert!(
        Scenario::parse(&format!("{GOOD}\n[run]\nstep = 0.8\n"), "test.toml").is_ok(),
        "0.8 s fits the 0.9 s passage"
    );
}

/// HHT-α in the Bridge FMU: a finite-element model's, α in [−1/3, 0] (the thesis's −0.1 by
/// default), Rayleigh damping only, the wheelsets in the vehicle; `hht_alpha` only beside it.
#[test]
fn integrator_keys() {
    let arch = GOOD
        .replace("length = 25.0\nEI = 8.323e9\nmass_per_length = 2303.0", "model = \"arch3d\"\nintegrator = \"hht\"");
    let s = Scenario::parse(&arch, "test.toml").unwrap();
    assert_eq!((s.bridge.integrator, s.bridge.hht_alpha), (vbi_scenario::Integrator::Hht, None));
    let with = |line: &str| arch.replace("[train]", &format!("{line}\n\n[train]"));
    assert_eq!(Scenario::parse(&with("hht_alpha = -0.3"), "t.toml").unwrap().bridge.hht_alpha, Some(-0.3));
    assert_refused(&with("hht_alpha = -0.5"), "bridge.hht_alpha", "[-1/3, 0]");
    assert_refused(&with("hht_alpha = 0.1"), "bridge.hht_alpha", "[-1/3, 0]");
    assert_refused(&with("damping_ratio = 0.02"), "bridge.damping_ratio", "Rayleigh");
    assert_refused(
        &arch.replace("[run]", "").replace("[train]", "[run]\nunsprung = \"bridge\"\n\n[train]"),
        "run.unsprung",
        "hht",
    );
    assert_refused(&GOOD.replace("[train]", "integrator = \"hht\"\n\n[train]"), "bridge.integrator", "finite-element");
    assert_refused(&GOOD.replace("[train]", "hht_alpha = -0.1\n\n[train]"), "bridge.hht_alpha", "hht");
    assert_refused(&arch.replace("\"hht\"", "\"newmark\""), "integrator", "unknown variant");
}

/// `[track]`'s refusals, each naming its key: a rail too rough, too steep, deeper flats than their
/// sagitta, shapes shorter than four steps of the train's travel, defects on contacts the train does
/// not have, a band given with three values, a run-in past the random rail's period; a good track
/// and its default run-in pass.
#[test]
fn bad_tracks_are_refused_by_key() {
    let track = |t: &str| format!("{GOOD}\n[track]\n{t}\n");
    let s = Scenario::parse(&track("irregularity = \"german-low\""), "t").unwrap();
    assert_eq!((s.lead_in_steps(), s.start_time()), (7200, -7.2), "200 m at 27.78 m/s in whole 1 ms steps");
    let cases = [
        ("irregularity = \"iso8608-h\"", "track.scale", "no rail is that rough"),
        ("irregularity = \"german-high\"\nscale = 100.0", "track.scale", "no rail is that rough"),
        ("irregularity = \"harmonic\"\nwavelength = 0.5\namplitude = 0.01", "track.amplitude", "steeper than 1 in 20"),
        (
            "[[track.transition]]\nshape = \"cosine-dip\"\ndepth = 0.05\nlength = 1.0",
            "track.transition[1].depth",
            "steeper",
        ),
        (
            "[[track.wheel]]\ndefect = \"flat\"\nlength = 0.1\ndepth = 0.009",
            "track.wheel[1].depth",
            "deeper than a flat",
        ),
        ("[[track.wheel]]\ndefect = \"flat\"\nlength = 0.05", "track.wheel[1].length", "give at least 4 steps"),
        (
            "[[track.wheel]]\ndefect = \"oval\"\ndepth = 1e-4\ncontacts = [2]",
            "track.wheel[1].contacts",
            "the train has 1",
        ),
        (
            "[[track.wheel]]\ndefect = \"oval\"\ndepth = 1e-4\ncontacts = []",
            "track.wheel[1].contacts",
            "names no contact",
        ),
        ("irregularity = \"german-low\"\nwavelengths = [1.0, 2.0, 3.0]", "wavelengths", "takes two wavelengths"),
        ("run_in = 6000.0", "track.run_in", "5000"),
        ("irregularity = \"harmonic\"\nwavelength = 20.0\namplitude = -0.5", "track.amplitude", "got -0.5"),
    ];
    for (t, key, why) in cases {
        assert_refused(&track(t), key, why);
    }
    // Faster, the same shortest wavelength needs a smaller step.
    let fast = track("irregularity = \"german-low\"\nwavelengths = [0.25, 120.0]")
        .replace("[train]\nspeed = 27.78", "[train]\nspeed = 80.0");
    assert_refused(&fast, "track.wavelengths", "run.step ≤ 0.00078125 s");
    assert!(Scenario::parse(&fast.replace("[track]", "[run]\nstep = 0.0005\n[track]"), "t").is_ok());
}
