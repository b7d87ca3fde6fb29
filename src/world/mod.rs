//! The simulation state: everything that changes during a run, in plain serde structs.
//!
//! Nothing that matters lives only in Rapier's sets: the broad phase is scratch of the step
//! pipeline and is rebuilt from this state, so a serialised `World` continues bit for bit.

pub mod contacts;
pub mod discs;
#[cfg(feature = "dim2")]
pub mod membrane;
/// The 3D membrane: a shell of spheres, in place of the 2D chains.
#[cfg(feature = "dim3")]
#[path = "shell.rs"]
pub mod membrane;
pub mod walls;

use crate::math::{AngVector, Tangential, Vector};
#[cfg(feature = "dim2")]
use crate::params::THICKNESS;
use contacts::{BondCounts, Contact, ContactTable, DiscId, WallId};
use discs::DiscSet;
use membrane::Membrane;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use walls::{WallRole, WallSet};

/// Force and torque accumulated on one disc during a step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Wrench {
    /// Force \[N\].
    pub force: Vector,
    /// Torque [N m].
    pub torque: AngVector,
}

/// Simulated time.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    /// Steps taken.
    pub step: u64,
    /// Time \[s\].
    pub time: f64,
    /// Current time step \[s\].
    pub dt: f64,
}

/// How the platens move.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum PlatenDrive {
    /// At rest.
    Fixed,
    /// Toward the centre at a prescribed speed [m/s]; with `top_only` the bottom one stays.
    Velocity {
        /// Speed of each moving platen [m/s].
        speed: f64,
        /// Only the top platen moves (oedometer).
        top_only: bool,
    },
    /// Stress servo to a target axial stress \[Pa\].
    Servo {
        /// Target stress \[Pa\].
        target: f64,
    },
}

/// How the lateral boundary is driven.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum LateralDrive {
    /// Rigid walls at rest.
    Fixed,
    /// Rigid walls under a proportional–integral stress servo.
    Servo {
        /// Target stress \[Pa\].
        target: f64,
        /// The servo's integral: the sum of the stress errors over the steps, divided by the
        /// integral time in steps \[Pa\].
        integral: f64,
    },
    /// The membrane, loaded by its own pressure.
    Membrane,
}

/// The boundary conditions in force.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Control {
    /// Platens.
    pub platens: PlatenDrive,
    /// Lateral boundary.
    pub lateral: LateralDrive,
}

/// Positions at the last neighbour refresh, for the Verlet skin test.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct VerletState {
    /// Disc centres at the last refresh.
    pub disc_ref: Vec<Vector>,
    /// Disc radii at the last refresh.
    pub radius_ref: Vec<f64>,
    /// Wall centres at the last refresh.
    pub wall_ref: Vec<Vector>,
    /// Largest disc displacement since the last refresh \[m\].
    pub max_disc_move: f64,
    /// Largest radius growth since the last refresh \[m\] (generation only).
    pub max_growth: f64,
    /// Number of refreshes so far.
    pub refreshes: u64,
}

/// The whole simulation state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct World {
    /// Grains and membrane discs.
    pub discs: DiscSet,
    /// Rigid walls.
    pub walls: WallSet,
    /// The membrane, when on: two chains of discs in 2D, a shell of spheres in 3D.
    pub membrane: Option<Membrane>,
    /// Disc–disc neighbour pairs, sorted by `(i, j)`.
    pub contacts: ContactTable<DiscId>,
    /// Wall–disc neighbour pairs, sorted by `(wall, disc)`.
    pub wall_contacts: ContactTable<WallId>,
    /// Bond bookkeeping.
    pub bonds: BondCounts,
    /// Per-disc force accumulators, cleared at the start of every step.
    pub forces: Vec<Wrench>,
    /// Time.
    pub clock: Clock,
    /// Boundary conditions.
    pub control: Control,
    /// Verlet list reference state.
    pub verlet: VerletState,
    /// The run's random stream.
    pub rng: ChaCha8Rng,
}

impl World {
    /// A world at rest of these discs and walls, with fixed boundaries and a seeded stream.
    pub fn new(discs: DiscSet, walls: WallSet, rng: ChaCha8Rng) -> Self {
        World {
            discs,
            walls,
            membrane: None,
            contacts: ContactTable::default(),
            wall_contacts: ContactTable::default(),
            bonds: BondCounts::default(),
            forces: Vec::new(),
            clock: Clock::default(),
            control: Control {
                platens: PlatenDrive::Fixed,
                lateral: LateralDrive::Fixed,
            },
            verlet: VerletState::default(),
            rng,
        }
    }

