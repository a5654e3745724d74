//! Observers look at the system after initialization and after each macro step; they are not part of
//! the coupling algorithm (the libcosim idea). The [`Recorder`] streams chosen variables to a CSV; the
//! [`EnergyMonitor`] adds up the work done across power bonds.

mod energy;
mod interrupt;
mod range;
mod recorder;
mod stability;

pub use energy::{EnergyMonitor, InterfaceWork, PowerBond};
pub use interrupt::Interrupt;
pub use range::RangeGuard;
pub use recorder::{Column, Peak, Recorder};
pub use stability::StabilityGuard;

use crate::Result;
use crate::system::System;

/// Sees the system after initialization (step 0) and after each macro step.
pub trait Observer {
    /// Called at communication point t after step `step` (0: after initialization).
    fn observe(&mut self, step: usize, t: f64, sim: &mut System) -> Result<()>;
    /// Whether it looks at step `step`.
    fn looks_at(&self, _step: usize) -> bool {
        true
    }
    /// Told before step 0 how many steps the run takes (its last is at the end time).
    fn run_length(&mut self, _steps: usize) {}
    /// Whether what it reads needs every input set to its source's output at the point (the master
    /// then makes the interface consistent before calling it; see [`crate::communication`]).
    fn needs_consistent_interface(&self) -> bool {
        true
    }
    /// The run is over (or stopped): write out what is pending.
    fn finish(&mut self) -> Result<()> {
        Ok(())
    }
}
