//! Contact forces onto bodies. The disc–disc pass cuts the contact table, sorted by `(i, j)`,
//! into one part per thread at disc boundaries ([`DiscPass`]): each part evaluates its
//! contacts and adds their forces straight onto the discs only it touches, in table order;
//! the few discs that two parts touch take their forces through a buffer, summed afterwards
//! in table order. Each disc's sum is the serial pass's, so the forces are bitwise the same
//! for any thread count. The wall contacts are evaluated in parallel too, and summed in
//! table order afterwards ([`WallPass`]).

use super::geometry::{self, ContactGeometry};
use super::law::{self, ContactForce};
use super::{CHUNK, worth_splitting};
use crate::math::{AngVector, Tangent, Vector, from_tangential, moment_of};
use crate::world::Wrench;
use crate::world::contacts::{BondCounts, Contact, ContactTable, Pair, WallId};
use crate::world::discs::Disc;
#[cfg(feature = "dim3")]
use crate::world::walls::WallShape;
use crate::world::walls::{Wall, WallSet};
use rayon::prelude::*;

/// What one contact puts on its discs: `force` on B (its opposite on A) and each torque.
#[derive(Debug, Clone, Copy, Default)]
pub struct PairForce {
    force: Vector,
    torque_a: AngVector,
    torque_b: AngVector,
}

impl PairForce {
    /// Adds what the contact puts on its body A: the opposite force, and A's torque.
    #[inline(always)]
    pub fn onto_a(&self, w: &mut Wrench) {
        w.force -= self.force;
        w.torque -= self.torque_a;
    }

    /// Adds what the contact puts on its body B: the force, and B's torque.
    #[inline(always)]
    pub fn onto_b(&self, w: &mut Wrench) {
        w.force += self.force;
        w.torque -= self.torque_b;
    }
}

/// The first overlap beyond the limit, as its pair and `overlap / smaller radius`.
pub type Violation = Option<(Pair, f64)>;

/// What a part of the table found, merged in table order.
#[derive(Debug, Clone, Copy, Default)]
struct Findings {
    violation: Violation,
    /// Only the break and birth counts are used.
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

/// The disc–disc pass and its scratch.
///
/// Part `t` of the table holds the contacts whose disc A (the smaller index) lies in block
/// `t` of the discs, and the blocks are cut so that the parts hold as many contacts each. A
/// disc that only its own part's contacts touch is *own*: the part adds its forces directly,
/// in table order. A disc that a contact of an earlier part also touches is *shared*: its
/// contributions go to a per-contact buffer and are summed after the parts, in table order.
/// Since the grains are numbered in rows, only the discs within a row or two of a cut (and
/// the membrane's, numbered last) are shared. The few contacts that touch them are marked,
/// part by part, and the stretches of contacts between two marks run as the serial pass
/// does. On one part nothing is shared, and the pass is the serial one without a buffer.
#[derive(Debug, Default)]
pub struct DiscPass {
    layout: Layout,
    pair_forces: Vec<PairForce>,
    shared_sums: Vec<Wrench>,
}

/// The cut of one table into parts, rebuilt when the table's pairs or the number of parts
/// change (the pairs only change at a neighbour refresh).
#[derive(Debug, Default)]
struct Layout {
    /// The table's revision, the number of parts and of discs.
    built_for: Option<(u64, usize, usize)>,
    /// Part `t` covers discs `disc_cut[t]..disc_cut[t + 1]`.
    disc_cut: Vec<usize>,
    /// and contacts `contact_cut[t]..contact_cut[t + 1]`.
    contact_cut: Vec<usize>,
    /// Part `t`'s marks are `marks[mark_cut[t]..mark_cut[t + 1]]`, the last [`Mark::END`].
    marks: Vec<Mark>,
    mark_cut: Vec<usize>,
    /// The shared discs, ascending; shared disc `s`'s entries are
    /// `entries[start[s]..start[s + 1]]`.
    shared_discs: Vec<u32>,
    start: Vec<u32>,
    /// Twice a contact's index, plus one where the disc is its body B; in table order.
    entries: Vec<u32>,
}

/// A contact that touches a shared disc: its index in its part, and which of its discs are
/// shared.
#[derive(Debug, Clone, Copy)]
struct Mark {
    contact: u32,
    shared_i: bool,
    shared_j: bool,
}

impl Mark {
    /// The end of a part's marks: no contact has its index.
    const END: Mark = Mark {
        contact: u32::MAX,
        shared_i: false,
        shared_j: false,
    };
}

/// One part's share of the pass: its pairs and their records, its marks, their slots in the
/// buffer, and its block of discs' forces.
struct Part<'a> {
    pairs: &'a [Pair],
    marks: &'a [Mark],
    contacts: &'a mut [Contact],
    buffer: &'a mut [PairForce],
    forces: &'a mut [Wrench],
    first_disc: usize,
}

