//! The verification report's passages (issue 12, item 4): the VIRM-6 at 125 km/h over the 2D and 3D
//! tied arches with each train model, through both FMUs, beside the thesis author's Ansys runs
//! (`komen2016/ansys/{2d,3d}_arch_nv_12_*`), and the thesis's conclusions about them tested: the
//! full coach against the 2-DOF bogies, the 3D model against the 2D one.

use std::fmt::Write as _;
use std::time::Instant;

use crate::komen2016::{PublishedSeries, data_folder};
use crate::report::{Figure, Section, Tolerance, peak};
use crate::sections::thesis::THESIS_TOLERANCE;
use anyhow::{Context, Result};
use vbi_cosim::observer::{Column, Recorder};
use vbi_cosim::simulate;
use vbi_scenario::Scenario;
use vbi_system::coupled::{ScenarioFmus, scheme_of};

/// Why our coaches' accelerations are not Ansys's.
const COACH: &str = "our coach is a rigid body in bounce and pitch on its bogies; Ansys's a massless beam of I = 10 000 m⁴ \
                     with point masses, its accelerations second differences of displacements at 6.35 ms (App. L.4.3), \
                     2.4 times its own 2-DOF bogies";

/// Peaks of one passage: midspan and quarter-span deflection (m), the largest body acceleration.
#[derive(Clone, Copy, Debug)]
pub(super) struct Peaks {
    /// Peak |midspan deflection|, m.
    pub midspan: f64,
    /// Peak |quarter-span deflection|, m.
    pub quarter: f64,
    /// The largest peak |body acceleration|, m/s².
    pub body: f64,
}

/// A shipped scenario run through both FMUs with its own coupling.
fn passage(file: &str) -> Result<Peaks> {
    passage_of(&crate::shipped::scenario(file)?).with_context(|| format!("the passage of {file}"))
}

/// A scenario run through both FMUs with its own coupling: its peaks.
pub(super) fn passage_of(s: &Scenario) -> Result<Peaks> {
    let fmus = ScenarioFmus::new(s)?;
    let mut sim = fmus.system(false)?;
    let mut names = vec!["bridge.midspan.u".to_string(), "bridge.quarter.u".to_string()];
    names.extend((1..=s.contact_count()).map(|i| format!("vehicle.body[{i}].a")));
    let columns = names.iter().map(|n| Column::of(&sim, n)).collect::<Result<Vec<_>, _>>()?;
    let mut recorder = Recorder::in_memory(columns, 1);
    let mut scheme = scheme_of(&s.run, sim.names())?;
    simulate(&mut sim, scheme.as_mut(), s.run.step, s.end_time(), &mut [&mut recorder], |_, _| {})?;
    recorder.finish()?;
    let rows: Vec<Vec<f64>> = recorder.rows().map(|r| r.to_vec()).collect();
    let column = |c: usize| rows.iter().map(|r| r[c + 1]).collect::<Vec<f64>>();
    let body = peak(&(2..names.len()).map(|c| peak(&column(c))).collect::<Vec<_>>());
    Ok(Peaks { midspan: peak(&column(0)), quarter: peak(&column(1)), body })
}

/// An Ansys run's peaks: midspan (its `ub_mid`), quarter span, the largest body acceleration.
fn ansys(run: &str) -> Result<Peaks> {
    let folder = data_folder()?.join("ansys").join(run);
    let deflections = PublishedSeries::read(&folder.join("0.txt"))?;
    let bodies = PublishedSeries::read(&folder.join("3.txt"))?;
    Ok(Peaks {
        midspan: peak(&deflections.columns[0]),
        quarter: peak(&deflections.columns[1]),
        body: peak(&bodies.columns.iter().map(|c| peak(c)).collect::<Vec<_>>()),
    })
}

/// A table row of ours beside Ansys's peaks, each midspan value followed by where it is taken.
fn row(table: &mut String, label: &str, [at_ours, at_theirs]: [&str; 2], ours: &Peaks, theirs: &Peaks) {
    let _ = writeln!(
        table,
        "| {label} | {:.2}{at_ours} / {:.2}{at_theirs} | {:.2} / {:.2} | {:.3} / {:.3} |",
        ours.midspan * 1e3,
        theirs.midspan * 1e3,
        ours.quarter * 1e3,
        theirs.quarter * 1e3,
        ours.body,
        theirs.body
    );
}

