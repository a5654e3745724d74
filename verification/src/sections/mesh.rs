//! The equivalent of the thesis's App. K.1 mesh study (Fig. K.1: the Ansys beam's midspan deflection
//! under the passing vehicle, normalised by the Matlab solution, against the number of elements):
//! the finite-element beam of the frame module, its modes in the Bridge FMU's modal superposition,
//! against the analytic beam's sine modes, under the K.1 vehicle's weight moving at 100 km/h.

use std::fmt::Write as _;
use std::sync::Arc;
use std::time::Instant;

use anyhow::Result;
use vbi_structure::beam::{ContactLoad, ModalBeam, StepCache};
use vbi_structure::frame::element::Section as Profile;
use vbi_structure::frame::simply_supported_beam;

use crate::plot::{Plot, Series};
use crate::report::{Figure, Section, Tolerance, number};

/// App. K.1.1's beam: L = 25 m, E = 2.87e9 N/m², A = 4.52 m², I = 2.887 m⁴, 2303 kg/m.
const LENGTH: f64 = 25.0;
const PROFILE: Profile = Profile { youngs_modulus: 2.87e9, area: 4.52, second_moment: 2.887, mass_per_length: 2303.0 };
/// Its vehicle, 5750 kg, as its weight, N, at v = 27.78 m/s.
const FORCE: f64 = 5750.0 * 9.81;
const SPEED: f64 = 27.78;
/// The modes kept: the analytic beam's ten, and the finite-element beam's up to its tenth's frequency.
const MODES: usize = 10;
/// The element counts (the thesis raised them in steps of ten and found 250 converged).
pub const ELEMENTS: [usize; 7] = [5, 10, 20, 50, 100, 250, 500];

/// The peak midspan deflection of `beam` under the force crossing it, m (steps of 0.5 ms).
fn peak_midspan(mut beam: ModalBeam) -> Result<f64> {
    let h = 5e-4;
    let steps = (LENGTH / SPEED / h).ceil() as usize;
    let mut cache = StepCache::default();
    let mut peak = 0.0f64;
    for k in 0..steps {
        let contact =
            ContactLoad { x: SPEED * k as f64 * h, speed: SPEED, force: [FORCE, 0.0, 0.0], unsprung_mass: 0.0 };
        beam.advance(k as f64 * h, h, &[contact], &mut cache).map_err(anyhow::Error::msg)?;
        peak = peak.max(beam.deflection(0.5 * LENGTH).abs());
    }
    Ok(peak)
}

/// The study: the finite-element beam's peak and first frequency over the analytic ones.
pub fn section() -> Result<Section> {
    let started = Instant::now();
    let ei = PROFILE.youngs_modulus * PROFILE.second_moment;
    let analytic = ModalBeam::new(LENGTH, ei, PROFILE.mass_per_length, 0.0, MODES);
    let (f1, f10) = (analytic.circular_frequency(1), analytic.circular_frequency(MODES));
    let exact = peak_midspan(analytic)?;
    let mut table = String::from("| elements | peak midspan / analytic − 1 | f₁ / analytic − 1 |\n|---|---|---|\n");
    let mut rows = Vec::new();
    for elements in ELEMENTS {
        let frame = simply_supported_beam(LENGTH, PROFILE, elements);
        let two_pi = 2.0 * std::f64::consts::PI;
        let modes = frame.modes_below(1.02 * f10 / two_pi, 3 * elements + 3).map_err(anyhow::Error::msg)?;
        let track: Vec<usize> = (0..=elements).collect();
        let first = modes.frequencies().into_iter().find(|f| *f > 0.5 * f1 / two_pi).unwrap_or(f64::NAN);
        let beam = ModalBeam::on_track(Arc::new(frame.track_modes(&modes, &track).map_err(anyhow::Error::msg)?), 0.0);
        let ratio = peak_midspan(beam)? / exact;
        let _ = writeln!(table, "| {elements} | {:+.2e} | {:+.2e} |", ratio - 1.0, first * two_pi / f1 - 1.0);
        rows.push((elements, ratio));
    }
    let at = |n: usize| rows.iter().find(|(e, _)| *e == n).map_or(f64::NAN, |(_, r)| *r);
    let figures = vec![
        Figure::new(
            "mesh.k1.20-elements",
            "finite-element beam, 20 elements (1.25 m each): peak midspan deflection over the analytic beam's",
            at(20),
            1.0,
            Tolerance::Relative(1e-5),
            "",
            "the analytic beam (App. D.3), ten modes",
        ),
        Figure::new(
            "mesh.k1.250-elements",
            "finite-element beam, 250 elements (the thesis's converged mesh): peak midspan over the analytic beam's",
            at(250),
            1.0,
            Tolerance::Relative(1e-6),
            "",
            "the analytic beam (App. D.3), ten modes",
        )
        .noting("the thesis's Ansys beam converged here to within 2.5 % of Matlab (Fig. K.1); ours converges to rounding, so that 2.5 % is not the mesh's (the thesis does not say what it is)"),
    ];
    let plot = Plot {
        file: "mesh-k1.svg".into(),
        title: "App. K.1's beam: finite-element peak midspan deflection against the elements".into(),
        x_label: "elements".into(),
        y_label: "|peak / analytic peak − 1|".into(),
        series: vec![Series {
            name: "peak midspan deflection".into(),
            points: rows.iter().map(|(e, r)| (*e as f64, (r - 1.0).abs())).collect(),
        }],
    };
    Ok(Section {
        title: "Convergence: the finite-element beam's mesh (App. K.1)".into(),
        text: format!(
            "App. K.1's 25 m beam as frame elements (the frame module that builds the tied arches), its modes up \
             to the analytic beam's tenth frequency in the Bridge FMU's modal superposition, under the K.1 \
             vehicle's weight ({} N) crossing at {SPEED} m/s: the peak midspan deflection over the analytic \
             beam's with ten modes (App. D.3), and the first frequency over the analytic one, against the number \
             of elements. The thesis did the same with its Ansys beam (Fig. K.1) and found it converged at 250 \
             elements. Hermite elements with consistent masses converge as the fourth power of the element \
             length in frequency.",
            number(FORCE)
        ),
        figures,
        tables: vec![table],
        plots: vec![plot],
        seconds: started.elapsed().as_secs_f64(),
    })
}
