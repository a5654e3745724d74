//! The scenario's `[track]` table (../shared/DESIGN.md, "Rail and axles") and the rail it builds.

use serde::{Deserialize, Serialize};

use crate::random::{RandomRail, grid_for};
use crate::shapes::{Harmonic, Transition};
use crate::spectrum::Spectrum;
use crate::wheel::{DefectKind, WheelDefect};

/// The approach track a train starts on when `[track]` gives no `run_in`, m: at 125 km/h some 6 s,
/// over which the VIRM's slowest mode (0.9 Hz, 25 % damped) decays by e⁻⁸.
pub const DEFAULT_RUN_IN: f64 = 200.0;

/// The band of a random rail when `wavelengths` is not given, m (what a coach's comfort feels).
pub const DEFAULT_BAND: [f64; 2] = [1.0, 120.0];

/// The largest seed (seeds reach the Vehicle FMU as a Real parameter: integers to 2⁵³ are exact).
pub const MAX_SEED: u64 = 1 << 53;

/// `irregularity`: none, a random rail of a spectrum, or one harmonic.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(try_from = "String", into = "String")]
pub enum Irregularity {
    /// A smooth rail (the shapes, harmonics and wheel defects still apply).
    #[default]
    None,
    /// A random rail of this spectrum.
    Random(Spectrum),
    /// One harmonic of `wavelength` and `amplitude`.
    Harmonic,
}

impl TryFrom<String> for Irregularity {
    type Error = String;
    fn try_from(name: String) -> Result<Self, String> {
        match name.as_str() {
            "none" => Ok(Irregularity::None),
            "harmonic" => Ok(Irregularity::Harmonic),
            other => Spectrum::named(other).map(Irregularity::Random).ok_or_else(|| {
                format!(
                    "unknown irregularity `{other}`: none | harmonic | german-low | german-high | iso8608-a .. iso8608-h | fra-1 .. fra-6"
                )
            }),
        }
    }
}

impl From<Irregularity> for String {
    fn from(i: Irregularity) -> String {
        match i {
            Irregularity::None => "none".into(),
            Irregularity::Harmonic => "harmonic".into(),
            Irregularity::Random(s) => s.name(),
        }
    }
}

/// `[track]`.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Track {
    /// `irregularity` (default none).
    #[serde(default)]
    pub irregularity: Irregularity,
    /// `wavelengths = [λ₀, λ₁]`: the band of a random rail, m (default 1 to 120). Exactly two values.
    #[serde(default = "default_band", deserialize_with = "two_lengths")]
    pub wavelengths: [f64; 2],
    /// `seed` of a random rail (default 1).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// `scale`: a factor on a random rail's amplitudes (its variance goes with the square; default 1).
    #[serde(default = "default_scale")]
    pub scale: f64,
    /// `wavelength` of `irregularity = "harmonic"`, m.
    pub wavelength: Option<f64>,
    /// `amplitude` of `irregularity = "harmonic"`, m.
    pub amplitude: Option<f64>,
    /// `[[track.harmonic]]`: more harmonics, each over its own stretch.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub harmonic: Vec<Harmonic>,
    /// `run_in`: approach track the train starts on, m (default [`DEFAULT_RUN_IN`]).
    pub run_in: Option<f64>,
    /// `[[track.transition]]`: shapes at the bridge's ends.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub transition: Vec<Transition>,
    /// `[[track.wheel]]`: wheel defects.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wheel: Vec<WheelDefect>,
}

/// `[a, b]` and nothing else (a third value would otherwise be dropped without a word).
fn two_lengths<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    let v = Vec::<f64>::deserialize(d)?;
    match v[..] {
        [a, b] => Ok([a, b]),
        _ => Err(serde::de::Error::custom(format!("takes two wavelengths [shortest, longest] in m, got {}", v.len()))),
    }
}

fn default_band() -> [f64; 2] {
    DEFAULT_BAND
}

fn default_seed() -> u64 {
    1
}

fn default_scale() -> f64 {
    1.0
}

type Check = Result<(), (String, String)>;

fn fail(key: impl Into<String>, reason: impl Into<String>) -> Check {
    Err((key.into(), reason.into()))
}

fn length(key: &str, value: f64, low: f64, high: f64) -> Check {
    if value.is_finite() && (low..=high).contains(&value) {
        Ok(())
    } else {
        fail(key, format!("must lie in [{low}, {high}] m, got {value}"))
    }
}

