//! The contact law's sub-models, each on one contact against its closed form (SPEC §2):
//! rolling resistance's moment–rotation curve and limit, a Mohr–Coulomb bond's shear limit
//! at three normal forces, and the scattered strengths' mean and coefficient of variation.

use crate::common;

use loess_dem::math::Vector;
use loess_dem::params::{ContactLaw, Rolling, StiffnessModel, StrengthScatter};
use loess_dem::step::law::contact_bond::strengths;
use loess_dem::step::law::{self, linear, rolling, strength_scatter};
use loess_dem::step::{StepPipeline, critical_dt, geometry};
use loess_dem::world::Wrench;
use loess_dem::world::contacts::Contact;
use loess_dem::world::contacts::{BreakMode, DiscId, Pair};
use loess_dem::world::discs::Disc;

const R: f64 = 0.5e-3;
const DT: f64 = 1.0e-7;
const DENSITY: f64 = 2716.0;

fn law() -> ContactLaw {
    ContactLaw::linear_contact_bond(
        StiffnessModel::Deformability {
            emod: 5.0e8,
            kratio: 3.0,
        },
        0.5,
        500.0e3,
        400.0e3,
    )
}

/// Two discs of radii `ra`, `rb` overlapping by `overlap` along x.
fn pair(ra: f64, rb: f64, overlap: f64) -> (Disc, Disc) {
    let a = Disc::new(Vector::zeros(), ra, DENSITY);
    let b = Disc::new(Vector::new(ra + rb - overlap, 0.0), rb, DENSITY);
    (a, b)
}

/// Rolls B over A at relative spin `spin` for `steps` steps (A turning at `−spin/2`, B at
/// `+spin/2`: equal radii, so the contact point does not slide), returning each step's
/// relative rotation and moment on B.
fn roll(
    c: &mut Contact,
    a: &mut Disc,
    b: &mut Disc,
    spin: f64,
    steps: usize,
    theta0: f64,
) -> Vec<(f64, f64)> {
    a.omega = -0.5 * spin;
    b.omega = 0.5 * spin;
    let mut theta = theta0;
    (0..steps)
        .map(|_| {
            let g = geometry::disc_disc(a, b);
            assert!(g.sliding.abs() < 1e-12, "pure rolling: no sliding");
            let f = law::evaluate(c, &g, DT, 0);
            theta += spin * DT;
            (theta, f.moment)
        })
        .collect()
}

#[test]
fn a_rolling_pair_follows_its_moment_spring_to_mu_r_rbar_fn_and_unloads_along_it() {
    let mu_r = 0.1;
    let l = ContactLaw {
        rolling: Some(Rolling {
            mu_r,
            kr_ratio: 1.0,
        }),
        ..law()
    };
    let overlap = 1.0e-6;
    let (mut a, mut b) = pair(R, R, overlap);
    let mut c = common::grain_contact(&l, &a, &b);
    // PFC's rrlinear: k_r = ks R̄², R̄ = R R / 2R; the limit μ_r R̄ F_n.
    let rbar = 0.5 * R;
    let ks = c.ks;
    let kr = ks * rbar * rbar;
    assert!((c.kr - kr).abs() < 1e-12 * kr, "{} vs {kr}", c.kr);
    assert!((rolling::effective_radius(R, R) - rbar).abs() < 1e-18);
    let fn_ = c.kn * overlap;
    let limit = mu_r * rbar * fn_;
    // Load past the limit in 400 steps of 1 % of the elastic rotation to the limit.
    let spin = 0.01 * limit / kr / DT;
    let loading = roll(&mut c, &mut a, &mut b, spin, 400, 0.0);
    for &(theta, m) in &loading {
        let elastic = -kr * theta;
        let expected = elastic.max(-limit);
        assert!(
            (m - expected).abs() < 1e-9 * limit,
            "θ {theta:.3e}: M {m:.6e} vs {expected:.6e}"
        );
    }
    assert!(
        (loading.last().unwrap().1 + limit).abs() < 1e-12 * limit,
        "at the limit"
    );
    // Turning back unloads along the spring's slope from the limit.
    let theta_top = loading.last().unwrap().0;
    let back = roll(&mut c, &mut a, &mut b, -spin, 150, theta_top);
    for &(theta, m) in &back {
        let expected = (-limit + kr * (theta_top - theta)).min(limit);
        assert!(
            (m - expected).abs() < 1e-9 * limit,
            "θ {theta:.3e}: M {m:.6e} vs {expected:.6e}"
        );
    }
    // Opened, the contact forgets its moment.
    b.pos.x += 2.0 * overlap;
    let f = law::evaluate(&mut c, &geometry::disc_disc(&a, &b), DT, 0);
    assert_eq!((f.moment, c.moment), (0.0, 0.0));
}

