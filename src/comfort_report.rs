//! The comfort report: one HTML page that opens with a summary (every body point's peak, Wb RMS
//! and verdicts, the governing one marked, and the bridge's own response), then per record its
//! measures and verdicts, the time history (as recorded and Wb-weighted) and its amplitude spectrum
//! up to where its energy lies, as inline SVG drawn by plotters (its SVG backend only: text is left
//! to the browser's fonts).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plotters::prelude::*;
use vbi_comfort::Assessment;

pub use crate::plot::{Line, escaped, line_plot};
use vbi_comfort::spectrum::amplitude;
use vbi_comfort::weighting::WB_ISO;

use crate::accelerations::Record;
use crate::bridge_response::{BridgePeak, DECK_ACCELERATION_BALLASTED, DECK_ACCELERATION_DIRECT};

/// The share of a spectrum's energy (the sum of its squared amplitudes) below the plot's top.
const ENERGY_SHOWN: f64 = 0.995;

/// The top of a spectrum's frequency axis, Hz: a round number above the frequency below which
/// [`ENERGY_SHOWN`] of the energy lies, at least 2 Hz and at most `nyquist`.
pub fn spectrum_top(frequency: &[f64], amplitude: &[f64], nyquist: f64) -> f64 {
    let total: f64 = amplitude.iter().map(|a| a * a).sum();
    let mut cumulative = 0.0;
    let mut reach = nyquist;
    for (f, a) in frequency.iter().zip(amplitude) {
        cumulative += a * a;
        if cumulative >= ENERGY_SHOWN * total {
            reach = *f;
            break;
        }
    }
    let round = [2.0, 3.0, 5.0, 8.0, 10.0, 15.0, 20.0, 30.0, 40.0, 50.0, 80.0, 100.0];
    let top = round.iter().copied().find(|r| *r >= 1.25 * reach).unwrap_or(nyquist);
    if total > 0.0 { top.min(nyquist) } else { nyquist.min(40.0) }
}

/// The summary: one row per body point, the governing one (largest peak, EN 1990 A2's measure)
/// marked, and the bridge's own response per source.
fn summary(records: &[(Record, Assessment)], bridge: &[(String, Vec<BridgePeak>)]) -> Result<String> {
    let worst_peak = records.iter().enumerate().max_by(|a, b| a.1.1.peak.total_cmp(&b.1.1.peak)).map(|(k, _)| k);
    let worst_wb = records.iter().enumerate().max_by(|a, b| a.1.1.wb_rms.total_cmp(&b.1.1.wb_rms)).map(|(k, _)| k);
    let mut html = String::from(
        "<h2>Summary</h2>\n<table>\n<tr><th>body point</th><th>peak |a|</th><th>Wb RMS</th><th>EN 1990 A2</th><th>ISO 2631-1</th><th>EN 12299</th><th>governs</th></tr>\n",
    );
    for (k, (record, a)) in records.iter().enumerate() {
        let governs: Vec<&str> = [(worst_peak, "EN 1990 A2 (peak)"), (worst_wb, "ISO 2631-1 (Wb RMS)")]
            .into_iter()
            .filter(|(w, _)| *w == Some(k))
            .map(|(_, what)| what)
            .collect();
        let (open, close) = if governs.is_empty() { ("", "") } else { ("<b>", "</b>") };
        writeln!(
            html,
            "<tr><td>{open}<a href=\"#record-{k}\">{}</a>{close}</td><td>{open}{:.3} m/s²{close}</td><td>{:.3} m/s²</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escaped(&record.name),
            a.peak,
            a.wb_rms,
            a.eurocode_level,
            a.iso2631_perception,
            a.en12299_comfort,
            if governs.is_empty() { String::new() } else { format!("★ {}", governs.join(", ")) }
        )?;
    }
    html += "</table>\n<p>★ marks the body point whose value sets the verdict: the largest peak for EN 1990 A2 Table A2.9, the largest Wb RMS for ISO 2631-1 C.2.3.</p>\n";
    let shown: Vec<&(String, Vec<BridgePeak>)> = bridge.iter().filter(|(_, peaks)| !peaks.is_empty()).collect();
    if !shown.is_empty() {
        html += "<h3>The bridge</h3>\n<table>\n<tr><th>results</th><th>column</th><th>peak</th><th>at t</th><th>EN 1990 A2.4.4.2.1</th></tr>\n";
        for (source, peaks) in shown {
            for p in peaks {
                let (unit, check) = if p.name.ends_with(".a") {
                    let a = p.value.abs();
                    let verdict = if a <= DECK_ACCELERATION_BALLASTED {
                        format!("within {DECK_ACCELERATION_BALLASTED} m/s² (ballasted track)")
                    } else if a <= DECK_ACCELERATION_DIRECT {
                        format!(
                            "above {DECK_ACCELERATION_BALLASTED} m/s² (ballasted), within {DECK_ACCELERATION_DIRECT} (direct fastening)"
                        )
                    } else {
                        format!("above {DECK_ACCELERATION_DIRECT} m/s²")
                    };
                    ("m/s²", verdict)
                } else {
                    ("m", String::new())
                };
                writeln!(
                    html,
                    "<tr><td>{}</td><td>{}</td><td>{:.4e} {unit}</td><td>{:.3} s</td><td>{check}</td></tr>",
                    escaped(source),
                    escaped(&p.name),
                    p.value,
                    p.time
                )?;
            }
        }
        html += "</table>\n<p>The deck-acceleration limits of EN 1990 A2.4.4.2.1(4)P hold for frequencies up to the larger of 30 Hz, 1.5 f₁ and f₃; a run's modes above its cut-off are not in these peaks.</p>\n";
    }
    Ok(html)
}

