//! The linear contact bond model (SPEC §2): properties set once per contact, and the law that
//! turns a contact's geometry and history into forces. The law never computes kinematics.

pub mod contact_bond;
pub mod coulomb;
pub mod linear;
pub mod pairing;
pub mod rolling;
pub mod strength_scatter;
pub mod viscous;

use crate::math::{AngVector, Tangent, Tangential};
#[cfg(feature = "dim2")]
use crate::params::THICKNESS;
use crate::params::{ContactLaw, StiffnessModel};
use crate::step::geometry::ContactGeometry;
use crate::world::World;
use crate::world::contacts::{Bond, BreakMode, Contact};

/// Forces on body B along the normal (positive pushes B away from A) and the tangent \[N\].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactForce {
    /// Normal force, dashpot included \[N\].
    pub normal: f64,
    /// Shear force along `perp(n)` (in 3D in the tangent plane), dashpot included \[N\].
    pub shear: Tangent,
    /// Rolling moment on B \[N m\] (its opposite on A).
    pub moment: AngVector,
    /// The bond failure that happened this step, if any.
    pub broke: Option<BreakMode>,
    /// The contact was born bonded this step ([`Bond::Ready`]).
    pub formed: bool,
}

/// A contact's stiffness along the normal and the tangent [N/m] and in rolling [N m/rad], as
/// the law answers a small change of overlap, of sliding and of relative rotation: what the
/// critical time step, the wall servos and genesis's radius servo see of a contact (SPEC §5).
/// With [`bar_modulus`], the one place that knows the springs are linear.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stiffness {
    /// Normal tangent stiffness [N/m].
    pub normal: f64,
    /// Shear tangent stiffness [N/m].
    pub shear: f64,
    /// Rolling stiffness [N m/rad] (0: free rolling).
    pub rolling: f64,
}

impl Stiffness {
    /// The stiffer direction (shear when kratio < 1), which bounds the time step.
    #[inline]
    pub fn max(&self) -> f64 {
        self.normal.max(self.shear)
    }
}

/// The tangent stiffness of contact `c` in its current state.
#[inline]
pub fn stiffness(c: &Contact) -> Stiffness {
    Stiffness {
        normal: c.kn,
        shear: c.ks,
        rolling: c.kr,
    }
}

/// The tangent stiffness a fresh grain contact between radii `ra` and `rb` would have
/// (`None`: a wall, which rolls freely), for estimates before any contact exists.
pub fn pair_stiffness(law: &ContactLaw, ra: f64, rb: Option<f64>) -> Stiffness {
    let (normal, shear) = linear::stiffness(&law.stiffness, ra, rb);
    let rolling = match (law.rolling, rb) {
        (Some(r), Some(rb)) => rolling::stiffness(&r, shear, ra, rb),
        _ => 0.0,
    };
    Stiffness {
        normal,
        shear,
        rolling,
    }
}

/// The modulus of a bar of the law's springs \[Pa\], for the speed of its elastic waves:
/// Emod, or for given stiffnesses `kn L / A_c` of two grains of radius `radius` (`kn / t` in
/// 2D).
pub fn bar_modulus(law: &ContactLaw, radius: f64) -> f64 {
    match law.stiffness {
        StiffnessModel::Deformability { emod, .. } => emod,
        #[cfg(feature = "dim2")]
        StiffnessModel::Direct { kn, .. } => {
            let _ = radius;
            kn / THICKNESS
        }
        #[cfg(feature = "dim3")]
        StiffnessModel::Direct { kn, .. } => kn * 2.0 * radius / crate::math::bond_section(radius),
    }
}

/// Elastic energy stored in contact `c` \[J\] at its last forces:
/// `F_n² / 2kn + F_s² / 2ks + M_r² / 2k_r` (bonds included; a spring of zero stiffness
/// stores none).
pub fn elastic_energy(c: &Contact) -> f64 {
    let spring = |f: f64, k: f64| if k > 0.0 { f * f / (2.0 * k) } else { 0.0 };
    spring(c.force_n, c.kn)
        + spring(c.force_s.magnitude(), c.ks)
        + spring(c.moment.magnitude(), c.kr)
}

/// Elastic energy stored in every contact of `world` \[J\] at the last step's forces, as
/// [`elastic_energy`] counts it.
pub fn stored_energy(world: &World) -> f64 {
    (world.contacts.contacts().iter())
        .chain(world.wall_contacts.contacts())
        .map(elastic_energy)
        .sum()
}

/// Whether contact `c` can carry a force at `overlap`: bonded, or touching (or a state
/// already blown up, which the law passes on for the instability check to report). One that
/// cannot is [`release`]d without its kinematics: most listed pairs of a loose packing.
#[inline(always)]
pub fn carries_force(c: &Contact, overlap: f64) -> bool {
    c.is_bonded() || overlap > 0.0 || overlap.is_nan()
}

