//! What each contact sub-model does to the paper's studies (the sub-models issue;
//! docs/reproduction.md, "Beyond the paper: contact sub-models"). On the Table 7 set
//! (`sec3_4_bond_rate`'s scene, σ3 = 100–400 kPa), at BR 1, 0.6, 0.2 and 0 (unbonded), each
//! sub-model is varied alone — rolling resistance μ_r 0.1 and 0.3, Mohr–Coulomb bonds φ_b 20°
//! and 35°, strength scatter cv 0.3 — and then in combination: each sub-model at the level
//! that met the most targets alone (or `--combination`). The targets:
//!
//! - the unbonded specimen's φ in 25–35° at fric 0.6 (real compacted loess);
//! - φ at BR 1 within 6° of φ at BR 0.2 (φ barely moves over wet–dry cycles);
//! - c falling monotonically with BR (1 → 0.6 → 0.2 → 0);
//! - strain-hardening curves at BR ≤ 0.6 (the paper's lab curves).
//!
//! A variant of a bond sub-model alone (Mohr–Coulomb bonds, scatter) takes the paper's law's
//! unbonded row: at BR 0 it has no bond to act on, and is not run again.
//!
//! Prints c, φ, the curve types and the mean strain at peak for every BR beside the paper's
//! Table 7, and which targets each variant meets; writes `submodels.csv`.
//!
//! `cargo run --release --example sec5_submodels [-- --quick] [--only paper,rolling_0.1]
//! [--combination 'rolling=Linear(mu_r: 0.3),shear_strength=MohrCoulomb(phi_b_deg: 35)']`

mod common;

use clap::Parser;
use loess_dem::analysis::curves::CurveType;
use loess_dem::error::{Error, Result};
use loess_dem::output::folders::SweepFolder;
use loess_dem::report::Summary;
use loess_dem::scene::{SweepMode, SweepParameter, overrides};
use loess_dem::sweep::{CaseResult, SweepReport};
use loess_dem::tables::Table;
use std::path::{Path, PathBuf};

/// Options: a paper example's, the variants to run, and the combination.
#[derive(Debug, Parser)]
struct Args {
    #[command(flatten)]
    common: common::Args,
    /// Run only these variants (comma-separated ids) [default: all, the combination last].
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// The combination's overrides, `key=value` separated by `;` [default: each sub-model at
    /// its level that met the most targets alone].
    #[arg(long)]
    combination: Option<String>,
}

/// The bond rates of the study: Table 7's ends and middle, and the unbonded specimen.
const BOND_RATES: [f64; 4] = [1.0, 0.6, 0.2, 0.0];

/// One variant: its id, the sub-model it belongs to, and its scene overrides.
#[derive(Debug, Clone)]
struct Variant {
    id: String,
    slot: &'static str,
    set: Vec<String>,
}

impl Variant {
    fn new(id: &str, slot: &'static str, set: &[&str]) -> Self {
        Variant {
            id: id.into(),
            slot,
            set: set.iter().map(|s| s.to_string()).collect(),
        }
    }
}

/// The one-at-a-time variants, the paper's law first.
fn variants() -> Vec<Variant> {
    vec![
        Variant::new("paper", "none", &[]),
        Variant::new("rolling_0.1", "rolling", &["rolling=Linear(mu_r: 0.1)"]),
        Variant::new("rolling_0.3", "rolling", &["rolling=Linear(mu_r: 0.3)"]),
        Variant::new(
            "phi_b_20",
            "shear_strength",
            &["shear_strength=MohrCoulomb(phi_b_deg: 20.0)"],
        ),
        Variant::new(
            "phi_b_35",
            "shear_strength",
            &["shear_strength=MohrCoulomb(phi_b_deg: 35.0)"],
        ),
        Variant::new(
            "scatter_0.3",
            "strength_scatter",
            &["strength_scatter=Normal(cv: 0.3)"],
        ),
    ]
}

/// What one variant gave at one bond rate.
#[derive(Debug, Clone, Default)]
struct Row {
    cohesion: Option<f64>,
    phi: Option<f64>,
    /// One letter per pressure: `H`ardening or `S`oftening.
    curves: String,
    hardening: bool,
    /// Mean axial strain at the strength, over the pressures.
    strain_at_peak: Option<f64>,
}

