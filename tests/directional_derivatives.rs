//! The Bridge FMU's directional derivatives against the beam's closed form: a downward wheel load F_j
//! at x_j changes the rail acceleration under contact i by −Σ_n sin(nπx_i/L) sin(nπx_j/L) / (m L / 2)
//! per newton (modal superposition, thesis eq. D.11); the rail displacement and velocity not at all.
//! And the interface Jacobian the master builds from both FMUs has the loop gain it should; and
//! both FMUs' derivatives agree with central differences of their outputs.

use vbi::coupled::ScenarioFmus;
use vbi_cosim::scheme::{GaussSeidel, InterfaceJacobian};
use vbi_cosim::simulate;
use vbi_scenario::{Scenario, UnsprungSide};

/// The VIRM-6 coach case after 1 s of the coupling with the interface closed: the first coach is on
/// the span; the unsprung masses on the given side.
fn virm6_after_one_second(unsprung: UnsprungSide) -> (Scenario, ScenarioFmus, vbi_cosim::System) {
    after("virm6-coach-25m.toml", unsprung, None, 1.0)
}

/// A shipped scenario after `seconds` with the interface closed (the arches' cut-off optionally
/// raised).
fn after(
    file: &str,
    unsprung: UnsprungSide,
    max_frequency: Option<f64>,
    seconds: f64,
) -> (Scenario, ScenarioFmus, vbi_cosim::System) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(file);
    let mut scenario = Scenario::load(&path).unwrap();
    scenario.run.unsprung = unsprung;
    if max_frequency.is_some() {
        scenario.bridge.max_frequency = max_frequency;
    }
    let fmus = ScenarioFmus::new(&scenario).unwrap();
    let mut sim = fmus.system(false).unwrap();
    let mut scheme = InterfaceJacobian::new(Box::new(GaussSeidel::two(1, 0)));
    simulate(&mut sim, &mut scheme, 1e-3, seconds, &mut [], |_, _| {}).unwrap();
    (scenario, fmus, sim)
}

#[test]
fn the_bridges_acceleration_derivatives_are_the_beams_closed_form() {
    let (scenario, fmus, mut sim) = virm6_after_one_second(UnsprungSide::Vehicle);
    let (length, mass) = (scenario.bridge.length.unwrap(), scenario.bridge.mass_per_length.unwrap());
    let modes = scenario.bridge.modes;
    let bridge = sim.index_of("bridge").unwrap();
    let description = fmus.bridge.description.clone();
    let vr = |name: &str| description.variable(name).unwrap().value_reference;
    let mut x = vec![0.0; fmus.contacts];
    for (i, xi) in x.iter_mut().enumerate() {
        let mut v = [0.0];
        sim.simulator_mut(bridge).get_real(&[vr(&format!("contact[{}].x", i + 1))], &mut v).unwrap();
        *xi = v[0];
    }
    let on_span: Vec<usize> = (0..x.len()).filter(|&i| (0.0..=length).contains(&x[i])).collect();
    assert!(on_span.len() >= 2, "positions {x:?}");
    let shape = |n: usize, x: f64| (n as f64 * std::f64::consts::PI * x / length).sin();
    for &j in &on_span {
        let unknowns: Vec<u32> = on_span
            .iter()
            .flat_map(|&i| [vr(&format!("contact[{}].a", i + 1)), vr(&format!("contact[{}].u", i + 1))])
            .collect();
        let mut out = vec![0.0; unknowns.len()];
        let known = vr(&format!("contact[{}].force", j + 1));
        sim.simulator_mut(bridge).directional_derivative(&unknowns, &[known], &[1.0], &mut out).unwrap();
        for (k, &i) in on_span.iter().enumerate() {
            let exact: f64 = -(1..=modes).map(|n| shape(n, x[i]) * shape(n, x[j])).sum::<f64>() / (mass * length / 2.0);
            assert!(
                (out[2 * k] - exact).abs() <= 1e-12 * exact.abs().max(1e-9),
                "∂a{i}/∂F{j}: {} vs {exact}",
                out[2 * k]
            );
            assert_eq!(out[2 * k + 1], 0.0, "∂u{i}/∂F{j}");
        }
    }
    // The loop the master finds: each contact's wheel load and rail acceleration, 2 per contact.
    let lp = sim.find_loop();
    assert_eq!(lp.connections.len(), 2 * fmus.contacts);
    let gain = sim.loop_gain(&lp).unwrap();
    assert!(gain > 0.5, "the VIRM's unsprung masses make a strong loop: gain {gain}");
}

