//! Paper study `sec3_3_friction` (SPEC §6): see `loess_dem::paper` and `common`.
//! `cargo run --release --example sec3_3_friction [-- --quick]`

mod common;

fn main() -> std::process::ExitCode {
    common::main("sec3_3_friction")
}
