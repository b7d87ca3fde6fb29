//! The membrane that carries axial load (SPEC §3, the floors issue): its chains add
//! `2 k_l d_m ε / W` to σ1 while they hold, and the grains tied to it stay tied.

use crate::common;
use loess_dem::protocol;
use loess_dem::records::Record;
use loess_dem::scene::{Lateral, Scene};

/// Membrane disc diameter \[mm\]: one in 20 of the specimen's 20 mm height, so the chain has
/// 20 links of exactly one diameter and `n = H / d_m` holds without rounding.
const D_M_MM: f64 = 1.0;
/// `k_l` [N/m]: the grains' Emod · 1 m. The chains then add 1e8 Pa per unit strain over the
/// specimen's 10 mm, 10 MPa per percent: far above what the fluid-like grains carry.
const K_L: f64 = 5.0e8;

/// A frictionless, unbonded specimen, whose grains carry σ3 and nothing more, sheared a
/// little at σ3 = 100 kPa, its membrane carrying axial load (`carries`) or not.
fn sheared(carries: bool) -> Vec<Record> {
    let mut scene: Scene = common::small_scene();
    scene.contact.fric = 0.0;
    scene.contact.bond.bond_rate = 0.0;
    scene.protocol.final_strain = 0.004;
    scene.protocol.record_strain_interval = 0.0002;
    let Lateral::Membrane(m) = &mut scene.boundary.lateral else {
        unreachable!("the small scene has a membrane")
    };
    m.disc_diameter_mm = Some(D_M_MM);
    m.carries_axial_load = carries;
    if carries {
        m.axial_link_n_per_m = Some(K_L);
    }
    let params = common::params(&scene);
    let (world, _) = common::prepare(&params);
    protocol::run_test(world, 100.0e3, &params, &())
        .expect("the test runs")
        .records
}

/// Least-squares slope of `y` against `x`.
fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    sxy / sxx
}

#[test]
fn two_carrying_chains_add_two_k_l_d_m_over_w_to_the_axial_stiffness() {
    let (free, carrying) = (sheared(false), sheared(true));
    // The same specimen and the same strains: the difference of σ1 is what the chains carry.
    // After the platens' ramp (the first 0.05 %), up to 0.4 %: small strain, chains straight.
    // Records fall at slightly other strains (the time steps differ): the free run's σ1 is
    // read at the carrying run's strains, linearly between its records.
    let free_sigma1 = |e: f64| {
        let k = free
            .partition_point(|r| r.axial_strain < e)
            .clamp(1, free.len() - 1);
        let (a, b) = (&free[k - 1], &free[k]);
        let t = (e - a.axial_strain) / (b.axial_strain - a.axial_strain);
        a.sigma1_kpa + t * (b.sigma1_kpa - a.sigma1_kpa)
    };
    let last = free.last().expect("records").axial_strain;
    let added: Vec<(f64, f64)> = carrying
        .iter()
        .filter(|c| c.axial_strain >= 0.001 && c.axial_strain <= last)
        .map(|c| {
            (
                c.axial_strain,
                (c.sigma1_kpa - free_sigma1(c.axial_strain)) * 1e3,
            )
        })
        .collect();
    assert!(added.len() >= 10, "{} records", added.len());
    let width = 10.0e-3;
    let expected = 2.0 * K_L * D_M_MM * 1e-3 / width;
    let measured = slope(&added);
    // 5 %: the grains' own σ1 differs between the runs by a few kPa (the chains take some of
    // the platen load in consolidation, so the grains start from another state), against the
    // 100 kPa per 0.1 % strain the chains add; the width grows by under 0.1 % this early.
    assert!(
        (measured / expected - 1.0).abs() < 0.05,
        "chains add {measured:.4e} Pa per unit strain, formula {expected:.4e}"
    );
}

#[test]
fn bond_grains_ties_every_grain_within_the_bonding_gap_of_the_membrane_and_nothing_else() {
    let mut scene = common::small_scene();
    let Lateral::Membrane(m) = &mut scene.boundary.lateral else {
        unreachable!("the small scene has a membrane")
    };
    m.bond_grains = true;
    m.carries_axial_load = true;
    // A wide gap, so that many grains along the sides are tied.
    scene.contact.bond.bonding_gap_ratio = 0.2;
    let params = common::params(&scene);
    let (world, report) = common::prepare(&params);
    let state = protocol::TestState::start(world, 100.0e3, &params, &()).expect("boundaries on");
    let w = &state.world;
    let gap = params.bonding.gap_ratio * w.discs.mean_grain_radius();
    let grains = w.discs.grains;
    let mut expected = 0;
    for i in 0..grains {
        for j in grains..w.discs.len() {
            let (a, b) = (&w.discs.discs[i], &w.discs.discs[j]);
            expected += usize::from((b.pos - a.pos).norm() - a.radius - b.radius < gap);
        }
    }
    let tied = w
        .contacts
        .iter()
        .filter(|(p, c)| c.is_bonded() && !w.discs.is_grain(p.j.index()))
        .count();
    assert!(expected > 10, "{expected} grains touch the membrane");
    assert_eq!(tied, expected, "grain–membrane bonds");
    assert_eq!(w.bonds.membrane, expected);
    // The bond rate counts the grains' bonds alone.
    assert_eq!(w.bonds.installed, report.bonds.installed);
    assert_eq!(w.bonds.intact(), report.bonds.installed + expected);
}
