//! The `loess-dem` command.

use clap::Parser;

fn main() -> std::process::ExitCode {
    let cli = loess_dem::cli::Cli::parse();
    loess_dem::cli::exit_code(loess_dem::cli::run(cli))
}
