//! The verification report's natural frequencies through the FMUs (issue 12, item 4): each FMU
//! alone, undamped, given a held step in its input, rings at its natural frequencies; the peaks of
//! its response's amplitude spectrum beside the thesis's App. C.3 (the VIRM bogies and coaches) and
//! G.2.3 (the 25 m beam, the 5750 kg sprung mass).

use std::fmt::Write as _;
use std::time::Instant;

use crate::report::{Figure, Section, Tolerance};
use crate::shipped::scenario;
use anyhow::{Context, Result};
use vbi_comfort::spectrum::amplitude;
use vbi_cosim::{Fmu, Simulator};
use vbi_scenario::TrainModel;
use vbi_system::coupled::ScenarioFmus;

/// The ring's length, s, and its sampling interval: a resolution of 1/200 Hz.
const LENGTH: f64 = 200.0;
const STEP: f64 = 5e-3;

/// The thesis's frequencies are given to 0.01 Hz: half of that, and the spectrum's resolution.
const TOLERANCE: f64 = 0.005 + 1.0 / LENGTH;

/// The parameters of a ring: every damper of `fmu` at 0, then `parameters`.
pub fn undamped(fmu: &Fmu, parameters: &[(&str, f64)]) -> Vec<(String, f64)> {
    let mut set = vbi_system::standing::dampers_off(&fmu.description);
    set.extend(parameters.iter().map(|(n, v)| (n.to_string(), *v)));
    set
}

/// `fmu` alone with the parameters of [`undamped`], `inputs` held from t = 0, for `length` s in
/// steps of `step`: the histories of `outputs` after each step.
pub fn ring(
    fmus: &ScenarioFmus,
    which: usize,
    parameters: &[(&str, f64)],
    inputs: &[(&str, f64)],
    outputs: &[String],
    (length, step): (f64, f64),
) -> Result<Vec<Vec<f64>>> {
    let fmu = fmus.fmu(which);
    let d = &fmu.description;
    let vr = |name: &str| d.variable(name).map(|v| v.value_reference);
    let mut instance = fmus.instance(which, "ring", false)?;
    for (name, value) in undamped(fmu, parameters) {
        instance.set_real(&[vr(&name)?], &[value])?;
    }
    instance.enter_initialization(0.0, Some(length))?;
    instance.exit_initialization()?;
    for (input, value) in inputs {
        instance.set_real(&[vr(input)?], &[*value])?;
    }
    let watched: Vec<u32> = outputs.iter().map(|o| vr(o)).collect::<Result<_, _>>()?;
    let steps = (length / step).round() as usize;
    let mut histories = vec![Vec::with_capacity(steps); outputs.len()];
    let mut now = vec![0.0; outputs.len()];
    for k in 0..steps {
        instance.do_step(k as f64 * step, step)?;
        instance.get_real(&watched, &mut now)?;
        for (h, v) in histories.iter_mut().zip(&now) {
            h.push(*v);
        }
    }
    instance.terminate()?;
    Ok(histories)
}

/// The largest spectral peak of `history` between `from` and `to` Hz.
fn peak_between(history: &[f64], from: f64, to: f64) -> f64 {
    let s = amplitude(history, STEP);
    s.frequency
        .iter()
        .zip(&s.value)
        .filter(|(f, _)| **f > from && **f < to)
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map_or(f64::NAN, |(f, _)| *f)
}

/// The VIRM-6 in `model`, its Vehicle FMU.
fn virm6(model: TrainModel) -> Result<ScenarioFmus> {
    let mut s = scenario("virm6-coach-25m.toml")?;
    s.train.model = model;
    ScenarioFmus::new(&s)
}

/// A figure of a measured frequency against the thesis's.
fn frequency(id: &str, what: String, ours: f64, thesis: f64, source: &str) -> Figure {
    Figure::new(id, what, ours, thesis, Tolerance::Absolute(TOLERANCE), "Hz", source)
}

