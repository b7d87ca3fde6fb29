//! The 3D oedometer against an independent code: LAMMPS's K0 compression of the shared
//! 1,813-sphere packing with frictional walls (`tests/reference/lammps3d/`), same spheres,
//! law and protocol (`scenes/3d/k0_lammps_3d.ron`), as `tests/physics/oedometer_lammps.rs`
//! does in 2D.

use loess_dem3d::analysis::curves;
use loess_dem3d::job;
use loess_dem3d::scene::Scene;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// LAMMPS's curve: `(axial strain, [top, bottom, lateral mean])` [kPa].
fn lammps() -> Vec<(f64, [f64; 3])> {
    let path = root().join("tests/reference/lammps3d/k0_3d_frictional_walls.csv");
    let table = loess_dem3d::tables::Table::read(&path).unwrap();
    let col = |name: &str| table.column(name, &path).unwrap();
    let (e, top, bottom) = (
        col("axial_strain"),
        col("sigma_yy_top_kpa"),
        col("sigma_yy_bottom_kpa"),
    );
    let lateral = [
        "sigma_xx_left_kpa",
        "sigma_xx_right_kpa",
        "sigma_zz_front_kpa",
        "sigma_zz_back_kpa",
    ]
    .map(col);
    (0..e.len())
        .map(|k| {
            let mean = lateral.iter().map(|c| c[k]).sum::<f64>() / 4.0;
            (e[k], [top[k], bottom[k], mean])
        })
        .collect()
}

/// `curve` at `strain`, linear between its points.
fn at(curve: &[(f64, [f64; 3])], strain: f64) -> [f64; 3] {
    [0, 1, 2].map(|j| curves::interpolate(curve, strain, |p| (p.0, p.1[j])))
}

#[test]
fn k0_compression_matches_lammps_within_5_percent() {
    let path = root().join("scenes/3d/k0_lammps_3d.ron");
    let scene = Scene::load(&path).unwrap();
    let sim = job::simulate(&scene, &path, &(), None).unwrap();
    let records = &sim.curves[0];
    let ours: Vec<(f64, [f64; 3])> = records
        .iter()
        .map(|r| {
            (
                r.axial_strain,
                [r.sigma_top_kpa, r.sigma_bottom_kpa, r.sigma3_kpa],
            )
        })
        .collect();
    let theirs = lammps();
    for strain in [0.005, 0.01] {
        let (a, b) = (at(&ours, strain), at(&theirs, strain));
        for (k, name) in ["top", "bottom", "lateral"].iter().enumerate() {
            let err = (a[k] - b[k]) / b[k];
            eprintln!(
                "ε {strain}: {name} {:.1} against {:.1} kPa ({:+.1} %)",
                a[k],
                b[k],
                100.0 * err
            );
            assert!(
                err.abs() < 0.05,
                "{name} at {strain}: {} against {}",
                a[k],
                b[k]
            );
        }
    }
}
