//! The verification report (`vbi verify`): figures, each a value beside its reference with a
//! tolerance, a source and whether it holds; grouped in sections with tables and log–log plots;
//! written as `report.md` (with SVG plots) and `report.json`. A figure that does not hold either
//! fails the report or, where the difference is known and its cause found (a thesis value our
//! models do not reproduce, with the reason), is listed as a known difference.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use serde::Serialize;

use crate::plot::{Plot, write_svg};

/// How far a value may lie from its reference.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "lowercase", tag = "kind", content = "value")]
pub enum Tolerance {
    /// |value − reference| ≤ this, in the figure's unit.
    Absolute(f64),
    /// |value − reference| ≤ this × |reference|.
    Relative(f64),
    /// value ≥ reference (a bound).
    AtLeast,
}

impl Tolerance {
    fn holds(self, value: f64, reference: f64) -> bool {
        value.is_finite()
            && reference.is_finite()
            && match self {
                Tolerance::Absolute(t) => (value - reference).abs() <= t,
                Tolerance::Relative(t) => (value - reference).abs() <= t * reference.abs(),
                Tolerance::AtLeast => value >= reference,
            }
    }

    fn describe(self, unit: &str) -> String {
        match self {
            Tolerance::Absolute(t) => format!("± {} {unit}", number(t)).trim_end().to_string(),
            Tolerance::Relative(t) => format!("± {} %", number(100.0 * t)),
            Tolerance::AtLeast => "at least".into(),
        }
    }
}

/// One checked figure.
#[derive(Clone, Debug, Serialize)]
pub struct Figure {
    /// A stable identifier, e.g. `convergence.e13.gauss-seidel-vehicle.degree1.order`.
    pub id: String,
    /// What it is, in words.
    pub what: String,
    /// Ours.
    pub value: f64,
    /// What it is checked against.
    pub reference: f64,
    /// How far it may lie from it.
    pub tolerance: Tolerance,
    /// The unit of value and reference ("" for numbers).
    pub unit: String,
    /// Where the reference comes from (theory, a thesis section, an independent solution).
    pub source: String,
    /// Whether the value lies within the tolerance of the reference.
    pub pass: bool,
    /// Why they differ, where they do by design or by a known cause.
    #[serde(skip_serializing_if = "String::is_empty")]
    pub note: String,
    /// For a figure that does not hold: the difference is known and this is its cause (it does not
    /// fail the report).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub known_difference: Option<String>,
}

impl Figure {
    /// A figure, its `pass` from the tolerance.
    pub fn new(
        id: impl Into<String>,
        what: impl Into<String>,
        value: f64,
        reference: f64,
        tolerance: Tolerance,
        unit: &str,
        source: impl Into<String>,
    ) -> Self {
        Figure {
            id: id.into(),
            what: what.into(),
            value,
            reference,
            pass: tolerance.holds(value, reference),
            tolerance,
            unit: unit.into(),
            source: source.into(),
            note: String::new(),
            known_difference: None,
        }
    }

    /// With a note on why value and reference differ.
    pub fn noting(mut self, note: impl Into<String>) -> Self {
        self.note = note.into();
        self
    }

    /// With the known cause of a difference, should the figure not hold.
    pub fn known(mut self, cause: impl Into<String>) -> Self {
        if !self.pass {
            self.known_difference = Some(cause.into());
        }
        self
    }

    /// Whether it fails the report: it does not hold and its difference is not known.
    pub fn fails(&self) -> bool {
        !self.pass && self.known_difference.is_none()
    }
}

/// A part of the report: what was checked and how, its figures, tables and plots.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Section {
    /// Its heading.
    pub title: String,
    /// What it checks, against what, in a paragraph (Markdown).
    pub text: String,
    /// The checked figures.
    pub figures: Vec<Figure>,
    /// Further tables (Markdown), e.g. the errors behind a fitted order.
    #[serde(skip)]
    pub tables: Vec<String>,
    /// Plots (SVG files beside the report).
    #[serde(skip)]
    pub plots: Vec<Plot>,
    /// Wall-clock time the section took, s.
    pub seconds: f64,
}

