//! A test's boundaries (SPEC §4 step 2): the membrane's chains (with their axial links and the
//! grains bonded to them when asked) or servo walls, or fixed walls for the oedometer; the
//! platens' friction; and the test's contact law on every record.

use super::settings::pair_kinds;
#[cfg(feature = "dim2")]
use super::settings::test_step_params;
use crate::math::Vector;
use crate::params::{LateralParams, Params, TestKind};
use crate::step::law::{pairing, viscous};
use crate::world::discs::Disc;
use crate::world::membrane::Membrane;
use crate::world::walls::WallRole;
use crate::world::{LateralDrive, World};
#[cfg(feature = "dim2")]
use {
    crate::params::AxialLinks,
    crate::specimen::bonds,
    crate::step::StepPipeline,
    crate::world::contacts::{Bond, Contact},
    crate::world::membrane::Chain,
};

/// Puts on the test's boundaries (membrane or servo walls, or fixed walls for the oedometer)
/// and the friction of every contact kind; returns the lateral drive.
pub fn set_boundaries(world: &mut World, confining: f64, params: &Params) -> LateralDrive {
    let lateral = if params.protocol.test == TestKind::Oedometer {
        // Fixed lateral walls, with the scene's wall friction when it gives rigid walls.
        if let LateralParams::RigidWalls { friction } = params.boundary.lateral {
            for wall in world.walls.lateral_mut() {
                wall.friction = friction;
            }
        }
        LateralDrive::Fixed
    } else {
        match params.boundary.lateral {
            #[cfg(feature = "dim3")]
            LateralParams::Membrane {
                radius,
                link_stiffness,
                damping,
                ..
            } => {
                attach_shell(world, params, radius, link_stiffness, damping);
                LateralDrive::Membrane
            }
            #[cfg(feature = "dim2")]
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
                for wall in world.walls.lateral_mut() {
                    wall.friction = friction;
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

#[cfg(feature = "dim2")]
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
            let pos = Vector::new(x, bottom + s * (top - bottom));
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

#[cfg(feature = "dim3")]
/// Puts the shell on (docs/dimensions.md): retires the cylinder's tube and lays rings of
/// spheres of `radius` just outside it, from platen to platen, spaced at most one diameter
/// apart around and up.
fn attach_shell(
    world: &mut World,
    params: &Params,
    radius: f64,
    link_stiffness: f64,
    damping: f64,
) {
    let (bottom, top) = (
        world.walls.get(WallRole::Bottom).face(),
        world.walls.get(WallRole::Top).face(),
    );
    let tube = world.walls.get_mut(WallRole::Side);
    tube.active = false;
    let (axis, centre_radius) = (tube.centre, tube.face() + radius);
    let around = (std::f64::consts::TAU * centre_radius / (2.0 * radius)).ceil() as usize;
    let rings = ((top - bottom) / (2.0 * radius)).ceil() as usize + 1;
    let fractions: Vec<f64> = (0..rings).map(|j| j as f64 / (rings - 1) as f64).collect();
    let density = params.material.grain_density * params.numerics.density_scaling;
    let mass = Disc::new(axis, radius, density).mass;
    let dashpot = viscous::coefficient(damping, 0.5 * mass, link_stiffness);
    let first = world.discs.len();
    let shell = Membrane::new(
        first,
        around,
        fractions,
        axis,
        radius,
        link_stiffness,
        dashpot,
    );
    for &s in &shell.fractions {
        for &u in &shell.directions {
            let pos = axis + u * centre_radius;
            let pos = Vector::new(pos.x, bottom + s * (top - bottom), pos.z);
            world.discs.discs.push(Disc::new(pos, radius, density));
        }
    }
    world.membrane = Some(shell);
}

#[cfg(feature = "dim2")]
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

#[cfg(feature = "dim2")]
/// Bonds the grains to the membrane just laid (`bond_grains`): every grain–membrane pair
/// within the bonding gap, found by a neighbour refresh.
fn tie_membrane(world: &mut World, params: &Params) {
    let mean_radius = world.discs.mean_grain_radius();
    let gap = params.bonding.gap_ratio * mean_radius;
    let sp = test_step_params(params, mean_radius);
    StepPipeline::new().refresh(world, &sp, gap);
    world.bonds.membrane = bonds::tie_membrane(world, &params.law, &params.bonding, gap);
}
