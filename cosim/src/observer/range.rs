//! A plausibility guard: connected outputs that must stay within bounds the application knows from
//! physics (a rail under a wheel does not accelerate at 10 g). It reads the newest samples, so it
//! costs a comparison per bounded connection and step.

use crate::observer::Observer;
use crate::system::System;
use crate::{Error, Result};

/// Stops a run when a bounded connection's newest value leaves ±bound.
#[derive(Clone, Debug, Default)]
pub struct RangeGuard {
    bounds: Vec<(usize, f64)>,
    /// (connection, least value, what falling below it means).
    floors: Vec<(usize, f64, String)>,
}

impl RangeGuard {
    /// Bounds as (connection index, largest |value|).
    pub fn new(sim: &System, bounds: Vec<(usize, f64)>) -> Result<Self> {
        let m = sim.connections().len();
        if let Some(b) = bounds.iter().find(|(c, b)| *c >= m || b.is_nan() || *b <= 0.0) {
            return Err(Error::Invalid(format!(
                "range bound {b:?} does not name one of the {m} connections with a positive bound"
            )));
        }
        Ok(RangeGuard { bounds, floors: vec![] })
    }

    /// Also stops a run when a connection's value falls below its floor, saying what that means.
    pub fn with_floors(mut self, sim: &System, floors: Vec<(usize, f64, String)>) -> Result<Self> {
        let m = sim.connections().len();
        if let Some((c, f, _)) = floors.iter().find(|(c, f, _)| *c >= m || f.is_nan()) {
            return Err(Error::Invalid(format!("floor {f} does not name one of the {m} connections (connection {c})")));
        }
        self.floors = floors;
        Ok(self)
    }
}

impl Observer for RangeGuard {
    fn needs_consistent_interface(&self) -> bool {
        false
    }

    fn observe(&mut self, _step: usize, _t: f64, sim: &mut System) -> Result<()> {
        for &(c, bound) in &self.bounds {
            let value = sim.latest(c);
            if value.abs() > bound {
                return Err(Error::OutOfRange { output: sim.connections()[c].from.name.clone(), value, bound });
            }
        }
        for (c, floor, meaning) in &self.floors {
            let value = sim.latest(*c);
            if value < *floor {
                let output = sim.connections()[*c].from.name.clone();
                return Err(Error::BelowFloor { output, value, floor: *floor, meaning: meaning.clone() });
            }
        }
        Ok(())
    }
}
