//! The persistent contact table: one record per neighbour pair, sorted, carrying the contact's
//! properties and history (shear force, bond state).

use serde::{Deserialize, Serialize};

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
    /// An intact contact bond.
    Intact {
        /// Reference gap: the bond is stress-free at this surface gap [m] (negative: an
        /// overlap).
        gap0: f64,
        /// Tensile strength as a force `cb_tens A_c` [N].
        tension: f64,
        /// Shear strength as a force `cb_shears A_c` [N].
        shear: f64,
    },
    /// A bond that broke, with how and at which step.
    Broken {
        /// Failure mode.
        mode: BreakMode,
        /// Step of the break.
        step: u64,
    },
}

/// One neighbour pair: disc–disc (`i < j`, disc indices) or wall–disc (`i` wall, `j` disc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// First body (smaller disc index, or the wall index).
    pub i: u32,
    /// Second body (a disc index).
    pub j: u32,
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
    /// Elastic normal force of the last step [N] (positive in compression).
    pub force_n: f64,
    /// Shear force along the tangent `perp(n)` [N], the incremental history.
    pub force_s: f64,
    /// Bond state.
    pub bond: Bond,
}

impl Contact {
    /// Whether this contact carries an intact bond.
    #[inline]
    pub fn is_bonded(&self) -> bool {
        matches!(self.bond, Bond::Intact { .. })
    }

    /// Sort key `(i, j)`.
    #[inline]
    pub fn key(&self) -> (u32, u32) {
        (self.i, self.j)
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
}

impl BondCounts {
    /// Bonds still intact.
    pub fn intact(&self) -> usize {
        self.installed - self.broken_tension - self.broken_shear
    }

    /// Counts one break.
    pub fn record(&mut self, mode: BreakMode) {
        match mode {
            BreakMode::Tension => self.broken_tension += 1,
            BreakMode::Shear => self.broken_shear += 1,
        }
    }

    /// Adds the breaks counted in `other` (counted apart, e.g. by one chunk of contacts).
    pub fn add_breaks(&mut self, other: &BondCounts) {
        self.broken_tension += other.broken_tension;
        self.broken_shear += other.broken_shear;
    }
}
