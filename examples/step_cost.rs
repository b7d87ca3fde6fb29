//! Cost of one time step on bonded specimens of several sizes: ns per disc-step and per
//! contact-step, the share of each stage, and neighbour refreshes per 1,000 steps.
//!
//! `cargo run --release --example step_cost -- [SCENE.ron] [--steps N] [--sizes F,F,...]
//! [--static] [--set KEY=VALUE ...]` (default: the quickstart scene at its own size, 5,000
//! steps). Each size factor F rebuilds the specimen (`size_factor=F`), which is generated and
//! bonded untimed, then stepped in its box with the platens moving at the loading rate (at rest
//! with `--static`), on one thread: the force pass of one test is serial.

use clap::Parser;
use loess_dem::protocol::{self, step_params};
use loess_dem::scene::{Scene, overrides, validate};
use loess_dem::step::StepPipeline;
use loess_dem::world::PlatenDrive;
use std::path::PathBuf;
use std::time::Instant;

fn main() -> std::process::ExitCode {
    loess_dem::cli::exit_code(run())
}

/// Options.
#[derive(Parser)]
struct Args {
    /// Scene file.
    #[arg(default_value = "scenes/quickstart.ron")]
    scene: PathBuf,
    /// Steps timed per specimen.
    #[arg(long, default_value_t = 5000, value_parser = clap::value_parser!(u64).range(1..))]
    steps: u64,
    /// Size factors to build the specimen at [default: the scene's].
    #[arg(long, value_delimiter = ',')]
    sizes: Vec<f64>,
    /// Platens at rest instead of moving at the loading rate.
    #[arg(long = "static")]
    at_rest: bool,
    /// Scene overrides, as for `loess-dem run`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
}

fn run() -> loess_dem::Result<()> {
    let Args {
        scene: path,
        steps,
        mut sizes,
        at_rest,
        sets,
    } = Args::parse();
    let moving = !at_rest;
    let mut scene = Scene::load(&path)?;
    for s in &sets {
        overrides::apply(&mut scene, s, &path)?;
    }
    if sizes.is_empty() {
        sizes.push(scene.material.size_factor);
    }
    println!(
        "| size factor | discs | pairs listed | in contact | µs/step | ns/disc-step | ns/contact-step | neighbours | disc contacts | walls | boundaries | integration | refreshes/1000 steps |"
    );
    println!("|{}", " --- |".repeat(13));
    for f in sizes {
        let mut scene = scene.clone();
        scene.material.size_factor = f;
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
        pipeline.time_stages();
        let refreshes = world.verlet.refreshes;
        let start = Instant::now();
        for _ in 0..steps {
            pipeline.step(&mut world, &sp)?;
        }
        let total = start.elapsed().as_secs_f64();
        let ns = total * 1e9 / steps as f64;
        let t = pipeline.stage_times().expect("timing was switched on");
        let share = |s: f64| format!("{:.0} %", 100.0 * s / total);
        println!(
            "| {f} | {} | {} | {} | {:.1} | {:.1} | {:.1} | {} | {} | {} | {} | {} | {:.1} |",
            world.discs.len(),
            world.contacts.len() + world.wall_contacts.len(),
            world.grain_contacts(),
            ns / 1e3,
            ns / world.discs.len() as f64,
            ns / world.grain_contacts().max(1) as f64,
            share(t.neighbours),
            share(t.disc_contacts),
            share(t.wall_contacts),
            share(t.boundaries),
            share(t.integration),
            1000.0 * (world.verlet.refreshes - refreshes) as f64 / steps as f64,
        );
    }
    Ok(())
}