fn section(index: usize, record: &Record, verdict: &Assessment) -> Result<String> {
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
    let top = spectrum_top(&spectrum.frequency, &spectrum.value, 0.5 / record.dt);
    let points: Vec<(f64, f64)> =
        spectrum.frequency.iter().zip(&spectrum.value).filter(|(f, _)| **f <= top).map(|(f, v)| (*f, *v)).collect();
    let peak = spectrum.peak_above(0.3).map_or(String::new(), |f| format!(", largest above 0.3 Hz at {f:.2} Hz"));
    let spectrum_svg = line_plot(
        &format!("amplitude spectrum (Hann){peak}; {:.1} % of its energy below {top} Hz", 100.0 * ENERGY_SHOWN),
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
        "<h2 id=\"record-{index}\">{}</h2>\n<table>\n<tr><th>measure</th><th>value</th><th>verdict</th></tr>\n",
        escaped(&record.name)
    );
    for (m, v, d) in rows {
        writeln!(html, "<tr><td>{m}</td><td>{v}</td><td>{d}</td></tr>")?;
    }
    let note = if record.resampled { " (uneven samples, resampled linearly)" } else { "" };
    writeln!(html, "</table>\n<p>{:.2} s sampled every {:.4} ms{note}.</p>", verdict.duration, record.dt * 1e3)?;
    Ok(format!("{html}{history}\n{spectrum_svg}\n"))
}

/// Writes `dir/index.html` for the records and their assessments, with the bridge's peaks per
/// source (`bridge`, by the sources' names) and its modes along the track when the scenario is
/// known; returns its path.
pub fn write(
    dir: &Path,
    sources: &[PathBuf],
    records: &[(Record, Assessment)],
    bridge: &[(String, Vec<BridgePeak>)],
    scenario: Option<&vbi_scenario::Scenario>,
) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let path = dir.join("index.html");
    let listed: Vec<String> = sources.iter().map(|p| escaped(&p.display().to_string())).collect();
    let mut html = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>vbi comfort</title>\n<style>body{{font-family:sans-serif;max-width:800px;margin:auto}}td,th{{padding:2px 8px;text-align:left}}</style></head><body>\n<h1>Passenger comfort</h1>\n<p>From {}. Verdicts: EN 1990 Annex A2 Table A2.9 for the peak body acceleration, ISO 2631-1 C.2.3 for the Wb RMS, EN 12299 Table 8 for the vertical mean comfort index (its Wb parameters could not be checked against the standard: provisional).</p>\n",
        listed.join(", ")
    );
    html += &summary(records, bridge)?;
    for (k, (record, verdict)) in records.iter().enumerate() {
        html += &section(k, record, verdict)?;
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
    use super::spectrum_top;
    use crate::plot::thinned;

    /// A 2 Hz sine's spectrum is drawn to 3 Hz, not to the Nyquist frequency; a sum of a 2 Hz and a
    /// 30 Hz sine of equal amplitude to 40 Hz; silence to 40 Hz or the Nyquist frequency.
    #[test]
    fn the_spectrum_axis_ends_where_the_energy_does() {
        let dt = 1e-3;
        let signal = |f: &dyn Fn(f64) -> f64| (0..20_000).map(|k| f(k as f64 * dt)).collect::<Vec<f64>>();
        let tau = 2.0 * std::f64::consts::PI;
        let low = signal(&|t| (tau * 2.0 * t).sin());
        let s = vbi_comfort::spectrum::amplitude(&low, dt);
        assert_eq!(spectrum_top(&s.frequency, &s.value, 500.0), 3.0);
        let both = signal(&|t| (tau * 2.0 * t).sin() + (tau * 30.0 * t).sin());
        let s = vbi_comfort::spectrum::amplitude(&both, dt);
        assert_eq!(spectrum_top(&s.frequency, &s.value, 500.0), 40.0);
        let silent = vec![0.0; 1000];
        let s = vbi_comfort::spectrum::amplitude(&silent, dt);
        assert_eq!(spectrum_top(&s.frequency, &s.value, 500.0), 40.0);
        assert_eq!(spectrum_top(&s.frequency, &s.value, 25.0), 25.0);
    }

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
