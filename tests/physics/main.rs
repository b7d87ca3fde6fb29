//! Physics: the contact law, the step and its numerics against closed forms, lattices, invariants
//! and an independent code (LAMMPS); the specimen, its genesis and its boundaries.
//!
//! One test binary of modules, one per file.

#[path = "../common/mod.rs"]
mod common;

mod analysis;
mod bond_options;
mod bond_rate;
mod boundaries;
mod contact_table;
mod determinism;
mod energy;
mod genesis;
mod instability;
mod law_defaults;
mod law_single_contact;
mod law_submodels;
mod membrane_axial;
mod membrane_servo;
mod oedometer_lammps;
mod parallel_step;
mod specimen_table1;
mod stability;
mod two_disc_dynamics;
mod verlet_skin;
