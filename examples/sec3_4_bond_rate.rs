//! Paper study `sec3_4_bond_rate` (SPEC §6): see `loess_dem::paper` and `common`.
//! `cargo run --release --example sec3_4_bond_rate [-- --quick]`

mod common;

fn main() -> loess_dem::Result<()> {
    common::main("sec3_4_bond_rate")
}