impl DiscPass {
    /// Disc–disc contacts: geometry, law, and the forces summed onto both discs in table
    /// order, overwriting `forces`. Bond breaks and births are counted into `bonds`. The table is cut
    /// into one part per thread of the current rayon pool when that is worth it
    /// (`worth_splitting`), else it is one part; `sub_models` ([`law::sub_models`]) compiles
    /// in the sub-models' tests. Returns the first overlap beyond `max_overlap` of the smaller
    /// radius, in table order.
    ///
    /// # Panics
    /// Unless the table names only these discs and `forces` holds one per disc (what
    /// [`World::check_tables`](crate::world::World::check_tables) tells beforehand): the pass
    /// then reads the discs and forces without bounds checks.
    #[allow(clippy::too_many_arguments)]
    pub fn run(
        &mut self,
        discs: &[Disc],
        contacts: &mut ContactTable,
        forces: &mut [Wrench],
        bonds: &mut BondCounts,
        dt: f64,
        step: u64,
        max_overlap: f64,
        sub_models: bool,
    ) -> Violation {
        assert!(
            contacts.disc_bound() <= discs.len() && forces.len() == discs.len(),
            "the disc pass needs a table within the discs and one force per disc"
        );
        let parts = if worth_splitting(contacts.len()) {
            rayon::current_num_threads().min(contacts.len() / CHUNK)
        } else {
            1
        };
        self.layout.fit(discs.len(), contacts, parts);
        let layout = &self.layout;
        let (pairs, records) = contacts.records_mut();
        self.pair_forces.resize(pairs.len(), PairForce::default());
        // SAFETY: the table's discs are within `discs` and `forces` (asserted above), and the
        // layout was fitted to these pairs and as many discs, so each part's pairs are the
        // ones whose disc A lies in its block of forces.
        let found = if parts == 1 {
            let whole = Part {
                pairs,
                marks: &layout.marks,
                contacts: records,
                buffer: &mut self.pair_forces,
                forces,
                first_disc: 0,
            };
            match sub_models {
                true => unsafe { whole.run::<false, true>(discs, dt, step, max_overlap) },
                false => unsafe { whole.run::<false, false>(discs, dt, step, max_overlap) },
            }
        } else {
            layout
                .split(pairs, records, &mut self.pair_forces, forces)
                .into_par_iter()
                .map(|p| match sub_models {
                    true => unsafe { p.run::<true, true>(discs, dt, step, max_overlap) },
                    false => unsafe { p.run::<true, false>(discs, dt, step, max_overlap) },
                })
                .reduce(Findings::default, Findings::then)
        };
        layout.sum_shared(&self.pair_forces, &mut self.shared_sums, forces);
        bonds.add_breaks(&found.breaks);
        found.violation
    }
}

