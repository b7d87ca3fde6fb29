//! The contact sub-models on the Table 7 set, reduced (`examples/sec5_submodels` at full and
//! `--quick` size; docs/reproduction.md, "Beyond the paper: contact sub-models"): the paper's
//! box halved as well (about 390 discs) at σ3 = 100, 250 and 400 kPa, sheared at 0.05 m/s.

use crate::common;

use loess_dem::paper::{Quantity, figures::QUICK};

/// The halved box at three pressures and the faster loading, with `set` on top.
fn overrides<'a>(set: &[&'a str]) -> Vec<&'a str> {
    let mut o = QUICK.to_vec();
    o.extend([
        "width_mm=19.55",
        "height_mm=40",
        "confining_kpa=[100, 250, 400]",
        "loading_rate_m_s=0.05",
    ]);
    o.extend(set);
    o
}

/// c and φ of the Table 7 set at each of `bond_rates`, with the overrides `set`.
fn mohr_coulomb(set: &[&str], bond_rates: &[f64]) -> Vec<(f64, f64, f64)> {
    let c = common::run_study_with("sec3_4_bond_rate", &overrides(set), |s| {
        s.sweep.as_mut().unwrap().parameters[0].values = bond_rates.to_vec();
    });
    print!("{}", c.text());
    let at = |q| c.study.quantities.iter().position(|&x| x == q).unwrap();
    let (kc, kp) = (at(Quantity::Cohesion), at(Quantity::FrictionAngle));
    c.rows
        .iter()
        .map(|r| (r.values[0], r.ours[kc].unwrap(), r.ours[kp].unwrap()))
        .collect()
}

/// Rolling resistance gives round discs the interlocking of angular grains: the unbonded
/// specimen's φ rises with μ_r (the `--quick` study: 19.9° free, 27.3° at μ_r 0.1, 34.1° at
/// 0.3). Asked here: at least 2° more at each step, a fifth of the quick study's smaller rise,
/// for the specimen's scatter (a quarter of the study's discs).
#[test]
fn rolling_resistance_lifts_the_unbonded_friction_angle() {
    let phi = |set: &[&str]| mohr_coulomb(set, &[0.0])[0].2;
    let steps = [
        phi(&[]),
        phi(&["rolling=Linear(mu_r: 0.1)"]),
        phi(&["rolling=Linear(mu_r: 0.3)"]),
    ];
    assert!(
        steps.windows(2).all(|w| w[1] >= w[0] + 2.0),
        "unbonded φ at μ_r 0, 0.1, 0.3: {steps:.1?}°"
    );
}

/// The study's combination (`sec5_submodels`: μ_r 0.1, φ_b 20°, cv 0.3) meets, on this
/// specimen too, the two targets it meets in the `--quick` study: the unbonded φ in the 25–35°
/// of compacted loess (there 27.3°), and c falling with the bond rate (there 425, 78, 20.5 kPa
/// at BR 1, 0.6, 0.2). The unbonded c is left out: on this quarter-size specimen it comes
/// within 0.1 kPa of BR 0.2's, where the study's is 3.1 against 20.5 kPa. The study's third
/// measure, φ at BR 1 beside φ at BR 0.2, is not checked here: the halved box puts the paper's
/// law at 26° for BR 1, where the study's specimen gives 12°, so it does not carry that claim.
#[test]
fn the_combination_meets_its_targets_on_a_reduced_specimen() {
    let combination = [
        "rolling=Linear(mu_r: 0.1)",
        "shear_strength=MohrCoulomb(phi_b_deg: 20.0)",
        "strength_scatter=Normal(cv: 0.3)",
    ];
    let rows = mohr_coulomb(&combination, &[1.0, 0.6, 0.2, 0.0]);
    let c: Vec<f64> = rows[..3].iter().map(|r| r.1).collect();
    assert!(
        c.windows(2).all(|w| w[0] > w[1]),
        "c at BR 1, 0.6, 0.2 with the combination: {c:.1?} kPa"
    );
    let unbonded = rows[3].2;
    assert!(
        (25.0..=35.0).contains(&unbonded),
        "unbonded φ with the combination: {unbonded:.1}°"
    );
}
