//! Material genesis and bonding (SPEC §1–2) on a reduced specimen: the porosity of Table 1 at
//! every dry density, a real contact network at the isotropic stress p0, bonds on contacts and
//! stress-free, a clear error for a target out of reach, and a packing shared across
//! numerical settings (`Packings::share`) or kept in a store on disk.

use crate::common;
use loess_dem::protocol::{self, genesis};
use loess_dem::scene::Scene;
use loess_dem::step::{StepPipeline, geometry, law};
use loess_dem::world::World;

/// The reduced specimen (about 400 discs) at dry density `rho`.
fn scene(rho: f64) -> Scene {
    let mut s = common::small_scene();
    s.material.dry_density_g_cm3 = rho;
    s
}

#[test]
fn every_table1_density_reaches_its_porosity_with_a_contact_network() {
    for rho in [1.4, 1.5, 1.6, 1.7] {
        let params = common::params(&scene(rho));
        let g = &params.generation;
        let (world, report) = common::prepare(&params);
        let genesis = report.genesis.as_ref().expect("a generated specimen");
        let target = params.material.porosity;
        // The tolerance is the scene's own (SPEC §1: ± 0.002 by default).
        assert!(
            (world.porosity() - target).abs() <= g.porosity_tolerance,
            "ρd {rho}: porosity {} against {target}",
            world.porosity()
        );
        // p0 at bonding within ± 20 % (the bound; the servo's own tolerance is 5 %).
        let p0 = g.stress / 1e3;
        assert!(
            (report.stress_kpa - p0).abs() <= 0.2 * p0,
            "ρd {rho}: stress at bonding {} kPa against {p0}",
            report.stress_kpa
        );
        // A loose frictional packing still carries its stress on a network: isostatic
        // frictional discs need Z ≥ 3 (frictionless 4); 2.5 allows the small specimen's scatter
        // at the loosest density; ρd 1.7 is held to 3 below.
        assert!(
            genesis.mechanical_coordination > 2.5,
            "ρd {rho}: coordination {}",
            genesis.mechanical_coordination
        );
        assert!(genesis.friction < g.friction_start);
        if rho == 1.7 {
            assert!(
                genesis.mechanical_coordination >= 3.0,
                "ρd 1.7: coordination {}",
                genesis.mechanical_coordination
            );
        }
    }
}

#[test]
fn bonds_sit_on_contacts_and_start_stress_free() {
    let params = common::params(&scene(1.7));
    let (mut world, report) = common::prepare(&params);
    let bonds = report.bonds;
    assert_eq!(
        bonds.installed, bonds.contacts_at_bonding,
        "BR 1 bonds every candidate"
    );
    // Candidates are contacts, not gaps. A jammed packing has many near-contacts (its pair
    // distribution peaks at contact), so some pairs within 1 % of a radius do not touch:
    // 10–15 % on this specimen. The floating specimen of old had 99.9 %; a quarter separates
    // the two.
    assert!(
        (bonds.spanning_gap as f64) < 0.25 * bonds.installed as f64,
        "{} of {} bonds span a gap",
        bonds.spanning_gap,
        bonds.installed
    );
    let mean_radius = world.discs.mean_grain_radius();
    let start: Vec<_> = world.discs.grains().iter().map(|d| d.pos).collect();
    // As installed, every bond carries nothing: its reference is the gap or overlap it was
    // installed at (and its shear starts from 0). Bound: 1e-9 of the mean contact force at
    // p0, round-off of `kn (overlap + gap0)`.
    let mean_force = params.generation.stress * 2.0 * mean_radius;
    let discs = &world.discs.discs;
    for (p, c) in world.contacts.iter().filter(|(_, c)| c.is_bonded()) {
        let g = geometry::disc_disc(&discs[p.i.index()], &discs[p.j.index()]);
        let f = law::evaluate(&mut c.clone(), &g, 0.0, 0);
        assert!(
            f.normal.abs() < 1e-9 * mean_force && f.shear == 0.0,
            "a fresh bond carries {} N, {} N (mean contact force {mean_force} N)",
            f.normal,
            f.shear
        );
    }
    let sp = protocol::step_params(&params, mean_radius);
    let mut pipeline = StepPipeline::new();
    // At rest it stays at rest: only p0's contacts on the walls relax into the bonds, which
    // moves a bonded grain by about p0 / Emod of a radius (2e-5 here); a bond pulling across
    // its gap would move it by a good part of the bonding gap (1e-2 of a radius). Floaters,
    // held by no bond, keep the drift genesis left them (its equilibrium ratio is 1e-2).
    let bonds_of = genesis::contacts_per_grain(&world);
    for _ in 0..2000 {
        pipeline.step(&mut world, &sp).unwrap();
    }
    let moved = world
        .discs
        .grains()
        .iter()
        .zip(&start)
        .zip(&bonds_of)
        .filter(|(_, n)| **n >= 2)
        .map(|((d, p), _)| (d.pos - p).norm())
        .fold(0.0, f64::max);
    assert!(
        moved < 1e-3 * mean_radius,
        "a bonded grain moved {} radii in 2000 steps",
        moved / mean_radius
    );
}

