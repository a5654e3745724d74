//! The co-simulation's invariants as properties (issue 12, item 3): random beams and trains through
//! both FMUs with the default coupling, 32 cases each in the fast tier (`PROPTEST_CASES` raises it; a failing case is
//! shrunk and printed with its inputs).
//! - The response is linear in gravity: twice g gives twice every output, to rounding.
//! - A force creeping over a beam gives its static deflection, P L³ / 48 EI at midspan, within
//!   what its speed parameter and the modal truncation leave.
//! - The co-simulation agrees with the reference solution within the error its macro step
//!   predicts (the convergence study's constant at H = 1 ms, with a margin).
//! - A suspension made very stiff tends to the moving mass (the same mass as wheelsets that follow
//!   the rail).
//! - A symmetric bridge crossed in the other direction gives the same midspan history.
//! - An undamped train standing on an undamped beam, its weight put on at t = 0, keeps the energy
//!   of the two FMUs (the Vehicle FMU's includes its weight's potential) at zero under the implicit
//!   scheme, up to the interface residual and the interface polynomials' error.

mod common;

use proptest::prelude::*;
use vbi::coupled::{ScenarioFmus, scheme_of};
use vbi::standing::StandingEnergy;
use vbi_cosim::observer::{Column, Recorder};
use vbi_cosim::simulate;
use vbi_scenario::Scenario;
use vbi_verification::report::peak;

fn cases() -> ProptestConfig {
    common::proptest_config(32)
}

/// A simply supported beam: span, EI, mass per length, damping ratio.
#[derive(Clone, Copy, Debug)]
struct Beam {
    length: f64,
    ei: f64,
    mass: f64,
    damping: f64,
}

impl Beam {
    /// The first natural frequency, Hz (App. D.3).
    fn first_frequency(&self) -> f64 {
        std::f64::consts::PI / (2.0 * self.length * self.length) * (self.ei / self.mass).sqrt()
    }
}

/// A 1-DOF sprung mass: offset behind the first, mass, stiffness, damping.
#[derive(Clone, Copy, Debug)]
struct Mass {
    offset: f64,
    mass: f64,
    stiffness: f64,
    damping: f64,
}

fn beam() -> impl Strategy<Value = Beam> {
    (10.0..50.0f64, 2.0..8.0f64, 2000.0..8000.0f64, 0.0..0.05f64).prop_map(|(length, f1, mass, damping)| {
        // EI from the first frequency: f₁ = π / 2L² √(EI / m).
        let ei = mass * (2.0 * length * length * f1 / std::f64::consts::PI).powi(2);
        Beam { length, ei, mass, damping }
    })
}

fn masses() -> impl Strategy<Value = Vec<Mass>> {
    prop::collection::vec((0.0..10.0f64, 2000.0..30000.0f64, 0.5..8.0f64, 0.0..0.3f64), 1..3).prop_map(|m| {
        let mut offset = 0.0;
        m.into_iter()
            .enumerate()
            .map(|(i, (gap, mass, f, zeta))| {
                offset += if i == 0 { 0.0 } else { gap };
                // Stiffness and damping from the mass's own frequency and damping ratio.
                let stiffness = mass * (2.0 * std::f64::consts::PI * f).powi(2);
                Mass { offset, mass, stiffness, damping: 2.0 * zeta * (stiffness * mass).sqrt() }
            })
            .collect()
    })
}

