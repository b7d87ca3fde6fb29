//! The flexible membrane and platen servo hold the confining pressure (SPEC §3–4).

use crate::common;
use loess_dem::protocol::{self, StopReason};

#[test]
fn frictionless_unbonded_specimen_consolidates_to_sigma3_within_two_percent() {
    let mut scene = common::small_scene();
    scene.contact.fric = 0.0;
    scene.contact.bond.bond_rate = 0.0;
    scene.protocol.final_strain = 0.002;
    scene.protocol.record_strain_interval = 0.001;
    let params = common::params(&scene);
    let (world, _) = common::prepare(&params);
    let run = protocol::run_test(world, 100.0e3, &params, &()).unwrap();
    assert!(
        matches!(run.consolidation, StopReason::Equilibrium { .. }),
        "{:?}",
        run.consolidation
    );
    let start = &run.records[0];
    assert!(
        (start.sigma3_kpa - 100.0).abs() < 2.0,
        "lateral {} kPa",
        start.sigma3_kpa
    );
    assert!(
        (start.sigma1_kpa - 100.0).abs() < 2.0,
        "axial {} kPa",
        start.sigma1_kpa
    );
    assert_eq!(start.bonds_intact, 0);
}

#[test]
fn measured_lateral_stress_stays_on_target_while_shearing() {
    let params = common::params(&common::small_scene());
    let (world, _) = common::prepare(&params);
    let run = protocol::run_test(world, 200.0e3, &params, &()).unwrap();
    let shear = &run.records[1..];
    let mean = shear.iter().map(|r| r.sigma3_kpa).sum::<f64>() / shear.len() as f64;
    assert!((mean - 200.0).abs() < 0.02 * 200.0, "mean σ3 {mean}");
    for r in shear {
        assert!(
            (r.sigma3_kpa - 200.0).abs() < 0.05 * 200.0,
            "σ3 {} at ε {}",
            r.sigma3_kpa,
            r.axial_strain
        );
    }
    let last = shear.last().unwrap();
    assert!(last.axial_strain >= params.protocol.final_strain - 1e-9);
}
