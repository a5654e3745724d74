//! `vbi profile SCENARIO [--seed N] [--from X0] [--to X1] [--dx DX] [--out FILE.csv]`: the rail a
//! scenario's `[track]` describes, as CSV `x,z` (m, upward positive), the same rail under every
//! contact (wheel defects, which ride with the wheels, are not in it).

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result, bail};
use vbi_scenario::Scenario;
use vbi_scenario::track::Rail;

/// The most rows a profile writes.
pub const MAX_ROWS: f64 = 1e7;

/// The options.
pub struct ProfileArgs<'a> {
    /// The scenario file.
    pub scenario: &'a Path,
    /// Another seed than the scenario's.
    pub seed: Option<u64>,
    /// From x, m (default: where the last contact starts, at the run-in's start).
    pub from: Option<f64>,
    /// To x, m (default: where the front is when the last contact leaves the bridge).
    pub to: Option<f64>,
    /// Spacing, m (default 0.05).
    pub dx: Option<f64>,
    /// The CSV (default: standard output).
    pub out: Option<&'a Path>,
}

/// The subcommand.
pub fn run(args: ProfileArgs<'_>) -> Result<()> {
    if let Some(out) = args.out {
        let read = Scenario::files_read_by(args.scenario);
        vbi::outputs::Outputs::new(&read.iter().map(|p| p.as_path()).collect::<Vec<_>>()).check("--out", out)?;
    }
    let mut scenario = Scenario::load(args.scenario)?;
    let origin = args.scenario.display();
    let Some(track) = scenario.track.as_mut() else {
        bail!("{origin} has no [track]: its rail is smooth (z = 0 everywhere)");
    };
    if let Some(seed) = args.seed {
        track.seed = seed;
    }
    let track = track.clone();
    if args.seed.is_some() {
        scenario.check(&format!("{origin} with --seed"))?;
    }
    let span = scenario.bridge.span().unwrap_or(0.0);
    let last = scenario.contact_offsets().into_iter().fold(0.0, f64::max);
    // The front starts a whole number of steps before x = 0; the last contact `last` behind it.
    let from = args.from.unwrap_or(scenario.start_time() * scenario.train.speed_ms() - last);
    let to = args.to.unwrap_or(span + last);
    let dx = args.dx.unwrap_or(0.05);
    if !(from.is_finite() && to.is_finite() && from < to) {
        bail!("--from {from} --to {to}: give finite positions, m, with from < to");
    }
    if !(dx.is_finite() && dx > 0.0) {
        bail!("--dx {dx}: give a spacing > 0, m");
    }
    let rows = ((to - from) / dx).floor() + 1.0;
    if rows > MAX_ROWS {
        bail!("{rows:e} rows from {from} m to {to} m every {dx} m: at most {MAX_ROWS:e}; give a larger --dx");
    }
    let rail = Rail::new(&track, span).map_err(anyhow::Error::msg)?;
    let mut text = String::with_capacity(rows as usize * 32);
    text.push_str("x,z\n");
    for k in 0..rows as usize {
        let x = from + k as f64 * dx;
        text.push_str(&format!("{x:?},{:?}\n", rail.at(x)[0]));
    }
    match args.out {
        Some(out) => vbi::outputs::write_whole(out, text.as_bytes()),
        None => {
            let mut stdout = std::io::stdout().lock();
            stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()).context("cannot write to standard output")
        }
    }
}
