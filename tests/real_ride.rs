//! The real ride through both FMUs (`vbi run`): the rail's profile reaches the vehicle as a
//! displacement with its time derivatives, against independent solutions of the vehicle's response,
//! the axles' geometric filtering, the superposition of the rail's part and the bridge's part, and a
//! smooth `[track]` leaving the passage as it was.

use std::f64::consts::PI;
use std::path::Path;
use std::process::Command;

use nalgebra::{Complex, DMatrix, DVector};

const VIRM_SPEED: f64 = 125.0 / 3.6;

/// A CSV of `vbi run`: header and rows.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn column(&self, name: &str) -> Vec<f64> {
        let k = self.header.iter().position(|n| n == name).unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|r| r[k]).collect()
    }

    /// vehicle.body[1].a before t = 0 (the run-in).
    fn passage_before(&self) -> Vec<f64> {
        let k = self.header.iter().position(|n| n == "vehicle.body[1].a").unwrap();
        self.rows.iter().filter(|r| r[0] < 0.0).map(|r| r[k]).collect()
    }

    /// The rows at t ≥ 0 (the passage; before it, the run-in).
    fn passage(&self) -> Table {
        let rows = self.rows.iter().filter(|r| r[0] >= 0.0).cloned().collect();
        Table { header: self.header.clone(), rows }
    }
}

