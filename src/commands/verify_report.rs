//! `vbi verify [--quick] [--out DIR]`: every study of the verification report, written as
//! `DIR/report.md` (with SVG plots) and `DIR/report.json`; an error when a figure does not hold.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use vbi::coupled::{NAMES, scheme_of};
use vbi_scenario::Scenario;
use vbi_verification::report::{Report, Section};
use vbi_verification::sections::{convergence, mesh, modes, thesis};

/// The macro steps of the convergence studies, s: 8 ms down to 0.125 ms.
const STEPS: [f64; 7] = [8e-3, 4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4];

/// The VIRM-6's: on to 0.03125 ms, where its tenth mode (478 Hz, ωH = 3 at 1 ms) is resolved and
/// degree 2 is asymptotic (`tests/heavy_trains.rs`).
const VIRM_STEPS: [f64; 9] = [8e-3, 4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5, 3.125e-5];

/// A shipped scenario (`scenarios/NAME`), for the report's studies.
pub(super) fn scenario(name: &str) -> Result<Scenario> {
    let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios")).join(name);
    Ok(Scenario::load(&path)?)
}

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

/// Runs the report's studies and writes it into `out`; fails when a figure does not hold.
pub fn run(quick: bool, out: &Path) -> Result<()> {
    // Refused before the studies run, not after.
    if out.exists() && !out.is_dir() {
        bail!(
            "--out {}: is a file, not a directory (the report writes report.md, report.json and plots/ into it)",
            out.display()
        );
    }
    std::fs::create_dir_all(out).with_context(|| format!("--out {}: cannot create it", out.display()))?;
    let cases = cases(quick)?;
    let passages = if quick { 3 } else { 6 };
    let standing = if quick { 12 } else { 24 };
    // The cut-offs (3 a model) and, in full, the eight speeds and two dampers.
    let studies = if quick { 3 } else { 16 };
    let runs = cases.iter().map(|c| 3 * (c.schemes)(0).len() * c.steps.len()).sum::<usize>()
        + 12
        + passages
        + standing
        + studies;
    let bar = indicatif::ProgressBar::new(runs as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} {msg:28} {wide_bar} {pos}/{len} {elapsed}")
            .expect("template"),
    );
    let tick = || bar.inc(1);
    let mut sections: Vec<Section> = Vec::new();
    for case in &cases {
        bar.set_message(format!("convergence, {}", case.id));
        let make = vbi::coupled::system_factory(&case.scenario)?;
        sections.push(
            convergence::section(case, make, &tick).with_context(|| format!("the convergence study of {}", case.id))?,
        );
    }
    bar.set_message("modes");
    sections.push(modes::section("e13", "App. E.1.3", &cases[0].scenario)?);
    tick();
    bar.set_message("the finite-element beam's mesh");
    sections.push(mesh::section()?);
    tick();
    bar.set_message("the thesis's Matlab runs");
    sections.push(thesis::matlab_section()?);
    tick();
    bar.set_message("natural frequencies");
    sections.push(super::verify_rings::section(&tick)?);
    bar.set_message("the tied arches");
    sections.push(thesis::arch_section(!quick)?);
    tick();
    bar.set_message("energy of a standing train");
    sections.push(super::verify_energy::section(quick, &tick)?);
    bar.set_message("the passages over the arches");
    sections.push(super::verify_passages::section(!quick, &tick)?);
    bar.set_message("the arches' mode cut-off");
    sections.push(super::verify_studies::cut_off_section(!quick, &tick)?);
    if !quick {
        bar.set_message("Figs. 3.18 and 3.20");
        sections.push(super::verify_studies::parameter_section(&tick)?);
    }
    bar.set_message("interoperability");
    sections.push(super::verify_interop::section(&tick)?);
    bar.finish_and_clear();
    let report = Report { quick, sections };
    report.write(out)?;
    let (all, failures) = (report.figures().count(), report.failures());
    let known = report.known_differences().len();
    eprintln!(
        "{all} figures: {} hold, {known} known differences from the thesis, {} fail; the report is in {}",
        all - failures.len() - known,
        failures.len(),
        out.join("report.md").display()
    );
    if !failures.is_empty() {
        for f in &failures {
            eprintln!("  does not hold: {} ({} = {:e}, reference {:e})", f.id, f.what, f.value, f.reference);
        }
        bail!("{} of {all} figures do not hold (see {})", failures.len(), out.join("report.md").display());
    }
    Ok(())
}
