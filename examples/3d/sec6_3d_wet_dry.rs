//! Table 10's wet–dry states in 3D (docs/reproduction.md, §3D): the 3D build runs the §4
//! study (`common/wet_dry.rs`) on `scenes/3d/sec6_3d_wet_dry.ron`, a cylinder of bonded
//! spheres in its membrane, at each cell of Table 10 whose dry density its genesis reaches,
//! at the table's bond rate; `--quick` at half the sphere count's linear size (about 270
//! spheres), which reaches fewer of the densities.
//!
//! `cargo run --release -p loess-dem3d --example sec6_3d_wet_dry [-- --quick]`

// The 3D library, under the name the examples' common code uses.
extern crate loess_dem3d as loess_dem;

#[path = "../common/mod.rs"]
mod common;

use clap::Parser;
use loess_dem::calibrate::wet_dry::WetDry;
use std::path::Path;

/// The dry densities of Table 10 that genesis reaches in 3D at the full size [g/cm³]. The
/// frictionless growth packs these spheres to n3d 0.387 in a box of as many (size factor
/// 100), so ρd 1.7 (n3d 0.374) is out of reach; ρd 1.6 (0.411) packs (docs/reproduction.md,
/// §3D).
const REACHED: [f64; 3] = [1.4, 1.5, 1.6];

/// Those `--quick` reaches: its 270 spheres pack only to n3d 0.434, their walls loosening a
/// larger share of them, so ρd 1.6 is out of reach too.
const REACHED_QUICK: [f64; 2] = [1.4, 1.5];

/// The size factor of `--quick`: about 270 spheres.
const QUICK_SIZE_FACTOR: &str = "material.size_factor=200";

fn main() -> loess_dem::Result<()> {
    let mut args = common::Args::parse();
    let reached: &[f64] = if args.quick { &REACHED_QUICK } else { &REACHED };
    if args.quick {
        // --quick's own overrides are the 2D specimen's; the 3D one is set here.
        args.quick = false;
        args.overrides.insert(0, QUICK_SIZE_FACTOR.into());
        args.out
            .get_or_insert_with(|| "out/paper/sec6_3d_wet_dry_quick".into());
    }
    let mut laws = WetDry::paper();
    laws.densities
        .retain(|d| reached.contains(&d.dry_density_g_cm3));
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/3d/sec6_3d_wet_dry.ron");
    common::wet_dry::study(&args, &laws, &path, &args.out("sec6_3d_wet_dry"))
}
