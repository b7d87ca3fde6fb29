//! Paper study `sec3_1_2_kratio` (SPEC §6): see `loess_dem::paper` and `common`.
//! `cargo run --release --example sec3_1_2_kratio [-- --quick]`

mod common;

fn main() -> std::process::ExitCode {
    common::main("sec3_1_2_kratio")
}
