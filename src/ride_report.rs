//! The page of `vbi ride`: the calibration on the ordinary track, then the model against each
//! measured trip over the bridge (Wb RMS, peaks, the Wb variance per band, the spectra's peaks,
//! the verdicts), with the time histories and spectra as SVG.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plotters::style::{RED, RGBColor};
use vbi_comfort::scales::{eurocode_level, iso2631_perception};
use vbi_comfort::spectrum::amplitude;
use vbi_comfort::weighting::WB_ISO;

use crate::accelerations::Record;
use crate::plot::{escaped, line_plot};
use crate::ride::{BANDS, Calibration, Prediction, Ride};

fn shares(ride: &Ride) -> String {
    ride.shares().iter().map(|s| format!("{:.0} %", 100.0 * s)).collect::<Vec<_>>().join(" / ")
}

fn peaks(p: &[f64]) -> String {
    p.iter().map(|f| format!("{f:.2}")).collect::<Vec<_>>().join(", ")
}

fn band_names() -> String {
    BANDS.iter().map(|(a, b)| format!("{a}–{b} Hz")).collect::<Vec<_>>().join(" / ")
}

/// The calibration as HTML.
pub fn calibration_html(c: &Calibration) -> Result<String> {
    let mut html = String::from(
        "<h2>Calibration on the ordinary track</h2>\n<table>\n<tr><th>record</th><th>Wb RMS</th><th>shares of the Wb variance</th><th>spectral peaks, Hz</th></tr>\n",
    );
    for r in &c.records {
        writeln!(
            html,
            "<tr><td>{}</td><td>{:.4} m/s²</td><td>{}</td><td>{}</td></tr>",
            escaped(&r.name),
            r.wb_rms,
            shares(r),
            peaks(&r.peaks)
        )?;
    }
    writeln!(
        html,
        "</table>\n<p>Bands: {}. Each shape rides the approach track for {:.0} s per seed (seeds {:?}) at scale 1:</p>\n<table><tr><th>shape</th><th>RMS of the four bands at scale 1</th><th>shares</th><th>distance of the shares</th></tr>",
        band_names(),
        c.seconds,
        c.seeds
    )?;
    for (name, bands, distance) in &c.shapes {
        let total: f64 = bands.iter().sum();
        let s: Vec<String> = bands.iter().map(|b| format!("{:.0} %", 100.0 * b / total)).collect();
        writeln!(
            html,
            "<tr><td>{name}</td><td>{:.4} m/s²</td><td>{}</td><td>{distance:.4}</td></tr>",
            total.sqrt(),
            s.join(" / ")
        )?;
    }
    html += "</table>\n";
    for (name, scale, why) in &c.rejected {
        writeln!(
            html,
            "<p>Refused: {name} at scale {scale:.4}: it lifts a wheel off the rail ({}).</p>",
            escaped(why)
        )?;
    }
    writeln!(
        html,
        "<p>Kept: <b>{}</b> at scale <b>{:.4}</b> (its amplitudes; the variance goes with the square).</p>",
        c.spectrum, c.scale
    )?;
    Ok(html)
}

fn history_plot(title: &str, start: f64, dt: f64, values: &[f64]) -> Result<String> {
    let weighted = WB_ISO.apply(values, dt);
    let t = |k: usize| start + k as f64 * dt;
    line_plot(
        title,
        "t [s]",
        "a [m/s²]",
        &[
            ("as recorded", values.iter().enumerate().map(|(k, v)| (t(k), *v)).collect(), RGBColor(120, 120, 200)),
            ("Wb-weighted", weighted.iter().enumerate().map(|(k, v)| (t(k), *v)).collect(), RED),
        ],
        &[],
    )
}

