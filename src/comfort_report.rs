//! The comfort report: one HTML page with, per record, its measures and verdicts, the time history
//! (as recorded and Wb-weighted) and its amplitude spectrum, as inline SVG drawn by plotters (its
//! SVG backend only: text is left to the browser's fonts).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plotters::prelude::*;
use vbi_comfort::Assessment;

pub use crate::plot::{Line, escaped, line_plot};
use vbi_comfort::spectrum::amplitude;
use vbi_comfort::weighting::WB_ISO;

use crate::accelerations::Record;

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
    use crate::plot::thinned;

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
