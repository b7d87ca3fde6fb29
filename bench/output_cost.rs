//! What checkpoints and ParaView frames cost on the reference specimen: the size and the
//! write and read times of a test's checkpoint, and the size and write time of a frame,
//! measured on a test's state after consolidation.
//! `cargo run --release --example output_cost [-- --size-factor 40 --repeat 5]`

use clap::Parser;
use loess_dem::error::Result;
use loess_dem::output::vtk::Series;
use loess_dem::protocol::{self, TestCheckpoint, TestState};
use loess_dem::scene::{Scene, overrides, validate};
use loess_dem::store;
use std::path::Path;
use std::time::Instant;

/// Options.
#[derive(Debug, Parser)]
struct Args {
    /// Size factor of the grains (19.1: the paper's specimen, 6,811 discs).
    #[arg(long, default_value_t = 19.1)]
    size_factor: f64,
    /// Times each write is repeated (the figures are the means).
    #[arg(long, default_value_t = 5)]
    repeat: usize,
}

fn main() -> loess_dem::Result<()> {
    run(&Args::parse())
}

fn run(args: &Args) -> Result<()> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/reference_rho17.ron");
    let mut scene = Scene::load(&path)?;
    let set = format!("size_factor={}", args.size_factor);
    overrides::apply(&mut scene, &set, Path::new("--set"))?;
    let params = validate::validate(&scene, &path)?;
    let (world, report) = protocol::prepare(&params, &())?;
    let reference = world.discs.grains().iter().map(|d| d.pos).collect();
    let state = TestState::start(world, 100e3, &params, &())?;
    let tmp = tempfile::tempdir().map_err(|e| loess_dem::Error::io("tempdir", e))?;
    let file = tmp.path().join("test.bin");
    let ron = scene.to_ron();
    let saved = TestCheckpoint::Running(Box::new(state.clone()));
    let timed = |f: &mut dyn FnMut() -> Result<()>| -> Result<f64> {
        let t = Instant::now();
        for _ in 0..args.repeat {
            f()?;
        }
        Ok(t.elapsed().as_secs_f64() / args.repeat as f64)
    };
    let write = timed(&mut || store::write(&file, &ron, &saved))?;
    let read = timed(&mut || store::read::<TestCheckpoint>(&file, &ron).map(|_| ()))?;
    let bytes = std::fs::metadata(&file)
        .map_err(|e| loess_dem::Error::io(&file, e))?
        .len();
    let mut series = Series::new(&tmp.path().join("vtk"), reference, 0.0)?;
    let frame = timed(&mut || series.write(&state.world, 0.0))?;
    let frame_bytes: u64 = ["grains_0000.vtp", "contacts_0000.vtp"]
        .iter()
        .map(|f| std::fs::metadata(tmp.path().join("vtk").join(f)).map_or(0, |m| m.len()))
        .sum();
    println!(
        "{} grains, {} contacts in the table",
        report.particles,
        state.world.contacts.len()
    );
    println!(
        "checkpoint of a test: {:.2} MB, write {:.1} ms, read {:.1} ms",
        bytes as f64 / 1e6,
        1e3 * write,
        1e3 * read
    );
    println!(
        "ParaView frame (grains + contacts): {:.2} MB, write {:.1} ms",
        frame_bytes as f64 / 1e6,
        1e3 * frame
    );
    Ok(())
}
