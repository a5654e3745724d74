//! Reproduction of the thesis's numbers that our models cover (issue 12, item 4): the thesis author's
//! published Matlab runs (App. E.1, E.2, K.2) against the reference solution, and the natural
//! frequencies and masses of the tied-arch models (App. M.3.3, Table N.4). Where ours and the
//! thesis's part by more than a few percent, the tolerance covers the difference and the note says
//! why (docs/bridges.md).

use std::time::Instant;

use anyhow::{Context, Result};
use vbi_structure::arch::{Arch, Kind, Model, frame_of};
use vbi_structure::frame::Frame;

use crate::matlab_comparison::{compare_run, thesis_runs};
use crate::report::{Figure, Section, Tolerance};

/// How far a value of ours may lie from the thesis's before its cause must be found (issue 10).
pub const THESIS_TOLERANCE: f64 = 0.05;

/// The published Matlab runs: each run's peak midspan deflection and, for two masses, each mass's
/// peak displacement, against the published files.
pub fn matlab_section() -> Result<Section> {
    let started = Instant::now();
    let mut figures = Vec::new();
    for (run, crossing) in thesis_runs() {
        let c = compare_run(&run, &crossing).with_context(|| format!("comparing {run}"))?;
        // One mass: 0.5 % (ode45 at RelTol 1e-3); two masses: 2 % (the scripts' slip in A4).
        let tolerance = if run.contains("nv_1") { 5e-3 } else { 2e-2 };
        let ours = |d: &crate::matlab_comparison::Difference| d.published_peak * (1.0 + d.peak_error);
        figures.push(Figure::new(
            format!("thesis.matlab.{run}.midspan-peak"),
            format!("{run}: peak midspan deflection"),
            ours(&c.midspan),
            c.midspan.published_peak,
            Tolerance::Relative(tolerance),
            "m",
            format!("komen2016/matlab/{run} (the thesis's ode45 run)"),
        ));
        if run.contains("nv_2") {
            for (k, v) in c.vehicles.iter().enumerate() {
                figures.push(Figure::new(
                    format!("thesis.matlab.{run}.mass{}-peak", k + 1),
                    format!("{run}: peak displacement of mass {}", k + 1),
                    ours(v),
                    v.published_peak,
                    Tolerance::Relative(tolerance),
                    "m",
                    format!("komen2016/matlab/{run}"),
                ));
            }
        }
    }
    Ok(Section {
        title: "Reproduction: the thesis's Matlab runs".into(),
        text: "The reference solution (tight tolerance, the scripts' parameters, one mode as the scripts) \
               against the thesis author's published Matlab results in ../shared/reference-data/komen2016: \
               one sprung mass on the 25 m beam (App. E.1) and two masses 8 m apart on the 25, 50 and 75 m \
               beams (App. E.2, K.2). His ode45 ran at its default tolerance (RelTol 1e-3), and his two-mass \
               script places the second mass's load at the first mass's position in one term (A4): hence \
               0.5 % for one mass and 2 % for two."
            .into(),
        figures,
        seconds: started.elapsed().as_secs_f64(),
        ..Default::default()
    })
}

