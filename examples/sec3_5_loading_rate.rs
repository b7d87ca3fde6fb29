//! Paper study `sec3_5_loading_rate` (SPEC §6): see `loess_dem::paper` and `common`.
//! `cargo run --release --example sec3_5_loading_rate [-- --quick]`

mod common;

fn main() -> loess_dem::Result<()> {
    common::main("sec3_5_loading_rate")
}