    /// Whether the contact tables name only bodies the world has: what the disc–disc pass
    /// relies on to read the discs unchecked. An error names the first table that does not,
    /// e.g. one read from a damaged file.
    pub fn check_tables(&self) -> std::result::Result<(), String> {
        let (discs, walls) = (self.discs.len(), self.walls.walls.len());
        let beyond = |table: &str, kind: &str, bound: usize, n: usize| {
            Err(format!(
                "the {table} table names {kind} {}, beyond the world's {kind} count {n}",
                bound - 1
            ))
        };
        let (pairs, walled) = (&self.contacts, &self.wall_contacts);
        if pairs.disc_bound() > discs {
            return beyond("disc–disc contact", "disc", pairs.disc_bound(), discs);
        }
        if walled.disc_bound() > discs {
            return beyond("wall contact", "disc", walled.disc_bound(), discs);
        }
        if walled.first_bound() > walls {
            return beyond("wall contact", "wall", walled.first_bound(), walls);
        }
        Ok(())
    }

    /// Height between the platen faces \[m\].
    pub fn height(&self) -> f64 {
        self.between(WallRole::Bottom, WallRole::Top)
    }

    /// The distance between the inner faces of two walls \[m\].
    fn between(&self, low: WallRole, high: WallRole) -> f64 {
        self.walls.get(high).face() - self.walls.get(low).face()
    }

    /// Width of the specimen along x \[m\]: between the membrane's inner surfaces (mean over
    /// each chain) or between the lateral wall faces; a cylinder's mean diameter.
    pub fn width(&self) -> f64 {
        #[cfg(feature = "dim3")]
        return match self.cylinder_radius() {
            Some(r) => 2.0 * r,
            None => self.between(WallRole::Left, WallRole::Right),
        };
        #[cfg(feature = "dim2")]
        match &self.membrane {
            Some(m) => {
                let mean_x = |c: &membrane::Chain| {
                    let d = &self.discs.discs[c.discs()];
                    d.iter().map(|d| d.pos.x).sum::<f64>() / d.len() as f64
                };
                mean_x(&m.chains[1]) - mean_x(&m.chains[0]) - 2.0 * m.radius
            }
            None => self.between(WallRole::Left, WallRole::Right),
        }
    }

    /// Depth of the specimen along z \[m\], between the front and back wall faces (3D); a
    /// cylinder's mean diameter.
    #[cfg(feature = "dim3")]
    pub fn depth(&self) -> f64 {
        match self.cylinder_radius() {
            Some(r) => 2.0 * r,
            None => self.between(WallRole::Front, WallRole::Back),
        }
    }

    /// A cylinder's mean radius \[m\]: of the shell's inner surface, or the tube's (3D);
    /// `None` for a box.
    #[cfg(feature = "dim3")]
    pub fn cylinder_radius(&self) -> Option<f64> {
        match &self.membrane {
            Some(m) => Some(m.mean_inner_radius(&self.discs.discs)),
            None => self.walls.tube().map(|t| t.face()),
        }
    }

    /// The area \[m²\] a wall's stress acts on: the specimen's section across the wall's
    /// axis (in 2D a length times the discs' thickness); for a cylinder the mean section
    /// under a platen and the side's area.
    pub fn face_area(&self, role: WallRole) -> f64 {
        #[cfg(feature = "dim3")]
        if let Some(r) = self.cylinder_radius() {
            let height = self.height();
            return match role {
                WallRole::Bottom | WallRole::Top => self.enclosed_volume() / height,
                _ => std::f64::consts::TAU * r * height,
            };
        }
        #[cfg(feature = "dim2")]
        let across = match role.axis() {
            Some((1, _)) => self.width(),
            _ => self.height(),
        } * THICKNESS;
        #[cfg(feature = "dim3")]
        let across = match role.axis() {
            Some((0, _)) => self.height() * self.depth(),
            Some((1, _)) => self.width() * self.depth(),
            _ => self.width() * self.height(),
        };
        across
    }

    #[cfg(feature = "dim2")]
    /// Area enclosed by the boundary \[m²\]: the membrane polygon (shoelace over the chains'
    /// inner surfaces) or the wall box.
    pub fn enclosed_area(&self) -> f64 {
        let Some(m) = &self.membrane else {
            return self.width() * self.height();
        };
        let inner = |c: &membrane::Chain, k: usize| {
            let p = self.discs.discs[k].pos;
            Vector::new(p.x - c.side * m.radius, p.y)
        };
        let [left, right] = &m.chains;
        let ring: Vec<Vector> = left
            .discs()
            .map(|k| inner(left, k))
            .chain(right.discs().rev().map(|k| inner(right, k)))
            .collect();
        let twice: f64 = (0..ring.len())
            .map(|k| crate::math::cross(ring[k], ring[(k + 1) % ring.len()]))
            .sum();
        0.5 * twice.abs()
    }

    /// The stress of two walls facing each other \[Pa\]: their mean normal force over the
    /// specimen's section across them.
    pub fn pair_stress(&self, pair: [WallRole; 2]) -> f64 {
        self.pair_force(pair) / self.face_area(pair[0])
    }

