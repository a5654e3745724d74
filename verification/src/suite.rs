//! The verification report's whole suite of studies (`vbi verify [--quick]`), in order, each a
//! section of the [`Report`]; the caller writes it and says how it went.

use anyhow::{Context, Result};
use vbi_scenario::Scenario;
use vbi_system::coupled::{NAMES, scheme_of};

use crate::report::{Report, Section};
use crate::sections::{convergence, energy, interop, mesh, modes, passages, rings, studies, thesis};
use crate::shipped::scenario;

/// The macro steps of the convergence studies, s: 8 ms down to 0.125 ms.
const STEPS: [f64; 7] = [8e-3, 4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4];

/// The VIRM-6's: on to 0.03125 ms, where its tenth mode (478 Hz, ωH = 3 at 1 ms) is resolved and
/// degree 2 is asymptotic (`tests/heavy_trains.rs`).
const VIRM_STEPS: [f64; 9] = [8e-3, 4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5, 3.125e-5];

/// A shipped scenario with `modes` beam modes.
fn with_modes(name: &str, modes: usize) -> Result<Scenario> {
    let mut s = scenario(name)?;
    s.bridge.modes = modes;
    Ok(s)
}

/// The convergence cases: App. E.1.3 and K.2 (25 m) always; K.2 at 50 and 75 m, K.2 with ten modes
/// and the VIRM-6 in the full report.
fn cases(quick: bool) -> Result<Vec<convergence::Case>> {
    use convergence::{Case, every_scheme};
    let mut cases = vec![
        Case {
            id: "e13",
            title: "App. E.1.3, one sprung mass on the 25 m beam (10 modes)",
            scenario: scenario("thesis-e1-single-25m.toml")?,
            schemes: Box::new(every_scheme),
            steps: STEPS.to_vec(),
            unchecked: None,
        },
        Case {
            id: "k2-25m",
            title: "App. K.2, two sprung masses 8 m apart on the 25 m beam (one mode, as the thesis's scripts)",
            scenario: with_modes("thesis-k2-two-25m.toml", 1)?,
            schemes: Box::new(every_scheme),
            steps: STEPS.to_vec(),
            unchecked: None,
        },
    ];
    if !quick {
        for (id, title, file) in [
            ("k2-50m", "App. K.2 on the 50 m beam (one mode)", "thesis-k2-two-50m.toml"),
            ("k2-75m", "App. K.2 on the 75 m beam (one mode)", "thesis-k2-two-75m.toml"),
        ] {
            cases.push(Case {
                id,
                title,
                scenario: with_modes(file, 1)?,
                schemes: Box::new(every_scheme),
                steps: STEPS.to_vec(),
                unchecked: None,
            });
        }
        cases.push(Case {
            id: "k2-25m-10-modes",
            title: "App. K.2 on the 25 m beam with ten modes",
            scenario: scenario("thesis-k2-two-25m.toml")?,
            schemes: Box::new(every_scheme),
            steps: STEPS.to_vec(),
            unchecked: Some(
                "this beam (E = 8.67e10 N/m², the published runs' value) has its tenth mode at 2.6 kHz, so \
                 ω₁₀H is 2 even at 0.125 ms and degree 2 is not yet asymptotic: its slopes are 2.6–2.8, \
                 its finest halvings approach 3 (ratios 7.4–7.8). With one mode, as above, the orders hold.",
            ),
        });
        for model in ["coach", "2dof", "1dof"] {
            let mut virm = scenario("virm6-coach-25m.toml")?;
            virm.train.model = match model {
                "coach" => vbi_scenario::TrainModel::Coach,
                "2dof" => vbi_scenario::TrainModel::TwoDof,
                _ => vbi_scenario::TrainModel::OneDof,
            };
            let run = virm.run.clone();
            cases.push(Case {
                id: match model {
                    "coach" => "virm6-coach",
                    "2dof" => "virm6-2dof",
                    _ => "virm6-1dof",
                },
                title: match model {
                    "coach" => "the VIRM-6 coaches at 125 km/h over the 25 m beam (10 modes)",
                    "2dof" => "the VIRM-6 as 2-DOF bogies at 125 km/h over the 25 m beam (10 modes)",
                    _ => "the VIRM-6 as 1-DOF bogies at 125 km/h over the 25 m beam (10 modes)",
                },
                scenario: virm,
                // The default coupling of `vbi run` (Gauss–Seidel, the interface closed); plain
                // explicit schemes diverge with this heavy train on the light beam down to 1 ms.
                schemes: Box::new(move |degree| {
                    let mut run = run.clone();
                    run.extrapolation = degree as u8;
                    vec![(
                        "the default coupling".to_string(),
                        "default",
                        Box::new(move || scheme_of(&run, &NAMES.map(String::from)).expect("the two FMUs")),
                    )]
                }),
                steps: VIRM_STEPS.to_vec(),
                unchecked: None,
            });
        }
    }
    Ok(cases)
}

/// How the suite reports its progress: a message when a study starts, a tick when a run is done.
pub trait Progress {
    /// A study starts.
    fn study(&self, what: &str);
    /// A run is done.
    fn tick(&self);
}

/// The runs the suite makes, for a progress bar's length.
pub fn runs(quick: bool) -> Result<usize> {
    let cases = cases(quick)?;
    let passages = if quick { 3 } else { 6 };
    let standing = if quick { 12 } else { 24 };
    // The cut-offs (3 a model) and, in full, the eight speeds and two dampers.
    let studies = if quick { 3 } else { 16 };
    Ok(cases.iter().map(|c| 3 * (c.schemes)(0).len() * c.steps.len()).sum::<usize>()
        + 12
        + passages
        + standing
        + studies)
}

/// Runs every study of the report (the quick subset with `quick`).
pub fn report(quick: bool, progress: &dyn Progress) -> Result<Report> {
    let cases = cases(quick)?;
    let tick = || progress.tick();
    let mut sections: Vec<Section> = Vec::new();
    for case in &cases {
        progress.study(&format!("convergence, {}", case.id));
        let make = vbi_system::coupled::system_factory(&case.scenario)?;
        sections.push(
            convergence::section(case, make, &tick).with_context(|| format!("the convergence study of {}", case.id))?,
        );
    }
    progress.study("modes");
    sections.push(modes::section("e13", "App. E.1.3", &cases[0].scenario)?);
    tick();
    progress.study("the finite-element beam's mesh");
    sections.push(mesh::section()?);
    tick();
    progress.study("the thesis's Matlab runs");
    sections.push(thesis::matlab_section()?);
    tick();
    progress.study("natural frequencies");
    sections.push(rings::section(&tick)?);
    progress.study("the tied arches");
    sections.push(thesis::arch_section(!quick)?);
    tick();
    progress.study("energy of a standing train");
    sections.push(energy::section(quick, &tick)?);
    progress.study("the passages over the arches");
    sections.push(passages::section(!quick, &tick)?);
    progress.study("the arches' mode cut-off");
    sections.push(studies::cut_off_section(!quick, &tick)?);
    if !quick {
        progress.study("Figs. 3.18 and 3.20");
        sections.push(studies::parameter_section(&tick)?);
    }
    progress.study("interoperability");
    sections.push(interop::section(&tick)?);
    Ok(Report { quick, sections })
}
