//! Paper study `sec3_2_2_relative_strength` (SPEC §6): see `loess_dem::paper` and `common`.
//! `cargo run --release --example sec3_2_2_relative_strength [-- --quick]`

mod common;

fn main() -> loess_dem::Result<()> {
    common::main("sec3_2_2_relative_strength")
}