/// The scenario text of a beam, a speed, a train (masses or one force) and a run.
fn scenario(beam: &Beam, speed: f64, train: &str, gravity: f64, step: f64, end: f64) -> Scenario {
    let text = format!(
        "[bridge]\nlength = {}\nEI = {:e}\nmass_per_length = {}\nmodes = 10\ndamping_ratio = {}\n\n\
         [train]\nspeed = {speed}\n{train}\n[run]\nstep = {step}\nend = {end}\ngravity = {gravity}\n",
        beam.length, beam.ei, beam.mass, beam.damping
    );
    Scenario::parse(&text, "case.toml").unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn vehicles(masses: &[Mass]) -> String {
    masses
        .iter()
        .map(|m| {
            format!(
                "[[train.vehicle]]\noffset = {}\nmass = {}\nstiffness = {:e}\ndamping = {}\n",
                m.offset, m.mass, m.stiffness, m.damping
            )
        })
        .collect()
}

/// The recorded columns of a run with the scenario's own coupling (cases of one structure share
/// their FMUs in the cache).
fn run(s: &Scenario, names: &[&str]) -> Vec<Vec<f64>> {
    let fmus = ScenarioFmus::new(s).unwrap();
    let mut sim = fmus.system(false).unwrap();
    let columns = names.iter().map(|n| Column::of(&sim, n).unwrap()).collect();
    let mut recorder = Recorder::in_memory(columns, 1);
    let mut scheme = scheme_of(&s.run, sim.names()).unwrap();
    simulate(&mut sim, scheme.as_mut(), s.run.step, s.end_time(), &mut [&mut recorder], |_, _| {}).unwrap();
    recorder.finish().unwrap();
    let rows: Vec<Vec<f64>> = recorder.rows().map(|r| r.to_vec()).collect();
    (1..=names.len()).map(|c| rows.iter().map(|r| r[c]).collect()).collect()
}

/// A train of the thesis's kinds: explicit 1-DOF masses, or the VIRM-6 as 2-DOF bogies or coaches.
#[derive(Clone, Debug)]
enum Train {
    Masses(Vec<Mass>),
    Virm6(&'static str),
}

/// A beam for the VIRM-6 (391 t): span 20–50 m, f₁ 3–8 Hz, 10–30 t/m.
fn heavy_beam() -> impl Strategy<Value = Beam> {
    (20.0..50.0f64, 3.0..8.0f64, 1e4..3e4f64).prop_map(|(length, f1, mass)| {
        let ei = mass * (2.0 * length * length * f1 / std::f64::consts::PI).powi(2);
        Beam { length, ei, mass, damping: 0.0 }
    })
}

/// A standing case: a beam, a train on it (random masses on a light beam, or the VIRM-6 in each
/// of its models on a heavy one), the front's place as a fraction of the span, the wheelsets' FMU.
fn standing_case() -> impl Strategy<Value = (Beam, Train, f64, &'static str)> {
    let train = prop_oneof![
        (beam(), masses().prop_map(Train::Masses)),
        (
            heavy_beam(),
            prop_oneof![Just(Train::Virm6("1dof")), Just(Train::Virm6("2dof")), Just(Train::Virm6("coach"))]
        ),
    ];
    (train, 0.3..1.0f64, prop_oneof![Just("bridge"), Just("vehicle")]).prop_map(|((b, t), at, u)| (b, t, at, u))
}

/// The energy of `train` standing undamped with its front at `start` on `bridge` (the scenario's
/// `[bridge]` table), its weight put on at t = 0, for 1 s at macro step `step` with `coupling`
/// (`[run]` lines); `unsprung` names the FMU that carries the wheelsets.
fn standing_energy(
    bridge: &str,
    train: &Train,
    start: f64,
    unsprung: &str,
    step: f64,
    coupling: &str,
) -> StandingEnergy {
    let train_text = match train {
        Train::Masses(m) => vehicles(m),
        Train::Virm6(model) => format!("model = \"{model}\"\npreset = \"virm6\"\n"),
    };
    let text = format!(
        "{bridge}\n[train]\nspeed = 1e-6\n{train_text}\n[run]\nstep = {step}\nend = 1.0\n{coupling}\n\
         tolerance = 1e-10\nmax_iterations = 100\nunsprung = \"{unsprung}\"\n"
    );
    let s = Scenario::parse(&text, "case.toml").unwrap_or_else(|e| panic!("{e}\n{text}"));
    let fmus = ScenarioFmus::new(&s).unwrap();
    vbi::standing::standing_energy(&fmus, &s.run, start, step, 1.0).unwrap()
}

proptest! {
    #![proptest_config(cases())]

    /// The models are linear and start from rest: twice g, twice every output (rounding and the
    /// interface's Newton, exact for affine outputs, leave 1e-9 of the peak).
    #[test]
    fn the_response_is_linear_in_gravity(beam in beam(), masses in masses(), speed in 10.0..60.0f64) {
        let end = ((beam.length + masses.last().map_or(0.0, |m| m.offset)) / speed).min(1.0);
        let names = ["bridge.midspan.u", "vehicle.body[1].a", "vehicle.contact[1].force"];
        let one = run(&scenario(&beam, speed, &vehicles(&masses), 9.81, 1e-3, end), &names);
        let two = run(&scenario(&beam, speed, &vehicles(&masses), 19.62, 1e-3, end), &names);
        for (k, name) in names.iter().enumerate() {
            let scale = peak(&two[k]);
            prop_assert!(scale > 0.0, "{name} never moves");
            let worst = one[k].iter().zip(&two[k]).map(|(a, b)| (2.0 * a - b).abs()).fold(0.0, f64::max);
            prop_assert!(worst <= 1e-9 * scale, "{name}: |2 y(g) − y(2g)| = {worst:e} of a peak {scale:e}");
        }
    }

    /// A force creeping over the beam: when it is at midspan the deflection there is the static
    /// P L³ / 48 EI (the ten modes' series leaves 1.5e-4 of it, the speed parameter α = v / 2 f₁ L
    /// a dynamic part of the order of α, here 1e-4 … 1e-3).
    #[test]
    fn a_creeping_force_gives_the_static_deflection(beam in beam(), force in 1e4..3e5f64, alpha in 1e-4..1e-3f64) {
        let speed = alpha * 2.0 * beam.first_frequency() * beam.length;
        let half = 0.5 * beam.length / speed;
        let step = half / 2000.0;
        let train = format!("[[train.force]]\noffset = 0.0\nforce = {force}\n");
        let s = scenario(&beam, speed, &train, 9.81, step, 2.0 * half);
        let midspan = &run(&s, &["bridge.midspan.u"])[0];
        let at_middle = midspan[2000];
        let expected = -force * beam.length.powi(3) / (48.0 * beam.ei);
        let off = (at_middle / expected - 1.0).abs();
        prop_assert!(off <= 3.0 * alpha + 2e-4, "midspan {at_middle:e} against the static {expected:e}: {off:e} off (α {alpha:e})");
    }

    /// The co-simulation against the reference solution of the same model: at H = 1 ms with the
    /// default coupling (Gauss–Seidel of degree 1, the interface closed) the peak midspan deflection
    /// within 0.3 % and the first body's peak acceleration within 3 % (the convergence study's
    /// errors at 1 ms are below a tenth of that on App. E.1.3 and K.2).
    #[test]
    fn the_cosimulation_agrees_with_the_reference(beam in beam(), masses in masses(), speed in 10.0..60.0f64) {
        use vbi_verification::scenario_reference::reference_problem;
        let end = ((beam.length + masses.last().map_or(0.0, |m| m.offset)) / speed).min(1.5);
        let s = scenario(&beam, speed, &vehicles(&masses), 9.81, 1e-3, end);
        let ours = run(&s, &["bridge.midspan.u", "vehicle.body[1].a"]);
        let (crossing, mut options) = reference_problem(&s).unwrap();
        options.step = 1e-3;
        options.tolerances = vbi_reference::Tolerances { rtol: 1e-10, atol: 1e-14 };
        let reference = vbi_reference::solve(&crossing, &options).unwrap();
        let (a, b) = (peak(&ours[0]), peak(&reference.midspan_u));
        prop_assert!((a / b - 1.0).abs() <= 3e-3, "midspan peak {a:e}, reference {b:e}");
        let (a, b) = (peak(&ours[1]), peak(&reference.bodies[0].a));
        prop_assert!((a / b - 1.0).abs() <= 3e-2, "body peak {a:e}, reference {b:e}");
    }

    /// A sprung mass on a suspension 30 times stiffer in frequency than the beam's first mode (and
    /// damped at 30 %, so that its own bounce dies out) gives the midspan history of the same mass
    /// riding on the rail as wheelsets: the difference is the suspension's quasi-static compliance,
    /// of the order of (f₁ / f_v)² ≈ 1e-3 of the peak; 1 % allowed.
    #[test]
    fn a_stiff_suspension_tends_to_the_moving_mass(beam in beam(), mass in 2000.0..30000.0f64, speed in 10.0..60.0f64) {
        let end = (beam.length / speed).min(1.5);
        let f_v = 30.0 * beam.first_frequency();
        let stiffness = mass * (2.0 * std::f64::consts::PI * f_v).powi(2);
        let stiff = Mass { offset: 0.0, mass, stiffness, damping: 0.6 * (stiffness * mass).sqrt() };
        let sprung = run(&scenario(&beam, speed, &vehicles(&[stiff]), 9.81, 1e-4, end), &["bridge.midspan.u"]);
        let rolling = format!("[[train.vehicle]]\noffset = 0.0\nmass = 1e-6\nstiffness = 1.0\nunsprung_mass = {mass}\n");
        let moving = run(&scenario(&beam, speed, &rolling, 9.81, 1e-4, end), &["bridge.midspan.u"]);
        let scale = peak(&moving[0]);
        let worst = sprung[0].iter().zip(&moving[0]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        prop_assert!(scale > 0.0 && worst <= 1e-2 * scale, "stiff suspension against the moving mass: {worst:e} of a peak {scale:e}");
    }

    /// The beam crossed from its far end (the contact's position falling, its speed −v as the input
    /// derivative) by the same force gives the same midspan history: the odd modes are symmetric,
    /// the even ones antisymmetric and still at midspan (to rounding: 1e-9 of the peak).
    #[test]
    fn the_beam_crossed_the_other_way_mirrors_the_midspan_history(beam in beam(), force in 1e4..3e5f64, speed in 10.0..60.0f64) {
        use vbi_bridge_model::BridgeFmu;
        use vbi_fmi2::Model;
        let train = format!("[[train.force]]\noffset = 0.0\nforce = {force}\n");
        let end = 1.5 * beam.length / speed;
        let text = format!(
            "[bridge]\nlength = {}\nEI = {:e}\nmass_per_length = {}\nmodes = 10\ndamping_ratio = {}\n\n\
             [train]\nspeed = {speed}\n{train}\n[run]\nstep = 0.001\nend = {end}\n",
            beam.length, beam.ei, beam.mass, beam.damping
        );
        let steps = (end / 1e-3) as usize;
        // Value references: five parameters, then the contact's x, force, u, v, a, then midspan.u.
        let (x, f, midspan) = (5, 6, 10);
        let history = |backwards: bool| -> Vec<f64> {
            let mut fmu = BridgeFmu::from_config(&text).unwrap();
            fmu.exit_initialization().unwrap();
            (0..steps)
                .map(|k| {
                    let along = speed * k as f64 * 1e-3;
                    fmu.set_real(x, if backwards { beam.length - along } else { along });
                    fmu.set_input_derivative(x, 1, if backwards { -speed } else { speed }).unwrap();
                    fmu.set_real(f, force);
                    let w = fmu.get_real(midspan);
                    fmu.do_step(k as f64 * 1e-3, 1e-3).unwrap();
                    w
                })
                .collect()
        };
        let (forth, back) = (history(false), history(true));
        let scale = peak(&forth);
        let worst = forth.iter().zip(&back).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        prop_assert!(scale > 0.0 && worst <= 1e-9 * scale, "crossed the other way: {worst:e} of a peak {scale:e}");
    }

    /// An undamped train standing on an undamped beam, its weight put on at t = 0: the two FMUs'
    /// energies (the train's with its weight's potential, so zero at the start) sum to zero at
    /// every communication point, up to what the implicit scheme's interface polynomials leave;
    /// the residual between the sides stays below 1e-6 of the exchange. That error falls with the
    /// step as a power (the VIRM-6 over the 25 m beam, 2 → 1 → 0.5 ms: 1.1, 0.047, 0.0032 J of
    /// 3.5 kJ with the wheelsets on the bridge; 134, 23, 4.8 J with them on the vehicle, whose
    /// wheel load carries m ẅ of the rail's acceleration). The macro step is 1 ms or less, so that
    /// ω_N H ≤ 2 for the highest mode: with the wheelsets on the vehicle (the VIRM-6's 1-DOF model
    /// puts 10 t under each contact) the implicit scheme diverges beyond, in 25 of 400 random
    /// stiff beams at 1 ms (f₁ ≥ 5 Hz, ω₁₀H up to 5), under IQN-ILS and Aitken alike, while the
    /// default coupling and the wheelsets on the bridge keep the energy there. Allowed: 1e-4 of the
    /// bridge's largest energy with the wheelsets on the bridge, 1e-3 with them on the vehicle (256
    /// cases measured up to 1.5e-5 and 1.9e-4).
    #[test]
    fn a_standing_undamped_train_keeps_the_energy(case in standing_case()) {
        let (beam, train, at, unsprung) = case;
        let text = format!("[bridge]\nlength = {}\nEI = {:e}\nmass_per_length = {}\nmodes = 10\n", beam.length, beam.ei, beam.mass);
        // The macro step resolves the highest mode, ω_N H ≤ 2 (see above).
        let highest = 2.0 * std::f64::consts::PI * 100.0 * beam.first_frequency();
        let step = (2.0 / highest).min(1e-3);
        let e = standing_energy(&text, &train, at * beam.length, unsprung, step, "coupling = \"implicit\"");
        let (scale, worst, residual) = (e.scale(), e.worst(), e.residual);
        let allowed = if unsprung == "bridge" { 1e-4 } else { 1e-3 };
        prop_assert!(scale > 0.0, "the bridge never moves");
        prop_assert!(residual <= 1e-6 * scale, "interface residual {residual:e} J of {scale:e} J");
        prop_assert!(worst <= allowed * scale, "|E| up to {worst:e} J, {:e} of the bridge's {scale:e} J (allowed {allowed:e})", worst / scale);
    }
}

/// The VIRM-6 coaches standing undamped on the 2D arch (front at 60 m), 1 s under the implicit
/// scheme: the modal superposition keeps the energy (1e-5 of the bridge's largest; measured
/// 3e-7); HHT-α with α = 0 (the trapezoidal rule, which conserves a linear system's energy)
/// within 1e-3 (measured 1.1e-4, the error of the wheelsets' m ẅ across the interface, falling
/// 3× at half the step); the thesis's α = −0.1 dissipates (−3e-4 measured) and never gains.
#[test]
fn the_arch_keeps_its_energy_by_modes_and_by_trapezoidal_hht_and_loses_it_by_hht_alpha() {
    let implicit = "coupling = \"implicit\"";
    let coaches = Train::Virm6("coach");
    let run = |bridge: &str, unsprung: &str, step: f64| {
        let e = standing_energy(bridge, &coaches, 60.0, unsprung, step, implicit);
        let (scale, residual) = (e.scale(), e.residual);
        assert!(scale > 0.0 && residual <= 1e-6 * scale, "residual {residual:e} J of {scale:e} J");
        (e, scale)
    };
    let (modal, scale) = run("[bridge]\nmodel = \"arch2d\"\n", "bridge", 1e-3);
    assert!(modal.worst() <= 1e-5 * scale, "modal: |E| up to {:e} J of {scale:e} J", modal.worst());
    let trapezoidal = "[bridge]\nmodel = \"arch2d\"\nintegrator = \"hht\"\nhht_alpha = 0.0\n";
    let (coarse, scale) = run(trapezoidal, "vehicle", 1e-3);
    let (fine, _) = run(trapezoidal, "vehicle", 5e-4);
    let (coarse, fine) = (coarse.worst(), fine.worst());
    assert!(coarse <= 1e-3 * scale, "HHT α = 0: |E| up to {coarse:e} J of {scale:e} J");
    assert!(fine <= 0.5 * coarse, "HHT α = 0: {fine:e} J at 0.5 ms, {coarse:e} J at 1 ms");
    let (damped, scale) = run("[bridge]\nmodel = \"arch2d\"\nintegrator = \"hht\"\n", "vehicle", 1e-3);
    let (gain, last) = (damped.gain(), damped.total.last().copied().unwrap_or(f64::NAN));
    assert!(
        gain <= 1e-3 * scale && last <= -1e-4 * scale,
        "HHT α = −0.1: gains up to {gain:e} J, ends at {last:e} J of {scale:e} J"
    );
}
