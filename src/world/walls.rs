//! Rigid walls: the two platens and, when present, the lateral walls: two in 2D, four of a
//! cuboid or the tube of a cylinder in 3D. A box's walls are cuboids whose inner faces bound
//! the specimen; a tube bounds it by its inner surface.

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
    /// The lateral wall of a cylinder (3D): a tube about the vertical axis.
    #[cfg(feature = "dim3")]
    Side,
}

impl WallRole {
    /// The roles of a box's walls, in the order of its [`WallSet`].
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

    /// Whether the wall is a platen.
    pub fn is_platen(self) -> bool {
        matches!(self, WallRole::Bottom | WallRole::Top)
    }

    /// The axis a box's wall bounds (0 x, 1 y, 2 z), and whether it bounds it from below;
    /// `None` for a cylinder's side, which bounds the radius.
    pub fn axis(self) -> Option<(usize, bool)> {
        match self {
            WallRole::Bottom => Some((1, true)),
            WallRole::Top => Some((1, false)),
            WallRole::Left => Some((0, true)),
            WallRole::Right => Some((0, false)),
            #[cfg(feature = "dim3")]
            WallRole::Front => Some((2, true)),
            #[cfg(feature = "dim3")]
            WallRole::Back => Some((2, false)),
            #[cfg(feature = "dim3")]
            WallRole::Side => None,
        }
    }
}

/// How a wall bounds the specimen.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub enum WallShape {
    /// A cuboid, by its inner face across its role's axis.
    #[default]
    Slab,
    /// A tube about the vertical axis through the wall's centre, by its inner surface of this
    /// radius \[m\] (3D; its cuboid is the tube's bounding box, for the broad phase).
    #[cfg(feature = "dim3")]
    Tube {
        /// Inner radius \[m\].
        radius: f64,
    },
}

/// A rigid wall: a cuboid whose inner face bounds the specimen, or a cylinder's tube.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    /// Its side.
    pub role: WallRole,
    /// Its shape: a slab, or a cylinder's tube.
    #[serde(default)]
    pub shape: WallShape,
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
    /// A tube's load in the last step \[N\]: the sum of its contacts' normal forces, since
    /// they point every way around and [`Self::force`] sums them to about nothing.
    #[serde(default)]
    pub radial_load: f64,
}

impl Wall {
    /// A slab's axis and side ([`WallRole::axis`]); a tube has none, and moves nowhere.
    fn slab_axis(&self) -> Option<(usize, bool)> {
        match self.shape {
            WallShape::Slab => self.role.axis(),
            #[cfg(feature = "dim3")]
            WallShape::Tube { .. } => None,
        }
    }

    /// Unit normal of a slab's inner face, pointing into the specimen; zero for a tube, whose
    /// normal turns around it.
    pub fn inward_normal(&self) -> Vector {
        match self.slab_axis() {
            Some((axis, below)) => Vector::ith(axis, if below { 1.0 } else { -1.0 }),
            None => Vector::zeros(),
        }
    }

    /// Coordinate of a slab's inner face along its normal axis (y for platens, x or z for
    /// lateral walls); a tube's inner radius.
    pub fn face(&self) -> f64 {
        match self.slab_axis() {
            Some((axis, _)) => {
                let c = self.centre + self.inward_normal().component_mul(&self.half_extents);
                c[axis]
            }
            None => self.radial_extent(),
        }
    }

    /// A tube's inner radius, a slab's 0.
    fn radial_extent(&self) -> f64 {
        match self.shape {
            WallShape::Slab => 0.0,
            #[cfg(feature = "dim3")]
            WallShape::Tube { radius } => radius,
        }
    }

    /// How far a point lies from the wall's bounding surface \[m\]: across a slab's face, or
    /// in from a tube's inner surface.
    pub fn distance(&self, p: Vector) -> f64 {
        match self.shape {
            WallShape::Slab => {
                let (axis, _) = self.role.axis().expect("a slab bounds an axis");
                (p[axis] - self.face()).abs()
            }
            #[cfg(feature = "dim3")]
            WallShape::Tube { radius } => radius - crate::math::radial(p - self.centre).norm(),
        }
    }

    /// Normal force the grains press on the wall with \[N\] (positive in compression).
    pub fn normal_force(&self) -> f64 {
        match self.shape {
            WallShape::Slab => -self.force.dot(&self.inward_normal()),
            #[cfg(feature = "dim3")]
            WallShape::Tube { .. } => self.radial_load,
        }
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
            let (axis, below) = role.axis().expect("a box's walls bound its axes");
            let mut centre = size * 0.5;
            centre[axis] = if below { -h } else { size[axis] + h };
            let mut half_extents = size * 2.0;
            half_extents[axis] = h;
            Wall::new(role, WallShape::Slab, centre, half_extents)
        };
        WallSet {
            walls: WallRole::ALL.map(wall).to_vec(),
        }
    }

    /// A cylinder of `diameter` about the vertical axis through `(D/2, ·, D/2)`, from `y = 0`
    /// to `height` (3D): the two platens, as a box's, and the tube of its side, `thickness`
    /// thick.
    #[cfg(feature = "dim3")]
    pub fn rigid_cylinder(diameter: f64, height: f64, thickness: f64) -> Self {
        let size = Vector::new(diameter, height, diameter);
        let mut walls = Self::rigid_box(size, thickness).walls;
        walls.retain(|w| w.role.is_platen());
        let outer = 0.5 * diameter + thickness;
        walls.push(Wall::new(
            WallRole::Side,
            WallShape::Tube {
                radius: 0.5 * diameter,
            },
            size * 0.5,
            Vector::new(outer, 2.0 * height, outer),
        ));
        WallSet { walls }
    }

    /// The wall with this role (a box's walls sit at their role's index, a cylinder's side
    /// after the platens).
    pub fn get(&self, role: WallRole) -> &Wall {
        &self.walls[self.index(role)]
    }

    /// The wall with this role, mutably.
    pub fn get_mut(&mut self, role: WallRole) -> &mut Wall {
        let k = self.index(role);
        &mut self.walls[k]
    }

    /// Where the wall with this role sits: at its role's index in a box, after the platens
    /// for a cylinder's side.
    fn index(&self, role: WallRole) -> usize {
        #[cfg(feature = "dim3")]
        if role == WallRole::Side {
            return 2;
        }
        role as usize
    }

    /// The lateral walls, mutably.
    pub fn lateral_mut(&mut self) -> impl Iterator<Item = &mut Wall> {
        self.walls.iter_mut().filter(|w| !w.role.is_platen())
    }

    /// The tube of a cylinder's side, if the walls are a cylinder's.
    #[cfg(feature = "dim3")]
    pub fn tube(&self) -> Option<&Wall> {
        self.walls.iter().find(|w| w.role == WallRole::Side)
    }
}

impl Wall {
    /// A frictionless wall at rest, active, with no load.
    fn new(role: WallRole, shape: WallShape, centre: Vector, half_extents: Vector) -> Self {
        Wall {
            role,
            shape,
            centre,
            half_extents,
            velocity: Vector::zeros(),
            friction: 0.0,
            active: true,
            force: Vector::zeros(),
            stiffness: 0.0,
            damping: 0.0,
            radial_load: 0.0,
        }
    }
}
