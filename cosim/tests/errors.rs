//! Every kind of error, each from the case that makes it.

mod common;

use vbi_cosim::acceleration::Constant;
use vbi_cosim::import::Fmi2Library;
use vbi_cosim::lifecycle::{Call, Phase};
use vbi_cosim::scheme::{GaussSeidel, Implicit, Jacobi};
use vbi_cosim::{Error, ModelDescription, Simulator, Status, System, simulate};

#[test]
fn a_simulators_error_or_discard_stops_the_run_at_its_step() {
    for status in [Status::Error, Status::Discard] {
        let mut b = System::builder();
        b.add(common::oscillator("a", 1.0, 10.0, &[(5.0, "b")], 0.1).failing_at(3, status));
        b.add(common::oscillator("b", 1.0, 10.0, &[(5.0, "a")], 0.0));
        b.connect("a.x", "b.x_a").connect("b.x", "a.x_b");
        let mut sim = b.build().unwrap();
        let e = simulate(&mut sim, &mut Jacobi { degree: 1 }, 0.01, 1.0, &mut [], |_, _| {}).unwrap_err();
        match &e {
            Error::AtStep { step: 3, error, .. } => {
                assert!(matches!(**error, Error::Simulator { call: Call::DoStep, status: s, .. } if s == status))
            }
            other => panic!("{other}"),
        }
        assert!(e.to_string().contains("a: fmi2DoStep returned fmi2") && e.to_string().contains("told to fail step 3"));
        assert_eq!(sim.simulator(0).phase(), Phase::Failed, "after a failure only freeing remains");
    }
}

#[test]
fn an_implicit_step_that_does_not_converge_says_so() {
    let mut sim = common::two_oscillators();
    let mut scheme = Implicit::new(1, Box::new(Constant { relaxation: 0.01 }), 1e-14, 3);
    let e = simulate(&mut sim, &mut scheme, 0.01, 1.0, &mut [], |_, _| {}).unwrap_err();
    assert!(matches!(e.root(), Error::NotConverged { iterations: 3, .. }), "{e}");
    assert!(e.to_string().contains("did not converge"));
}

#[test]
fn calls_out_of_order_are_refused_before_they_are_made() {
    let mut a = common::oscillator("a", 1.0, 10.0, &[], 0.1);
    let e = a.do_step(0.0, 0.01).unwrap_err();
    assert!(matches!(e, Error::CallSequence { call: Call::DoStep, phase: Phase::Instantiated, .. }), "{e}");
    assert!(matches!(a.get_real(&[0], &mut [0.0]), Err(Error::CallSequence { .. })));
    a.enter_initialization(0.0, None).unwrap();
    a.exit_initialization().unwrap();
    a.do_step(0.0, 0.01).unwrap();
    a.terminate().unwrap();
    assert!(matches!(a.do_step(0.01, 0.01), Err(Error::CallSequence { phase: Phase::Terminated, .. })));
}

#[cfg(target_os = "linux")]
#[test]
fn a_library_without_the_fmi_functions_is_refused_naming_one() {
    // The C maths library: a shared library that is surely there and exports no FMI function.
    match Fmi2Library::open(std::path::Path::new("libm.so.6")) {
        Err(Error::MissingSymbol { symbol, .. }) => assert_eq!(symbol, "fmi2GetTypesPlatform"),
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("libm has no FMI functions"),
    }
    let e = Fmi2Library::open(std::path::Path::new("/nonexistent/Model.so")).err().unwrap();
    assert!(matches!(e, Error::Load { .. }), "{e}");
}

#[test]
fn a_bad_model_description_is_refused_naming_the_fault() {
    let e = ModelDescription::parse("<fmiModelDescription fmiVersion=\"2.0\"", "x.xml").unwrap_err();
    assert!(matches!(&e, Error::ModelDescription { origin, .. } if origin == "x.xml"), "{e}");
    let no_cs =
        r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"><ModelVariables/></fmiModelDescription>"#;
    assert!(ModelDescription::parse(no_cs, "x.xml").unwrap_err().to_string().contains("not a Co-Simulation FMU"));
}

