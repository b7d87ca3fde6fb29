//! A quadratic response surface through the best evaluated points: the calibration's estimate
//! of the minimum. A DEM misfit is rough at fine scales (one bond more or less moves a peak by
//! a few percent), so the lowest single evaluation is a noisy estimate; the vertex of a least-
//! squares quadratic through the better half of the points averages that noise out.

use nalgebra::{DMatrix, DVector};

/// The quadratic's terms in `d` dimensions: 1, every `x_i`, every `x_i x_j` with `i ≤ j`.
fn terms(x: &[f64]) -> Vec<f64> {
    let mut t = vec![1.0];
    t.extend_from_slice(x);
    for i in 0..x.len() {
        for j in i..x.len() {
            t.push(x[i] * x[j]);
        }
    }
    t
}

/// The vertex of the least-squares quadratic through the lower half (by misfit) of `points`
/// (unit-cube coordinates, misfit), with at least two more points than the quadratic has
/// terms; `None` when there are too few points, the fitted quadratic is not convex, or its
/// vertex lies outside the box of the points used.
pub fn vertex(points: &[(Vec<f64>, f64)]) -> Option<Vec<f64>> {
    let d = points.first()?.0.len();
    let p = 1 + d + d * (d + 1) / 2;
    let mut sorted: Vec<&(Vec<f64>, f64)> = points.iter().collect();
    sorted.sort_by(|a, b| a.1.total_cmp(&b.1));
    let used = &sorted[..(points.len() / 2).max(p + 2).min(points.len())];
    if used.len() < p + 2 {
        return None;
    }
    let a = DMatrix::from_fn(used.len(), p, |r, c| terms(&used[r].0)[c]);
    let b = DVector::from_iterator(used.len(), used.iter().map(|u| u.1));
    let coef = a.svd(true, true).solve(&b, 1e-12).ok()?;
    // f = c + gᵀx + ½ xᵀHx
    let g = DVector::from_iterator(d, (0..d).map(|i| coef[1 + i]));
    let mut h = DMatrix::zeros(d, d);
    let mut k = 1 + d;
    for i in 0..d {
        for j in i..d {
            if i == j {
                h[(i, i)] = 2.0 * coef[k];
            } else {
                h[(i, j)] = coef[k];
                h[(j, i)] = coef[k];
            }
            k += 1;
        }
    }
    let x = h.cholesky()?.solve(&(-g));
    let inside = (0..d).all(|i| {
        let (lo, hi) = used
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), u| {
                (lo.min(u.0[i]), hi.max(u.0[i]))
            });
        (lo..=hi).contains(&x[i])
    });
    inside.then(|| x.iter().copied().collect())
}
