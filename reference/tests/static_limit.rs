//! At a creeping speed the sprung mass loads the beam statically: when it stands at midspan the
//! midspan deflection is the modal sum of the static deflection for the modes kept, and with 50 modes
//! P L³/(48 EI).

mod common;

use common::{beam_25m, bogie, with_masses};
use vbi_reference::{GRAVITY, SolveOptions, Tolerances, solve};

/// Midspan deflection when the mass reaches midspan at α = v/(2 f₁ L) = 0.003. Quasi-static errors:
/// the lag of the modal response is O(α²) ≈ 1e-5 (the first-order lag vanishes at midspan, where the
/// load's modal forces are stationary); the entry transient, O(α), decays with 5 % modal damping as
/// exp(−ζ ω₁ t) ≈ e⁻²⁶; the mass's own transient decays with its 25 % damper.
fn midspan_deflection_at_midspan(modes: usize) -> (f64, vbi_reference::Beam) {
    let beam = beam_25m(modes, 0.05);
    let speed = 0.003 * 2.0 * beam.natural_frequency(1) * beam.length;
    let mass = bogie(0.0, 0.25 * 2.0 * (1.595e6f64 * 5750.0).sqrt());
    let crossing = with_masses(beam.clone(), speed, vec![mass]);
    let t_mid = 0.5 * beam.length / speed;
    let options = SolveOptions { step: t_mid, end: t_mid, tolerances: Tolerances { rtol: 1e-10, atol: 1e-14 } };
    let s = solve(&crossing, &options).unwrap();
    assert_eq!(s.time.len(), 2);
    (s.midspan_u[1], beam)
}

#[test]
fn creeping_mass_gives_the_modal_static_deflection() {
    let load = 5750.0 * GRAVITY;
    for modes in [1, 3, 50] {
        let (w, beam) = midspan_deflection_at_midspan(modes);
        let modal = beam.static_deflection(load, 12.5, 12.5);
        assert!(((w - modal) / modal).abs() < 1e-4, "{modes} modes: {w:e} vs modal sum {modal:e}");
        if modes == 50 {
            let exact = beam.static_midspan_deflection_exact(load);
            assert!(((w - exact) / exact).abs() < 1e-4, "{w:e} vs P L³/48EI = {exact:e}");
        }
    }
}
