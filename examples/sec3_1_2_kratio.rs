//! Paper study `sec3_1_2_kratio` (SPEC §6): see `loess_dem::paper`.
//! `cargo run --release --example sec3_1_2_kratio [-- --quick]`

fn main() -> std::process::ExitCode {
    loess_dem::paper::example::main("sec3_1_2_kratio")
}
