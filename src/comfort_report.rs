//! The comfort report: one HTML page with, per record, its measures and verdicts, the time history
//! (as recorded and Wb-weighted) and its amplitude spectrum, as inline SVG drawn by plotters (its
//! SVG backend only: text is left to the browser's fonts).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plotters::prelude::*;
use vbi_comfort::Assessment;
use vbi_comfort::spectrum::amplitude;
use vbi_comfort::weighting::WB_ISO;

use crate::accelerations::Record;

/// A named line of (x, y) points in a colour ("" for no legend entry).
pub type Line<'a> = (&'a str, Vec<(f64, f64)>, RGBColor);

/// At most 2 × `buckets` points of a line: in each bucket of consecutive points its lowest and its
/// highest, in their order (a page stays small, and every peak the tables report is drawn).
fn thinned(points: &[(f64, f64)], buckets: usize) -> Vec<(f64, f64)> {
    let size = points.len().div_ceil(buckets.max(1)).max(1);
    if size <= 2 {
        return points.to_vec();
    }
    let mut out = Vec::with_capacity(2 * buckets);
    for chunk in points.chunks(size) {
        let low = chunk.iter().enumerate().min_by(|a, b| a.1.1.total_cmp(&b.1.1)).map_or(0, |(k, _)| k);
        let high = chunk.iter().enumerate().max_by(|a, b| a.1.1.total_cmp(&b.1.1)).map_or(0, |(k, _)| k);
        let (first, second) = if low <= high { (low, high) } else { (high, low) };
        out.push(chunk[first]);
        if second != first {
            out.push(chunk[second]);
        }
    }
    out
}

/// A line plot of (x, y) series as SVG text, with vertical dashed lines at the `marks`.
pub fn line_plot(title: &str, x_label: &str, y_label: &str, series: &[Line<'_>], marks: &[f64]) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (760, 300)).into_drawing_area();
        root.fill(&WHITE)?;
        let points = series.iter().flat_map(|(_, p, _)| p.iter());
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for &(x, y) in points {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
        if x1.is_nan() || x1 <= x0 {
            (x0, x1) = (0.0, 1.0);
        }
        let pad = if y1 > y0 { 0.05 * (y1 - y0) } else { 1.0 };
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))?;
        chart.configure_mesh().x_desc(x_label).y_desc(y_label).draw()?;
        for (name, points, colour) in series {
            let colour = *colour;
            let drawn = chart.draw_series(LineSeries::new(thinned(points, 1000), colour))?;
            if !name.is_empty() {
                drawn.label(*name).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour));
            }
        }
        for &x in marks.iter().filter(|x| (x0..=x1).contains(*x)) {
            let grey = RGBColor(150, 150, 150);
            chart.draw_series(DashedLineSeries::new([(x, y0 - pad), (x, y1 + pad)], 4, 4, grey.stroke_width(1)))?;
        }
        if series.iter().any(|(name, _, _)| !name.is_empty()) {
            chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
        }
        root.present()?;
    }
    Ok(svg)
}