#[test]
fn the_rolling_moment_turns_the_two_discs_oppositely_and_stores_its_energy() {
    let l = ContactLaw {
        rolling: Some(Rolling {
            mu_r: 1.0,
            kr_ratio: 2.0,
        }),
        ..law()
    };
    let (mut a, mut b) = pair(0.4e-3, 0.6e-3, 1.0e-6);
    let mut c = common::grain_contact(&l, &a, &b);
    let kr = 2.0 * c.ks * rolling::effective_radius(0.4e-3, 0.6e-3).powi(2);
    assert!((c.kr - kr).abs() < 1e-12 * kr);
    b.omega = 1.0;
    a.omega = 0.3;
    let g = geometry::disc_disc(&a, &b);
    let f = law::evaluate(&mut c, &g, DT, 0);
    let m = -kr * 0.7 * DT;
    assert!((f.moment - m).abs() < 1e-12 * m.abs());
    let p = loess_dem::step::forces::pair_force::<true>(&g, &f).expect("a touching contact");
    let (mut on_a, mut on_b) = (Wrench::default(), Wrench::default());
    p.onto_a(&mut on_a);
    p.onto_b(&mut on_b);
    // The shear force's torques on each disc, plus ±M_r.
    let shear_a = -g.arm_a * f.shear;
    let shear_b = -g.arm_b * f.shear;
    assert!((on_b.torque - shear_b - m).abs() < 1e-12 * m.abs());
    assert!((on_a.torque - shear_a + m).abs() < 1e-12 * m.abs());
    let total = law::elastic_energy(&c);
    let expected = elastic_without_rolling(&c) + m * m / (2.0 * kr);
    assert!(
        (total - expected).abs() < 1e-12 * total,
        "{total} vs {expected}"
    );
}

fn elastic_without_rolling(c: &Contact) -> f64 {
    law::elastic_energy(&Contact { moment: 0.0, ..*c })
}

#[test]
fn the_critical_time_step_counts_the_rolling_stiffness() {
    // Two equal touching discs: sqrt(I / (ks R² + k_r)) beside sqrt(m / kn). A stiff moment
    // spring (kr_ratio 40) makes rotation the binding bound.
    let mut scene = common::small_scene();
    scene.contact.rolling = loess_dem::scene::Rolling::Linear {
        mu_r: 0.1,
        kr_ratio: 40.0,
    };
    let params = common::params(&scene);
    let mut world = common::head_on_pair(R, 0.0);
    world.discs.discs[1].pos.x -= 2.0e-6; // 1 µm of overlap
    let sp = loess_dem::protocol::step_params(&params, R);
    StepPipeline::new().refresh(&mut world, &sp, 1e-5);
    let c = world.contacts.contacts()[0];
    let d = world.discs.discs[0];
    let rotation = (d.inertia / (c.ks * R * R + c.kr)).sqrt();
    let translation = (d.mass / c.kn.max(c.ks)).sqrt();
    assert!(rotation < translation, "{rotation} vs {translation}");
    let dt = critical_dt(&world, &params.law);
    assert!(
        (dt - rotation).abs() < 1e-12 * rotation,
        "{dt} vs {rotation}"
    );
    // Without rolling the same pair's step is the translation's.
    let free = ContactLaw {
        rolling: None,
        ..params.law
    };
    let mut world_free = common::head_on_pair(R, 0.0);
    world_free.discs.discs[1].pos.x -= 2.0e-6;
    let sp_free = loess_dem::step::StepParams { law: free, ..sp };
    StepPipeline::new().refresh(&mut world_free, &sp_free, 1e-5);
    let dt_free = critical_dt(&world_free, &free);
    assert!(dt_free > dt * 1.5, "{dt_free} vs {dt}");
}

/// Shears a bonded pair at normal force `kn · overlap` (a gap for `overlap < 0`, the bond in
/// tension) until it breaks, 0.05 % of the expected strength per step; returns the largest
/// shear force carried and the mode.
fn shear_to_failure(l: &ContactLaw, overlap: f64, expected: f64) -> (f64, BreakMode) {
    let (mut a, b) = pair(0.4e-3, 0.6e-3, overlap);
    let mut c = common::grain_contact(l, &a, &b);
    let pair = Pair {
        i: DiscId(0),
        j: DiscId(1),
    };
    c.bond = strengths(l, pair, a.radius, b.radius).intact(0.0);
    a.vel = Vector::new(0.0, -5e-4 * expected / (c.ks * DT));
    let mut max_shear: f64 = 0.0;
    for _ in 0..100_000 {
        let f = law::evaluate(&mut c, &geometry::disc_disc(&a, &b), DT, 0);
        if let Some(mode) = f.broke {
            return (max_shear, mode);
        }
        max_shear = max_shear.max(f.shear.abs());
    }
    panic!("the bond never broke");
}

