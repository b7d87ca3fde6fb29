//! Paper study `sec3_2_1_proportional_strength` (SPEC §6): see `loess_dem::paper` and `common`.
//! `cargo run --release --example sec3_2_1_proportional_strength [-- --quick]`

mod common;

fn main() -> std::process::ExitCode {
    common::main("sec3_2_1_proportional_strength")
}
