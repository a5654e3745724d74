//! Range and consistency checks; each error names the key.

use crate::file::{BridgeModel, Integrator, Scenario, THESIS_HHT_ALPHA, TrainModel, UnsprungSide};

type Check = Result<(), (String, String)>;

/// The most macro steps a run may take (about 10 minutes at 5 µs per step).
pub const MAX_STEPS: f64 = 1e8;

/// The most wheel–rail contacts a scenario's train may have (a 750 m freight train has some 200
/// axles): the FMUs' variables, the interface and its Jacobian grow with them.
pub const MAX_CONTACTS: usize = 2000;

/// The fewest steps a scenario's train takes over the shortest length of its rail's shapes and its
/// wheels' defects (a wavelength, a dip, a flat).
pub const STEPS_PER_WAVELENGTH: f64 = 4.0;

/// The most beam modes a scenario may keep (the modal beam's expansion and the FMUs' memory are sized
/// by it).
pub const MAX_MODES: usize = 2000;

/// The largest wheel load an FMU takes as input, N: ten times the largest force a scenario may give
/// (its dynamic part included); beyond it a master's input is no physical load.
pub const MAX_CONTACT_FORCE: f64 = 1e10;
/// The largest rail displacement, velocity and acceleration a Vehicle FMU takes as input (m, m/s,
/// m/s²): a hundred metres of deflection, the speed of sound in steel, 10⁵ g.
pub const MAX_RAIL_INPUT: [f64; 3] = [100.0, 6e3, 1e6];
/// The farthest a contact may be from the bridge, m (a thousand times the longest span).
pub const MAX_CONTACT_POSITION: f64 = 1e7;

/// The most output points (`[bridge] points`) a scenario may have.
pub const MAX_POINTS: usize = 100;

/// A number as a message shows it: positional where that is short, else with an exponent (1e-300,
/// not three hundred zeros).
pub fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e7).contains(&v.abs()) { format!("{v}") } else { format!("{v:e}") }
}

fn fail(key: impl Into<String>, reason: impl Into<String>) -> Check {
    Err((key.into(), reason.into()))
}

fn positive(key: &str, value: f64) -> Check {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        fail(key, format!("must be a number > 0, got {}", number(value)))
    }
}

fn non_negative(key: &str, value: f64) -> Check {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        fail(key, format!("must be a number >= 0, got {}", number(value)))
    }
}

/// Plausible ranges of the physical inputs, SI: wide enough for any railway bridge and vehicle and
/// for laboratory models, narrow enough that the products, squares and ratios the models form stay
/// far from overflow and underflow. (low, high, unit, what the ends stand for.)
mod range {
    pub type Range = (f64, f64, &'static str, &'static str);
    pub const LENGTH: Range = (0.1, 1e4, "m", "a laboratory beam to ten times the longest span built");
    pub const YOUNG: Range = (1e3, 1e13, "N/m²", "a soft foam to fifty times steel");
    pub const SECOND_MOMENT: Range = (1e-12, 1e4, "m⁴", "a wire to a hundred times the largest box girder");
    pub const BENDING: Range = (1e-6, 1e18, "N m²", "a wire to a hundred times the stiffest girder");
    pub const MASS_PER_LENGTH: Range = (1e-3, 1e7, "kg/m", "a thread to a hundred times the heaviest deck");
    pub const SPEED: Range = (1e-9, 1e3, "m/s", "creeping to six times the fastest rail vehicle");
    pub const SPEED_KMH: Range = (3.6e-9, 3.6e3, "km/h", SPEED.3);
    pub const MASS: Range = (1e-6, 1e7, "kg", "a milligram to a hundred times the heaviest rail car");
    pub const UNSPRUNG: Range = (0.0, 1e7, "kg", "none to a hundred times the heaviest rail car");
    pub const STIFFNESS: Range = (1e-6, 1e12, "N/m", "a hair spring to 10⁵ times a primary spring");
    pub const DAMPING: Range = (0.0, 1e10, "N s/m", "none to 10⁵ times a primary damper");
    pub const FORCE: Range = (-1e9, 1e9, "N", "10⁵ tonnes-force either way");
    pub const OFFSET: Range = (0.0, 1e5, "m", "on the bridge to a hundred kilometres behind it");
    pub const GRAVITY: Range = (0.0, 1e3, "m/s²", "none to a hundred times the Earth's");
    pub const MAX_FREQUENCY: Range =
        (0.1, 1e3, "Hz", "below the first mode of any bridge to far past what a passage excites");
}

