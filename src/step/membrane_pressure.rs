//! Forces on the membrane discs: the confining pressure (paper Eq. 14) and the links between
//! neighbours, and, for a carrying chain, what its end discs put on the platens.

use super::forces::pair_force;
use super::{geometry, law};
use crate::math::Vector;
use crate::params::THICKNESS;
use crate::world::Wrench;
use crate::world::discs::Disc;
use crate::world::membrane::{Chain, Membrane};
use crate::world::walls::{WallRole, WallSet};

/// Reads the grains' push on each chain from the contact forces, then adds Eq. 14's pressure
/// force `F = ½ σ3 (l12 n12 + l23 n23) t` and the links to every membrane disc: the lateral
/// spring and dashpot of a prescribed chain, the bonded contacts of a carrying one.
pub fn apply(
    discs: &[Disc],
    membrane: &mut Membrane,
    forces: &mut [Wrench],
    walls: &mut WallSet,
    dt: f64,
    step: u64,
) {
    let p = membrane.pressure * THICKNESS;
    let (k_link, c_link) = (membrane.link_stiffness, membrane.link_damping);
    for chain in &mut membrane.chains {
        let range = chain.discs();
        chain.grain_force = range.clone().map(|k| chain.side * forces[k].force.x).sum();
        if chain.carries() {
            membrane.links_broken += carrying(discs, chain, p, forces, dt, step);
            ride_on_platens(chain, forces, walls);
        } else {
            prescribed(discs, chain, p, k_link, c_link, forces);
        }
    }
}

/// A prescribed chain: only the lateral component acts, since the discs' heights are
/// prescribed. `l n` of a segment is the segment turned a quarter turn into the specimen,
/// whose lateral part is its height `Δy`, pointing inward (`−side`).
fn prescribed(
    discs: &[Disc],
    chain: &Chain,
    p: f64,
    k_link: f64,
    c_link: f64,
    forces: &mut [Wrench],
) {
    let range = chain.discs();
    let (first, last) = (range.start, range.end - 1);
    for k in range {
        let here = &discs[k];
        let mut pressure = 0.0;
        let mut link = 0.0;
        for n in [k.wrapping_sub(1), k + 1] {
            if n < first || n > last {
                continue;
            }
            let other = &discs[n];
            pressure += 0.5 * p * (other.pos.y - here.pos.y).abs();
            link += k_link * (other.pos.x - here.pos.x) + c_link * (other.vel.x - here.vel.x);
        }
        forces[k].force.x += link - chain.side * pressure;
    }
}

/// A carrying chain: each segment from disc A (below) to B gives both its discs half of
/// `σ3 l n t`, with `l n` the segment `d` turned a quarter turn inward, `side · (−d_y, d_x)`;
/// each link is a bonded contact under the contact law. Returns the links that broke.
fn carrying(
    discs: &[Disc],
    chain: &mut Chain,
    p: f64,
    forces: &mut [Wrench],
    dt: f64,
    step: u64,
) -> usize {
    let mut broke = 0;
    let (first, side) = (chain.first, chain.side);
    for (k, link) in (first..).zip(chain.links.iter_mut()) {
        let (a, b) = (&discs[k], &discs[k + 1]);
        let d = b.pos - a.pos;
        let push = Vector::new(-d.y, d.x) * (0.5 * p * side);
        forces[k].force += push;
        forces[k + 1].force += push;
        let g = geometry::disc_disc(a, b);
        // A link's bond has no friction and its discs no rolling resistance.
        let f = law::evaluate_with::<false>(link, &g, dt, step);
        broke += usize::from(f.broke.is_some());
        if let Some(pf) = pair_force::<false>(&g, &f) {
            pf.onto_a(&mut forces[k]);
            pf.onto_b(&mut forces[k + 1]);
        }
    }
    broke
}

/// The end discs of a carrying chain are fixed to the platens: each platen holds its disc,
/// so whatever acts on the disc, the platen bears (PFC measures σ1 so, with the chain's end
/// forces in the platen reaction). The platen's servo feels the chain's axial stiffness, its
/// `n` links in series, and the dashpot of the end link, which the platen's own speed drives.
fn ride_on_platens(chain: &Chain, forces: &[Wrench], walls: &mut WallSet) {
    let range = chain.discs();
    let link = &chain.links[0];
    let stiffness = law::stiffness(link).normal / chain.links.len() as f64;
    for (k, role) in [
        (range.start, WallRole::Bottom),
        (range.end - 1, WallRole::Top),
    ] {
        let wall = walls.get_mut(role);
        wall.force += forces[k].force;
        wall.stiffness += stiffness;
        wall.damping += link.cn;
    }
}
