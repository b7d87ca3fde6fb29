//! The paper's floors (the floors issue; docs/reproduction.md, "Where the paper's floors come
//! from"): Table 5's peak extrapolated to zero bond strength, 170 kPa, which no protocol of
//! ours carries. Kept as a known departure under PFC's protocol, the one that turns every
//! hypothesis on.

use crate::common;
use loess_dem::analysis::fit_line;
use loess_dem::paper::figures::{Preset, QUICK};

/// Table 5's line through the reduced specimen's strengths at cb 500 and 200 kPa under
/// PFC's protocol: its intercept is the floor. Known departure: 12.8 kPa on the reduced
/// specimen (10.9 kPa through `sec3_floors`' four strengths), 13 times below the paper's.
#[test]
#[ignore = "known departure: no protocol of ours carries Table 5's floor, see docs/reproduction.md, Where the paper's floors come from"]
fn table5_floor_under_pfc_protocol_within_a_factor_1_5_of_the_paper() {
    let c = common::run_preset_with(
        "sec3_2_1_proportional_strength",
        Preset::Pfc,
        QUICK,
        |scene| {
            let sweep = scene.sweep.as_mut().expect("Table 5 is a sweep");
            for p in &mut sweep.parameters {
                p.values = vec![500.0, 200.0];
            }
        },
    );
    print!("{}", c.text());
    let (ours, _) = common::column(&c, 0);
    let points: Vec<(f64, f64)> = c.rows.iter().map(|r| r.values[0]).zip(ours).collect();
    let (_, floor, _) = fit_line(&points).expect("two strengths");
    // × 1.5: the measure of explaining a floor, on a reduced specimen whose peaks are
    // within 4 % of the full size's (docs/reproduction.md §3.2.1).
    let paper = 170.5;
    assert!(
        floor / paper > 1.0 / 1.5 && floor / paper < 1.5,
        "floor {floor:.1} kPa against the paper's {paper} kPa: {points:?}"
    );
}
