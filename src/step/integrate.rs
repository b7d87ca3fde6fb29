//! Explicit central-difference integration with PFC local damping (SPEC §5).

use super::{CHUNK, worth_splitting};
use crate::math::{Tangential, Vector};
use crate::world::discs::Disc;
use crate::world::membrane::Membrane;
use crate::world::walls::{WallRole, WallSet};
use crate::world::{VerletState, Wrench};
use rayon::prelude::*;

/// Local damping force of one degree of freedom: `F − α |F| sign(v)`, `sign(0) = 0` (SPEC §2).
/// `copysign` gives `±α|F|` exactly as the product with `±1` does, in fewer instructions than
/// making the sign a number; a resting (or not-a-number) velocity takes no damping.
#[inline(always)]
fn damped(force: f64, velocity: f64, alpha: f64) -> f64 {
    let damping = (alpha * force.abs()).copysign(velocity);
    force - if velocity.abs() > 0.0 { damping } else { 0.0 }
}

/// [`damped`] for each degree of freedom of a force or a torque.
trait Damped: Copy {
    fn damped(self, velocity: Self, alpha: f64) -> Self;
}

impl Damped for f64 {
    #[inline(always)]
    fn damped(self, velocity: f64, alpha: f64) -> f64 {
        damped(self, velocity, alpha)
    }
}

impl Damped for Vector {
    #[inline(always)]
    fn damped(self, velocity: Vector, alpha: f64) -> Vector {
        self.zip_map(&velocity, |f, v| damped(f, v, alpha))
    }
}

/// A disc moving more than this fraction of its radius in one step is unstable.
pub const MAX_STEP_MOVE: f64 = 0.25;

/// Advances the grains by `dt` and updates the Verlet displacement record. Returns the first
/// disc whose state became non-finite or that moved more than [`MAX_STEP_MOVE`] of its radius
/// in the step, if any (checked once per step on running values). Chunks of discs run in
/// parallel as the contact chunks do; each disc's update depends only on itself.
pub fn grains(
    discs: &mut [Disc],
    forces: &[Wrench],
    alpha: f64,
    dt: f64,
    rotation: bool,
    verlet: &mut VerletState,
) -> Option<usize> {
    let chunk = |((ds, ws), refs): ((&mut [Disc], &[Wrench]), &[Vector])| {
        advance(ds, ws, refs, alpha, dt, rotation)
    };
    let refs = &verlet.disc_ref[..discs.len()];
    let moved = if worth_splitting(discs.len()) {
        // As many equal chunks as threads: every disc costs the same, and chunks of a fixed
        // length split unevenly (1,553 grains in chunks of 512 give the threads 1,024 and 529).
        let len = CHUNK.max(discs.len().div_ceil(rayon::current_num_threads()));
        discs
            .par_chunks_mut(len)
            .zip(forces.par_chunks(len))
            .zip(refs.par_chunks(len))
            .map(chunk)
            .reduce(Motion::default, Motion::merge)
    } else {
        chunk(((discs, forces), refs))
    };
    verlet.max_disc_move = verlet.max_disc_move.max(moved.max_move2.sqrt());
    if moved.sane {
        None
    } else {
        discs.iter().position(|d| {
            !(d.pos.iter().all(|x| x.is_finite()) && d.omega.magnitude().is_finite())
                || (d.vel * dt).norm() > MAX_STEP_MOVE * d.radius
        })
    }
}

/// What a chunk of grains did in the step: the largest squared move since the last refresh,
/// and whether every state stayed finite and every step short.
#[derive(Debug, Clone, Copy)]
struct Motion {
    max_move2: f64,
    sane: bool,
}

impl Default for Motion {
    fn default() -> Self {
        Motion {
            max_move2: 0.0,
            sane: true,
        }
    }
}

impl Motion {
    fn merge(self, other: Motion) -> Motion {
        Motion {
            max_move2: self.max_move2.max(other.max_move2),
            sane: self.sane && other.sane,
        }
    }
}

/// Central-difference update of one chunk of grains (SPEC §5); without `rotation` the grains
/// keep their angle (genesis may fix it).
fn advance(
    discs: &mut [Disc],
    forces: &[Wrench],
    refs: &[Vector],
    alpha: f64,
    dt: f64,
    rotation: bool,
) -> Motion {
    let mut max_move2: f64 = 0.0;
    let mut check = 0.0;
    let mut too_fast = false;
    for ((d, w), reference) in discs.iter_mut().zip(forces).zip(refs) {
        d.vel += w.force.damped(d.vel, alpha) * (dt / d.mass);
        let step = d.vel * dt;
        too_fast |= step.norm_squared() > (MAX_STEP_MOVE * d.radius).powi(2);
        d.pos += step;
        if rotation {
            d.omega += w.torque.damped(d.omega, alpha) * (dt / d.inertia);
            d.angle += d.omega * dt;
        }
        let moved = (d.pos - reference).norm_squared();
        max_move2 = max_move2.max(moved);
        check += moved + d.omega.magnitude();
    }
    Motion {
        max_move2,
        sane: check.is_finite() && !too_fast,
    }
}

