//! Paper study `sec3_1_2_kratio` (SPEC §6): see `loess_dem::paper` and `common`.
//! `cargo run --release --example sec3_1_2_kratio [-- --quick]`

mod common;

fn main() -> loess_dem::Result<()> {
    common::main("sec3_1_2_kratio")
}
