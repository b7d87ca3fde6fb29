//! The step settings of a stage from the checked parameters: the contact law, the properties
//! by pair kind, the servo and the numerics.

use crate::params::{LateralParams, Params};
use crate::step::StepParams;
use crate::step::law::pairing::PairKinds;

/// The contact properties by pair kind of a test.
pub fn pair_kinds(params: &Params) -> PairKinds {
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