impl Row {
    fn of(case: Option<&CaseResult>, out: &Path) -> Row {
        let Some(case) = case else {
            return Row::default();
        };
        let tests = Summary::read(&SweepFolder::new(out).case(&case.folder).summary())
            .map(|s| s.tests)
            .unwrap_or_default();
        let curves: String = tests
            .iter()
            .map(|t| match t.curve_type {
                CurveType::Hardening => 'H',
                CurveType::Softening => 'S',
            })
            .collect();
        let strains: Vec<f64> = tests.iter().map(|t| t.strain_at_strength).collect();
        Row {
            cohesion: case.cohesion_kpa,
            phi: case.friction_angle_deg,
            hardening: !curves.is_empty() && curves.chars().all(|c| c == 'H'),
            curves,
            strain_at_peak: (!strains.is_empty())
                .then(|| strains.iter().sum::<f64>() / strains.len() as f64),
        }
    }
}

/// One variant's rows, by [`BOND_RATES`].
#[derive(Debug, Clone)]
struct Outcome {
    rows: Vec<Row>,
}

/// The targets, by name, and whether an outcome meets each.
const TARGETS: [&str; 4] = [
    "unbonded φ 25–35°",
    "|φ(1) − φ(0.2)| ≤ 6°",
    "c falls with BR",
    "hardening at BR ≤ 0.6",
];

impl Outcome {
    fn at(&self, br: f64) -> &Row {
        &self.rows[BOND_RATES
            .iter()
            .position(|&b| b == br)
            .expect("a study BR")]
    }

    fn targets(&self) -> [bool; 4] {
        let phi = |br| self.at(br).phi;
        let c: Vec<Option<f64>> = BOND_RATES.iter().map(|&b| self.at(b).cohesion).collect();
        [
            phi(0.0).is_some_and(|p| (25.0..=35.0).contains(&p)),
            matches!((phi(1.0), phi(0.2)), (Some(a), Some(b)) if (a - b).abs() <= 6.0),
            c.windows(2)
                .all(|w| matches!((w[0], w[1]), (Some(a), Some(b)) if a > b)),
            self.at(0.6).hardening && self.at(0.2).hardening,
        ]
    }

    fn met(&self) -> usize {
        self.targets().iter().filter(|t| **t).count()
    }
}

/// The slots of the bond's sub-models: at BR 0 there is no bond for them to act on, so a
/// variant of one of them alone has the paper's law's unbonded row, not run again.
const BOND_SLOTS: [&str; 2] = ["shear_strength", "strength_scatter"];

/// The Table 7 scene with the reduced size, the variant and the --set overrides, swept
/// over [`BOND_RATES`]; BR 0 is `unbonded` (the paper's law's row), where given, for a
/// variant of a bond sub-model.
fn run(args: &Args, v: &Variant, out: &Path, unbonded: Option<&Row>) -> Result<Outcome> {
    let unbonded = unbonded.filter(|_| BOND_SLOTS.contains(&v.slot));
    let rates: Vec<f64> = (BOND_RATES.iter().copied())
        .filter(|&br| br > 0.0 || unbonded.is_none())
        .collect();
    let path = args.common.paper_scene("sec3_4_bond_rate");
    let mut scene = args.common.scene(&path)?;
    for s in &v.set {
        overrides::apply(&mut scene, s, &path)?;
    }
    let sweep = scene.sweep.get_or_insert_with(Default::default);
    sweep.mode = SweepMode::Grid;
    sweep.parameters = vec![SweepParameter {
        key: "bond_rate".into(),
        values: rates,
    }];
    let dir = out.join(&v.id);
    let report: SweepReport = args.common.sweep(&scene, &path, &dir)?;
    let case = |br: f64| {
        report
            .cases
            .iter()
            .find(|c| c.error.is_none() && c.case.values == [br])
    };
    Ok(Outcome {
        rows: BOND_RATES
            .iter()
            .map(|&br| match unbonded {
                Some(row) if br == 0.0 => row.clone(),
                _ => Row::of(case(br), &dir),
            })
            .collect(),
    })
}

/// The combination: `--combination`, or for each sub-model its variant that met the most
/// targets alone (the first on a tie; none if none beat the paper's law).
fn combination(args: &Args, ran: &[(Variant, Outcome)]) -> Option<Variant> {
    if let Some(text) = &args.combination {
        let set: Vec<&str> = text.split(';').map(str::trim).collect();
        return Some(Variant::new("combination", "all", &set));
    }
    let paper = ran.iter().find(|(v, _)| v.slot == "none")?.1.met();
    let mut set = Vec::new();
    for slot in ["rolling", "shear_strength", "strength_scatter"] {
        let best = ran
            .iter()
            .filter(|(v, _)| v.slot == slot)
            .max_by_key(|(v, o)| (o.met(), std::cmp::Reverse(v.id.clone())));
        if let Some((v, o)) = best
            && o.met() > paper
        {
            set.extend(v.set.iter().cloned());
        }
    }
    let set: Vec<&str> = set.iter().map(String::as_str).collect();
    (!set.is_empty()).then(|| Variant::new("combination", "all", &set))
}