/// The prediction as HTML, with the records' plots.
pub fn prediction_html(p: &Prediction, records: &[Record]) -> Result<String> {
    let mut html = format!(
        "<h2>Prediction over the bridge</h2>\n<p>The device's window: t = {:.2} to {:.2} s, {} seeds. Model Wb RMS: mean {:.4}, 5 % {:.4}, median {:.4}, 95 % {:.4} m/s²; peak: mean {:.3}, 5 % {:.3}, 95 % {:.3} m/s². Measured trips' mean Wb RMS {:.4} m/s²: the model's mean is {:+.0} % off; {} of {} trips lie in its 5–95 % band. Its spectrum's largest peaks: {} Hz.</p>\n",
        p.window.0,
        p.window.1,
        p.seeds.len(),
        p.wb_rms[0],
        p.wb_rms[1],
        p.wb_rms[2],
        p.wb_rms[3],
        p.peak[0],
        p.peak[1],
        p.peak[3],
        p.measured_wb_rms,
        100.0 * (p.wb_rms[0] / p.measured_wb_rms - 1.0),
        p.within_band,
        p.trips.len(),
        peaks(&p.spectrum_peaks)
    );
    writeln!(
        html,
        "<table>\n<tr><th>trip</th><th>Wb RMS</th><th>peak</th><th>shares ({})</th><th>spectral peaks, Hz</th><th>EN 1990 A2 / ISO 2631-1</th></tr>",
        band_names()
    )?;
    let model_shares = {
        let mut b = [0.0; 4];
        for r in &p.seeds {
            b.iter_mut().zip(&r.band_variance).for_each(|(a, v)| *a += v);
        }
        Ride {
            name: "model".into(),
            duration: 0.0,
            peak: p.peak[0],
            wb_rms: p.wb_rms[0],
            band_variance: b,
            peaks: p.spectrum_peaks.clone(),
        }
    };
    for r in p.trips.iter().chain(std::iter::once(&model_shares)) {
        writeln!(
            html,
            "<tr><td>{}</td><td>{:.4} m/s²</td><td>{:.3} m/s²</td><td>{}</td><td>{}</td><td>{} / {}</td></tr>",
            escaped(&r.name),
            r.wb_rms,
            r.peak,
            shares(r),
            peaks(&r.peaks),
            eurocode_level(r.peak),
            iso2631_perception(r.wb_rms)
        )?;
    }
    html += "</table>\n";
    let model_spectrum: Vec<(f64, f64)> = p.spectrum.iter().copied().filter(|(f, _)| *f <= 10.0).collect();
    let mut lines = vec![("model, mean over the seeds", model_spectrum, RED)];
    for r in records {
        let s = amplitude(&r.values, r.dt);
        let points = s.frequency.iter().zip(&s.value).filter(|(f, _)| **f <= 10.0).map(|(f, v)| (*f, *v)).collect();
        lines.push(("", points, RGBColor(150, 150, 210)));
    }
    html += &line_plot(
        "amplitude spectra: the model (red) and the eight trips (blue)",
        "f [Hz]",
        "amplitude [m/s²]",
        &lines,
        &[],
    )?;
    html += &history_plot("the model, first seed, in the window", p.example.0, p.example.1, &p.example.2)?;
    for r in records {
        html += &history_plot(&format!("measured: {}", r.name), r.start, r.dt, &r.values)?;
    }
    Ok(html)
}

/// Writes `dir/index.html`; returns its path.
pub fn write(
    dir: &Path,
    scenario: &Path,
    calibration: &Calibration,
    prediction: &Prediction,
    records: &[Record],
) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let path = dir.join("index.html");
    let mut html = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>vbi ride</title>\n<style>body{{font-family:sans-serif;max-width:900px;margin:auto}}td,th{{padding:2px 8px;text-align:left}}</style></head><body>\n<h1>The model against the measured rides</h1>\n<p>{}: the irregularity calibrated on the ordinary-track records only, then the rides over the Kuilenburgse spoorbrug predicted (thesis ch. 4, App. O: a tablet on the vestibule floor of the last coach, about 125 km/h).</p>\n",
        escaped(&scenario.display().to_string())
    );
    html += &calibration_html(calibration)?;
    html += &prediction_html(prediction, records)?;
    if let Ok(s) = vbi_scenario::Scenario::load(scenario) {
        html += &crate::mode_shapes::section(&s)?;
    }
    html += "</body></html>\n";
    crate::outputs::write_whole(&path, html.as_bytes())?;
    Ok(path)
}
