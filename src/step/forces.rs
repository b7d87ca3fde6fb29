//! Contact forces onto bodies. The disc–disc pass runs in two phases: every contact's geometry
//! and law, which depend on no other contact, in parallel chunks into a per-contact buffer;
//! then, in parallel chunks of discs, each disc's sum over its contacts in table order. That is
//! the order of a serial pass over the table, so the forces are bitwise the same for any thread
//! count. The few wall contacts run serially.

use super::geometry::{self, ContactGeometry};
use super::law::{self, ContactForce};
use super::{CHUNK, worth_splitting};
use crate::math::{Vec2, perp};
use crate::world::Wrench;
use crate::world::contacts::{BondCounts, Contact};
use crate::world::discs::Disc;
use crate::world::walls::WallSet;
use rayon::prelude::*;

/// What one contact puts on its discs: `force` on B (its opposite on A) and each torque.
#[derive(Debug, Clone, Copy, Default)]
pub struct PairForce {
    force: Vec2,
    torque_a: f64,
    torque_b: f64,
}

/// The first overlap beyond the limit, as `(i, j, overlap / smaller radius)`.
pub type Violation = Option<(u32, u32, f64)>;

/// What the first phase found in a run of contacts, merged in table order.
#[derive(Debug, Clone, Copy, Default)]
struct Findings {
    violation: Violation,
    /// Only the break counts are used.
    breaks: BondCounts,
}

impl Findings {
    /// `self` covers contacts before `later`'s: the first violation is kept.
    fn then(mut self, later: Findings) -> Findings {
        self.violation = self.violation.or(later.violation);
        self.breaks.add_breaks(&later.breaks);
        self
    }
}

/// What identifies a contact table: refresh count, length, first and last keys.
type TableStamp = (u64, usize, (u32, u32), (u32, u32));

/// The disc–disc pass and its scratch: the per-contact forces of the first phase, and for
/// every disc the contacts it takes part in, which the second phase sums.
#[derive(Debug, Default)]
pub struct DiscPass {
    pair_forces: Vec<PairForce>,
    /// The table the index was built for (the table only changes at a neighbour refresh).
    built_for: Option<TableStamp>,
    /// Disc `d`'s entries are `entries[start[d]..start[d + 1]]`.
    start: Vec<u32>,
    /// Twice a contact's index, plus one where the disc is its body B; in table order.
    entries: Vec<u32>,
}

impl DiscPass {
    /// Disc–disc contacts: geometry, law, and the forces summed onto both discs in table
    /// order, overwriting `forces`. Bond breaks are counted into `bonds`. On a rayon pool of
    /// more than one thread both phases run in chunks; on one, each contact's forces are added
    /// as it is done, which is the same sum without the buffer. Returns the first overlap
    /// beyond `max_overlap` of the smaller radius, in table order.
    #[allow(clippy::too_many_arguments)]
    pub fn run(
        &mut self,
        discs: &[Disc],
        contacts: &mut [Contact],
        refreshes: u64,
        forces: &mut [Wrench],
        bonds: &mut BondCounts,
        dt: f64,
        step: u64,
        max_overlap: f64,
    ) -> Violation {
        let found = if worth_splitting(contacts.len()) {
            self.index(discs.len(), contacts, refreshes);
            let scratch = &mut self.pair_forces;
            scratch.resize(contacts.len(), PairForce::default());
            let found = contacts
                .par_chunks_mut(CHUNK)
                .zip(scratch.par_chunks_mut(CHUNK))
                .map(|(cs, out)| {
                    evaluate(discs, cs, dt, step, max_overlap, |k, _, p| {
                        out[k] = p.unwrap_or_default()
                    })
                })
                .reduce(Findings::default, Findings::then);
            forces
                .par_chunks_mut(CHUNK)
                .enumerate()
                .for_each(|(k, out)| self.sum_chunk(k * CHUNK, out));
            found
        } else {
            // One thread: the same sums in the same order, added as each contact is done.
            forces.fill(Wrench::default());
            evaluate(discs, contacts, dt, step, max_overlap, |_, c, p| {
                let Some(p) = p else { return };
                let (i, j) = (c.i as usize, c.j as usize);
                forces[j].force += p.force;
                forces[j].torque -= p.torque_b;
                forces[i].force -= p.force;
                forces[i].torque -= p.torque_a;
            })
        };
        bonds.add_breaks(&found.breaks);
        found.violation
    }

