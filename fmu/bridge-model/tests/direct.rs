//! The Bridge FMU's second method (`integrator = "hht"`), stepped through its FMI model one
//! communication step at a time with the loads at each step's end set afterwards, against the
//! full system's own HHT-α loop (`FullSystem::passage`, the loads known in advance): the same
//! method, two codes, so they agree to rounding; and a run split by a saved state and restarted
//! gives the same bits.

use vbi_bridge_model::BridgeFmu;
use vbi_fmi2::Model;
use vbi_scenario::Scenario;
use vbi_structure::arch::{Arch, frame_of};
use vbi_structure::hht::{Hht, MovingForces};

const STEP: f64 = 2e-3;
const ALPHA: f64 = -0.1;
const RAYLEIGH: [f64; 2] = [0.1, 1e-3];

/// The shipped 2-DOF scenario over `model`, integrated by HHT-α.
fn config(model: &str) -> String {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/virm6-2dof-{model}.toml"));
    let base = std::fs::read_to_string(path).unwrap();
    base.replace("max_frequency = 30.0", &format!("integrator = \"hht\"\nhht_alpha = {ALPHA}\nrayleigh = {RAYLEIGH:?}"))
}

/// How far before the bridge the first load starts, m: the full system's loop starts at rest with
/// no acceleration, the FMU in equilibrium with the loads, and the 3D track's end (on the end cross
/// girder) is free to move, so a load at x = 0 at t = 0 would start them differently.
const LEAD: f64 = 0.5;

/// The bogies' static loads, as the test of the modal superposition against HHT takes them,
/// starting [`LEAD`] before the bridge.
fn loads(scenario: &Scenario) -> MovingForces {
    let forces = MovingForces {
        offsets: scenario.contact_offsets(),
        forces: scenario.static_bogie_loads().unwrap(),
        speed: scenario.train.speed_ms(),
    };
    MovingForces { offsets: forces.offsets.iter().map(|o| o + LEAD).collect(), ..forces }
}

/// Value references: parameters, then per contact x, force, u, v, a, then midspan.u.
struct Layout {
    contacts: usize,
}

impl Layout {
    fn x(&self, i: usize) -> usize {
        5 + 5 * i
    }
    fn force(&self, i: usize) -> usize {
        6 + 5 * i
    }
    fn u(&self, i: usize) -> usize {
        7 + 5 * i
    }
    fn midspan_u(&self) -> usize {
        5 + 5 * self.contacts
    }
}

/// What [`step`] reads before stepping: midspan.u, quarter.u, and contact 1's u, v, a.
type Readings = [f64; 5];

/// Sets the positions and loads at t_k, reads the [`Readings`], and steps.
fn step(fmu: &mut BridgeFmu, layout: &Layout, forces: &MovingForces, k: usize) -> Readings {
    let t = k as f64 * STEP;
    for i in 0..layout.contacts {
        fmu.set_real(layout.x(i), forces.speed * t - forces.offsets[i]);
        fmu.set_real(layout.force(i), forces.forces[i]);
    }
    let (m, u) = (layout.midspan_u(), layout.u(0));
    let readings = [m, m + 1, u, u + 1, u + 2].map(|vr| fmu.get_real(vr));
    fmu.do_step(t, STEP).unwrap();
    readings
}

#[test]
fn the_fmu_s_hht_steps_are_the_full_system_s_on_the_2d_arch() {
    against_the_full_system("arch2d", Arch::Plane);
}

#[test]
fn the_fmu_s_hht_steps_are_the_full_system_s_on_the_3d_arch() {
    against_the_full_system("arch3d", Arch::Space);
}

