//! The 3D build end to end on a small cuboid of bonded spheres (`scenes/3d/quickstart_3d.ron`
//! at twice its grain size, about 350 spheres) and on a small cylinder in its membrane
//! (`scenes/3d/cylinder_3d.ron`, as coarse, about 270): Eq. 7's 3D analogue, genesis to
//! Table 1's n3d, the bond rate, σ3 held by the four lateral walls or the shell, and a
//! Mohr–Coulomb series; and the scenes the 3D build refuses.

// The 3D library, under the name the shared test code uses.
extern crate loess_dem3d as loess_dem;

#[path = "../../../tests/common/store.rs"]
mod store;

use loess_dem3d::job::{self, Simulation};
use loess_dem3d::scene::{Lateral, MembraneSpec, Scene, overrides};
use std::f64::consts::PI;
use std::path::PathBuf;

fn scene_path() -> PathBuf {
    bundled("quickstart_3d.ron")
}

fn bundled(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/3d")
        .join(name)
}

/// The bundled 3D quickstart at size factor 200, at three pressures to 2 % axial strain.
fn small() -> Scene {
    coarse(&scene_path())
}

/// The bundled scene at `path` at size factor 200, at three pressures to 2 % axial strain.
fn coarse(path: &std::path::Path) -> Scene {
    let mut scene = Scene::load(path).unwrap();
    for set in [
        "material.size_factor=200",
        "protocol.confining_kpa=[100, 250, 400]",
        "protocol.final_strain=0.02",
    ] {
        overrides::apply(&mut scene, set, path).unwrap();
    }
    scene
}

#[test]
fn a_small_cuboid_runs_a_triaxial_series() {
    // The four lateral walls hold σ3 on the mean within the 2D servo's tolerance.
    series(&small(), &scene_path(), 1.0, 0.01);
}

/// The cylinder: generated in its tube, sheared in the shell. The shell applies σ3 exactly
/// (tests/membrane.rs); what it measures is the grains' push on it, which differs by the
/// shell's inertia and its links, and must hold σ3 on the mean as the walls do, within 1 %.
#[test]
fn a_small_cylinder_runs_a_triaxial_series_in_its_membrane() {
    let path = bundled("cylinder_3d.ron");
    series(&coarse(&path), &path, PI / 4.0, 0.01);
}

/// Runs `scene` (of `path`) and checks the series: Eq. 7 on the specimen's volume, `section`
/// of its bounding box; n3d; the bond rate; σ3 held on the mean within `sigma3_tolerance`;
/// strength rising with σ3.
fn series(scene: &Scene, path: &std::path::Path, section: f64, sigma3_tolerance: f64) {
    let sim = simulate(scene, path);
    let s = &sim.summary;
    // n3d from the dry density (Eq. 8–9): e = Gs ρw / ρd − 1, n = e / (1 + e).
    let m = &scene.material;
    let e = m.specific_gravity / m.dry_density_g_cm3 - 1.0;
    let n3d = e / (1.0 + e);
    // Eq. 7 in 3D: M = 6 V (1 − n) / (π D³), D the number-weighted mean diameter.
    let d = m
        .psd
        .iter()
        .map(|b| 0.5 * (b.d_min_mm + b.d_max_mm) * b.fraction)
        .sum::<f64>()
        / m.psd.iter().map(|b| b.fraction).sum::<f64>()
        * m.size_factor;
    let (w, h) = (scene.specimen.width_mm, scene.specimen.height_mm);
    let count = 6.0 * w * h * w * section * (1.0 - n3d) / (PI * d.powi(3));
    assert_eq!(
        s.particles,
        count.round() as usize,
        "Eq. 7's 3D analogue: {count}"
    );
    // Genesis ends within generation.porosity_tolerance of the target.
    let porosity = s.specimen.porosity;
    let tolerance = scene.generation.porosity_tolerance;
    assert!(
        (porosity - n3d).abs() <= tolerance,
        "n {porosity} against {n3d}"
    );
    for t in &s.tests {
        // The bond rate is exact to one bond (SPEC §2), in 3D as in 2D.
        let rate = t.bonds_installed as f64 / t.contacts_at_bonding as f64;
        let wanted = scene.contact.bond.bond_rate;
        assert!(
            (rate - wanted).abs() <= 1.0 / t.contacts_at_bonding as f64,
            "{rate}"
        );
        let err = (t.sigma3_mean_kpa - t.confining_kpa).abs() / t.confining_kpa;
        assert!(
            err < sigma3_tolerance,
            "σ3 {} at {}",
            t.sigma3_mean_kpa,
            t.confining_kpa
        );
    }
    // A bonded, frictional specimen: strength rising with σ3, cohesion and friction > 0.
    let peaks: Vec<f64> = s.tests.iter().map(|t| t.strength_kpa).collect();
    assert!(peaks.windows(2).all(|p| p[1] > p[0]), "{peaks:?}");
    let mc = s.mohr_coulomb.as_ref().expect("three pressures fit");
    assert!(
        mc.cohesion_kpa > 0.0 && mc.friction_angle_deg > 0.0,
        "{mc:?}"
    );
    let held: Vec<f64> = s.tests.iter().map(|t| t.sigma3_mean_kpa).collect();
    eprintln!(
        "{} spheres, n {porosity:.4}; σ3 held {held:.1?} kPa; peaks {peaks:.1?} kPa; c {:.1} kPa, φ {:.1}°",
        s.particles, mc.cohesion_kpa, mc.friction_angle_deg
    );
}

