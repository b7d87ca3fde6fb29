//! Initial state: the grains in their rigid box, ready for the generation stage (SPEC §1).

pub mod bonds;
pub mod placement;
pub mod porosity;
pub mod psd;

use crate::error::Result;
use crate::math;
use crate::params::Params;
use crate::world::World;
use crate::world::discs::{Disc, DiscSet};
use crate::world::walls::WallSet;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Radii start at this fraction of their final value and grow to it (radius expansion).
pub const GROWTH_START: f64 = 0.5;

/// A fresh specimen in its box, with the radii it must grow to.
pub struct Specimen {
    /// The world: grains at their start radii inside four fixed walls.
    pub world: World,
    /// Final radius of every grain \[m\].
    pub target_radii: Vec<f64>,
}

/// Builds the specimen: from the particle list if the scene gives one, otherwise `M` discs by
/// Eq. 7 with diameters from the size distribution, scaled together so that the box holds the
/// target 2D porosity at full size, and placed at random at [`GROWTH_START`] of their radius.
/// The grains are numbered in rows so that neighbours sit close in memory.
///
/// Decision: masses are those of the full radii throughout genesis (the growth path is not
/// physical; only its end state is).
pub fn build(params: &Params) -> Result<Specimen> {
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let (size, volume) = (params.specimen.size(), params.specimen.volume());
    let density = params.material.grain_density * params.numerics.density_scaling;
    let mut grains: Vec<(Disc, f64)> = match &params.specimen.particles {
        Some(list) => list
            .iter()
            .map(|&(p, r)| (Disc::new(p, r, density), r))
            .collect(),
        None => {
            let m = &params.material;
            let count = psd::particle_count(volume, m.porosity, m.mean_diameter());
            let diameters = psd::sample_diameters(m, count, &mut rng);
            let solid: f64 = diameters.iter().map(|&d| math::volume_of_diameter(d)).sum();
            let room = size.iter().fold(1.0 - m.porosity, |room, side| room * side)
                * params.specimen.section_fraction();
            let scale = math::root_dim(room / solid);
            let radii: Vec<f64> = diameters.iter().map(|d| 0.5 * d * scale).collect();
            let start: Vec<f64> = radii.iter().map(|r| r * GROWTH_START).collect();
            let holds = |p, r| params.specimen.holds(p, r);
            let centres = placement::place(&start, size, holds, &mut rng)?;
            centres
                .iter()
                .zip(&radii)
                .map(|(&p, &r)| {
                    let disc = Disc {
                        radius: r * GROWTH_START,
                        ..Disc::new(p, r, density)
                    };
                    (disc, r)
                })
                .collect()
        }
    };
    let r_max = grains.iter().map(|g| g.1).fold(0.0, f64::max);
    let r_mean = grains.iter().map(|g| g.1).sum::<f64>() / grains.len().max(1) as f64;
    sort_in_rows(&mut grains, 4.0 * r_mean);
    let (discs, target_radii): (Vec<Disc>, Vec<f64>) = grains.into_iter().unzip();
    // Walls as thick as two of the largest discs.
    let world = World::new(DiscSet::from_grains(discs), walls(params, 4.0 * r_max), rng);
    Ok(Specimen {
        world,
        target_radii,
    })
}

/// The specimen's rigid walls, `thickness` thick: a box's, or a cylinder's platens and tube.
fn walls(params: &Params, thickness: f64) -> WallSet {
    let s = &params.specimen;
    #[cfg(feature = "dim3")]
    if s.shape == crate::scene::SpecimenShape::Cylinder {
        return WallSet::rigid_cylinder(s.width, s.height, thickness);
    }
    WallSet::rigid_box(s.size(), thickness)
}

/// Orders the grains in rows of `row_height` [m] (alternating direction; in 3D rows within
/// layers along z as thick), so that neighbours sit close in memory; done before any contact
/// exists, so no history is renumbered.
fn sort_in_rows(grains: &mut [(Disc, f64)], row_height: f64) {
    let key = |d: &Disc| {
        let row = (d.pos.y / row_height).floor() as i64;
        #[cfg(feature = "dim2")]
        let layer = 0;
        #[cfg(feature = "dim3")]
        let layer = (d.pos.z / row_height).floor() as i64;
        let x = if (row + layer) % 2 == 0 {
            d.pos.x
        } else {
            -d.pos.x
        };
        (layer, row, x)
    };
    grains.sort_by(|(a, _), (b, _)| {
        let (ka, kb) = (key(a), key(b));
        (ka.0, ka.1).cmp(&(kb.0, kb.1)).then(ka.2.total_cmp(&kb.2))
    });
}
