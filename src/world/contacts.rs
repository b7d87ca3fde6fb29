//! The persistent contact tables: one record per neighbour pair, sorted by pair, carrying the
//! contact's properties and history (shear force, bond state). The pairs and the records are
//! two arrays of one [`ContactTable`], so that a pass changes the records while the pairs,
//! which its cut and its reads rely on, stay as the table built them.

use crate::math::{AngVector, Tangent};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::sync::atomic::{AtomicU64, Ordering};

/// The index type of a contact's first body: a disc, or a wall.
pub trait BodyId: Copy + Ord + fmt::Debug {
    /// Whether the first body is a disc too, so that a pair is ordered `i < j`.
    const DISC: bool;
    /// Its index in its set.
    fn index(self) -> usize;
}

/// An id type: a transparent `u32` index into one set of bodies.
macro_rules! body_id {
    ($(#[$doc:meta])* $name:ident, set $set:literal, disc $disc:literal) => {
        $(#[$doc])*
        #[derive(
            Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize,
            Deserialize,
        )]
        #[serde(transparent)]
        pub struct $name(pub u32);

        impl $name {
            #[doc = concat!("The id of ", $set, " `k`.")]
            #[inline(always)]
            pub fn of(k: usize) -> Self {
                debug_assert!(k < u32::MAX as usize);
                $name(k as u32)
            }

            #[doc = concat!("Its index in the ", $set, " set.")]
            #[inline(always)]
            pub fn index(self) -> usize {
                self.0 as usize
            }
        }

        impl BodyId for $name {
            const DISC: bool = $disc;
            #[inline(always)]
            fn index(self) -> usize {
                $name::index(self)
            }
        }
    };
}

body_id!(
    /// A disc's index in the world's disc set.
    DiscId, set "disc", disc true
);
body_id!(
    /// A wall's index in the world's wall set.
    WallId, set "wall", disc false
);

impl fmt::Display for DiscId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

/// The two bodies of a contact: disc–disc (`i < j`) or wall–disc (`i` the wall, `j` the disc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Pair<A = DiscId> {
    /// First body: the disc of smaller index, or the wall.
    pub i: A,
    /// Second body, a disc.
    pub j: DiscId,
}

/// How a bond broke.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum BreakMode {
    /// Tensile failure: `−F_n ≥ F_t,max`.
    Tension,
    /// Shear failure: `|F_s| ≥ F_s,max`.
    Shear,
}

/// Bond state of a contact (SPEC §2). A broken bond never re-forms.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Bond {
    /// Never bonded.
    None,
    /// Not yet touching, and bonded when it first touches (`contact.bond.bond_new_contacts`,
    /// PFC's bond method in the contact model assignment table): the bond it will get.
    Ready {
        /// Tensile strength as a force \[N\].
        tension: f64,
        /// Shear strength as a force \[N\].
        shear: f64,
        /// Growth of the shear strength with compression, `tan φ_b`.
        friction: f64,
    },
    /// An intact contact bond.
    Intact {
        /// Reference gap: the bond is stress-free at this surface gap \[m\] (negative: an
        /// overlap).
        gap0: f64,
        /// Tensile strength as a force `cb_tens A_c` \[N\].
        tension: f64,
        /// Shear strength as a force `cb_shears A_c` \[N\], at no normal force.
        shear: f64,
        /// Growth of the shear strength with compression, `tan φ_b`: the bond fails in shear
        /// at `shear + friction · F_n`.
        friction: f64,
    },
    /// A bond that broke, with how and at which step.
    Broken {
        /// Failure mode.
        mode: BreakMode,
        /// Step of the break.
        step: u64,
    },
}

/// One contact's properties and history, as the contact law reads and advances them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// Normal stiffness [N/m].
    pub kn: f64,
    /// Shear stiffness [N/m].
    pub ks: f64,
    /// Friction coefficient.
    pub mu: f64,
    /// Normal dashpot coefficient [N s/m].
    pub cn: f64,
    /// Shear dashpot coefficient [N s/m].
    pub cs: f64,
    /// Elastic normal force of the last step \[N\] (positive in compression).
    pub force_n: f64,
    /// Shear force \[N\] along the tangent `perp(n)` (in 3D a vector in the tangent
    /// plane), the incremental history.
    pub force_s: Tangent,
    /// Bond state.
    pub bond: Bond,
    /// Rolling stiffness `k_r` [N m/rad] (0: free rolling).
    pub kr: f64,
    /// Rolling limit per unit normal force, `μ_r R̄` \[m\].
    pub roll_arm: f64,
    /// Rolling moment on B \[N m\] (its opposite on A), the incremental history.
    pub moment: AngVector,
}

