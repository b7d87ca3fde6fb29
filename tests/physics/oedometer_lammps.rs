//! Our oedometer against an independent code: LAMMPS's K0 compression of the shared 7,000-disc
//! packing with frictional walls (`tests/reference/lammps/`), same discs, law and protocol
//! (`scenes/k0_lammps.ron`). Shortened to 0.5 % strain here; `examples/k0_lammps.rs` runs the
//! whole 1 % and draws both curves.

use loess_dem::analysis::curves;
use loess_dem::records::Record;
use loess_dem::scene::Scene;
use std::path::Path;

/// LAMMPS's curve: `(axial strain, [top, bottom, lateral mean])` [kPa].
fn lammps() -> Vec<(f64, [f64; 3])> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/reference/lammps/k0_frictional_walls.csv");
    let table = loess_dem::tables::Table::read(&path).unwrap();
    let col = |name: &str| table.column(name, &path).unwrap();
    let (e, top, bottom) = (
        col("axial_strain"),
        col("sigma_yy_top_kpa"),
        col("sigma_yy_bottom_kpa"),
    );
    let (left, right) = (col("sigma_xx_left_kpa"), col("sigma_xx_right_kpa"));
    (0..e.len())
        .map(|k| (e[k], [top[k], bottom[k], 0.5 * (left[k] + right[k])]))
        .collect()
}

/// `curve` at `strain`, linear between its points.
fn at(curve: &[(f64, [f64; 3])], strain: f64) -> [f64; 3] {
    [0, 1, 2].map(|j| curves::interpolate(curve, strain, |p| (p.0, p.1[j])))
}

fn ours(records: &[Record]) -> Vec<(f64, [f64; 3])> {
    records
        .iter()
        .map(|r| {
            (
                r.axial_strain,
                [r.sigma_top_kpa, r.sigma_bottom_kpa, r.sigma3_kpa],
            )
        })
        .collect()
}

#[test]
fn k0_compression_matches_lammps_top_bottom_and_lateral_within_5_percent() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/k0_lammps.ron");
    let mut scene = Scene::load(&path).unwrap();
    scene.protocol.final_strain = 0.005;
    let sim = loess_dem::job::simulate(&scene, &path, &(), None).unwrap();
    let (mine, theirs) = (ours(&sim.curves[0]), lammps());
    // The start state is the packing's own: both codes read it at about 245 kPa.
    let start = at(&mine, 0.0);
    for (j, s) in start.iter().enumerate() {
        assert!((s - 245.0).abs() < 15.0, "start stress {j}: {s} kPa");
    }
    // The bound, 5 %: the codes share the law but not the integrator (our records
    // average the stresses since the previous record, 0.005 % of strain; LAMMPS samples
    // them), the clipping of a tensile normal force, or the friction cap's normal force.
    for strain in [0.0025, 0.005] {
        let (a, b) = (at(&mine, strain), at(&theirs, strain));
        for (j, name) in ["top", "bottom", "lateral"].iter().enumerate() {
            let error = (a[j] - b[j]) / b[j];
            assert!(
                error.abs() < 0.05,
                "{name} at ε {strain}: ours {:.1} kPa, LAMMPS {:.1} kPa ({:+.1} %)",
                a[j],
                b[j],
                100.0 * error
            );
        }
    }
}
