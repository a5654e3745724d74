//! The co-simulation's convergence to the reference solution (issue 12, item 2): every scheme and
//! extrapolation degree over a range of macro steps H, the errors' fitted orders against theory
//! (degree + 1), a table of the errors and a log–log plot. The checked order is the least-squares
//! slope over the finest [`FIT_STEPS`] steps (the asymptotic range: at 8 ms the stiff modes are not
//! resolved); the slope over all steps is in the table.

use std::fmt::Write as _;
use std::time::Instant;

use anyhow::Result;
use vbi_cosim::acceleration::IqnIls;
use vbi_cosim::scheme::{GaussSeidel, Implicit, Jacobi, SchemeFactory};
use vbi_scenario::Scenario;

use crate::cosim_convergence::{ErrorRow, Study, SystemFactory, observed_order};
use crate::plot::{Plot, Series};
use crate::report::{Figure, Section, Tolerance, number};

/// How far a fitted order may lie from theory's (the issue's ±0.15).
pub const ORDER_TOLERANCE: f64 = 0.15;

/// The finest steps the checked order is fitted over.
pub const FIT_STEPS: usize = 4;

/// A case's schemes at one extrapolation degree: name, identifier, factory.
pub type Schemes = Box<dyn Fn(usize) -> Vec<(String, &'static str, SchemeFactory)>>;

/// A case of the study: a scenario the reference covers.
pub struct Case {
    /// Short name used in figure identifiers and files, e.g. `e13`.
    pub id: &'static str,
    /// Heading, e.g. "App. E.1.3: one sprung mass on the 25 m beam".
    pub title: &'static str,
    /// The scenario.
    pub scenario: Scenario,
    /// The schemes it runs ([`every_scheme`] or a case's own).
    pub schemes: Schemes,
    /// Its macro steps, s, descending.
    pub steps: Vec<f64>,
    /// Why its orders are shown but not checked (none: checked).
    pub unchecked: Option<&'static str>,
}

/// Every scheme of the master at one degree: Jacobi, Gauss–Seidel both ways, implicit IQN-ILS.
pub fn every_scheme(degree: usize) -> Vec<(String, &'static str, SchemeFactory)> {
    vec![
        ("Jacobi".into(), "jacobi", Box::new(move || Box::new(Jacobi { degree }))),
        (
            "Gauss–Seidel, vehicle first".into(),
            "gauss-seidel-vehicle",
            Box::new(move || Box::new(GaussSeidel::two(degree, 0))),
        ),
        (
            "Gauss–Seidel, bridge first".into(),
            "gauss-seidel-bridge",
            Box::new(move || Box::new(GaussSeidel::two(degree, 1))),
        ),
        (
            "implicit, IQN-ILS".into(),
            "implicit-iqn-ils",
            Box::new(move || Box::new(Implicit::new(degree, Box::new(IqnIls::new(0.5, 8)), 1e-12, 50))),
        ),
    ]
}

/// The study of one case, calling `tick` after each run.
pub fn section(case: &Case, make: SystemFactory, tick: &dyn Fn()) -> Result<Section> {
    let steps = &case.steps[..];
    let started = Instant::now();
    let s = &case.scenario;
    let compare_every = steps.iter().copied().fold(0.0, f64::max);
    let mut study = Study::new(s, compare_every, make)?;
    // While the first vehicle is on the span (after it, its response is free vibration).
    if let Some(first) = s.contact_offsets().first() {
        study.until = (first + s.bridge.span().unwrap_or(0.0)) / s.train.speed_ms();
    }
    let mut figures = Vec::new();
    let mut table = String::from(
        "| scheme | degree | H ms | max midspan error m | max body acceleration error m/s² | iterations |\n|---|---|---|---|---|---|\n",
    );
    let mut plot = Plot {
        file: format!("convergence-{}.svg", case.id),
        title: format!("{}: midspan error against H", case.title),
        x_label: "H [s]".into(),
        y_label: "max |midspan error| [m]".into(),
        series: vec![],
    };
    let mut orders = String::from(
        "| scheme | degree | midspan order, all H | finest H | acceleration order, all H | finest H |\n|---|---|---|---|---|---|\n",
    );
    for degree in 0..=2usize {
        for (name, id, make) in (case.schemes)(degree) {
            let runs: Vec<Result<ErrorRow>> = steps
                .iter()
                .map(|&h| {
                    let row = study.errors(make().as_mut(), h);
                    tick();
                    row
                })
                .collect();
            for (h, run) in steps.iter().zip(&runs) {
                let _ = match run {
                    Ok(r) => writeln!(
                        table,
                        "| {name} | {degree} | {} | {} | {} | {:.2} |",
                        number(r.step * 1e3),
                        number(r.midspan_error),
                        number(r.acceleration_error),
                        r.report.mean_iterations()
                    ),
                    Err(e) => {
                        writeln!(table, "| {name} | {degree} | {} | stopped: {} | | |", number(h * 1e3), first_line(e))
                    }
                };
            }
            // A run that stops at a coarse step is a finding of the table (a heavy train and a high degree
            // at 8 ms); one in the fitted range fails the study.
            let fitted = &runs[runs.len().saturating_sub(FIT_STEPS)..];
            if let Some(Err(e)) = fitted.iter().find(|r| r.is_err()) {
                figures.push(
                    Figure::new(
                        format!("convergence.{}.{id}.degree{degree}.runs", case.id),
                        format!("{name}, degree {degree}: runs in the fitted range that stop"),
                        fitted.iter().filter(|r| r.is_err()).count() as f64,
                        0.0,
                        Tolerance::Absolute(0.0),
                        "",
                        "every run of the fitted range finishes",
                    )
                    .noting(first_line(e)),
                );
                continue;
            }
            let rows: Vec<ErrorRow> = runs.into_iter().filter_map(Result::ok).collect();
            let theory = (degree + 1) as f64;
            let finest = &rows[rows.len().saturating_sub(FIT_STEPS)..];
            let (midspan, acceleration) = (|r: &ErrorRow| r.midspan_error, |r: &ErrorRow| r.acceleration_error);
            let _ = writeln!(
                orders,
                "| {name} | {degree} | {:.2} | {:.2} | {:.2} | {:.2} |",
                observed_order(&rows, midspan),
                observed_order(finest, midspan),
                observed_order(&rows, acceleration),
                observed_order(finest, acceleration)
            );
            for (what, key, order) in [
                ("midspan deflection", "midspan", observed_order(finest, midspan)),
                ("body acceleration", "acceleration", observed_order(finest, acceleration)),
            ] {
                if case.unchecked.is_some() {
                    continue;
                }
                figures.push(Figure::new(
                    format!("convergence.{}.{id}.degree{degree}.{key}-order", case.id),
                    format!("{name}, degree {degree}: order of the {what} error"),
                    order,
                    theory,
                    Tolerance::Absolute(ORDER_TOLERANCE),
                    "",
                    "theory: extrapolation of degree p converges at order p + 1",
                ));
            }
            if id != "gauss-seidel-bridge" {
                plot.series.push(Series {
                    name: format!("{name}, degree {degree}"),
                    points: rows.iter().map(|r| (r.step, r.midspan_error)).collect(),
                });
            }
        }
    }
    let mut text = format!(
        "The co-simulation of {} through both FMUs against the reference solution of the same model \
         (the reference crate's ODE solution at rtol 1e-13), at H = {} ms. Errors are the largest \
         differences of the midspan deflection and of the first body's acceleration, sampled every {} ms \
         while the first vehicle is on the span; the order is the least-squares slope of log error \
         against log H over the finest {FIT_STEPS} steps, to be within ±{ORDER_TOLERANCE} of the \
         extrapolation degree + 1 (the slope over all steps is in the table of orders).",
        case.title,
        steps.iter().map(|h| number(h * 1e3)).collect::<Vec<_>>().join(", "),
        number(compare_every * 1e3),
    );
    if let Some(why) = case.unchecked {
        text.push_str(&format!("\n\n**Orders shown, not checked:** {why}"));
    }
    Ok(Section {
        title: format!("Convergence: {}", case.title),
        text,
        figures,
        tables: vec![orders, table],
        plots: vec![plot],
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// An error's first line, with its cause, for a table cell.
fn first_line(e: &anyhow::Error) -> String {
    format!("{e:#}").lines().next().unwrap_or_default().replace('|', "/")
}
