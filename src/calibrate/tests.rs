//! The calibration's pure pieces against closed forms: the degradation law, the response
//! surface, the Latin hypercube, Nelder–Mead, the Gaussian-process surrogate and the
//! posterior. (What needs simulations is in `tests/operations/calibrate.rs`.)

use crate::analysis::degradation;
use crate::calibrate::gaussian_process::GaussianProcess;
use crate::calibrate::noise::Noise;
use crate::calibrate::posterior::{self, Grid};
use crate::calibrate::{search, surrogate};

#[test]
fn the_degradation_law_is_recovered_from_its_own_points() {
    let truth = degradation::Degradation {
        br_inf: 0.55,
        n0: 2.5,
        r2: 1.0,
    };
    let points: Vec<(f64, f64)> = [0.0, 1.0, 3.0, 6.0, 9.0, 12.0]
        .iter()
        .map(|&n| (n, truth.at(n)))
        .collect();
    let fit = degradation::fit(&points).unwrap();
    assert!((fit.br_inf - 0.55).abs() < 1e-6, "{fit:?}");
    assert!((fit.n0 - 2.5).abs() < 1e-5, "{fit:?}");
    assert!(fit.r2 > 1.0 - 1e-9);
}

#[test]
fn the_response_surface_finds_a_quadratic_vertex_and_refuses_a_saddle() {
    let bowl = |x: &[f64]| {
        0.3 + (x[0] - 0.4).powi(2) + 2.0 * (x[1] - 0.7).powi(2) + 0.5 * (x[0] - 0.4) * (x[1] - 0.7)
    };
    let saddle = |x: &[f64]| (x[0] - 0.4).powi(2) - (x[1] - 0.7).powi(2);
    let grid: Vec<Vec<f64>> = (0..5)
        .flat_map(|i| (0..5).map(move |j| vec![0.2 * i as f64, 0.25 * j as f64]))
        .collect();
    let of = |f: &dyn Fn(&[f64]) -> f64| grid.iter().map(|x| (x.clone(), f(x))).collect::<Vec<_>>();
    let v = surrogate::vertex(&of(&bowl)).unwrap();
    assert!(
        (v[0] - 0.4).abs() < 1e-9 && (v[1] - 0.7).abs() < 1e-9,
        "{v:?}"
    );
    assert!(surrogate::vertex(&of(&saddle)).is_none());
}

#[test]
fn the_latin_hypercube_uses_every_stratum_of_every_axis_once() {
    let n = 7;
    let points = search::latin_hypercube(n, 3, 5);
    for d in 0..3 {
        let mut strata: Vec<usize> = points.iter().map(|p| (p[d] * n as f64) as usize).collect();
        strata.sort_unstable();
        assert_eq!(strata, (0..n).collect::<Vec<_>>());
    }
    assert_eq!(points, search::latin_hypercube(n, 3, 5), "seeded");
}

/// A quadratic bowl with its vertex at (0.3, 0.7), keeping every point it is asked for.
#[derive(Default)]
struct Bowl(std::cell::RefCell<Vec<Vec<f64>>>);

impl search::Objective for Bowl {
    fn misfits(&self, points: &[Vec<f64>]) -> crate::Result<Vec<f64>> {
        self.0.borrow_mut().extend(points.iter().cloned());
        Ok(points
            .iter()
            .map(|u| (u[0] - 0.3).powi(2) + (u[1] - 0.7).powi(2))
            .collect())
    }
}

impl Bowl {
    /// The distinct points asked for.
    fn distinct(&self) -> usize {
        let bits = |u: &Vec<f64>| u.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let asked: std::collections::HashSet<_> = self.0.borrow().iter().map(bits).collect();
        asked.len()
    }
}

fn bowl_settings(budget: usize) -> search::Settings {
    search::Settings {
        dims: 2,
        start_points: 1,
        budget,
        resolution: 0.001,
        tolerance: 1e-7,
        seed: 1,
        method: search::Method::Auto,
    }
}

#[test]
fn nelder_mead_stops_at_the_budget_even_inside_its_first_simplex() {
    // One start point and a first simplex of three: budgets 1 and 2 end inside the simplex,
    // which `argmin` evaluates without handing an error back.
    for budget in 1..=5 {
        let bowl = Bowl::default();
        let (stop, visited) = search::run(&bowl_settings(budget), &bowl).unwrap();
        assert_eq!(stop, search::Stop::Budget, "budget {budget}");
        assert_eq!(
            visited.len(),
            bowl.distinct(),
            "every distinct point is listed once"
        );
        assert!(
            bowl.distinct() <= budget,
            "budget {budget}: {} points",
            bowl.distinct()
        );
    }
}

#[test]
fn nelder_mead_finds_the_vertex_of_a_bowl() {
    let bowl = Bowl::default();
    let (stop, _) = search::run(&bowl_settings(200), &bowl).unwrap();
    assert_eq!(stop, search::Stop::Converged);
    let points = bowl.0.borrow();
    let best = points
        .iter()
        .min_by(|a, b| ((a[0] - 0.3).hypot(a[1] - 0.7)).total_cmp(&(b[0] - 0.3).hypot(b[1] - 0.7)))
        .unwrap();
    // The grid step is 0.001: the vertex is on it, and the simplex's misfits agree to
    // 1e-7, about 3e-4 of distance from the vertex.
    assert!(
        (best[0] - 0.3).abs() < 0.005 && (best[1] - 0.7).abs() < 0.005,
        "{best:?}"
    );
}

