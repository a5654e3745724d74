//! The bridge's modes along the track as an HTML section with inline SVG: the lowest few mode
//! shapes φ_n(x) on the track line, each scaled to its largest |φ|, as the Bridge FMU keeps them
//! (the beam's sines, a finite-element or imported track's Hermite cubics), and a table of the
//! kept modes' frequencies.

use std::fmt::Write as _;

use anyhow::Result;
use vbi_scenario::Scenario;

use vbi_verification::plot::COLOURS;

use crate::plot::{escaped, line_plot};

/// The most modes drawn (a colour each).
pub const DRAWN: usize = COLOURS.len();

/// Points drawn along the track per mode.
const SAMPLES: usize = 600;

/// The section: the kept modes' count and frequency range, the lowest [`DRAWN`] shapes as SVG.
pub fn section(scenario: &Scenario) -> Result<String> {
    let bridge = vbi_bridge_model::BridgeFmu::modal_bridge(scenario).map_err(anyhow::Error::msg)?;
    let track = bridge.as_track_modes((16 * bridge.modes()).max(100)).map_err(anyhow::Error::msg)?;
    let span = track.span();
    let drawn = track.modes().min(DRAWN);
    let mut lines: Vec<Vec<(f64, f64)>> = vec![Vec::with_capacity(SAMPLES + 1); drawn];
    for k in 0..=SAMPLES {
        let x = span * k as f64 / SAMPLES as f64;
        track.for_each(x, |n, phi, _, _| {
            if n < drawn {
                lines[n].push((x, phi));
            }
        });
    }
    let hz = |n: usize| track.omega(n) / std::f64::consts::TAU;
    let names: Vec<String> = (0..drawn).map(|n| format!("mode {}, {:.3} Hz", n + 1, hz(n))).collect();
    let series: Vec<_> = lines
        .into_iter()
        .enumerate()
        .map(|(n, points)| {
            let top = points.iter().fold(0.0f64, |m, p| m.max(p.1.abs()));
            let scaled = points.into_iter().map(|(x, y)| (x, if top > 0.0 { y / top } else { 0.0 })).collect();
            (names[n].as_str(), scaled, COLOURS[n])
        })
        .collect();
    let svg = line_plot(
        "the lowest modes along the track, each scaled to its largest |φ|",
        "x (m)",
        "φ / max |φ|",
        &series,
        &[],
    )?;
    let mut html = String::from("<h2>The bridge's modes along the track</h2>\n");
    writeln!(
        html,
        "<p>{} bridge, {:.2} m of track: {} modes kept, {:.3} to {:.3} Hz (the Bridge FMU's; those moving the track by under 1e-3 of the most are left out of a finite-element bridge).</p>",
        escaped(&format!("{:?}", scenario.bridge.model).to_lowercase()),
        span,
        track.modes(),
        hz(0),
        hz(track.modes() - 1)
    )?;
    html += &svg;
    html += "\n";
    Ok(html)
}
