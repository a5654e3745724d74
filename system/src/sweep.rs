//! Parameter studies: one scenario run over a range of train speeds (thesis Fig. 3.18) or suspension
//! damping ratios (Fig. 3.20), each case through the FMUs, its comfort measures kept per body point.
//! A study is split into deterministic shards for many machines: each case is written as its own JSON
//! file (to a temporary name, then renamed, so a killed shard leaves no half file), a case already
//! written is skipped, and [`merge`] joins the files into one table, the same bytes however the cases
//! were spread.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};
use vbi_cosim::observer::{Column, Recorder};
use vbi_cosim::simulate_from;
use vbi_scenario::Scenario;

use crate::coupled::{ScenarioFmus, scheme_of};

/// What a study varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Parameter {
    /// The train's speed, km/h.
    SpeedKmh,
    /// The primary suspensions' damping ratio (of critical; the preset's is 0.25, thesis C.8–C.9).
    PrimaryDamping,
    /// The secondary suspensions' damping ratio (C.10–C.11).
    SecondaryDamping,
    /// Both at the same ratio.
    Damping,
    /// The seed of the random rail (`[track]`): a Monte Carlo study of the rail's randomness.
    Seed,
}

impl Parameter {
    /// The column name and unit for tables and plots.
    pub fn label(self) -> &'static str {
        match self {
            Parameter::SpeedKmh => "speed [km/h]",
            Parameter::PrimaryDamping => "primary damping ratio",
            Parameter::SecondaryDamping => "secondary damping ratio",
            Parameter::Damping => "primary and secondary damping ratio",
            Parameter::Seed => "seed",
        }
    }
}

/// The damping ratio of the preset's suspensions (25 % of critical, thesis C.2).
pub const PRESET_DAMPING_RATIO: f64 = 0.25;

/// The values A, A + S, … up to B (inclusive within rounding) of `A:B:S`.
pub fn range(text: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text.split(':').collect();
    let numbers: Vec<f64> = parts
        .iter()
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| anyhow::anyhow!("`{text}` is not a range A:B:STEP of numbers (e.g. 50:300:1)"))?;
    let [a, b, step] = numbers[..] else { bail!("`{text}` is not a range A:B:STEP (three numbers)") };
    if !(a.is_finite() && b.is_finite() && step.is_finite() && step > 0.0 && b >= a) {
        bail!("the range {text} needs finite A ≤ B and a STEP > 0");
    }
    let count = ((b - a) / step * (1.0 + 1e-12)).floor() + 1.0;
    if count > 1e5 {
        bail!("the range {text} has {count:e} cases, more than 1e5");
    }
    // Snapped to 1e-9 so that 0:0.25:0.05 gives 0.15, not 0.15000000000000002.
    Ok((0..count as usize).map(|k| ((a + k as f64 * step) * 1e9).round() / 1e9).collect())
}

/// The seeds A, A + 1, …, B of `A:B` (integers, at most 1e5 of them).
pub fn seeds(text: &str) -> Result<Vec<f64>> {
    let parsed =
        text.split_once(':').and_then(|(a, b)| Some((a.trim().parse::<u64>().ok()?, b.trim().parse::<u64>().ok()?)));
    match parsed {
        Some((a, b)) if a <= b && b - a < 100_000 && b <= vbi_scenario::track::spec::MAX_SEED => {
            Ok((a..=b).map(|k| k as f64).collect())
        }
        _ => bail!("--seeds {text}: give A:B, whole numbers with A ≤ B, at most 1e5 seeds, up to 2^53 (e.g. 1:100)"),
    }
}

/// Shard K of N (K from 1): the cases whose index is K − 1 modulo N (slow and fast cases spread
/// evenly). `K/N` as text.
pub fn shard(text: &str) -> Result<(usize, usize)> {
    let parsed = text.split_once('/').and_then(|(k, n)| Some((k.trim().parse().ok()?, n.trim().parse().ok()?)));
    match parsed {
        Some((k, n)) if n >= 1 && (1..=n).contains(&k) => Ok((k, n)),
        _ => bail!("--shard {text}: give K/N with 1 ≤ K ≤ N (e.g. 2/8)"),
    }
}