fn within(key: &str, value: f64, (low, high, unit, ends): range::Range) -> Check {
    if value.is_finite() && (low..=high).contains(&value) {
        Ok(())
    } else {
        fail(
            key,
            format!(
                "must lie in [{}, {}]{}{unit} ({ends}), got {}",
                number(low),
                number(high),
                if unit.is_empty() { "" } else { " " },
                number(value)
            ),
        )
    }
}

/// The train's static weight, N: every mass on it times g, and the moving forces' magnitudes.
fn weight(s: &Scenario) -> f64 {
    let g = s.run.gravity;
    match s.consist() {
        Some(c) => {
            let coaches: f64 = c.coaches.iter().map(|k| k.body_mass).sum();
            let bogies: f64 = c.bogies().map(|b| b.frame_mass + b.wheelset_mass).sum();
            g * (coaches + bogies)
        }
        None => {
            let vehicles: f64 = s.train.vehicle.iter().map(|v| g * (v.mass + v.unsprung_mass)).sum();
            vehicles + s.train.force.iter().map(|f| f.force.abs()).sum::<f64>()
        }
    }
}

fn required(key: &str, value: Option<f64>) -> Result<f64, (String, String)> {
    value.ok_or_else(|| (key.to_string(), "is required for bridge.model = \"beam\"".to_string()))
}

impl Scenario {
    /// Checks every value; the error is (dotted key, reason).
    pub(crate) fn validate(&self) -> Check {
        self.validate_bridge()?;
        self.validate_train()?;
        self.validate_run()?;
        if let Some(track) = &self.track {
            track.validate()?;
            self.validate_track(track)?;
        }
        self.validate_size()
    }

