//! Wall drives: prescribed platen velocities and PFC-style stress servos (SPEC §3).

use crate::math::Vec2;
use crate::params::{ServoParams, THICKNESS};
use crate::world::walls::WallRole;
use crate::world::{LateralDrive, PlatenDrive, World};

/// Sets every wall's velocity for the coming step from the drives and the stresses just
/// measured.
///
/// A servoed pair of walls moves symmetrically, driven by their mean stress: servoing each
/// platen alone lets the membrane, which follows the platens, drag the specimen along with them
/// in a runaway rigid drift.
pub fn drive(world: &mut World, servo: &ServoParams, dt: f64) {
    let (width, height) = (world.width(), world.height());
    let control = world.control;
    let platen_speed = match control.platens {
        PlatenDrive::Fixed => [0.0, 0.0],
        PlatenDrive::Velocity { speed, top_only } => [if top_only { 0.0 } else { speed }, speed],
        PlatenDrive::Servo { target } => {
            let v = servo_speed(
                world,
                [WallRole::Bottom, WallRole::Top],
                target,
                width,
                servo,
                dt,
            );
            [v, v]
        }
    };
    let lateral_speed = match control.lateral {
        LateralDrive::Servo { target } => servo_speed(
            world,
            [WallRole::Left, WallRole::Right],
            target,
            height,
            servo,
            dt,
        ),
        LateralDrive::Fixed | LateralDrive::Membrane => 0.0,
    };
    let speeds = [
        (WallRole::Bottom, platen_speed[0]),
        (WallRole::Top, platen_speed[1]),
        (WallRole::Left, lateral_speed),
        (WallRole::Right, lateral_speed),
    ];
    for (role, speed) in speeds {
        let wall = world.walls.get_mut(role);
        wall.velocity = if wall.active {
            wall.inward_normal() * speed
        } else {
            Vec2::zeros()
        };
    }
}

/// Inward speed of both walls of a pair, `G (σ_target − σ)`, with the stable gain
/// `G = α A / (k Δt)` (k: mean contact stiffness on the two walls), capped.
fn servo_speed(
    world: &World,
    pair: [WallRole; 2],
    target: f64,
    length: f64,
    servo: &ServoParams,
    dt: f64,
) -> f64 {
    let [a, b] = pair.map(|r| world.walls.get(r));
    let area = length * THICKNESS;
    let stress = 0.5 * (a.normal_force() + b.normal_force()) / area;
    let stiffness = 0.5 * (a.stiffness + b.stiffness);
    let speed = if stiffness > 0.0 {
        servo.gain * area * (target - stress) / (stiffness * dt)
    } else if target > stress {
        servo.max_velocity
    } else {
        0.0
    };
    speed.clamp(-servo.max_velocity, servo.max_velocity)
}