impl Contact {
    /// A record of these springs, friction and dashpots, without history, unbonded and
    /// rolling freely.
    pub fn new(kn: f64, ks: f64, mu: f64, cn: f64, cs: f64) -> Self {
        Contact {
            kn,
            ks,
            mu,
            cn,
            cs,
            force_n: 0.0,
            force_s: nalgebra::zero(),
            bond: Bond::None,
            kr: 0.0,
            roll_arm: 0.0,
            moment: nalgebra::zero(),
        }
    }

    /// Whether this contact carries an intact bond.
    #[inline]
    pub fn is_bonded(&self) -> bool {
        matches!(self.bond, Bond::Intact { .. })
    }
}

/// A sorted table of contacts, disc–disc (`ContactTable<DiscId>`) or wall–disc
/// (`ContactTable<WallId>`): the pairs strictly increasing (so one record per pair), `i < j`
/// between discs, and one record per pair in a second array. Only the table changes its
/// pairs, by a [`merge`](Self::merge), so what it knows of them (the largest disc index, a
/// revision) holds until then; a table read from a file is checked on the way in.
#[derive(Debug, Clone, Deserialize)]
#[serde(
    try_from = "Records<A>",
    bound(deserialize = "A: BodyId + Deserialize<'de>")
)]
pub struct ContactTable<A = DiscId> {
    pairs: Vec<Pair<A>>,
    contacts: Vec<Contact>,
    /// One past the largest disc index of any pair (0 when empty).
    disc_bound: usize,
    /// One past the largest first-body index (0 when empty).
    first_bound: usize,
    /// Unique in the process to this set of pairs (a clone shares it).
    revision: u64,
}

/// A table as it is read: the pairs and their records.
#[derive(Deserialize)]
struct Records<A> {
    pairs: Vec<Pair<A>>,
    contacts: Vec<Contact>,
}

/// A table written from borrowed arrays, the same fields as [`Records`].
#[derive(Serialize)]
struct RecordsRef<'a, A> {
    pairs: &'a [Pair<A>],
    contacts: &'a [Contact],
}

impl<A: BodyId + Serialize> Serialize for ContactTable<A> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        RecordsRef {
            pairs: &self.pairs,
            contacts: &self.contacts,
        }
        .serialize(s)
    }
}

impl<A: BodyId> TryFrom<Records<A>> for ContactTable<A> {
    type Error = String;

    fn try_from(r: Records<A>) -> Result<Self, String> {
        Self::checked(r.pairs, r.contacts)
    }
}

/// Whether `pairs` are strictly increasing, and ordered `i < j` between discs.
fn check_order<A: BodyId>(pairs: &[Pair<A>]) -> Result<(), String> {
    if let Some(k) = pairs.windows(2).position(|w| w[0] >= w[1]) {
        return Err(format!(
            "contact table out of order at pair {}: {:?} after {:?}",
            k + 1,
            pairs[k + 1],
            pairs[k]
        ));
    }
    if A::DISC
        && let Some(p) = pairs.iter().find(|p| p.i.index() >= p.j.index())
    {
        return Err(format!("contact pair {p:?} is not ordered i < j"));
    }
    Ok(())
}

impl<A: BodyId> Default for ContactTable<A> {
    fn default() -> Self {
        Self::from_sorted(Vec::new(), Vec::new())
    }
}

impl<A: BodyId> PartialEq for ContactTable<A> {
    fn eq(&self, other: &Self) -> bool {
        self.pairs == other.pairs && self.contacts == other.contacts
    }
}

/// A revision no table of this process has had.
fn new_revision() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

impl<A: BodyId> ContactTable<A> {
    /// The table of these pairs and records, if there is one record per pair and the pairs
    /// are in order. Checked whenever the pairs change, in every build, since the disc pass
    /// reads discs unchecked on the bound taken here; it costs one pass over the pairs at a
    /// refresh or a file read.
    fn checked(pairs: Vec<Pair<A>>, contacts: Vec<Contact>) -> Result<Self, String> {
        if pairs.len() != contacts.len() {
            return Err(format!(
                "contact table of {} pairs but {} records",
                pairs.len(),
                contacts.len()
            ));
        }
        check_order(&pairs)?;
        let bound = |max: Option<usize>| max.map_or(0, |m| m + 1);
        Ok(ContactTable {
            disc_bound: bound(pairs.iter().map(|p| p.j.index()).max()),
            first_bound: bound(pairs.iter().map(|p| p.i.index()).max()),
            revision: new_revision(),
            pairs,
            contacts,
        })
    }

