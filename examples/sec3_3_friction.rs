//! Paper study `sec3_3_friction` (SPEC §6): see `loess_dem::paper`.
//! `cargo run --release --example sec3_3_friction [-- --quick]`

fn main() -> std::process::ExitCode {
    loess_dem::paper::example::main("sec3_3_friction")
}
