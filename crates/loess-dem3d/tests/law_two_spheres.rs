//! Two spheres driven through prescribed motions (YADE's LawTester style), against the
//! closed forms of the 3D linear contact bond (docs/dimensions.md): `kn = Emod π min(R)² / L`,
//! a shear spring that is a vector in the tangent plane, turned with the contact frame, and
//! the two break modes on `A_c = π min(R)²`; and the rolling resistance, a moment on the
//! bending part of the relative rotation, carried with the contact frame.

use loess_dem3d::math::Vector;
use loess_dem3d::params::{ContactLaw, Rolling, StiffnessModel};
use loess_dem3d::step::geometry;
use loess_dem3d::step::law::{self, ContactForce, contact_bond, linear, rolling};
use loess_dem3d::world::contacts::{BreakMode, Contact, DiscId, Pair};
use loess_dem3d::world::discs::Disc;
use std::f64::consts::PI;

const EMOD: f64 = 5.0e8; // Pa
const KRATIO: f64 = 3.0;
const FRIC: f64 = 0.5;
const RA: f64 = 0.4e-3;
const RB: f64 = 0.6e-3;
const DT: f64 = 1.0e-7;

fn law() -> ContactLaw {
    let stiffness = StiffnessModel::Deformability {
        emod: EMOD,
        kratio: KRATIO,
    };
    ContactLaw::linear_contact_bond(stiffness, FRIC, 500.0e3, 400.0e3)
}

/// kn of PFC3D's deformability method written out.
fn kn_expected() -> f64 {
    EMOD * PI * RA.min(RB).powi(2) / (RA + RB)
}

/// Sphere A at the origin, B along x at `gap` (negative: an overlap), and their record.
fn pair(gap: f64) -> (Disc, Disc, Contact) {
    let a = Disc::new(Vector::zeros(), RA, 2716.0);
    let b = Disc::new(Vector::new(RA + RB + gap, 0.0, 0.0), RB, 2716.0);
    let (kn, ks) = linear::stiffness(&law().stiffness, RA, Some(RB));
    (a, b, Contact::new(kn, ks, FRIC, 0.0, 0.0))
}

fn bonded(c: &mut Contact) {
    let pair = Pair {
        i: DiscId(0),
        j: DiscId(1),
    };
    c.bond = contact_bond::strengths(&law(), pair, RA, RB).intact(0.0);
}

fn step(c: &mut Contact, a: &Disc, b: &Disc) -> ContactForce {
    law::evaluate(c, &geometry::disc_disc(a, b), DT, 0)
}

