//! The test stages (SPEC §4): generate → bond → membrane → consolidate → shear. Genesis runs
//! the step pipeline under `run_stage`; a test is a [`TestState`] stepped stage by stage,
//! which an [`Observer`] can checkpoint between any two steps. Each stage ends with a
//! [`StopReason`].

pub mod consolidate;
pub mod genesis;
pub mod observer;
pub mod packings;
pub mod shear;
pub mod stop;
pub mod test;

use crate::error::{Error, Result};
use crate::math::Vec2;
use crate::params::TestKind;
use crate::params::{AxialLinks, LateralParams, Params, THICKNESS};
use crate::specimen::{self, bonds};
use crate::step::law::pairing::{self, PairKinds};
use crate::step::law::{self, viscous};
use crate::step::{StepParams, StepPipeline};
use crate::units::to_kpa;
use crate::world::contacts::{Bond, BondCounts, Contact};
use crate::world::discs::Disc;
use crate::world::membrane::{Chain, Membrane};
use crate::world::walls::WallRole;
use crate::world::{LateralDrive, World};
pub use observer::{Monitor, Observer};
use packings::Packing;
pub use packings::Packings;
use serde::{Deserialize, Serialize};
use std::sync::Arc;
pub use stop::StopReason;
pub use test::{TestCheckpoint, TestRun, TestState};

/// Steps between two equilibrium checks.
pub const CHECK_EVERY: u64 = 100;
/// Stress scale [Pa] that floors the mean contact force in the unbalanced-force ratio, so that
/// a loose, force-free packing reads as balanced (SPEC §1 note).
const REFERENCE_STRESS: f64 = crate::units::KPA;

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

/// The contact properties by pair kind of a test.
fn pair_kinds(params: &Params) -> PairKinds {
    let (membrane_friction, membrane_damping) = match params.boundary.lateral {
        LateralParams::Membrane {
            friction, damping, ..
        } => (friction, damping),
        LateralParams::RigidWalls { .. } => (0.0, 0.0),
    };
    PairKinds {
        grain_friction: params.law.fric,
        membrane_friction,
        membrane_damping,
    }
}

/// Builds the step settings of `params` for a test (generation sets its own grain friction).
pub fn step_params(params: &Params, mean_radius: f64) -> StepParams {
    StepParams {
        law: params.law,
        kinds: pair_kinds(params),
        servo: params.protocol.servo,
        dt_safety: params.numerics.dt_safety,
        fixed_dt: params.numerics.fixed_dt,
        skin: params.numerics.skin_ratio * mean_radius,
        max_overlap_ratio: params.numerics.max_overlap_ratio,
        rotation: true,
        local_damping: params.numerics.local_damping,
    }
}

/// The step settings of a test's stages, after bonding: [`step_params`], with the contacts
/// that form born bonded when the scene asks (`contact.bond.bond_new_contacts`).
pub fn test_step_params(params: &Params, mean_radius: f64) -> StepParams {
    let mut sp = step_params(params, mean_radius);
    sp.law.bond_new_contacts = params.bonding.new_contacts;
    sp
}

/// Runs `step` until `stop` answers (checked every [`CHECK_EVERY`] steps) or `max_steps`; an
/// interrupt request stops it at the next check (genesis is not checkpointed, so a run
/// stopped here starts again).
fn run_stage(
    pipeline: &mut StepPipeline,
    world: &mut World,
    sp: &StepParams,
    max_steps: u64,
    mut each: impl FnMut(&mut World, u64) -> Result<()>,
    mut stop: impl FnMut(&World, u64) -> Option<StopReason>,
) -> Result<(StopReason, u64)> {
    for k in 1..=max_steps {
        each(world, k)?;
        pipeline.step(world, sp)?;
        if k % CHECK_EVERY != 0 {
            continue;
        }
        if observer::interrupt_requested() {
            return Err(Error::Interrupted { step: k });
        }
        if let Some(reason) = stop(world, k) {
            return Ok((reason, k));
        }
    }
    Ok((StopReason::MaxSteps(max_steps), max_steps))
}

/// Generates the specimen in its rigid box and installs the bonds (SPEC §1–2).
pub fn prepare(params: &Params, monitor: &dyn Monitor) -> Result<(World, SpecimenReport)> {
    prepare_shared(params, monitor, None)
}

