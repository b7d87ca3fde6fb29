//! Cost of one time step on a bonded specimen: prints ns per disc-step and per contact-step.
//!
//! `cargo run --release --example step_cost -- [SCENE.ron] [STEPS] [static]` (default: the
//! quickstart, 5,000 steps). The specimen is generated and bonded, then stepped in its box with
//! the platens moving at the loading rate (or at rest with `static`); generation is not timed.

use loess_dem::protocol::{self, step_params};
use loess_dem::scene::{Scene, validate};
use loess_dem::step::StepPipeline;
use loess_dem::world::PlatenDrive;
use std::path::PathBuf;
use std::time::Instant;

fn main() -> loess_dem::Result<()> {
    let mut args = std::env::args().skip(1);
    let path = PathBuf::from(args.next().unwrap_or("scenes/quickstart.ron".into()));
    let steps: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(5000);
    let moving = args.next().is_none_or(|a| a != "static");
    let scene = Scene::load(&path)?;
    let params = validate::validate(&scene, &path)?;
    let (mut world, _) = protocol::prepare(&params, &())?;
    if moving {
        world.control.platens = PlatenDrive::Velocity {
            speed: params.protocol.loading_rate,
            top_only: false,
        };
    }
    let sp = step_params(&params, world.discs.mean_grain_radius(), false);
    let mut pipeline = StepPipeline::new();
    pipeline.step(&mut world, &sp)?;
    let refreshes = world.verlet.refreshes;
    let start = Instant::now();
    for _ in 0..steps {
        pipeline.step(&mut world, &sp)?;
    }
    let ns = start.elapsed().as_secs_f64() * 1e9 / steps as f64;
    let discs = world.discs.len() as f64;
    let pairs = (world.contacts.len() + world.wall_contacts.len()) as f64;
    let active = world.grain_contacts() as f64;
    println!(
        "{}: {} discs, {} pairs listed, {} in contact; {:.1} µs/step, {:.1} ns/disc-step, {:.1} ns/pair-step, {:.1} ns/contact-step, {} refreshes",
        scene.name,
        discs,
        pairs,
        active,
        ns / 1e3,
        ns / discs,
        ns / pairs,
        ns / active,
        world.verlet.refreshes - refreshes
    );
    Ok(())
}
