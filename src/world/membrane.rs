//! The flexible membrane: on each lateral side a chain of small discs (SPEC §3), in one of two
//! kinds.
//!
//! - **Prescribed** (the default; SPEC §3 departure, stated in docs/scene.md): every membrane
//!   disc follows the platens vertically, at a fixed fraction of the height between them, and
//!   is free laterally. Neighbours are joined by a soft lateral link, so the membrane transmits
//!   Eq. 14's pressure rather than carrying load of its own, as a latex membrane in the lab.
//! - **Carrying** (PFC's chain of bonded balls): neighbours are joined by bonded contacts with
//!   normal and shear springs ([`Chain::links`]), the end discs are fixed to the platens and
//!   move with them, the other discs move freely, and the chain's axial force enters the
//!   platen reaction (the floors issue, docs/reproduction.md).

use crate::world::contacts::Contact;
use serde::{Deserialize, Serialize};

/// Links of a membrane disc: to its neighbours below and above.
pub const LINKS: f64 = 2.0;

/// About how many discs the two chains of a specimen `height` high have, discs of `radius`
/// (for the run's estimate; the width does not enter in 2D).
pub fn count(_width: f64, height: f64, radius: f64) -> f64 {
    2.0 * (height / (2.0 * radius) + 2.0)
}

/// One chain of membrane discs, bottom to top.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Chain {
    /// −1 for the left side, +1 for the right: the sign of its outward normal's x.
    pub side: f64,
    /// Index of its first (bottom) disc in the disc set.
    pub first: usize,
    /// Fraction of the height between the platen faces at which each disc sits (every disc
    /// of a prescribed chain; the two end discs of a carrying one).
    pub fractions: Vec<f64>,
    /// Lateral force the grains press on this chain with in the last step \[N\].
    pub grain_force: f64,
    /// A carrying chain's links: link `k` is the bonded contact of discs `first + k` (body A)
    /// and `first + k + 1` (body B). Empty for a prescribed chain.
    pub links: Vec<Contact>,
}

impl Chain {
    /// Disc indices of the chain, bottom to top.
    pub fn discs(&self) -> std::ops::Range<usize> {
        self.first..self.first + self.fractions.len()
    }

    /// Whether the chain carries axial load through its links.
    pub fn carries(&self) -> bool {
        !self.links.is_empty()
    }

    /// Whether disc `k` is an end disc of a carrying chain: fixed to its platen, it moves
    /// with it.
    pub fn fixed_to_platen(&self, k: usize) -> bool {
        self.carries() && (k == self.first || k + 1 == self.discs().end)
    }

    /// Whether disc `k` of the chain has its height prescribed: every disc of a prescribed
    /// chain, the two end discs of a carrying one.
    pub fn prescribed(&self, k: usize) -> bool {
        !self.carries() || self.fixed_to_platen(k)
    }
}

/// Both membrane chains and their loading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Membrane {
    /// Left and right chains.
    pub chains: [Chain; 2],
    /// Membrane disc radius \[m\].
    pub radius: f64,
    /// Stiffness of the links between neighbours [N/m]: the lateral link of a prescribed
    /// chain, the stiffer spring of a carrying chain's links (for the time step).
    pub link_stiffness: f64,
    /// Dashpot coefficient of a prescribed chain's lateral links [N s/m]; internal to the
    /// chain, so it damps the chain's own waves without biasing the pressure it passes on.
    pub link_damping: f64,
    /// Confining pressure σ3 applied by Eq. 14 \[Pa\].
    pub pressure: f64,
    /// Links of the carrying chains broken so far.
    pub links_broken: usize,
    /// Whether the discs of a carrying chain turn: then its links are pin joints (contact
    /// bonds alone), else the shear springs of the links resist bending as well.
    pub discs_turn: bool,
}

impl Membrane {
    /// Whether the chains carry axial load through their links.
    pub fn carries(&self) -> bool {
        self.chains[0].carries()
    }

    /// Whether the membrane discs turn (only those of a carrying chain may).
    pub fn turns(&self) -> bool {
        self.carries() && self.discs_turn
    }
}