    /// What the keys imply: finite modal frequencies, and a run of a size that can finish (at most
    /// [`MAX_STEPS`] macro steps, so that neither a tiny step, nor a creeping speed with no `end`,
    /// nor a huge `end` makes a run that does not end or fills the disk).
    fn validate_size(&self) -> Check {
        let b = &self.bridge;
        if let (BridgeModel::Modes, Some(data)) = (b.model, &b.modes_data) {
            // The whole train's weight at the station it bends most, W max_x Σ φ_n(x)² / ω_n² over
            // the modes kept (mass-normalised modes): past a tenth of the span, no linear model holds.
            let (count, max_frequency) = b.cut_off();
            let kept: Vec<_> = data.kept(count, max_frequency).collect();
            let flexibility = (0..data.stations.len())
                .map(|k| {
                    kept.iter().map(|m| (m.shape[k] / (std::f64::consts::TAU * m.frequency_hz)).powi(2)).sum::<f64>()
                })
                .fold(0.0, f64::max);
            let sag = weight(self) * flexibility;
            if sag.is_nan() || sag > 0.1 * data.length {
                return fail(
                    "bridge.modes_file",
                    format!(
                        "the train's weight ({:.3e} N) would bend the bridge by {sag:.3e} m through these modes, more than a tenth of its {} m: are the shapes mass-normalised (φᵀMφ = 1, 1/√kg) and the frequencies in Hz?",
                        weight(self),
                        number(data.length)
                    ),
                );
            }
        }
        if let (BridgeModel::Beam, Some(length), Some(ei), Some(m)) = (b.model, b.length, b.ei(), b.mass_per_length) {
            if !ei.is_finite() {
                return fail("bridge.EI", format!("E · I is not a finite number ({ei})"));
            }
            // The whole train's weight at midspan, W L³ / (48 EI): past a tenth of the span the small
            // deflections of Euler–Bernoulli theory (thesis eq. D.1) do not hold.
            let sag = weight(self) * length.powi(3) / (48.0 * ei);
            if sag.is_nan() || sag > 0.1 * length {
                return fail(
                    "bridge.EI",
                    format!(
                        "the train's weight ({:.3e} N) at midspan would bend the beam by {sag:.3e} m, more than a tenth of its {} m span: linear beam theory does not hold there; check EI and the masses",
                        weight(self),
                        number(length)
                    ),
                );
            }
            let omega = |n: f64| (n * std::f64::consts::PI / length).powi(2) * (ei / m).sqrt();
            let (first, last) = (omega(1.0), omega(b.modes as f64));
            if !(first.is_finite() && first > 0.0 && last.is_finite()) {
                return fail(
                    "bridge.length",
                    format!(
                        "the beam's modal frequencies are not finite numbers (ω₁ = {first:e}, ω_{} = {last:e} rad/s): check length, EI and mass_per_length",
                        b.modes
                    ),
                );
            }
        }
        let end = self.end_time();
        if self.run.step > end {
            // As `run.end` shorter than a step is refused: a run of no whole step.
            return fail(
                "run.step",
                format!(
                    "a step of {} s is longer than the run, which ends at t = {} s: give a smaller run.step",
                    number(self.run.step),
                    number(end)
                ),
            );
        }
        let steps = end / self.run.step + self.lead_in_steps() as f64;
        if !end.is_finite() || steps.is_nan() || steps > MAX_STEPS {
            let until = if self.lead_in_steps() as f64 > 0.5 * steps {
                format!("after {} steps of run-in (track.run_in)", self.lead_in_steps())
            } else if self.run.end.is_some() {
                "run.end".to_string()
            } else {
                format!("when the last wheel leaves the bridge at train.speed {:e} m/s", self.train.speed_ms())
            };
            return fail(
                "run.step",
                format!(
                    "the run would take {steps:.3e} steps of {:e} s to reach t = {end:e} s ({until}), more than {MAX_STEPS:e}: give a larger run.step or an earlier run.end",
                    self.run.step
                ),
            );
        }
        Ok(())
    }

    /// What of `[track]` depends on the train and the run: the shortest length of the rail's shapes
    /// and of the wheels' defects against the distance the train covers in a step (the Vehicle FMU
    /// takes the profile as a parabola through three points of each step: at least
    /// [`STEPS_PER_WAVELENGTH`] steps per shortest length), and the wheels' contacts.
    fn validate_track(&self, t: &vbi_track::Track) -> Check {
        use vbi_track::spec::Irregularity;
        let mut lengths: Vec<(String, f64)> = Vec::new();
        if let Irregularity::Random(_) = t.irregularity {
            lengths.push(("track.wavelengths".into(), t.wavelengths[0]));
        }
        if let Some(w) = t.wavelength {
            lengths.push(("track.wavelength".into(), w));
        }
        lengths.extend(
            t.harmonic.iter().enumerate().map(|(k, h)| (format!("track.harmonic[{}].wavelength", k + 1), h.wavelength)),
        );
        lengths.extend(
            t.transition.iter().enumerate().map(|(k, s)| (format!("track.transition[{}].length", k + 1), s.length)),
        );
        let contacts = self.contact_count();
        for (k, w) in t.wheel.iter().enumerate() {
            let key = |s: &str| format!("track.wheel[{}].{s}", k + 1);
            let length = match w.defect {
                vbi_track::wheel::DefectKind::Eccentric => 2.0 * std::f64::consts::PI * w.radius,
                vbi_track::wheel::DefectKind::Oval => std::f64::consts::PI * w.radius,
                vbi_track::wheel::DefectKind::Flat => w.length.unwrap_or(0.0),
            };
            lengths.push((
                if w.defect == vbi_track::wheel::DefectKind::Flat { key("length") } else { key("radius") },
                length,
            ));
            if let Some(c) = &w.contacts {
                if c.is_empty() {
                    return fail(key("contacts"), "names no contact: leave it out for every contact");
                }
                if let Some(bad) = c.iter().find(|&&i| i > contacts) {
                    return fail(key("contacts"), format!("names contact {bad}, but the train has {contacts}"));
                }
            }
        }
        let travel = self.train.speed_ms() * self.run.step;
        for (key, length) in lengths {
            if length < STEPS_PER_WAVELENGTH * travel {
                return fail(
                    key,
                    format!(
                        "{} m is covered in {} steps of run.step = {} s at {} m/s: give at least {STEPS_PER_WAVELENGTH} steps (run.step ≤ {} s) or a longer length",
                        number(length),
                        number(length / travel),
                        number(self.run.step),
                        number(self.train.speed_ms()),
                        number(length / (STEPS_PER_WAVELENGTH * self.train.speed_ms()))
                    ),
                );
            }
        }
        Ok(())
    }