/// One case's measures per body point (peak and ISO 2631-4 Wb RMS of its vertical acceleration).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyPoint {
    /// The column, `vehicle.body[i].a`.
    pub name: String,
    /// Peak |a|, m/s².
    pub peak: f64,
    /// Wb RMS, m/s².
    pub wb_rms: f64,
}

/// The result of one case, as its JSON file holds it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// Index in the study, from 0.
    pub index: usize,
    /// Cases in the study.
    pub cases: usize,
    /// What was varied, and its value.
    pub parameter: Parameter,
    /// The value.
    pub value: f64,
    /// Peak |midspan deflection|, m.
    pub midspan_peak: f64,
    /// Per body point, in the order of the contacts.
    pub bodies: Vec<BodyPoint>,
    /// The largest peak body acceleration and where.
    pub peak: f64,
    /// The body point of the largest peak (the governing bogie).
    pub governing: String,
    /// The largest Wb RMS.
    pub wb_rms: f64,
    /// Per output point of the bridge (`[bridge] points`): its peak deflection and acceleration
    /// (the deck's, EN 1990 A2.4.4.2.1).
    #[serde(default)]
    pub points: Vec<PointPeaks>,
}

/// A bridge point's peaks over a case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointPeaks {
    /// `bridge.point[k]`.
    pub name: String,
    /// Peak |u|, m.
    pub u_peak: f64,
    /// Peak |a|, m/s².
    pub a_peak: f64,
}

/// A study: the scenario, what is varied, its values.
pub struct Study {
    /// The base scenario.
    pub scenario: Scenario,
    /// What is varied.
    pub parameter: Parameter,
    /// The values.
    pub values: Vec<f64>,
}

impl Study {
    /// The scenario of case k (the speed is the scenario's; damping is set on the FMUs).
    fn case_scenario(&self, value: f64) -> Scenario {
        let mut s = self.scenario.clone();
        if self.parameter == Parameter::SpeedKmh {
            s.train.speed = None;
            s.train.speed_kmh = Some(value);
        }
        if let (Parameter::Seed, Some(track)) = (self.parameter, &mut s.track) {
            track.seed = value as u64;
        }
        s
    }

    fn varies_damping(&self) -> bool {
        matches!(self.parameter, Parameter::PrimaryDamping | Parameter::SecondaryDamping | Parameter::Damping)
    }

    /// Checks every case's scenario before anything runs.
    pub fn check(&self, origin: &str) -> Result<()> {
        if self.parameter == Parameter::Seed
            && !self
                .scenario
                .track
                .as_ref()
                .is_some_and(|t| matches!(t.irregularity, vbi_scenario::track::Irregularity::Random(_)))
        {
            bail!("{origin}: a study over seeds needs a random rail ([track] irregularity = \"german-low\", say)");
        }
        if self.varies_damping()
            && (self.scenario.train.preset.is_none() || self.scenario.train.model == vbi_scenario::TrainModel::OneDof)
        {
            bail!(
                "{origin}: a damping study needs a preset train of the 2dof or coach model (its primary and secondary dampers are 25 % of critical; a 1-DOF mass has one suspension)"
            );
        }
        for &v in &self.values {
            if self.varies_damping() && !(0.0..=2.0).contains(&v) {
                bail!("{origin}: a damping ratio of {v} is outside [0, 2]");
            }
            self.case_scenario(v).check(&format!("{origin} at {} = {v}", self.parameter.label()))?;
        }
        Ok(())
    }

