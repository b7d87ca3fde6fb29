//! Studies on a real Slurm: `tests/slurm/start.sh` starts a one-node Slurm of this machine
//! (installing `slurm-wlm` and `munge` if they are missing), then
//!
//! ```sh
//! export SLURM_CONF=/tmp/loess-dem-slurm/slurm.conf
//! cargo test --release --locked --test slurm -- --ignored
//! ```
//!
//! Without a Slurm the tests are ignored, so that `cargo test` runs anywhere; `.ci/run`
//! starts one and runs them.

#[path = "../common/mod.rs"]
mod common;

mod calibrate;
mod sweep;
