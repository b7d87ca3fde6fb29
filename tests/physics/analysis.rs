//! Analysis against closed forms.

use loess_dem::analysis::{curves, fit_line, mohr_coulomb};
use loess_dem::records::Record;

#[test]
fn mohr_coulomb_recovers_c_and_phi_from_synthetic_strengths() {
    for (c, phi) in [(0.0, 30.0), (25.0, 20.0), (312.4, 24.16), (150.0, 45.0)] {
        let t = (45.0f64 + phi / 2.0).to_radians().tan();
        let points: Vec<(f64, f64)> = [100.0, 200.0, 300.0, 400.0]
            .iter()
            .map(|&s3| (s3, s3 * t * t + 2.0 * c * t))
            .collect();
        let fit = mohr_coulomb::fit(&points).expect("four pressures fit");
        assert!(
            (fit.cohesion_kpa - c).abs() < 1e-9 * (1.0 + c),
            "c {} vs {c}",
            fit.cohesion_kpa
        );
        assert!(
            (fit.friction_angle_deg - phi).abs() < 1e-9,
            "φ {} vs {phi}",
            fit.friction_angle_deg
        );
        assert!((fit.r2 - 1.0).abs() < 1e-12);
    }
}

#[test]
fn mohr_coulomb_needs_three_pressures() {
    assert!(mohr_coulomb::fit(&[(100.0, 300.0), (200.0, 500.0)]).is_err());
}

#[test]
fn fit_line_r2_drops_with_scatter() {
    let exact: Vec<(f64, f64)> = (0..10).map(|k| (k as f64, 2.0 * k as f64 + 1.0)).collect();
    let (a, b, r2) = fit_line(&exact).unwrap();
    assert!((a - 2.0).abs() < 1e-12 && (b - 1.0).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-12);
    let noisy: Vec<(f64, f64)> = exact
        .iter()
        .enumerate()
        .map(|(k, &(x, y))| (x, y + if k % 2 == 0 { 3.0 } else { -3.0 }))
        .collect();
    assert!(fit_line(&noisy).unwrap().2 < 0.95);
}

fn curve(points: &[(f64, f64)]) -> Vec<Record> {
    points
        .iter()
        .map(|&(e, q)| Record {
            confining_kpa: 100.0,
            step: 0,
            time_s: 0.0,
            axial_strain: e,
            volumetric_strain: 0.0,
            sigma1_kpa: q + 100.0,
            sigma3_kpa: 100.0,
            deviatoric_kpa: q,
            sigma_top_kpa: q + 100.0,
            sigma_bottom_kpa: q + 100.0,
            bonds_intact: 0,
            bonds_broken_tension: 0,
            bonds_broken_shear: 0,
            contacts: 0,
        })
        .collect()
}

#[test]
fn strength_rule_takes_the_peak_of_softening_and_the_end_of_hardening() {
    // Softening: linear to 500 kPa at 2 %, then down to 300 kPa at 15 %.
    let soft: Vec<(f64, f64)> = (0..=150)
        .map(|k| {
            let e = k as f64 * 1e-3;
            (
                e,
                if e <= 0.02 {
                    25_000.0 * e
                } else {
                    500.0 - 200.0 * (e - 0.02) / 0.13
                },
            )
        })
        .collect();
    let s = curves::strength(&curve(&soft)).unwrap();
    assert_eq!(s.curve_type, curves::CurveType::Softening);
    assert!((s.strength_kpa - 500.0).abs() < 1e-9 && (s.strain - 0.02).abs() < 1e-12);
    let m = curves::modulus(&curve(&soft), s.strength_kpa, [0.1, 0.5]).unwrap();
    assert!((m - 25_000.0).abs() < 1e-6 * 25_000.0, "modulus {m}");
    // Hardening: rises all the way.
    let hard: Vec<(f64, f64)> = (0..=150)
        .map(|k| (k as f64 * 1e-3, 1000.0 * (1.0 - (-(k as f64) / 30.0).exp())))
        .collect();
    let s = curves::strength(&curve(&hard)).unwrap();
    assert_eq!(s.curve_type, curves::CurveType::Hardening);
    assert!((s.strain - 0.15).abs() < 1e-12);
}
