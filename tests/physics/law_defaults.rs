//! The contact law's sub-models at their defaults are the paper's model, bit for bit: two
//! small scenes (`tests/reference/default_law/`, a bonded specimen under the membrane and one
//! between rigid walls whose new contacts are born bonded, with dashpots and wall friction)
//! give the very curves that the code wrote before the sub-models existed, and the bond
//! sub-models set to their neutral values (φ_b 0, cv 0) give them too. (Rolling at μ_r 0
//! does not: its moment spring still shortens the stable time step.)

use loess_dem::job::{self, JobOptions};
use loess_dem::scene::{Scene, ShearStrength, StrengthScatter};
use std::path::{Path, PathBuf};

fn reference_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference/default_law")
}

/// The curves of `scene` (read from `path`), run on two threads.
fn curves(scene: &Scene, path: &Path, dir: &Path) -> Vec<u8> {
    let options = JobOptions {
        out_dir: dir.to_path_buf(),
        threads: Some(2),
        ..Default::default()
    };
    job::run(scene, path, &options, &()).unwrap();
    std::fs::read(dir.join("curves.csv")).unwrap()
}

fn check(name: &str) {
    let path = reference_dir().join(format!("{name}.ron"));
    let scene = Scene::load(&path).unwrap();
    let before = std::fs::read(reference_dir().join(format!("{name}.curves.csv"))).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let now = curves(&scene, &path, &tmp.path().join("default"));
    assert!(now.len() > 1000, "curves were written");
    assert!(
        now == before,
        "{name}: the default law's curves changed:\n{}",
        String::from_utf8_lossy(&now)
    );
    let mut neutral = scene.clone();
    neutral.contact.bond.shear_strength = ShearStrength::MohrCoulomb { phi_b_deg: 0.0 };
    neutral.contact.bond.strength_scatter = StrengthScatter::Normal { cv: 0.0 };
    let slots = curves(&neutral, &path, &tmp.path().join("neutral"));
    assert!(
        slots == before,
        "{name}: the neutral sub-models' curves differ"
    );
}

#[test]
fn a_bonded_specimen_under_the_membrane_is_unchanged() {
    check("membrane");
}

#[test]
fn rigid_walls_with_born_bonds_and_dashpots_are_unchanged() {
    check("rigid");
}