fn against_the_full_system(name: &str, model: Arch) {
    let text = config(name);
    let scenario = Scenario::parse(&text, "hht.toml").unwrap();
    let forces = loads(&scenario);
    let layout = Layout { contacts: forces.forces.len() };
    let mut fmu = BridgeFmu::from_config(&text).unwrap();
    let (frame, track) = frame_of(model);
    let system = frame.full_system(&track).unwrap();
    let span = system.span();
    let end = (span + forces.offsets.iter().copied().fold(0.0, f64::max)) / forces.speed;
    let steps = (end / STEP).round() as usize;
    let method = Hht { alpha: ALPHA, rayleigh: RAYLEIGH, step: STEP };
    let expected = system.passage(&forces, method, steps as f64 * STEP, &[0.5 * span, 0.25 * span]).unwrap();
    let ours: Vec<Readings> = (0..=steps).map(|k| step(&mut fmu, &layout, &forces, k)).collect();
    for (j, name) in ["midspan", "quarter"].iter().enumerate() {
        let peak = expected[j].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let worst = ours.iter().zip(&expected[j]).map(|(a, b)| (a[j] - b).abs()).fold(0.0, f64::max);
        println!(
            "{model:?}, HHT α = {ALPHA}: peak {name} {:.4} mm, FMU against the full system's loop {worst:.2e} m",
            peak * 1e3
        );
        // Two codes of one method: the same to rounding (1e-9 of the peak over some 10⁴ steps).
        assert!(peak > 0.01 && worst < 1e-9 * peak, "{name}: peak {peak}, worst difference {worst}");
    }
    // The rail under contact 1, moving: its v and a are the total time derivatives of its u and v
    // (convective terms included), to the central differences' O(h²), away from the supports. (On the
    // 3D arch the full system's high modes ring under the wheels, which differences at 2 ms do not
    // resolve: a is 15 % off them there, v 1.2 %; on the 2D arch 2 % and 0.05 %.)
    let x = |k: usize| forces.speed * k as f64 * STEP - forces.offsets[0];
    let inner: Vec<usize> = (1..steps).filter(|&k| x(k) > 2.0 && x(k) < span - 2.0).collect();
    for (of, d, name) in [(2, 3, "v"), (3, 4, "a")] {
        let peak = inner.iter().fold(0.0f64, |m, &k| m.max(ours[k][d].abs()));
        let worst = inner
            .iter()
            .map(|&k| ((ours[k + 1][of] - ours[k - 1][of]) / (2.0 * STEP) - ours[k][d]).abs())
            .fold(0.0, f64::max);
        println!(
            "{model:?}: contact 1's {name} against the difference of its history: {worst:.2e} of a peak {peak:.3e}"
        );
        let checked = name == "v" || model == Arch::Plane;
        assert!(peak > 0.0 && (!checked || worst < 0.05 * peak), "{name}: {worst} of {peak}");
    }
}

#[test]
fn a_run_split_by_a_saved_state_gives_the_same_bits() {
    let text = config("arch2d");
    let scenario = Scenario::parse(&text, "hht.toml").unwrap();
    let forces = loads(&scenario);
    let layout = Layout { contacts: forces.forces.len() };
    let (split, steps) = (900, 1200);
    let mut whole = BridgeFmu::from_config(&text).unwrap();
    let straight: Vec<f64> = (0..steps).map(|k| step(&mut whole, &layout, &forces, k)[0]).collect();
    let mut first = BridgeFmu::from_config(&text).unwrap();
    for k in 0..split {
        step(&mut first, &layout, &forces, k);
    }
    let bytes = postcard::to_stdvec(&first).unwrap();
    let saved: BridgeFmu = postcard::from_bytes(&bytes).unwrap();
    let second = BridgeFmu::from_config(&text).unwrap();
    second.fits(&saved).unwrap();
    let mut restored = saved;
    second.keep_configuration(&mut restored);
    let resumed: Vec<f64> = (split..steps).map(|k| step(&mut restored, &layout, &forces, k)[0]).collect();
    assert!(straight[split..].iter().any(|u| u.abs() > 1e-3), "the train is on the span by then");
    for (k, (a, b)) in straight[split..].iter().zip(&resumed).enumerate() {
        assert_eq!(a.to_bits(), b.to_bits(), "step {}: {a} straight, {b} resumed", split + k);
    }
}
