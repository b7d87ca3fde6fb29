//! Robustness: bad input gets a clear error that names the file and the field, the documented
//! scene fields parse as documented, and the suite catches a broken law.
//!
//! One test binary of modules, one per file.

#[path = "../common/mod.rs"]
mod common;

mod bad_input;
mod docs_scene;
mod mutation;
mod presets;
mod scene_errors;
