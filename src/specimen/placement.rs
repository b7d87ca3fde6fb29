//! Seeded random placement of non-overlapping discs in a box, or in a shape inside it.

use crate::error::{Error, Result};
use crate::math::{self, DIM, Vector};
use rand::Rng;

/// Attempts per disc before giving up.
const ATTEMPTS: usize = 10_000;

/// Places discs of the given radii (largest first) at random, non-overlapping, inside the box
/// from the origin to `size` and where `holds(centre, radius)` (a cylinder inside its box).
/// Returns centres in the order of `radii`.
pub fn place(
    radii: &[f64],
    size: Vector,
    holds: impl Fn(Vector, f64) -> bool,
    rng: &mut impl Rng,
) -> Result<Vec<Vector>> {
    let r_max = radii.iter().copied().fold(0.0, f64::max);
    let volume: f64 = size.product();
    // At least a disc's diameter, so that a disc's neighbours lie in the 3 × 3 (× 3) cells
    // around it; at least the volume per disc, so that a loose box does not allocate empty
    // cells.
    let cell = (2.0 * r_max).max(math::root_dim(volume / radii.len().max(1) as f64));
    let counts = size.map(|side| (side / cell).ceil().max(1.0));
    let cells: f64 = counts.product();
    let most = 4.0 * radii.len() as f64 + 1024.0;
    let shown = || {
        let sides: Vec<String> = size.iter().map(|s| s.to_string()).collect();
        sides.join(" × ")
    };
    if cells.is_nan() || cells > most {
        return Err(Error::Generation(format!(
            "a {} m box of {} discs would need {cells:.3e} placement cells (at most {most}): the box is far longer than wide",
            shown(),
            radii.len(),
        )));
    }
    let n: [usize; DIM] = std::array::from_fn(|a| counts[a] as usize);
    let mut grid: Vec<Vec<usize>> = vec![Vec::new(); n.iter().product()];
    let cell_of = |p: Vector| -> [usize; DIM] {
        std::array::from_fn(|a| ((p[a] / cell) as usize).min(n[a] - 1))
    };
    // Cell `c`'s index in the grid, x fastest.
    let index = |c: [usize; DIM]| (0..DIM).rev().fold(0, |k, a| k * n[a] + c[a]);
    let mut order: Vec<usize> = (0..radii.len()).collect();
    order.sort_by(|&a, &b| radii[b].total_cmp(&radii[a]));
    let mut centres = vec![Vector::zeros(); radii.len()];
    for &k in &order {
        let r = radii[k];
        if size.iter().any(|&side| 2.0 * r > side) {
            return Err(Error::Generation(format!(
                "a disc of radius {r} m does not fit in the {} m box",
                shown()
            )));
        }
        let mut placed = false;
        for _ in 0..ATTEMPTS {
            let p = size.map(|side| r + (side - 2.0 * r) * rng.random::<f64>());
            if !holds(p, r) {
                continue;
            }
            let c = cell_of(p);
            let free = neighbour_cells(c, n).all(|nc| {
                grid[index(nc)]
                    .iter()
                    .all(|&o| (centres[o] - p).norm() >= radii[o] + r)
            });
            if free {
                centres[k] = p;
                grid[index(c)].push(k);
                placed = true;
                break;
            }
        }
        if !placed {
            return Err(Error::Generation(format!(
                "could not place disc {k} (radius {r} m) after {ATTEMPTS} attempts; the box is too full"
            )));
        }
    }
    Ok(centres)
}

/// The cells within one of cell `c` along every axis, in a grid of `n` cells a side.
fn neighbour_cells(c: [usize; DIM], n: [usize; DIM]) -> impl Iterator<Item = [usize; DIM]> {
    let low: [usize; DIM] = std::array::from_fn(|a| c[a].saturating_sub(1));
    let span: [usize; DIM] = std::array::from_fn(|a| (c[a] + 1).min(n[a] - 1) - low[a] + 1);
    (0..span.iter().product::<usize>()).map(move |mut k| {
        std::array::from_fn(|a| {
            let at = low[a] + k % span[a];
            k /= span[a];
            at
        })
    })
}
