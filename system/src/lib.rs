//! A scenario as a coupled system of FMUs: its two FMUs packaged and kept in a cache keyed by their
//! structure ([`package`]), opened and joined by the wheel–rail connections with the coupling scheme
//! `[run]` names and the monitors that stop a diverging run ([`coupled`]), a train standing on the
//! bridge for the energy test ([`standing`]), and parameter studies over speeds and damping
//! ([`sweep`]). The command line and the verification report are built on it; it knows the models
//! only through the FMI API.

pub mod coupled;
pub mod package;
pub mod standing;
pub mod sweep;

/// The largest |value|, NaN if any value is (so that a non-finite sample never passes as small).
pub fn peak(values: &[f64]) -> f64 {
    values.iter().fold(0.0, |m: f64, v| if v.is_nan() || m.is_nan() { f64::NAN } else { m.max(v.abs()) })
}
