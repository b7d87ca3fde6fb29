//! The paper's Mohr–Coulomb studies (Tables 6, 7 and 9) on reduced specimens: the claims,
//! with their tolerances. Paper values come from the built-in tables (`src/tables/paper/`)
//! through the comparison.
//!
//! Tables 6 and 7: the `--quick` specimen (1,553 discs) at three confining pressures. Table 9:
//! the paper's box halved as well (about 390 discs) at its four pressures, since it runs five
//! loading rates down to 0.005 m/s.

use crate::common;

use loess_dem::paper::{Comparison, Quantity, figures::QUICK};

/// The halved box for Table 9.
const HALVED: &[&str] = &["width_mm=19.55", "height_mm=40"];

/// Index of quantity `q` in the study's comparison.
fn quantity(c: &Comparison, q: Quantity) -> usize {
    c.study.quantities.iter().position(|&x| x == q).unwrap()
}

/// Smallest and largest of `values`.
fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    })
}

/// Our c and φ of every case, ordered by the swept value.
fn cohesion_and_phi(c: &Comparison) -> Vec<(f64, f64, f64)> {
    let (kc, kp) = (
        quantity(c, Quantity::Cohesion),
        quantity(c, Quantity::FrictionAngle),
    );
    let mut rows: Vec<_> = c
        .rows
        .iter()
        .map(|r| (r.values[0], r.ours[kc].unwrap(), r.ours[kp].unwrap()))
        .collect();
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    rows
}

/// Table 6: φ rises with fric, c stays about flat (167–177 kPa over fric 0.2–0.8). The targets
/// are the issue's: φ rising at every step and by at least 5° in all, c within ± 35 % of its
/// mean. On this reduced specimen at σ3 = 100, 250 and 400 kPa φ gives 3.9, 8.4, 11.4, 17.4°
/// and c 565–447 kPa; c falls by a fifth as friction takes a share of the strength, where the
/// paper's stays within 6 %.
#[test]
fn table6_friction_angle_rises_and_cohesion_stays_across_fric() {
    let c = common::run_study("sec3_3_friction", &quick_3());
    print!("{}", c.text());
    let rows = cohesion_and_phi(&c);
    assert!(
        rows.windows(2).all(|w| w[1].2 > w[0].2),
        "φ must rise with fric at every step: {rows:?}"
    );
    let rise = rows[rows.len() - 1].2 - rows[0].2;
    assert!(
        rise >= 5.0,
        "φ rises by {rise:.1}° over fric 0.2–0.8: {rows:?}"
    );
    let (lo, hi) = span(rows.iter().map(|r| r.1));
    let mean = rows.iter().map(|r| r.1).sum::<f64>() / rows.len() as f64;
    assert!(lo > 0.0, "c must be positive: {rows:?}");
    assert!(
        lo > 0.65 * mean && hi < 1.35 * mean,
        "c spans {lo:.1}-{hi:.1} kPa across fric, mean {mean:.1}"
    );
}

/// The scene's sweep with only `values` for its one parameter.
fn only(values: &[f64]) -> impl FnOnce(&mut loess_dem::scene::Scene) {
    let values = values.to_vec();
    move |s| s.sweep.as_mut().unwrap().parameters[0].values = values
}

/// The `--quick` specimen at three confining pressures: on the halved box the scatter of the
/// brittle peaks hides the trends of c and φ.
fn quick_3() -> Vec<&'static str> {
    [QUICK, &["confining_kpa=[100, 250, 400]"]].concat()
}

#[test]
fn table7_cohesion_rises_with_bond_rate() {
    let c = common::run_study_with("sec3_4_bond_rate", &quick_3(), only(&[1.0, 0.6, 0.4]));
    print!("{}", c.text());
    let rows = cohesion_and_phi(&c);
    assert!(
        rows.windows(2).all(|w| w[1].1 > w[0].1),
        "c must rise with the bond rate at every step: {rows:?}"
    );
}

/// Table 7's second claim, φ flat (within 3°) across the bond rate. A known departure: the
/// bonds carry the peak at high bond rates and friction carries it below BR 0.6 (see
/// `docs/reproduction.md`, §3.4), so our φ grows as the bond rate falls.
#[test]
#[ignore = "known departure: φ is not flat across the bond rate, see docs/reproduction.md §3.4"]
fn table7_friction_angle_flat_across_bond_rate() {
    let c = common::run_study_with("sec3_4_bond_rate", &quick_3(), only(&[1.0, 0.6, 0.4]));
    let rows = cohesion_and_phi(&c);
    let (lo, hi) = span(rows.iter().map(|r| r.2));
    assert!(
        hi - lo < 3.0,
        "φ spans {lo:.1}-{hi:.1}° across the bond rate"
    );
}

/// Table 9's claim on the halved box. A known departure on this specimen: its 390 discs
/// scatter c by more than the rate moves it (c 429–563 kPa over the three slowest rates, in
/// no order; docs/reproduction.md §3.5).
#[test]
#[ignore = "known departure: the halved box's scatter hides the rate effect, see docs/reproduction.md §3.5"]
fn table9_results_converge_as_the_loading_rate_falls() {
    let c = common::run_study("sec3_5_loading_rate", &[QUICK, HALVED].concat());
    print!("{}", c.text());
    let rows = cohesion_and_phi(&c); // by rate, slowest first
    let n = rows.len();
    // Table 9's claim: the slower the rate, the smaller the change; compared on c, whose rate
    // effect the paper shows (188 → 12 kPa), between the two slowest and the two fastest rates.
    let slow = (rows[1].1 - rows[0].1).abs();
    let fast = (rows[n - 1].1 - rows[n - 2].1).abs();
    assert!(
        slow < fast,
        "c changes {slow:.1} kPa between the slowest rates, {fast:.1} between the fastest: {rows:?}"
    );
}
