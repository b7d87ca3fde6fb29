//! Paper §4 (Table 10, Figure 20): wet–dry damage of compacted loess as a loss of bonds.
//! Fits the degradation law `BR(N) = BR∞ + (1 − BR∞)·exp(−N/N₀)` to Table 10 for each dry
//! density, runs the biaxial series of every (ρd, N) of the table at its bond rate on the
//! Table 8 set, and draws BR, c and φ against N and the stress–strain curves per N
//! (`common/wet_dry.rs`).
//! `cargo run --release --example sec4_wet_dry [-- --quick]`

mod common;

use clap::Parser;
use common::Args;
use loess_dem::calibrate::wet_dry::WetDry;

fn main() -> loess_dem::Result<()> {
    let args = Args::parse();
    let path = args.paper_scene("sec4_wet_dry");
    common::wet_dry::study(&args, &WetDry::paper(), &path, &args.out("sec4_wet_dry"))
}
