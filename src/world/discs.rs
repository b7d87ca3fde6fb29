//! The disc set: grains first, then membrane discs, in one flat array indexed by disc number
//! (discs are never removed mid-run).

use crate::math::{self, AngVector, DIM, Vector};
use serde::{Deserialize, Serialize};

/// State of one disc of unit thickness (SPEC §1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Disc {
    /// Centre \[m\].
    pub pos: Vector,
    /// Velocity [m/s].
    pub vel: Vector,
    /// Rotation \[rad\]: the angle in 2D, the integrated spin vector in 3D.
    pub angle: AngVector,
    /// Angular velocity [rad/s].
    pub omega: AngVector,
    /// Radius \[m\].
    pub radius: f64,
    /// Inertial mass \[kg\] (after density scaling).
    pub mass: f64,
    /// Moment of inertia `m R² / 2` (a disc; `2 m R² / 5` for a sphere) [kg m²] (after
    /// density scaling).
    pub inertia: f64,
}

impl Disc {
    /// A disc at rest with mass `ρ π R² t` (a sphere's `ρ 4/3 π R³` in 3D).
    pub fn new(pos: Vector, radius: f64, density: f64) -> Self {
        let mass = math::grain_mass(density, radius);
        Disc {
            pos,
            vel: Vector::zeros(),
            angle: nalgebra::zero(),
            omega: nalgebra::zero(),
            radius,
            mass,
            inertia: math::INERTIA_FACTOR * mass * radius * radius,
        }
    }
}

/// All discs: `[0, grains)` are specimen grains, the rest belong to the membrane.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct DiscSet {
    /// The discs, grains first.
    pub discs: Vec<Disc>,
    /// Number of grains at the front of `discs`.
    pub grains: usize,
}

impl DiscSet {
    /// A set of grains only.
    pub fn from_grains(discs: Vec<Disc>) -> Self {
        let grains = discs.len();
        DiscSet { discs, grains }
    }

    /// Grains of radius `radius` touching on a square (in 3D cubic) grid of spacing `2R`,
    /// `per_side` along each axis, their box's corner at `corner`: the regular packing of
    /// lattice checks, numbered with x fastest.
    pub fn lattice(per_side: usize, radius: f64, density: f64, corner: Vector) -> Self {
        let grains = (0..per_side.pow(DIM as u32))
            .map(|k| {
                let mut pos = corner;
                let mut rest = k;
                for axis in 0..DIM {
                    pos[axis] += (2 * (rest % per_side) + 1) as f64 * radius;
                    rest /= per_side;
                }
                Disc::new(pos, radius, density)
            })
            .collect();
        DiscSet::from_grains(grains)
    }

    /// Number of discs, membrane included.
    pub fn len(&self) -> usize {
        self.discs.len()
    }

    /// Whether there are no discs.
    pub fn is_empty(&self) -> bool {
        self.discs.is_empty()
    }

    /// Whether disc `i` is a grain (not a membrane disc).
    #[inline]
    pub fn is_grain(&self, i: usize) -> bool {
        i < self.grains
    }

    /// The grains.
    pub fn grains(&self) -> &[Disc] {
        &self.discs[..self.grains]
    }

    /// Mean grain radius \[m\].
    pub fn mean_grain_radius(&self) -> f64 {
        self.grains().iter().map(|d| d.radius).sum::<f64>() / self.grains.max(1) as f64
    }

    /// Total grain volume \[m³\] (in 2D the discs' area times their unit thickness).
    pub fn grain_volume(&self) -> f64 {
        self.grains()
            .iter()
            .map(|d| math::grain_volume(d.radius))
            .sum()
    }
}
