//! The model against the measured rides (thesis ch. 4, App. O): the in-train records of the
//! Kuilenburgse spoorbrug's eight trips, the irregularity calibrated on the ordinary-track records
//! only, and the rides over the bridge predicted with it, seed by seed.
//!
//! Calibration: for each spectrum shape (the German spectra, the FRA classes, ISO 8608: within a
//! family the classes differ by a factor only), the device's ride on the approach track (rigid, far
//! from the bridge) over several seeds gives its Wb-weighted variance per band; the shape whose band
//! shares lie nearest the ordinary-track records' mean shares (least squares) is kept, and its scale
//! is the one that gives their mean Wb variance, unless at that scale it lifts a wheel off the rail
//! (the next nearest is then taken). Nothing of a bridge trip enters it.

use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::Serialize;
use vbi_comfort::spectrum::{amplitude, welch};
use vbi_comfort::weighting::WB_ISO;
use vbi_cosim::observer::{Column, Recorder};
use vbi_scenario::track::{Irregularity, Spectrum};
use vbi_scenario::{Scenario, TrainModel};

use crate::accelerations::{Record, read};
use crate::coupled::{ScenarioFmus, scheme_of};

/// The bands of the Wb-weighted variance, Hz (the and EN 12299's octave pairs).
pub const BANDS: [(f64, f64); 4] = [(0.5, 2.0), (2.0, 4.0), (4.0, 8.0), (8.0, 16.0)];

/// The ordinary-track records (calibration) and the bridge records (prediction), relative to the
/// measurements' folder.
pub const ORDINARY: [&str; 2] = ["trip_2_alt/full.txt", "trip_4_alt/full.txt"];

/// One spectrum per shape the calibration tries: within a family the classes differ by a factor.
pub const SHAPES: [Spectrum; 3] = [Spectrum::GermanHigh, Spectrum::Fra(6), Spectrum::Iso8608(0)];

/// What one acceleration record shows.
#[derive(Clone, Debug, Serialize)]
pub struct Ride {
    /// The record's name.
    pub name: String,
    /// Seconds.
    pub duration: f64,
    /// Peak |a|, m/s².
    pub peak: f64,
    /// Wb RMS, m/s².
    pub wb_rms: f64,
    /// The Wb-weighted variance per band of [`BANDS`], m²/s⁴ (Welch, 8-s Hann segments).
    pub band_variance: [f64; 4],
    /// The three largest peaks of the amplitude spectrum between 0.5 and 20 Hz, Hz, largest first.
    pub peaks: Vec<f64>,
}

impl Ride {
    /// The measures of an even record.
    pub fn of(name: &str, values: &[f64], dt: f64) -> Result<Ride> {
        let verdict = vbi_comfort::assess(values, dt).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
        let weighted = WB_ISO.apply(values, dt);
        let psd = welch(&weighted, dt, ((8.0 / dt) as usize).min(values.len()));
        let df = psd.frequency.get(1).copied().unwrap_or(1.0);
        let band_variance = BANDS.map(|(lo, hi)| {
            psd.frequency.iter().zip(&psd.value).filter(|(f, _)| **f >= lo && **f < hi).map(|(_, p)| p * df).sum()
        });
        Ok(Ride {
            name: name.to_string(),
            duration: verdict.duration,
            peak: verdict.peak,
            wb_rms: verdict.wb_rms,
            band_variance,
            peaks: spectrum_peaks(values, dt, 3),
        })
    }

    /// The shares of the Wb variance per band (of the four bands' sum).
    pub fn shares(&self) -> [f64; 4] {
        let total: f64 = self.band_variance.iter().sum::<f64>().max(f64::MIN_POSITIVE);
        self.band_variance.map(|v| v / total)
    }
}

/// The `count` largest local maxima of the amplitude spectrum between 0.5 and 20 Hz, Hz.
pub fn spectrum_peaks(values: &[f64], dt: f64, count: usize) -> Vec<f64> {
    let s = amplitude(values, dt);
    let points: Vec<(f64, f64)> = s.frequency.into_iter().zip(s.value).collect();
    largest_maxima(&points, count)
}

/// The frequencies of the `count` largest local maxima of a spectrum (Hz, value) between 0.5 and
/// 20 Hz, largest first.
fn largest_maxima(points: &[(f64, f64)], count: usize) -> Vec<f64> {
    let mut maxima: Vec<(f64, f64)> = (1..points.len().saturating_sub(1))
        .filter(|&k| points[k].0 >= 0.5 && points[k].0 <= 20.0)
        .filter(|&k| points[k].1 > points[k - 1].1 && points[k].1 >= points[k + 1].1)
        .map(|k| points[k])
        .collect();
    maxima.sort_by(|a, b| b.1.total_cmp(&a.1));
    maxima.into_iter().take(count).map(|(f, _)| f).collect()
}

