//! The `loess-dem` command.

use clap::Parser;

fn main() -> std::process::ExitCode {
    let cli = loess_dem::cli::Cli::parse();
    match loess_dem::cli::run(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