#[test]
fn a_target_looser_than_the_start_friction_reaches_is_refused_with_a_way_out() {
    let mut s = scene(1.4);
    s.generation.friction_start = 0.05;
    s.generation.friction_min = 0.001;
    let params = common::params(&s);
    let err = protocol::prepare(&params, &()).expect_err("μ_g 0.05 cannot hold n = 0.23");
    let text = err.to_string();
    assert!(
        text.contains("looser") && text.contains("generation.friction_start"),
        "{text}"
    );
}

#[test]
fn mechanical_coordination_leaves_out_floaters() {
    let params = common::params(&scene(1.7));
    let (world, _) = common::prepare(&params);
    let n = genesis::contacts_per_grain(&world);
    let raw = n.iter().sum::<u32>() as f64 / n.len() as f64;
    let floaters = genesis::floater_fraction(&world);
    assert!(floaters > 0.0 && floaters < 0.5, "floaters {floaters}");
    // Leaving out grains of 0 or 1 contact raises the mean above the raw one.
    assert!(genesis::mechanical_coordination(&world) > raw);
}

/// Every disc's position, bit for bit.
fn positions(world: &World) -> Vec<(u64, u64)> {
    (world.discs.discs.iter())
        .map(|d| (d.pos.x.to_bits(), d.pos.y.to_bits()))
        .collect()
}

#[test]
fn a_case_that_shares_the_base_packing_shears_the_base_genesis() {
    let base = scene(1.7);
    let mut finer = base.clone();
    finer.numerics.dt_safety = base.numerics.dt_safety / 2.0;
    let (base, finer) = (common::params(&base), common::params(&finer));
    // Its own genesis at half the time step is another packing, so the last assert can tell
    // the shared packing from an own one.
    let own = protocol::prepare(&finer, &()).expect("prepares").0;
    let of_base = common::prepare(&base).0;
    assert_ne!(positions(&own), positions(&of_base));
    common::packings()
        .share(&finer, &base)
        .expect("only the numerics differ");
    assert_eq!(positions(&common::prepare(&finer).0), positions(&of_base));
}

#[test]
fn a_case_with_other_grains_or_masses_cannot_share() {
    let base = scene(1.7);
    let mut other_seed = base.clone();
    other_seed.seed += 1;
    let mut scaled = base.clone();
    scaled.numerics.density_scaling = 10.0;
    for other in [other_seed, scaled] {
        let refused = common::packings().share(&common::params(&other), &common::params(&base));
        assert!(refused.is_err(), "{other:?} shared the base's packing");
    }
}

/// Counts the progress reports of genesis, to tell a packing generated from one read back.
#[derive(Default)]
struct GenesisReports(std::sync::atomic::AtomicUsize);

impl protocol::Monitor for GenesisReports {
    fn progress(&self, _: &str, stage: &str, _: f64) {
        if stage == "generation" {
            self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
    }
}

impl protocol::Observer for GenesisReports {}

/// The bonded specimen of `params` from a fresh view of the store in `dir`, and whether
/// genesis ran for it.
fn from_store(params: &loess_dem::params::Params, dir: &std::path::Path) -> (Vec<u8>, bool) {
    let store = protocol::Packings::stored(dir).expect("the store folder is made");
    let reports = GenesisReports::default();
    let (world, report) =
        protocol::prepare_shared(params, &reports, Some(&store)).expect("prepares");
    let generated = reports.0.into_inner() > 0;
    assert_eq!(
        report.stored, !generated,
        "the report says where the packing came from"
    );
    let bytes = postcard::to_stdvec(&world).expect("a world serialises");
    (bytes, generated)
}

#[test]
fn a_stored_packing_is_the_genesis_bit_for_bit_and_a_damaged_one_is_made_again() {
    let params = common::params(&scene(1.6));
    let own = protocol::prepare(&params, &()).expect("prepares").0;
    let own = postcard::to_stdvec(&own).expect("a world serialises");
    let dir = tempfile::tempdir().unwrap();
    // The first run generates and stores; a later one (another process, in effect: a new
    // view of the folder) reads it back and skips genesis, with the same bits.
    assert_eq!(from_store(&params, dir.path()), (own.clone(), true));
    assert_eq!(from_store(&params, dir.path()), (own.clone(), false));
    let files: Vec<_> = std::fs::read_dir(dir.path()).unwrap().flatten().collect();
    assert_eq!(files.len(), 1, "one file per genesis, no temporary left");
    // A damaged file (or one of another build) is generated again, and replaced.
    std::fs::write(files[0].path(), b"not a packing").unwrap();
    assert_eq!(from_store(&params, dir.path()), (own.clone(), true));
    assert_eq!(from_store(&params, dir.path()), (own.clone(), false));
    // A store that cannot be written (its folder replaced by a file) keeps nothing, and the
    // run keeps its genesis.
    let lost = dir.path().join("lost");
    let store = protocol::Packings::stored(&lost).expect("the store folder is made");
    std::fs::remove_dir(&lost).unwrap();
    std::fs::write(&lost, b"").unwrap();
    let (world, _) = protocol::prepare_shared(&params, &(), Some(&store)).expect("prepares");
    assert_eq!(postcard::to_stdvec(&world).unwrap(), own);
}
