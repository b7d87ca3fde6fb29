//! The `loess-dem` command: the command line (`cli`) over the library.

mod cli;

use clap::Parser;

fn main() -> std::process::ExitCode {
    cli::exit_code(cli::run(cli::Cli::parse()))
}
