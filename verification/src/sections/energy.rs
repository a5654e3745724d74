//! The verification report's energy study (issue 12, item 3): the VIRM-6 standing undamped on the
//! 25 m beam, its weight put on at t = 0, under the implicit scheme: the sum of the FMUs' `energy`
//! outputs stays at zero up to the interface polynomials' error, which falls with the step (the
//! 2D arch's case is in `tests/invariants.rs`).

use std::fmt::Write as _;
use std::time::Instant;

use anyhow::Result;
use vbi_scenario::{Coupling, TrainModel, UnsprungSide};
use vbi_system::coupled::ScenarioFmus;
use vbi_system::standing::{StandingEnergy, standing_energy};

use crate::plot::{Plot, Series};
use crate::report::{Figure, Section, Tolerance};
use crate::shipped::scenario;

/// The macro steps, s: 1 ms (ω₁₀H = 3 on the 25 m beam) down to 0.125 ms.
const STEPS: [f64; 4] = [1e-3, 5e-4, 2.5e-4, 1.25e-4];

/// The step at which the highest mode is resolved (ω₁₀H = 1.5 ≤ 2, the invariant test's condition).
const RESOLVED: f64 = 5e-4;

/// Where the front stands, m.
const FRONT: f64 = 20.0;

/// The least order of the energy error over the finest halving: the interface's polynomials of
/// degree 1 err by O(H²), less the report's ±0.15.
const LEAST_ORDER: f64 = 1.85;

/// One standing run of `file` with `model` and `unsprung`, at `step`.
fn standing(file: &str, model: TrainModel, unsprung: UnsprungSide, step: f64) -> Result<StandingEnergy> {
    let mut s = scenario(file)?;
    s.train.model = model;
    s.bridge.damping_ratio = 0.0;
    s.run.coupling = Coupling::Implicit;
    s.run.tolerance = 1e-10;
    s.run.max_iterations = 100;
    s.run.unsprung = unsprung;
    let fmus = ScenarioFmus::new(&s)?;
    standing_energy(&fmus, &s.run, FRONT, step, 1.0)
}

/// The study, over the four steps in the full report and the two coarsest in the quick one.
pub fn section(quick: bool, tick: &dyn Fn()) -> Result<Section> {
    let started = Instant::now();
    let steps = if quick { &STEPS[..2] } else { &STEPS[..] };
    let mut figures = Vec::new();
    let mut table = String::from(
        "| train | wheelsets on | H ms | max abs E / bridge's largest | interface residual J |\n|---|---|---|---|---|\n",
    );
    let mut plot = Plot {
        file: "energy-virm6-25m.svg".into(),
        title: "VIRM-6 standing on the 25 m beam: energy error against H (implicit scheme)".into(),
        x_label: "H [s]".into(),
        y_label: "max |E| / bridge's largest E".into(),
        series: vec![],
    };
    let models = [(TrainModel::OneDof, "1dof"), (TrainModel::TwoDof, "2dof"), (TrainModel::Coach, "coach")];
    for (model, name) in models {
        for (unsprung, side) in [(UnsprungSide::Bridge, "bridge"), (UnsprungSide::Vehicle, "vehicle")] {
            let mut errors = Vec::new();
            for &h in steps {
                let e = standing("virm6-coach-25m.toml", model, unsprung, h)?;
                tick();
                let relative = e.worst() / e.scale();
                let _ = writeln!(table, "| {name} | {side} | {} | {relative:.3e} | {:.2e} |", h * 1e3, e.residual);
                errors.push((h, relative));
                if h == RESOLVED {
                    // With the wheelsets on the vehicle the error grows with their share of the mass
                    // (the wheel load's m ẅ): the 1-DOF model's 9.8 t per wheel (frame and wheelset)
                    // against this light beam's 58 t is 7 times the share on the random heavy beams
                    // of the tests (1e-3); the 2-DOF and coach models' 1.2–1.7 t keep the tests' bound.
                    let heavy = side == "vehicle" && model == TrainModel::OneDof;
                    let allowed = match (side, heavy) {
                        ("bridge", _) => 1e-4,
                        (_, false) => 1e-3,
                        _ => 1e-2,
                    };
                    figures.push(Figure::new(
                        format!("energy.virm6-{name}.{side}.at-0.5ms"),
                        format!("VIRM-6 {name}, wheelsets on the {side}: max |E| over the bridge's largest, H = 0.5 ms"),
                        relative,
                        0.0,
                        Tolerance::Absolute(allowed),
                        "",
                        "conservation: the undamped coupled system's energy",
                    )
                    .noting(if heavy {
                        "ten times tests/invariants.rs's bound: the error grows with the wheelsets' share of the mass, here 9.8 t a wheel on a 58 t beam"
                    } else {
                        "tests/invariants.rs's bound"
                    }));
                }
            }
            if let [.., (_, coarse), (_, fine)] = errors[..] {
                figures.push(Figure::new(
                    format!("energy.virm6-{name}.{side}.order"),
                    format!(
                        "VIRM-6 {name}, wheelsets on the {side}: order of the energy error over the finest halving"
                    ),
                    (coarse / fine).log2(),
                    LEAST_ORDER,
                    Tolerance::AtLeast,
                    "",
                    "the interface's polynomials of degree 1: O(H²)",
                ));
            }
            plot.series.push(Series { name: format!("{name}, wheelsets on the {side}"), points: errors });
        }
    }
    Ok(Section {
        title: "Invariants: energy of a standing train".into(),
        text: format!(
            "The VIRM-6 (each train model, every damper at 0) standing with its front {FRONT} m onto the undamped \
             25 m beam of App. E.1.3 (10 modes), its weight put on at t = 0, for 1 s under the implicit scheme \
             (IQN-ILS, tolerance 1e-10). The Vehicle FMU's `energy` includes its static loads' potential, so the \
             sum of both FMUs' starts at zero and, in the continuous system, stays there. What is left is the \
             interface polynomials' error; it must fall at least as H^{LEAST_ORDER} over the finest halving. \
             tests/invariants.rs checks the same on 64 random beams and trains, and on the 2D arch (modes, \
             HHT-α with α = 0, α = −0.1 losing energy). With the wheelsets on the vehicle the implicit scheme is \
             unstable on stiff beams at 1 ms (docs/verification.md, Invariants); here ω₁₀H = 3 at 1 ms and it stays bounded, but \
             its error is checked where the highest mode is resolved, at 0.5 ms (ω₁₀H = 1.5), as in the tests."
        ),
        figures,
        tables: vec![table],
        plots: vec![plot],
        seconds: started.elapsed().as_secs_f64(),
    })
}