    /// Runs case `index` through `fmus` (the FMUs of the base scenario: the speed and the damping
    /// reach them as parameters, so one pair of FMUs serves every case).
    pub fn run_case(&self, fmus: &ScenarioFmus, index: usize) -> Result<CaseResult> {
        let value = self.values[index];
        let scenario = self.case_scenario(value);
        let mut sim = fmus.system_for(&scenario, false)?;
        if self.varies_damping() {
            let scale = value / PRESET_DAMPING_RATIO;
            let suffixes: &[&str] = match self.parameter {
                Parameter::PrimaryDamping => &[".primary_damping"],
                Parameter::SecondaryDamping => &[".secondary_damping"],
                _ => &[".primary_damping", ".secondary_damping"],
            };
            let vehicle = sim.simulator_mut(0);
            let chosen: Vec<(u32, f64)> = vehicle
                .description()
                .variables
                .iter()
                .filter(|v| suffixes.iter().any(|s| v.name.ends_with(s)))
                .filter_map(|v| Some((v.value_reference, v.start? * scale)))
                .collect();
            if chosen.is_empty() {
                bail!(
                    "the vehicle has no {} parameters to scale (a damping study needs the 2dof or coach model)",
                    suffixes.join(" or ")
                );
            }
            let (vrs, values): (Vec<u32>, Vec<f64>) = chosen.into_iter().unzip();
            vehicle.set_real(&vrs, &values)?;
        }
        let names: Vec<String> = fmus
            .default_column_names()
            .into_iter()
            .filter(|n| n.ends_with(".a") && n.starts_with("vehicle.body"))
            .collect();
        let points: Vec<String> = (1..=scenario.bridge.points.len()).map(|k| format!("bridge.point[{k}]")).collect();
        let mut columns = vec![Column::of(&sim, "bridge.midspan.u")?];
        columns.extend(names.iter().map(|n| Column::of(&sim, n)).collect::<vbi_cosim::Result<Vec<_>>>()?);
        for p in &points {
            columns.push(Column::of(&sim, &format!("{p}.u"))?);
            columns.push(Column::of(&sim, &format!("{p}.a"))?);
        }
        let mut recorder = Recorder::in_memory(columns, 1);
        let mut range = fmus.range_guard(&sim)?;
        let mut scheme = scheme_of(&scenario.run, sim.names())?;
        let (h, lead) = (scenario.run.step, scenario.lead_in_steps());
        let observers: &mut [&mut dyn vbi_cosim::observer::Observer] = &mut [&mut recorder, &mut range];
        simulate_from(&mut sim, scheme.as_mut(), h, lead, scenario.end_time(), observers, |_, _| {})
            .with_context(|| format!("{} = {value}", self.parameter.label()))?;
        // The passage from t = 0 (the run-in left out), on the grid k h (a last shorter step's sample
        // is left out, as `vbi comfort` does).
        let on_grid = vbi_cosim::simulate::full_steps(h, scenario.end_time())? + 1;
        let passage = |name: &str| -> Vec<f64> {
            let mut a = recorder.column(name).unwrap_or_default();
            a.drain(..lead.min(a.len()));
            a.truncate(on_grid);
            a
        };
        let midspan = passage("bridge.midspan.u");
        let mut bodies = vec![];
        for name in &names {
            let a = passage(name);
            let verdict = vbi_comfort::assess(&a, h).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
            bodies.push(BodyPoint { name: name.clone(), peak: verdict.peak, wb_rms: verdict.wb_rms });
        }
        let (governing, top) = bodies
            .iter()
            .max_by(|a, b| a.peak.total_cmp(&b.peak))
            .map(|b| (b.name.clone(), b.peak))
            .unwrap_or_default();
        let wb_rms = bodies.iter().map(|b| b.wb_rms).fold(0.0, f64::max);
        let points = points
            .into_iter()
            .map(|name| PointPeaks {
                u_peak: vbi_reference::peak(&passage(&format!("{name}.u"))),
                a_peak: vbi_reference::peak(&passage(&format!("{name}.a"))),
                name,
            })
            .collect();
        Ok(CaseResult {
            index,
            cases: self.values.len(),
            parameter: self.parameter,
            value,
            midspan_peak: vbi_reference::peak(&midspan),
            bodies,
            peak: top,
            governing,
            wb_rms,
            points,
        })
    }
}

/// The file of case `index` in `dir`.
pub fn case_file(dir: &Path, index: usize) -> PathBuf {
    dir.join(format!("case-{index:06}.json"))
}

/// Writes `bytes` to `path` by way of a temporary name beside it (a dot file, which no reader takes
/// for a case), so that a writer killed midway leaves no half file; the temporary file is removed if
/// the rename fails.
pub fn write_whole(path: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
    let name = path.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned());
    let temporary = path.with_file_name(format!(".{name}.{}.part", std::process::id()));
    std::fs::write(&temporary, bytes).with_context(|| format!("cannot write {}", temporary.display()))?;
    std::fs::rename(&temporary, path).map_err(|e| {
        let _ = std::fs::remove_file(&temporary);
        anyhow::anyhow!("cannot rename {} to {}: {e}", temporary.display(), path.display())
    })
}

