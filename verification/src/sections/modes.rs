//! The beam's peaks against the number of modes kept (issue 12, item 2; the thesis kept one mode):
//! the reference solution with 1 … 50 modes, each peak beside the 50-mode one.

use std::fmt::Write as _;
use std::time::Instant;

use anyhow::Result;
use vbi_scenario::Scenario;

use crate::mode_convergence::mode_convergence;
use crate::plot::{Plot, Series};
use crate::report::{Figure, Section, Tolerance, number};
use crate::scenario_reference::reference_problem;

/// The mode counts of the study.
pub const COUNTS: [usize; 6] = [1, 2, 5, 10, 20, 50];

/// The change of a peak from the shipped scenarios' 10 modes to 50 that the study accepts.
pub const TEN_MODES_TOLERANCE: f64 = 5e-3;

/// The study of `scenario` (`name` in identifiers).
pub fn section(name: &str, title: &str, scenario: &Scenario) -> Result<Section> {
    let started = Instant::now();
    let (crossing, mut options) = reference_problem(scenario)?;
    options.step = options.step.min(1e-4);
    let rows = mode_convergence(&crossing, &options, &COUNTS)?;
    let last = *rows.last().unwrap_or_else(|| unreachable!("six counts"));
    let mut table = String::from(
        "| modes | peak midspan m | vs 50 | peak body acceleration m/s² | vs 50 |\n|---|---|---|---|---|\n",
    );
    for r in &rows {
        let _ = writeln!(
            table,
            "| {} | {} | {:+.3} % | {} | {:+.3} % |",
            r.modes,
            number(r.peak_midspan_u),
            100.0 * (r.peak_midspan_u / last.peak_midspan_u - 1.0),
            number(r.peak_body_a),
            100.0 * (r.peak_body_a / last.peak_body_a - 1.0)
        );
    }
    let ten = rows.iter().find(|r| r.modes == 10).copied().unwrap_or(last);
    let figures = vec![
        Figure::new(
            format!("modes.{name}.midspan-10"),
            "peak midspan deflection with 10 modes",
            ten.peak_midspan_u,
            last.peak_midspan_u,
            Tolerance::Relative(TEN_MODES_TOLERANCE),
            "m",
            "the same reference solution with 50 modes",
        ),
        Figure::new(
            format!("modes.{name}.body-10"),
            "peak body acceleration with 10 modes",
            ten.peak_body_a,
            last.peak_body_a,
            Tolerance::Relative(TEN_MODES_TOLERANCE),
            "m/s²",
            "the same reference solution with 50 modes",
        ),
    ];
    let change = |f: fn(&crate::mode_convergence::ModeRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter().take(rows.len() - 1).map(|r| (r.modes as f64, (f(r) / f(&last) - 1.0).abs())).collect()
    };
    let plot = Plot {
        file: format!("modes-{name}.svg"),
        title: format!("{title}: peaks against the modes kept"),
        x_label: "modes".into(),
        y_label: "|peak / peak with 50 modes − 1|".into(),
        series: vec![
            Series { name: "midspan deflection".into(), points: change(|r| r.peak_midspan_u) },
            Series { name: "body acceleration".into(), points: change(|r| r.peak_body_a) },
        ],
    };
    Ok(Section {
        title: format!("Modes: {title}"),
        text: format!(
            "The reference solution of `{title}` with 1 to 50 beam modes (the thesis kept one). The shipped \
             scenarios keep 10: their peaks are to lie within {} % of the 50-mode ones. The body acceleration \
             converges more slowly than the deflection, as it feels the higher modes through the suspension.",
            100.0 * TEN_MODES_TOLERANCE
        ),
        figures,
        tables: vec![table],
        plots: vec![plot],
        seconds: started.elapsed().as_secs_f64(),
    })
}
