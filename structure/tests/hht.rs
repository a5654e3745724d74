//! The modal superposition of the Bridge FMU against the second method, HHT-α on the full system
//! (issue 10): the VIRM-6's 12 bogie loads (App. C, static weights) crossing both tied-arch models at
//! 125 km/h as moving forces, undamped, HHT with α = 0 (no numerical damping) at 1 ms. With enough
//! modes the peak midspan deflections agree within 1 %, and a mode-count study shows where the modal
//! peaks converge (printed; `cargo test --release -p vbi-bridge-model --test hht -- --nocapture`).

use std::sync::Arc;

use vbi_scenario::Scenario;
use vbi_structure::arch::{Arch, FeBridge, TRACK_SHARE, frame_of};
use vbi_structure::beam::{ContactLoad, ModalBeam, StepCache};
use vbi_structure::hht::{Hht, MovingForces};

const SPEED: f64 = 125.0 / 3.6;
const STEP: f64 = 1e-3;

/// The VIRM-6's bogies: offsets and static loads g (m_body / 2 + m_frame + m_wheelsets).
fn virm6() -> MovingForces {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/virm6-2dof-arch2d.toml");
    let scenario = Scenario::load(&path).unwrap();
    MovingForces { offsets: scenario.contact_offsets(), forces: scenario.static_bogie_loads().unwrap(), speed: SPEED }
}

/// The end time: the last bogie off the span.
fn end(forces: &MovingForces, span: f64) -> f64 {
    (span + forces.offsets.iter().copied().fold(0.0, f64::max)) / forces.speed
}

/// The peak |midspan deflection| by modal superposition with the modes up to `cut_off` Hz, as the
/// FMU steps them (the modes that move the track, exact steps for the moving loads).
fn modal_peak(model: Arch, cut_off: f64, forces: &MovingForces) -> (usize, f64) {
    modal_peak_damped(model, cut_off, forces, None)
}

/// [`modal_peak`] with Rayleigh damping [a_M, a_K] (none: undamped).
fn modal_peak_damped(model: Arch, cut_off: f64, forces: &MovingForces, rayleigh: Option<[f64; 2]>) -> (usize, f64) {
    let (frame, track_nodes) = frame_of(model);
    let modes = frame.modes(vbi_scenario::MAX_MODES, Some(cut_off)).unwrap();
    let track = Arc::new(frame.track_modes(&modes, &track_nodes).unwrap().moving_the_track(TRACK_SHARE).unwrap());
    let kept = track.modes();
    let bridge = FeBridge { mass: frame.mass(), frame, modes, track: track.clone() };
    let mut beam = ModalBeam::on_track(bridge.track.clone(), 0.0);
    beam.rayleigh = rayleigh;
    let span = beam.length;
    let mut cache = StepCache::default();
    let steps = (end(forces, span) / STEP).round() as usize;
    let mut peak = 0.0f64;
    for k in 0..steps {
        let t = k as f64 * STEP;
        let loads: Vec<ContactLoad> = forces
            .offsets
            .iter()
            .zip(&forces.forces)
            .map(|(o, f)| ContactLoad { x: SPEED * t - o, speed: SPEED, force: [*f, 0.0, 0.0], unsprung_mass: 0.0 })
            .collect();
        beam.advance(t, STEP, &loads, &mut cache).unwrap();
        peak = peak.max(beam.deflection(0.5 * span).abs());
    }
    (kept, peak)
}

fn hht_peak(model: Arch, forces: &MovingForces) -> f64 {
    hht_peak_damped(model, forces, [0.0, 0.0])
}

fn hht_peak_damped(model: Arch, forces: &MovingForces, rayleigh: [f64; 2]) -> f64 {
    let (frame, track_nodes) = frame_of(model);
    let system = frame.full_system(&track_nodes).unwrap();
    let span = system.span();
    let method = Hht { alpha: 0.0, rayleigh, step: STEP };
    let series = system.passage(forces, method, end(forces, span), &[0.5 * span]).unwrap();
    series[0].iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn study(model: Arch, cut_offs: &[f64]) -> (f64, Vec<(f64, usize, f64)>) {
    let forces = virm6();
    let full = hht_peak(model, &forces);
    let rows: Vec<(f64, usize, f64)> = cut_offs
        .iter()
        .map(|&f| {
            let (kept, peak) = modal_peak(model, f, &forces);
            (f, kept, peak)
        })
        .collect();
    println!("{model:?}: HHT-α on the full system, peak midspan {:.4} mm", full * 1e3);
    for (f, kept, peak) in &rows {
        println!(
            "  modes to {f:>4} Hz ({kept:>4} on the track): {:.4} mm ({:+.3} %)",
            peak * 1e3,
            100.0 * (peak / full - 1.0)
        );
    }
    (full, rows)
}

/// 2D arch: from 30 Hz on the modal peak is within 1 % of HHT's.
#[test]
fn on_the_2d_arch_the_modal_peaks_converge_to_hht() {
    let (full, rows) = study(Arch::Plane, &[3.0, 10.0, 30.0, 60.0]);
    for &(f, _, peak) in &rows {
        if f >= 30.0 {
            assert!((peak / full - 1.0).abs() < 0.01, "{f} Hz: modal {peak} against HHT {full}");
        }
    }
}

/// 3D arch: from 30 Hz on within 1 %; at 10 Hz the local bending of the longitudinal girder under
/// the wheels is still missing.
#[test]
fn on_the_3d_arch_the_modal_peaks_converge_to_hht() {
    let (full, rows) = study(Arch::Space, &[10.0, 30.0, 60.0]);
    for &(f, _, peak) in &rows {
        if f >= 30.0 {
            assert!((peak / full - 1.0).abs() < 0.01, "{f} Hz: modal {peak} against HHT {full}");
        }
    }
}

/// Rayleigh damping, the same C = a_M M + a_K K in both methods (ζ = 5 % at 1.1 and 3 Hz, so 20 % at
/// 30 Hz): on the 2D arch at 125 km/h the damped peaks agree within 1 % with the modes to 60 Hz, and
/// the damping lowers the peak against the undamped run (the test would see the damping ignored).
#[test]
fn with_rayleigh_damping_the_modal_peak_is_hht_s() {
    let forces = virm6();
    let (w1, w2, zeta) = (std::f64::consts::TAU * 1.1, std::f64::consts::TAU * 3.0, 0.05);
    let rayleigh = [2.0 * zeta * w1 * w2 / (w1 + w2), 2.0 * zeta / (w1 + w2)];
    let full = hht_peak_damped(Arch::Plane, &forces, rayleigh);
    let (_, modal) = modal_peak_damped(Arch::Plane, 60.0, &forces, Some(rayleigh));
    let (_, undamped) = modal_peak(Arch::Plane, 60.0, &forces);
    println!(
        "Rayleigh {rayleigh:?}: HHT {:.4} mm, modal {:.4} mm ({:+.3} %), undamped {:.4} mm",
        full * 1e3,
        modal * 1e3,
        100.0 * (modal / full - 1.0),
        undamped * 1e3
    );
    assert!((modal / full - 1.0).abs() < 0.01, "modal {modal} against HHT {full}");
    assert!(modal < undamped, "damped {modal}, undamped {undamped}");
}
