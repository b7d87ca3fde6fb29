//! The flexible membrane in 3D: a shell of spheres around the cylinder, in rings from platen
//! to platen (docs/dimensions.md, "The membrane").
//!
//! The shell is the 2D prescribed chain turned about the axis. Every sphere keeps its angle
//! about the axis and its fraction of the height between the platens, and moves only along
//! its radius. It is loaded by σ3 over its tributary area, taken from the shell's
//! triangulation: Eq. 14 in 3D. Soft links to its four neighbours hold the radii of
//! neighbouring spheres together, so that a grain cannot push one sphere out into a pocket
//! that traps it. The links act on differences of radius alone: they sum to nothing over the
//! shell and leave the mean pressure σ3. Like a latex membrane in the lab, the shell carries
//! no load of its own.

use crate::math::Vector;
use crate::world::discs::Disc;
use serde::{Deserialize, Serialize};

/// Links of a shell sphere: to its neighbours around the ring and up the column.
pub const LINKS: f64 = 4.0;

/// About how many spheres the shell of a cylinder `width` across and `height` high has,
/// spheres of `radius` (for the run's estimate).
pub fn count(width: f64, height: f64, radius: f64) -> f64 {
    let around = std::f64::consts::PI * (width + 2.0 * radius) / (2.0 * radius) + 1.0;
    (height / (2.0 * radius) + 2.0) * around
}

/// The shell: rings of equal spheres, numbered ring by ring from the bottom, each ring
/// counterclockwise seen from above.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Membrane {
    /// Index of its first sphere in the disc set.
    pub first: usize,
    /// Spheres in a ring.
    pub around: usize,
    /// Fraction of the height between the platen faces at which each ring sits, bottom to
    /// top.
    pub fractions: Vec<f64>,
    /// A point of the cylinder's axis (its height is not read) \[m\].
    pub axis: Vector,
    /// Sphere radius \[m\].
    pub radius: f64,
    /// Stiffness of the links between neighbours [N/m].
    pub link_stiffness: f64,
    /// Dashpot coefficient of the links [N s/m]; internal to the shell, so it damps the
    /// shell's own waves without biasing the pressure it passes on.
    pub link_damping: f64,
    /// Confining pressure σ3 applied by Eq. 14 \[Pa\].
    pub pressure: f64,
    /// Radial force the grains press on the shell with in the last step, summed \[N\].
    pub grain_force: f64,
    /// The outward unit vector of each column, along which its spheres move.
    pub directions: Vec<Vector>,
}

impl Membrane {
    /// A shell of `around` columns and rings at `fractions` of the height, from sphere
    /// `first` on, about the axis through `axis`, unloaded.
    pub fn new(
        first: usize,
        around: usize,
        fractions: Vec<f64>,
        axis: Vector,
        radius: f64,
        link_stiffness: f64,
        link_damping: f64,
    ) -> Self {
        let directions = (0..around)
            .map(|k| {
                let theta = std::f64::consts::TAU * k as f64 / around as f64;
                Vector::new(theta.cos(), 0.0, theta.sin())
            })
            .collect();
        Membrane {
            first,
            around,
            fractions,
            axis,
            radius,
            link_stiffness,
            link_damping,
            pressure: 0.0,
            grain_force: 0.0,
            directions,
        }
    }

    /// Sphere indices of the shell.
    pub fn spheres(&self) -> std::ops::Range<usize> {
        self.first..self.first + self.around * self.fractions.len()
    }

    /// Index of sphere `k` (taken around the ring, modulo its count) of ring `ring`.
    pub fn at(&self, ring: usize, k: usize) -> usize {
        self.first + ring * self.around + k % self.around
    }

    /// The outward unit vector along which the spheres of column `k` (modulo the count)
    /// move.
    pub fn direction(&self, k: usize) -> Vector {
        self.directions[k % self.around]
    }

    /// A sphere's centre distance from the axis \[m\], along its column's direction.
    pub fn radius_of(&self, disc: &Disc, k: usize) -> f64 {
        (disc.pos - self.axis).dot(&self.direction(k))
    }

    /// The triangles of the shell, two per quad between neighbouring rings and columns,
    /// each `[a, b, c]` ordered so that `(b − a) × (c − a)` points into the specimen.
    pub fn triangles(&self) -> impl Iterator<Item = [usize; 3]> + '_ {
        let quads =
            (0..self.fractions.len() - 1).flat_map(|j| (0..self.around).map(move |k| (j, k)));
        quads.flat_map(|(j, k)| {
            let (a, b) = (self.at(j, k), self.at(j, k + 1));
            let (c, d) = (self.at(j + 1, k + 1), self.at(j + 1, k));
            [[a, b, c], [a, c, d]]
        })
    }

    /// Sphere `i`'s point of the inner surface, the specimen's side: its centre moved in by
    /// its radius \[m\].
    pub fn inner(&self, discs: &[Disc], i: usize) -> Vector {
        discs[i].pos - self.direction(i - self.first) * self.radius
    }

    /// Mean distance of the shell's inner surface from the axis \[m\].
    pub fn mean_inner_radius(&self, discs: &[Disc]) -> f64 {
        let sum: f64 = self
            .spheres()
            .map(|i| self.radius_of(&discs[i], i - self.first))
            .sum();
        sum / self.spheres().len() as f64 - self.radius
    }

    /// Volume inside the shell's inner surface between the platen faces `bottom` and `top`
    /// \[m³\]: the polyhedron of the sphere centres, each moved in by its radius, by the
    /// divergence theorem, `V = ⅓ ∮ x · n dA`, with `x` from the axis at the bottom face. The
    /// bottom cap adds nothing (`x · n = 0` on it); the top cap adds `⅓ H A_top`.
    pub fn enclosed_volume(&self, discs: &[Disc], bottom: f64, top: f64) -> f64 {
        let origin = Vector::new(self.axis.x, bottom, self.axis.z);
        let inner = |i: usize| self.inner(discs, i) - origin;
        // The lateral triangles point inward: −x · (b − a) × (c − a) / 2 is x · n dA.
        let lateral: f64 = self
            .triangles()
            .map(|[a, b, c]| {
                let (pa, pb, pc) = (inner(a), inner(b), inner(c));
                -(pa + pb + pc).dot(&(pb - pa).cross(&(pc - pa))) / 6.0
            })
            .sum();
        let last = self.fractions.len() - 1;
        let ring: Vec<Vector> = (0..self.around).map(|k| inner(self.at(last, k))).collect();
        let cap: f64 = (0..self.around)
            .map(|k| {
                let (p, q) = (ring[k], ring[(k + 1) % self.around]);
                0.5 * (p.x * q.z - p.z * q.x)
            })
            .sum();
        (lateral + (top - bottom) * cap) / 3.0
    }
}
