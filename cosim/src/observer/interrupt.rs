//! A stop on request: a flag that something outside the run sets (a signal handler, another thread),
//! looked at after each step, so that a run stops at a communication point with what the other
//! observers recorded until then intact.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::observer::Observer;
use crate::system::System;
use crate::{Error, Result};

/// Stops a run once `flag` is set, naming `what` set it.
#[derive(Clone, Debug)]
pub struct Interrupt {
    flag: Arc<AtomicBool>,
    what: String,
}

impl Interrupt {
    /// Watches `flag`; `what` names the cause in the error (e.g. "SIGINT or SIGTERM").
    pub fn new(flag: Arc<AtomicBool>, what: impl Into<String>) -> Self {
        Interrupt { flag, what: what.into() }
    }
}

impl Observer for Interrupt {
    fn needs_consistent_interface(&self) -> bool {
        false
    }

    fn observe(&mut self, _step: usize, _t: f64, _sim: &mut System) -> Result<()> {
        if self.flag.load(Ordering::Relaxed) { Err(Error::Interrupted { what: self.what.clone() }) } else { Ok(()) }
    }
}