    fn validate_bridge(&self) -> Check {
        let b = &self.bridge;
        if b.bending_stiffness.is_some() && (b.youngs_modulus.is_some() || b.second_moment.is_some()) {
            return fail("bridge.EI", "give either EI or both E and I, not both");
        }
        if b.youngs_modulus.is_some() != b.second_moment.is_some() {
            let missing = if b.youngs_modulus.is_some() { "bridge.I" } else { "bridge.E" };
            return fail(missing, "E and I go together (or give EI)");
        }
        if b.model == BridgeModel::Beam {
            positive("bridge.length", required("bridge.length", b.length)?)?;
            within("bridge.length", b.length.unwrap_or(0.0), range::LENGTH)?;
            if let (Some(e), Some(i)) = (b.youngs_modulus, b.second_moment) {
                positive("bridge.E", e)?;
                positive("bridge.I", i)?;
                within("bridge.E", e, range::YOUNG)?;
                within("bridge.I", i, range::SECOND_MOMENT)?;
            } else {
                positive("bridge.EI", required("bridge.EI", b.bending_stiffness)?)?;
            }
            within("bridge.EI", b.ei().unwrap_or(0.0), range::BENDING)?;
            positive("bridge.mass_per_length", required("bridge.mass_per_length", b.mass_per_length)?)?;
            within("bridge.mass_per_length", b.mass_per_length.unwrap_or(0.0), range::MASS_PER_LENGTH)?;
        }
        if b.model != BridgeModel::Beam {
            let given = [
                ("bridge.length", b.length),
                ("bridge.EI", b.bending_stiffness),
                ("bridge.E", b.youngs_modulus),
                ("bridge.I", b.second_moment),
                ("bridge.mass_per_length", b.mass_per_length),
            ];
            if let Some((key, _)) = given.iter().find(|(_, v)| v.is_some()) {
                let why = match b.model {
                    BridgeModel::Modes => {
                        "imported modes carry their own length and frequencies: they take no beam properties; remove it"
                    }
                    BridgeModel::Frame => {
                        "a frame file's sections and nodes give the bridge: it takes no beam properties; remove it"
                    }
                    _ => {
                        "the tied-arch models are the Kuilenburgse spoorbrug from the thesis's data (App. M, N): they take no beam properties; remove it"
                    }
                };
                return fail(*key, why);
            }
        }
        self.validate_bridge_files()?;
        self.validate_points()?;
        if let Some(f) = b.max_frequency {
            if b.model == BridgeModel::Beam {
                return fail(
                    "bridge.max_frequency",
                    "belongs to the finite-element models; the beam keeps the lowest `modes`",
                );
            }
            positive("bridge.max_frequency", f)?;
            within("bridge.max_frequency", f, range::MAX_FREQUENCY)?;
        }
        if b.modes == 0 {
            return fail("bridge.modes", "must be at least 1, got 0");
        }
        if b.modes > MAX_MODES {
            return fail("bridge.modes", format!("must be at most {MAX_MODES}, got {}", b.modes));
        }
        if let Some([a_m, a_k]) = b.rayleigh {
            non_negative("bridge.rayleigh", a_m)?;
            non_negative("bridge.rayleigh", a_k)?;
            if a_m > 1e3 || a_k > 1.0 {
                return fail(
                    "bridge.rayleigh",
                    format!("[{}, {}]: a_M at most 1000 1/s, a_K at most 1 s", number(a_m), number(a_k)),
                );
            }
            if b.damping_ratio != 0.0 {
                return fail("bridge.rayleigh", "give either damping_ratio (every mode) or rayleigh, not both");
            }
        }
        non_negative("bridge.damping_ratio", b.damping_ratio)?;
        if b.damping_ratio >= 1.0 {
            return fail(
                "bridge.damping_ratio",
                format!("must be < 1 (underdamped modes), got {}", number(b.damping_ratio)),
            );
        }
        self.validate_integrator()
    }