/// In a contact's position the beam's rail outputs have closed forms too: u(x) = Σ q_n sin(β_n x) and
/// v(x) = Σ q̇_n sin(β_n x) + s Σ q_n β_n cos(β_n x) (eq. D.11 and the convective term, s the contacts'
/// speed), so ∂u/∂x = Σ q_n β_n cos(β_n x) and ∂v/∂x = Σ q̇_n β_n cos(β_n x) − s Σ q_n β_n² sin(β_n x).
/// The modal state is read off the FMU's own outputs (the rail under the twelve contacts put at
/// twelve points of the span: q from u, then q̇ from v, by least squares), and the Bridge FMU's
/// derivatives in the positions are checked against these slopes.
#[test]
fn the_bridges_position_derivatives_are_the_beams_slopes() {
    let (scenario, fmus, mut sim) = virm6_after_one_second(UnsprungSide::Vehicle);
    let (length, modes, speed) = (scenario.bridge.length.unwrap(), scenario.bridge.modes, scenario.train.speed_ms());
    let bridge = sim.index_of("bridge").unwrap();
    let description = fmus.bridge.description.clone();
    let vr = |name: &str| description.variable(name).unwrap().value_reference;
    let contacts = fmus.contacts;
    assert!(contacts > modes, "{contacts} contacts sample {modes} modes");
    let names = |what: &str| -> Vec<u32> { (1..=contacts).map(|i| vr(&format!("contact[{i}].{what}"))).collect() };
    let (xs, us, vs) = (names("x"), names("u"), names("v"));
    let mut held = vec![0.0; contacts];
    sim.simulator_mut(bridge).get_real(&xs, &mut held).unwrap();
    let beta = |n: usize| n as f64 * std::f64::consts::PI / length;
    let samples: Vec<f64> = (0..contacts).map(|k| (k as f64 + 0.5) * length / contacts as f64).collect();
    sim.simulator_mut(bridge).set_real(&xs, &samples).unwrap();
    let (mut u, mut v) = (vec![0.0; contacts], vec![0.0; contacts]);
    sim.simulator_mut(bridge).get_real(&us, &mut u).unwrap();
    sim.simulator_mut(bridge).get_real(&vs, &mut v).unwrap();
    sim.simulator_mut(bridge).set_real(&xs, &held).unwrap();
    let shapes = nalgebra::DMatrix::from_fn(contacts, modes, |k, n| (beta(n + 1) * samples[k]).sin());
    let solve =
        |rhs: &[f64]| shapes.clone().svd(true, true).solve(&nalgebra::DVector::from_column_slice(rhs), 1e-14).unwrap();
    let q = solve(&u);
    let slope = |x: f64| (0..modes).map(|n| q[n] * beta(n + 1) * (beta(n + 1) * x).cos()).sum::<f64>();
    let rest: Vec<f64> = samples.iter().zip(&v).map(|(&x, &v)| v - speed * slope(x)).collect();
    let qd = solve(&rest);
    let fit = (&shapes * &q).iter().zip(&u).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(fit <= 1e-12 * u.iter().fold(0.0f64, |m, x| m.max(x.abs())), "u is not the sine series: {fit}");
    let on_span: Vec<usize> = (0..contacts).filter(|&i| held[i] > 0.0 && held[i] < length).collect();
    assert!(on_span.len() >= 2, "positions {held:?}");
    for &i in &on_span {
        let x = held[i];
        let du = slope(x);
        let dv = (0..modes)
            .map(|n| {
                qd[n] * beta(n + 1) * (beta(n + 1) * x).cos()
                    - speed * q[n] * beta(n + 1).powi(2) * (beta(n + 1) * x).sin()
            })
            .sum::<f64>();
        let mut out = [0.0; 2];
        sim.simulator_mut(bridge).directional_derivative(&[us[i], vs[i]], &[xs[i]], &[1.0], &mut out).unwrap();
        for (what, ours, exact) in [("u", out[0], du), ("v", out[1], dv)] {
            assert!(
                (ours - exact).abs() <= 1e-6 * exact.abs().max(1e-9),
                "∂{what}{}/∂x{}: {ours} by the FMU, {exact} from the modal state",
                i + 1,
                i + 1
            );
        }
    }
}