/// The series of `scene` (of `path`), its packing from the tests' store.
fn simulate(scene: &Scene, path: &std::path::Path) -> Simulation {
    job::simulate(scene, path, &(), Some(store::packings())).unwrap()
}

/// Rolling resistance lifts the unbonded spheres' φ as it lifts the discs'
/// (`tests/paper/paper_submodels.rs`): here 24.1° free and 38.4° at μ_r 0.3 (31.7° at 0.1;
/// the discs' 23.3°, 31.8° and 40.1° on a box of as many grains). Asked: at least 3° more, a
/// fifth of the rise, as the 2D test asks a fifth of its study's.
#[test]
fn rolling_resistance_lifts_the_unbonded_friction_angle_of_spheres() {
    let phi = |set: &[&str]| {
        let mut scene = small();
        for s in ["bond_rate=0", "protocol.final_strain=0.08"]
            .iter()
            .chain(set)
        {
            overrides::apply(&mut scene, s, &scene_path()).unwrap();
        }
        let sim = simulate(&scene, &scene_path());
        sim.summary
            .mohr_coulomb
            .expect("three pressures")
            .friction_angle_deg
    };
    let (free, rolling) = (phi(&[]), phi(&["rolling=Linear(mu_r: 0.3)"]));
    assert!(
        rolling >= free + 3.0,
        "unbonded φ at μ_r 0 and 0.3: {free:.1}°, {rolling:.1}°"
    );
}

/// The error the 3D build gives `scene`.
fn refusal(scene: &Scene) -> String {
    match job::simulate(scene, &scene_path(), &(), None) {
        Ok(_) => panic!("the 3D build ran a scene it should refuse"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_3d_build_refuses_what_it_has_not_yet() {
    let mut two = small();
    two.dimension = 2;
    let e = refusal(&two);
    assert!(e.contains("dimension") && e.contains("loess-dem"), "{e}");
    // The membrane wraps a cylinder, the rigid servo walls bound a cuboid.
    let mut membrane = small();
    membrane.boundary.lateral = Lateral::Membrane(MembraneSpec::default());
    let e = refusal(&membrane);
    assert!(
        e.contains("boundary.lateral") && e.contains("Cylinder"),
        "{e}"
    );
    let cylinder = || coarse(&bundled("cylinder_3d.ron"));
    let mut walls = cylinder();
    walls.boundary.lateral = Lateral::RigidWalls { friction: 0.0 };
    let e = refusal(&walls);
    assert!(
        e.contains("boundary.lateral") && e.contains("Cuboid"),
        "{e}"
    );
    let mut deep = cylinder();
    deep.specimen.depth_mm = Some(30.0);
    let e = refusal(&deep);
    assert!(e.contains("specimen.depth_mm"), "{e}");
    let mut carrying = cylinder();
    carrying.boundary.lateral = Lateral::Membrane(MembraneSpec {
        carries_axial_load: true,
        ..MembraneSpec::default()
    });
    let e = refusal(&carrying);
    assert!(e.contains("boundary.lateral.carries_axial_load"), "{e}");
}
