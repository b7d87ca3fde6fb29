//! Checkpoint and resume in 3D: a test saved between two steps (in consolidation and in
//! shearing) and continued from the checkpoint's bytes gives the uninterrupted test's bits, as
//! `tests/operations/checkpoint.rs` shows in 2D; on the cuboid between walls and on the
//! cylinder in its shell.

// The 3D library, under the name the shared test code uses.
extern crate loess_dem3d as loess_dem;

#[path = "../../../tests/common/interrupt.rs"]
mod interrupt;
#[path = "../../../tests/common/store.rs"]
mod store;

use loess_dem3d::protocol;
use loess_dem3d::scene::{Scene, overrides, validate};
use std::path::PathBuf;

#[test]
fn a_3d_test_resumed_from_its_checkpoint_gives_the_uninterrupted_bits() {
    resumes("quickstart_3d.ron");
}

#[test]
fn a_cylinder_in_its_membrane_resumed_from_its_checkpoint_gives_the_uninterrupted_bits() {
    resumes("cylinder_3d.ron");
}

/// The bundled 3D scene `name`, coarse and short, interrupted and resumed.
fn resumes(name: &str) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/3d")
        .join(name);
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
    let (world, _) = protocol::prepare_shared(&params, &(), Some(store::packings())).unwrap();
    interrupt::assert_resumes_to_the_uninterrupted_bits(&world, &params);
}
