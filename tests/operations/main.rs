//! Operations: checkpoints and resume, sweeps, calibration, figures and ParaView frames.
//!
//! One test binary of modules, one per file.

#[path = "../common/mod.rs"]
mod common;

mod calibrate;
mod checkpoint;
mod plot;
mod sweep;
mod vtk;
