//! Table 7's bond-rate study in 3D (docs/reproduction.md, "The model in 3D"): the 3D build
//! runs `scenes/3d/sec6_3d_bond_rate.ron` (about 10,000 spheres; `--quick`, about 2,700) at
//! BR 1.0–0.2, and prints c and φ beside the paper's Table 7, with c(BR)/c(1), beside the 2D
//! study's when `--two-d` names its output folder. The question it answers: does a sphere
//! packing, with more contacts per grain than a disc packing, keep more cohesion at low BR?
//!
//! `cargo run --release -p loess-dem3d --example sec6_3d_bond_rate [-- --quick]
//! [--two-d out/paper/sec3_4_bond_rate]`

// The 3D library, under the name the examples' common code uses.
extern crate loess_dem3d as loess_dem;

#[path = "../common/mod.rs"]
mod common;

use clap::Parser;
use loess_dem::paper::{self, compare, figures};
use loess_dem::sweep::{self, SweepReport};
use std::path::{Path, PathBuf};

/// Options: a paper example's, and the 2D study to set beside.
#[derive(Debug, Parser)]
struct Args {
    #[command(flatten)]
    common: common::Args,
    /// The output folder of the 2D Table 7 study (`sec3_4_bond_rate`), for its c(BR)/c(1).
    #[arg(long, value_name = "DIR")]
    two_d: Option<PathBuf>,
}

/// The size factor of `--quick`: about 2,700 spheres.
const QUICK_SIZE_FACTOR: &str = "material.size_factor=100";

/// c(BR) / c(1) of a bond-rate sweep, by bond rate, where both are known.
fn retained(report: &SweepReport) -> Vec<(f64, Option<f64>)> {
    let c = |br: f64| {
        (report.cases.iter())
            .find(|k| k.error.is_none() && k.case.values == [br])
            .and_then(|k| k.cohesion_kpa)
    };
    let mut rates: Vec<f64> = report.cases.iter().map(|k| k.case.values[0]).collect();
    rates.sort_by(|a, b| b.total_cmp(a));
    rates.dedup();
    rates
        .into_iter()
        .map(|br| (br, c(br).zip(c(1.0)).map(|(a, b)| a / b)))
        .collect()
}

fn main() -> loess_dem::Result<()> {
    let mut args = Args::parse();
    if args.common.quick {
        // --quick's own overrides are the 2D specimen's; the 3D one is set here.
        args.common.quick = false;
        args.common.overrides.insert(0, QUICK_SIZE_FACTOR.into());
        args.common
            .out
            .get_or_insert_with(|| "out/paper/sec6_3d_bond_rate_quick".into());
    }
    let study = paper::study("sec3_4_bond_rate").expect("the paper's Table 7 study");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/3d/sec6_3d_bond_rate.ron");
    let scene = args.common.scene(&path)?;
    let out = args.common.out("sec6_3d_bond_rate");
    let start = std::time::Instant::now();
    let report = args.common.sweep(&scene, &path, &out)?;
    let comparison = compare::compare(study, &report)?;
    print!("{}", comparison.text());
    figures::write(&comparison, &report, &out)?;
    let two_d = args.two_d.as_deref().map(sweep::read).transpose()?;
    let paper_c: Vec<(f64, f64)> = (comparison.rows.iter())
        .filter_map(|r| Some((r.values[0], r.paper.first().copied().flatten()?)))
        .collect();
    let paper_one = paper_c.iter().find(|(br, _)| *br == 1.0).map(|p| p.1);
    println!("\n| BR | c(BR)/c(1), 3D | 2D | paper |");
    println!("| --- | --- | --- | --- |");
    let fmt = |x: Option<f64>| x.map_or("—".into(), |x| format!("{x:.3}"));
    let flat = two_d.as_ref().map(retained).unwrap_or_default();
    for (br, ours) in retained(&report) {
        let flat = flat.iter().find(|(b, _)| *b == br).and_then(|f| f.1);
        let paper = (paper_c.iter().find(|(b, _)| *b == br).map(|p| p.1))
            .zip(paper_one)
            .map(|(a, b)| a / b);
        println!("| {br} | {} | {} | {} |", fmt(ours), fmt(flat), fmt(paper));
    }
    println!(
        "ran {} cases in {:.1} min; outputs in {}",
        report.cases.len(),
        start.elapsed().as_secs_f64() / 60.0,
        out.display()
    );
    common::failures(&report)
}
