//! Vectors of the build's dimension, on nalgebra, and their conversions to the glam types of
//! parry and Rapier. One source tree builds both dimensions (docs/dimensions.md): this
//! package is the 2D build, `crates/loess-dem3d` the 3D one, as rapier2d and rapier3d are.
//! The engine names only the types below, and so reads the same in both.

#[cfg(all(feature = "dim2", feature = "dim3"))]
compile_error!("loess-dem builds one dimension at a time: enable `dim2` or `dim3`, not both");
#[cfg(not(any(feature = "dim2", feature = "dim3")))]
compile_error!("loess-dem needs a dimension: enable the feature `dim2` or `dim3`");

#[cfg(feature = "dim2")]
mod dim2;
#[cfg(feature = "dim2")]
pub use dim2::*;
#[cfg(feature = "dim3")]
mod dim3;
#[cfg(feature = "dim3")]
pub use dim3::*;

/// What the contact law needs of a tangential quantity (a shear force, a sliding velocity):
/// in 2D a number along the tangent `perp(n)`, in 3D a vector in the tangent plane.
pub trait Tangential: Copy {
    /// Its size.
    fn magnitude(self) -> f64;
    /// Its size squared.
    fn squared(self) -> f64;
    /// Itself, shortened to `limit` when longer, its direction kept (a Coulomb cap). A
    /// limit that is not a number caps at 0 instead of panicking.
    fn capped(self, limit: f64) -> Self;
}
