//! What a running job tells the outside world and asks of it: progress, records,
//! checkpoints and interrupts. The stages compute; observers write files and draw bars.

use crate::error::Result;
use crate::records::Record;
use crate::world::World;
use serde::Serialize;
use std::sync::atomic::{AtomicBool, Ordering};

/// Whose stages run: the specimen's (genesis, or an imported packing's relaxation), or the
/// test's at a confining pressure \[Pa\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Task {
    /// Genesis or relaxation of the specimen.
    Specimen,
    /// The test at this confining pressure \[Pa\].
    Test(f64),
}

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

    /// Whether `task` should write a checkpoint now, at axial strain `strain` (0 before
    /// shearing; asked every [`super::CHECK_EVERY`] steps).
    fn checkpoint_due(&self, _task: Task, _strain: f64) -> bool {
        false
    }

    /// Writes a checkpoint of `task` (when due, when a test ends, and on an interrupt).
    fn checkpoint(&self, _task: Task, _saved: &Saved) -> Result<()> {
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

/// A stage's state as a checkpoint holds it, its type erased: the observer stores it without
/// knowing the stage, and resuming code decodes it as the type it wrote.
pub trait Checkpoint {
    /// The state's bytes (postcard).
    fn encode(&self) -> Vec<u8>;
}

impl<T: Serialize> Checkpoint for T {
    fn encode(&self) -> Vec<u8> {
        postcard::to_stdvec(self).expect("checkpoint state serialises")
    }
}

/// A checkpoint to write: the state, the axial strain it was taken at (0 before shearing),
/// and whether the task has finished (a test's result, kept for a resume).
pub struct Saved<'a> {
    /// The state.
    pub state: &'a dyn Checkpoint,
    /// Axial strain at the checkpoint.
    pub strain: f64,
    /// Whether it is the finished task's result.
    pub finished: bool,
}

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

/// Installs the SIGINT/SIGTERM handler of the program and the examples: the first signal asks
/// the running tests to write a checkpoint and stop ([`request_interrupt`]), a second exits
/// at once with status 130. Without it a signal still stops the run, only without its
/// checkpoint, and a background job (whose shell ignores SIGINT) does not stop at all. Calls
/// after the first do nothing.
pub fn install_interrupt_handler() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let installed = ctrlc::set_handler(|| {
            if request_interrupt() {
                std::process::exit(crate::error::EXIT_INTERRUPTED.into());
            }
            eprintln!("\ninterrupted: writing checkpoints (press Ctrl-C again to quit at once)");
        });
        if let Err(e) = installed {
            eprintln!("warning: no interrupt handler ({e}): Ctrl-C will not write a checkpoint");
        }
    });
}
