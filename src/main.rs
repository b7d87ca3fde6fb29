//! The `loess-dem` command: the command line (`cli`) over the library; `loess-dem3d`, the
//! same command over the 3D build of the library (docs/dimensions.md).

// The 3D package's library, under the name the command line uses.
#[cfg(feature = "dim3")]
extern crate loess_dem3d as loess_dem;

mod cli;

use clap::Parser;

fn main() -> std::process::ExitCode {
    cli::exit_code(cli::run(cli::Cli::parse()))
}