fn fmt(v: Option<f64>, digits: usize) -> String {
    v.map_or("—".into(), |x| format!("{x:.digits$}"))
}

fn print(paper: &Table, ran: &[(Variant, Outcome)]) {
    let t7 = |br: f64, col: &str| -> Option<f64> {
        let k = paper.columns.iter().position(|c| c == col)?;
        paper
            .rows
            .iter()
            .find(|r| (r[0] - br).abs() < 1e-9)
            .map(|r| r[k])
    };
    println!(
        "\n| variant | overrides | BR | c [kPa] | c paper | φ [°] | φ paper | curves 100–400 kPa | strain at peak |"
    );
    println!("|{}", " --- |".repeat(9));
    for (v, o) in ran {
        for (&br, row) in BOND_RATES.iter().zip(&o.rows) {
            println!(
                "| {} | {} | {br} | {} | {} | {} | {} | {} | {} |",
                v.id,
                v.set.join(", "),
                fmt(row.cohesion, 1),
                fmt(t7(br, "cohesion_kpa"), 1),
                fmt(row.phi, 1),
                fmt(t7(br, "friction_angle_deg"), 2),
                if row.curves.is_empty() {
                    "—"
                } else {
                    &row.curves
                },
                row.strain_at_peak
                    .map_or("—".into(), |s| format!("{:.2} %", 100.0 * s)),
            );
        }
    }
    println!("\n| variant | {} | met |", TARGETS.join(" | "));
    println!("|{}", " --- |".repeat(TARGETS.len() + 2));
    for (v, o) in ran {
        let marks: Vec<&str> = o
            .targets()
            .iter()
            .map(|t| if *t { "yes" } else { "no" })
            .collect();
        println!("| {} | {} | {} of 4 |", v.id, marks.join(" | "), o.met());
    }
}

fn write_csv(path: &Path, ran: &[(Variant, Outcome)]) -> Result<()> {
    let mut text = String::from(
        "variant,overrides,bond_rate,cohesion_kpa,friction_angle_deg,curves,strain_at_peak\n",
    );
    for (v, o) in ran {
        for (&br, row) in BOND_RATES.iter().zip(&o.rows) {
            let opt = |x: Option<f64>| x.map_or(String::new(), |x| format!("{x}"));
            text.push_str(&format!(
                "{},\"{}\",{br},{},{},{},{}\n",
                v.id,
                v.set.join("; "),
                opt(row.cohesion),
                opt(row.phi),
                row.curves,
                opt(row.strain_at_peak)
            ));
        }
    }
    loess_dem::output::write_text(path, &text)
}

fn main() -> Result<()> {
    let args = Args::parse();
    let out: PathBuf = args.common.out("sec5_submodels");
    let paper = Table::paper("table7_bond_rate_mohr_coulomb.csv")?;
    let start = std::time::Instant::now();
    let wanted = |id: &str| args.only.is_empty() || args.only.iter().any(|o| o == id);
    let mut ran = Vec::new();
    for v in variants().into_iter().filter(|v| wanted(&v.id)) {
        println!("{}: {}", v.id, v.set.join(", "));
        let paper = ran
            .iter()
            .find(|(p, _): &&(Variant, Outcome)| p.slot == "none");
        let unbonded = paper.map(|(_, o)| o.at(0.0).clone());
        let outcome = run(&args, &v, &out, unbonded.as_ref())?;
        ran.push((v, outcome));
    }
    if wanted("combination") {
        match combination(&args, &ran) {
            Some(v) => {
                println!("combination: {}", v.set.join(", "));
                let outcome = run(&args, &v, &out, None)?;
                ran.push((v, outcome));
            }
            None => println!("combination: no sub-model met more targets than the paper's law"),
        }
    }
    print(&paper, &ran);
    write_csv(&out.join("submodels.csv"), &ran)?;
    println!(
        "\nran {} variants in {:.1} min; outputs in {}",
        ran.len(),
        start.elapsed().as_secs_f64() / 60.0,
        out.display()
    );
    let rows = ran.iter().flat_map(|(_, o)| &o.rows);
    match rows.clone().filter(|r| r.curves.is_empty()).count() {
        0 => Ok(()),
        failed => Err(Error::CasesFailed {
            failed,
            total: rows.count(),
        }),
    }
}