/// The shortest record the comparison takes, s (its spectra resolve 0.2 Hz; its Welch segments are
/// 8 s).
pub const MIN_RECORD: f64 = 5.0;

/// The records `vbi ride` reads, relative to the measurements' folder: the ordinary track's, then
/// the eight bridge trips'.
pub fn record_names() -> Vec<String> {
    ORDINARY.iter().map(|s| s.to_string()).chain((1..=8).map(|k| format!("bridge/trip_{k}.txt"))).collect()
}

/// Checks before anything runs: the scenario is the Kuilenburgse spoorbrug's (the records are of
/// that bridge) with a `[track]`, and every record is there.
pub fn check(scenario: &Scenario, measurements: &Path) -> Result<()> {
    if !matches!(scenario.bridge.model, vbi_scenario::BridgeModel::Arch2d | vbi_scenario::BridgeModel::Arch3d) {
        bail!("the measured rides are over the Kuilenburgse spoorbrug: give bridge.model = \"arch2d\" or \"arch3d\"");
    }
    if scenario.track.is_none() {
        bail!("the scenario has no [track]: the calibration sets its rail");
    }
    if let Some(missing) = record_names().iter().find(|r| !measurements.join(r).is_file()) {
        bail!(
            "{}: no {missing} there (the thesis author's records: trip_2_alt/, trip_4_alt/, bridge/)",
            measurements.display()
        );
    }
    Ok(())
}

/// A measured record's ride.
pub fn measured(path: &Path, name: &str) -> Result<(Record, Ride)> {
    let record = read(path, &[])?.into_iter().next().context("a measurement has one signal")?;
    let duration = record.dt * record.values.len().saturating_sub(1) as f64;
    if duration < MIN_RECORD {
        bail!("{}: {duration:.2} s of record, less than the {MIN_RECORD} s a comparison needs", path.display());
    }
    let ride = Ride::of(name, &record.values, record.dt)?;
    Ok((record, ride))
}

/// The body columns of the measuring device, the vestibule above the last coach's rear bogie: the
/// body above that bogie (one contact per bogie), or above its two axles, averaged (`coach-axles`:
/// the bogie's centre).
pub fn device_columns(scenario: &Scenario) -> Vec<String> {
    let n = scenario.contact_count();
    if scenario.train.model == TrainModel::CoachAxles {
        vec![format!("vehicle.body[{}].a", n - 1), format!("vehicle.body[{n}].a")]
    } else {
        vec![format!("vehicle.body[{n}].a")]
    }
}

/// Where the device is behind the train's first contact, m.
pub fn device_offset(scenario: &Scenario) -> f64 {
    let offsets = scenario.contact_offsets();
    let n = offsets.len();
    if scenario.train.model == TrainModel::CoachAxles {
        0.5 * (offsets[n - 2] + offsets[n - 1])
    } else {
        offsets[n - 1]
    }
}

/// The device's acceleration through a run of `scenario` on `fmus` (of its structure), from the
/// run's start: (t₀, dt, samples).
pub fn device_history(fmus: &ScenarioFmus, scenario: &Scenario) -> Result<(f64, f64, Vec<f64>)> {
    let mut sim = fmus.system_for(scenario, false)?;
    let names = device_columns(scenario);
    let columns = names.iter().map(|n| Column::of(&sim, n)).collect::<vbi_cosim::Result<Vec<_>>>()?;
    let mut recorder = Recorder::in_memory(columns, 1);
    let mut range = fmus.range_guard(&sim)?;
    let mut scheme = scheme_of(&scenario.run, sim.names())?;
    let (h, lead) = (scenario.run.step, scenario.lead_in_steps());
    let observers: &mut [&mut dyn vbi_cosim::observer::Observer] = &mut [&mut recorder, &mut range];
    vbi_cosim::simulate_from(&mut sim, scheme.as_mut(), h, lead, scenario.end_time(), observers, |_, _| {})?;
    let parts: Vec<Vec<f64>> = names.iter().map(|n| recorder.column(n).unwrap_or_default()).collect();
    let count = parts[0].len();
    let mean: Vec<f64> = (0..count).map(|k| parts.iter().map(|p| p[k]).sum::<f64>() / parts.len() as f64).collect();
    if let Some(k) = mean.iter().position(|v| !v.is_finite()) {
        bail!("the device's acceleration is not finite at sample {k}");
    }
    Ok((scenario.start_time(), h, mean))
}

/// The samples of a history between two times.
fn window(history: &(f64, f64, Vec<f64>), from: f64, to: f64) -> Vec<f64> {
    let (t0, dt, values) = history;
    let first = ((from - t0) / dt).ceil().max(0.0) as usize;
    let last = (((to - t0) / dt).floor() as usize + 1).min(values.len());
    values[first.min(last)..last].to_vec()
}

