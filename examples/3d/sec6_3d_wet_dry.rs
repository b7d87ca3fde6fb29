//! Table 10's wet–dry states in 3D (docs/reproduction.md, §3D): the 3D build runs the §4
//! study (`common/wet_dry.rs`) on `scenes/3d/sec6_3d_wet_dry.ron`, a cylinder of bonded
//! spheres in its membrane, at each cell of Table 10 whose dry density its genesis reaches,
//! at the table's bond rate; `--quick` at half the sphere count's linear size (about 270
//! spheres).
//!
//! `cargo run --release -p loess-dem3d --example sec6_3d_wet_dry [-- --quick]`

// The 3D library, under the name the examples' common code uses.
extern crate loess_dem3d as loess_dem;

#[path = "../common/mod.rs"]
mod common;

use clap::Parser;
use loess_dem::calibrate::wet_dry::WetDry;
use std::path::Path;

/// The dry densities of Table 10 that genesis reaches in 3D [g/cm³]: the frictionless growth
/// packs these spheres in the cylinder to n3d ≈ 0.43, so ρd 1.6 (n3d 0.407) and 1.7 (0.370)
/// are out of reach (docs/reproduction.md, §3D).
const REACHED: [f64; 2] = [1.4, 1.5];

/// The size factor of `--quick`: about 270 spheres.
const QUICK_SIZE_FACTOR: &str = "material.size_factor=200";

fn main() -> loess_dem::Result<()> {
    let mut args = common::Args::parse();
    if args.quick {
        // --quick's own overrides are the 2D specimen's; the 3D one is set here.
        args.quick = false;
        args.overrides.insert(0, QUICK_SIZE_FACTOR.into());
        args.out
            .get_or_insert_with(|| "out/paper/sec6_3d_wet_dry_quick".into());
    }
    let mut laws = WetDry::paper();
    laws.densities
        .retain(|d| REACHED.contains(&d.dry_density_g_cm3));
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/3d/sec6_3d_wet_dry.ron");
    common::wet_dry::study(&args, &laws, &path, &args.out("sec6_3d_wet_dry"))
}
