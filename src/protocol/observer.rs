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
    /// A new record of the test at `confining` [Pa].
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

/// Set by the first SIGINT or SIGTERM; the stages stop at their next check.
static INTERRUPT: AtomicBool = AtomicBool::new(false);

/// Installs the SIGINT/SIGTERM handler: the first signal asks the running tests to write a
/// checkpoint and stop, a second one exits at once with status 130.
pub fn install_interrupt_handler() -> std::result::Result<(), String> {
    ctrlc::set_handler(|| {
        if INTERRUPT.swap(true, Ordering::SeqCst) {
            std::process::exit(crate::error::EXIT_INTERRUPTED.into());
        }
        eprintln!("\ninterrupted: writing checkpoints (press Ctrl-C again to quit at once)");
    })
    .map_err(|e| e.to_string())
}

/// Whether SIGINT or SIGTERM arrived since the handler was installed.
pub fn interrupt_requested() -> bool {
    INTERRUPT.load(Ordering::Relaxed)
}