    /// The table of pairs the code itself put in order; panics if they are not.
    fn from_sorted(pairs: Vec<Pair<A>>, contacts: Vec<Contact>) -> Self {
        Self::checked(pairs, contacts)
            .unwrap_or_else(|e| panic!("a contact table needs its pairs in order: {e}"))
    }

    /// Merges the fresh records of a neighbour refresh (one per pair, in any order): a pair
    /// found in both keeps its old record (history); an old intact bond is kept even when its
    /// pair is not among the fresh ones; every other old record is dropped.
    ///
    /// # Panics
    /// If `fresh` holds a pair twice, or a disc pair not ordered `i < j`.
    pub fn merge(&mut self, mut fresh: Vec<(Pair<A>, Contact)>) {
        fresh.sort_unstable_by_key(|(p, _)| *p);
        let mut pairs = Vec::with_capacity(fresh.len());
        let mut contacts = Vec::with_capacity(fresh.len());
        let mut keep = |p: Pair<A>, c: Contact| {
            pairs.push(p);
            contacts.push(c);
        };
        let old = self.pairs.iter().copied();
        let mut old = old.zip(self.contacts.iter().copied()).peekable();
        for (p, c) in fresh {
            while let Some((q, prev)) = old.next_if(|(q, _)| *q < p) {
                if prev.is_bonded() {
                    keep(q, prev);
                }
            }
            match old.next_if(|(q, _)| *q == p) {
                Some((_, prev)) => keep(p, prev),
                None => keep(p, c),
            }
        }
        old.filter(|(_, c)| c.is_bonded())
            .for_each(|(q, c)| keep(q, c));
        *self = Self::from_sorted(pairs, contacts);
    }

    /// Number of records.
    #[inline]
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// Whether the table holds no record.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// The pairs, in order.
    #[inline]
    pub fn pairs(&self) -> &[Pair<A>] {
        &self.pairs
    }

    /// The records, in the pairs' order.
    #[inline]
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// The pairs, and the records to change.
    #[inline]
    pub fn records_mut(&mut self) -> (&[Pair<A>], &mut [Contact]) {
        (&self.pairs, &mut self.contacts)
    }

    /// Each pair with its record, in order.
    pub fn iter(&self) -> impl DoubleEndedIterator<Item = (Pair<A>, &Contact)> + '_ {
        self.pairs.iter().copied().zip(&self.contacts)
    }

    /// Each pair with its record to change, in order.
    pub fn iter_mut(&mut self) -> impl DoubleEndedIterator<Item = (Pair<A>, &mut Contact)> + '_ {
        self.pairs.iter().copied().zip(&mut self.contacts)
    }

    /// One past the largest disc index of any pair: the table reads discs `0..disc_bound()`.
    #[inline]
    pub fn disc_bound(&self) -> usize {
        self.disc_bound
    }

    /// One past the largest first-body index of any pair.
    #[inline]
    pub fn first_bound(&self) -> usize {
        self.first_bound
    }

    /// Unique in this process to the table's current pairs: a layout built for one revision
    /// fits every table that has it.
    #[inline]
    pub fn revision(&self) -> u64 {
        self.revision
    }
}

/// Bond bookkeeping over a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct BondCounts {
    /// Disc–disc contacts (gap below the bonding gap) when bonds were installed.
    pub contacts_at_bonding: usize,
    /// Bonds installed.
    pub installed: usize,
    /// Installed bonds that spanned a positive gap.
    pub spanning_gap: usize,
    /// Bonds broken in tension.
    pub broken_tension: usize,
    /// Bonds broken in shear.
    pub broken_shear: usize,
    /// Bonds born on contacts that formed after installation (`bond_new_contacts`); not in
    /// the bond rate.
    #[serde(default)]
    pub formed: usize,
    /// Grain–membrane bonds (`boundary.lateral.bond_grains`); not in the bond rate.
    #[serde(default)]
    pub membrane: usize,
}

impl BondCounts {
    /// Bonds still intact: those installed, born and tying the membrane, less the broken.
    pub fn intact(&self) -> usize {
        self.installed + self.formed + self.membrane - self.broken_tension - self.broken_shear
    }

    /// Counts one break.
    pub fn record(&mut self, mode: BreakMode) {
        match mode {
            BreakMode::Tension => self.broken_tension += 1,
            BreakMode::Shear => self.broken_shear += 1,
        }
    }

    /// Adds the breaks and births counted in `other` (counted apart, e.g. by one chunk of
    /// contacts).
    pub fn add_breaks(&mut self, other: &BondCounts) {
        self.broken_tension += other.broken_tension;
        self.broken_shear += other.broken_shear;
        self.formed += other.formed;
    }
}