/// Both FMUs' directional derivatives, every column a test of its own, against central differences
/// of their outputs through fmi2SetReal/fmi2GetReal: the vehicle's wheel loads and body
/// accelerations in the rail inputs, the bridge's rail outputs in the wheel loads and positions.
#[test]
fn both_fmus_directional_derivatives_agree_with_finite_differences() {
    let (_, _, sim) = virm6_after_one_second(UnsprungSide::Vehicle);
    derivatives_agree_with_differences(sim, 1e-6);
}

/// The same on the 3D arch with every mode up to 30 Hz (779 modes), where the interface's Newton
/// steps depend on an exact Jacobian.
#[test]
fn on_the_3d_arch_the_derivatives_agree_with_finite_differences() {
    let (_, _, sim) = after("virm6-1dof-arch3d.toml", UnsprungSide::Vehicle, Some(30.0), 0.5);
    derivatives_agree_with_differences(sim, 1e-6);
}

/// The same with HHT-α in the Bridge FMU (`integrator = "hht"`, 2D arch), where every output
/// depends on the loads: the displacements and velocities through the implicit step as well.
#[test]
fn with_hht_in_the_bridge_every_output_s_derivative_agrees_with_differences() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/virm6-2dof-arch2d.toml");
    let mut scenario = Scenario::load(&path).unwrap();
    scenario.bridge.integrator = vbi_scenario::Integrator::Hht;
    let fmus = ScenarioFmus::new(&scenario).unwrap();
    let mut sim = fmus.system(false).unwrap();
    let mut scheme = InterfaceJacobian::new(Box::new(GaussSeidel::two(1, 0)));
    simulate(&mut sim, &mut scheme, 1e-3, 1.0, &mut [], |_, _| {}).unwrap();
    let k = sim.index_of("bridge").unwrap();
    let d = sim.simulator(k).description().clone();
    let depends = d.dependencies(d.variable("contact[1].u").unwrap().value_reference).clone();
    assert!(depends.contains(d.variable("contact[2].force").unwrap().value_reference), "u declares the loads");
    // In a position both sides are differences (the layer's own step, not the test's) of outputs
    // curved by the shape functions: 1.7e-6 apart in ∂a/∂x, measured.
    derivatives_agree_with_differences(sim, 1e-5);
}

/// Checks both FMUs' derivatives against central differences, within `in_position` (relative) where
/// the known is a contact's position (both sides differences then), 1e-6 otherwise.
fn derivatives_agree_with_differences(mut sim: vbi_cosim::System, in_position: f64) {
    let cases: [(&str, &[&str], &[&str]); 2] = [
        (
            "vehicle",
            &["contact[1].u", "contact[1].v", "contact[1].a", "contact[2].a"],
            &["contact[1].force", "contact[2].force", "body[1].a", "body[2].a", "energy"],
        ),
        (
            "bridge",
            &["contact[1].force", "contact[2].force", "contact[1].x"],
            &[
                "contact[1].a",
                "contact[2].a",
                "contact[1].u",
                "contact[1].v",
                "midspan.a",
                "midspan.u",
                "quarter.u",
                "energy",
            ],
        ),
    ];
    for (name, knowns, unknowns) in cases {
        let k = sim.index_of(name).unwrap();
        let description = sim.simulator(k).description().clone();
        let vr = |n: &str| description.variable(n).unwrap().value_reference;
        let unknown: Vec<u32> = unknowns.iter().map(|n| vr(n)).collect();
        for known in knowns {
            let kv = vr(known);
            let mut dd = vec![0.0; unknown.len()];
            sim.simulator_mut(k).directional_derivative(&unknown, &[kv], &[1.0], &mut dd).unwrap();
            let mut held = [0.0];
            sim.simulator_mut(k).get_real(&[kv], &mut held).unwrap();
            let step = 1e-4 * held[0].abs().max(1.0);
            let (mut high, mut low) = (vec![0.0; unknown.len()], vec![0.0; unknown.len()]);
            sim.simulator_mut(k).set_real(&[kv], &[held[0] + step]).unwrap();
            sim.simulator_mut(k).get_real(&unknown, &mut high).unwrap();
            sim.simulator_mut(k).set_real(&[kv], &[held[0] - step]).unwrap();
            sim.simulator_mut(k).get_real(&unknown, &mut low).unwrap();
            sim.simulator_mut(k).set_real(&[kv], &held).unwrap();
            for (j, u) in unknowns.iter().enumerate() {
                let fd = (high[j] - low[j]) / (2.0 * step);
                // Central differences err by O(step²) on curvature and by rounding / step.
                let relative = if known.ends_with(".x") { in_position } else { 1e-6 };
                // The energy sums products over the whole system (HHT's thousands of degrees of
                // freedom, with cancellation): its rounding is taken as 1e-10 of it.
                let rounding = if *u == "energy" { 1e-10 } else { 1e-12 };
                let allowed = relative * fd.abs().max(dd[j].abs()) + rounding * high[j].abs().max(1.0) / step;
                assert!(
                    (dd[j] - fd).abs() <= allowed,
                    "{name}: ∂{u}/∂{known} = {} by the FMU, {fd} by differences",
                    dd[j]
                );
            }
        }
    }
}

