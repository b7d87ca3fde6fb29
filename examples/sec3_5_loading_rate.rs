//! Paper study `sec3_5_loading_rate` (SPEC §6): see `loess_dem::paper` and `common`.
//! `cargo run --release --example sec3_5_loading_rate [-- --quick]`

mod common;

fn main() -> std::process::ExitCode {
    common::main("sec3_5_loading_rate")
}
