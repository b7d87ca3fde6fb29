//! The paper's parameter studies (SPEC §6): each study's sweep scene, the reference table it is
//! compared with, and the comparison itself: our value beside the paper's for every case, the
//! fitted lines the paper reports, and the figures.
//!
//! The sweep is run by [`crate::sweep`]; this module only reads its report and the paper's
//! tables ([`crate::tables::Table::paper`]), so a study can be compared again without
//! rerunning it.

pub mod compare;
pub mod figures;
pub mod reference;

pub use compare::Comparison;

/// A quantity a study compares; its name is the stem of the `paper_table.csv` columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Macroscopic modulus of the first test \[kPa\].
    Modulus,
    /// Strength of the first test (the peak for a softening curve) \[kPa\].
    Strength,
    /// Mohr–Coulomb cohesion \[kPa\].
    Cohesion,
    /// Mohr–Coulomb friction angle [°].
    FrictionAngle,
    /// Wall time of the case \[min\] (the paper's PFC time, Table 9; different machines).
    Minutes,
}

impl Quantity {
    /// Column name in the comparison table.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Modulus => "modulus_kpa",
            Quantity::Strength => "strength_kpa",
            Quantity::Cohesion => "cohesion_kpa",
            Quantity::FrictionAngle => "friction_angle_deg",
            Quantity::Minutes => "minutes",
        }
    }

    /// Axis label in the figures.
    pub fn label(self) -> &'static str {
        match self {
            Quantity::Modulus => "macroscopic modulus E [kPa]",
            Quantity::Strength => "peak strength [kPa]",
            Quantity::Cohesion => "cohesion c [kPa]",
            Quantity::FrictionAngle => "friction angle φ [°]",
            Quantity::Minutes => "wall time [min]",
        }
    }
}

/// Where a study's paper values come from: one table, for the cases it applies to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// File name of the paper's table ([`crate::tables::Table::paper`]).
    pub file: &'static str,
    /// The table applies to cases whose swept `key` equals `value` (e.g. Table 3 per bond rate).
    pub when: &'static [(&'static str, f64)],
    /// Swept key, the column holding it, and the factor from that column to scene units.
    pub keys: &'static [(&'static str, &'static str, f64)],
    /// Quantity, the column holding it, and the factor from that column to our units.
    pub values: &'static [(Quantity, &'static str, f64)],
}

/// One of the paper's studies.
#[derive(Debug, Clone, Copy)]
pub struct Study {
    /// Name of the study, of its example and of its scene `scenes/paper/<id>.ron`.
    pub id: &'static str,
    /// The keys its sweep varies, in order ([`Study::layout`] reads the values by position).
    pub keys: &'static [&'static str],
    /// Caption: paper section, what is varied, the tables.
    pub title: &'static str,
    /// Quantities compared, in table order; each gets a panel of the figure.
    pub quantities: &'static [Quantity],
    /// The paper's tables.
    pub references: &'static [Reference],
    /// Label of the figure's horizontal axis.
    pub x_label: &'static str,
    /// The series a case belongs to and its abscissa there, from its swept values (a
    /// baseline case may belong to several series).
    pub layout: fn(&[f64]) -> Vec<(String, f64)>,
    /// Whether the paper reports a fitted straight line of the first quantity (Tables 2, 5).
    pub linear_fit: bool,
}

/// A case drawn against its only swept value, in one series.
fn single(v: &[f64]) -> Vec<(String, f64)> {
    vec![(String::new(), v[0])]
}

/// §3.2.2: a case lowers cb_tens (`v[0]`) or cb_shears (`v[1]`) from 500 kPa; the case with
/// both at 500 kPa starts both series.
fn lowered(v: &[f64]) -> Vec<(String, f64)> {
    let tens = ("lower cb_tens".to_string(), v[0]);
    let shears = ("lower cb_shears".to_string(), v[1]);
    if v[0] < v[1] {
        vec![tens]
    } else if v[1] < v[0] {
        vec![shears]
    } else {
        vec![tens, shears]
    }
}

/// 1e5 kPa, the unit of the paper's moduli.
const E5: f64 = 1e5;

