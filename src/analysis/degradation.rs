//! The bond rate's degradation with wet–dry cycles (paper §4, Table 10):
//! `BR(N) = BR∞ + (1 − BR∞) · exp(−N / N₀)`, fitted per dry density by least squares.

use argmin::core::{CostFunction, Executor, State};
use argmin::solver::brent::BrentOpt;
use serde::{Deserialize, Serialize};

/// Bounds of the searched `N₀` [cycles]: far below one cycle to far beyond the data.
const N0_RANGE: [f64; 2] = [0.05, 1000.0];
/// Points of the log-spaced scan of `N₀` before the refinement.
const SCAN: usize = 400;

/// A fitted degradation law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Degradation {
    /// The bond rate after many cycles, `BR∞` in [0, 1].
    pub br_inf: f64,
    /// The cycles over which the loss develops, `N₀`.
    pub n0: f64,
    /// Coefficient of determination of the fit.
    pub r2: f64,
}

impl Degradation {
    /// The bond rate after `cycles` wet–dry cycles.
    pub fn at(&self, cycles: f64) -> f64 {
        self.br_inf + (1.0 - self.br_inf) * (-cycles / self.n0).exp()
    }
}

/// The best `1 − BR∞` in [0, 1] for a given `N₀`, and the sum of squared residuals: the law
/// is linear in `1 − BR∞` once `N₀` is fixed.
fn best_loss(points: &[(f64, f64)], n0: f64) -> (f64, f64) {
    let g: Vec<f64> = points.iter().map(|p| 1.0 - (-p.0 / n0).exp()).collect();
    let gg: f64 = g.iter().map(|x| x * x).sum();
    let gy: f64 = points.iter().zip(&g).map(|(p, x)| (1.0 - p.1) * x).sum();
    let loss = if gg > 0.0 {
        (gy / gg).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let sse = points
        .iter()
        .zip(&g)
        .map(|(p, x)| (p.1 - (1.0 - loss * x)).powi(2))
        .sum();
    (loss, sse)
}

/// The residuals' sum of squares as a function of `ln N₀`.
struct Squares<'a>(&'a [(f64, f64)]);

impl CostFunction for Squares<'_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, ln_n0: &f64) -> Result<f64, argmin::core::Error> {
        Ok(best_loss(self.0, ln_n0.exp()).1)
    }
}

/// Fits the law to `(cycles, bond rate)` points: `N₀` by a log-spaced scan (the sum of
/// squares need not be unimodal) refined by Brent's method between the best scan point's
/// neighbours, `BR∞` in closed form for each `N₀`.
/// `None` with fewer than two points or no spread in the bond rate.
pub fn fit(points: &[(f64, f64)]) -> Option<Degradation> {
    let n = points.len() as f64;
    let mean = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sst: f64 = points.iter().map(|p| (p.1 - mean).powi(2)).sum();
    if points.len() < 2 || sst <= 0.0 {
        return None;
    }
    let [lo, hi] = N0_RANGE.map(f64::ln);
    let at = |k: usize| lo + (hi - lo) * k as f64 / (SCAN - 1) as f64;
    let sse = |ln_n0: f64| best_loss(points, ln_n0.exp()).1;
    let best = (0..SCAN)
        .min_by(|&a, &b| sse(at(a)).total_cmp(&sse(at(b))))
        .expect("the scan has points");
    let bracket = (at(best.saturating_sub(1)), at((best + 1).min(SCAN - 1)));
    let solver = BrentOpt::new(bracket.0, bracket.1).set_tolerance(1e-8, 1e-10);
    let ln_n0 = Executor::new(Squares(points), solver)
        .configure(|s| s.max_iters(200))
        .run()
        .ok()
        .and_then(|r| r.state().get_best_param().copied())
        .unwrap_or(at(best));
    let n0 = ln_n0.exp();
    let (loss, sse) = best_loss(points, n0);
    Some(Degradation {
        br_inf: 1.0 - loss,
        n0,
        r2: 1.0 - sse / sst,
    })
}
