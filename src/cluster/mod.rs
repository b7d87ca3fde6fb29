//! Studies on a Slurm cluster: a sweep's cases as a job array ([`sweep`]), written as batch
//! scripts ([`script`]) and followed with Slurm's own commands ([`slurm`]), as the
//! [`Slurm`] settings ask.

pub mod script;
pub mod settings;
pub mod slurm;
pub mod sweep;

pub use settings::Slurm;
