//! Bad scenes fail with an error naming the file, the field and what is allowed.

use loess_dem::scene::{Scene, validate};
use std::path::Path;

fn error_of(text: &str) -> String {
    let path = Path::new("bad.ron");
    match Scene::parse(text, path).and_then(|s| validate::validate(&s, path).map(|_| ())) {
        Ok(()) => panic!("scene was accepted: {text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn unknown_field_is_named_with_its_position() {
    let e = error_of("Scene(contact: (frict: 0.5))");
    assert!(e.starts_with("bad.ron:1:"), "{e}");
    assert!(e.contains("frict"), "{e}");
}

#[test]
fn wrong_type_is_named() {
    let e = error_of("Scene(seed: \"seven\")");
    assert!(e.starts_with("bad.ron:1:"), "{e}");
    assert!(e.to_lowercase().contains("expected"), "{e}");
}

#[test]
fn bond_rate_out_of_range_is_rejected() {
    let e = error_of("Scene(contact: (bond: (bond_rate: 1.5)))");
    assert!(
        e.contains("contact.bond.bond_rate") && e.contains("[0, 1]"),
        "{e}"
    );
}

#[test]
fn negative_diameter_is_rejected() {
    let e = error_of("Scene(material: (psd: [(d_min_mm: -0.01, d_max_mm: 0.02, fraction: 1.0)]))");
    assert!(
        e.contains("material.psd[0]") && e.contains("d_min_mm"),
        "{e}"
    );
}

#[test]
fn negative_radius_in_a_particle_file_names_the_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("p.csv"),
        "x_m,y_m,radius_m\n0.01,0.01,0.001\n0.02,0.02,-0.001\n",
    )
    .unwrap();
    let scene_path = dir.path().join("s.ron");
    let text = "Scene(specimen: (width_mm: 39.1, height_mm: 80.0, particles: FromCsv(\"p.csv\")))";
    let scene = Scene::parse(text, &scene_path).unwrap();
    let e = validate::validate(&scene, &scene_path)
        .unwrap_err()
        .to_string();
    assert!(e.contains("p.csv:3") && e.contains("radius_m"), "{e}");
}

#[test]
fn every_bundled_scene_and_sweep_case_is_valid() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut checked = 0;
    for dir in [root.clone(), root.join("paper")] {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_none_or(|e| e != "ron") {
                continue;
            }
            let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
            validate::validate(&scene, &path).unwrap_or_else(|e| panic!("{e}"));
            if scene.sweep.is_some() {
                for case in loess_dem::sweep::cases(&scene, &path).unwrap() {
                    let s = loess_dem::sweep::case_scene(&scene, &case, &path).unwrap();
                    validate::validate(&s, &path).unwrap_or_else(|e| panic!("{e}"));
                }
            }
            checked += 1;
        }
    }
    assert!(
        checked >= 9,
        "the quickstart, the reference and the paper's seven studies"
    );
}

#[test]
fn resolved_scene_round_trips() {
    let scene = Scene::default();
    let back = Scene::parse(&scene.to_ron(), Path::new("resolved.ron")).unwrap();
    assert_eq!(scene, back);
}

#[test]
fn scenes_that_would_crash_or_blow_up_are_rejected() {
    let cases = [
        (
            "Scene(specimen: (width_mm: 0.3, height_mm: 0.3))",
            "specimen",
        ),
        ("Scene(material: (size_factor: 0.001))", "specimen"),
        (
            "Scene(material: (psd: [(d_min_mm: 0.01, d_max_mm: 0.02, fraction: 1e308), (d_min_mm: 0.01, d_max_mm: 0.02, fraction: 1e308)]))",
            "material.psd",
        ),
        (
            "Scene(protocol: (confining_kpa: [100.0, 100.0]))",
            "protocol.confining_kpa[1]",
        ),
        (
            "Scene(protocol: (max_stage_steps: 18446744073709551615))",
            "protocol.max_stage_steps",
        ),
        ("Scene(numerics: (dt_safety: 1.3))", "numerics.dt_safety"),
        (
            "Scene(contact: (rolling: Linear(mu_r: -0.1)))",
            "contact.rolling.Linear.mu_r",
        ),
        (
            "Scene(contact: (rolling: Linear(mu_r: 0.1, kr_ratio: 0.0)))",
            "contact.rolling.Linear.kr_ratio",
        ),
        (
            "Scene(contact: (stiffness: Direct(kn_n_per_m: 1e6, ks_n_per_m: 0.0), rolling: Linear(mu_r: 0.1)))",
            "contact.rolling",
        ),
        (
            "Scene(contact: (bond: (shear_strength: MohrCoulomb(phi_b_deg: 90.0))))",
            "contact.bond.shear_strength.MohrCoulomb.phi_b_deg",
        ),
        (
            "Scene(contact: (bond: (strength_scatter: Normal(cv: 0.6))))",
            "contact.bond.strength_scatter.Normal.cv",
        ),
        (
            "Scene(contact: (bond: (strength_scatter: Weibull(m: 0.5))))",
            "contact.bond.strength_scatter.Weibull.m",
        ),
        (
            "Scene(contact: (damping: (viscous_normal: 3.0)))",
            "contact.damping.viscous_normal",
        ),
        (
            "Scene(boundary: (lateral: Membrane((disc_diameter_mm: Some(1e-9)))))",
            "boundary.lateral.disc_diameter_mm",
        ),
    ];
    for (text, field) in cases {
        let e = error_of(text);
        assert!(e.contains(&format!("`{field}`")), "{text}: {e}");
    }
}

#[test]
fn axial_link_fields_need_a_membrane_that_carries_axial_load() {
    let e = error_of("Scene(boundary: (lateral: Membrane((axial_link_emod_kpa: Some(1.0e5)))))");
    assert!(
        e.contains("boundary.lateral.axial_link_emod_kpa") && e.contains("carries_axial_load"),
        "{e}"
    );
}

#[test]
fn axial_link_stiffness_given_twice_or_not_positive_is_rejected() {
    let twice = error_of(
        "Scene(boundary: (lateral: Membrane((carries_axial_load: true, axial_link_emod_kpa: Some(1.0e5), axial_link_n_per_m: Some(1.0e8)))))",
    );
    assert!(
        twice.contains("boundary.lateral.axial_link_n_per_m") && twice.contains("twice"),
        "{twice}"
    );
    let negative = error_of(
        "Scene(boundary: (lateral: Membrane((carries_axial_load: true, axial_link_strength_kpa: Some(-5.0)))))",
    );
    assert!(
        negative.contains("boundary.lateral.axial_link_strength_kpa"),
        "{negative}"
    );
}
