//! One contact driven through prescribed displacements (YADE's LawTester style), against the
//! closed forms of SPEC §2.

use crate::common;

use loess_dem::math::Vector;
use loess_dem::params::{ContactLaw, StiffnessModel};
use loess_dem::step::geometry;
use loess_dem::step::law::{self, linear};
use loess_dem::world::contacts::{Bond, BreakMode, Contact};
use loess_dem::world::discs::Disc;

const EMOD: f64 = 5.0e8; // Pa
const KRATIO: f64 = 3.0;
const RA: f64 = 0.4e-3;
const RB: f64 = 0.6e-3;
const DT: f64 = 1.0e-7;

fn law() -> ContactLaw {
    ContactLaw::linear_contact_bond(
        StiffnessModel::Deformability {
            emod: EMOD,
            kratio: KRATIO,
        },
        0.5,
        500.0e3,
        400.0e3,
    )
}

/// Two discs with centres `gap + RA + RB` apart along x (negative gap = overlap).
fn pair(gap: f64) -> (Disc, Disc) {
    let a = Disc::new(Vector::zeros(), RA, 2716.0);
    let b = Disc::new(Vector::new(RA + RB + gap, 0.0), RB, 2716.0);
    (a, b)
}

/// kn of the deformability method written out: Emod · 2 min(R) · 1 m / (RA + RB).
fn kn_expected() -> f64 {
    EMOD * 2.0 * RA.min(RB) / (RA + RB)
}

fn bonded(c: &mut Contact) {
    let area = linear::bond_area(RA, RB);
    c.bond = Bond::Intact {
        gap0: 0.0,
        tension: law().cb_tens * area,
        shear: law().cb_shears * area,
        friction: 0.0,
    };
}

#[test]
fn normal_force_is_kn_times_overlap() {
    for overlap in [1e-7, 1e-6, 5e-6] {
        let (a, b) = pair(-overlap);
        let mut c = common::grain_contact(&law(), &a, &b);
        assert!((c.kn - kn_expected()).abs() < 1e-9 * kn_expected());
        assert!((c.ks - kn_expected() / KRATIO).abs() < 1e-9 * kn_expected());
        let f = law::evaluate(&mut c, &geometry::disc_disc(&a, &b), DT, 0);
        let expected = kn_expected() * overlap;
        assert!(
            (f.normal - expected).abs() < 1e-9 * expected,
            "{} vs {expected}",
            f.normal
        );
        assert_eq!(f.shear, 0.0);
    }
}

#[test]
fn unbonded_pair_carries_no_tension() {
    let (a, b) = pair(1e-7);
    let mut c = common::grain_contact(&law(), &a, &b);
    let f = law::evaluate(&mut c, &geometry::disc_disc(&a, &b), DT, 0);
    assert_eq!((f.normal, f.shear), (0.0, 0.0));
}

/// Pulls a bonded pair apart in steps of `step` and returns the largest tension carried and
/// the force after the break.
fn pull_apart(step: f64) -> (f64, law::ContactForce, BreakMode) {
    let (a, mut b) = pair(0.0);
    let mut c = common::grain_contact(&law(), &a, &b);
    bonded(&mut c);
    let mut max_tension: f64 = 0.0;
    for _ in 0..100_000 {
        b.pos.x += step;
        let f = law::evaluate(&mut c, &geometry::disc_disc(&a, &b), DT, 0);
        if let Some(mode) = f.broke {
            return (max_tension, f, mode);
        }
        max_tension = max_tension.max(-f.normal);
    }
    panic!("the bond never broke");
}

#[test]
fn bonded_pair_breaks_in_tension_at_cb_tens_times_area() {
    let strength = law().cb_tens * linear::bond_area(RA, RB);
    // Each step adds 0.1 % of the strength, so the last force carried is within 0.1 % of it.
    let step = 1e-3 * strength / kn_expected();
    let (max_tension, after, mode) = pull_apart(step);
    assert_eq!(mode, BreakMode::Tension);
    assert!(
        (max_tension - strength).abs() < 0.01 * strength,
        "{max_tension} vs {strength}"
    );
    assert_eq!(
        (after.normal, after.shear),
        (0.0, 0.0),
        "tensile break zeroes forces"
    );
}