/// The study.
pub fn section(tick: &dyn Fn()) -> Result<Section> {
    let started = Instant::now();
    let mut figures = Vec::new();
    let mut table = String::from("| FMU | what | ours Hz | thesis Hz |\n|---|---|---|---|\n");
    let down = -1e-3;
    // 1-DOF: contacts 1 (motor coach) and 3 (trailer coach), eqs. C.39–C.40.
    let one = virm6(TrainModel::OneDof)?;
    let h = ring(&one, 0, &[], &[("contact[1].u", down)], &["body[1].u".into()], (LENGTH, STEP))?;
    let h3 = ring(&one, 0, &[], &[("contact[3].u", down)], &["body[3].u".into()], (LENGTH, STEP))?;
    for (id, what, history, thesis, eq) in
        [("motor", "motor coach", &h[0], 0.95, "C.39"), ("trailer", "trailer coach", &h3[0], 1.04, "C.40")]
    {
        let f = peak_between(history, 0.2, 3.0);
        let _ = writeln!(table, "| Vehicle, 1-DOF | {what} | {f:.3} | {thesis} |");
        figures.push(frequency(
            &format!("rings.1dof.{id}"),
            format!("1-DOF bogie under a {what}: its frequency"),
            f,
            thesis,
            &format!("App. C.3.2, eq. {eq}"),
        ));
    }
    tick();
    // 2-DOF: contacts 2 (motor coach, motor bogie), 1 (motor coach, trailer bogie), 3 (trailer).
    let two = virm6(TrainModel::TwoDof)?;
    for (contact, id, what, [low, high], eqs) in [
        (2, "motor-motor", "motor coach on a motor bogie", [0.87, 4.19], "C.27–C.28"),
        (1, "motor-trailer", "motor coach on a trailer bogie", [0.84, 4.72], "C.32–C.33"),
        (3, "trailer-trailer", "trailer coach on a trailer bogie", [0.91, 4.72], "C.37–C.38"),
    ] {
        let h = ring(
            &two,
            0,
            &[],
            &[(&format!("contact[{contact}].u"), down)],
            &[format!("body[{contact}].u")],
            (LENGTH, STEP),
        )?;
        let (f1, f2) = (peak_between(&h[0], 0.2, 2.5), peak_between(&h[0], 2.5, 10.0));
        let _ = writeln!(table, "| Vehicle, 2-DOF | {what} | {f1:.3}, {f2:.3} | {low}, {high} |");
        let source = format!("App. C.3.1, eqs. {eqs}");
        figures.push(frequency(
            &format!("rings.2dof.{id}.body"),
            format!("2-DOF bogie, {what}: body mode"),
            f1,
            low,
            &source,
        ));
        let frame =
            frequency(&format!("rings.2dof.{id}.frame"), format!("2-DOF bogie, {what}: frame mode"), f2, high, &source);
        figures.push(if id == "motor-trailer" {
            frame.noting("eq. C.33 evaluates to 4.713 Hz with the thesis's own numbers; it prints 4.72")
        } else {
            frame
        });
    }
    tick();
    // The coach: coach 2 (a trailer coach on trailer bogies), its front wheel stepped down.
    let coach = virm6(TrainModel::Coach)?;
    let h = ring(
        &coach,
        0,
        &[],
        &[("contact[3].u", down)],
        &["coach[2].u".into(), "coach[2].pitch".into()],
        (LENGTH, STEP),
    )?;
    let (bounce, pitch) = (peak_between(&h[0], 0.2, 2.5), peak_between(&h[1], 0.2, 2.5));
    let _ = writeln!(
        table,
        "| Vehicle, coach | trailer coach: bounce, pitch | {bounce:.3}, {pitch:.3} | 0.91 (both, C.3.3) |"
    );
    figures.push(frequency(
        "rings.coach.bounce",
        "full coach (trailer): bounce".into(),
        bounce,
        0.91,
        "App. C.3.3: \"equal to the 2 DOF schematization\"",
    ));
    figures.push(
        frequency("rings.coach.pitch", "full coach (trailer): pitch".into(), pitch, 0.91, "App. C.3.3: \"equal to the 2 DOF schematization\"")
            .known("pitch turns the body's inertia I = m (1² + 26.82²)/12 (eq. C.42) on the secondary springs at ± half the bogie distance; it equals the bounce only if that half distance were the radius of gyration, 7.74 m"),
    );
    tick();
    // G.2.3: the 25 m beam and the 5750 kg sprung mass.
    let e13 = ScenarioFmus::new(&scenario("thesis-e1-single-25m.toml")?)?;
    let h = ring(
        &e13,
        1,
        &[("speed", 0.0), ("EI", 8.29e9)],
        &[("contact[1].x", 12.5), ("contact[1].force", 1e5)],
        &["midspan.u".into()],
        (LENGTH, STEP),
    )
    .context("the beam's ring")?;
    let beam = peak_between(&h[0], 1.0, 10.0);
    let _ = writeln!(table, "| Bridge, beam | the 25 m beam of G.2.3 (EI 8.29e9), first mode | {beam:.3} | 4.77 |");
    figures.push(frequency(
        "rings.beam.e13",
        "25 m beam (EI 8.29e9 N m², 2303 kg/m): first frequency".into(),
        beam,
        4.77,
        "App. G.2.3, eq. G.2",
    ));
    let mass = ring(&e13, 0, &[], &[("contact[1].u", down)], &["body[1].u".into()], (LENGTH, STEP))?;
    let sprung = peak_between(&mass[0], 0.5, 10.0);
    let _ = writeln!(table, "| Vehicle, sprung mass | 5750 kg on 1.595e6 N/m | {sprung:.3} | 2.65 |");
    figures.push(frequency(
        "rings.sprung-mass.e13",
        "the 5750 kg sprung mass on 1.595e6 N/m".into(),
        sprung,
        2.65,
        "App. G.2.3, eq. G.3",
    ));
    tick();
    Ok(Section {
        title: "Reproduction: natural frequencies through the FMUs".into(),
        text: format!(
            "Each FMU alone, every damper at 0: the Vehicle FMU's rail under one wheel stepped 1 mm down and held \
             (the VIRM-6 as 1-DOF bogies, 2-DOF bogies and coaches), the Bridge FMU's wheel load stepped to 100 kN at \
             midspan and held, each run for {LENGTH} s in steps of {} ms. The peaks of the response's amplitude \
             spectrum (Hann window, resolution {} Hz) beside the frequencies the thesis computes by hand (App. C.3, \
             G.2.3), which it gives to 0.01 Hz.",
            STEP * 1e3,
            1.0 / LENGTH
        ),
        figures,
        tables: vec![table],
        seconds: started.elapsed().as_secs_f64(),
        ..Default::default()
    })
}
