//! # loess-dem
//!
//! 2D discrete element method for bonded granular soils: the linear contact bond model with a
//! *bond rate* (the fraction of contacts that are bonded) of Qi, Liu, Wang & Hu, *Materials*
//! 2025, 18, 1726 (doi 10.3390/ma18081726), run as PFC-style biaxial tests. The same source
//! builds the model in 3D (the package `loess-dem3d`, the feature `dim3`: spheres, true
//! triaxial tests); [`math`] holds what differs (docs/dimensions.md).
//!
//! Data flow, one module each:
//!
//! ```text
//! scene (RON) ─validate─▶ params ─specimen─▶ world ─protocol─▶ step loop ─▶ records ─▶ analysis ─▶ output
//!                                                    │  neighbours (Rapier BVH as a Verlet list)
//!                                                    │  contact law (geometry → law → forces)
//!                                                    │  membrane pressure, servos
//!                                                    └  integrate (central differences, local damping)
//! ```
//!
//! Around it: [`sweep`] runs a study's cases, [`job::simulate`] a scene in memory, and
//! [`calibrate`] fits a scene's parameters to lab curves with it.
//!
//! The modules stand on floors, top to bottom; each imports only from the floors below it,
//! and no two import each other:
//!
//! ```text
//! paper, calibrate   the paper's studies beside its tables; fits to lab curves
//! cluster            a study's cases as a Slurm job array, followed to the table
//! sweep              a study's cases, sharded, resumed, merged
//! job                one scene: specimen, tests in parallel, summary; checkpoints, resume
//! scene              the RON scene, its validation into params, overrides, estimates
//! output             output folders and their file names, CSV and JSON, figures, ParaView
//! report             what a job reports: summary.json
//! protocol           the stages and their one executor: packing, bonding, boundaries,
//!                    consolidation, shearing
//! analysis           curves, strength and modulus, Mohr–Coulomb, degradation laws
//! records            stress and strain records of a test
//! specimen           size distribution, placement, porosity, bond installation
//! step               one time step: neighbours, contact law, servos, integration
//! world              bodies and contacts, in plain sets
//! params             checked parameters in SI units
//! store, tables      header-checked state files; the CSV reader and the paper's tables
//! error, math, units
//! ```
#![warn(missing_docs)]
// The 3D build's docs name modules its port has not reached yet (docs/dimensions.md).
#![cfg_attr(feature = "dim3", allow(rustdoc::broken_intra_doc_links))]

pub mod analysis;
pub mod calibrate;
pub mod cluster;
pub mod error;
pub mod job;
pub mod math;
pub mod output;
pub mod paper;
pub mod params;
pub mod protocol;
pub mod records;
pub mod report;
pub mod scene;
pub mod specimen;
pub mod step;
pub mod store;
pub mod sweep;
pub mod tables;
pub mod units;
pub mod world;

pub use error::{Error, Result};
