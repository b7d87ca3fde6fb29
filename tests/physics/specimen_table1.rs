//! Specimen relations against the paper's Table 1 (`src/tables/paper/table1_specimens.csv`).

use crate::common;
use loess_dem::specimen::{porosity, psd};

#[test]
fn eq7_gives_table1_particle_counts_within_two_percent() {
    // SPEC §1: size factor 19.1 with the band-midpoint mean diameter reproduces the counts
    // within 1.2 %; 2 % leaves room for the table's rounding of n2d to two decimals.
    let mut scene = common::small_scene();
    scene.specimen.width_mm = 39.1;
    scene.specimen.height_mm = 80.0;
    for row in common::reference("table1_specimens.csv") {
        let (rho, n2d, count) = (row[0], row[3], row[4]);
        scene.material.dry_density_g_cm3 = rho;
        let p = common::params(&scene);
        assert_eq!(p.material.porosity, n2d, "Table1 porosity for ρd = {rho}");
        let m = psd::particle_count(0.0391 * 0.080, n2d, p.material.mean_diameter());
        let err = (m as f64 - count).abs() / count;
        assert!(
            err < 0.02,
            "ρd = {rho}: {m} particles vs {count} ({:.2} %)",
            100.0 * err
        );
    }
}

#[test]
fn void_ratio_matches_table1_to_its_rounding() {
    for row in common::reference("table1_specimens.csv") {
        // Only e: the table's n_3d column is not e/(1+e) of its own e column at this rounding
        // (ρd = 1.4: e = 0.94 gives n = 0.485, the table says 0.49).
        let (rho, e) = (row[0], row[1]);
        let e_ours = porosity::void_ratio(2.716, rho);
        assert!(
            (e_ours - e).abs() <= 0.005 + 1e-12,
            "ρd = {rho}: e = {e_ours} vs {e}"
        );
    }
}

#[test]
fn reconstructed_porosity_follows_table1_within_a_hundredth() {
    // SPEC §1: the reconstruction with e_max ≈ 0.95, e_min ≈ 0.58 fits Table 1 roughly.
    for row in common::reference("table1_specimens.csv") {
        let (rho, n2d) = (row[0], row[3]);
        let ours =
            porosity::reconstructed_porosity_2d(porosity::void_ratio(2.716, rho), 0.95, 0.58);
        assert!((ours - n2d).abs() < 0.012, "ρd = {rho}: {ours} vs {n2d}");
    }
}
