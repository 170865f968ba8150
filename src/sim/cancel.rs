//! Cancellation of a running piece: a flag the worker sets when its heartbeat finds the lease
//! ended (the study was cancelled or the piece taken over), which the simulator reads at a
//! few points where stopping is cheap (between realizations, every few thousand time steps,
//! per panel of the spectral grid), never inside the step kernel.

use std::sync::atomic::{AtomicBool, Ordering};

use super::error::SimError;

/// Time steps between two looks at the flag: ~1 ms of work, so a cancel stops a run within
/// about a millisecond while the look costs nothing measurable.
pub const STEPS_PER_CHECK: usize = 2048;

/// A flag shared by the worker (which sets it) and the simulation (which reads it).
#[derive(Debug, Default)]
pub struct Cancel(AtomicBool);

impl Cancel {
    /// A flag that is never set (the command line, the benchmarks, the tests).
    pub fn never() -> &'static Cancel {
        static NEVER: Cancel = Cancel(AtomicBool::new(false));
        &NEVER
    }

    pub fn set(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    pub fn is_set(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// `Err(SimError::Cancelled)` once the flag is set.
    pub fn check(&self) -> Result<(), SimError> {
        if self.is_set() {
            Err(SimError::Cancelled)
        } else {
            Ok(())
        }
    }
}