    /// `modes_file` with `model = "modes"`, `frame_file` with `model = "frame"`, each file checked.
    fn validate_bridge_files(&self) -> Check {
        let b = &self.bridge;
        let (modes, frame) =
            (b.modes_data.is_some() || b.modes_file.is_some(), b.frame_data.is_some() || b.frame_file.is_some());
        match b.model {
            BridgeModel::Modes => {
                let Some(data) = &b.modes_data else {
                    return fail(
                        "bridge.modes_file",
                        "is required for model = \"modes\" (a JSON modes file, relative to the scenario)",
                    );
                };
                data.check().map_err(|f| ("bridge.modes_data".to_string(), f.to_string()))?;
                if frame {
                    return fail("bridge.frame_file", "belongs to model = \"frame\"");
                }
                if b.modes > data.modes.len() {
                    return fail(
                        "bridge.modes",
                        format!("{} modes asked, but the modes file has {}", b.modes, data.modes.len()),
                    );
                }
            }
            BridgeModel::Frame => {
                let Some(data) = &b.frame_data else {
                    return fail(
                        "bridge.frame_file",
                        "is required for model = \"frame\" (a TOML or JSON frame file, relative to the scenario)",
                    );
                };
                data.check().map_err(|f| ("bridge.frame_data".to_string(), f.to_string()))?;
                if modes {
                    return fail("bridge.modes_file", "belongs to model = \"modes\"");
                }
            }
            _ if modes => return fail("bridge.modes_file", "belongs to model = \"modes\""),
            _ if frame => return fail("bridge.frame_file", "belongs to model = \"frame\""),
            _ => {}
        }
        Ok(())
    }

    /// `points`: at most [`MAX_POINTS`], each on the track of the bridge.
    fn validate_points(&self) -> Check {
        let points = &self.bridge.points;
        if points.len() > MAX_POINTS {
            return fail("bridge.points", format!("at most {MAX_POINTS} points, got {}", points.len()));
        }
        let span = self.bridge.span().unwrap_or(f64::INFINITY);
        if let Some((k, x)) = points.iter().enumerate().find(|(_, x)| !(x.is_finite() && (0.0..=span).contains(*x))) {
            return fail(
                "bridge.points",
                format!("point {} at {} m is not on the bridge's track (0 to {} m)", k + 1, number(*x), number(span)),
            );
        }
        Ok(())
    }