/// The arch models' masses and lowest vertical frequencies beside App. M and Table N.4 (`space`:
/// the 3D model too, which takes its modal analysis, about a second).
pub fn arch_section(space: bool) -> Result<Section> {
    let started = Instant::now();
    let mut figures = Vec::new();
    let (plane, track) = frame_of(Arch::Plane);
    figures.push(Figure::new(
        "thesis.arch2d.mass",
        "2D model: total mass",
        plane.mass(),
        2_464_267.0,
        Tolerance::Relative(1e-3),
        "kg",
        "App. M.2 (the 2D model's mass)",
    ));
    let f = plane.modes(3, None).map_err(anyhow::Error::msg)?.frequencies();
    let antisymmetric = "our antisymmetric stiffness agrees with the thesis's hand calculation and its 3D model \
                         (1.10 Hz), not with its 2D Ansys runs, whose APDL builds the same model from the same data \
                         (docs/bridges.md)";
    for (k, thesis) in [1.38, 1.91, 3.12].into_iter().enumerate() {
        figures.push(
            Figure::new(
                format!("thesis.arch2d.f{}", k + 1),
                format!("2D model: natural frequency {}", k + 1),
                f[k],
                thesis,
                Tolerance::Relative(THESIS_TOLERANCE),
                "Hz",
                "App. M.3.3 (Ansys 2D)",
            )
            .known(antisymmetric),
        );
    }
    let mut tables = Vec::new();
    if let Model::Plane(frame) = &plane {
        let (checks, table) = static_checks(frame, &track)?;
        figures.extend(checks);
        tables.push(table);
    }
    if space {
        let (frame, _) = frame_of(Arch::Space);
        figures.push(Figure::new(
            "thesis.arch3d.mass",
            "3D model: total mass",
            frame.mass(),
            2_446_800.0,
            Tolerance::Relative(1e-2),
            "kg",
            "Table N.3 (the bridge's mass)",
        ));
        let modes = frame.modes(200, Some(4.0)).map_err(anyhow::Error::msg)?;
        let info = frame.describe(&modes).map_err(anyhow::Error::msg)?;
        let vertical: Vec<f64> = modes
            .frequencies()
            .into_iter()
            .zip(&info)
            .filter(|(_, i)| i.kind == Kind::Vertical)
            .map(|(f, _)| f)
            .collect();
        for (k, thesis) in [1.10, 1.84, 2.64].into_iter().enumerate() {
            let nearest = vertical.iter().copied().min_by(|a, b| (a - thesis).abs().total_cmp(&(b - thesis).abs()));
            figures.push(Figure::new(
                format!("thesis.arch3d.f{}", k + 1),
                format!("3D model: the vertical mode nearest Table N.4's {thesis} Hz"),
                nearest.unwrap_or(f64::NAN),
                thesis,
                Tolerance::Relative(THESIS_TOLERANCE),
                "Hz",
                "Table N.4 (Ansys 3D)",
            ));
        }
    }
    Ok(Section {
        title: "Reproduction: the tied-arch models".into(),
        text: "The 2D (App. M) and 3D (App. N) finite-element models of the Kuilenburgse spoorbrug, built from \
               the thesis's stated data and never tuned: their masses and lowest vertical frequencies beside \
               the thesis's Ansys models, and the 2D model's static checks of App. M.3.1–M.3.2."
            .into(),
        figures,
        tables,
        seconds: started.elapsed().as_secs_f64(),
        ..Default::default()
    })
}

/// App. M.3.1–M.3.2's static checks of the 2D model, 90 kN/m on the girder (`track`: its nodes from
/// x = 0): everywhere (midspan deflection), and down on the first half, up on the second (quarter
/// span), beside the thesis's hand calculations and its Ansys model.
fn static_checks(frame: &Frame, track: &[usize]) -> Result<(Vec<Figure>, String)> {
    const Q: f64 = 90_000.0;
    let panels = track.len() - 1;
    let span = frame.nodes[track[panels]][0];
    let on_girder = |member: usize| member < panels;
    let deflection = |u: &[f64], x: f64| {
        let node = track[((x / span) * panels as f64).round() as usize];
        -u[3 * node + 1]
    };
    let full = frame.static_solution(&frame.distributed_load(on_girder, |_| [0.0, -Q])).map_err(anyhow::Error::msg)?;
    let anti = frame
        .static_solution(&frame.distributed_load(on_girder, |x| [0.0, if x < span / 2.0 { -Q } else { Q }]))
        .map_err(anyhow::Error::msg)?;
    let (midspan, quarter) = (deflection(full.as_slice(), span / 2.0), deflection(anti.as_slice(), span / 4.0));
    let stiffer = "the thesis's Ansys 2D model is stiffer in the antisymmetric mode than its hand calculation, \
                   its 3D model and ours (f₁ 1.38 Hz against 1.10 and 1.14), from the same data (docs/bridges.md)";
    let figures = vec![
        Figure::new(
            "thesis.arch2d.antisymmetric-hand",
            "2D model, +90 kN/m on one half and −90 on the other: quarter-span deflection",
            quarter,
            0.116246,
            Tolerance::Relative(THESIS_TOLERANCE),
            "m",
            "App. M.3.2 (hand calculation)",
        ),
        Figure::new(
            "thesis.arch2d.antisymmetric-ansys",
            "2D model, the same antisymmetric load: quarter-span deflection",
            quarter,
            0.085962,
            Tolerance::Relative(THESIS_TOLERANCE),
            "m",
            "App. M.3.2 (Ansys 2D; 26 % below its hand calculation)",
        )
        .known(stiffer),
    ];
    // Not a figure: ours parts from both of the thesis's values by more than 5 %, no cause found.
    // (Its third value, 0.0611 m "at one quarter", fits a load on half the span, as its code's
    // comment says: ours gives 0.0748 m there, its antisymmetric part being softer.)
    let table = format!(
        "| static check, 2D model | ours m | the thesis's hand calculation m | its Ansys m | checked |\n|---|---|---|---|---|\n\
         | ±90 kN/m on the halves, quarter span | {quarter:.4} | 0.1162 | 0.0860 | yes (above) |\n\
         | 90 kN/m everywhere, midspan | {midspan:.4} | 0.0510 | 0.0441 | no: 19 % and 6 % below, a cause not found |\n"
    );
    Ok((figures, table))
}