/// The whole report.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// Whether it is the quick subset.
    pub quick: bool,
    /// The sections, in order.
    pub sections: Vec<Section>,
}

impl Report {
    /// Every figure.
    pub fn figures(&self) -> impl Iterator<Item = &Figure> {
        self.sections.iter().flat_map(|s| &s.figures)
    }

    /// The figures that fail the report.
    pub fn failures(&self) -> Vec<&Figure> {
        self.figures().filter(|f| f.fails()).collect()
    }

    /// The figures that do not hold for a known cause.
    pub fn known_differences(&self) -> Vec<&Figure> {
        self.figures().filter(|f| f.known_difference.is_some()).collect()
    }

    /// Writes `report.md`, `report.json` and the plots into `dir` (created if missing).
    pub fn write(&self, dir: &Path) -> Result<()> {
        std::fs::create_dir_all(dir.join("plots")).with_context(|| format!("cannot create {}", dir.display()))?;
        for plot in self.sections.iter().flat_map(|s| &s.plots) {
            write_svg(plot, &dir.join("plots").join(&plot.file))?;
        }
        let json = serde_json::to_string_pretty(self)?;
        std::fs::write(dir.join("report.json"), json + "\n")
            .with_context(|| format!("cannot write {}", dir.display()))?;
        std::fs::write(dir.join("report.md"), self.markdown())
            .with_context(|| format!("cannot write {}", dir.display()))?;
        Ok(())
    }

    /// The report as Markdown.
    pub fn markdown(&self) -> String {
        let (all, failed) = (self.figures().count(), self.failures().len());
        let mut md = String::new();
        let _ = writeln!(md, "# vbi verification report{}\n", if self.quick { " (quick subset)" } else { "" });
        let _ = writeln!(
            md,
            "Every figure below is a value of ours beside a reference: theory (an order of convergence), an \
             independent solution (the reference crate's ODE solution of the same model), or a published \
             one (the thesis, Komen 2016, and the thesis author's result files). Each has a tolerance and \
             its source; a figure **holds** when our value lies within the tolerance. Where ours and the \
             thesis's part by more than a few percent the tolerance covers the difference and the note \
             gives the reason, so that the figure still fails if ours moves.\n"
        );
        let known = self.known_differences();
        let holding = all - failed - known.len();
        let verdict = if failed == 0 { "none fails".to_string() } else { format!("**{failed} fail**") };
        let _ = writeln!(
            md,
            "**{all} figures: {holding} hold, {} are known differences from the thesis (below, each with its cause), {verdict}.**\n",
            known.len()
        );
        if !known.is_empty() {
            let _ = writeln!(md, "Known differences (ours against the thesis's value; why):\n");
            for f in &known {
                let _ = writeln!(
                    md,
                    "- {}: {} against {}{}: {}",
                    cell(&f.what),
                    number(f.value),
                    number(f.reference),
                    if f.unit.is_empty() { String::new() } else { format!(" {}", f.unit) },
                    cell(f.known_difference.as_deref().unwrap_or_default())
                );
            }
            md.push('\n');
        }
        if failed > 0 {
            let _ = writeln!(md, "Failing:\n");
            for f in self.failures() {
                let _ = writeln!(
                    md,
                    "- `{}`: {} = {} (reference {}, {})",
                    f.id,
                    f.what,
                    number(f.value),
                    number(f.reference),
                    f.tolerance.describe(&f.unit)
                );
            }
            md.push('\n');
        }
        for s in &self.sections {
            let _ = writeln!(md, "## {}\n\n{}\n", s.title, s.text.trim());
            if !s.figures.is_empty() {
                md.push_str("| figure | ours | reference | tolerance | source | holds |\n|---|---|---|---|---|---|\n");
                for f in &s.figures {
                    let what = if f.note.is_empty() {
                        cell(&f.what)
                    } else {
                        format!("{} ({})", cell(&f.what), cell(&f.note))
                    };
                    let unit = if f.unit.is_empty() { String::new() } else { format!(" {}", f.unit) };
                    let _ = writeln!(
                        md,
                        "| {what} | {}{unit} | {}{unit} | {} | {} | {} |",
                        number(f.value),
                        number(f.reference),
                        f.tolerance.describe(&f.unit),
                        cell(&f.source),
                        match (f.pass, &f.known_difference) {
                            (true, _) => "yes",
                            (false, Some(_)) => "no: known difference",
                            (false, None) => "**no**",
                        }
                    );
                }
                md.push('\n');
            }
            for t in &s.tables {
                let _ = writeln!(md, "{}\n", t.trim_end());
            }
            for p in &s.plots {
                let _ = writeln!(md, "![{}](plots/{})\n", p.title, p.file);
            }
            let _ = writeln!(md, "_({:.1} s)_\n", s.seconds);
        }
        md
    }
}

