//! The flexible membrane: on each lateral side a chain of small discs (SPEC §3).
//!
//! Decision (SPEC §3 departure, stated in docs/scene.md): every membrane disc follows the
//! platens vertically, at a fixed fraction of the height between them, and is free laterally.
//! SPEC attaches only the end discs; prescribing the height of all of them keeps the chain from
//! buckling as the specimen shortens by 15 %, which a chain of bonded discs would otherwise do.
//! Neighbours are joined by a soft lateral link, so the membrane transmits Eq. 14's pressure
//! rather than carrying load of its own.

use serde::{Deserialize, Serialize};

/// One chain of membrane discs, bottom to top.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Chain {
    /// −1 for the left side, +1 for the right: the sign of its outward normal's x.
    pub side: f64,
    /// Index of its first (bottom) disc in the disc set.
    pub first: usize,
    /// Fraction of the height between the platen faces at which each disc sits.
    pub fractions: Vec<f64>,
    /// Lateral force the grains press on this chain with in the last step \[N\].
    pub grain_force: f64,
}

impl Chain {
    /// Disc indices of the chain, bottom to top.
    pub fn discs(&self) -> std::ops::Range<usize> {
        self.first..self.first + self.fractions.len()
    }
}

/// Both membrane chains and their loading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Membrane {
    /// Left and right chains.
    pub chains: [Chain; 2],
    /// Membrane disc radius \[m\].
    pub radius: f64,
    /// Lateral link stiffness between neighbours [N/m].
    pub link_stiffness: f64,
    /// Dashpot coefficient of the links [N s/m]; internal to the chain, so it damps the
    /// chain's own waves without biasing the pressure it passes on.
    pub link_damping: f64,
    /// Confining pressure σ3 applied by Eq. 14 \[Pa\].
    pub pressure: f64,
}