/// |value| at most `high`, m (a height of either sign); the message shows the value given.
fn height(key: &str, value: f64, high: f64) -> Check {
    if value.is_finite() && value.abs() <= high {
        Ok(())
    } else {
        fail(key, format!("must lie in [-{high}, {high}] m, got {value}"))
    }
}

/// The largest standard deviation of a random rail, m: some three times the roughest class of track
/// the FRA tabulates (class 1 over 1–120 m has 23 mm; class 6, 3.8 mm).
pub const MAX_RANDOM_RMS: f64 = 0.08;

/// The steepest slope a rail's shape may have (1 in 20: a vertical model of a rail steeper than
/// that, with its contact points moving along it, is no longer small-angle).
pub const MAX_SLOPE: f64 = 0.05;

fn slope(key: &str, value: f64) -> Check {
    if value.abs() <= MAX_SLOPE {
        Ok(())
    } else {
        fail(
            key,
            format!(
                "makes the rail's slope {:.3}, steeper than 1 in {}: a smaller height or a longer length",
                value.abs(),
                1.0 / MAX_SLOPE
            ),
        )
    }
}

impl Track {
    /// The run-in length, m.
    pub fn run_in(&self) -> f64 {
        self.run_in.unwrap_or(DEFAULT_RUN_IN)
    }

    /// Checks every key; the error is (dotted key, reason). A rail's heights are limited to 0.1 m and
    /// its lengths to 10 km: a rail outside them is a unit mistake.
    pub fn validate(&self) -> Check {
        if let Irregularity::Random(_) = self.irregularity {
            let [a, b] = self.wavelengths;
            length("track.wavelengths", a, 0.25, 500.0)?;
            length("track.wavelengths", b, 0.25, 500.0)?;
            if a >= b {
                return fail("track.wavelengths", format!("[{a}, {b}]: give the shortest wavelength first"));
            }
            grid_for(self.wavelengths).map_err(|e| ("track.wavelengths".to_string(), e))?;
        }
        if let Irregularity::Random(spectrum) = self.irregularity {
            let [a, b] = self.wavelengths;
            let pi2 = 2.0 * std::f64::consts::PI;
            let rms = spectrum.variance(pi2 / b, pi2 / a).sqrt() * self.scale;
            if rms.is_nan() || rms > MAX_RANDOM_RMS {
                return fail(
                    "track.scale",
                    format!(
                        "makes the {} rail's standard deviation {rms:.3e} m over [{a}, {b}] m, more than {MAX_RANDOM_RMS} m: no rail is that rough (a class or a scale too large)",
                        spectrum.name()
                    ),
                );
            }
        }
        if self.seed > MAX_SEED {
            return fail("track.seed", format!("must be at most 2^53 = {MAX_SEED}, got {}", self.seed));
        }
        if !(self.scale.is_finite() && (0.0..=100.0).contains(&self.scale)) {
            return fail("track.scale", format!("must lie in [0, 100], got {}", self.scale));
        }
        match (self.irregularity, self.wavelength, self.amplitude) {
            (Irregularity::Harmonic, Some(w), Some(a)) => {
                length("track.wavelength", w, 0.01, 1e4)?;
                height("track.amplitude", a, 0.1)?;
                slope("track.amplitude", 2.0 * std::f64::consts::PI * a / w)?;
            }
            (Irregularity::Harmonic, w, _) => {
                let key = if w.is_none() { "track.wavelength" } else { "track.amplitude" };
                return fail(key, "is required for irregularity = \"harmonic\"");
            }
            (_, Some(_), _) => return fail("track.wavelength", "belongs to irregularity = \"harmonic\""),
            (_, _, Some(_)) => return fail("track.amplitude", "belongs to irregularity = \"harmonic\""),
            _ => {}
        }
        for (k, h) in self.harmonic.iter().enumerate() {
            let key = |s: &str| format!("track.harmonic[{}].{s}", k + 1);
            length(&key("wavelength"), h.wavelength, 0.01, 1e4)?;
            height(&key("amplitude"), h.amplitude, 0.1)?;
            slope(&key("amplitude"), 2.0 * std::f64::consts::PI * h.amplitude / h.wavelength)?;
            if !h.phase.is_finite() {
                return fail(key("phase"), format!("must be a finite angle, got {}", h.phase));
            }
            for (name, v) in [("from", h.from), ("to", h.to)] {
                if let Some(v) = v {
                    height(&key(name), v, 1e5)?;
                }
            }
            if let (Some(a), Some(b)) = (h.from, h.to) {
                if a >= b {
                    return fail(key("to"), format!("must lie past from = {a} m, got {b}"));
                }
            }
        }
        // Shorter than a random rail's period (8192 m), so that the train's approach does not ride
        // the same rail twice.
        length("track.run_in", self.run_in(), 0.0, 5000.0)?;
        for (k, t) in self.transition.iter().enumerate() {
            let key = |s: &str| format!("track.transition[{}].{s}", k + 1);
            height(&key("depth"), t.depth, 0.1)?;
            length(&key("length"), t.length, 0.1, 1000.0)?;
            slope(&key("depth"), std::f64::consts::PI * t.depth / t.length)?;
        }
        for (k, w) in self.wheel.iter().enumerate() {
            let key = |s: &str| format!("track.wheel[{}].{s}", k + 1);
            length(&key("radius"), w.radius, 0.1, 1.5)?;
            if !w.phase.is_finite() {
                return fail(key("phase"), format!("must be a finite angle, got {}", w.phase));
            }
            match (w.defect, w.length) {
                (DefectKind::Flat, Some(l)) => length(&key("length"), l, 1e-3, 0.5 * w.radius)?,
                (DefectKind::Flat, None) => return fail(key("length"), "is required for defect = \"flat\""),
                (_, Some(_)) => return fail(key("length"), "belongs to defect = \"flat\""),
                (_, None) => {
                    if w.depth.is_none() {
                        return fail(key("depth"), "is required (dR of eq. D.55), m");
                    }
                }
            }
            height(&key("depth"), w.depth(), 0.01)?;
            if let (DefectKind::Flat, Some(l)) = (w.defect, w.length) {
                // No deeper than the sagitta of a fresh flat of that length.
                let sagitta = l * l / (8.0 * w.radius);
                if w.depth() > sagitta {
                    return fail(
                        key("depth"),
                        format!(
                            "{} m is deeper than a flat of {l} m on a wheel of {} m can be ({sagitta:.3e} m)",
                            w.depth(),
                            w.radius
                        ),
                    );
                }
            }
            if let Some(c) = &w.contacts {
                if c.contains(&0) {
                    return fail(key("contacts"), "count from 1");
                }
            }
        }
        Ok(())
    }

