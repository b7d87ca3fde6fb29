//! The paper's studies on reduced specimens: the trends, linearity and magnitudes of its tables,
//! with each tolerance and its reason beside it.
//!
//! One test binary of modules, one per file.

#[path = "../common/mod.rs"]
mod common;

mod paper_floors;
mod paper_modulus;
mod paper_mohr_coulomb;
mod paper_strength;
mod paper_submodels;
