//! Rigid walls: the two platens and, when present, the lateral walls (two in 2D, four in 3D),
//! as cuboids.

use crate::math::{DIM, Vector};
use serde::{Deserialize, Serialize};

/// Which side of the specimen a wall bounds: the platens bound y, the lateral walls x (and z
/// in 3D).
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
    /// Front lateral wall (3D).
    #[cfg(feature = "dim3")]
    Front,
    /// Back lateral wall (3D).
    #[cfg(feature = "dim3")]
    Back,
}

impl WallRole {
    /// Every role, in the order of a [`WallSet`].
    pub const ALL: [WallRole; 2 * DIM] = [
        WallRole::Bottom,
        WallRole::Top,
        WallRole::Left,
        WallRole::Right,
        #[cfg(feature = "dim3")]
        WallRole::Front,
        #[cfg(feature = "dim3")]
        WallRole::Back,
    ];

    /// The platens, a pair facing each other across y.
    pub const PLATENS: [WallRole; 2] = [WallRole::Bottom, WallRole::Top];

    /// The lateral walls in pairs facing each other: across x (and z in 3D).
    pub const LATERAL_PAIRS: [[WallRole; 2]; DIM - 1] = [
        [WallRole::Left, WallRole::Right],
        #[cfg(feature = "dim3")]
        [WallRole::Front, WallRole::Back],
    ];

    /// The lateral walls: all but the platens, which come first in [`Self::ALL`].
    pub fn lateral() -> &'static [WallRole] {
        &Self::ALL[2..]
    }

    /// The axis the wall bounds (0 x, 1 y, 2 z), and whether it bounds it from below.
    pub fn axis(self) -> (usize, bool) {
        match self {
            WallRole::Bottom => (1, true),
            WallRole::Top => (1, false),
            WallRole::Left => (0, true),
            WallRole::Right => (0, false),
            #[cfg(feature = "dim3")]
            WallRole::Front => (2, true),
            #[cfg(feature = "dim3")]
            WallRole::Back => (2, false),
        }
    }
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
        let (axis, below) = self.role.axis();
        Vector::ith(axis, if below { 1.0 } else { -1.0 })
    }

    /// Coordinate of the inner face along its normal axis (y for platens, x or z for lateral
    /// walls).
    pub fn face(&self) -> f64 {
        let n = self.inward_normal();
        let c = self.centre + n.component_mul(&self.half_extents);
        c[self.role.axis().0]
    }

    /// Normal force the grains press on the wall with \[N\] (positive in compression).
    pub fn normal_force(&self) -> f64 {
        -self.force.dot(&self.inward_normal())
    }
}

/// The walls, in the order of [`WallRole::ALL`]: Bottom, Top, Left, Right (Front, Back).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WallSet {
    /// The walls, indexed by `WallRole as usize`.
    pub walls: Vec<Wall>,
}

impl WallSet {
    /// A box from the origin to `size` (`[0, width] × [0, height]`, × `[0, depth]` in 3D) of
    /// frictionless walls; each cuboid is `thickness` thick and extends well beyond the box so
    /// bulging grains stay on it.
    pub fn rigid_box(size: Vector, thickness: f64) -> Self {
        let h = 0.5 * thickness;
        let wall = |role: WallRole| {
            let (axis, below) = role.axis();
            let mut centre = size * 0.5;
            centre[axis] = if below { -h } else { size[axis] + h };
            let mut half_extents = size * 2.0;
            half_extents[axis] = h;
            Wall {
                role,
                centre,
                half_extents,
                velocity: Vector::zeros(),
                friction: 0.0,
                active: true,
                force: Vector::zeros(),
                stiffness: 0.0,
                damping: 0.0,
            }
        };
        WallSet {
            walls: WallRole::ALL.map(wall).to_vec(),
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