/// The passages over the 2D arch, and over the 3D one when `space`.
pub fn section(space: bool, tick: &dyn Fn()) -> Result<Section> {
    let started = Instant::now();
    let models =
        [("1-DOF bogies", "1dof", "1dofs"), ("2-DOF bogies", "2dof", "2dofs"), ("coaches", "coach", "full_coach")];
    let mut figures = Vec::new();
    let mut table = String::from(
        "| model | midspan mm, ours / Ansys | quarter mm, ours / Ansys | peak body a m/s², ours / Ansys |\n|---|---|---|---|\n",
    );
    let mut plane = Vec::new();
    for (name, model, run) in models {
        let (ours, theirs) = (passage(&format!("virm6-{model}-arch2d.toml"))?, ansys(&format!("2d_arch_nv_12_{run}"))?);
        tick();
        row(&mut table, &format!("2D, {name}"), ["", ""], &ours, &theirs);
        // 1 %: the same bridge and loads; Ansys's mesh (50 girder elements a panel) and HHT's
        // γ = 0.1 at 6.35 ms against our modes to 30 Hz.
        figures.push(Figure::new(
            format!("passages.arch2d.{model}.midspan"),
            format!("2D arch, {name}: peak midspan deflection"),
            ours.midspan * 1e3,
            theirs.midspan * 1e3,
            Tolerance::Relative(0.01),
            "mm",
            format!("komen2016/ansys/2d_arch_nv_12_{run}"),
        ));
        let body = Figure::new(
            format!("passages.arch2d.{model}.body"),
            format!("2D arch, {name}: peak body acceleration"),
            ours.body,
            theirs.body,
            // Ansys's accelerations are second differences of displacements at 6.35 ms, damped by
            // its HHT (γ = 0.1); ours are the models' own, 4.3 % (1-DOF) and 7.0 % (2-DOF) above.
            Tolerance::Relative(if model == "1dof" { 0.05 } else { 0.08 }),
            "m/s²",
            format!("komen2016/ansys/2d_arch_nv_12_{run}"),
        );
        figures.push(if model == "coach" { body.known(COACH) } else { body });
        plane.push(ours);
    }
    figures.push(Figure::new(
        "passages.arch2d.coach-against-2dof",
        "2D arch: peak body acceleration of our full coaches against our 2-DOF bogies'",
        plane[2].body,
        plane[1].body,
        Tolerance::Relative(0.05),
        "m/s²",
        "the same bogies under a rigid body in bounce and pitch: about the same (docs/bridges.md)",
    ));
    figures.push(
        Figure::new(
            "passages.arch2d.coach-over-2dof",
            "2D arch: peak body acceleration of the full coaches over the 2-DOF bogies'",
            plane[2].body / plane[1].body,
            1.25,
            Tolerance::Relative(THESIS_TOLERANCE),
            "",
            "the thesis's conclusion: the full coach gives 20–30 % more (ch. 3, 8)",
        )
        .known(COACH),
    );
    if space {
        for ((name, model, run), flat) in models.iter().zip(&plane) {
            let (ours, theirs) =
                (passage(&format!("virm6-{model}-arch3d.toml"))?, ansys(&format!("3d_arch_nv_12_{run}"))?);
            tick();
            row(&mut table, &format!("3D, {name}"), [" (track line)", " (z = 0)"], &ours, &theirs);
            let ratio = ours.body / flat.body;
            figures.push(Figure::new(
                format!("passages.arch3d.{model}.more-than-2d"),
                format!("{name}: peak body acceleration, 3D over 2D"),
                ratio,
                1.0,
                Tolerance::AtLeast,
                "",
                "the thesis's conclusion: the 3D model gives more than the 2D one (ch. 3)",
            ));
            figures.push(
                Figure::new(
                    format!("passages.arch3d.{model}.forty-percent"),
                    format!("{name}: peak body acceleration, 3D over 2D, against the thesis's largest"),
                    ratio,
                    1.4,
                    Tolerance::Relative(THESIS_TOLERANCE),
                    "",
                    "the thesis's conclusion: up to 40 % more in 3D (ch. 3)",
                )
                .known("the thesis's 40 % compares Ansys runs whose 3D 1-DOF and coach accelerations are four and eight times its 2-DOF run (its post-processing's noise, L.2); Ansys's own 2-DOF runs give 1.10"),
            );
            if *model == "2dof" {
                figures.push(
                    Figure::new(
                        format!("passages.arch3d.{model}.body"),
                        format!("3D arch, {name}: peak body acceleration"),
                        ours.body,
                        theirs.body,
                        Tolerance::Relative(0.10),
                        "m/s²",
                        format!("komen2016/ansys/3d_arch_nv_12_{run}"),
                    )
                    .known("the longitudinal girders' local modes between 10 and 30 Hz, which Ansys's HHT (γ = 0.1 at 6.35 ms) damps numerically: with modes only to 10 Hz ours agrees (passages.arch3d.2dof.body-10hz)"),
                );
                // The cause, tested: without the modes above 10 Hz the bodies ride as in Ansys.
                let mut low = crate::shipped::scenario(&format!("virm6-{model}-arch3d.toml"))?;
                low.bridge.max_frequency = Some(10.0);
                let low = passage_of(&low).context("the 3D passage with modes to 10 Hz")?;
                figures.push(Figure::new(
                    format!("passages.arch3d.{model}.body-10hz"),
                    format!("3D arch, {name}, modes only to 10 Hz: peak body acceleration"),
                    low.body,
                    theirs.body,
                    Tolerance::Relative(0.03),
                    "m/s²",
                    format!("komen2016/ansys/3d_arch_nv_12_{run}"),
                ));
            }
        }
    }
    Ok(Section {
        title: "Reproduction: the VIRM-6 passages over the tied arches".into(),
        text: "The VIRM-6 at 125 km/h over the Kuilenburgse spoorbrug through both FMUs (the shipped scenarios, \
               all modes up to 30 Hz, undamped) beside the thesis author's Ansys runs. The midspan deflections \
               and the bogies' accelerations are checked; the quarter span is not (ours 21.5 mm against \
               17.4–17.6: our model is softer in the antisymmetric mode, as the thesis's hand calculation and \
               its 3D model are), nor the 3D deflections (Ansys records the main girder at z = 0, ours the \
               track line), nor Ansys's 3D 1-DOF and coach accelerations (four and eight times its 2-DOF run: \
               the thesis names its post-processing's noise, L.2). docs/bridges.md, has the \
               reasons at length."
            .into(),
        figures,
        tables: vec![table],
        seconds: started.elapsed().as_secs_f64(),
        ..Default::default()
    })
}
