//! The 2D Kuilenburgse spoorbrug (thesis App. M), built from the thesis's data, against the thesis:
//! its mass is the 2D model's (2 464 267 kg, Table M.3 with the hangers), its symmetric mode is the
//! Ansys model's 1.91 Hz (Fig. M.11), and its deflection at a quarter of the span under ±90 kN/m on
//! the halves is the hand calculation of M.3.2 (0.116246 m).
//!
//! Where it parts from the thesis's Ansys runs (printed, not asserted): its first, antisymmetric mode
//! is at 1.137 Hz against 1.38 Hz, its third at 2.746 Hz against 3.12 Hz, and under the
//! anti-symmetric load it deflects 118.6 mm against Ansys's 86.0 mm (the hand calculation: 116.2);
//! under the full load 41.5 mm at midspan against 44.1 mm. The mass and the symmetric mode agree to
//! four digits, so geometry, sections and masses are the same; the antisymmetric stiffness is not,
//! and the APDL code of M.2.1 does not say why (the frequencies converge with the mesh to four digits
//! here at 10 girder elements a panel; pinning both supports does not bring it either).

use vbi_structure::frame::arch2d::{HANGER_SPACING, SPAN, kuilenburg};

/// The mesh of the checks: 10 girder elements a panel (the thesis: 50; the frequencies and
/// deflections agree with it to four digits) and 3 elements an arch segment and a hanger.
const GIRDER: usize = 10;

#[test]
fn its_mass_is_the_thesis_2d_model() {
    let mass = kuilenburg(GIRDER, 3, 3).mass();
    assert!((mass / 2_464_267.0 - 1.0).abs() < 1e-5, "{mass} kg");
}

#[test]
fn its_symmetric_mode_is_that_of_the_thesis_ansys_model() {
    let f = kuilenburg(GIRDER, 3, 3).modes(6).unwrap().frequencies();
    println!("f = {:.4?} Hz (the thesis's Ansys model: 1.38, 1.91, 3.12)", &f[..3]);
    assert!((f[1] / 1.91 - 1.0).abs() < 0.01, "{f:?}");
    assert!(f[0] < f[1] && f[1] < f[2]);
}

#[test]
fn its_antisymmetric_deflection_is_the_hand_calculation() {
    for girder in [GIRDER, 50] {
        let frame = kuilenburg(girder, 3, 3);
        let panels = 14 * girder;
        let on_girder = |k: usize| k < panels;
        let at = |x: f64| (x / (HANGER_SPACING / girder as f64)).round() as usize;
        let anti = |x: f64| [0.0, if x < SPAN / 2.0 { -90_000.0 } else { 90_000.0 }];
        let u = frame.static_solution(&frame.distributed_load(on_girder, anti)).unwrap();
        let quarter = -u[3 * at(SPAN / 4.0) + 1];
        let full = frame.static_solution(&frame.distributed_load(on_girder, |_| [0.0, -90_000.0])).unwrap();
        let mid = -full[3 * at(SPAN / 2.0) + 1];
        println!(
            "{girder} a panel: quarter {quarter:.6} m (hand 0.116246, Ansys 0.085962); full load midspan {mid:.6} m (Ansys 0.044133)"
        );
        assert!((quarter / 0.116246 - 1.0).abs() < 0.03, "{quarter}");
        // Point symmetry of the antisymmetric load: the three-quarter point moves the other way.
        let three_quarters = -u[3 * at(3.0 * SPAN / 4.0) + 1];
        assert!((three_quarters + quarter).abs() < 1e-6 * quarter, "{three_quarters} vs {quarter}");
    }
}

/// Mesh convergence (issue 10): refined twice from the Bridge FMU's mesh (girder 10 → 40 elements a
/// panel, arch segments and hangers 3 → 12), the first five frequencies and the two static checks
/// of M.3.1–M.3.2 change by less than 0.5 %.
#[test]
fn refining_the_mesh_twice_changes_little() {
    let figures = |girder: usize, members: usize| {
        let frame = kuilenburg(girder, members, members);
        let f = frame.modes(5).unwrap().frequencies();
        let at = |x: f64| 3 * (x / (HANGER_SPACING / girder as f64)).round() as usize + 1;
        let on_girder = |k: usize| k < 14 * girder;
        let anti = |x: f64| [0.0, if x < SPAN / 2.0 { -90_000.0 } else { 90_000.0 }];
        let quarter = frame.static_solution(&frame.distributed_load(on_girder, anti)).unwrap()[at(SPAN / 4.0)];
        let full = frame.static_solution(&frame.distributed_load(on_girder, |_| [0.0, -90_000.0])).unwrap();
        let mut all = f;
        all.extend([quarter, full[at(SPAN / 2.0)]]);
        all
    };
    let (coarse, fine) = (figures(10, 3), figures(40, 12));
    for (c, f) in coarse.iter().zip(&fine) {
        println!("{c:.6} → {f:.6} ({:+.3} %)", 100.0 * (c / f - 1.0));
        assert!((c / f - 1.0).abs() < 5e-3, "{c} against {f}");
    }
}