/// An unbonded contact that opened: no force, and its shear history is lost.
#[inline(always)]
pub fn release(c: &mut Contact) {
    c.force_n = 0.0;
    c.force_s = nalgebra::zero();
    c.moment = nalgebra::zero();
}

/// Whether a contact under `law` may use a sub-model (rolling resistance or a Mohr–Coulomb
/// bond): the passes then take the law with them ([`evaluate_with`]`::<true>`), and the
/// paper's law skips their tests.
pub fn sub_models(law: &ContactLaw) -> bool {
    law.rolling.is_some() || law.bond_friction != 0.0
}

/// Advances one contact by `dt` and returns the forces on B (SPEC §2), every sub-model
/// included.
#[inline(always)]
pub fn evaluate(c: &mut Contact, g: &ContactGeometry, dt: f64, step: u64) -> ContactForce {
    evaluate_with::<true>(c, g, dt, step)
}

/// [`evaluate`], with the sub-models' tests compiled in only when `SUB_MODELS`: a contact
/// without rolling stiffness or bond friction gets the same forces either way, so a pass
/// whose law has neither ([`sub_models`]) skips them.
#[inline(always)]
pub fn evaluate_with<const SUB_MODELS: bool>(
    c: &mut Contact,
    g: &ContactGeometry,
    dt: f64,
    step: u64,
) -> ContactForce {
    let formed = born(c, g.overlap);
    let mut f = springs::<SUB_MODELS>(c, g, dt, step);
    f.formed = formed;
    if SUB_MODELS && c.kr != 0.0 {
        f.moment = rolling::moment(c, g, dt);
    }
    f
}

/// Bonds a [`Bond::Ready`] contact that touches at `overlap`: born bonded from zero overlap,
/// its force goes on from the plain law's, and from now on it also holds in tension. Returns
/// whether it was born.
#[inline(always)]
fn born(c: &mut Contact, overlap: f64) -> bool {
    let Bond::Ready {
        tension,
        shear,
        friction,
    } = c.bond
    else {
        return false;
    };
    if overlap <= 0.0 {
        return false;
    }
    c.bond = Bond::Intact {
        gap0: 0.0,
        tension,
        shear,
        friction,
    };
    true
}

/// The contact's springs, bonded or plain, advanced by `dt` (SPEC §2).
#[inline(always)]
fn springs<const SUB_MODELS: bool>(
    c: &mut Contact,
    g: &ContactGeometry,
    dt: f64,
    step: u64,
) -> ContactForce {
    let trial_shear = g.carry(c.force_s, dt) - c.ks * g.sliding * dt;
    let Bond::Intact {
        gap0,
        tension,
        shear,
        friction,
    } = c.bond
    else {
        return unbonded(c, g, trial_shear);
    };
    // A bond installed across a gap g0 is stress-free at that gap.
    let force_n = c.kn * (g.overlap + gap0);
    let shear = match SUB_MODELS {
        true => contact_bond::shear_limit(shear, friction, force_n),
        false => shear,
    };
    match contact_bond::failure(force_n, trial_shear, tension, shear) {
        None => {
            c.force_n = force_n;
            c.force_s = trial_shear;
            ContactForce {
                normal: force_n + c.cn * g.closing_speed,
                shear: trial_shear - c.cs * g.sliding,
                ..ContactForce::default()
            }
        }
        Some(mode) => {
            c.bond = Bond::Broken { mode, step };
            let trial = match mode {
                // Tensile failure zeroes both forces.
                BreakMode::Tension => nalgebra::zero(),
                // Shear failure keeps the forces, now under the Coulomb limit.
                BreakMode::Shear => trial_shear,
            };
            ContactForce {
                broke: Some(mode),
                ..unbonded(c, g, trial)
            }
        }
    }
}

/// The plain linear law: no tension, Coulomb slip.
#[inline(always)]
fn unbonded(c: &mut Contact, g: &ContactGeometry, trial_shear: Tangent) -> ContactForce {
    if g.overlap <= 0.0 {
        release(c);
        return ContactForce::default();
    }
    let force_n = c.kn * g.overlap;
    let force_s = coulomb::slip(trial_shear, force_n, c.mu);
    let sliding = force_s != trial_shear;
    c.force_n = force_n;
    c.force_s = force_s;
    ContactForce {
        normal: (force_n + c.cn * g.closing_speed).max(0.0),
        shear: if sliding {
            force_s
        } else {
            force_s - c.cs * g.sliding
        },
        ..ContactForce::default()
    }
}
