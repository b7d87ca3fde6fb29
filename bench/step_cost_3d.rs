//! Cost of one 3D time step: a simple cubic lattice of bonded spheres (`n³`, every
//! sphere–sphere pair bonded), each sphere jiggled, squeezed between its platens at the
//! loading rate, timed at one or more thread counts from the same start: µs per step, ns per
//! sphere-step and per contact-step, the stages' shares of the step, and whether every thread
//! count ends in the same state, bit for bit. The 2D figure to set beside it is
//! `step_cost`'s (docs/performance.md).
//!
//! `cargo run --release -p loess-dem3d --example step_cost_3d -- [--sizes 12,30] [--steps N]
//! [--threads 1,2]`

use clap::Parser;
use loess_dem3d::math::Vector;
use loess_dem3d::params::{BondingParams, ContactLaw, ServoParams, StiffnessModel};
use loess_dem3d::specimen::bonds;
use loess_dem3d::step::law::pairing::PairKinds;
use loess_dem3d::step::{StepParams, StepPipeline};
use loess_dem3d::world::discs::DiscSet;
use loess_dem3d::world::walls::WallSet;
use loess_dem3d::world::{PlatenDrive, World};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// Options.
#[derive(Parser)]
struct Args {
    /// Spheres per side of each lattice timed.
    #[arg(long, value_delimiter = ',', default_value = "12,30")]
    sizes: Vec<usize>,
    /// Steps timed per lattice and thread count.
    #[arg(long, default_value_t = 1000)]
    steps: usize,
    /// Thread counts (each on its own rayon pool).
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    threads: Vec<usize>,
}

/// The mean radius and the law of the quickstart scene's grains (Emod 500 MPa, kratio 1.5).
const R: f64 = 0.35e-3;

fn step_params() -> StepParams {
    let stiffness = StiffnessModel::Deformability {
        emod: 5.0e8,
        kratio: 1.5,
    };
    StepParams {
        law: ContactLaw::linear_contact_bond(stiffness, 0.5, 5e5, 5e5),
        kinds: PairKinds {
            grain_friction: 0.5,
            membrane_friction: 0.0,
            membrane_damping: 0.0,
        },
        servo: ServoParams {
            gain: 0.5,
            max_velocity: 1.0,
        },
        dt_safety: 0.8,
        fixed_dt: None,
        skin: 0.1 * R,
        max_overlap_ratio: 0.5,
        rotation: true,
        local_damping: 0.7,
    }
}

/// The bonded, jiggled lattice of `n³` spheres, its platens moving in at 0.05 side/s.
fn lattice(n: usize, sp: &StepParams) -> (World, StepPipeline) {
    let mut set = DiscSet::lattice(n, R, 2716.0, Vector::zeros());
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for d in &mut set.discs {
        let mut random = || rng.random::<f64>() - 0.5;
        d.vel = Vector::new(random(), random(), random()) * 1e-3;
    }
    let side = 2.0 * R * n as f64;
    let mut world = World::new(
        set,
        WallSet::rigid_box(Vector::repeat(side), 2.0 * R),
        ChaCha8Rng::seed_from_u64(1),
    );
    let mut pipeline = StepPipeline::new();
    pipeline.refresh(&mut world, sp, sp.skin);
    // Every touching pair, stress-free as it stands.
    let all = BondingParams {
        rate: 1.0,
        gap_ratio: 0.0,
        absolute: false,
        new_contacts: false,
    };
    bonds::install(&mut world, &sp.law, &all, 1e-3 * R);
    world.control.platens = PlatenDrive::Velocity {
        speed: 0.025 * side,
        top_only: false,
    };
    (world, pipeline)
}

fn main() -> loess_dem3d::Result<()> {
    let args = Args::parse();
    let sp = step_params();
    println!(
        "| spheres | pairs listed | threads | µs/step | ns/sphere-step | ns/contact-step | \
         neighbours | sphere contacts | wall contacts | boundaries | integration | speed-up | \
         same state as first |"
    );
    println!("|{}", " --- |".repeat(13));
    for &n in &args.sizes {
        let mut first: Option<(World, f64)> = None;
        for &threads in &args.threads {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a thread pool");
            let (world, seconds, times) = pool.install(|| -> loess_dem3d::Result<_> {
                let (mut world, mut pipeline) = lattice(n, &sp);
                pipeline.time_stages();
                let start = Instant::now();
                for _ in 0..args.steps {
                    pipeline.step(&mut world, &sp)?;
                }
                let times = pipeline.stage_times().expect("timing was switched on");
                Ok((world, start.elapsed().as_secs_f64(), times))
            })?;
            let per_step = seconds / args.steps as f64;
            let (spheres, pairs) = (world.discs.len(), world.contacts.len());
            let (speedup, same) = match &first {
                Some((w, s)) => (s / seconds, w.discs == world.discs),
                None => (1.0, true),
            };
            let share = |s: f64| format!("{:.0} %", 100.0 * s / seconds);
            println!(
                "| {spheres} | {pairs} | {threads} | {:.1} | {:.1} | {:.1} | {} | {} | {} | {} | {} | {speedup:.2} | {} |",
                per_step * 1e6,
                per_step * 1e9 / spheres as f64,
                per_step * 1e9 / pairs as f64,
                share(times.neighbours),
                share(times.disc_contacts),
                share(times.wall_contacts),
                share(times.boundaries),
                share(times.integration),
                if same { "yes" } else { "NO" },
            );
            if first.is_none() {
                first = Some((world, seconds));
            }
        }
    }
    Ok(())
}
