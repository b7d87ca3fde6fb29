//! Checkpoint and resume in 3D: a test saved between two steps (in consolidation and in
//! shearing) and continued from the checkpoint's bytes gives the uninterrupted test's bits, as
//! `tests/operations/checkpoint.rs` shows in 2D.

// The 3D library, under the name the shared test code uses.
extern crate loess_dem3d as loess_dem;

#[path = "../../../tests/common/interrupt.rs"]
mod interrupt;

use interrupt::InterruptAt;
use loess_dem3d::protocol::{self, TestCheckpoint};
use loess_dem3d::scene::{Scene, overrides, validate};
use std::path::PathBuf;
use std::sync::Mutex;

#[test]
fn a_3d_test_resumed_from_its_checkpoint_gives_the_uninterrupted_bits() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/3d/quickstart_3d.ron");
    let mut scene = Scene::load(&path).unwrap();
    for set in [
        "material.size_factor=200",
        "protocol.final_strain=0.0015",
        "protocol.record_strain_interval=0.0005",
        // A coarse consolidation: this test is about bits, not equilibrium.
        "protocol.consolidation_ratio=1e-2",
        "protocol.consolidation_stress_tol=0.05",
    ] {
        overrides::apply(&mut scene, set, &path).unwrap();
    }
    let params = validate::validate(&scene, &path).unwrap();
    let (world, _) = protocol::prepare_shared(&params, &(), None).unwrap();
    let whole = protocol::run_test(world.clone(), 100e3, &params, &()).unwrap();
    // Strain 0 is due at the first check of consolidation; 0.0008 in mid-shear.
    for at in [0.0, 0.0008] {
        let observer = InterruptAt {
            strain: at,
            kept: Mutex::new(None),
        };
        let stopped = protocol::run_test(world.clone(), 100e3, &params, &observer);
        assert!(
            matches!(stopped, Err(loess_dem3d::Error::Interrupted { .. })),
            "{stopped:?}"
        );
        let bytes = (observer.kept.into_inner().unwrap()).expect("a checkpoint was written");
        let Ok(TestCheckpoint::Running(state)) = postcard::from_bytes(&bytes) else {
            panic!("no running checkpoint at strain {at}");
        };
        let resumed = state.run(&params, &()).unwrap();
        assert_eq!(resumed, whole, "resumed at strain {at}");
    }
}
