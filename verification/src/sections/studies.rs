//! The verification report's studies on the tied arches (issue 12, items 2 and 4): the passage's
//! peaks against the mode cut-off, and the thesis's parameter studies, Fig. 3.18 (speed, beside the
//! author's Ansys runs) and Fig. 3.20 (suspension damping).

use std::fmt::Write as _;
use std::time::Instant;

use crate::komen2016::{PublishedSeries, data_folder};
use crate::plot::{Plot, Series};
use crate::report::{Figure, Section, Tolerance, correlation, mean, peak};
use crate::shipped::scenario;
use anyhow::{Context, Result};
use vbi_system::coupled::ScenarioFmus;
use vbi_system::sweep::{Parameter, Study};

/// The mode cut-off: 15, 30 (the shipped scenarios') and 60 Hz, on the 2D arch with the coaches,
/// and in the full report on the 3D arch with the 2-DOF bogies.
pub fn cut_off_section(space: bool, tick: &dyn Fn()) -> Result<Section> {
    let started = Instant::now();
    let mut figures = Vec::new();
    let mut table =
        String::from("| model | cut-off Hz | midspan mm | quarter mm | peak body a m/s² |\n|---|---|---|---|---|\n");
    let mut plot = Plot {
        file: "cut-off-arches.svg".into(),
        title: "The tied arches: the 30 Hz cut-off's peaks against 60 Hz's".into(),
        x_label: "cut-off [Hz]".into(),
        y_label: "|peak / peak at 60 Hz − 1|".into(),
        series: vec![],
    };
    let mut cases = vec![("arch2d", "2D arch, coaches", "virm6-coach-arch2d.toml")];
    if space {
        cases.push(("arch3d", "3D arch, 2-DOF bogies", "virm6-2dof-arch3d.toml"));
    }
    for (id, name, file) in cases {
        let mut rows = Vec::new();
        for cut in [15.0, 30.0, 60.0] {
            let mut s = scenario(file)?;
            s.bridge.max_frequency = Some(cut);
            let p = super::passages::passage_of(&s).with_context(|| format!("{name} with modes to {cut} Hz"))?;
            let p = [p.midspan, p.quarter, p.body];
            tick();
            let _ = writeln!(table, "| {name} | {cut} | {:.3} | {:.3} | {:.4} |", p[0] * 1e3, p[1] * 1e3, p[2]);
            rows.push((cut, p));
        }
        let fine = rows[2].1;
        for (k, what, tolerance) in
            [(0, "midspan deflection", 0.01), (1, "quarter-span deflection", 0.01), (2, "peak body acceleration", 0.02)]
        {
            figures.push(Figure::new(
                format!("cut-off.{id}.{}", ["midspan", "quarter", "body"][k]),
                format!("{name}: {what} with modes to 30 Hz"),
                rows[1].1[k],
                fine[k],
                Tolerance::Relative(tolerance),
                if k == 2 { "m/s²" } else { "m" },
                "the same passage with modes to 60 Hz",
            ));
            plot.series.push(Series {
                name: format!("{name}: {what}"),
                points: rows[..2].iter().map(|(c, p)| (*c, (p[k] / fine[k] - 1.0).abs())).collect(),
            });
        }
    }
    Ok(Section {
        title: "Modes: the tied arches' cut-off".into(),
        text: "The VIRM-6 at 125 km/h over the tied arches through both FMUs, with every mode up to 15, 30 (the \
               shipped scenarios) and 60 Hz: the 30 Hz peaks within 1 % (deflections) and 2 % (body \
               acceleration) of the 60 Hz ones. The bridge's own midspan acceleration is not checked: it is made \
               of the local modes up to the cut-off (docs/bridges.md)."
            .into(),
        figures,
        tables: vec![table],
        plots: vec![plot],
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// The speeds of the thesis author's Ansys parameter study, km/h (`ansys/par_study_velocity`).
const ANSYS_SPEEDS: [f64; 8] = [50.0, 100.0, 120.0, 150.0, 160.0, 200.0, 250.0, 300.0];

/// Fig. 3.18 (speed, beside Ansys) and Fig. 3.20 (damping): 2D arch, twelve 2-DOF bogies.
pub fn parameter_section(tick: &dyn Fn()) -> Result<Section> {
    let started = Instant::now();
    let base = scenario("virm6-2dof-arch2d.toml")?;
    let fmus = ScenarioFmus::new(&base)?;
    let speeds = Study { scenario: base.clone(), parameter: Parameter::SpeedKmh, values: ANSYS_SPEEDS.to_vec() };
    let folder = data_folder()?.join("ansys").join("par_study_velocity");
    let mut table = String::from("| km/h | ours, body 12 m/s² | Ansys m/s² |\n|---|---|---|\n");
    let (mut ours, mut theirs) = (Vec::new(), Vec::new());
    for (k, v) in ANSYS_SPEEDS.iter().enumerate() {
        let case = speeds.run_case(&fmus, k)?;
        tick();
        let mine = case.bodies.get(11).map_or(f64::NAN, |b| b.peak);
        let run = PublishedSeries::read(&folder.join(format!("par_study_nv_12_vel_{v}")).join("3.txt"))?;
        let published = run.columns.get(11).map_or(f64::NAN, |c| peak(c));
        let _ = writeln!(table, "| {v} | {mine:.3} | {published:.3} |");
        ours.push(mine);
        theirs.push(published);
    }
    let r = correlation(&ours, &theirs);
    let source = "komen2016/ansys/par_study_velocity (Fig. 3.18)";
    let mut figures = vec![Figure::new(
        "fig3-18.correlation",
        "speed study, body 12's peak: Pearson correlation of ours with Ansys over its eight speeds",
        r,
        0.7,
        Tolerance::AtLeast,
        "",
        source,
    )
    .noting("ours peak at lower speeds (110–120 against 150–160 km/h): our first frequency is lower (1.14 against 1.38 Hz), and resonance speeds scale with it")];
    for (name, series) in [("ours", &ours), ("Ansys", &theirs)] {
        figures.push(Figure::new(
            format!("fig3-18.growth.{}", name.to_lowercase()),
            format!("speed study, body 12's peak, {name}: mean at 200–300 km/h over the mean at 50–120"),
            mean(&series[5..]) / mean(&series[..3]),
            2.0,
            Tolerance::AtLeast,
            "",
            "Fig. 3.18: the accelerations grow with speed through resonance peaks",
        ));
    }
    // Fig. 3.20: without each damper, against the preset's 25 %.
    let mut ratios = Vec::new();
    let mut damping = String::from("| without | peak body a, without / with 25 % |\n|---|---|\n");
    for parameter in [Parameter::SecondaryDamping, Parameter::PrimaryDamping] {
        let study = Study { scenario: base.clone(), parameter, values: vec![0.0, 0.25] };
        let (without, with) = (study.run_case(&fmus, 0)?.peak, study.run_case(&fmus, 1)?.peak);
        tick();
        let _ = writeln!(damping, "| {} 0 | {:.3} |", parameter.label(), without / with);
        ratios.push(without / with);
    }
    figures.push(Figure::new(
        "fig3-20.secondary",
        "damping study: peak body acceleration without secondary damping over that with 25 %",
        ratios[0],
        2.0,
        Tolerance::AtLeast,
        "",
        "Fig. 3.20: \"especially the secondary suspension damping has a significant influence\"",
    ));
    figures.push(Figure::new(
        "fig3-20.primary-less",
        "damping study: the primary damper's effect over the secondary's (the ratios less one)",
        (ratios[1] - 1.0) / (ratios[0] - 1.0),
        0.25,
        Tolerance::Absolute(0.25),
        "",
        "Fig. 3.20: the primary damping matters far less",
    ));
    let plot = Plot {
        file: "fig3-18.svg".into(),
        title: "Fig. 3.18: body 12's peak acceleration against speed, 2D arch, 2-DOF bogies".into(),
        x_label: "speed [km/h]".into(),
        y_label: "peak body acceleration [m/s²]".into(),
        series: vec![
            Series { name: "ours".into(), points: ANSYS_SPEEDS.iter().copied().zip(ours.iter().copied()).collect() },
            Series { name: "Ansys".into(), points: ANSYS_SPEEDS.iter().copied().zip(theirs.iter().copied()).collect() },
        ],
    };
    Ok(Section {
        title: "Reproduction: the thesis's parameter studies (Figs. 3.18, 3.20)".into(),
        text: "The VIRM-6 as twelve 2-DOF bogies over the 2D arch, as the thesis's Fig. 3.18 and 3.20: the peak \
               acceleration above the 12th bogie at the eight speeds of the thesis author's Ansys runs, beside \
               them (the thesis states no values: the shape is checked, a correlation of at least 0.7 and growth \
               with speed in both), and the peak body acceleration without the secondary or the primary dampers \
               against the preset's 25 % (the thesis: the secondary matters most; ours: at least twice the peak \
               without it, the primary's effect under half the secondary's). `vbi sweep` gives the whole curves."
            .into(),
        figures,
        tables: vec![table, damping],
        plots: vec![plot],
        seconds: started.elapsed().as_secs_f64(),
    })
}
