//! Paper §2.2.1 and Table 1: generates the specimen at each of the four dry densities and
//! prints what material genesis reached (porosity, mechanical coordination, floaters, μ_g,
//! stress at bonding, steps and wall time), plus each friction stage with `--stages`.
//! `cargo run --release --example sec2_2_1_specimens [-- --size-factor 40 --stages]`

use clap::Parser;
use loess_dem::error::Result;
use loess_dem::protocol;
use loess_dem::scene::{Scene, overrides, validate};
use std::path::Path;

/// Options.
#[derive(Debug, Parser)]
struct Args {
    /// Size factor of the grains (19.1: the paper's specimen).
    #[arg(long, default_value_t = 19.1)]
    size_factor: f64,
    /// Dry densities [g/cm³] (Table 1 lists 1.4, 1.5, 1.6, 1.7).
    #[arg(long, value_delimiter = ',', default_value = "1.4,1.5,1.6,1.7")]
    densities: Vec<f64>,
    /// Extra `key=value` scene overrides.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    overrides: Vec<String>,
    /// Print every friction stage.
    #[arg(long)]
    stages: bool,
}

fn main() -> loess_dem::Result<()> {
    run(&Args::parse())
}

fn run(args: &Args) -> Result<()> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/reference_rho17.ron");
    println!(
        "| ρd [g/cm³] | discs | n2d target | n2d reached | mech. coordination | floaters | μ_g | p at bonding [kPa] | stages | steps | wall [s] |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for &rho in &args.densities {
        let mut scene = Scene::load(&path)?;
        let mut sets = vec![
            format!("size_factor={}", args.size_factor),
            format!("dry_density_g_cm3={rho}"),
        ];
        sets.extend(args.overrides.iter().cloned());
        for s in &sets {
            overrides::apply(&mut scene, s, Path::new("--set"))?;
        }
        let params = validate::validate(&scene, &path)?;
        let (_, report) = protocol::prepare(&params, &())?;
        let g = report.genesis.as_ref().expect("a generated specimen");
        println!(
            "| {rho} | {} | {:.3} | {:.4} | {:.2} | {:.1} % | {:.3} | {:.2} | {} | {} | {:.0} |",
            report.particles,
            g.target_porosity,
            g.porosity,
            g.mechanical_coordination,
            100.0 * g.floater_fraction,
            g.friction,
            report.stress_kpa,
            g.stages.len(),
            g.steps,
            g.seconds
        );
        if args.stages {
            for s in &g.stages {
                println!(
                    "|   stage | μ_g {:.4} | n {:.4} | p {:.2} kPa | floaters {:.1} % | {} steps | {} |",
                    s.friction,
                    s.porosity,
                    s.stress_kpa,
                    100.0 * s.floater_fraction,
                    s.steps,
                    if s.kept { "kept" } else { "overshot" }
                );
            }
        }
    }
    Ok(())
}
