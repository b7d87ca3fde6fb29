//! An observer that interrupts a test at its first checkpoint past a strain, keeping the
//! checkpoint's bytes, and the check that a test resumed from them gives the uninterrupted
//! bits: shared by the 2D checkpoint tests and the 3D package's
//! (`crates/loess-dem3d/tests/checkpoint.rs`, which names its library `loess_dem`).

use loess_dem::params::Params;
use loess_dem::protocol::observer::Saved;
use loess_dem::protocol::{self, Monitor, Observer, Task, TestCheckpoint};
use loess_dem::world::World;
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

/// Runs the test of `world` at σ3 = 100 kPa whole, then stopped at a checkpoint in
/// consolidation (strain 0 is due at its first check) and in mid-shear (strain 0.0008), and
/// resumed from the bytes a checkpoint file holds: each resumed test must be the whole one.
pub fn assert_resumes_to_the_uninterrupted_bits(world: &World, params: &Params) {
    let whole = protocol::run_test(world.clone(), 100e3, params, &()).unwrap();
    for at in [0.0, 0.0008] {
        let observer = InterruptAt {
            strain: at,
            kept: Mutex::new(None),
        };
        let stopped = protocol::run_test(world.clone(), 100e3, params, &observer);
        assert!(
            matches!(stopped, Err(loess_dem::Error::Interrupted { .. })),
            "{stopped:?}"
        );
        let bytes = (observer.kept.into_inner().unwrap()).expect("a checkpoint was written");
        let Ok(TestCheckpoint::Running(state)) = postcard::from_bytes(&bytes) else {
            panic!("no running checkpoint at strain {at}");
        };
        let resumed = state.run(params, &()).unwrap();
        assert_eq!(resumed, whole, "resumed at strain {at}");
    }
}
