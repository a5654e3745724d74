//! The modes file (a contract, DESIGN.md "Any bridge"): the natural modes of a bridge as the track
//! feels them.
//!
//! ```json
//! {"description": "…", "length": 25.0, "stations": [0.0, …, 25.0],
//!  "modes": [{"frequency_hz": 4.1, "shape": [φ at each station], "slope": [dφ/dx] (optional),
//!             "damping_ratio": 0.02 (optional)}, …]}
//! ```
//!
//! The track is on the bridge from x = 0 to x = `length`; φ is the track line's vertical
//! displacement, upward positive, mass-normalised (φᵀMφ = 1, so in 1/√kg). Between the stations
//! the shapes are cubic: Hermite on the slopes when the file gives them, else the not-a-knot cubic
//! spline through the values. A mode without a damping ratio takes the scenario's.

use serde::{Deserialize, Serialize};

use crate::{Fault, number};

/// The most stations a modes file may have.
pub const MAX_STATIONS: usize = 100_000;
/// The most modes a modes file may have.
pub const MAX_MODES: usize = 2000;
/// The most values (stations × modes) a modes file may hold.
pub const MAX_VALUES: usize = 20_000_000;
/// The lengths a modes file may have, m: a laboratory beam to ten times the longest span built.
pub const LENGTH: (f64, f64) = (0.1, 1e4);
/// The highest natural frequency a mode may have, Hz.
pub const MAX_FREQUENCY_HZ: f64 = 1e4;
/// The lowest natural frequency a mode may have, Hz (a period of 100 s: no bridge's).
pub const MIN_FREQUENCY_HZ: f64 = 0.01;
/// The closest two stations may be, as a share of the length.
pub const MIN_SPACING: f64 = 1e-6;
/// The largest |φ| a mass-normalised mode may have, 1/√kg (a 1 µg bridge's).
pub const MAX_SHAPE: f64 = 1e3;

/// A modes file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModesFile {
    /// Free text: where the modes come from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The length of track on the bridge, m.
    pub length: f64,
    /// The stations along the track, m: ascending from 0 to `length`.
    pub stations: Vec<f64>,
    /// The modes, by ascending frequency.
    pub modes: Vec<Mode>,
}

/// One mode of a modes file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mode {
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// φ at each station, 1/√kg.
    pub shape: Vec<f64>,
    /// dφ/dx at each station, 1/(m √kg); without it, the spline's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slope: Option<Vec<f64>>,
    /// The mode's own damping ratio, in [0, 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<f64>,
}

impl ModesFile {
    /// Parses and checks the JSON text of a modes file.
    pub fn parse(text: &str) -> Result<ModesFile, Fault> {
        let file: ModesFile =
            serde_json::from_str(text).map_err(|e| Fault::new("", format!("not a modes file: {e}")))?;
        file.check()?;
        Ok(file)
    }

    /// Reads and checks a modes file.
    pub fn read(path: &std::path::Path) -> Result<ModesFile, String> {
        let text = crate::read_text(path)?;
        ModesFile::parse(&text).map_err(|f| format!("{}: {f}", path.display()))
    }

    /// The modes a cut-off keeps: the lowest `count`, and with `max_frequency` (Hz) only those up
    /// to it.
    pub fn kept(&self, count: usize, max_frequency: Option<f64>) -> impl Iterator<Item = &Mode> {
        self.modes.iter().take(count).take_while(move |m| max_frequency.is_none_or(|f| m.frequency_hz <= f))
    }

