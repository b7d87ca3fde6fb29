//! Seeded random placement of non-overlapping discs in a box.

use crate::error::{Error, Result};
use crate::math::Vector;
use rand::Rng;

/// Attempts per disc before giving up.
const ATTEMPTS: usize = 10_000;

/// Places discs of the given radii (largest first) at random, non-overlapping, inside
/// `[0, width] × [0, height]`. Returns centres in the order of `radii`.
pub fn place(radii: &[f64], width: f64, height: f64, rng: &mut impl Rng) -> Result<Vec<Vector>> {
    let r_max = radii.iter().copied().fold(0.0, f64::max);
    // At least a disc's diameter, so that a disc's neighbours lie in the 3 × 3 cells around
    // it; at least the area per disc, so that a loose box does not allocate empty cells.
    let cell = (2.0 * r_max).max((width * height / radii.len().max(1) as f64).sqrt());
    let (cols, rows) = (
        (width / cell).ceil().max(1.0),
        (height / cell).ceil().max(1.0),
    );
    let most = 4.0 * radii.len() as f64 + 1024.0;
    if (cols * rows).is_nan() || cols * rows > most {
        return Err(Error::Generation(format!(
            "a {width} × {height} m box of {} discs would need {:.3e} placement cells (at most {most}): the box is far longer than wide",
            radii.len(),
            cols * rows
        )));
    }
    let (nx, ny) = (cols as usize, rows as usize);
    let mut grid: Vec<Vec<usize>> = vec![Vec::new(); nx * ny];
    let cell_of = |p: Vector| {
        (
            ((p.x / cell) as usize).min(nx - 1),
            ((p.y / cell) as usize).min(ny - 1),
        )
    };
    let mut order: Vec<usize> = (0..radii.len()).collect();
    order.sort_by(|&a, &b| radii[b].total_cmp(&radii[a]));
    let mut centres = vec![Vector::zeros(); radii.len()];
    for &k in &order {
        let r = radii[k];
        if 2.0 * r > width || 2.0 * r > height {
            return Err(Error::Generation(format!(
                "a disc of radius {r} m does not fit in the {width} × {height} m box"
            )));
        }
        let mut placed = false;
        for _ in 0..ATTEMPTS {
            let p = Vector::new(
                r + (width - 2.0 * r) * rng.random::<f64>(),
                r + (height - 2.0 * r) * rng.random::<f64>(),
            );
            let (cx, cy) = cell_of(p);
            let free = (cx.saturating_sub(1)..=(cx + 1).min(nx - 1)).all(|x| {
                (cy.saturating_sub(1)..=(cy + 1).min(ny - 1)).all(|y| {
                    grid[y * nx + x]
                        .iter()
                        .all(|&o| (centres[o] - p).norm() >= radii[o] + r)
                })
            });
            if free {
                centres[k] = p;
                grid[cy * nx + cx].push(k);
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
