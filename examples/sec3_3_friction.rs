//! Paper study `sec3_3_friction` (SPEC §6): see `loess_dem::paper` and `common`.
//! `cargo run --release --example sec3_3_friction [-- --quick]`

mod common;

fn main() -> loess_dem::Result<()> {
    common::main("sec3_3_friction")
}
