//! Forces on the shell's spheres (3D): the confining pressure over the shell's triangulation
//! (Eq. 14 in 3D) and the links between neighbours (docs/dimensions.md, "The membrane").

use crate::math::Vector;
use crate::world::Wrench;
use crate::world::discs::Disc;
use crate::world::membrane::Membrane;

/// Reads the grains' radial push on the shell from the contact forces, then adds Eq. 14's
/// pressure force and the links to every sphere.
///
/// Eq. 14 in 3D: each triangle `abc` of the shell's inner surface (the specimen's side) takes
/// `σ3 A n = σ3 (b − a) × (c − a) / 2`, pointing into the specimen, and gives each of its
/// corners a third. A sphere's share is so σ3 times its tributary area of the specimen's
/// side, along the mean normal of the triangles around it, and the grains take σ3 over that
/// side when the shell is at rest; only the radial part moves the sphere, since its height
/// and angle are prescribed. The link to each of its
/// four neighbours is `k_l (r_n − r) + c_l (v_n − v)` along its radius.
pub fn apply(discs: &[Disc], shell: &mut Membrane, forces: &mut [Wrench]) {
    shell.grain_force = shell
        .spheres()
        .map(|i| forces[i].force.dot(&shell.direction(i - shell.first)))
        .sum();
    // Each sphere is a corner of six triangles: its inner point is taken once.
    let inner: Vec<Vector> = shell.spheres().map(|i| shell.inner(discs, i)).collect();
    let third = shell.pressure / 6.0;
    for [a, b, c] in shell.triangles() {
        let [pa, pb, pc] = [a, b, c].map(|i| inner[i - shell.first]);
        let f = (pb - pa).cross(&(pc - pa)) * third;
        for i in [a, b, c] {
            forces[i].force += f;
        }
    }
    links(discs, shell, forces);
}

/// The soft links between neighbouring spheres, around each ring and up each column: they
/// act on differences of radius and radial speed, so they sum to nothing over the shell.
fn links(discs: &[Disc], shell: &Membrane, forces: &mut [Wrench]) {
    let (around, rings) = (shell.around, shell.fractions.len());
    let (k_link, c_link) = (shell.link_stiffness, shell.link_damping);
    // Each sphere's radius and radial speed, taken once for itself and its four neighbours.
    let state: Vec<(f64, f64)> = (shell.spheres())
        .map(|i| {
            let k = i - shell.first;
            (
                shell.radius_of(&discs[i], k),
                discs[i].vel.dot(&shell.direction(k)),
            )
        })
        .collect();
    let radial = |i: usize| state[i - shell.first];
    for j in 0..rings {
        for k in 0..around {
            let i = shell.at(j, k);
            let (r, v) = radial(i);
            let mut link = 0.0;
            let below = j.checked_sub(1).map(|jb| (jb, k));
            let above = (j + 1 < rings).then_some((j + 1, k));
            let sides = [Some((j, k + 1)), Some((j, k + around - 1))];
            for (jn, kn) in [below, above].into_iter().chain(sides).flatten() {
                let (rn, vn) = radial(shell.at(jn, kn));
                link += k_link * (rn - r) + c_link * (vn - v);
            }
            forces[i].force += shell.direction(k) * link;
        }
    }
}