impl Part<'_> {
    /// Evaluates the part's contacts in table order: an own disc's forces are added as each
    /// contact is done. The whole table as one part is the serial pass. In a part of a cut,
    /// the stretches of unmarked contacts between two marks run as the serial pass does; a
    /// marked contact (one with a shared disc) leaves its forces in the buffer and adds them
    /// to its own discs only.
    ///
    /// # Safety
    /// Every pair's discs index `discs`; every pair's disc A, and disc B, unless its mark says
    /// it is shared, lie in the part's block of forces (`first_disc..` for `forces.len()`
    /// discs): a part of a [`Layout`] fitted to the table (`SPLIT`), or the whole table as
    /// one part.
    #[inline(always)]
    unsafe fn run<const SPLIT: bool, const SUB_MODELS: bool>(
        self,
        discs: &[Disc],
        dt: f64,
        step: u64,
        max_overlap: f64,
    ) -> Findings {
        let Part {
            pairs,
            marks,
            contacts,
            buffer,
            forces,
            first_disc,
        } = self;
        forces.fill(Wrench::default());
        let mut block = Block { forces, first_disc };
        // SAFETY (every `evaluate` and `add` below): the pairs' discs index `discs`, and their
        // own discs lie in the block (the contract).
        if !SPLIT {
            let both = unsafe { block.onto_both() };
            return unsafe {
                evaluate::<SUB_MODELS>(discs, pairs, contacts, dt, step, max_overlap, both)
            };
        }
        let mut found = Findings::default();
        let mut from = 0;
        for mark in marks {
            let to = (mark.contact as usize).min(pairs.len());
            let (p, c) = (&pairs[from..to], &mut contacts[from..to]);
            let both = unsafe { block.onto_both() };
            found = found
                .then(unsafe { evaluate::<SUB_MODELS>(discs, p, c, dt, step, max_overlap, both) });
            if to == pairs.len() {
                break;
            }
            let marked = |pair: Pair, f: Option<PairForce>| {
                buffer[to] = f.unwrap_or_default();
                if let Some(f) = f {
                    unsafe { block.add(pair, &f, !mark.shared_i, !mark.shared_j) };
                }
            };
            let (p, c) = (&pairs[to..=to], &mut contacts[to..=to]);
            found = found.then(unsafe {
                evaluate::<SUB_MODELS>(discs, p, c, dt, step, max_overlap, marked)
            });
            from = to + 1;
        }
        found
    }
}

/// A part's block of discs' forces: discs `first_disc..first_disc + forces.len()`.
struct Block<'a> {
    forces: &'a mut [Wrench],
    first_disc: usize,
}

impl Block<'_> {
    /// Adds a contact's forces onto its discs that are asked for: the force onto B, its
    /// opposite onto A, and each its torque.
    ///
    /// # Safety
    /// Each disc asked for lies in the block.
    #[inline(always)]
    unsafe fn add(&mut self, pair: Pair, f: &PairForce, onto_i: bool, onto_j: bool) {
        // SAFETY: the discs asked for lie in the block (this function's contract).
        if onto_j {
            f.onto_b(unsafe { self.own(pair.j.index()) });
        }
        if onto_i {
            f.onto_a(unsafe { self.own(pair.i.index()) });
        }
    }

    /// An `emit` for [`evaluate`] that adds every contact's forces onto both its discs.
    ///
    /// # Safety
    /// Both discs of every pair it is handed lie in the block.
    #[inline(always)]
    unsafe fn onto_both(&mut self) -> impl FnMut(Pair, Option<PairForce>) {
        |pair, f| {
            if let Some(f) = f {
                // SAFETY: both discs lie in the block (this function's contract).
                unsafe { self.add(pair, &f, true, true) };
            }
        }
    }

    /// Disc `d`'s forces.
    ///
    /// # Safety
    /// Disc `d` lies in the block.
    #[inline(always)]
    unsafe fn own(&mut self, d: usize) -> &mut Wrench {
        debug_assert!((self.first_disc..self.first_disc + self.forces.len()).contains(&d));
        // SAFETY: `d` lies in the block (this function's contract).
        unsafe { self.forces.get_unchecked_mut(d - self.first_disc) }
    }
}

