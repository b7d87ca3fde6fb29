//! The energy of a stepped world, step by step, and the two measures the energy tests take
//! of it: shared by the 2D energy tests and the 3D package's
//! (`crates/loess-dem3d/tests/lattice.rs`, which names its library `loess_dem`).

use loess_dem::step::{StepParams, StepPipeline, law};
use loess_dem::world::World;

/// Total energy each of `steps` steps: springs at x_n plus the mean kinetic energy of
/// v_{n−½} and v_{n+½}.
pub fn series(
    world: &mut World,
    pipeline: &mut StepPipeline,
    sp: &StepParams,
    steps: usize,
) -> Vec<f64> {
    let mut out = Vec::with_capacity(steps);
    let mut kinetic = world.kinetic_energy();
    for _ in 0..steps {
        pipeline.step(world, sp).unwrap();
        let now = world.kinetic_energy();
        out.push(law::stored_energy(world) + 0.5 * (kinetic + now));
        kinetic = now;
    }
    out
}

/// The relative change between the mean of the first `window` values of `e` and that of its
/// last `window`.
pub fn drift(e: &[f64], window: usize) -> f64 {
    let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    let (start, end) = (mean(&e[..window]), mean(&e[e.len() - window..]));
    (end - start).abs() / start
}

/// The means of `e`'s consecutive windows of `window` values.
pub fn window_means(e: &[f64], window: usize) -> Vec<f64> {
    e.chunks(window)
        .map(|w| w.iter().sum::<f64>() / w.len() as f64)
        .collect()
}