/// Advances the walls at their velocities.
pub fn walls(walls: &mut WallSet, dt: f64) {
    for w in &mut walls.walls {
        w.centre += w.velocity * dt;
    }
}

/// The platen faces' heights and vertical speeds, between which a membrane disc keeps its
/// height fraction.
struct PlatenSpan {
    y0: f64,
    y1: f64,
    v0: f64,
    v1: f64,
}

impl PlatenSpan {
    /// The span of the walls' platens.
    fn of(walls: &WallSet) -> Self {
        let (bottom, top) = (walls.get(WallRole::Bottom), walls.get(WallRole::Top));
        PlatenSpan {
            y0: bottom.face(),
            y1: top.face(),
            v0: bottom.velocity.y,
            v1: top.velocity.y,
        }
    }

    /// Height \[m\] and vertical speed [m/s] at the fraction `s` of the span.
    fn at(&self, s: f64) -> (f64, f64) {
        (
            self.y0 + s * (self.y1 - self.y0),
            self.v0 + s * (self.v1 - self.v0),
        )
    }
}

/// Advances the membrane discs: vertically at their fixed height fraction between the platen
/// faces where the chain prescribes it (every disc of a prescribed chain, the end discs of a
/// carrying one), else free; laterally free, but for a carrying chain's end discs, fixed to
/// their (frictionless, laterally still) platens; turning where the membrane's discs turn.
#[cfg(feature = "dim2")]
pub fn membrane(
    discs: &mut [Disc],
    forces: &[Wrench],
    membrane: &Membrane,
    walls: &WallSet,
    alpha: f64,
    dt: f64,
    verlet: &mut VerletState,
) {
    let span = PlatenSpan::of(walls);
    let mut max_move2: f64 = 0.0;
    for chain in &membrane.chains {
        for (k, &s) in chain.discs().zip(&chain.fractions) {
            let (d, w) = (&mut discs[k], &forces[k]);
            if chain.fixed_to_platen(k) {
                d.vel.x = 0.0;
            } else {
                d.vel.x += damped(w.force.x, d.vel.x, alpha) * (dt / d.mass);
            }
            d.pos.x += d.vel.x * dt;
            if chain.prescribed(k) {
                (d.pos.y, d.vel.y) = span.at(s);
            } else {
                d.vel.y += damped(w.force.y, d.vel.y, alpha) * (dt / d.mass);
                d.pos.y += d.vel.y * dt;
            }
            if membrane.turns() {
                d.omega += damped(w.torque, d.omega, alpha) * (dt / d.inertia);
                d.angle += d.omega * dt;
            }
            max_move2 = max_move2.max((d.pos - verlet.disc_ref[k]).norm_squared());
        }
    }
    verlet.max_disc_move = verlet.max_disc_move.max(max_move2.sqrt());
}

/// Advances the shell's spheres (3D): each at its ring's fixed height fraction between the
/// platen faces and at its column's fixed angle, free along its radius, with local damping
/// `alpha` of the radial force.
#[cfg(feature = "dim3")]
pub fn membrane(
    discs: &mut [Disc],
    forces: &[Wrench],
    shell: &Membrane,
    walls: &WallSet,
    alpha: f64,
    dt: f64,
    verlet: &mut VerletState,
) {
    let span = PlatenSpan::of(walls);
    let mut max_move2: f64 = 0.0;
    for (j, &s) in shell.fractions.iter().enumerate() {
        for (k, &u) in shell.directions.iter().enumerate() {
            let i = shell.at(j, k);
            let d = &mut discs[i];
            let (r, v) = (shell.radius_of(d, k), d.vel.dot(&u));
            let v = v + damped(forces[i].force.dot(&u), v, alpha) * (dt / d.mass);
            let (y, vy) = span.at(s);
            d.vel = u * v + Vector::y() * vy;
            d.pos = shell.axis + u * (r + v * dt);
            d.pos.y = y;
            max_move2 = max_move2.max((d.pos - verlet.disc_ref[i]).norm_squared());
        }
    }
    verlet.max_disc_move = verlet.max_disc_move.max(max_move2.sqrt());
}