impl Layout {
    /// Rebuilds the cut if the table's pairs (its revision), the number of parts or the number
    /// of discs changed. The pairs are sorted with `i < j` ([`ContactTable`]'s invariant), so
    /// the contacts of a block of discs A are a run of the table.
    fn fit(&mut self, discs: usize, table: &ContactTable, parts: usize) {
        let key = (table.revision(), parts, discs);
        if self.built_for == Some(key) {
            return;
        }
        let pairs = table.pairs();
        // Blocks of discs cut at the A disc of every `len / parts`-th contact.
        self.disc_cut = vec![0; parts + 1];
        self.disc_cut[parts] = discs;
        for t in 1..parts {
            let at = pairs[t * pairs.len() / parts].i.index();
            self.disc_cut[t] = at.max(self.disc_cut[t - 1]);
        }
        self.contact_cut = (self.disc_cut.iter())
            .map(|&d| pairs.partition_point(|p| p.i.index() < d))
            .collect();
        // A disc B beyond its contact's block is shared; a disc A never is by this contact.
        let mut shared = vec![false; discs];
        for t in 0..parts {
            for p in &pairs[self.contact_cut[t]..self.contact_cut[t + 1]] {
                if p.j.index() >= self.disc_cut[t + 1] {
                    shared[p.j.index()] = true;
                }
            }
        }
        self.mark(pairs, &shared);
        self.index_shared(pairs, &shared);
        self.built_for = Some(key);
    }

    /// Marks, part by part, the contacts that touch a shared disc.
    fn mark(&mut self, pairs: &[Pair], shared: &[bool]) {
        assert!(
            pairs.len() < u32::MAX as usize,
            "contact indices fit a mark"
        );
        self.marks.clear();
        self.mark_cut = vec![0];
        for run in self.contact_cut.windows(2) {
            for (k, p) in pairs[run[0]..run[1]].iter().enumerate() {
                let (shared_i, shared_j) = (shared[p.i.index()], shared[p.j.index()]);
                if shared_i || shared_j {
                    let contact = k as u32;
                    self.marks.push(Mark {
                        contact,
                        shared_i,
                        shared_j,
                    });
                }
            }
            self.marks.push(Mark::END);
            self.mark_cut.push(self.marks.len());
        }
    }

    /// Lists, for every shared disc, the contacts it takes part in, in table order.
    fn index_shared(&mut self, pairs: &[Pair], shared: &[bool]) {
        const OWN: u32 = u32::MAX;
        let mut slot = vec![OWN; shared.len()];
        self.shared_discs.clear();
        for (d, _) in shared.iter().enumerate().filter(|(_, s)| **s) {
            slot[d] = self.shared_discs.len() as u32;
            self.shared_discs.push(d as u32);
        }
        let ends = |p: &Pair| [(p.i, 0), (p.j, 1)].map(|(d, is_b)| (slot[d.index()], is_b));
        self.start = vec![0; self.shared_discs.len() + 1];
        for p in pairs {
            for (s, _) in ends(p).into_iter().filter(|(s, _)| *s != OWN) {
                self.start[s as usize + 1] += 1;
            }
        }
        for s in 0..self.shared_discs.len() {
            self.start[s + 1] += self.start[s];
        }
        let mut next = self.start.clone();
        self.entries = vec![0; *self.start.last().unwrap_or(&0) as usize];
        for (k, p) in pairs.iter().enumerate() {
            for (s, is_b) in ends(p).into_iter().filter(|(s, _)| *s != OWN) {
                let n = &mut next[s as usize];
                self.entries[*n as usize] = 2 * k as u32 + is_b;
                *n += 1;
            }
        }
    }

