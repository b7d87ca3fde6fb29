//! The bonded specimen (SPEC §1–2): a packing ([`super::packing`]), shared through
//! [`Packings`] when a case made it before, then the bonds installed, and the report of both.

use super::genesis;
use super::observer::Observer;
use super::packing::pack;
use super::packings::Packings;
use super::settings::step_params;
use super::stop::StopReason;
use crate::error::Result;
use crate::params::Params;
use crate::specimen::bonds;
use crate::step::StepPipeline;
use crate::units::to_kpa;
use crate::world::World;
use crate::world::contacts::BondCounts;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// What generation and bonding produced (SPEC §1–2: porosity, coordination, stress, bonds).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpecimenReport {
    /// Grains.
    pub particles: usize,
    /// Smallest and largest grain radius \[m\].
    pub radius_range_m: [f64; 2],
    /// Porosity in the box when the bonds were installed.
    pub porosity: f64,
    /// Mechanical coordination when the bonds were installed (force-carrying contacts per
    /// grain, floaters excluded).
    pub coordination: f64,
    /// Mean stress when the bonds were installed \[kPa\] (Love's formula over the contacts).
    pub stress_kpa: f64,
    /// Steps of the generation stage.
    pub steps: u64,
    /// Wall time of the generation stage \[s\].
    pub seconds: f64,
    /// How the generation stage's last equilibrium ended.
    pub stop: StopReason,
    /// Material genesis, for a generated specimen (`None` for an imported particle list).
    pub genesis: Option<genesis::GenesisReport>,
    /// The packing was read from a packing store (`--packings`), made by an earlier run:
    /// `genesis` and `steps` are that run's, `seconds` this one's.
    #[serde(default)]
    pub stored: bool,
    /// Bonds installed (their count, and how many span a gap).
    pub bonds: BondCounts,
    /// Grain pairs within the bonding gap per grain (the bond candidates `N_c`, twice over
    /// the grains).
    pub coordination_at_bonding: f64,
}

/// Generates the specimen in its rigid box and installs the bonds (SPEC §1–2).
pub fn prepare(params: &Params, observer: &dyn Observer) -> Result<(World, SpecimenReport)> {
    prepare_shared(params, observer, None)
}

/// [`prepare`], taking the packing from `shared` when an earlier case made it (or continuing
/// the genesis a checkpoint left there: [`Packings::resume_from`]).
pub fn prepare_shared(
    params: &Params,
    observer: &dyn Observer,
    shared: Option<&Packings>,
) -> Result<(World, SpecimenReport)> {
    let start = std::time::Instant::now();
    let packed = match shared {
        Some(cache) => cache.get(params, observer)?,
        None => Arc::new(pack(params, observer, None)?),
    };
    let mut world = packed.world.clone();
    let (porosity, coordination) = (world.porosity(), genesis::mechanical_coordination(&world));
    let stress_kpa = to_kpa(genesis::mean_stress(&world));
    let mean_radius = world.discs.mean_grain_radius();
    let gap = params.bonding.gap_ratio * mean_radius;
    StepPipeline::new().refresh(&mut world, &step_params(params, mean_radius), gap);
    let counts = bonds::install(&mut world, &params.law, &params.bonding, gap);
    let (r_min, r_max) = world
        .discs
        .grains()
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), d| {
            (a.min(d.radius), b.max(d.radius))
        });
    let report = SpecimenReport {
        particles: world.discs.grains,
        radius_range_m: [r_min, r_max],
        porosity,
        coordination,
        stress_kpa,
        steps: packed.steps,
        seconds: start.elapsed().as_secs_f64(),
        stop: packed.stop,
        genesis: packed.genesis.clone(),
        stored: packed.stored,
        bonds: counts,
        coordination_at_bonding: 2.0 * counts.contacts_at_bonding as f64
            / world.discs.grains as f64,
    };
    Ok((world, report))
}