/// The calibration's outcome.
#[derive(Clone, Debug, Serialize)]
pub struct Calibration {
    /// The measured ordinary-track records.
    pub records: Vec<Ride>,
    /// Their mean Wb variance per band, m²/s⁴.
    pub target_band_variance: [f64; 4],
    /// Per shape tried: its name, the device's band variances at scale 1 (mean over the seeds), the
    /// squared distance of its shares to the records' shares.
    pub shapes: Vec<(String, [f64; 4], f64)>,
    /// The shapes refused, nearest first: at the scale that fits they lift a wheel off the rail
    /// (name, scale, the run's error).
    pub rejected: Vec<(String, f64, String)>,
    /// The shape kept: the nearest that keeps every wheel on the rail.
    pub spectrum: String,
    /// The scale that gives the records' mean Wb variance.
    pub scale: f64,
    /// The seeds and the seconds of approach-track ride per seed.
    pub seeds: Vec<u64>,
    /// Seconds of ride per seed.
    pub seconds: f64,
}

/// The seeds the calibration rides (apart from a prediction's).
pub const CALIBRATION_SEEDS: [u64; 4] = [1001, 1002, 1003, 1004];

/// Approach track the calibration rides before its window, m (the start dies away over it).
const SETTLING: f64 = 300.0;

/// The length of the calibration's window of ride, m.
const CALIBRATION_RIDE: f64 = 3000.0;

/// Calibrates the `[track]` of `scenario` on the ordinary-track records in `measurements`.
pub fn calibrate(scenario: &Scenario, measurements: &Path) -> Result<Calibration> {
    let records = ORDINARY
        .iter()
        .map(|r| measured(&measurements.join(r), r).map(|(_, ride)| ride))
        .collect::<Result<Vec<_>>>()?;
    let mean_bands = |rides: &[[f64; 4]]| -> [f64; 4] {
        let mut m = [0.0; 4];
        for r in rides {
            m.iter_mut().zip(r).for_each(|(a, b)| *a += b / rides.len() as f64);
        }
        m
    };
    let target_band_variance = mean_bands(&records.iter().map(|r| r.band_variance).collect::<Vec<_>>());
    let target_variance = records.iter().map(|r| r.wb_rms.powi(2)).sum::<f64>() / records.len() as f64;
    let shares = |b: &[f64; 4]| {
        let t: f64 = b.iter().sum();
        b.map(|v| v / t)
    };
    let target_shares = shares(&target_band_variance);
    let speed = scenario.train.speed_ms();
    let seconds = CALIBRATION_RIDE / speed;
    let mut shapes = Vec::new();
    let mut candidates = Vec::new();
    for shape in SHAPES {
        let mut ride = scenario.clone();
        let track = ride.track.get_or_insert_with(|| toml::from_str("").expect("an empty [track]"));
        (track.irregularity, track.scale, track.transition) = (Irregularity::Random(shape), 1.0, vec![]);
        track.run_in = Some(SETTLING + CALIBRATION_RIDE);
        ride.run.end = Some(ride.run.step);
        let fmus = ScenarioFmus::new(&ride)?;
        let mut bands = Vec::new();
        let mut variance = 0.0;
        for one in with_seeds(&ride, 1.0) {
            let history = device_history(&fmus, &one)?;
            let start = one.start_time() + SETTLING / speed;
            let r = Ride::of("approach", &window(&history, start, start + seconds), history.1)?;
            variance += r.wb_rms.powi(2) / CALIBRATION_SEEDS.len() as f64;
            bands.push(r.band_variance);
        }
        let b = mean_bands(&bands);
        let distance: f64 = shares(&b).iter().zip(&target_shares).map(|(x, y)| (x - y).powi(2)).sum();
        shapes.push((shape.name(), b, distance));
        candidates.push((shape, distance, variance, ride, fmus));
    }
    // The nearest shape whose rail, at the scale that fits, keeps every wheel on it (the wheels
    // follow the rail rigidly: a rail that lifts one off is beyond the model).
    candidates.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut rejected = Vec::new();
    for (shape, _, variance, ride, fmus) in candidates {
        let scale = (target_variance / variance).sqrt();
        let lifted = with_seeds(&ride, scale).find_map(|one| device_history(&fmus, &one).err());
        match lifted {
            None => {
                return Ok(Calibration {
                    records,
                    target_band_variance,
                    shapes,
                    rejected,
                    spectrum: shape.name(),
                    scale,
                    seeds: CALIBRATION_SEEDS.to_vec(),
                    seconds,
                });
            }
            Some(e) if lifts_off(&e) => rejected.push((shape.name(), scale, format!("{e:#}"))),
            Some(e) => return Err(e),
        }
    }
    bail!("no shape keeps the wheels on the rail at the scale that fits the records: {rejected:?}")
}