    /// The parts' disjoint slices of the table, the buffer and the forces.
    fn split<'a>(
        &'a self,
        mut pairs: &'a [Pair],
        mut contacts: &'a mut [Contact],
        mut buffer: &'a mut [PairForce],
        mut forces: &'a mut [Wrench],
    ) -> Vec<Part<'a>> {
        let mut parts = Vec::with_capacity(self.disc_cut.len() - 1);
        for t in 0..self.disc_cut.len() - 1 {
            let n_c = self.contact_cut[t + 1] - self.contact_cut[t];
            let n_d = self.disc_cut[t + 1] - self.disc_cut[t];
            let (p, p_rest) = pairs.split_at(n_c);
            let (c, c_rest) = std::mem::take(&mut contacts).split_at_mut(n_c);
            let (b, b_rest) = std::mem::take(&mut buffer).split_at_mut(n_c);
            let (f, f_rest) = std::mem::take(&mut forces).split_at_mut(n_d);
            (pairs, contacts, buffer, forces) = (p_rest, c_rest, b_rest, f_rest);
            parts.push(Part {
                pairs: p,
                marks: &self.marks[self.mark_cut[t]..self.mark_cut[t + 1]],
                contacts: c,
                buffer: b,
                forces: f,
                first_disc: self.disc_cut[t],
            });
        }
        parts
    }

    /// Shared disc `s`'s forces: its contacts' buffered forces, summed in table order.
    fn shared_sum(&self, s: usize, pair_forces: &[PairForce]) -> Wrench {
        let mut sum = Wrench::default();
        for &e in &self.entries[self.start[s] as usize..self.start[s + 1] as usize] {
            let p = &pair_forces[(e >> 1) as usize];
            // B takes the force, A its opposite; ±1 × f is exact, so this is `+= f` or
            // `-= f` without a branch.
            let is_b = e & 1 == 1;
            sum.force += p.force * if is_b { 1.0 } else { -1.0 };
            sum.torque -= if is_b { p.torque_b } else { p.torque_a };
        }
        sum
    }

    /// Writes every shared disc's forces, in parallel chunks when there are many.
    fn sum_shared(&self, pair_forces: &[PairForce], sums: &mut Vec<Wrench>, forces: &mut [Wrench]) {
        let n = self.shared_discs.len();
        if worth_splitting(n) {
            sums.resize(n, Wrench::default());
            sums.par_chunks_mut(CHUNK).enumerate().for_each(|(k, out)| {
                for (s, w) in (k * CHUNK..).zip(out) {
                    *w = self.shared_sum(s, pair_forces);
                }
            });
            for (&d, w) in self.shared_discs.iter().zip(sums.iter()) {
                forces[d as usize] = *w;
            }
        } else {
            for (s, &d) in self.shared_discs.iter().enumerate() {
                forces[d as usize] = self.shared_sum(s, pair_forces);
            }
        }
    }
}

/// Each contact of a run of the table: its geometry and law, handed to `emit` with its pair
/// (`None`: no force).
///
/// # Safety
/// Every pair's discs index `discs`.
#[inline(always)]
unsafe fn evaluate<const SUB_MODELS: bool>(
    discs: &[Disc],
    pairs: &[Pair],
    contacts: &mut [Contact],
    dt: f64,
    step: u64,
    max_overlap: f64,
    mut emit: impl FnMut(Pair, Option<PairForce>),
) -> Findings {
    let mut found = Findings::default();
    for (&pair, c) in pairs.iter().zip(contacts.iter_mut()) {
        let (i, j) = (pair.i.index(), pair.j.index());
        debug_assert!(i < discs.len() && j < discs.len());
        // SAFETY: the pair's discs index `discs` (this function's contract).
        let (a, b) = unsafe { (discs.get_unchecked(i), discs.get_unchecked(j)) };
        let s = geometry::separation(a, b);
        let r_min = if a.radius < b.radius {
            a.radius
        } else {
            b.radius
        };
        if s.overlap > max_overlap * r_min && found.violation.is_none() {
            found.violation = Some((pair, s.overlap / r_min));
        }
        if !law::carries_force(c, s.overlap) {
            law::release(c);
            emit(pair, None);
            continue;
        }
        let g = s.geometry(a, b);
        let f = law::evaluate_with::<SUB_MODELS>(c, &g, dt, step);
        if let Some(mode) = f.broke {
            found.breaks.record(mode);
        }
        if f.formed {
            found.breaks.formed += 1;
        }
        emit(pair, pair_force::<SUB_MODELS>(&g, &f));
    }
    found
}

/// What a contact's forces put on its two bodies, or `None` for a gap or a contact carrying
/// nothing, which adds nothing. With `ROLLING`, the rolling moment turns B by `M_r` and A by
/// `−M_r` (a contact of a law without it has none).
#[inline(always)]
pub fn pair_force<const ROLLING: bool>(g: &ContactGeometry, f: &ContactForce) -> Option<PairForce> {
    (f.normal != 0.0 || f.shear != nalgebra::zero::<Tangent>()).then(|| {
        // Each body turns by the moment of the shear force at its lever arm, n × F_s.
        let lever = moment_of(f.shear, g.normal);
        let (mut torque_a, mut torque_b) = (g.arm_a * lever, g.arm_b * lever);
        if ROLLING {
            torque_a += f.moment;
            torque_b -= f.moment;
        }
        PairForce {
            force: g.normal * f.normal + from_tangential(f.shear, g.normal),
            torque_a,
            torque_b,
        }
    })
}

