//! Shared helpers of the integration tests: small scenes built in code.
#![allow(dead_code)]

pub mod energy;
pub mod frames;
pub mod interrupt;
pub mod store;

pub use store::packings;

use loess_dem::params::Params;
use loess_dem::protocol::{self, SpecimenReport};
use loess_dem::scene::{Lateral, MembraneSpec, Scene, validate};
use loess_dem::world::World;
use std::path::Path;

/// A small bonded specimen: 10 × 20 mm at the paper's size factor (about 400 discs),
/// one confining pressure, a short shear.
pub fn small_scene() -> Scene {
    let mut s = Scene {
        name: "small".into(),
        ..Scene::default()
    };
    s.specimen.width_mm = 10.0;
    s.specimen.height_mm = 20.0;
    s.protocol.confining_kpa = vec![100.0];
    s.protocol.final_strain = 0.01;
    s.protocol.loading_rate_m_s = 0.05;
    s.boundary.lateral = Lateral::Membrane(MembraneSpec::default());
    // 28 diameters across, the packing densifies in avalanches: at ρd 1.7 one friction step
    // from the same state gave n2d 0.1923 or 0.1859 (a jump of 0.006, beyond the default
    // ± 0.002 that the full-size specimen meets), so this specimen is held to ± 0.005.
    s.generation.porosity_tolerance = 0.005;
    s
}

/// Validated parameters of a scene built in code.
pub fn params(scene: &Scene) -> Params {
    validate::validate(scene, Path::new("<test>")).expect("test scenes are valid")
}

/// The rows of numbers of one of the paper's tables ([`loess_dem::tables::Table::paper`]).
pub fn reference(name: &str) -> Vec<Vec<f64>> {
    (loess_dem::tables::Table::paper(name))
        .expect("the paper's tables are built in")
        .rows
}

/// Two equal discs of radius `r` [m], 1 µm apart along x in the middle of a 10 × 20 mm box,
/// closing at `speed` [m/s] each.
pub fn head_on_pair(r: f64, speed: f64) -> loess_dem::world::World {
    use loess_dem::math::Vector;
    use loess_dem::world::discs::{Disc, DiscSet};
    use rand::SeedableRng;
    let mut a = Disc::new(Vector::new(4.0e-3, 10.0e-3), r, 2716.0);
    let mut b = Disc::new(Vector::new(4.0e-3 + 2.0 * r + 1.0e-6, 10.0e-3), r, 2716.0);
    a.vel.x = speed;
    b.vel.x = -speed;
    loess_dem::world::World::new(
        DiscSet::from_grains(vec![a, b]),
        loess_dem::world::walls::WallSet::rigid_box(
            loess_dem::math::Vector::new(10.0e-3, 20.0e-3),
            2.0e-3,
        ),
        rand_chacha::ChaCha8Rng::seed_from_u64(1),
    )
}

/// Runs the paper study `id` from its scene in `scenes/paper/`, with `overrides` applied, in a
/// temporary folder, and puts it beside the paper's tables.
pub fn run_study(id: &str, overrides: &[&str]) -> loess_dem::paper::Comparison {
    run_study_with(id, overrides, |_| ())
}

/// [`run_study`] with the scene also changed by `edit` (a subset of the swept values).
pub fn run_study_with(
    id: &str,
    overrides: &[&str],
    edit: impl FnOnce(&mut Scene),
) -> loess_dem::paper::Comparison {
    run_preset_with(
        id,
        loess_dem::paper::figures::Preset::Physical,
        overrides,
        edit,
    )
}

/// [`run_study_with`] on the study's scene under `preset` (`scenes/paper/` or
/// `scenes/paper_pfc/`).
pub fn run_preset_with(
    id: &str,
    preset: loess_dem::paper::figures::Preset,
    overrides: &[&str],
    edit: impl FnOnce(&mut Scene),
) -> loess_dem::paper::Comparison {
    use loess_dem::paper::{self, compare, figures};
    let study = paper::study(id).expect("a study of SPEC §6");
    let path = figures::preset_path(study.id, preset);
    let mut scene = Scene::load(&path).expect("paper scenes load");
    for o in overrides {
        loess_dem::scene::overrides::apply(&mut scene, o, &path).expect("valid override");
    }
    edit(&mut scene);
    let dir = tempfile::tempdir().unwrap();
    let options = loess_dem::sweep::SweepOptions {
        packings: Some(packings().clone()),
        ..Default::default()
    };
    let report =
        loess_dem::sweep::run(&scene, &path, dir.path(), &options, &()).expect("the sweep runs");
    for c in &report.cases {
        assert!(
            c.error.is_none(),
            "case {} failed: {:?}",
            c.case.index,
            c.error
        );
    }
    compare::compare(study, &report).expect("reference tables read")
}

/// Column `k` (a quantity of the study) of every row: ours, and the paper's.
pub fn column(c: &loess_dem::paper::Comparison, k: usize) -> (Vec<f64>, Vec<Option<f64>>) {
    let ours = c
        .rows
        .iter()
        .map(|r| r.ours[k].expect("every case has the value"))
        .collect();
    (ours, c.rows.iter().map(|r| r.paper[k]).collect())
}

/// The bonded specimen of `params`, its packing from [`packings`].
pub fn prepare(params: &Params) -> (World, SpecimenReport) {
    protocol::prepare_shared(params, &(), Some(packings())).expect("test specimens prepare")
}

/// A fresh grain–grain record for discs `a` (disc 0) and `b` (disc 1) under `law`, with the
/// law's grain friction: what a neighbour refresh would make.
pub fn grain_contact(
    law: &loess_dem::params::ContactLaw,
    a: &loess_dem::world::discs::Disc,
    b: &loess_dem::world::discs::Disc,
) -> loess_dem::world::contacts::Contact {
    use loess_dem::step::law::pairing::{self, Bodies, PairKinds};
    use loess_dem::world::contacts::{DiscId, Pair};
    let kinds = PairKinds {
        grain_friction: law.fric,
        membrane_friction: 0.0,
        membrane_damping: 0.0,
    };
    let pair = Pair {
        i: DiscId(0),
        j: DiscId(1),
    };
    pairing::contact(law, &kinds, Bodies::Grains(pair, a, b))
}