/// Text for a Markdown table cell (a `|` would end the cell).
fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

/// The mean of `values` (NaN for none).
pub fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len() as f64
}

/// Pearson's correlation coefficient of two series of equal length.
pub fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let (ma, mb) = (mean(a), mean(b));
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let spread = |v: &[f64], m: f64| v.iter().map(|x| (x - m).powi(2)).sum::<f64>();
    cov / (spread(a, ma) * spread(b, mb)).sqrt()
}

pub use vbi_system::peak;

/// A number as a reader wants it: four significant digits, an exponent where positional would be long.
pub fn number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor();
    if (-3.0..5.0).contains(&magnitude) {
        let decimals = (3.0 - magnitude).max(0.0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tolerances_hold_as_stated() {
        assert!(Tolerance::Absolute(0.15).holds(2.1, 2.0) && !Tolerance::Absolute(0.15).holds(2.2, 2.0));
        assert!(Tolerance::Relative(0.01).holds(-1.009, -1.0) && !Tolerance::Relative(0.01).holds(-1.02, -1.0));
        assert!(Tolerance::AtLeast.holds(1.0, 1.0) && !Tolerance::AtLeast.holds(0.9, 1.0));
        assert!(!Tolerance::Absolute(1.0).holds(f64::NAN, 0.0), "a value that is no number never holds");
        assert!(!Tolerance::Relative(0.1).holds(1.0, f64::INFINITY), "nor one against an infinite reference");
        assert!(peak(&[1.0, f64::NAN, -2.0]).is_nan() && peak(&[1.0, -2.0]) == 2.0);
    }

    #[test]
    fn a_failing_figure_is_named_in_the_summary() {
        let bad = Figure::new("x.order", "order", 1.5, 2.0, Tolerance::Absolute(0.15), "", "theory");
        let good = Figure::new("y.order", "order", 2.05, 2.0, Tolerance::Absolute(0.15), "", "theory");
        let report = Report {
            quick: true,
            sections: vec![Section { title: "S".into(), figures: vec![bad, good], ..Default::default() }],
        };
        assert_eq!(report.failures().len(), 1);
        let md = report.markdown();
        assert!(md.contains("**1 fail**") && md.contains("`x.order`"), "{md}");
        let json: serde_json::Value = serde_json::to_value(&report).unwrap();
        assert_eq!(json["sections"][0]["figures"][0]["pass"], false);
        assert_eq!(json["sections"][0]["figures"][1]["tolerance"]["value"], 0.15);
    }

    #[test]
    fn a_known_difference_is_listed_not_failed() {
        let thesis =
            Figure::new("f1", "frequency", 1.137, 1.38, Tolerance::Relative(0.05), "Hz", "App. M").known("softer");
        let agreeing = Figure::new("f2", "frequency", 1.91, 1.91, Tolerance::Relative(0.05), "Hz", "App. M").known("—");
        assert!(!thesis.pass && !thesis.fails() && agreeing.pass && agreeing.known_difference.is_none());
        let report = Report {
            quick: false,
            sections: vec![Section { title: "S".into(), figures: vec![thesis, agreeing], ..Default::default() }],
        };
        assert!(report.failures().is_empty() && report.known_differences().len() == 1);
        assert!(report.markdown().contains("1 are known differences"), "{}", report.markdown());
    }
}
