//! The paper's strength studies (Table 5 and §3.2.2) on a reduced specimen (as in
//! `paper_modulus.rs`): the claims, with their tolerances.

use crate::common;
use loess_dem::analysis::fit_line;

use loess_dem::paper::figures::QUICK as REDUCED;

#[test]
fn table5_peak_strength_linear_in_proportional_bond_strength() {
    let c = common::run_study("sec3_2_1_proportional_strength", REDUCED);
    print!("{}", c.text());
    let (ours, paper) = common::column(&c, 0);
    assert!(
        paper.iter().all(Option::is_some),
        "Table 5 holds every case"
    );
    let points: Vec<(f64, f64)> = c.rows.iter().map(|r| r.values[0]).zip(ours).collect();
    let (slope, _, r2) = fit_line(&points).unwrap();
    // Table 5's claim: the peak rises linearly with the bond strength; R² > 0.98 on four points.
    assert!(
        slope > 0.0,
        "peak must rise with the bond strength: {points:?}"
    );
    assert!(
        r2 > 0.98,
        "peak against bond strength: R² = {r2}, {points:?}"
    );
}

#[test]
fn shear_bond_strength_dominates_the_unconfined_peak() {
    let c = common::run_study("sec3_2_2_relative_strength", REDUCED);
    print!("{}", c.text());
    let peak = |tens: f64, shears: f64| {
        c.rows
            .iter()
            .find(|r| r.values == [tens, shears])
            .and_then(|r| r.ours[0])
            .unwrap()
    };
    let both = peak(500.0, 500.0);
    // §3.2.2's claim at every lowered value: lowering cb_shears by an amount costs more peak
    // strength than lowering cb_tens by the same amount.
    for lowered in [400.0, 300.0, 200.0] {
        let by_shear = both - peak(500.0, lowered);
        let by_tens = both - peak(lowered, 500.0);
        assert!(
            by_shear > by_tens,
            "at {lowered} kPa: shear costs {by_shear:.1} kPa, tension {by_tens:.1} kPa"
        );
    }
}
