//! Rigid walls: the two platens and, when present, two lateral walls, as cuboids.

use crate::math::Vector;
use serde::{Deserialize, Serialize};

/// Which side of the specimen a wall bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum WallRole {
    /// Bottom platen.
    Bottom,
    /// Top platen.
    Top,
    /// Left lateral wall.
    Left,
    /// Right lateral wall.
    Right,
}

/// A rigid wall: a cuboid whose inner face bounds the specimen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    /// Its side.
    pub role: WallRole,
    /// Centre of the cuboid \[m\].
    pub centre: Vector,
    /// Half extents of the cuboid \[m\].
    pub half_extents: Vector,
    /// Velocity [m/s].
    pub velocity: Vector,
    /// Grain–wall friction coefficient.
    pub friction: f64,
    /// Whether grains interact with it (lateral walls are retired when the membrane goes on).
    pub active: bool,
    /// Force exerted by the grains on the wall in the last step \[N\].
    pub force: Vector,
    /// Sum of the normal stiffnesses of its contacts in the last step [N/m] (servo gain).
    pub stiffness: f64,
    /// Sum of the normal dashpot coefficients of its contacts in the last step [N s/m]
    /// (servo gain).
    pub damping: f64,
}

impl Wall {
    /// Unit normal of the inner face, pointing into the specimen.
    pub fn inward_normal(&self) -> Vector {
        match self.role {
            WallRole::Bottom => Vector::new(0.0, 1.0),
            WallRole::Top => Vector::new(0.0, -1.0),
            WallRole::Left => Vector::new(1.0, 0.0),
            WallRole::Right => Vector::new(-1.0, 0.0),
        }
    }

    /// Coordinate of the inner face along its normal axis (y for platens, x for lateral walls).
    pub fn face(&self) -> f64 {
        let n = self.inward_normal();
        let c = self.centre + n.component_mul(&self.half_extents);
        if n.x == 0.0 { c.y } else { c.x }
    }

    /// Normal force the grains press on the wall with \[N\] (positive in compression).
    pub fn normal_force(&self) -> f64 {
        -self.force.dot(&self.inward_normal())
    }
}

/// The walls, in the order Bottom, Top, Left, Right.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WallSet {
    /// The walls, indexed by `WallRole as usize`.
    pub walls: Vec<Wall>,
}

impl WallSet {
    /// A box `[0, width] × [0, height]` of four frictionless walls; each cuboid is `thickness`
    /// thick and extends well beyond the box so bulging grains stay on it.
    pub fn rigid_box(width: f64, height: f64, thickness: f64) -> Self {
        let h = 0.5 * thickness;
        let wall = |role, centre: Vector, half_extents: Vector| Wall {
            role,
            centre,
            half_extents,
            velocity: Vector::zeros(),
            friction: 0.0,
            active: true,
            force: Vector::zeros(),
            stiffness: 0.0,
            damping: 0.0,
        };
        let platen = Vector::new(2.0 * width, h);
        let lateral = Vector::new(h, 2.0 * height);
        WallSet {
            walls: vec![
                wall(WallRole::Bottom, Vector::new(0.5 * width, -h), platen),
                wall(WallRole::Top, Vector::new(0.5 * width, height + h), platen),
                wall(WallRole::Left, Vector::new(-h, 0.5 * height), lateral),
                wall(
                    WallRole::Right,
                    Vector::new(width + h, 0.5 * height),
                    lateral,
                ),
            ],
        }
    }

    /// The wall with this role.
    pub fn get(&self, role: WallRole) -> &Wall {
        &self.walls[role as usize]
    }

    /// The wall with this role, mutably.
    pub fn get_mut(&mut self, role: WallRole) -> &mut Wall {
        &mut self.walls[role as usize]
    }
}