/// What one wall contact puts on its disc and its wall: the pair force, the contact's normal
/// stiffness and dashpot (for the wall's servo), and in 3D the force along the normal (a
/// tube's load).
#[derive(Debug, Clone, Copy)]
struct WallForce {
    pair: PairForce,
    stiffness: f64,
    damping: f64,
    #[cfg(feature = "dim3")]
    normal: f64,
}

/// Wall–disc contacts through parry's query; reactions accumulate on the walls. A contact's
/// geometry and law read its wall and disc and change its record only, so a long table (a 3D
/// specimen's walls touch a fifth of its spheres) is evaluated in parallel into a buffer; its
/// forces are then added onto the discs and walls in table order, as the serial pass does, so
/// the sums are bitwise the same for any thread count.
#[derive(Debug, Default)]
pub struct WallPass {
    buffer: Vec<Option<WallForce>>,
}

impl WallPass {
    /// Evaluates the wall contacts and adds their forces onto `forces` and the walls, whose
    /// loads, stiffnesses and dashpots it sets anew.
    pub fn run(
        &mut self,
        discs: &[Disc],
        walls: &mut WallSet,
        contacts: &mut ContactTable<WallId>,
        forces: &mut [Wrench],
        dt: f64,
        step: u64,
    ) {
        for w in &mut walls.walls {
            w.force = Vector::zeros();
            w.stiffness = 0.0;
            w.damping = 0.0;
            w.radial_load = 0.0;
        }
        let (pairs, records) = contacts.records_mut();
        if worth_splitting(pairs.len()) {
            // One piece per thread: every contact costs about the same.
            let piece = pairs.len().div_ceil(rayon::current_num_threads());
            let set = &walls.walls;
            (pairs.par_iter().zip(records.par_iter_mut()))
                .with_min_len(piece)
                .map(|(p, c)| wall_force(&set[p.i.index()], &discs[p.j.index()], c, dt, step))
                .collect_into_vec(&mut self.buffer);
            for (&pair, f) in pairs.iter().zip(&self.buffer) {
                if let Some(f) = f {
                    add_wall_force(pair, f, walls, forces);
                }
            }
        } else {
            // As each contact is done, as the buffer's sums are.
            for (&pair, c) in pairs.iter().zip(records) {
                let wall = &walls.walls[pair.i.index()];
                if let Some(f) = wall_force(wall, &discs[pair.j.index()], c, dt, step) {
                    add_wall_force(pair, &f, walls, forces);
                }
            }
        }
    }
}

/// Adds one wall contact's force onto its disc, and the reaction, stiffness and dashpot onto
/// its wall.
#[inline(always)]
fn add_wall_force(pair: Pair<WallId>, f: &WallForce, walls: &mut WallSet, forces: &mut [Wrench]) {
    let wall = &mut walls.walls[pair.i.index()];
    f.pair.onto_b(&mut forces[pair.j.index()]);
    wall.force -= f.pair.force;
    #[cfg(feature = "dim3")]
    if let WallShape::Tube { .. } = wall.shape {
        wall.radial_load += f.normal;
    }
    wall.stiffness += f.stiffness;
    wall.damping += f.damping;
}

/// One wall contact: its geometry and law, or `None` (its record released) when apart.
/// Inlined, as the serial pass had it: returned through memory it cost 37 instructions a
/// contact more (callgrind).
#[inline(always)]
fn wall_force(wall: &Wall, disc: &Disc, c: &mut Contact, dt: f64, step: u64) -> Option<WallForce> {
    let Some(g) = geometry::wall_disc(wall, disc) else {
        law::release(c);
        return None;
    };
    // Walls neither bond nor resist rolling.
    let f = law::evaluate_with::<false>(c, &g, dt, step);
    let pair = pair_force::<false>(&g, &f)?;
    Some(WallForce {
        pair,
        stiffness: law::stiffness(c).normal,
        damping: c.cn,
        #[cfg(feature = "dim3")]
        normal: pair.force.dot(&g.normal),
    })
}