#[test]
fn a_mohr_coulomb_bond_fails_in_shear_at_cohesion_plus_tan_phi_b_times_fn() {
    let phi_b: f64 = 30.0;
    let l = ContactLaw {
        bond_friction: phi_b.to_radians().tan(),
        ..law()
    };
    let (ra, rb) = (0.4e-3, 0.6e-3);
    let area = linear::bond_area(ra, rb);
    let cohesion = l.cb_shears * area;
    let kn = common::grain_contact(&l, &pair(ra, rb, 0.0).0, &pair(ra, rb, 0.0).1).kn;
    // Tension at 40 % of the tensile strength, none, and compression at 1.5 times the
    // cohesion over tan φ_b: strengths from 0.7 to 2.5 times the cohesion.
    let tension = l.cb_tens * area;
    for fn_ in [-0.4 * tension, 0.0, 1.5 * cohesion / l.bond_friction] {
        let expected = cohesion + l.bond_friction * fn_;
        let (carried, mode) = shear_to_failure(&l, fn_ / kn, expected);
        assert_eq!(mode, BreakMode::Shear, "F_n {fn_:.3e}");
        // The last force carried is within one step (0.05 %) of the strength.
        assert!(
            carried < expected && carried > expected * (1.0 - 1e-3),
            "F_n {fn_:.3e} N: broke at {carried:.6e}, expected {expected:.6e}"
        );
    }
    // The constant bond breaks at the cohesion whatever the compression.
    let compressed = 1.5 * cohesion / l.bond_friction;
    let (carried, _) = shear_to_failure(&law(), compressed / kn, cohesion);
    assert!((carried - cohesion).abs() < 1e-3 * cohesion);
}

/// Mean and coefficient of variation of the tensile and shear factors over 10⁵ bonds.
fn moments(scatter: StrengthScatter) -> [(f64, f64); 2] {
    let n = 100_000u32;
    let draws: Vec<(f64, f64)> = (0..n)
        .map(|k| {
            let pair = Pair {
                i: DiscId(k / 7),
                j: DiscId(k / 7 + 1 + k % 7),
            };
            strength_scatter::draw(&scatter, pair, 1.0, 2.0)
        })
        .collect();
    let stats = |x: Vec<f64>| {
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (x.len() - 1) as f64;
        (mean, var.sqrt() / mean)
    };
    [
        stats(draws.iter().map(|d| d.0).collect()),
        stats(draws.iter().map(|d| d.1 / 2.0).collect()),
    ]
}

#[test]
fn scattered_strengths_keep_their_mean_and_coefficient_of_variation() {
    // 10⁵ draws: the mean's standard error is cv / 316 (0.1 % at cv 0.36), the cv's about
    // cv / 447; the 1 % tolerance is several of either.
    for scatter in [
        StrengthScatter::Normal { cv: 0.3, seed: 7 },
        StrengthScatter::Weibull {
            modulus: 3.0,
            seed: 7,
        },
        StrengthScatter::Weibull {
            modulus: 10.0,
            seed: 8,
        },
    ] {
        let cv = strength_scatter::coefficient_of_variation(&scatter);
        for (mean, got) in moments(scatter) {
            assert!((mean - 1.0).abs() < 0.01, "{scatter:?}: mean {mean}");
            assert!(
                (got - cv).abs() < 0.01 * cv,
                "{scatter:?}: cv {got} vs {cv}"
            );
        }
    }
    // Weibull m = 3's cv in closed form, against the tabled 0.3634.
    let cv3 = strength_scatter::coefficient_of_variation(&StrengthScatter::Weibull {
        modulus: 3.0,
        seed: 0,
    });
    assert!((cv3 - 0.3634).abs() < 1e-4, "{cv3}");
}

#[test]
fn a_bond_draws_the_same_strengths_whenever_it_is_made_and_others_differ() {
    let scatter = StrengthScatter::Normal { cv: 0.3, seed: 3 };
    let p = |i, j| Pair {
        i: DiscId(i),
        j: DiscId(j),
    };
    let first = strength_scatter::draw(&scatter, p(4, 9), 1.0, 1.0);
    let _ = strength_scatter::draw(&scatter, p(1, 2), 1.0, 1.0);
    assert_eq!(strength_scatter::draw(&scatter, p(4, 9), 1.0, 1.0), first);
    assert_ne!(strength_scatter::draw(&scatter, p(4, 10), 1.0, 1.0), first);
    assert_ne!(first.0, first.1, "tension and shear draw apart");
    let other_seed = StrengthScatter::Normal { cv: 0.3, seed: 4 };
    assert_ne!(
        strength_scatter::draw(&other_seed, p(4, 9), 1.0, 1.0),
        first
    );
    assert_eq!(
        strength_scatter::draw(&StrengthScatter::None, p(4, 9), 3.0, 5.0),
        (3.0, 5.0)
    );
}
