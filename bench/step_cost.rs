//! Cost of one time step on bonded specimens of several sizes: ns per disc-step and per
//! contact-step, the share of each stage, and neighbour refreshes per 1,000 steps, at one or
//! more thread counts.
//!
//! `cargo run --release --example step_cost -- [SCENE.ron] [--steps N] [--sizes F,F,...]
//! [--threads N,N,...] [--static] [--set KEY=VALUE ...]` (default: the quickstart scene at its
//! own size, 5,000 steps, 1 thread). Each size factor F rebuilds the specimen
//! (`size_factor=F`), which is generated and bonded untimed, then stepped in its box with the
//! platens moving at the loading rate (at rest with `--static`), once per thread count from the
//! same start. The last column checks that every thread count ends in the same state, bit for
//! bit.

use clap::Parser;
use loess_dem::protocol::{self, step_params};
use loess_dem::scene::{Scene, overrides, validate};
use loess_dem::step::law::pairing;
use loess_dem::step::{StageTimes, StepParams, StepPipeline};
use loess_dem::world::PlatenDrive;
use loess_dem::world::World;
use loess_dem::world::discs::Disc;
use std::path::PathBuf;
use std::time::Instant;

fn main() -> loess_dem::Result<()> {
    run()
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
    /// Thread counts to time each specimen with (each on its own rayon pool).
    #[arg(long, value_delimiter = ',', default_value = "1")]
    threads: Vec<usize>,
    /// Scene overrides, as for `loess-dem run`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Keep the generated packings in this folder and take them from there later
    /// (`loess-dem run --packings`): a second run skips genesis, for instruction counts.
    #[arg(long, value_name = "DIR")]
    packings: Option<PathBuf>,
}

fn run() -> loess_dem::Result<()> {
    let Args {
        scene: path,
        steps,
        mut sizes,
        at_rest,
        threads,
        sets,
        packings,
    } = Args::parse();
    let store = protocol::Packings::store_at(packings.as_deref())?;
    let moving = !at_rest;
    let mut scene = Scene::load(&path)?;
    for s in &sets {
        overrides::apply(&mut scene, s, &path)?;
    }
    if sizes.is_empty() {
        sizes.push(scene.material.size_factor);
    }
    println!(
        "| size factor | discs | pairs listed | in contact | threads | µs/step | ns/disc-step | ns/contact-step | neighbours | disc contacts | walls | boundaries | integration | refreshes/1000 steps | same state as first |"
    );
    println!("|{}", " --- |".repeat(15));
    for f in sizes {
        let mut scene = scene.clone();
        scene.material.size_factor = f;
        let params = validate::validate(&scene, &path)?;
        let (mut start_world, _) = protocol::prepare_shared(&params, &(), store.as_deref())?;
        if moving {
            start_world.control.platens = PlatenDrive::Velocity {
                speed: params.protocol.loading_rate,
                top_only: false,
            };
        }
        let sp = step_params(&params, start_world.discs.mean_grain_radius());
        // The test's law on every record, as a test's start puts it (genesis packs with the
        // plain law).
        pairing::restamp(&mut start_world, &params.law, &sp.kinds);
        let mut first: Option<Vec<Disc>> = None;
        for &n in &threads {
            let pool = loess_dem::job::thread_pool(Some(n), &path)?;
            let mut world = start_world.clone();
            let mut pipeline = StepPipeline::new();
            let (total, times, refreshes) =
                pool.install(|| time_steps(&mut pipeline, &mut world, &sp, steps))?;
            let same = first.get_or_insert_with(|| world.discs.discs.clone()) == &world.discs.discs;
            let ns = total * 1e9 / steps as f64;
            let share = |s: f64| format!("{:.0} %", 100.0 * s / total);
            println!(
                "| {f} | {} | {} | {} | {n} | {:.1} | {:.1} | {:.1} | {} | {} | {} | {} | {} | {:.1} | {} |",
                world.discs.len(),
                world.contacts.len() + world.wall_contacts.len(),
                world.grain_contacts(),
                ns / 1e3,
                ns / world.discs.len() as f64,
                ns / world.grain_contacts().max(1) as f64,
                share(times.neighbours),
                share(times.disc_contacts),
                share(times.wall_contacts),
                share(times.boundaries),
                share(times.integration),
                1000.0 * refreshes as f64 / steps as f64,
                if same { "yes" } else { "NO" },
            );
        }
    }
    Ok(())
}

/// Takes one untimed step (the first refresh), then times `steps` steps: wall seconds and
/// the stage split and the neighbour refreshes.
fn time_steps(
    pipeline: &mut StepPipeline,
    world: &mut World,
    sp: &StepParams,
    steps: u64,
) -> loess_dem::Result<(f64, StageTimes, u64)> {
    pipeline.step(world, sp)?;
    pipeline.time_stages();
    let refreshes = world.verlet.refreshes;
    let start = Instant::now();
    for _ in 0..steps {
        pipeline.step(world, sp)?;
    }
    let total = start.elapsed().as_secs_f64();
    let times = pipeline.stage_times().expect("timing was switched on");
    Ok((total, times, world.verlet.refreshes - refreshes))
}
