//! The finite-element bridge in the Bridge FMU's modal superposition (the 2D Kuilenburgse spoorbrug,
//! App. M): its track modes under moving contacts against the frame's own static solution, the rail
//! outputs against their definitions, and the step's forcing where contacts cross nodes.

use std::sync::Arc;

use vbi_structure::beam::{ContactLoad, ModalBeam, RailScratch, StepCache};
use vbi_structure::frame::arch2d::{HANGER_SPACING, SPAN, kuilenburg};

const GIRDER: usize = 10;

fn arch_with(count: usize, zeta: f64) -> (vbi_structure::frame::Frame, ModalBeam) {
    let frame = kuilenburg(GIRDER, 3, 3);
    let modes = frame.modes(count).unwrap();
    let track: Vec<usize> = (0..=14 * GIRDER).collect();
    let beam = ModalBeam::on_track(Arc::new(frame.track_modes(&modes, &track).unwrap()), zeta);
    (frame, beam)
}

/// The cubic Hermite functions at s = ξ/l of an element of length l (v₁, θ₁, v₂, θ₂).
fn hermite(s: f64, l: f64) -> [f64; 4] {
    [
        1.0 - 3.0 * s * s + 2.0 * s.powi(3),
        l * (s - 2.0 * s * s + s.powi(3)),
        3.0 * s * s - 2.0 * s.powi(3),
        l * (s.powi(3) - s * s),
    ]
}

/// The consistent nodal loads of a point force P (downward) at x on the girder: the Hermite shape
/// functions of its element (Przemieniecki §5.8), an independent route to the frame's loads.
fn point_load(frame: &vbi_structure::frame::Frame, x: f64, p: f64) -> Vec<f64> {
    let dx = HANGER_SPACING / GIRDER as f64;
    let e = ((x / dx).floor() as usize).min(14 * GIRDER - 1);
    let n = hermite(x / dx - e as f64, dx);
    let mut f = vec![0.0; frame.dofs()];
    for (k, (node, dof)) in [(e, 1), (e, 2), (e + 1, 1), (e + 1, 2)].into_iter().enumerate() {
        f[3 * node + dof] -= p * n[k];
    }
    f
}

/// A force creeping at 0.02 m/s (200 s from 30 m, 5 % damping so that the start's transient has died
/// out, e^(−0.05 ω₁ 200 s) < 1e-30) bends the bridge as the static solution of the frame does with
/// the force where it stands, at midspan, at the quarter point and under the force, when every mode
/// is kept; between nodes, so that the shape functions, not nodal values, carry it. The bound, 1e-5
/// of the largest deflection, is the damping's lag: 2ζ v φ'/(ω φ) ≈ 3e-6 here, ten times more at ten
/// times the speed.
#[test]
fn a_creeping_force_gives_the_frames_static_deflection() {
    let (frame, mut beam) = arch_with(usize::MAX, 0.05);
    let (speed, h, p) = (0.02, 0.05, 1.0e5);
    let mut cache = StepCache::default();
    let mut x = 30.0 + 0.123;
    for k in 0..4000 {
        let contact = ContactLoad { x, speed, force: [p, 0.0, 0.0], unsprung_mass: 0.0 };
        beam.advance(k as f64 * h, h, &[contact], &mut cache).unwrap();
        x += speed * h;
    }
    let u = frame.static_solution(&point_load(&frame, x, p)).unwrap();
    let dx = HANGER_SPACING / GIRDER as f64;
    let node = |at: f64| 3 * (at / dx).round() as usize + 1;
    let contact = ContactLoad { x, speed, force: [p, 0.0, 0.0], unsprung_mass: 0.0 };
    let mut rails = Vec::new();
    beam.rails_and_acceleration(&[contact], SPAN / 2.0, &mut RailScratch::default(), &mut rails);
    let mut under = 0.0;
    let e = (x / dx).floor() as usize;
    let n = hermite(x / dx - e as f64, dx);
    for (k, d) in [3 * e + 1, 3 * e + 2, 3 * e + 4, 3 * e + 5].into_iter().enumerate() {
        under += n[k] * u[d];
    }
    let largest = under.abs();
    for (what, ours, statics) in [
        ("midspan", beam.deflection(SPAN / 2.0), u[node(SPAN / 2.0)]),
        ("quarter", beam.deflection(SPAN / 4.0), u[node(SPAN / 4.0)]),
        ("under the force", rails[0].u, under),
    ] {
        println!("{what}: modal {ours:.6e} m, static {statics:.6e} m");
        assert!((ours - statics).abs() < 1e-5 * largest, "{what}: {ours} vs {statics}");
    }
}