/// The seven studies of SPEC §6 (the paper's §3), in the paper's order.
pub const STUDIES: [Study; 7] = [
    Study {
        id: "sec3_1_1_emod",
        keys: &["bond_rate", "emod_kpa"],
        title: "§3.1.1 modulus against Emod at bond rates 1.0, 0.8, 0.4 (Tables 2, 3)",
        quantities: &[Quantity::Modulus, Quantity::Strength],
        references: &[
            Reference {
                file: "table2_emod_modulus_br100.csv",
                when: &[("bond_rate", 1.0)],
                keys: &[("emod_kpa", "emod_1e5_kpa", E5)],
                values: &[(Quantity::Modulus, "macro_modulus_1e5_kpa", E5)],
            },
            Reference {
                file: "table3_emod_modulus_br80_br40.csv",
                when: &[("bond_rate", 0.8)],
                keys: &[("emod_kpa", "emod_1e5_kpa", E5)],
                values: &[(Quantity::Modulus, "macro_modulus_br80_1e5_kpa", E5)],
            },
            Reference {
                file: "table3_emod_modulus_br80_br40.csv",
                when: &[("bond_rate", 0.4)],
                keys: &[("emod_kpa", "emod_1e5_kpa", E5)],
                values: &[(Quantity::Modulus, "macro_modulus_br40_1e5_kpa", E5)],
            },
        ],
        x_label: "Emod [kPa]",
        layout: |v| vec![(format!("BR {}", v[0]), v[1])],
        linear_fit: true,
    },
    Study {
        id: "sec3_1_2_kratio",
        keys: &["kratio"],
        title: "§3.1.2 modulus against kratio (Table 4)",
        quantities: &[Quantity::Modulus, Quantity::Strength],
        references: &[Reference {
            file: "table4_kratio_modulus.csv",
            when: &[],
            keys: &[("kratio", "kratio", 1.0)],
            values: &[(Quantity::Modulus, "macro_modulus_1e5_kpa", E5)],
        }],
        x_label: "kratio = kn/ks",
        layout: single,
        linear_fit: false,
    },
    Study {
        id: "sec3_2_1_proportional_strength",
        keys: &["cb_tens_kpa", "cb_shears_kpa"],
        title: "§3.2.1 peak strength against the bond strengths cb_tens = cb_shears (Table 5)",
        quantities: &[Quantity::Strength, Quantity::Modulus],
        references: &[Reference {
            file: "table5_strength_peak.csv",
            when: &[],
            keys: &[
                ("cb_tens_kpa", "cb_tens_kpa", 1.0),
                ("cb_shears_kpa", "cb_shears_kpa", 1.0),
            ],
            values: &[(Quantity::Strength, "peak_strength_kpa", 1.0)],
        }],
        x_label: "cb_tens = cb_shears [kPa]",
        layout: single,
        linear_fit: true,
    },
    Study {
        id: "sec3_2_2_relative_strength",
        keys: &["cb_tens_kpa", "cb_shears_kpa"],
        title: "§3.2.2 peak strength when one bond strength is lowered (Figure 10)",
        quantities: &[Quantity::Strength, Quantity::Modulus],
        references: &[],
        x_label: "the lowered bond strength [kPa]",
        layout: lowered,
        linear_fit: false,
    },
    Study {
        id: "sec3_3_friction",
        keys: &["fric"],
        title: "§3.3 Mohr–Coulomb parameters against the friction coefficient (Table 6)",
        quantities: &[Quantity::Cohesion, Quantity::FrictionAngle],
        references: &[Reference {
            file: "table6_friction_mohr_coulomb.csv",
            when: &[],
            keys: &[("fric", "fric", 1.0)],
            values: &[
                (Quantity::Cohesion, "cohesion_kpa", 1.0),
                (Quantity::FrictionAngle, "friction_angle_deg", 1.0),
            ],
        }],
        x_label: "friction coefficient fric",
        layout: single,
        linear_fit: false,
    },
    Study {
        id: "sec3_4_bond_rate",
        keys: &["bond_rate"],
        title: "§3.4 Mohr–Coulomb parameters against the bond rate (Table 7)",
        quantities: &[Quantity::Cohesion, Quantity::FrictionAngle],
        references: &[Reference {
            file: "table7_bond_rate_mohr_coulomb.csv",
            when: &[],
            keys: &[("bond_rate", "bond_rate", 1.0)],
            values: &[
                (Quantity::Cohesion, "cohesion_kpa", 1.0),
                (Quantity::FrictionAngle, "friction_angle_deg", 1.0),
            ],
        }],
        x_label: "bond rate BR",
        layout: single,
        linear_fit: false,
    },
    Study {
        id: "sec3_5_loading_rate",
        keys: &["loading_rate_m_s"],
        title: "§3.5 Mohr–Coulomb parameters and cost against the loading rate (Table 9)",
        quantities: &[
            Quantity::Cohesion,
            Quantity::FrictionAngle,
            Quantity::Minutes,
        ],
        references: &[Reference {
            file: "table9_loading_rate.csv",
            when: &[],
            keys: &[("loading_rate_m_s", "loading_rate_m_s", 1.0)],
            values: &[
                (Quantity::Cohesion, "cohesion_kpa", 1.0),
                (Quantity::FrictionAngle, "friction_angle_deg", 1.0),
                (Quantity::Minutes, "pfc_time_min", 1.0),
            ],
        }],
        x_label: "loading rate [m/s]",
        layout: single,
        linear_fit: false,
    },
];

/// The study named `id`.
pub fn study(id: &str) -> Option<&'static Study> {
    STUDIES.iter().find(|s| s.id == id)
}