/// [`prepare`], taking the packing from `shared` when an earlier case made it.
pub fn prepare_shared(
    params: &Params,
    monitor: &dyn Monitor,
    shared: Option<&Packings>,
) -> Result<(World, SpecimenReport)> {
    let start = std::time::Instant::now();
    let packed = match shared {
        Some(cache) => cache.get(params, monitor)?,
        None => Arc::new(pack(params, monitor)?),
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

/// Genesis for a generated specimen, settling for an imported one.
fn pack(params: &Params, monitor: &dyn Monitor) -> Result<Packing> {
    let specimen::Specimen {
        mut world,
        target_radii,
    } = specimen::build(params)?;
    let mean_radius = target_radii.iter().sum::<f64>() / target_radii.len() as f64;
    let mut sp = step_params(params, mean_radius);
    // Genesis packs with the plain law: rolling resistance is the test's, as its friction
    // is, so that the cases of a sub-model study shear one packing.
    sp.law.rolling = None;
    if params.specimen.particles.is_none() {
        let report = genesis::generate(&mut world, target_radii, &mut sp, params, monitor)?;
        Ok(Packing {
            world,
            steps: report.steps,
            stop: report.stop,
            genesis: Some(report),
            stored: false,
        })
    } else {
        let (stop, steps) = settle_imported(&mut world, &mut sp, params, monitor)?;
        Ok(Packing {
            world,
            genesis: None,
            steps,
            stop,
            stored: false,
        })
    }
}

/// An imported particle list keeps its radii: it relaxes in its fixed box, with the grain
/// friction `specimen.relax_friction` (the contact's by default, so that a jammed packing
/// keeps its stress), until the unbalanced-force ratio is under the generation's tolerance.
fn settle_imported(
    world: &mut World,
    sp: &mut StepParams,
    params: &Params,
    monitor: &dyn Monitor,
) -> Result<(StopReason, u64)> {
    sp.kinds.grain_friction = params.specimen.relax_friction;
    pairing::set_friction(world, &sp.kinds);
    let floor = REFERENCE_STRESS * 2.0 * world.discs.mean_grain_radius() * THICKNESS;
    let (tol, max) = (
        params.generation.equilibrium_ratio,
        params.protocol.max_stage_steps,
    );
    run_stage(
        &mut StepPipeline::new(),
        world,
        sp,
        max,
        |_, _| Ok(()),
        |world, k| {
            monitor.progress("specimen", "settling", (k as f64 / max as f64).min(1.0));
            let ratio = world.unbalanced_ratio(floor);
            (ratio < tol).then_some(StopReason::Equilibrium { ratio })
        },
    )
}

/// Puts the membrane on: retires the lateral walls and lays a chain of discs of `radius`
/// just outside each, from platen to platen, spaced at most one diameter apart.
fn attach_membrane(
    world: &mut World,
    params: &Params,
    radius: f64,
    link_stiffness: f64,
    damping: f64,
    axial: Option<AxialLinks>,
) {
    let (bottom, top) = (
        world.walls.get(WallRole::Bottom).face(),
        world.walls.get(WallRole::Top).face(),
    );
    let count = ((top - bottom) / (2.0 * radius)).ceil() as usize + 1;
    let density = params.material.grain_density * params.numerics.density_scaling;
    let mut chains = Vec::with_capacity(2);
    for (role, side) in [(WallRole::Left, -1.0), (WallRole::Right, 1.0)] {
        let wall = world.walls.get_mut(role);
        wall.active = false;
        let x = wall.face() + side * radius;
        let first = world.discs.len();
        let fractions: Vec<f64> = (0..count).map(|k| k as f64 / (count - 1) as f64).collect();
        for &s in &fractions {
            let pos = Vec2::new(x, bottom + s * (top - bottom));
            world.discs.discs.push(Disc::new(pos, radius, density));
        }
        let links = match axial {
            Some(a) => axial_links(&world.discs.discs[first..], &a, damping),
            None => Vec::new(),
        };
        chains.push(Chain {
            side,
            first,
            fractions,
            grain_force: 0.0,
            links,
        });
    }
    let [left, right]: [Chain; 2] = chains.try_into().expect("two chains were built");
    let mass = world.discs.discs[left.first].mass;
    let link_stiffness = axial.map_or(link_stiffness, |a| a.kn.max(a.ks));
    world.membrane = Some(Membrane {
        chains: [left, right],
        radius,
        link_stiffness,
        link_damping: viscous::coefficient(damping, 0.5 * mass, link_stiffness),
        pressure: 0.0,
        links_broken: 0,
        discs_turn: axial.is_some_and(|a| !a.bending),
    });
}

/// The links of a carrying chain of `discs` (bottom to top): bonded contacts of `axial`'s
/// springs, stress-free as laid (their reference is the spacing), with dashpots of the
/// membrane's damping ratio; frictionless once broken.
fn axial_links(discs: &[Disc], axial: &AxialLinks, damping: f64) -> Vec<Contact> {
    discs
        .windows(2)
        .map(|pair| {
            let (a, b) = (&pair[0], &pair[1]);
            let reduced_mass = a.mass * b.mass / (a.mass + b.mass);
            let dashpot = |k: f64| viscous::coefficient(damping, reduced_mass, k);
            Contact {
                bond: Bond::Intact {
                    gap0: (b.pos - a.pos).norm() - a.radius - b.radius,
                    tension: axial.strength,
                    shear: axial.strength,
                    friction: 0.0,
                },
                ..Contact::new(
                    axial.kn,
                    axial.ks,
                    0.0,
                    dashpot(axial.kn),
                    dashpot(axial.ks),
                )
            }
        })
        .collect()
}

/// Bonds the grains to the membrane just laid (`bond_grains`): every grain–membrane pair
/// within the bonding gap, found by a neighbour refresh.
fn tie_membrane(world: &mut World, params: &Params) {
    let mean_radius = world.discs.mean_grain_radius();
    let gap = params.bonding.gap_ratio * mean_radius;
    let sp = test_step_params(params, mean_radius);
    StepPipeline::new().refresh(world, &sp, gap);
    world.bonds.membrane = bonds::tie_membrane(world, &params.law, &params.bonding, gap);
}

/// Duration of the platens' ramp-up \[s\]: `loading_ramp_transits` elastic wave transits of
/// the specimen height, at the bar speed `sqrt(E / ρ)` with `E` the contact modulus (Emod,
/// or kn / t for given stiffnesses) and `ρ` the bulk density of the grains.
pub fn ramp_time(params: &Params, world: &World) -> f64 {
    let modulus = law::bar_modulus(&params.law);
    let density = world.discs.grain_area() / world.enclosed_area()
        * params.material.grain_density
        * params.numerics.density_scaling;
    params.protocol.loading_ramp_transits * world.height() / (modulus / density).sqrt()
}

/// Puts on the test's boundaries (membrane or servo walls, or fixed walls for the oedometer)
/// and the friction of every contact kind; returns the lateral drive.
fn set_boundaries(world: &mut World, confining: f64, params: &Params) -> LateralDrive {
    let lateral = if params.protocol.test == TestKind::Oedometer {
        // Fixed lateral walls, with the scene's wall friction when it gives rigid walls.
        if let LateralParams::RigidWalls { friction } = params.boundary.lateral {
            for role in [WallRole::Left, WallRole::Right] {
                world.walls.get_mut(role).friction = friction;
            }
        }
        LateralDrive::Fixed
    } else {
        match params.boundary.lateral {
            LateralParams::Membrane {
                radius,
                link_stiffness,
                damping,
                axial,
                bond_grains,
                ..
            } => {
                attach_membrane(world, params, radius, link_stiffness, damping, axial);
                if bond_grains {
                    tie_membrane(world, params);
                }
                LateralDrive::Membrane
            }
            LateralParams::RigidWalls { friction } => {
                for role in [WallRole::Left, WallRole::Right] {
                    world.walls.get_mut(role).friction = friction;
                }
                LateralDrive::Servo {
                    target: confining,
                    integral: 0.0,
                }
            }
        }
    };
    for role in [WallRole::Bottom, WallRole::Top] {
        world.walls.get_mut(role).friction = params.boundary.platen_friction;
    }
    if let Some(m) = &mut world.membrane {
        m.pressure = confining;
    }
    // The test's law replaces the generation's on the existing records too: its friction,
    // and the rolling resistance genesis packs without.
    pairing::restamp(world, &params.law, &pair_kinds(params));
    // New bodies: the next step rebuilds the neighbour lists and sets a new time step.
    world.verlet.disc_ref.clear();
    world.clock.dt = 0.0;
    lateral
}

/// Runs one test on a copy of the bonded specimen: consolidation to `confining` \[Pa\], then
/// shearing to the final strain, with `observer` told of each record.
pub fn run_test(
    world: World,
    confining: f64,
    params: &Params,
    observer: &dyn Observer,
) -> Result<TestRun> {
    TestState::start(world, confining, params, observer)?.run(params, observer)
}
