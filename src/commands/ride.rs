//! `vbi ride SCENARIO [--measurements DIR] [--seeds A:B] [--out DIR] [--json]`: the model against
//! the measured rides ([`vbi::ride`]): calibrate on the ordinary track, predict the bridge trips,
//! write the page.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use vbi::ride::{calibrate, predict};
use vbi_scenario::Scenario;

/// Where the thesis author's measurements are: `measurements/` of the reference data
/// (`$VBI_SHARED/reference-data/komen2016`, else `shared/` beside the source tree), as the
/// verification report finds them.
pub fn default_measurements() -> PathBuf {
    match vbi_verification::komen2016::data_folder() {
        Ok(folder) => folder.join("measurements"),
        Err(_) => Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/reference-data/komen2016/measurements"),
    }
}

/// The options.
pub struct RideArgs<'a> {
    /// The scenario (its train, speed, bridge and `[track]`).
    pub scenario: &'a Path,
    /// The measurements' folder.
    pub measurements: &'a Path,
    /// Seeds of the prediction, A:B.
    pub seeds: &'a str,
    /// Folder of the page and the JSON.
    pub out: &'a Path,
    /// Print JSON instead of the summary.
    pub json: bool,
}

/// The subcommand.
pub fn run(args: RideArgs<'_>) -> Result<()> {
    let read = Scenario::files_read_by(args.scenario);
    let read: Vec<&std::path::Path> = read.iter().map(|p| p.as_path()).collect();
    vbi::outputs::Outputs::new(&read).check_folder("--out", args.out, &["index.html", "ride.json"])?;
    let scenario = Scenario::load(args.scenario)?;
    vbi::ride::check(&scenario, args.measurements).with_context(|| args.scenario.display().to_string())?;
    let Some(track) = &scenario.track else { bail!("{} has no [track] to calibrate", args.scenario.display()) };
    let seeds: Vec<u64> = vbi::sweep::seeds(args.seeds)?.into_iter().map(|s| s as u64).collect();
    let calibration = calibrate(&scenario, args.measurements)?;
    let (prediction, records) = predict(&scenario, args.measurements, &seeds)?;
    std::fs::create_dir_all(args.out).with_context(|| format!("cannot create {}", args.out.display()))?;
    let json = serde_json::to_string_pretty(&serde_json::json!({
        "scenario": args.scenario.display().to_string(),
        "scenario_irregularity": String::from(track.irregularity),
        "scenario_scale": track.scale,
        "calibration": calibration,
        "prediction": prediction,
    }))?;
    std::fs::write(args.out.join("ride.json"), &json)
        .with_context(|| format!("cannot write {}", args.out.display()))?;
    let page = vbi::ride_report::write(args.out, args.scenario, &calibration, &prediction, &records)?;
    if args.json {
        println!("{json}");
        return Ok(());
    }
    println!(
        "calibration on {}: kept {} at scale {:.4} (the scenario: {} at {:.4})",
        vbi::ride::ORDINARY.join(", "),
        calibration.spectrum,
        calibration.scale,
        String::from(track.irregularity),
        track.scale
    );
    let p = &prediction;
    println!(
        "over the bridge, {} seeds: model Wb RMS mean {:.4} (5 % {:.4}, 95 % {:.4}) m/s², measured mean {:.4} m/s² ({:+.0} %); {} of 8 trips in the 5–95 % band",
        p.seeds.len(),
        p.wb_rms[0],
        p.wb_rms[1],
        p.wb_rms[3],
        p.measured_wb_rms,
        100.0 * (p.wb_rms[0] / p.measured_wb_rms - 1.0),
        p.within_band
    );
    println!("wrote {} and {}", page.display(), args.out.join("ride.json").display());
    Ok(())
}
