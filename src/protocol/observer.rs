//! What a running job tells the outside world and asks of it: progress, records,
//! checkpoints and interrupts. The stages compute; observers write files and draw bars.

use super::test::TestCheckpoint;
use crate::error::Result;
use crate::records::Record;
use crate::world::World;
use std::sync::atomic::{AtomicBool, Ordering};

/// Progress reports from a running job; `()` reports nothing.
pub trait Monitor: Sync {
    /// `task` (e.g. `"σ3 = 100 kPa"`) is at `fraction` of its `stage`.
    fn progress(&self, task: &str, stage: &str, fraction: f64);
}

impl Monitor for () {
    fn progress(&self, _: &str, _: &str, _: f64) {}
}

/// A running test's observer: its progress, each record as it is made, and when to write a
/// checkpoint or stop. Every method but `progress` does nothing by default.
pub trait Observer: Monitor {
    /// A new record of the test at `confining` \[Pa\].
    fn record(&self, _confining: f64, _record: &Record) -> Result<()> {
        Ok(())
    }

    /// Whether the test at `confining` should write a checkpoint now, at axial strain
    /// `strain` (asked every [`super::CHECK_EVERY`] steps).
    fn checkpoint_due(&self, _confining: f64, _strain: f64) -> bool {
        false
    }

    /// Writes a test's checkpoint (when due, when the test ends, and on an interrupt).
    fn checkpoint(&self, _state: &TestCheckpoint) -> Result<()> {
        Ok(())
    }

    /// Whether the test at `confining` should write a ParaView frame now, at axial strain
    /// `strain` (asked every [`super::CHECK_EVERY`] steps of shearing).
    fn frame_due(&self, _confining: f64, _strain: f64) -> bool {
        false
    }

    /// Writes a ParaView frame of a test's `world` at axial strain `strain` (when due, and at
    /// the start and end of every stage).
    fn frame(&self, _confining: f64, _strain: f64, _world: &World) -> Result<()> {
        Ok(())
    }

    /// Whether the job has been asked to stop (asked every [`super::CHECK_EVERY`] steps).
    fn interrupted(&self) -> bool {
        false
    }
}

impl Observer for () {}

/// Set by the first interrupt request; the stages stop at their next check.
static INTERRUPT: AtomicBool = AtomicBool::new(false);

/// Asks the running stages to write a checkpoint and stop at their next check (the program's
/// SIGINT/SIGTERM handler calls it). Returns whether an interrupt was already requested.
pub fn request_interrupt() -> bool {
    INTERRUPT.swap(true, Ordering::SeqCst)
}

/// Whether an interrupt was requested.
pub fn interrupt_requested() -> bool {
    INTERRUPT.load(Ordering::Relaxed)
}
