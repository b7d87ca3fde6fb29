//! A Gaussian-process surrogate of the misfit over the unit cube: ordinary kriging with a
//! Matérn-5/2 kernel, one length scale per parameter and a nugget for the specimens' noise.
//!
//! The hyperparameters maximise the marginal likelihood over a fixed grid (coordinate by
//! coordinate), so a surrogate is the same on every machine and thread count, which a
//! gradient fit stopped by wall time is not. It is fitted to `ln misfit`: the misfit is
//! positive and spans decades between a good fit and a failed run.

use nalgebra::{Cholesky, DMatrix, DVector, Dyn};

/// Length scales tried, in units of a parameter's range.
const LENGTHS: [f64; 12] = [
    0.04, 0.06, 0.09, 0.13, 0.18, 0.25, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0,
];
/// Nuggets tried, as a fraction of the signal variance.
const NUGGETS: [f64; 8] = [1e-4, 1e-3, 3e-3, 0.01, 0.03, 0.1, 0.3, 1.0];

/// A fitted surrogate.
#[derive(Debug, Clone)]
pub struct GaussianProcess {
    inputs: Vec<Vec<f64>>,
    /// Length scale of each parameter (unit-cube units).
    pub lengths: Vec<f64>,
    /// Nugget over signal variance.
    pub nugget: f64,
    /// Signal variance of `ln misfit`.
    pub signal: f64,
    /// The kriging mean of `ln misfit`.
    pub mean: f64,
    chol: Cholesky<f64, Dyn>,
    /// `A⁻¹ (y − mean)`, `A` the correlation matrix with its nugget.
    alpha: DVector<f64>,
    /// `A⁻¹ 1` and `1ᵀ A⁻¹ 1`, for the uncertainty of the mean.
    ones: DVector<f64>,
    ones_total: f64,
}

/// The Matérn-5/2 correlation of `a` and `b` at length scales `lengths`.
fn correlation(a: &[f64], b: &[f64], lengths: &[f64]) -> f64 {
    let r2: f64 = (a.iter().zip(b).zip(lengths))
        .map(|((x, y), l)| ((x - y) / l).powi(2))
        .sum();
    let r = (5.0 * r2).sqrt();
    (1.0 + r + r * r / 3.0) * (-r).exp()
}

/// The pieces of one fit at fixed hyperparameters, and its negative log marginal likelihood
/// (profiled over the mean and the signal variance).
struct Fit {
    chol: Cholesky<f64, Dyn>,
    mean: f64,
    signal: f64,
    alpha: DVector<f64>,
    ones: DVector<f64>,
    ones_total: f64,
    cost: f64,
}

fn fit_at(x: &[Vec<f64>], y: &DVector<f64>, lengths: &[f64], nugget: f64) -> Option<Fit> {
    let n = x.len();
    let a = DMatrix::from_fn(n, n, |i, j| {
        correlation(&x[i], &x[j], lengths) + if i == j { nugget } else { 0.0 }
    });
    let chol = a.cholesky()?;
    let ones = chol.solve(&DVector::from_element(n, 1.0));
    let ones_total = ones.sum();
    let mean = ones.dot(y) / ones_total;
    let alpha = chol.solve(&y.add_scalar(-mean));
    let signal = (y.add_scalar(-mean).dot(&alpha) / n as f64).max(1e-300);
    let log_det: f64 = 2.0
        * chol
            .l_dirty()
            .diagonal()
            .iter()
            .map(|d| d.ln())
            .sum::<f64>();
    let cost = n as f64 * signal.ln() + log_det;
    Some(Fit {
        chol,
        mean,
        signal,
        alpha,
        ones,
        ones_total,
        cost,
    })
}

impl GaussianProcess {
    /// The surrogate of `points` (unit-cube coordinates, misfit > 0); `None` for fewer than
    /// three points.
    pub fn fit(points: &[(Vec<f64>, f64)]) -> Option<GaussianProcess> {
        let d = points.first()?.0.len();
        if points.len() < 3 {
            return None;
        }
        let x: Vec<Vec<f64>> = points.iter().map(|p| p.0.clone()).collect();
        let y = DVector::from_iterator(x.len(), points.iter().map(|p| p.1.max(1e-12).ln()));
        let cost = |lengths: &[f64], nugget: f64| {
            fit_at(&x, &y, lengths, nugget).map_or(f64::INFINITY, |f| f.cost)
        };
        // One shared length first, then each parameter's in turn, twice over.
        let (mut lengths, mut nugget, mut best) = (vec![1.0; d], 0.01, f64::INFINITY);
        for &l in &LENGTHS {
            for &g in &NUGGETS {
                let c = cost(&vec![l; d], g);
                if c < best {
                    (lengths, nugget, best) = (vec![l; d], g, c);
                }
            }
        }
        for _ in 0..2 {
            for k in 0..d {
                for &l in &LENGTHS {
                    let mut trial = lengths.clone();
                    trial[k] = l;
                    let c = cost(&trial, nugget);
                    if c < best {
                        (lengths, best) = (trial, c);
                    }
                }
            }
            for &g in &NUGGETS {
                let c = cost(&lengths, g);
                if c < best {
                    (nugget, best) = (g, c);
                }
            }
        }
        let f = fit_at(&x, &y, &lengths, nugget)?;
        Some(GaussianProcess {
            inputs: x,
            lengths,
            nugget,
            signal: f.signal,
            mean: f.mean,
            chol: f.chol,
            alpha: f.alpha,
            ones: f.ones,
            ones_total: f.ones_total,
        })
    }

    /// The correlation of `a` and `b` under the fitted kernel (1 at the same point).
    pub fn correlation(&self, a: &[f64], b: &[f64]) -> f64 {
        correlation(a, b, &self.lengths)
    }

    /// The predicted `ln misfit` at `u` and its variance (of the smooth surface, the nugget
    /// left out; the mean's own uncertainty included).
    pub fn predict_ln(&self, u: &[f64]) -> (f64, f64) {
        let n = self.inputs.len();
        let k = DVector::from_iterator(n, self.inputs.iter().map(|x| self.correlation(x, u)));
        let mean = self.mean + k.dot(&self.alpha);
        let v = self.chol.solve(&k);
        let trend = 1.0 - self.ones.dot(&k);
        let var = 1.0 - k.dot(&v) + trend * trend / self.ones_total;
        (mean, self.signal * var.max(0.0))
    }

    /// The predicted misfit at `u` and its variance (first order in the log's variance).
    pub fn predict(&self, u: &[f64]) -> (f64, f64) {
        let (m, v) = self.predict_ln(u);
        let misfit = m.exp();
        (misfit, misfit * misfit * v)
    }
}
