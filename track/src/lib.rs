//! vbi-track: the rail a train rides on, vertical and the same under every wheel, shifted by the
//! wheel's position x (m, from the bridge's left support, upward positive):
//!
//! - [`spectrum`]: the published irregularity spectra (ISO 8608, FRA classes, the German spectra);
//! - [`random`]: a seeded random rail of a spectrum over a band of wavelengths;
//! - [`shapes`]: harmonics and the shapes at the bridge's ends (cosine dip, ramp, step and ramp);
//! - [`wheel`]: wheel defects (out of round, thesis eq. D.55, and flats);
//! - [`spec`]: the scenario's `[track]` table and the rail it describes ([`Rail`]).
//!
//! No FMI and no scenario parser: the Vehicle FMU and `vbi profile` build their rail from here.

pub mod random;
pub mod shapes;
pub mod spec;
pub mod spectrum;
pub mod wheel;

pub use random::RandomRail;
pub use spec::{Irregularity, Rail, Track};
pub use spectrum::Spectrum;
