//! The commands around a 3D run: `predict` at a density between Table 1's, the ParaView
//! frames of a specimen of spheres read back with `vtkio`, and a cylinder's packing written
//! out and imported again.

// The 3D library, under the name the shared test code uses.
extern crate loess_dem3d as loess_dem;

#[path = "../../../tests/common/frames.rs"]
mod frames;
#[path = "../../../tests/common/store.rs"]
mod store;

use frames::{array, piece};
use loess_dem3d::calibrate::wet_dry::{PREDICT_SCENE, WetDry};
use loess_dem3d::job::{self, JobOptions};
use loess_dem3d::protocol;
use loess_dem3d::scene::{Particles, Scene, VtkOutput, overrides, validate};
use std::path::{Path, PathBuf};

/// Between Table 1's densities the 2D build interpolates n2d; spheres pack n3d from the
/// density itself, Eq. 8–10, so the predicted scene takes no porosity and runs as it is.
#[test]
fn predict_between_table_1s_densities_packs_the_densitys_own_n3d() {
    let (text, name) = PREDICT_SCENE;
    let path = Path::new(name);
    let base = Scene::parse(text, path).unwrap();
    let laws = WetDry::paper();
    let p = laws.predict(base, path, 1.55, 6.0).unwrap();
    assert_eq!(p.interpolated_porosity, None);
    assert_eq!(p.bond_rate, laws.bond_rate(1.55, 6.0).unwrap());
    let params = validate::validate(&p.scene, path).expect("the predicted scene is valid");
    // Eq. 9 and 10 written out: e = Gs/ρd − 1, n = e/(1 + e) = 1 − ρd/Gs.
    let n3d = 1.0 - 1.55 / p.scene.material.specific_gravity;
    assert!(
        (params.material.porosity - n3d).abs() < 1e-12,
        "{} against {n3d}",
        params.material.porosity
    );
}

/// The cuboid of spheres (`scenes/3d/quickstart_3d.ron` at size factor 200, about 350
/// spheres), one test to 0.2 % strain with a frame every 0.05 %: a point per sphere filling
/// the box in all three directions, the spheres' radii, and the installed bonds intact.
#[test]
fn frames_hold_a_point_per_sphere_in_3d_with_its_radius_and_the_bonds() {
    let path = bundled("quickstart_3d.ron");
    let mut scene = Scene::load(&path).unwrap();
    for set in [
        "material.size_factor=200",
        "protocol.confining_kpa=[100]",
        "protocol.final_strain=0.002",
    ] {
        overrides::apply(&mut scene, set, &path).unwrap();
    }
    scene.output.vtk = Some(VtkOutput {
        every_strain: 0.0005,
    });
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let options = JobOptions {
        packings: Some(store::packings().clone()),
        ..JobOptions::new(&out)
    };
    let summary = job::run(&scene, &path, &options, &()).unwrap();
    let dir = out.join("vtk/test_100kpa");
    let first = piece(&dir.join("grains_0000.vtp"));
    let spheres = summary.particles;
    assert_eq!(first.num_points(), spheres, "rigid walls: the grains only");

    // The points span the specimen's box in x, y and z alike (39.1 × 80 × 39.1 mm).
    let xyz: Vec<f64> = first.points.cast_into::<f64>().unwrap();
    assert_eq!(xyz.len(), 3 * spheres);
    let span = |axis: usize| {
        let c = xyz.iter().skip(axis).step_by(3);
        let (lo, hi) = c.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
        hi - lo
    };
    let spans = [span(0), span(1), span(2)];
    let widest = spans.iter().copied().fold(0.0, f64::max);
    assert!(spans.iter().all(|&s| s > 0.3 * widest), "spans {spans:?} m");

    let radius = array(&first.data.point, "radius");
    let [lo, hi] = summary.specimen.radius_range_m;
    assert_eq!(radius.iter().copied().fold(f64::INFINITY, f64::min), lo);
    assert_eq!(radius.iter().copied().fold(0.0, f64::max), hi);

    let contacts = piece(&dir.join("contacts_0000.vtp"));
    let bond = array(&contacts.data.cell, "bond");
    assert_eq!(contacts.lines.as_ref().unwrap().num_cells(), bond.len());
    let intact = bond.iter().filter(|&&b| b == 1.0).count();
    assert_eq!(
        intact, summary.specimen.bonds.installed,
        "every bond, intact"
    );
}

/// The bundled 3D scene `name`'s path.
fn bundled(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/3d")
        .join(name)
}

/// The bundled cylinder at size factor 200 (about 270 spheres), its scene file's path.
fn cylinder() -> (Scene, PathBuf) {
    let path = bundled("cylinder_3d.ron");
    let mut scene = Scene::load(&path).unwrap();
    overrides::apply(&mut scene, "material.size_factor=200", &path).unwrap();
    (scene, path)
}

/// A cylinder's packing written out loads back into a cylinder (the 2D twin:
/// `tests/physics/boundaries.rs`): the same spheres, and relaxed in the tube with the
/// contact friction, the jammed packing keeps its stress within 2 %, as in 2D.
#[test]
fn a_cylinders_packing_written_out_loads_back_into_its_tube() {
    let (scene, path) = cylinder();
    let params = validate::validate(&scene, &path).unwrap();
    let (world, original) =
        protocol::prepare_shared(&params, &(), Some(store::packings())).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("specimen.csv");
    loess_dem3d::output::write_particles(&file, world.discs.grains()).unwrap();
    let mut imported = scene.clone();
    imported.specimen.particles = Particles::FromCsv(file.clone());
    let params = validate::validate(&imported, &path).unwrap();
    let (loaded, report) = protocol::prepare_shared(&params, &(), None).unwrap();
    assert_eq!(loaded.discs.grains, world.discs.grains);
    let (a, b) = (world.discs.grain_volume(), loaded.discs.grain_volume());
    assert!((a - b).abs() < 1e-12 * a, "same solid volume");
    assert!(report.bonds.contacts_at_bonding > 0);
    let kept = report.stress_kpa / original.stress_kpa;
    assert!(
        (kept - 1.0).abs() < 0.02,
        "{} kPa became {} kPa",
        original.stress_kpa,
        report.stress_kpa
    );
    // A sphere outside the tube, though inside its box, is refused with its line.
    let text = std::fs::read_to_string(&file).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let r = params.material.bands[0].d_min / 2.0;
    lines.push(format!("{r},{},{r},{r}", scene.specimen.height_mm * 5e-4));
    std::fs::write(&file, lines.join("\n")).unwrap();
    let e = validate::validate(&imported, &path)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&format!("specimen.csv:{}:", lines.len())) && e.contains("cylinder"),
        "{e}"
    );
}