    /// The file's JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| unreachable!("plain numbers serialise: {e}"))
    }

    /// Checks sizes, order and values; the fault names the key, the mode and the station.
    pub fn check(&self) -> Result<(), Fault> {
        let (lo, hi) = LENGTH;
        if !(self.length.is_finite() && (lo..=hi).contains(&self.length)) {
            return Err(Fault::new(
                "length",
                format!("must be between {lo} and {} m, got {}", number(hi), number(self.length)),
            ));
        }
        let s = &self.stations;
        if !(2..=MAX_STATIONS).contains(&s.len()) {
            return Err(Fault::new("stations", format!("needs 2 to {MAX_STATIONS} stations, got {}", s.len())));
        }
        if let Some(k) = s.iter().position(|x| !x.is_finite()) {
            return Err(Fault::new(format!("stations[{k}]"), "is not a finite number"));
        }
        if s[0] != 0.0 {
            return Err(Fault::new(
                "stations[0]",
                format!("must be 0 (the track enters the bridge at x = 0), got {}", number(s[0])),
            ));
        }
        if let Some(k) = (1..s.len()).find(|&k| s[k] <= s[k - 1]) {
            return Err(Fault::new(
                format!("stations[{k}]"),
                format!(
                    "{} is not above stations[{}] = {}: stations must ascend",
                    number(s[k]),
                    k - 1,
                    number(s[k - 1])
                ),
            ));
        }
        let closest = MIN_SPACING * self.length;
        if let Some(k) = (1..s.len()).find(|&k| s[k] - s[k - 1] < closest) {
            return Err(Fault::new(
                format!("stations[{k}]"),
                format!(
                    "is {} m from stations[{}]: stations must be at least {} m apart",
                    number(s[k] - s[k - 1]),
                    k - 1,
                    number(closest)
                ),
            ));
        }
        let last = s[s.len() - 1];
        if (last - self.length).abs() > 1e-9 * self.length {
            return Err(Fault::new(
                format!("stations[{}]", s.len() - 1),
                format!("the stations end at {} m, not at the length {} m", number(last), number(self.length)),
            ));
        }
        if !(1..=MAX_MODES).contains(&self.modes.len()) {
            return Err(Fault::new("modes", format!("needs 1 to {MAX_MODES} modes, got {}", self.modes.len())));
        }
        if s.len() * self.modes.len() > MAX_VALUES {
            return Err(Fault::new(
                "modes",
                format!("{} modes at {} stations are more than {MAX_VALUES} values", self.modes.len(), s.len()),
            ));
        }
        for (n, mode) in self.modes.iter().enumerate() {
            let f = mode.frequency_hz;
            if !(f.is_finite() && (MIN_FREQUENCY_HZ..=MAX_FREQUENCY_HZ).contains(&f)) {
                return Err(Fault::new(
                    format!("modes[{n}].frequency_hz"),
                    format!("must be {} to {} Hz, got {}", MIN_FREQUENCY_HZ, number(MAX_FREQUENCY_HZ), number(f)),
                ));
            }
            if n > 0 && f < self.modes[n - 1].frequency_hz {
                return Err(Fault::new(
                    format!("modes[{n}].frequency_hz"),
                    format!(
                        "{} Hz is below modes[{}]'s {} Hz: modes must come by ascending frequency",
                        number(f),
                        n - 1,
                        number(self.modes[n - 1].frequency_hz)
                    ),
                ));
            }
            let values = [("shape", Some(&mode.shape)), ("slope", mode.slope.as_ref())];
            for (key, v) in values.into_iter().filter_map(|(k, v)| v.map(|v| (k, v))) {
                if v.len() != s.len() {
                    return Err(Fault::new(
                        format!("modes[{n}].{key}"),
                        format!("has {} values for {} stations", v.len(), s.len()),
                    ));
                }
                if let Some(k) = v.iter().position(|x| !x.is_finite()) {
                    return Err(Fault::new(format!("modes[{n}].{key}[{k}]"), "is not a finite number"));
                }
            }
            // A slope: at most MAX_SHAPE's change over the closest spacing.
            let bounds = [("shape", Some(&mode.shape), MAX_SHAPE), ("slope", mode.slope.as_ref(), MAX_SHAPE / closest)];
            for (key, v, most) in bounds.into_iter().filter_map(|(k, v, m)| v.map(|v| (k, v, m))) {
                if let Some(k) = v.iter().position(|x| x.abs() > most) {
                    return Err(Fault::new(
                        format!("modes[{n}].{key}[{k}]"),
                        format!(
                            "{} is beyond any mass-normalised mode's (at most {} in size, φᵀMφ = 1)",
                            number(v[k]),
                            number(most)
                        ),
                    ));
                }
            }
            if let Some(z) = mode.damping_ratio
                && !(z.is_finite() && (0.0..1.0).contains(&z))
            {
                return Err(Fault::new(
                    format!("modes[{n}].damping_ratio"),
                    format!("must be in [0, 1), got {}", number(z)),
                ));
            }
        }
        if self.modes.iter().all(|m| m.shape.iter().all(|v| *v == 0.0)) {
            return Err(Fault::new("modes", "no mode moves the track: every shape is zero at every station"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file() -> ModesFile {
        ModesFile {
            description: None,
            length: 10.0,
            stations: vec![0.0, 5.0, 10.0],
            modes: vec![
                Mode { frequency_hz: 2.0, shape: vec![0.0, 1e-3, 0.0], slope: None, damping_ratio: None },
                Mode {
                    frequency_hz: 8.0,
                    shape: vec![0.0, 0.0, 1e-3],
                    slope: Some(vec![0.0; 3]),
                    damping_ratio: Some(0.02),
                },
            ],
        }
    }

    /// Each fault is refused at its own key, mode and station.
    #[test]
    fn faults_name_the_key_the_mode_and_the_station() {
        assert_eq!(file().check(), Ok(()));
        type Spoil = Box<dyn Fn(&mut ModesFile)>;
        let cases: Vec<(Spoil, &str)> = vec![
            (Box::new(|f| f.stations[1] = 0.0), "stations[1]"),
            (Box::new(|f| f.stations[2] = 9.0), "stations[2]"),
            (Box::new(|f| f.stations[0] = 0.5), "stations[0]"),
            (Box::new(|f| f.modes[1].shape.pop().map(drop).unwrap_or(())), "modes[1].shape"),
            (Box::new(|f| f.modes[1].slope = Some(vec![0.0, f64::NAN, 0.0])), "modes[1].slope[1]"),
            (Box::new(|f| f.modes[0].shape[2] = f64::INFINITY), "modes[0].shape[2]"),
            (Box::new(|f| f.modes[1].frequency_hz = 1.0), "modes[1].frequency_hz"),
            (Box::new(|f| f.modes[0].frequency_hz = 0.0), "modes[0].frequency_hz"),
            (Box::new(|f| f.modes[1].damping_ratio = Some(1.5)), "modes[1].damping_ratio"),
            (Box::new(|f| f.length = -1.0), "length"),
            (Box::new(|f| f.modes.clear()), "modes"),
            (Box::new(|f| f.stations[1] = 1e-300), "stations[1]"),
            (Box::new(|f| f.modes[0].frequency_hz = 1e-6), "modes[0].frequency_hz"),
            (Box::new(|f| f.modes[0].shape[1] = 1e300), "modes[0].shape[1]"),
            (Box::new(|f| f.modes[1].slope = Some(vec![0.0, 1e300, 0.0])), "modes[1].slope[1]"),
            (Box::new(|f| f.modes.iter_mut().for_each(|m| m.shape = vec![0.0; 3])), "modes"),
        ];
        for (spoil, at) in cases {
            let mut f = file();
            spoil(&mut f);
            assert_eq!(f.check().map_err(|e| e.at), Err(at.to_string()));
        }
    }

    /// A file round-trips through its JSON text, and unknown keys or bad JSON are refused.
    #[test]
    fn json_round_trip_and_unknown_keys() {
        let f = file();
        assert_eq!(ModesFile::parse(&f.to_json()), Ok(f));
        let bad = r#"{"length": 1, "stations": [0, 1], "modes": [], "mass": 3}"#;
        assert!(ModesFile::parse(bad).unwrap_err().reason.contains("unknown field `mass`"));
        assert!(ModesFile::parse("{").unwrap_err().reason.contains("line 1"));
    }
}
