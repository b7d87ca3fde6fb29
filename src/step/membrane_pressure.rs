//! Confining forces on the membrane discs (paper Eq. 14) and their lateral links.

use crate::params::THICKNESS;
use crate::world::Wrench;
use crate::world::discs::Disc;
use crate::world::membrane::Membrane;

/// Reads the grains' push on each chain from the contact forces, then adds Eq. 14's pressure
/// force `F = ½ σ3 (l12 n12 + l23 n23) t` and the neighbour links (spring and dashpot) to
/// every membrane disc.
///
/// Only the lateral component acts, since the discs' heights are prescribed: `l n` of a
/// segment is the segment turned a quarter turn into the specimen, whose lateral part is its
/// height `Δy`, pointing inward (`−side`).
pub fn apply(discs: &[Disc], membrane: &mut Membrane, forces: &mut [Wrench]) {
    let p = membrane.pressure * THICKNESS;
    let (k_link, c_link) = (membrane.link_stiffness, membrane.link_damping);
    for chain in &mut membrane.chains {
        let range = chain.discs();
        let (first, last) = (range.start, range.end - 1);
        chain.grain_force = range.clone().map(|k| chain.side * forces[k].force.x).sum();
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
}