/// The rail velocity under a moving contact is the total time derivative of the rail displacement
/// under it, and its acceleration that of the velocity (central differences over the run), across
/// nodes and hangers.
#[test]
fn rail_outputs_are_the_total_derivatives_under_the_contact() {
    let (_, mut beam) = arch_with(40, 0.0);
    let (speed, h) = (34.72, 1e-4);
    let mut cache = StepCache::default();
    let mut scratch = RailScratch::default();
    let mut history = Vec::new();
    for k in 0..3000 {
        let x = 20.0 + speed * k as f64 * h;
        let contact = ContactLoad { x, speed, force: [1.5e5, 0.0, 0.0], unsprung_mass: 0.0 };
        let mut rails = Vec::new();
        beam.rails_and_acceleration(&[contact], SPAN / 2.0, &mut scratch, &mut rails);
        history.push(rails[0]);
        beam.advance(k as f64 * h, h, &[contact], &mut cache).unwrap();
    }
    let (mut worst_v, mut worst_a, mut peak_v, mut peak_a) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 1..history.len() - 1 {
        let v = (history[k + 1].u - history[k - 1].u) / (2.0 * h);
        worst_v = worst_v.max((v - history[k].v).abs());
        peak_v = peak_v.max(history[k].v.abs());
        let a = (history[k + 1].v - history[k - 1].v) / (2.0 * h);
        worst_a = worst_a.max((a - history[k].a).abs());
        peak_a = peak_a.max(history[k].a.abs());
    }
    println!("velocity: worst {worst_v:.3e} of peak {peak_v:.3e}; acceleration: worst {worst_a:.3e} of {peak_a:.3e}");
    assert!(worst_v < 1e-4 * peak_v, "{worst_v} of {peak_v}");
    // The curvature under the contact jumps at nodes (cubic elements): the difference quotient of v
    // straddles each jump (measured 1.2e-4 of the peak).
    assert!(worst_a < 1e-3 * peak_a, "{worst_a} of {peak_a}");
}

/// Where a contact crosses nodes within a step, its modal force is projected (Legendre moments of
/// the piecewise quintic): passages at H = 2 ms and 0.25 ms (a node crossed every 32 ms per contact,
/// two contacts at offsets that are not multiples of an element) agree to 1e-11 of the peak (measured
/// 1e-13; the element's cubic extrapolated past the node instead gives 1e-9).
#[test]
fn steps_across_nodes_keep_the_passage() {
    let run = |h: f64| {
        let (_, mut beam) = arch_with(44, 0.01);
        let mut cache = StepCache::default();
        let speed = 34.72;
        let steps = (5.0 / h).round() as usize;
        let mut history = Vec::new();
        for k in 0..steps {
            let t = k as f64 * h;
            let contacts = [0.37, 2.87].map(|offset| ContactLoad {
                x: speed * t - offset,
                speed,
                force: [1.0e5, 0.0, 0.0],
                unsprung_mass: 0.0,
            });
            beam.advance(t, h, &contacts, &mut cache).unwrap();
            if (k + 1) % ((0.01 / h).round() as usize) == 0 {
                history.push(beam.deflection(SPAN / 4.0));
            }
        }
        history
    };
    let (coarse, fine) = (run(2e-3), run(2.5e-4));
    let peak = fine.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = coarse.iter().zip(&fine).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    println!("quarter-span deflection: worst difference {worst:.3e} m of peak {peak:.3e} m");
    assert!(worst < 1e-11 * peak, "{worst} of {peak}");
}

/// A mode whose nodes all sit at the mesh's (a beam of five elements, its fifth mode: v = 0 at every
/// node, θ ≠ 0) has the wavenumber of one wave an element at most, not θ/v of rounding: the step
/// is taken, not refused as needing 10¹² parts.
#[test]
fn a_mode_with_its_nodes_at_the_mesh_nodes_has_a_bounded_wavenumber() {
    use vbi_structure::frame::element::Section;
    let section = Section { youngs_modulus: 2.87e9, area: 4.52, second_moment: 2.887, mass_per_length: 2303.0 };
    let frame = vbi_structure::frame::simply_supported_beam(25.0, section, 5);
    let modes = frame.modes(usize::MAX).unwrap();
    let track = frame.track_modes(&modes, &(0..=5).collect::<Vec<_>>()).unwrap();
    assert!(track.wavenumber() <= 2.0 * std::f64::consts::PI / 5.0 * (1.0 + 1e-12), "{}", track.wavenumber());
    let mut beam = ModalBeam::on_track(Arc::new(track), 0.0);
    let contact = ContactLoad { x: 3.0, speed: 27.78, force: [5.6e4, 0.0, 0.0], unsprung_mass: 0.0 };
    beam.advance(0.0, 5e-4, &[contact], &mut StepCache::default()).unwrap();
}