    /// The mean normal force of two walls facing each other \[N\].
    pub fn pair_force(&self, [a, b]: [WallRole; 2]) -> f64 {
        0.5 * (self.walls.get(a).normal_force() + self.walls.get(b).normal_force())
    }

    /// Axial stress σ1 \[Pa\]: mean platen reaction over the current width (SPEC §4).
    pub fn axial_stress(&self) -> f64 {
        self.pair_stress(WallRole::PLATENS)
    }

    /// The axial stress on one platen \[Pa\]: its reaction over the current width (with
    /// frictional lateral walls the top and bottom ones differ).
    pub fn platen_stress(&self, role: WallRole) -> f64 {
        self.walls.get(role).normal_force() / self.face_area(role)
    }

    /// Lateral stress σ3 measured on the boundary \[Pa\]: the grains' push on the membrane
    /// (in 2D the mean of both chains over the current height, in 3D the shell's over its
    /// side's area); a tube's load over its area; or the mean of the lateral wall pairs'
    /// stresses ([`Self::pair_stress`]: one pair in 2D, two in 3D).
    pub fn lateral_stress(&self) -> f64 {
        #[cfg(feature = "dim2")]
        if let Some(m) = &self.membrane {
            let f = 0.5 * (m.chains[0].grain_force + m.chains[1].grain_force);
            return f / (self.height() * THICKNESS);
        }
        #[cfg(feature = "dim3")]
        if let Some(m) = &self.membrane {
            return m.grain_force / self.face_area(WallRole::Side);
        }
        #[cfg(feature = "dim3")]
        if let Some(t) = self.walls.tube() {
            return t.normal_force() / self.face_area(WallRole::Side);
        }
        let pairs = WallRole::LATERAL_PAIRS;
        pairs.iter().map(|&p| self.pair_stress(p)).sum::<f64>() / pairs.len() as f64
    }

    /// Whether a contact record carried force in the last step.
    fn carries_force(c: &Contact) -> bool {
        c.force_n != 0.0 || c.force_s != nalgebra::zero::<crate::math::Tangent>()
    }

    /// Grain–grain contacts that carried force in the last step or hold a bond (a bond
    /// installed stress-free is a contact before it carries anything).
    pub fn grain_contacts(&self) -> usize {
        self.contacts
            .iter()
            .filter(|(p, c)| {
                self.discs.is_grain(p.j.index()) && (Self::carries_force(c) || c.is_bonded())
            })
            .count()
    }

    /// Unbalanced-force ratio of the last step: mean unbalanced grain force over mean normal
    /// contact force, the latter floored at `floor` \[N\] so that a force-free loose packing
    /// reads as balanced. Computed from the force buffer and the contact records on demand.
    pub fn unbalanced_ratio(&self, floor: f64) -> f64 {
        let grains = self.discs.grains.min(self.forces.len());
        let unbalanced: f64 = self.forces[..grains].iter().map(|w| w.force.norm()).sum();
        let (sum, count) = self
            .contacts
            .contacts()
            .iter()
            .chain(self.wall_contacts.contacts())
            .filter(|c| Self::carries_force(c))
            .fold((0.0, 0usize), |(s, n), c| (s + c.force_n.abs(), n + 1));
        let mean_contact = if count > 0 { sum / count as f64 } else { 0.0 };
        unbalanced / grains.max(1) as f64 / mean_contact.max(floor)
    }

    /// Kinetic energy of all discs \[J\], translation and rotation, at the current velocities.
    pub fn kinetic_energy(&self) -> f64 {
        self.discs
            .discs
            .iter()
            .map(|d| 0.5 * (d.mass * d.vel.norm_squared() + d.inertia * d.omega.squared()))
            .sum()
    }

    /// Volume enclosed by the boundary \[m³\]: in 2D [`Self::enclosed_area`] times the unit
    /// thickness; in 3D the shell's (its `enclosed_volume`), the tube's or the wall
    /// box's.
    pub fn enclosed_volume(&self) -> f64 {
        #[cfg(feature = "dim2")]
        return self.enclosed_area() * THICKNESS;
        #[cfg(feature = "dim3")]
        {
            let (bottom, top) = (
                self.walls.get(WallRole::Bottom),
                self.walls.get(WallRole::Top),
            );
            if let Some(m) = &self.membrane {
                return m.enclosed_volume(&self.discs.discs, bottom.face(), top.face());
            }
            if let Some(t) = self.walls.tube() {
                let r = t.face();
                return std::f64::consts::PI * r * r * self.height();
            }
            self.width() * self.height() * self.depth()
        }
    }

    /// Grain porosity inside the boundary.
    pub fn porosity(&self) -> f64 {
        1.0 - self.discs.grain_volume() / self.enclosed_volume()
    }
}