/// A noise model of mean `mean` and standard deviation `sd`, for posteriors built by hand.
fn noise(mean: f64, sd: f64) -> Noise {
    Noise {
        mean,
        sd,
        replicates: vec![1, 2, 3],
        draws: 3,
        lab_scatter_ratio: None,
    }
}

#[test]
fn the_surrogate_interpolates_a_smooth_misfit_and_is_unsure_only_away_from_its_points() {
    // m(u) = 0.1 + (u − 0.4)², sampled at 9 even points: ln m is smooth, so kriging between
    // the points is within 2 % of the truth, and its spread is least at the points.
    let m = |u: f64| 0.1 + (u - 0.4).powi(2);
    let points: Vec<(Vec<f64>, f64)> = (0..9)
        .map(|k| k as f64 / 8.0)
        .map(|u| (vec![u], m(u)))
        .collect();
    let gp = GaussianProcess::fit(&points).unwrap();
    for u in [0.07, 0.33, 0.55, 0.81] {
        let (mean, _) = gp.predict(&[u]);
        assert!(
            (mean - m(u)).abs() < 0.02 * m(u),
            "at {u}: {mean} against {}",
            m(u)
        );
    }
    let (_, at_point) = gp.predict(&[0.5]);
    let (_, between) = gp.predict(&[0.5625]);
    assert!(between > at_point, "{between} ≤ {at_point}");
    assert!(
        GaussianProcess::fit(&points[..2]).is_none(),
        "two points fit nothing"
    );
}

#[test]
fn the_posterior_of_a_known_misfit_matches_its_likelihood_integrated_directly() {
    // m(u) = 0.1 + 0.4 (u − 0.5)², noise 0.1 ± 0.02 over a bond rate in [0.2, 1]: the
    // likelihood exp(−½ (0.4 (u − 0.5)² / 0.02)²) is symmetric about 0.5 with 5 % tails at
    // |u − 0.5| = t, t solved here by direct quadrature; the grid's interval must match it
    // to the surrogate's error (1 % of the range).
    let m = |u: f64| 0.1 + 0.4 * (u - 0.5).powi(2);
    let points: Vec<(Vec<f64>, f64)> = (0..17)
        .map(|k| k as f64 / 16.0)
        .map(|u| (vec![u], m(u)))
        .collect();
    let gp = GaussianProcess::fit(&points).unwrap();
    let n = noise(0.1, 0.02);
    let grid = Grid::new(&gp, &n, 1);
    let summary = grid.summary(&[[0.2, 1.0]], &n);
    let like = |u: f64| (-0.5 * ((m(u) - 0.1) / 0.02).powi(2)).exp();
    let steps = 100_000;
    let h = 1.0 / steps as f64;
    let total: f64 = (0..steps).map(|k| like((k as f64 + 0.5) * h) * h).sum();
    let mut below = 0.0;
    let mut lo = 0.0;
    for k in 0..steps {
        below += like((k as f64 + 0.5) * h) * h;
        if below >= 0.05 * total {
            lo = k as f64 * h;
            break;
        }
    }
    let (lo, hi) = (0.2 + 0.8 * lo, 0.2 + 0.8 * (1.0 - lo));
    let got = summary.marginals[0].interval;
    assert!(
        (got[0] - lo).abs() < 0.008 && (got[1] - hi).abs() < 0.008,
        "{got:?} against [{lo}, {hi}]"
    );
    assert!(
        (summary.marginals[0].mean - 0.6).abs() < 0.005,
        "{summary:?}"
    );
}

#[test]
fn a_ridge_of_the_misfit_is_flagged_with_its_correlation_and_what_would_separate_it() {
    // m = 0.1 + (u₁ + u₂ − 1)² + 0.01 (u₁ − u₂)²: any u₁ + u₂ = 1 fits about as well.
    let m = |u: &[f64]| 0.1 + (u[0] + u[1] - 1.0).powi(2) + 0.01 * (u[0] - u[1]).powi(2);
    let mut points = Vec::new();
    for i in 0..7 {
        for j in 0..7 {
            let u = vec![i as f64 / 6.0, j as f64 / 6.0];
            let v = m(&u);
            points.push((u, v));
        }
    }
    let gp = GaussianProcess::fit(&points).unwrap();
    let n = noise(0.1, 0.01);
    let grid = Grid::new(&gp, &n, 2);
    let summary = grid.summary(&[[0.2, 1.0], [200.0, 1000.0]], &n);
    assert!(summary.correlation[0][1] < -0.9, "{summary:?}");
    let keys = ["bond_rate".to_string(), "cb_shears_kpa".to_string()];
    let evidence = posterior::Evidence {
        pressures: 1,
        modulus: false,
        lab_volumetric: false,
        volumetric: false,
    };
    let found = posterior::identifiability(&keys, &summary, &n, evidence);
    let text = found.warnings.join("\n");
    assert!(
        text.contains("ridge") && text.contains("cb_shears_kpa is not identified"),
        "{text}"
    );
    let advice = found.advice.join("\n");
    assert!(
        advice.contains("pressures") && advice.contains("modulus_weight"),
        "{advice}"
    );
    // The 90 % region's contour closes around the ridge: its points lie near u₁ + u₂ = 1.
    let segments = posterior::contour(&grid.weights, grid.per_axis, grid.level(0.9));
    assert!(!segments.is_empty());
    for (x, y) in segments.iter().flatten() {
        assert!((x + y - 1.0).abs() < 0.25, "({x}, {y}) far from the ridge");
    }
}
