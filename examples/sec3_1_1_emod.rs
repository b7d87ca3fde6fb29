//! Paper study `sec3_1_1_emod` (SPEC §6): see `loess_dem::paper` and `common`.
//! `cargo run --release --example sec3_1_1_emod [-- --quick]`

mod common;

fn main() -> std::process::ExitCode {
    common::main("sec3_1_1_emod")
}
