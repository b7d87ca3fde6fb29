//! What a run will need, known before it starts: particles, time step, shearing steps, memory
//! and core time. Validation refuses a scene whose estimate exceeds its `limits`; `check`
//! prints it.

use crate::math;
use crate::params::{LateralParams, Params};
use crate::specimen::psd;
use crate::step::{self, law};
use crate::world::membrane;

/// Core time of one disc for one step [s], measured on the reference biaxial test (6,811
/// discs, bonded, membrane; docs/performance.md): the scale of the time estimate.
const SECONDS_PER_DISC_STEP: f64 = 100.0e-9;

/// Bytes of one disc with its share of the contacts: state, force, Verlet reference, Rapier
/// collider, about three pairs.
fn bytes_per_disc() -> usize {
    use crate::world::contacts::{Contact, Pair};
    7 * 8 + 3 * 8 + 3 * 8 + 400 + 3 * (size_of::<Contact>() + size_of::<Pair>())
}

/// A run's needs, estimated from its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Grains (Eq. 7, or the particle file's count).
    pub grains: f64,
    /// Membrane discs on both sides, or spheres of the 3D shell (0 with rigid walls).
    pub membrane_discs: f64,
    /// Smallest radius of the grains \[m\].
    pub min_radius: f64,
    /// Critical time step: the smallest grain with four neighbours of its size, in
    /// translation and in rotation, or a membrane disc with its links and two grains \[s\].
    pub dt_crit: f64,
    /// The time step: `dt_s`, or `dt_safety × dt_crit` \[s\].
    pub dt: f64,
    /// Steps of the shearing (or oedometric loading) of one test.
    pub shear_steps: f64,
    /// Memory of every test of the run and of the specimen \[bytes\].
    pub memory_bytes: f64,
    /// Core time of the shearing of every test \[s\].
    pub core_seconds: f64,
}

impl Estimate {
    /// The estimate of a run of `p`.
    pub fn of(p: &Params) -> Estimate {
        let m = &p.material;
        let h = p.specimen.height;
        let (grains, min_radius) = match &p.specimen.particles {
            Some(list) => (
                list.len() as f64,
                list.iter().map(|&(_, r)| r).fold(f64::INFINITY, f64::min),
            ),
            None => (
                psd::particle_estimate(p.specimen.volume(), m.porosity, m.mean_diameter()),
                0.5 * m.min_diameter(),
            ),
        };
        let density = m.grain_density * p.numerics.density_scaling;
        let mass = |r: f64| math::grain_mass(density, r);
        let smallest = law::pair_stiffness(&p.law, min_radius, Some(min_radius));
        // Translation, and rotation (I = k m r²) against shear springs and rolling.
        let turning = smallest.shear * min_radius * min_radius + smallest.rolling;
        let mut dt_crit = (mass(min_radius) / (4.0 * smallest.max())).sqrt().min(
            (math::INERTIA_FACTOR * mass(min_radius) * min_radius * min_radius / (4.0 * turning))
                .sqrt(),
        );
        let membrane_discs = match p.boundary.lateral {
            LateralParams::Membrane {
                radius,
                link_stiffness,
                ..
            } => {
                let k = membrane::LINKS * link_stiffness
                    + 2.0 * law::pair_stiffness(&p.law, radius, Some(min_radius)).max();
                dt_crit = dt_crit.min((mass(radius) / k).sqrt());
                membrane::count(p.specimen.width, h, radius)
            }
            LateralParams::RigidWalls { .. } => 0.0,
        };
        let dt = step::time_step(p.numerics.fixed_dt, p.numerics.dt_safety, || dt_crit);
        // Each moving platen covers its share of the height change.
        let travel = match p.protocol.top_only {
            false => 0.5 * p.protocol.final_strain * h,
            true => p.protocol.final_strain * h,
        };
        let shear_steps = travel / p.protocol.loading_rate / dt;
        let tests = p.protocol.confining.len() as f64;
        let discs = grains + membrane_discs;
        Estimate {
            grains,
            membrane_discs,
            min_radius,
            dt_crit,
            dt,
            shear_steps,
            memory_bytes: discs * bytes_per_disc() as f64 * (tests + 1.0),
            core_seconds: shear_steps * discs * tests * SECONDS_PER_DISC_STEP,
        }
    }
}