#[test]
fn systems_and_schemes_that_cannot_run_are_refused() {
    let invalid = |r: Result<System, Error>, what: &str| match r {
        Err(Error::Invalid(m)) => assert!(m.contains(what), "{m}"),
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("accepted: {what}"),
    };
    invalid(System::builder().build(), "at least one simulator");
    let osc = |n: &str| common::oscillator(n, 1.0, 10.0, &[(5.0, "b")], 0.0);
    let mut b = System::builder();
    b.add(osc("a"));
    b.add(osc("b"));
    b.add(osc("c"));
    b.connect("a.x", "b.x_b").connect("c.x", "b.x_b");
    invalid(b.build(), "fed twice");
    let mut b = System::builder();
    b.add(osc("a"));
    b.add(osc("b"));
    b.connect("a.x", "b.x_b").connect("b.x", "b.x_b");
    invalid(b.build(), "joins a simulator to itself");
    let mut b = System::builder();
    b.add(osc("b"));
    b.connect("b.x", "b.x_b");
    invalid(b.build(), "joins a simulator to itself");
    let mut b = System::builder();
    b.add(osc("a"));
    b.connect("a.y", "a.x_b");
    invalid(b.build(), "has no variable `y`");
    let mut b = System::builder();
    b.add(osc("a"));
    b.connect("a.x_b", "a.x");
    invalid(b.build(), "from a Real output to a Real input");
    let mut b = System::builder();
    b.add(osc("a"));
    b.add(osc("a"));
    invalid(b.build(), "two simulators are called `a`");

    let mut sim = common::two_oscillators();
    let e = simulate(&mut sim, &mut GaussSeidel::new(0, vec![0, 0]), 0.01, 1.0, &mut [], |_, _| {}).unwrap_err();
    assert!(matches!(e, Error::Invalid(ref m) if m.contains("each of the 2 simulators once")), "{e}");
    let mut b = System::builder();
    b.add(common::oscillator("a", 1.0, 10.0, &[(5.0, "b")], 0.1).without_state());
    b.add(common::oscillator("b", 1.0, 10.0, &[(5.0, "a")], 0.0));
    b.connect("a.x", "b.x_a").connect("b.x", "a.x_b");
    let mut sim = b.build().unwrap();
    let mut implicit = Implicit::new(1, Box::new(Constant { relaxation: 0.5 }), 1e-10, 10);
    let e = simulate(&mut sim, &mut implicit, 0.01, 1.0, &mut [], |_, _| {}).unwrap_err();
    assert!(e.to_string().contains("`a` cannot (canGetAndSetFMUstate is false)"), "{e}");
    for (h, end) in [(0.0, 1.0), (f64::NAN, 1.0), (0.01, -1.0), (0.01, f64::INFINITY)] {
        let mut sim = common::two_oscillators();
        let e = simulate(&mut sim, &mut Jacobi { degree: 0 }, h, end, &mut [], |_, _| {}).unwrap_err();
        assert!(matches!(e, Error::Invalid(_)), "h {h}, end {end}: {e}");
    }
}

/// A run that could not end in any reasonable time is refused before it starts: more than
/// `MAX_STEPS` macro steps (a tiny step, a huge end), or a step or end that is not a number.
#[test]
fn a_run_too_long_to_finish_is_refused() {
    use vbi_cosim::simulate::{MAX_STEPS, step_count};
    for (h, end) in [(1e-300, 1.0), (1e-3, 1e300), (1e-3, f64::INFINITY), (f64::NAN, 1.0), (1e-3, f64::NAN)] {
        let e = step_count(h, end).unwrap_err();
        assert!(matches!(e, Error::Invalid(_)), "h {h}, end {end}: {e}");
    }
    assert_eq!(step_count(1e-3, 1.0).unwrap(), 1000);
    assert!(step_count(1.0, MAX_STEPS).is_ok() && step_count(1.0, 2.0 * MAX_STEPS).is_err());
}
