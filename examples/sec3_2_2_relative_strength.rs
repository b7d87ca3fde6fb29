//! Paper study `sec3_2_2_relative_strength` (SPEC §6): see `loess_dem::paper`.
//! `cargo run --release --example sec3_2_2_relative_strength [-- --quick]`

fn main() -> std::process::ExitCode {
    loess_dem::paper::example::main("sec3_2_2_relative_strength")
}