    /// Rebuilds the disc → contacts index if the table is not the one it was built for.
    fn index(&mut self, discs: usize, contacts: &[Contact], refreshes: u64) {
        let key = |c: Option<&Contact>| c.map_or((0, 0), Contact::key);
        let table = (
            refreshes,
            contacts.len(),
            key(contacts.first()),
            key(contacts.last()),
        );
        if self.built_for == Some(table) && self.start.len() == discs + 1 {
            return;
        }
        self.start.clear();
        self.start.resize(discs + 1, 0);
        for c in contacts {
            self.start[c.i as usize + 1] += 1;
            self.start[c.j as usize + 1] += 1;
        }
        for d in 0..discs {
            self.start[d + 1] += self.start[d];
        }
        let mut next = self.start.clone();
        self.entries.clear();
        self.entries.resize(2 * contacts.len(), 0);
        for (k, c) in contacts.iter().enumerate() {
            for (body, is_b) in [(c.i, 0), (c.j, 1)] {
                let slot = &mut next[body as usize];
                self.entries[*slot as usize] = 2 * k as u32 + is_b;
                *slot += 1;
            }
        }
        self.built_for = Some(table);
    }

    /// The second phase for discs `first..first + out.len()`: each disc's contact forces,
    /// summed in table order, so in the order a serial pass over the table would add them.
    fn sum_chunk(&self, first: usize, out: &mut [Wrench]) {
        for (d, w) in (first..).zip(out.iter_mut()) {
            let mut sum = Wrench::default();
            let entries = &self.entries[self.start[d] as usize..self.start[d + 1] as usize];
            for &e in entries {
                let p = &self.pair_forces[(e >> 1) as usize];
                // B takes the force, A its opposite; ±1 × f is exact, so this is `+= f` or
                // `-= f` without a branch.
                let is_b = e & 1 == 1;
                sum.force += p.force * if is_b { 1.0 } else { -1.0 };
                sum.torque -= if is_b { p.torque_b } else { p.torque_a };
            }
            *w = sum;
        }
    }
}

/// The first phase on one run of contacts: each contact's geometry and law, handed to `emit`
/// with its index in the run (`None`: no force).
#[inline(always)]
fn evaluate(
    discs: &[Disc],
    contacts: &mut [Contact],
    dt: f64,
    step: u64,
    max_overlap: f64,
    mut emit: impl FnMut(usize, &Contact, Option<PairForce>),
) -> Findings {
    let mut found = Findings::default();
    for (k, c) in contacts.iter_mut().enumerate() {
        let (a, b) = (&discs[c.i as usize], &discs[c.j as usize]);
        let g = geometry::disc_disc(a, b);
        let r_min = if a.radius < b.radius {
            a.radius
        } else {
            b.radius
        };
        if g.overlap > max_overlap * r_min && found.violation.is_none() {
            found.violation = Some((c.i, c.j, g.overlap / r_min));
        }
        let f = law::evaluate(c, &g, dt, step);
        if let Some(mode) = f.broke {
            found.breaks.record(mode);
        }
        emit(k, c, pair_force(&g, &f));
    }
    found
}

/// What a contact's forces put on its two bodies, or `None` for a gap or a contact carrying
/// nothing, which adds nothing.
#[inline(always)]
fn pair_force(g: &ContactGeometry, f: &ContactForce) -> Option<PairForce> {
    (f.normal != 0.0 || f.shear != 0.0).then(|| PairForce {
        force: g.normal * f.normal + perp(g.normal) * f.shear,
        torque_a: g.arm_a * f.shear,
        torque_b: g.arm_b * f.shear,
    })
}

/// Wall–disc contacts through parry's query; reactions accumulate on the walls.
pub fn wall_pass(
    discs: &[Disc],
    walls: &mut WallSet,
    contacts: &mut [Contact],
    forces: &mut [Wrench],
    dt: f64,
    step: u64,
) {
    for w in &mut walls.walls {
        w.force = Vec2::zeros();
        w.stiffness = 0.0;
        w.damping = 0.0;
    }
    for c in contacts.iter_mut() {
        let wall = &mut walls.walls[c.i as usize];
        let disc = &discs[c.j as usize];
        let Some(g) = geometry::wall_disc(wall, disc) else {
            c.force_n = 0.0;
            c.force_s = 0.0;
            continue;
        };
        let Some(p) = pair_force(&g, &law::evaluate(c, &g, dt, step)) else {
            continue;
        };
        let j = c.j as usize;
        forces[j].force += p.force;
        forces[j].torque -= p.torque_b;
        wall.force -= p.force;
        wall.stiffness += law::stiffness(c).normal;
        wall.damping += c.cn;
    }
}