    /// Whether the rail is smooth and straight: no irregularity, no harmonic, no shape, no defect.
    pub fn is_smooth(&self) -> bool {
        self.irregularity == Irregularity::None
            && self.harmonic.is_empty()
            && self.transition.is_empty()
            && self.wheel.is_empty()
    }
}

/// The rail of a `[track]` for a bridge of span L, ready to be read.
#[derive(Clone, Debug)]
pub struct Rail {
    random: Option<RandomRail>,
    harmonics: Vec<Harmonic>,
    transitions: Vec<Transition>,
    wheels: Vec<WheelDefect>,
    span: f64,
}

impl Rail {
    /// Builds the rail (a random one from the track's own seed and scale).
    pub fn new(track: &Track, span: f64) -> Result<Rail, String> {
        let random = match track.irregularity {
            Irregularity::Random(s) => Some(RandomRail::generate(s, track.wavelengths, track.scale, track.seed)?),
            _ => None,
        };
        let mut harmonics = track.harmonic.clone();
        if let (Irregularity::Harmonic, Some(wavelength), Some(amplitude)) =
            (track.irregularity, track.wavelength, track.amplitude)
        {
            harmonics.push(Harmonic { wavelength, amplitude, phase: 0.0, from: None, to: None });
        }
        Ok(Rail { random, harmonics, transitions: track.transition.clone(), wheels: track.wheel.clone(), span })
    }

    /// The random part, if any.
    pub fn random(&self) -> Option<&RandomRail> {
        self.random.as_ref()
    }

    /// The rail's height z (m, upward) and dz/dx, d²z/dx², d³z/dx³ at x: the same under every wheel.
    pub fn at(&self, x: f64) -> [f64; 4] {
        let mut z = self.random.as_ref().map_or([0.0; 4], |r| r.at(x));
        let parts = self.harmonics.iter().map(|h| h.at(x)).chain(self.transitions.iter().map(|t| t.at(x, self.span)));
        for p in parts {
            z.iter_mut().zip(p).for_each(|(a, b)| *a += b);
        }
        z
    }

    /// What contact `i` (from 1) at x rides on: the rail and its wheels' defects.
    pub fn under(&self, i: usize, x: f64) -> [f64; 4] {
        let mut z = self.at(x);
        for w in self.wheels.iter().filter(|w| w.on(i)) {
            z.iter_mut().zip(w.at(x)).for_each(|(a, b)| *a += b);
        }
        z
    }
}