/// With the wheelsets on the bridge side their masses enter the modal mass matrix, so the bridge's
/// accelerations respond to a wheel load through (M I + Σ m_w φ φᵀ)⁻¹ (thesis D.48), solved here
/// independently by nalgebra; and there is no algebraic loop across the interface any more.
#[test]
fn with_the_wheelsets_on_the_bridge_its_derivatives_include_their_masses() {
    let (scenario, fmus, mut sim) = virm6_after_one_second(UnsprungSide::Bridge);
    let (length, mass) = (scenario.bridge.length.unwrap(), scenario.bridge.mass_per_length.unwrap());
    let modes = scenario.bridge.modes;
    let bridge = sim.index_of("bridge").unwrap();
    let description = fmus.bridge.description.clone();
    let vr = |name: &str| description.variable(name).unwrap().value_reference;
    let value = |sim: &mut vbi_cosim::System, name: &str| {
        let mut v = [0.0];
        sim.simulator_mut(bridge).get_real(&[vr(name)], &mut v).unwrap();
        v[0]
    };
    let x: Vec<f64> = (1..=fmus.contacts).map(|i| value(&mut sim, &format!("contact[{i}].x"))).collect();
    let m_w: Vec<f64> = (1..=fmus.contacts).map(|i| value(&mut sim, &format!("contact[{i}].unsprung_mass"))).collect();
    assert_eq!(m_w, scenario.unsprung_masses());
    let on_span: Vec<usize> = (0..x.len()).filter(|&i| x[i] > 0.0 && x[i] < length).collect();
    assert!(on_span.len() >= 2, "positions {x:?}");
    let shapes =
        |x: f64| nalgebra::DVector::from_fn(modes, |n, _| ((n + 1) as f64 * std::f64::consts::PI * x / length).sin());
    let mut matrix = nalgebra::DMatrix::identity(modes, modes) * (mass * length / 2.0);
    for &i in &on_span {
        let phi = shapes(x[i]);
        matrix += &phi * phi.transpose() * m_w[i];
    }
    let inverse = matrix.try_inverse().unwrap();
    for &j in &on_span {
        let unknowns: Vec<u32> = on_span.iter().map(|&i| vr(&format!("contact[{}].a", i + 1))).collect();
        let mut out = vec![0.0; unknowns.len()];
        let known = vr(&format!("contact[{}].force", j + 1));
        sim.simulator_mut(bridge).directional_derivative(&unknowns, &[known], &[1.0], &mut out).unwrap();
        for (k, &i) in on_span.iter().enumerate() {
            let exact = -(shapes(x[i]).transpose() * &inverse * shapes(x[j]))[(0, 0)];
            let plain: f64 =
                -(1..=modes).map(|n| shapes(x[i])[n - 1] * shapes(x[j])[n - 1]).sum::<f64>() / (mass * length / 2.0);
            assert!((out[k] - exact).abs() <= 1e-10 * exact.abs().max(1e-9), "∂a{i}/∂F{j}: {} vs {exact}", out[k]);
            assert!(i != j || (plain - exact).abs() > 1e-3 * exact.abs(), "the wheelsets change ∂a{i}/∂F{j}");
        }
    }
    assert!(sim.find_loop().connections.is_empty(), "no acceleration crosses the interface");
}