/// Writes a case's JSON file whole ([`write_whole`]).
pub fn write_case(dir: &Path, result: &CaseResult) -> Result<()> {
    write_whole(&case_file(dir, result.index), &serde_json::to_string_pretty(result)?)
}

/// Reads every case file of `dir`, checks that they form the whole study of `values` (each index
/// once, each at its value, all of one parameter and the same body points), and returns them by
/// index.
pub fn read_cases(dir: &Path, values: &[f64]) -> Result<Vec<CaseResult>> {
    let mut cases = vec![];
    let entries = std::fs::read_dir(dir).with_context(|| format!("cannot read {}", dir.display()))?;
    for entry in entries {
        let path = entry?.path();
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        if name.starts_with("case-") && name.ends_with(".json") {
            let text = std::fs::read_to_string(&path).with_context(|| format!("cannot read {}", path.display()))?;
            let case: CaseResult =
                serde_json::from_str(&text).with_context(|| format!("{} is not a case of a study", path.display()))?;
            cases.push(case);
        }
    }
    for c in &cases {
        consistent(c).with_context(|| format!("{}: case {} is not a result vbi writes", dir.display(), c.index))?;
    }
    cases.sort_by_key(|c| c.index);
    let Some(first) = cases.first() else { bail!("{} holds no case files (case-*.json)", dir.display()) };
    let (total, parameter) = (values.len(), first.parameter);
    let names = |c: &CaseResult| c.bodies.iter().map(|b| b.name.clone()).collect::<Vec<_>>();
    let first_names = names(first);
    let foreign = |c: &CaseResult| {
        c.cases != total || c.parameter != parameter || values.get(c.index) != Some(&c.value) || names(c) != first_names
    };
    if let Some(c) = cases.iter().find(|c| foreign(c)) {
        bail!("{}: case {} ({:?} = {}) is not of this study", dir.display(), c.index, c.parameter, c.value);
    }
    if let Some(w) = cases.windows(2).find(|w| w[0].index == w[1].index) {
        bail!("{}: case {} is there twice (a copied file?)", dir.display(), w[0].index);
    }
    let missing: Vec<usize> = (0..total).filter(|k| cases.binary_search_by_key(k, |c| c.index).is_err()).collect();
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(10).map(|k| k.to_string()).collect();
        bail!(
            "{}: {} of {total} cases are missing (e.g. {}): run their shards again",
            dir.display(),
            missing.len(),
            shown.join(", ")
        );
    }
    Ok(cases)
}

/// A case's own consistency: every measure (the bridge points' too) finite and not negative, the midspan within 100 m (any
/// bridge's deflection is far below), and the top-level peak, its governing body point and the Wb
/// RMS those of the body points.
fn consistent(c: &CaseResult) -> Result<()> {
    let bodies = c.bodies.iter().flat_map(|b| [("peak", b.peak), ("wb_rms", b.wb_rms)]);
    let top = [("peak", c.peak), ("wb_rms", c.wb_rms), ("midspan_peak", c.midspan_peak)];
    let points = c.points.iter().flat_map(|p| [("point u_peak", p.u_peak), ("point a_peak", p.a_peak)]);
    if let Some((name, v)) = bodies.chain(top).chain(points).find(|(_, v)| !(v.is_finite() && *v >= 0.0)) {
        bail!("its {name} is {v}, not a finite number ≥ 0");
    }
    if c.midspan_peak > 100.0 {
        bail!("its midspan deflection is {} m", c.midspan_peak);
    }
    let top = c.bodies.iter().max_by(|a, b| a.peak.total_cmp(&b.peak));
    let wb = c.bodies.iter().map(|b| b.wb_rms).fold(0.0, f64::max);
    if top.map(|b| (b.peak, b.name.as_str())) != Some((c.peak, c.governing.as_str())) || wb != c.wb_rms {
        bail!(
            "its peak {}, governing point `{}` and Wb RMS {} are not those of its body points",
            c.peak,
            c.governing,
            c.wb_rms
        );
    }
    Ok(())
}