#[test]
fn bonded_pair_breaks_in_shear_at_cb_shears_times_area_then_obeys_coulomb() {
    let area = linear::bond_area(RA, RB);
    let strength = law().cb_shears * area;
    let overlap = 1e-6;
    let (mut a, b) = pair(-overlap);
    let mut c = common::grain_contact(&law(), &a, &b);
    bonded(&mut c);
    // Slide A along −y, i.e. B along +t relative to A, 0.1 % of the strength per step.
    a.vel = Vector::new(0.0, -1e-3 * strength / (c.ks * DT));
    let mut max_shear: f64 = 0.0;
    for _ in 0..100_000 {
        let f = law::evaluate(&mut c, &geometry::disc_disc(&a, &b), DT, 0);
        if let Some(mode) = f.broke {
            assert_eq!(mode, BreakMode::Shear);
            assert!(
                (max_shear - strength).abs() < 0.01 * strength,
                "{max_shear} vs {strength}"
            );
            let fn_ = kn_expected() * overlap;
            assert!(
                (f.normal - fn_).abs() < 1e-9 * fn_,
                "shear break keeps the normal force"
            );
            assert!(
                f.shear.abs() <= 0.5 * fn_ * (1.0 + 1e-12),
                "then the Coulomb limit applies"
            );
            assert!(f.shear.abs() > 0.0);
            return;
        }
        max_shear = max_shear.max(f.shear.abs());
    }
    panic!("the bond never broke");
}

#[test]
fn unbonded_pair_slides_at_fric_times_normal_force() {
    let overlap = 2e-6;
    let (mut a, b) = pair(-overlap);
    let mut c = common::grain_contact(&law(), &a, &b);
    // 20,000 steps of ks·v·dt slide 2 mm·s⁻¹·2 ms: far past the slip limit.
    a.vel = Vector::new(0.0, 1e-2);
    let mut last = law::ContactForce::default();
    for _ in 0..20_000 {
        last = law::evaluate(&mut c, &geometry::disc_disc(&a, &b), DT, 0);
    }
    let limit = 0.5 * kn_expected() * overlap;
    assert!(
        (last.shear.abs() - limit).abs() < 1e-9 * limit,
        "{} vs {limit}",
        last.shear
    );
    // B slides along −t relative to A, so the force on B points along +t.
    assert!(last.shear > 0.0);
}

#[test]
fn bond_across_a_gap_is_stress_free_at_that_gap() {
    let gap = 3e-6;
    let (a, mut b) = pair(gap);
    let mut c = common::grain_contact(&law(), &a, &b);
    let area = linear::bond_area(RA, RB);
    c.bond = Bond::Intact {
        gap0: gap,
        tension: 1e9 * area,
        shear: 1e9 * area,
        friction: 0.0,
    };
    let f = law::evaluate(&mut c, &geometry::disc_disc(&a, &b), DT, 0);
    assert!(f.normal.abs() < 1e-6 * kn_expected() * gap);
    b.pos.x -= 1e-6; // closing the gap pushes
    let f = law::evaluate(&mut c, &geometry::disc_disc(&a, &b), DT, 0);
    assert!((f.normal - kn_expected() * 1e-6).abs() < 1e-6 * kn_expected() * 1e-6);
}

#[test]
fn direct_stiffnesses_are_used_as_given() {
    let mut l = law();
    l.stiffness = StiffnessModel::Direct { kn: 1e8, ks: 2.5e7 };
    let (a, b) = pair(-1e-6);
    let c = common::grain_contact(&l, &a, &b);
    assert_eq!((c.kn, c.ks), (1e8, 2.5e7));
    let mut c = c;
    let f = law::evaluate(&mut c, &geometry::disc_disc(&a, &b), DT, 0);
    assert!((f.normal - 100.0).abs() < 1e-9);
}
