//! An observer that interrupts a test at its first checkpoint past a strain, keeping the
//! checkpoint's bytes: shared by the 2D checkpoint tests and the 3D package's
//! (`crates/loess-dem3d/tests/checkpoint.rs`, which names its library `loess_dem`).

use loess_dem::protocol::observer::Saved;
use loess_dem::protocol::{Monitor, Observer, Task};
use std::sync::Mutex;

/// Asks for one checkpoint at the first check at or past `strain`, keeps its bytes, then
/// interrupts.
pub struct InterruptAt {
    /// The strain of the checkpoint.
    pub strain: f64,
    /// Its bytes, once written.
    pub kept: Mutex<Option<Vec<u8>>>,
}

impl Monitor for InterruptAt {
    fn progress(&self, _: &str, _: &str, _: f64) {}
}

impl Observer for InterruptAt {
    fn checkpoint_due(&self, _: Task, strain: f64) -> bool {
        strain >= self.strain
    }

    fn checkpoint(&self, _: Task, saved: &Saved) -> loess_dem::Result<()> {
        let mut kept = self.kept.lock().unwrap();
        if kept.is_none() {
            *kept = Some(saved.state.encode());
        }
        Ok(())
    }

    fn interrupted(&self) -> bool {
        self.kept.lock().unwrap().is_some()
    }
}
