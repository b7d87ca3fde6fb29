//! Paper study `sec3_5_loading_rate` (SPEC §6): see `loess_dem::paper`.
//! `cargo run --release --example sec3_5_loading_rate [-- --quick]`

fn main() -> std::process::ExitCode {
    loess_dem::paper::example::main("sec3_5_loading_rate")
}