    /// `integrator` and `hht_alpha`: HHT-α works on a finite-element bridge's full system, with
    /// Rayleigh damping (a modal ratio has no full-system matrix), the wheelsets in the vehicle.
    fn validate_integrator(&self) -> Check {
        let b = &self.bridge;
        if b.integrator != Integrator::Hht {
            if b.hht_alpha.is_some() {
                return fail("bridge.hht_alpha", "belongs to integrator = \"hht\"");
            }
            return Ok(());
        }
        if !b.is_finite_element() {
            return fail(
                "bridge.integrator",
                "\"hht\" integrates a finite-element model's full system (arch2d, arch3d, frame); the beam and imported modes are modal",
            );
        }
        if b.damping_ratio != 0.0 {
            return fail(
                "bridge.damping_ratio",
                "HHT-α's full system takes Rayleigh damping (rayleigh = [a_M, a_K]), not a modal ratio",
            );
        }
        if self.run.unsprung == UnsprungSide::Bridge {
            return fail(
                "run.unsprung",
                "\"bridge\" is modal only: with integrator = \"hht\" the vehicle carries the wheelsets",
            );
        }
        let alpha = b.hht_alpha.unwrap_or(THESIS_HHT_ALPHA);
        if !(-1.0 / 3.0..=0.0).contains(&alpha) {
            return fail(
                "bridge.hht_alpha",
                format!("must be in [-1/3, 0] (unconditionally stable, second order), got {}", number(alpha)),
            );
        }
        Ok(())
    }

    fn validate_train(&self) -> Check {
        let t = &self.train;
        match (t.speed, t.speed_kmh) {
            (Some(_), Some(_)) => {
                return fail("train.speed", "give either speed (m/s) or speed_kmh, not both");
            }
            (None, None) => return fail("train.speed", "is required (m/s), or give speed_kmh"),
            (Some(v), None) => positive("train.speed", v)?,
            (None, Some(v)) => positive("train.speed_kmh", v)?,
        }
        let key = if t.speed.is_some() { "train.speed" } else { "train.speed_kmh" };
        let speed = if t.speed.is_some() { range::SPEED } else { range::SPEED_KMH };
        within(key, t.speed.or(t.speed_kmh).unwrap_or(0.0), speed)?;
        if let Some(w) = t.wheelbase {
            if t.model != TrainModel::CoachAxles {
                return fail("train.wheelbase", "belongs to model = \"coach-axles\" (one contact per axle)");
            }
            within("train.wheelbase", w, (0.5, 5.0, "m", "a light-rail bogie to twice the longest freight bogie"))?;
        }
        if let Some(preset) = &t.preset {
            if !crate::consist::PRESETS.contains(&preset.as_str()) {
                return fail(
                    "train.preset",
                    format!("unknown preset `{preset}`; built in: {}", crate::consist::PRESETS.join(", ")),
                );
            }
            if !t.vehicle.is_empty() || !t.force.is_empty() {
                return fail(
                    "train.preset",
                    "a preset replaces [[train.vehicle]] and [[train.force]]: give one or the other",
                );
            }
            return Ok(());
        }
        if t.model != TrainModel::OneDof {
            return fail(
                "train.model",
                "[[train.vehicle]] entries are 1-DOF sprung masses; the 2dof, coach and coach-axles models need a preset (e.g. preset = \"virm6\")",
            );
        }
        if t.vehicle.len() + t.force.len() > MAX_CONTACTS {
            return fail(
                "train",
                format!(
                    "has {} vehicles and forces, more than the {MAX_CONTACTS} contacts a scenario may have",
                    t.vehicle.len() + t.force.len()
                ),
            );
        }
        if t.vehicle.is_empty() && t.force.is_empty() {
            return fail("train", "has nothing on it: add [[train.vehicle]] or [[train.force]] entries");
        }
        for (i, v) in t.vehicle.iter().enumerate() {
            let key = |k: &str| format!("train.vehicle[{}].{k}", i + 1);
            non_negative(&key("offset"), v.offset)?;
            positive(&key("mass"), v.mass)?;
            positive(&key("stiffness"), v.stiffness)?;
            non_negative(&key("damping"), v.damping)?;
            non_negative(&key("unsprung_mass"), v.unsprung_mass)?;
            within(&key("offset"), v.offset, range::OFFSET)?;
            within(&key("mass"), v.mass, range::MASS)?;
            within(&key("stiffness"), v.stiffness, range::STIFFNESS)?;
            within(&key("damping"), v.damping, range::DAMPING)?;
            within(&key("unsprung_mass"), v.unsprung_mass, range::UNSPRUNG)?;
        }
        for (i, f) in t.force.iter().enumerate() {
            let key = |k: &str| format!("train.force[{}].{k}", i + 1);
            non_negative(&key("offset"), f.offset)?;
            if !f.force.is_finite() {
                return fail(key("force"), format!("must be a finite number, got {}", number(f.force)));
            }
            within(&key("offset"), f.offset, range::OFFSET)?;
            within(&key("force"), f.force, range::FORCE)?;
        }
        Ok(())
    }