/// The table of a study: one row per case, `value,peak,wb_rms,governing,midspan_peak`, each body
/// point's peak and Wb RMS, and each bridge point's peak deflection and acceleration, numbers in
/// their shortest exact form.
pub fn table(cases: &[CaseResult]) -> String {
    let mut s = String::from("value,peak,wb_rms,governing,midspan_peak");
    for b in cases.first().map_or(&[][..], |c| &c.bodies[..]) {
        s += &format!(",{0}.peak,{0}.wb_rms", b.name);
    }
    for p in cases.first().map_or(&[][..], |c| &c.points[..]) {
        s += &format!(",{0}.u_peak,{0}.a_peak", p.name);
    }
    s.push('\n');
    for c in cases {
        s += &format!("{:?},{:?},{:?},{},{:?}", c.value, c.peak, c.wb_rms, c.governing, c.midspan_peak);
        for b in &c.bodies {
            s += &format!(",{:?},{:?}", b.peak, b.wb_rms);
        }
        for p in &c.points {
            s += &format!(",{:?},{:?}", p.u_peak, p.a_peak);
        }
        s.push('\n');
    }
    s
}

/// A Monte Carlo study's distribution per body point: `point,measure,mean,p5,p50,p95` for the peak
/// and the Wb RMS over the cases (percentiles by linear interpolation between order statistics).
pub fn distribution(cases: &[CaseResult]) -> String {
    let mut s = String::from("point,measure,mean,p5,p50,p95\n");
    let points = cases.first().map_or(0, |c| c.bodies.len());
    for k in 0..points {
        for (measure, of) in [("peak", 0), ("wb_rms", 1)] {
            let v: Vec<f64> =
                cases.iter().map(|c| if of == 0 { c.bodies[k].peak } else { c.bodies[k].wb_rms }).collect();
            let [mean, p5, p50, p95] = quantiles(&v);
            s += &format!("{},{measure},{mean:?},{p5:?},{p50:?},{p95:?}\n", cases[0].bodies[k].name);
        }
    }
    s
}

/// Mean, 5 %, 50 % and 95 % of values (percentiles by linear interpolation between order
/// statistics, [`vbi_comfort::measures::percentile`]).
pub fn quantiles(values: &[f64]) -> [f64; 4] {
    let p = |q: f64| vbi_comfort::measures::percentile(values, q);
    [values.iter().sum::<f64>() / values.len().max(1) as f64, p(5.0), p(50.0), p(95.0)]
}

/// The speeds at which a train's loads repeat at a bridge frequency, v = f d / i (km/h) for the
/// frequencies `f` (Hz), the distances `d` (m) and i = 1, 2, 3, within [low, high] km/h: (speed,
/// what it is).
pub fn resonance_speeds(frequencies: &[f64], distances: &[(f64, String)], low: f64, high: f64) -> Vec<(f64, String)> {
    let mut out = vec![];
    for (n, f) in frequencies.iter().enumerate() {
        for (d, what) in distances {
            for i in 1..=3 {
                let v = 3.6 * f * d / i as f64;
                if (low..=high).contains(&v) {
                    out.push((v, format!("f{} = {f:.2} Hz, {what} {d} m, i = {i}", n + 1)));
                }
            }
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_shards_parse_or_are_refused() {
        assert_eq!(range("50:53:1").unwrap(), vec![50.0, 51.0, 52.0, 53.0]);
        assert_eq!(range("0:0.25:0.05").unwrap().len(), 6, "0.25 is reached despite rounding");
        assert_eq!(range("125:125:1").unwrap(), vec![125.0]);
        for bad in ["50:300", "a:b:c", "300:50:1", "0:1:0", "0:1:-1", "0:1e9:1e-3", "nan:1:1"] {
            assert!(range(bad).is_err(), "{bad}");
        }
        assert_eq!(shard("2/8").unwrap(), (2, 8));
        for bad in ["0/3", "4/3", "1/0", "x", "1-3"] {
            assert!(shard(bad).is_err(), "{bad}");
        }
    }

    /// v = f d / i: 4.78 Hz over a 26.6 m coach is 457.7 km/h, its halves and thirds 228.9 and 152.6.
    #[test]
    fn resonance_speeds_are_frequency_times_distance() {
        let found = resonance_speeds(&[4.78], &[(26.6, "coach length".into())], 100.0, 300.0);
        let speeds: Vec<f64> = found.iter().map(|(v, _)| (v * 10.0).round() / 10.0).collect();
        assert_eq!(speeds, vec![152.6, 228.9]);
        assert!(found[0].1.contains("i = 3"));
    }
}