/// The calibration's rides of `ride`, one per seed, at `scale`.
fn with_seeds(ride: &Scenario, scale: f64) -> impl Iterator<Item = Scenario> + '_ {
    CALIBRATION_SEEDS.iter().map(move |&seed| {
        let mut one = ride.clone();
        if let Some(t) = one.track.as_mut() {
            (t.seed, t.scale) = (seed, scale);
        }
        one
    })
}

/// Whether a run stopped because a wheel would have lifted off the rail.
fn lifts_off(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        matches!(
            c.downcast_ref::<vbi_cosim::Error>().map(vbi_cosim::Error::root),
            Some(vbi_cosim::Error::BelowFloor { .. })
        )
    })
}

/// The prediction over the bridge.
#[derive(Clone, Debug, Serialize)]
pub struct Prediction {
    /// The measured bridge trips.
    pub trips: Vec<Ride>,
    /// The model's ride per seed, in the window of a bridge record (centred on the device's passage of
    /// midspan, as long as the records on average).
    pub seeds: Vec<Ride>,
    /// The window, s (from, to).
    pub window: (f64, f64),
    /// Mean, 5 %, 50 % and 95 % of the model's Wb RMS over the seeds, m/s².
    pub wb_rms: [f64; 4],
    /// The same of its peak, m/s².
    pub peak: [f64; 4],
    /// The measured trips' mean Wb RMS, m/s².
    pub measured_wb_rms: f64,
    /// The trips whose Wb RMS lies within the model's 5–95 % band.
    pub within_band: usize,
    /// The model's amplitude spectrum (mean over the seeds): (Hz, m/s²).
    pub spectrum: Vec<(f64, f64)>,
    /// Its three largest peaks, Hz.
    pub spectrum_peaks: Vec<f64>,
    /// One seed's device history in the window, for the plots: (t₀, dt, samples).
    pub example: (f64, f64, Vec<f64>),
}

/// Rides `scenario` over the bridge for each seed and sets the device's window beside the eight
/// bridge records of `measurements`.
/// Also returns the bridge records, for the plots.
pub fn predict(scenario: &Scenario, measurements: &Path, seeds: &[u64]) -> Result<(Prediction, Vec<Record>)> {
    let (records, trips): (Vec<Record>, Vec<Ride>) = (1..=8)
        .map(|k| {
            let name = format!("bridge/trip_{k}.txt");
            measured(&measurements.join(&name), &name)
        })
        .collect::<Result<Vec<_>>>()?
        .into_iter()
        .unzip();
    let duration = trips.iter().map(|t| t.duration).sum::<f64>() / trips.len() as f64;
    let speed = scenario.train.speed_ms();
    let span = scenario.bridge.span().context("a bridge with a span")?;
    let centre = (device_offset(scenario) + 0.5 * span) / speed;
    let (from, to) = (centre - 0.5 * duration, centre + 0.5 * duration);
    if scenario.end_time() < to {
        bail!(
            "the run ends at {:.2} s, before the window of the bridge records ({from:.2} to {to:.2} s)",
            scenario.end_time()
        );
    }
    let fmus = ScenarioFmus::new(scenario)?;
    let mut rides = Vec::new();
    let mut spectrum: Vec<(f64, f64)> = Vec::new();
    let mut example = (0.0, 0.0, vec![]);
    for (k, &seed) in seeds.iter().enumerate() {
        let mut one = scenario.clone();
        if let Some(t) = one.track.as_mut() {
            t.seed = seed;
        }
        let history = device_history(&fmus, &one)?;
        let a = window(&history, from, to);
        rides.push(Ride::of(&format!("seed {seed}"), &a, history.1)?);
        let s = amplitude(&a, history.1);
        if spectrum.is_empty() {
            spectrum = s.frequency.iter().map(|f| (*f, 0.0)).collect();
        }
        for (m, v) in spectrum.iter_mut().zip(&s.value) {
            m.1 += v / seeds.len() as f64;
        }
        if k == 0 {
            example = (from, history.1, a);
        }
    }
    let wb: Vec<f64> = rides.iter().map(|r| r.wb_rms).collect();
    let peaks: Vec<f64> = rides.iter().map(|r| r.peak).collect();
    let (wb_rms, peak) = (crate::sweep::quantiles(&wb), crate::sweep::quantiles(&peaks));
    let within_band = trips.iter().filter(|t| t.wb_rms >= wb_rms[1] && t.wb_rms <= wb_rms[3]).count();
    let spectrum_peaks = largest_maxima(&spectrum, 3);
    let prediction = Prediction {
        measured_wb_rms: trips.iter().map(|t| t.wb_rms).sum::<f64>() / trips.len() as f64,
        trips,
        seeds: rides,
        window: (from, to),
        wb_rms,
        peak,
        within_band,
        spectrum,
        spectrum_peaks,
        example,
    };
    Ok((prediction, records))
}