/// `vbi run` of a scenario text with options; the CSV.
fn run(text: &str, options: &[&str]) -> Table {
    let dir = tempfile::tempdir().unwrap();
    let (scenario, csv) = (dir.path().join("s.toml"), dir.path().join("run.csv"));
    std::fs::write(&scenario, text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .arg("run")
        .arg(&scenario)
        .args(["--quiet", "--out"])
        .arg(&csv)
        .args(options)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    read(&csv)
}

fn read(csv: &Path) -> Table {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    Table { header, rows: lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect() }
}

fn peak(values: &[f64]) -> f64 {
    values.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn shipped(name: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(name)).unwrap()
}

/// One 1-DOF sprung mass (m, k, c: 10 % of critical) at 100 km/h, far out on the approach track.
fn sprung_mass(track: &str) -> String {
    format!(
        "[bridge]\nlength = 25.0\nEI = 8.323e9\nmass_per_length = 2303.0\n[train]\nspeed = 27.78\n\
         [[train.vehicle]]\nmass = 5750.0\nstiffness = 1.595e6\ndamping = 19152.0\n[track]\nrun_in = 1000.0\n{track}"
    )
}

/// |x / r| of a sprung mass on a rail moving as r e^{iωt}: √((k² + c²ω²) / ((k − mω²)² + c²ω²)).
fn transmissibility(omega: f64) -> f64 {
    let (m, k, c) = (5750.0, 1.595e6, 19152.0);
    ((k * k + (c * omega).powi(2)) / ((k - m * omega * omega).powi(2) + (c * omega).powi(2))).sqrt()
}

/// The steady state of the sprung mass over the last 11 s of a 36 s run-in (the free motion has
/// decayed by e⁻⁴⁰ by then): its amplitude of displacement and acceleration against the
/// transmissibility, to 1e-4 and 2e-4 (the samples every 1 ms miss a crest by less than 1e-5; the
/// rail's parabola per step is exact to (ωh)³ / 12).
fn check_steady_state(table: &Table, omega: f64, amplitude: f64) {
    let window: Vec<&Vec<f64>> = table.rows.iter().filter(|r| r[0] > -12.0 && r[0] < -1.0).collect();
    let (iu, ia) = (table.header.iter().position(|n| n == "vehicle.body[1].u").unwrap(), 5);
    assert_eq!(table.header[ia], "vehicle.body[1].a");
    let u = peak(&window.iter().map(|r| r[iu]).collect::<Vec<_>>());
    let a = peak(&window.iter().map(|r| r[ia]).collect::<Vec<_>>());
    let expected = transmissibility(omega) * amplitude;
    assert!((u / expected - 1.0).abs() < 1e-4, "displacement amplitude {u:e} against {expected:e}");
    assert!((a / (omega * omega * expected) - 1.0).abs() < 2e-4, "acceleration amplitude {a:e}");
}

/// A harmonic rail of 20 m at 27.78 m/s (1.39 Hz, below the mass's 2.65 Hz).
#[test]
fn a_harmonic_rail_moves_a_sprung_mass_by_its_transmissibility() {
    let table = run(&sprung_mass("irregularity = \"harmonic\"\nwavelength = 20.0\namplitude = 0.002\n"), &[]);
    check_steady_state(&table, 2.0 * PI * 27.78 / 20.0, 0.002);
}

/// An eccentric wheel (thesis eq. D.55, n = 1, R = 0.46 m): the axle moves by dR sin(v t / R), at
/// 9.6 Hz here, far above the mass's own frequency.
#[test]
fn an_eccentric_wheel_moves_the_mass_as_eq_d55_says() {
    let table = run(&sprung_mass("[[track.wheel]]\ndefect = \"eccentric\"\ndepth = 5e-4\n"), &[]);
    check_steady_state(&table, 27.78 / 0.46, 5e-4);
}

/// The settled embankment (a ramp of 10 mm over 20 m before the bridge): far out on it the train
/// rests 10 mm lower (its static equilibrium on the rail there: it started settled), and on the
/// bridge the ramp is gone.
#[test]
fn a_settled_embankment_lowers_the_train_before_the_bridge() {
    let text = sprung_mass("[[track.transition]]\nat = \"entry\"\nshape = \"ramp\"\ndepth = 0.01\nlength = 20.0\n");
    let table = run(&text, &[]);
    let u = table.column("vehicle.body[1].u");
    let t = table.column("time");
    let before = u[t.iter().position(|t| *t >= -20.0).unwrap()];
    assert!((before + 0.01).abs() < 1e-9, "{before}");
}

/// The VIRM-6 on axles (`coach-axles`) over the 2D arch on a harmonic rail of amplitude 1 mm, less
/// the same passage on a smooth rail: with a wavelength of two wheelbases (5 m) a bogie's axles move
/// in opposition, its frame pitches but does not bounce, and the body above each bogie's centre
/// stays almost still; with one wheelbase (2.5 m) they move together. The Wb-free RMS of the body
/// above each of the twelve bogies: under 2 % of the in-phase case.
#[test]
fn the_wheelbase_filters_a_rail_of_two_wheelbases() {
    let base = shipped("virm6-coach-arch2d.toml").replace("model = \"coach\"", "model = \"coach-axles\"");
    let harmonic =
        |w: f64| format!("{base}\n[track]\nirregularity = \"harmonic\"\nwavelength = {w}\namplitude = 0.001\n");
    let smooth = run(&format!("{base}\n[track]\n"), &[]);
    let rms_above_bogies = |table: &Table| -> Vec<f64> {
        (0..12)
            .map(|b| {
                let (front, rear) = (2 * b + 1, 2 * b + 2);
                let (f, r) = (
                    table.column(&format!("vehicle.body[{front}].a")),
                    smooth.column(&format!("vehicle.body[{front}].a")),
                );
                let (g, s) = (
                    table.column(&format!("vehicle.body[{rear}].a")),
                    smooth.column(&format!("vehicle.body[{rear}].a")),
                );
                let d: Vec<f64> = (0..f.len()).map(|k| 0.5 * (f[k] + g[k]) - 0.5 * (r[k] + s[k])).collect();
                (d.iter().map(|v| v * v).sum::<f64>() / d.len() as f64).sqrt()
            })
            .collect()
    };
    let (together, opposed) =
        (rms_above_bogies(&run(&harmonic(2.5), &[])), rms_above_bogies(&run(&harmonic(5.0), &[])));
    for b in 0..12 {
        println!("bogie {}: {:.3e} at one wheelbase, {:.3e} at two", b + 1, together[b], opposed[b]);
        assert!(together[b] > 1e-3 && opposed[b] < 0.02 * together[b], "bogie {}", b + 1);
    }
}

/// The coupled system is linear: the VIRM-6 coaches over the 2D arch on a German low-disturbance
/// rail, less the rail's part alone (gravity 0), is the passage without any `[track]` to 1e-9 of each
/// column's peak; a smooth rail with a run-in gives that passage from t = 0 to 1e-10 (the train rested
/// on the approach track until then; the steps' times are the same numbers, the FMUs' step caches
/// are not, hence rounding); and a `[track]` with nothing in it and no run-in changes no byte.
#[test]
fn the_rail_and_the_bridge_superpose() {
    let base = shipped("virm6-coach-arch2d.toml");
    let plain = run(&base, &[]);
    let rough = format!("{base}\n[track]\nirregularity = \"german-low\"\nseed = 5\nrun_in = 100.0\n");
    let total = run(&rough, &[]);
    let rail_alone = run(&rough.replace("[run]\n", "[run]\ngravity = 0.0\n"), &[]);
    let smooth = run(&format!("{base}\n[track]\nrun_in = 100.0\n"), &[]).passage();
    let (total, rail_alone) = (total.passage(), rail_alone.passage());
    assert_eq!(total.rows.len(), plain.rows.len());
    for name in plain.header.iter().skip(1) {
        let (p, s) = (plain.column(name), smooth.column(name));
        let (t, r) = (total.column(name), rail_alone.column(name));
        let scale = peak(&p).max(1e-12);
        let superposed = (0..p.len()).map(|k| (t[k] - r[k] - p[k]).abs()).fold(0.0, f64::max);
        let rested = (0..p.len()).map(|k| (s[k] - p[k]).abs()).fold(0.0, f64::max);
        assert!(
            superposed <= 1e-9 * scale,
            "{name}: rough − rail alone differs from the passage by {superposed:e} of {scale:e}"
        );
        assert!(rested <= 1e-10 * scale, "{name}: after the run-in the passage differs by {rested:e} of {scale:e}");
    }
    let empty = run(&format!("{base}\n[track]\nrun_in = 0.0\n"), &[]);
    assert_eq!(empty.rows, plain.rows);
}

/// The VIRM coach's vertical equations (thesis App. C.3.3, Fig. C.8) assembled here, apart from the
/// Vehicle FMU: dofs body bounce and pitch and the two frames; the rail under the rear bogie is the
/// front's delayed by 2 l_h / v. The body above the front and the rear bogie as transfer functions of
/// the rail's height at the front: acceleration per metre at angular frequency ω.
fn coach_transfer(coach: &vbi_scenario::Coach, omega: f64, speed: f64) -> [Complex<f64>; 2] {
    let lh = 0.5 * (coach.bogies[1].offset - coach.bogies[0].offset);
    let (m, i) = (coach.body_mass, coach.pitch_inertia);
    let mut mass = DMatrix::<Complex<f64>>::zeros(4, 4);
    let mut stiffness = DMatrix::<Complex<f64>>::zeros(4, 4);
    let mut force = DVector::<Complex<f64>>::zeros(4);
    mass[(0, 0)] = m.into();
    mass[(1, 1)] = i.into();
    let c = |k: f64, d: f64| Complex::new(k, omega * d);
    for (b, xi) in [(0usize, lh), (1, -lh)] {
        let bogie = &coach.bogies[b];
        let (s, p) =
            (c(bogie.secondary.stiffness, bogie.secondary.damping), c(bogie.primary.stiffness, bogie.primary.damping));
        mass[(2 + b, 2 + b)] = bogie.frame_mass.into();
        // Secondary between the body point u + ξ φ and the frame; primary between the frame and the rail.
        let body = [(0usize, 1.0), (1, xi)];
        for (r, wr) in body {
            for (q, wq) in body {
                stiffness[(r, q)] += s * wr * wq;
            }
            stiffness[(r, 2 + b)] -= s * wr;
            stiffness[(2 + b, r)] -= s * wr;
        }
        stiffness[(2 + b, 2 + b)] += s + p;
        let delay = Complex::new(0.0, -omega * (lh - xi) / speed).exp();
        force[2 + b] += p * delay;
    }
    let dynamic = stiffness - mass * Complex::from(omega * omega);
    let x = dynamic.lu().solve(&force).expect("not singular");
    let a = |xi: f64| -(x[0] + x[1] * xi) * omega * omega;
    [a(lh), a(-lh)]
}

/// The Wb-weighted RMS of the body above a bogie on a random rail, two ways: the co-simulation of a
/// VIRM-6 (coach model, 125 km/h) on 2 km of approach track, four seeds of the German
/// high-disturbance rail; and the spectral integral σ² = ∫ |W_b(f)|² |H(f)|² S_r(f) df with the
/// rail's spectrum in time S_r(f) = 2π S(Ω = 2π f / v) / v over the band (1 to 120 m) and H the
/// coach's transfer function assembled above. The coaches' body points averaged, 1 400 s of ride in
/// all: the estimate's scatter is some 5 %; within 15 %.
#[test]
fn a_random_rail_gives_the_spectral_wb_rms() {
    let base = shipped("virm6-coach-arch2d.toml");
    let spectrum = vbi_scenario::track::Spectrum::GermanHigh;
    let consist = vbi_scenario::virm6();
    let v = VIRM_SPEED;
    // The integral, per body point (front and rear of each coach), on a fine logarithmic grid.
    let (f0, f1, panels) = (v / 120.0, v / 1.0, 20_000);
    let mut expected = [0.0; 12];
    for k in 0..panels {
        let f = f0 * (f1 / f0).powf((k as f64 + 0.5) / panels as f64);
        let df = f * (f1 / f0).ln() / panels as f64;
        let rail = 2.0 * PI * spectrum.density(2.0 * PI * f / v) / v;
        let wb = vbi_comfort::weighting::WB_ISO.magnitude(f).powi(2);
        for (j, coach) in consist.coaches.iter().enumerate() {
            let h = coach_transfer(coach, 2.0 * PI * f, v);
            for b in 0..2 {
                expected[2 * j + b] += wb * h[b].norm_sqr() * rail * df;
            }
        }
    }
    let mut simulated = [0.0; 12];
    let seeds = 4;
    for seed in 1..=seeds {
        let text = format!("{base}\n[track]\nirregularity = \"german-high\"\nseed = {seed}\nrun_in = 2000.0\n");
        let table = run(&text, &[]);
        // The ride on the approach track, once the start has died away (10 s).
        let t = table.column("time");
        let first = t.iter().position(|s| *s >= t[0] + 10.0).unwrap();
        let last = t.iter().position(|t| *t >= 0.0).unwrap();
        for (b, s) in simulated.iter_mut().enumerate() {
            let a = table.column(&format!("vehicle.body[{}].a", b + 1));
            let wb = vbi_comfort::weighting::WB_ISO.apply(&a[first..last], 1e-3);
            *s += wb.iter().map(|v| v * v).sum::<f64>() / wb.len() as f64 / seeds as f64;
        }
    }
    let (e, s) = (expected.iter().sum::<f64>() / 12.0, simulated.iter().sum::<f64>() / 12.0);
    println!("Wb RMS above a bogie: spectral {:.4} m/s², co-simulated {:.4} m/s²", e.sqrt(), s.sqrt());
    assert!((s.sqrt() / e.sqrt() - 1.0).abs() < 0.15, "{} against {}", s.sqrt(), e.sqrt());
}

/// `vbi profile`: the harmonic rail as its closed form a sin(2π x / λ) at every x written (from where
/// the last contact starts to where the front is when the last wheel leaves), a random rail's bytes fixed by
/// its seed and changed by `--seed`, and bad options refused.
#[test]
fn vbi_profile_writes_the_rail() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path
    };
    let profile = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_vbi")).arg("profile").args(args).output().unwrap();
        (
            out.status.success(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let harmonic = write("h.toml", &sprung_mass("irregularity = \"harmonic\"\nwavelength = 20.0\namplitude = 0.002\n"));
    let (ok, text, err) = profile(&[harmonic.to_str().unwrap(), "--dx", "0.5"]);
    assert!(ok, "{err}");
    let rows: Vec<(f64, f64)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let (x, z) = l.split_once(',').unwrap();
            (x.parse().unwrap(), z.parse().unwrap())
        })
        .collect();
    assert_eq!(text.lines().next(), Some("x,z"));
    // From where the last contact starts (the run-in in whole 1 ms steps) to 25 m, every 0.5 m.
    let start = -(1000.0f64 / 27.78 / 1e-3).ceil() * 1e-3 * 27.78;
    assert!((rows[0].0 - start).abs() < 1e-9 && (25.0 - rows.last().unwrap().0) < 0.5, "{:?}", (rows[0], rows.last()));
    for (x, z) in &rows {
        assert!((z - 0.002 * (2.0 * PI * x / 20.0).sin()).abs() < 1e-15, "x = {x}: {z}");
    }
    let random = write("r.toml", &sprung_mass("irregularity = \"german-low\"\nseed = 4\n"));
    let r = random.to_str().unwrap();
    let (a, b, c) = (profile(&[r]).1, profile(&[r]).1, profile(&[r, "--seed", "5"]).1);
    assert!(a == b && a != c && a.lines().count() > 20_000);
    for (bad, says) in [
        (vec!["--dx", "0"], "--dx"),
        (vec!["--from", "5", "--to", "1"], "from < to"),
        (vec!["--out", r], "is an input of this command"),
    ] {
        let (ok, _, err) = profile(&[&[r][..], &bad[..]].concat());
        assert!(!ok && err.contains(says), "{bad:?}: {err}");
    }
    let (ok, _, err) = profile(&[concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/demo.toml")]);
    assert!(!ok && err.contains("has no [track]"), "{err}");
}

/// Where the model stops: a wheel flat (50 mm) under the first axle of the VIRM-6 on axles at
/// 125 km/h, ridden at 0.1 ms, pulls the wheel load below zero as the wheelset drops into it (the
/// rigid wheel–rail contact cannot lift off): the run stops with that error, not with exit 0.
#[test]
fn a_wheel_that_would_lift_off_stops_the_run() {
    let text = shipped("virm6-coach-25m.toml")
        .replace("model = \"coach\"", "model = \"coach-axles\"")
        .replace("step = 0.001", "step = 0.0001")
        + "\n[track]\nrun_in = 10.0\n[[track.wheel]]\ndefect = \"flat\"\nlength = 0.05\ncontacts = [1]\n";
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("flat.toml");
    std::fs::write(&scenario, text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .arg("run")
        .arg(&scenario)
        .args(["--quiet", "--out"])
        .arg(dir.path().join("flat.csv"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && stderr.contains("lifts off the rail"), "{stderr}");
    assert!(stderr.contains("vehicle.contact[1].force"), "{stderr}");
}

/// A run-in in the other outputs: `--every 7` keeps a row at t = 0 (the run-in is taken in whole
/// multiples of it), and the scenario's .ssp starts where the scenario does (its DefaultExperiment's
/// startTime), so `vbi run` of the .ssp rides the run-in too.
#[test]
fn the_run_in_reaches_every_output() {
    let text = shipped("thesis-e1-single-25m.toml") + "\n[track]\nirregularity = \"german-low\"\nrun_in = 50.0\n";
    let every = run(&text, &["--every", "7"]);
    let t = every.column("time");
    assert!(t.contains(&0.0) && t[0] < -1.8, "{:?}", &t[..3]);
    let dir = tempfile::tempdir().unwrap();
    let (scenario, ssp) = (dir.path().join("s.toml"), dir.path().join("s.ssp"));
    std::fs::write(&scenario, &text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .arg("run")
        .arg(&scenario)
        .args(["--quiet", "--out", "/dev/null", "--ssp"])
        .arg(&ssp)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = dir.path().join("ssp.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .arg("run")
        .arg(&ssp)
        .args(["--quiet", "--variables", "vehicle.body[1].a", "--out"])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let table = read(&csv);
    let t = table.column("time");
    let start = -(50.0f64 / 27.78 / 1e-3).ceil() * 1e-3;
    assert!((t[0] - start).abs() < 1e-9 && t.contains(&0.0), "{} against {start}", t[0]);
    // The train rode the rough approach: its body moves before t = 0.
    assert!(peak(&table.passage_before()) > 1e-3);
}