/// Moves `d` by one step of its velocity and spin.
fn advance(d: &mut Disc) {
    d.pos += d.vel * DT;
    d.angle += d.omega * DT;
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

#[test]
fn the_sphere_is_a_sphere() {
    let d = Disc::new(Vector::zeros(), RA, 2716.0);
    let mass = 2716.0 * 4.0 / 3.0 * PI * RA.powi(3);
    assert!(close(d.mass, mass, 1e-14), "{} vs {mass}", d.mass);
    assert!(close(d.inertia, 0.4 * mass * RA * RA, 1e-14));
    assert!(close(linear::bond_area(RA, RB), PI * RA * RA, 1e-14));
}

#[test]
fn normal_force_is_kn_times_overlap() {
    for overlap in [1e-7, 1e-6, 5e-6] {
        let (a, b, mut c) = pair(-overlap);
        assert!(close(c.kn, kn_expected(), 1e-12));
        assert!(close(c.ks, kn_expected() / KRATIO, 1e-12));
        let f = step(&mut c, &a, &b);
        assert!(close(f.normal, kn_expected() * overlap, 1e-9));
        assert_eq!(f.shear, Vector::zeros());
    }
}

/// Slides B past A at `speed` in the tangent plane (y–z) for `steps` steps; the last force.
fn slide(c: &mut Contact, a: &Disc, b: &mut Disc, speed: Vector, steps: usize) -> ContactForce {
    b.vel = speed;
    let mut f = ContactForce::default();
    for _ in 0..steps {
        f = step(c, a, b);
        advance(b);
    }
    f
}

#[test]
fn shear_force_is_ks_times_the_sliding_in_either_tangent_direction() {
    let overlap = 2e-6;
    let ks = kn_expected() / KRATIO;
    // Within the Coulomb limit: 100 steps of 1 mm/s slide 10 nm, ks · 10 nm ≪ μ kn · 2 μm.
    for dir in [Vector::y(), Vector::z(), Vector::new(0.0, 0.6, -0.8)] {
        let (a, mut b, mut c) = pair(-overlap);
        let f = slide(&mut c, &a, &mut b, dir * 1e-3, 100);
        let expected = -dir * (ks * 1e-3 * 100.0 * DT);
        // B has moved 10 nm off the axis: the normal tilts by 1e-5 rad, the force by as much.
        assert!(
            (f.shear - expected).norm() < 1e-4 * expected.norm(),
            "{dir}: {} vs {expected}",
            f.shear
        );
        assert!(f.shear.dot(&Vector::x()).abs() < 1e-4 * f.shear.norm());
    }
}

#[test]
fn unbonded_pair_slides_at_fric_times_normal_force_against_the_sliding() {
    let overlap = 2e-6;
    let (a, mut b, mut c) = pair(-overlap);
    let dir = Vector::new(0.0, 0.8, 0.6);
    // B keeps its place and slides at 1 cm/s: 10,000 steps make ks · 10 μm = kn · 3.3 μm,
    // past μ kn · 2 μm = kn · 1 μm.
    b.vel = dir * 1e-2;
    let mut f = ContactForce::default();
    for _ in 0..10_000 {
        f = step(&mut c, &a, &b);
    }
    assert_capped(f.shear, FRIC * kn_expected() * overlap, dir);
}

/// `v` is at its cap `limit`, against the motion `along`.
fn assert_capped(v: Vector, limit: f64, along: Vector) {
    assert!(close(v.norm(), limit, 1e-9), "{} vs {limit}", v.norm());
    assert!(v.normalize().dot(&-along.normalize()) > 1.0 - 1e-12, "{v}");
}

#[test]
fn bonded_pair_breaks_in_tension_at_cb_tens_times_pi_r_squared() {
    let strength = law().cb_tens * PI * RA * RA;
    let (a, mut b, mut c) = pair(0.0);
    bonded(&mut c);
    // Each step adds 0.1 % of the strength.
    b.vel = Vector::x() * (1e-3 * strength / kn_expected() / DT);
    let mut carried: f64 = 0.0;
    for _ in 0..10_000 {
        advance(&mut b);
        let f = step(&mut c, &a, &b);
        if let Some(mode) = f.broke {
            assert_eq!(mode, BreakMode::Tension);
            assert!(close(carried, strength, 2e-3), "{carried} vs {strength}");
            assert_eq!((f.normal, f.shear), (0.0, Vector::zeros()));
            return;
        }
        carried = carried.max(-f.normal);
    }
    panic!("the bond never broke");
}

#[test]
fn bonded_pair_breaks_in_shear_on_the_size_of_the_shear_vector() {
    let strength = law().cb_shears * PI * RA * RA;
    let overlap = 1e-6;
    let ks = kn_expected() / KRATIO;
    // Diagonal in the tangent plane: each component alone stays at 71 % of the strength.
    let dir = Vector::new(0.0, 1.0, 1.0).normalize();
    let (a, mut b, mut c) = pair(-overlap);
    bonded(&mut c);
    b.vel = dir * (1e-3 * strength / ks / DT);
    let mut carried: f64 = 0.0;
    for _ in 0..10_000 {
        let f = step(&mut c, &a, &b);
        advance(&mut b);
        if let Some(mode) = f.broke {
            assert_eq!(mode, BreakMode::Shear);
            assert!(close(carried, strength, 2e-3), "{carried} vs {strength}");
            // Then the Coulomb limit applies, the normal force kept.
            assert!(f.shear.norm() <= FRIC * f.normal * (1.0 + 1e-12));
            assert!(f.normal > 0.0);
            return;
        }
        carried = carried.max(f.shear.norm());
    }
    panic!("the bond never broke");
}

/// Turns the pair rigidly at spin `omega` about their contact point for `steps` steps, B's
/// shear force preloaded along y and its rolling moment about z; returns the forces and the
/// rotation that carried them.
fn turn_rigidly(omega: Vector, steps: usize) -> (ContactForce, nalgebra::Rotation3<f64>) {
    let overlap = 1e-6;
    let (mut a, mut b, mut c) = rolling_pair(-overlap);
    bonded(&mut c);
    let f0 = slide(&mut c, &a, &mut b, Vector::y() * 1e-3, 50);
    b.vel = Vector::zeros();
    roll(&mut c, &a, &mut b, Vector::z() * 100.0, 50);
    let centre = a.pos + (b.pos - a.pos).normalize() * (RA - 0.5 * overlap);
    let mut f = f0;
    let turn = nalgebra::Rotation3::new(omega * DT);
    for _ in 0..steps {
        for d in [&mut a, &mut b] {
            d.omega = omega;
            d.vel = omega.cross(&(d.pos - centre));
        }
        f = step(&mut c, &a, &b);
        for d in [&mut a, &mut b] {
            // Exact rigid motion: the positions turn about the centre.
            d.pos = centre + turn * (d.pos - centre);
        }
    }
    (f, nalgebra::Rotation3::new(omega * DT * steps as f64))
}

#[test]
fn a_rigid_turn_carries_the_shear_force_and_the_rolling_moment_with_the_pair() {
    // 0.1 rad in 1,000 steps, about an axis across the contact (a tilt of the normal), along
    // it (a twist) and a mix: the shear force and the rolling moment on B turn as the bodies
    // do, their sizes kept (the two spheres spin alike: no relative rotation adds to M_r).
    for axis in [
        Vector::z(),
        Vector::x(),
        Vector::new(1.0, 1.0, 1.0).normalize(),
    ] {
        let (f0, _) = turn_rigidly(axis * 0.0, 1);
        let (f, rotation) = turn_rigidly(axis * (0.1 / (1000.0 * DT)), 1000);
        let expected = rotation * f0.shear;
        assert!(
            (f.shear - expected).norm() < 1e-3 * f0.shear.norm(),
            "{axis}: {} vs {expected}",
            f.shear
        );
        assert!(close(f.normal, f0.normal, 1e-6));
        let expected = rotation * f0.moment;
        assert!(f0.moment.norm() > 0.0);
        assert!(
            (f.moment - expected).norm() < 1e-3 * f0.moment.norm(),
            "{axis}: {} vs {expected}",
            f.moment
        );
    }
}

const ROLLING: Rolling = Rolling {
    mu_r: 0.1,
    kr_ratio: 1.0,
};

/// [`pair`] with PFC's `rrlinear` between them: `k_r = ks R̄²`, `μ_r = 0.1`.
fn rolling_pair(gap: f64) -> (Disc, Disc, Contact) {
    let (a, b, mut c) = pair(gap);
    c.kr = rolling::stiffness(&ROLLING, c.ks, RA, RB);
    c.roll_arm = rolling::arm(&ROLLING, RA, RB);
    (a, b, c)
}

/// Spins B at `omega` in its place for `steps` steps, A at rest; the last forces.
fn roll(c: &mut Contact, a: &Disc, b: &mut Disc, omega: Vector, steps: usize) -> ContactForce {
    b.omega = omega;
    let mut f = ContactForce::default();
    for _ in 0..steps {
        f = step(c, a, b);
    }
    b.omega = Vector::zeros();
    f
}

/// The effective radius `R̄ = R_A R_B / (R_A + R_B)` written out.
fn r_bar() -> f64 {
    RA * RB / (RA + RB)
}

/// `k_r = ks R̄²` of PFC's `rrlinear` written out.
fn kr_expected() -> f64 {
    kn_expected() / KRATIO * r_bar().powi(2)
}

#[test]
fn rolling_about_either_tangent_axis_is_resisted_by_kr_up_to_mu_r_rbar_fn() {
    let overlap = 1e-6;
    let limit = ROLLING.mu_r * r_bar() * kn_expected() * overlap;
    // 100 steps at 50 rad/s turn B by 5e-4 rad, k_r · 5e-4 = 40 % of the limit; 1,000 steps
    // four times past it.
    for axis in [Vector::y(), Vector::z(), Vector::new(0.0, 0.6, -0.8)] {
        let (a, mut b, mut c) = rolling_pair(-overlap);
        let f = roll(&mut c, &a, &mut b, axis * 50.0, 100);
        let expected = -axis * (kr_expected() * 50.0 * 100.0 * DT);
        assert!(
            (f.moment - expected).norm() < 1e-9 * expected.norm(),
            "{axis}: {} vs {expected}",
            f.moment
        );
        assert!(expected.norm() < 0.5 * limit);
        let f = roll(&mut c, &a, &mut b, axis * 50.0, 900);
        assert_capped(f.moment, limit, axis);
    }
}

#[test]
fn a_twist_about_the_normal_is_not_rolling() {
    // B spins about the line of centres: the contact twists and no moment builds, as in
    // PFC3D's rrlinear; with a bending part, only that part is resisted.
    let (a, mut b, mut c) = rolling_pair(-1e-6);
    let f = roll(&mut c, &a, &mut b, Vector::x() * 50.0, 100);
    assert_eq!(f.moment, Vector::zeros());
    let (a, mut b, mut c) = rolling_pair(-1e-6);
    let f = roll(&mut c, &a, &mut b, Vector::new(50.0, 50.0, 0.0), 10);
    // The twist turns the moment about the normal as it builds: by 2.5e-5 rad a step.
    let expected = -Vector::y() * (kr_expected() * 50.0 * 10.0 * DT);
    assert!(
        (f.moment - expected).norm() < 1e-3 * expected.norm(),
        "{} vs {expected}",
        f.moment
    );
}