    fn validate_run(&self) -> Check {
        self.run.validate()?;
        positive("reference.rtol", self.reference.rtol)?;
        within("reference.rtol", self.reference.rtol, (1e-14, 0.1, "", "the rounding of double precision to a tenth"))?;
        positive("reference.atol", self.reference.atol)?;
        within("reference.atol", self.reference.atol, (1e-30, 1.0, "", "far below any displacement to one"))
    }
}

impl crate::file::Run {
    /// Checks the `[run]` keys; the error is (dotted key, reason).
    pub fn validate(&self) -> Check {
        let r = self;
        positive("run.step", r.step)?;
        if let Some(end) = r.end {
            positive("run.end", end)?;
            if end < r.step {
                return fail("run.end", format!("must be at least one step ({} s), got {end}", r.step));
            }
        }
        if r.extrapolation > 2 {
            return fail("run.extrapolation", format!("must be 0, 1 or 2, got {}", r.extrapolation));
        }
        positive("run.relaxation", r.relaxation)?;
        if r.relaxation > 1.0 {
            return fail("run.relaxation", format!("must be in (0, 1], got {}", number(r.relaxation)));
        }
        positive("run.tolerance", r.tolerance)?;
        if r.max_iterations == 0 {
            return fail("run.max_iterations", "must be at least 1, got 0");
        }
        if let Some(order) = &r.order {
            if let Some((k, name)) = order.iter().enumerate().find(|(k, n)| order[..*k].contains(n)) {
                return fail(format!("run.order[{}]", k + 1), format!("names `{name}` twice"));
            }
        }
        non_negative("run.gravity", r.gravity)?;
        within("run.gravity", r.gravity, range::GRAVITY)
    }
}

impl Scenario {
    /// The macro steps the train runs on the approach track before its first contact reaches x = 0
    /// (`[track] run_in` at the train's speed, rounded up to whole steps so that t = 0 is a
    /// communication point); 0 without `[track]`.
    pub fn lead_in_steps(&self) -> usize {
        match &self.track {
            Some(t) => {
                let steps = (t.run_in() / self.train.speed_ms() / self.run.step * (1.0 - 1e-12)).ceil();
                if steps.is_finite() && steps >= 0.0 { steps.min(MAX_STEPS) as usize } else { 0 }
            }
            None => 0,
        }
    }

    /// The time the run starts at, s: 0, or before it the run-in's steps.
    pub fn start_time(&self) -> f64 {
        -(self.lead_in_steps() as f64) * self.run.step
    }

    /// The end time: `run.end`, or when the last contact has left the bridge.
    pub fn end_time(&self) -> f64 {
        self.run.end.unwrap_or_else(|| {
            let last = self.contact_offsets().into_iter().fold(0.0, f64::max);
            (last + self.bridge.span().unwrap_or(0.0)) / self.train.speed_ms()
        })
    }
}
