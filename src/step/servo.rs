//! Wall drives: prescribed platen velocities and PFC-style stress servos (SPEC §3).

use crate::math::Vec2;
use crate::params::{ServoParams, THICKNESS};
use crate::world::walls::{Wall, WallRole};
use crate::world::{LateralDrive, PlatenDrive, World};

/// Sets every wall's velocity for the coming step from the drives and the stresses just
/// measured.
pub fn drive(world: &mut World, servo: &ServoParams, dt: f64) {
    let (width, height) = (world.width(), world.height());
    let control = world.control;
    for role in [WallRole::Bottom, WallRole::Top] {
        let wall = world.walls.get_mut(role);
        let speed = match control.platens {
            PlatenDrive::Fixed => 0.0,
            PlatenDrive::Velocity { speed, top_only } => {
                if top_only && role == WallRole::Bottom {
                    0.0
                } else {
                    speed
                }
            }
            PlatenDrive::Servo { target } => servo_speed(wall, target, width, servo, dt),
        };
        wall.velocity = wall.inward_normal() * speed;
    }
    for role in [WallRole::Left, WallRole::Right] {
        let wall = world.walls.get_mut(role);
        wall.velocity = match control.lateral {
            LateralDrive::Servo { target } if wall.active => {
                wall.inward_normal() * servo_speed(wall, target, height, servo, dt)
            }
            _ => Vec2::zeros(),
        };
    }
}

/// Inward speed `G (σ_target − σ)` with the stable gain `G = α A / (Σk Δt)`, capped.
fn servo_speed(wall: &Wall, target: f64, length: f64, servo: &ServoParams, dt: f64) -> f64 {
    let area = length * THICKNESS;
    let stress = wall.normal_force() / area;
    let speed = if wall.stiffness > 0.0 {
        servo.gain * area * (target - stress) / (wall.stiffness * dt)
    } else if target > stress {
        servo.max_velocity
    } else {
        0.0
    };
    speed.clamp(-servo.max_velocity, servo.max_velocity)
}
