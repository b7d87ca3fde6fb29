//! Wall drives: prescribed platen velocities and PFC-style stress servos (SPEC §3).

use crate::math::Vector;
use crate::params::ServoParams;
use crate::world::walls::WallRole;
use crate::world::{LateralDrive, PlatenDrive, World};

/// Sets every wall's velocity for the coming step from the drives and the stresses just
/// measured.
///
/// A servoed pair of walls moves symmetrically, driven by their mean stress: servoing each
/// platen alone lets the membrane, which follows the platens, drag the specimen along with them
/// in a runaway rigid drift.
pub fn drive(world: &mut World, servo: &ServoParams, dt: f64) {
    let control = world.control;
    let platen_speed = match control.platens {
        PlatenDrive::Fixed => [0.0, 0.0],
        PlatenDrive::Velocity { speed, top_only } => [if top_only { 0.0 } else { speed }, speed],
        PlatenDrive::Servo { target } => {
            let v = servo_speed(world, &[WallRole::PLATENS], target, servo, dt);
            [v, v]
        }
    };
    let lateral_speed = match control.lateral {
        LateralDrive::Servo { target, integral } => {
            // In 3D both lateral pairs follow σ3 together, at the speed of their mean error
            // (σ2 = σ3).
            let pairs = &WallRole::LATERAL_PAIRS;
            let (speed, integral) = pi_speed(world, pairs, target, integral, servo, dt);
            world.control.lateral = LateralDrive::Servo { target, integral };
            speed
        }
        LateralDrive::Fixed | LateralDrive::Membrane => 0.0,
    };
    for wall in &mut world.walls.walls {
        let speed = match wall.role {
            WallRole::Bottom => platen_speed[0],
            WallRole::Top => platen_speed[1],
            _ => lateral_speed,
        };
        // A tube's inward normal is zero: it stays.
        wall.velocity = if wall.active {
            wall.inward_normal() * speed
        } else {
            Vector::zeros()
        };
    }
}

/// Steps of the lateral servo's integral time: long beside the proportional response (one
/// step at α = 1), short beside a test (10⁵–10⁶ steps).
pub const INTEGRAL_STEPS: f64 = 10.0;

/// Inward speed of both walls of a pair, `G (σ_target − σ)`, with the stable gain
/// `G = α A / (k Δt + c)` (k, c: mean contact stiffness and dashpot on the two walls: a
/// wall step `v Δt` changes the force by `k v Δt + c v`), capped.
fn servo_speed(
    world: &World,
    pairs: &[[WallRole; 2]],
    target: f64,
    servo: &ServoParams,
    dt: f64,
) -> f64 {
    let (error, area, response) = error_and_response(world, pairs, target, dt);
    let speed = if response > 0.0 {
        servo.gain * area * error / response
    } else if error > 0.0 {
        servo.max_velocity
    } else {
        0.0
    };
    speed.clamp(-servo.max_velocity, servo.max_velocity)
}

/// [`servo_speed`] with an integral term, `G (e + I)`, `I += e / INTEGRAL_STEPS` each step,
/// so that σ3 holds its target while the specimen dilates (a proportional servo lags by
/// `v / G`). The integral stops growing while the speed is capped (no wind-up). Returns the
/// speed and the new integral.
fn pi_speed(
    world: &World,
    pairs: &[[WallRole; 2]],
    target: f64,
    integral: f64,
    servo: &ServoParams,
    dt: f64,
) -> (f64, f64) {
    let (error, area, response) = error_and_response(world, pairs, target, dt);
    if response <= 0.0 {
        return (servo_speed(world, pairs, target, servo, dt), integral);
    }
    let next = integral + error / INTEGRAL_STEPS;
    let speed = servo.gain * area * (error + next) / response;
    if speed.abs() > servo.max_velocity {
        (
            speed.clamp(-servo.max_velocity, servo.max_velocity),
            integral,
        )
    } else {
        (speed, next)
    }
}

/// The stress error `σ_target − σ` of a wall pair [Pa], its area (the specimen's section
/// across the pair), and its force response to a unit speed over a step, `k Δt + c` [N s/m]
/// (0 without a contact); for several pairs, the means of theirs.
fn error_and_response(
    world: &World,
    pairs: &[[WallRole; 2]],
    target: f64,
    dt: f64,
) -> (f64, f64, f64) {
    let one = |&pair: &[WallRole; 2]| {
        let [a, b] = pair.map(|r| world.walls.get(r));
        let response = 0.5 * (a.stiffness + b.stiffness) * dt + 0.5 * (a.damping + b.damping);
        // The section once: a cylinder's is the volume inside its shell over the height.
        let area = world.face_area(pair[0]);
        (target - world.pair_force(pair) / area, area, response)
    };
    let n = pairs.len() as f64;
    let (error, area, response) = (pairs.iter().map(one))
        .reduce(|s, e| (s.0 + e.0, s.1 + e.1, s.2 + e.2))
        .expect("a servo drives at least one pair of walls");
    (error / n, area / n, response / n)
}