/// Text as HTML.
pub fn escaped(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn section(record: &Record, verdict: &Assessment) -> Result<String> {
    let t = |k: usize| record.start + k as f64 * record.dt;
    let weighted = WB_ISO.apply(&record.values, record.dt);
    let history = line_plot(
        &format!("{}: vertical acceleration", record.name),
        "t [s]",
        "a [m/s²]",
        &[
            (
                "as recorded",
                record.values.iter().enumerate().map(|(k, v)| (t(k), *v)).collect(),
                RGBColor(120, 120, 200),
            ),
            ("Wb-weighted (ISO 2631-4)", weighted.iter().enumerate().map(|(k, v)| (t(k), *v)).collect(), RED),
        ],
        &[],
    )?;
    let spectrum = amplitude(&record.values, record.dt);
    let top = 40.0f64.min(0.5 / record.dt);
    let points: Vec<(f64, f64)> =
        spectrum.frequency.iter().zip(&spectrum.value).filter(|(f, _)| **f <= top).map(|(f, v)| (*f, *v)).collect();
    let peak = spectrum.peak_above(0.3).map_or(String::new(), |f| format!(", largest above 0.3 Hz at {f:.2} Hz"));
    let spectrum_svg = line_plot(
        &format!("amplitude spectrum (Hann){peak}"),
        "f [Hz]",
        "amplitude [m/s²]",
        &[("", points, BLUE)],
        &[],
    )?;
    let rows = [
        ("peak |a| (EN 1990 A2 b_v)", format!("{:.4} m/s²", verdict.peak), verdict.eurocode_level.to_string()),
        ("RMS", format!("{:.4} m/s²", verdict.rms), String::new()),
        ("Wb RMS (ISO 2631-4)", format!("{:.4} m/s²", verdict.wb_rms), verdict.iso2631_perception.to_string()),
        ("Wk RMS (ISO 2631-1)", format!("{:.4} m/s²", verdict.wk_rms), String::new()),
        ("VDV (Wb)", format!("{:.4} m/s^1.75", verdict.vdv), String::new()),
        ("MTVV (Wb, 1 s)", format!("{:.4} m/s²", verdict.mtvv), String::new()),
        (
            "crest factor (Wb)",
            format!("{:.2}", verdict.crest_factor),
            if verdict.crest_factor > 9.0 { "above 9: RMS alone understates".into() } else { String::new() },
        ),
        ("EN 12299 Wb RMS (provisional)", format!("{:.4} m/s²", verdict.en12299_wb_rms), String::new()),
        (
            "EN 12299 a_ZP95, N_MV,z = 6 a_ZP95",
            format!("{:.4} m/s², {:.2}", verdict.en12299_p95, verdict.en12299_n_mv),
            verdict.en12299_comfort.to_string(),
        ),
    ];
    let mut html = format!(
        "<h2>{}</h2>\n<table>\n<tr><th>measure</th><th>value</th><th>verdict</th></tr>\n",
        escaped(&record.name)
    );
    for (m, v, d) in rows {
        writeln!(html, "<tr><td>{m}</td><td>{v}</td><td>{d}</td></tr>")?;
    }
    let note = if record.resampled { " (uneven samples, resampled linearly)" } else { "" };
    writeln!(html, "</table>\n<p>{:.2} s sampled every {:.4} ms{note}.</p>", verdict.duration, record.dt * 1e3)?;
    Ok(format!("{html}{history}\n{spectrum_svg}\n"))
}

/// Writes `dir/index.html` for the records and their assessments, with the bridge's modes along the
/// track when the scenario is known; returns its path.
pub fn write(
    dir: &Path,
    sources: &[PathBuf],
    records: &[(Record, Assessment)],
    scenario: Option<&vbi_scenario::Scenario>,
) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let path = dir.join("index.html");
    let listed: Vec<String> = sources.iter().map(|p| escaped(&p.display().to_string())).collect();
    let mut html = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>vbi comfort</title>\n<style>body{{font-family:sans-serif;max-width:800px;margin:auto}}td,th{{padding:2px 8px;text-align:left}}</style></head><body>\n<h1>Passenger comfort</h1>\n<p>From {}. Verdicts: EN 1990 Annex A2 Table A2.9 for the peak body acceleration, ISO 2631-1 C.2.3 for the Wb RMS, EN 12299 Table 8 for the vertical mean comfort index (its Wb parameters could not be checked against the standard: provisional).</p>\n",
        listed.join(", ")
    );
    for (record, verdict) in records {
        html += &section(record, verdict)?;
    }
    if let Some(scenario) = scenario {
        html += &crate::mode_shapes::section(scenario)?;
    }
    html += "</body></html>\n";
    crate::outputs::write_whole(&path, html.as_bytes())?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::thinned;

    /// Thinning keeps every bucket's extremes: the largest and smallest values survive.
    #[test]
    fn thinning_keeps_the_peaks() {
        let points: Vec<(f64, f64)> = (0..10_000).map(|k| (k as f64, ((k * 7919) % 10_007) as f64)).collect();
        let thin = thinned(&points, 1000);
        assert!(thin.len() <= 2000);
        let top = |p: &[(f64, f64)]| p.iter().map(|q| q.1).fold(f64::MIN, f64::max);
        let bottom = |p: &[(f64, f64)]| p.iter().map(|q| q.1).fold(f64::MAX, f64::min);
        assert_eq!((top(&thin), bottom(&thin)), (top(&points), bottom(&points)));
        assert!(thin.windows(2).all(|w| w[0].0 < w[1].0), "in order");
        assert_eq!(thinned(&points[..50], 1000), points[..50].to_vec());
    }
}
