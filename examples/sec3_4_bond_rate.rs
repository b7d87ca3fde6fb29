//! Paper study `sec3_4_bond_rate` (SPEC §6): see `loess_dem::paper`.
//! `cargo run --release --example sec3_4_bond_rate [-- --quick]`

fn main() -> std::process::ExitCode {
    loess_dem::paper::example::main("sec3_4_bond_rate")
}
