//! Where the paper's floors come from (the floors issue; docs/reproduction.md, "Where the
//! paper's floors come from"). The paper's Tables 3, 5, 6 and 7 carry about 170 kPa of
//! strength, and a modulus at BR 0.4, that no bond, friction or grain stiffness explains. This
//! study runs the cases that carry those floors under the default protocol and under each
//! hypothesis, and prints them beside the paper:
//!
//! - Table 5's peak extrapolated to zero bond strength (cb 500…200 kPa, σ3 = 0, fric 0);
//! - Table 3's BR 0.4 modulus against Emod (slope, intercept) and Table 2's intercept (BR 1);
//! - Table 6's c at fric 0.2, 0.6 and 0.8; Table 7's c(1.0)/c(0.2) and φ spread; Table 9's c
//!   at 0.1 and 0.02 m/s (the Table 8 set, σ3 = 100–400 kPa).
//!
//! With `--fit`, H1's free parameter, `k_l` as `axial_link_emod_kpa`, is fitted to Table 5's
//! floor alone by the calibration's search (`loess_dem::calibrate::search`, Brent), and the
//! other tables are predicted with it.
//!
//! `cargo run --release --example sec3_floors [-- --quick] [--only H1,H2] [--fit]`

mod common;

use clap::Parser;
use loess_dem::analysis::fit_line;
use loess_dem::calibrate::search::{self, Method, Objective, Settings};
use loess_dem::error::{Error, Result};
use loess_dem::scene::{Scene, SweepMode, SweepParameter, overrides};
use loess_dem::sweep::{CaseResult, SweepReport};
use loess_dem::tables::Table;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Options: a paper example's, and which hypotheses.
#[derive(Debug, Parser)]
struct Args {
    #[command(flatten)]
    common: common::Args,
    /// Run only these hypotheses (comma-separated ids: default, H1, H1pin, H1b, H2, H3, or a
    /// name given with --hypothesis) [default: all].
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// One more hypothesis, `NAME:key=value,key=value` (the combination that fits).
    #[arg(long = "hypothesis", value_name = "NAME:KEY=VALUE,...")]
    extra: Vec<String>,
    /// Fit H1's `axial_link_emod_kpa` to Table 5's floor, then predict the other tables.
    #[arg(long)]
    fit: bool,
    /// Most points the fit simulates.
    #[arg(long, default_value_t = 6)]
    fit_budget: usize,
    /// Run only the unconfined cases (Tables 2, 3, 5) or only the confined ones (Tables 6,
    /// 7, 9) [default: both].
    #[arg(long, value_parser = ["unconfined", "confined"])]
    group: Option<String>,
}

/// One protocol: its id, what it changes, and the scene overrides that make it.
#[derive(Debug, Clone)]
struct Hypothesis {
    id: String,
    title: String,
    set: Vec<String>,
}

impl Hypothesis {
    fn new(id: &str, title: &str, set: &[&str]) -> Self {
        Hypothesis {
            id: id.into(),
            title: title.into(),
            set: set.iter().map(|s| s.to_string()).collect(),
        }
    }

    /// `NAME:key=value,key=value` from the command line.
    fn parse(text: &str) -> Result<Self> {
        let (id, set) = text.split_once(':').ok_or_else(|| {
            Error::Calibration(format!("--hypothesis {text}: write NAME:key=value,..."))
        })?;
        Ok(Hypothesis {
            id: id.into(),
            title: set.into(),
            set: set.split(',').map(str::to_string).collect(),
        })
    }
}

/// The hypotheses of the issue, the default protocol first.
fn hypotheses() -> Vec<Hypothesis> {
    vec![
        Hypothesis::new("default", "the physical protocol", &[]),
        Hypothesis::new(
            "H1",
            "the membrane carries axial load (links bend, k_l = Emod · 1 m)",
            &["carries_axial_load=true"],
        ),
        Hypothesis::new(
            "H1pin",
            "the membrane carries axial load through pin joints (contact bonds alone)",
            &["carries_axial_load=true", "axial_links_bend=false"],
        ),
        Hypothesis::new(
            "H1b",
            "H1, and the grains bonded to the membrane",
            &["carries_axial_load=true", "bond_grains=true"],
        ),
        Hypothesis::new(
            "H2",
            "contacts that form during the test are born bonded",
            &["bond_new_contacts=true"],
        ),
        Hypothesis::new(
            "H3",
            "a large bonding gap (0.5 R), installed in PFC's absolute mode",
            &["bonding_gap_ratio=0.5", "absolute_install=true"],
        ),
    ]
}

/// The unconfined cases (`sec3_2_1_proportional_strength`'s scene: σ3 = 0, fric 0):
/// `(cb_tens = cb_shears [kPa], Emod [kPa], BR)`. Table 5's four strengths at Emod 5e5, BR 1;
/// Table 2's Emod 2e5 at BR 1 (with the first case, its two ends); Table 3's Emod 2e5 and
/// 5e5 at BR 0.4.
const UNCONFINED: [(f64, f64, f64); 7] = [
    (500.0, 5.0e5, 1.0),
    (400.0, 5.0e5, 1.0),
    (300.0, 5.0e5, 1.0),
    (200.0, 5.0e5, 1.0),
    (500.0, 2.0e5, 1.0),
    (500.0, 2.0e5, 0.4),
    (500.0, 5.0e5, 0.4),
];

/// The confined cases (`sec3_4_bond_rate`'s scene, the Table 8 set, σ3 = 100–400 kPa):
/// `(fric, BR, loading rate [m/s])`. Table 6 at fric 0.2, 0.6 and 0.8, Table 7 at BR 1.0 and
/// 0.2, Table 9 at 0.1 and 0.02 m/s; the Table 8 case (fric 0.6, BR 1, 0.02 m/s) is in all
/// three.
const CONFINED: [(f64, f64, f64); 5] = [
    (0.2, 1.0, 0.02),
    (0.6, 1.0, 0.02),
    (0.8, 1.0, 0.02),
    (0.6, 0.2, 0.02),
    (0.6, 1.0, 0.1),
];

/// A study's base scene with the reduced size, the hypothesis and the --set overrides, and
/// a Zip sweep over `keys` of `cases`.
fn scene(
    args: &Args,
    id: &str,
    set: &[String],
    keys: &[&str],
    cases: &[Vec<f64>],
) -> Result<(Scene, PathBuf)> {
    let path = args.common.paper_scene(id);
    let mut scene = args.common.scene(&path)?;
    for s in set {
        overrides::apply(&mut scene, s, &path)?;
    }
    let sweep = scene.sweep.get_or_insert_with(Default::default);
    sweep.mode = SweepMode::Zip;
    sweep.parameters = keys
        .iter()
        .enumerate()
        .map(|(k, key)| SweepParameter {
            key: key.to_string(),
            values: cases.iter().map(|c| c[k]).collect(),
        })
        .collect();
    Ok((scene, path))
}

/// The unconfined scene with a Zip sweep of `cases` (of [`UNCONFINED`]).
fn unconfined_scene(
    args: &Args,
    set: &[String],
    cases: &[(f64, f64, f64)],
) -> Result<(Scene, PathBuf)> {
    let values: Vec<Vec<f64>> = cases
        .iter()
        .map(|&(cb, e, br)| vec![cb, cb, e, br])
        .collect();
    scene(
        args,
        "sec3_2_1_proportional_strength",
        set,
        &["cb_tens_kpa", "cb_shears_kpa", "emod_kpa", "bond_rate"],
        &values,
    )
}

/// The case of `report` whose swept values are `values`, if it ran.
fn case<'a>(report: Option<&'a SweepReport>, values: &[f64]) -> Option<&'a CaseResult> {
    report?
        .cases
        .iter()
        .find(|c| c.error.is_none() && c.case.values == values)
}

/// The floors of one protocol, each `None` where a case failed or gave no value.
#[derive(Debug, Clone, Default)]
struct Floors {
    /// Table 5: slope and intercept \[kPa\] of the peak against the bond strength.
    t5: Option<(f64, f64)>,
    /// Table 2: slope and intercept \[1e5 kPa\] of E against Emod at BR 1.
    t2: Option<(f64, f64)>,
    /// Table 3: slope and intercept \[1e5 kPa\] of E against Emod at BR 0.4.
    t3: Option<(f64, f64)>,
    /// Table 6: c \[kPa\] and φ [°] at fric 0.2, 0.6, 0.8.
    t6: [Option<(f64, f64)>; 3],
    /// Table 7: c and φ at BR 1.0 and 0.2.
    t7: [Option<(f64, f64)>; 2],
    /// Table 9: c at 0.1 and 0.02 m/s.
    t9: [Option<f64>; 2],
    /// The cases' wall times, summed [min] (cases run side by side, one a thread).
    minutes: f64,
}

/// Unit of the paper's moduli.
const E5: f64 = 1e5;

/// Slope and intercept of a line through `points`.
fn line(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    fit_line(points).map(|(a, b, _)| (a, b))
}

impl Floors {
    /// Table 5's line from the unconfined report.
    fn table5(unconfined: Option<&SweepReport>) -> Option<(f64, f64)> {
        let points: Option<Vec<(f64, f64)>> = UNCONFINED[..4]
            .iter()
            .map(|&(cb, e, br)| {
                let c = case(unconfined, &[cb, cb, e, br])?;
                Some((cb, *c.strength_kpa.first()?))
            })
            .collect();
        line(&points?)
    }

    /// The floors from the two reports of a protocol.
    fn of(unconfined: Option<&SweepReport>, confined: Option<&SweepReport>) -> Self {
        let modulus = |cb: f64, e: f64, br: f64| {
            case(unconfined, &[cb, cb, e, br])?
                .modulus_kpa
                .map(|m| (e / E5, m / E5))
        };
        let moduli = |br: f64| -> Option<(f64, f64)> {
            line(&[modulus(500.0, 2.0e5, br)?, modulus(500.0, 5.0e5, br)?])
        };
        let mc = |fric: f64, br: f64, rate: f64| {
            let c = case(confined, &[fric, br, rate])?;
            Some((c.cohesion_kpa?, c.friction_angle_deg?))
        };
        Floors {
            t5: Self::table5(unconfined),
            t2: moduli(1.0),
            t3: moduli(0.4),
            t6: [0.2, 0.6, 0.8].map(|f| mc(f, 1.0, 0.02)),
            t7: [1.0, 0.2].map(|br| mc(0.6, br, 0.02)),
            t9: [0.1, 0.02].map(|v| mc(0.6, 1.0, v).map(|(c, _)| c)),
            minutes: [unconfined, confined]
                .iter()
                .flatten()
                .flat_map(|r| &r.cases)
                .map(|c| c.wall_seconds / 60.0)
                .sum(),
        }
    }

    /// The paper's, from its tables ([`Table::paper`]).
    fn paper() -> Result<Self> {
        let read = |name: &str| Table::paper(name).map(|t| t.rows);
        let row = |rows: &[Vec<f64>], x: f64| rows.iter().find(|r| r[0] == x).cloned();
        let t5 = read("table5_strength_peak.csv")?;
        let t2 = read("table2_emod_modulus_br100.csv")?;
        let t3 = read("table3_emod_modulus_br80_br40.csv")?;
        let t6 = read("table6_friction_mohr_coulomb.csv")?;
        let t7 = read("table7_bond_rate_mohr_coulomb.csv")?;
        let t9 = read("table9_loading_rate.csv")?;
        let pairs = |rows: &[Vec<f64>], x: usize, y: usize| -> Vec<(f64, f64)> {
            rows.iter().map(|r| (r[x], r[y])).collect()
        };
        let mc = |rows: &[Vec<f64>], x: f64| row(rows, x).map(|r| (r[1], r[2]));
        Ok(Floors {
            t5: line(&pairs(&t5, 0, 2)),
            t2: line(&pairs(&t2, 0, 1)),
            t3: line(&pairs(&t3, 0, 2)),
            t6: [0.2, 0.6, 0.8].map(|f| mc(&t6, f)),
            t7: [1.0, 0.2].map(|br| mc(&t7, br)),
            t9: [0.1, 0.02].map(|v| row(&t9, v).map(|r| r[1])),
            minutes: 0.0,
        })
    }

    /// Table 7's ratio c(1.0)/c(0.2).
    fn t7_ratio(&self) -> Option<f64> {
        Some(self.t7[0]?.0 / self.t7[1]?.0)
    }

    /// The spread of φ over Table 7's bond rates [°].
    fn t7_phi_spread(&self) -> Option<f64> {
        Some((self.t7[0]?.1 - self.t7[1]?.1).abs())
    }

    /// Mean c of Table 6's frictions.
    fn t6_mean_c(&self) -> Option<f64> {
        let c: Option<Vec<f64>> = self.t6.iter().map(|x| x.map(|(c, _)| c)).collect();
        c.map(|c| c.iter().sum::<f64>() / c.len() as f64)
    }

    /// The four floors the verdict compares: Table 5's intercept, Table 3's BR 0.4
    /// intercept, Table 6's mean c and Table 7's c at BR 0.2.
    fn floors(&self) -> [Option<f64>; 4] {
        [
            self.t5.map(|(_, b)| b),
            self.t3.map(|(_, b)| b),
            self.t6_mean_c(),
            self.t7[1].map(|(c, _)| c),
        ]
    }

    /// Whether these explain the paper's: every floor within × 1.5 of the paper's, Table 7's
    /// ratio in [1.2, 3.2] and its φ spread within 6°.
    fn explains(&self, paper: &Floors) -> bool {
        let within = self
            .floors()
            .iter()
            .zip(paper.floors())
            .all(|(ours, theirs)| match (ours, theirs) {
                (Some(o), Some(p)) => o / p >= 1.0 / 1.5 && o / p <= 1.5,
                _ => false,
            });
        let ratio = self.t7_ratio().is_some_and(|r| (1.2..=3.2).contains(&r));
        let spread = self.t7_phi_spread().is_some_and(|s| s <= 6.0);
        within && ratio && spread
    }

    /// The rows of the printed table, each a label and a value.
    fn rows(&self) -> Vec<(&'static str, Option<f64>)> {
        let c = |x: Option<(f64, f64)>| x.map(|v| v.0);
        let phi = |x: Option<(f64, f64)>| x.map(|v| v.1);
        vec![
            ("T5 floor: peak at cb 0 [kPa]", self.t5.map(|v| v.1)),
            ("T5 slope: peak / cb", self.t5.map(|v| v.0)),
            ("T2 slope, BR 1", self.t2.map(|v| v.0)),
            ("T2 intercept, BR 1 [1e5 kPa]", self.t2.map(|v| v.1)),
            ("T3 slope, BR 0.4", self.t3.map(|v| v.0)),
            ("T3 intercept, BR 0.4 [1e5 kPa]", self.t3.map(|v| v.1)),
            ("T6 c, fric 0.2 [kPa]", c(self.t6[0])),
            ("T6 c, fric 0.6 [kPa]", c(self.t6[1])),
            ("T6 c, fric 0.8 [kPa]", c(self.t6[2])),
            ("T6 φ, fric 0.2 [°]", phi(self.t6[0])),
            ("T6 φ, fric 0.8 [°]", phi(self.t6[2])),
            ("T7 c, BR 0.2 [kPa]", c(self.t7[1])),
            ("T7 c(1.0)/c(0.2)", self.t7_ratio()),
            ("T7 φ spread [°]", self.t7_phi_spread()),
            ("T9 c, 0.1 m/s [kPa]", self.t9[0]),
            ("T9 c, 0.02 m/s [kPa]", self.t9[1]),
        ]
    }
}

/// Runs the two sweeps of one protocol (with extra overrides `set`) into `out`.
fn run(args: &Args, set: &[String], out: &Path) -> Result<Floors> {
    let wanted = |g: &str| args.group.as_deref().is_none_or(|x| x == g);
    let u = if wanted("unconfined") {
        let (scene, path) = unconfined_scene(args, set, &UNCONFINED)?;
        Some(args.common.sweep(&scene, &path, &out.join("unconfined"))?)
    } else {
        None
    };
    let c = if wanted("confined") {
        let values: Vec<Vec<f64>> = CONFINED.iter().map(|&(f, br, v)| vec![f, br, v]).collect();
        let keys = ["fric", "bond_rate", "loading_rate_m_s"];
        let (scene, path) = scene(args, "sec3_4_bond_rate", set, &keys, &values)?;
        Some(args.common.sweep(&scene, &path, &out.join("confined"))?)
    } else {
        None
    };
    Ok(Floors::of(u.as_ref(), c.as_ref()))
}

/// Table 5's floor as H1 gives it at `axial_link_emod_kpa` values, for the calibration's
/// search: the misfit of a point is `|floor − paper| / paper`.
struct FloorFit<'a> {
    args: &'a Args,
    base: &'a [String],
    bounds: [f64; 2],
    target: f64,
    out: PathBuf,
    /// Every point simulated: `axial_link_emod_kpa` and the floor.
    log: Mutex<Vec<(f64, f64)>>,
}

impl FloorFit<'_> {
    fn value(&self, u: f64) -> f64 {
        // Log-uniform between the bounds: k_l spans orders of magnitude.
        let [lo, hi] = self.bounds;
        lo * (hi / lo).powf(u)
    }

    /// The unconfined Table 5 cases alone, at `emod` [kPa].
    fn floor(&self, emod: f64) -> Result<f64> {
        let mut set = self.base.to_vec();
        set.push(format!("axial_link_emod_kpa={emod:?}"));
        let (scene, path) = unconfined_scene(self.args, &set, &UNCONFINED[..4])?;
        let out = self.out.join(format!("emod_{emod:.4e}"));
        let report = self.args.common.sweep(&scene, &path, &out)?;
        Floors::table5(Some(&report))
            .map(|(_, b)| b)
            .ok_or_else(|| Error::Calibration(format!("no Table 5 line at {emod} kPa")))
    }
}

impl Objective for FloorFit<'_> {
    fn misfits(&self, points: &[Vec<f64>]) -> Result<Vec<f64>> {
        points
            .iter()
            .map(|u| {
                let emod = self.value(u[0]);
                let floor = self.floor(emod)?;
                println!("  fit: axial_link_emod_kpa {emod:.4e} gives a floor of {floor:.1} kPa");
                self.log
                    .lock()
                    .expect("one writer at a time")
                    .push((emod, floor));
                Ok((floor - self.target).abs() / self.target)
            })
            .collect()
    }
}

/// Fits H1's `axial_link_emod_kpa` to Table 5's floor: returns the best value.
fn fit(args: &Args, h1: &Hypothesis, paper: &Floors, out: &Path) -> Result<f64> {
    let target = paper.t5.map(|(_, b)| b).expect("Table 5 has its line");
    let objective = FloorFit {
        args,
        base: &h1.set,
        bounds: [1.0e4, 2.0e5],
        target,
        out: out.join("fit"),
        log: Mutex::new(Vec::new()),
    };
    let settings = Settings {
        dims: 1,
        start_points: 3.min(args.fit_budget),
        budget: args.fit_budget,
        resolution: 0.01,
        tolerance: 0.002,
        seed: 1,
        method: Method::Brent,
    };
    search::run(&settings, &objective)?;
    let log = objective.log.into_inner().expect("the search is done");
    let (emod, floor) = log
        .iter()
        .copied()
        .min_by(|a, b| (a.1 - target).abs().total_cmp(&(b.1 - target).abs()))
        .expect("the fit simulated a point");
    println!(
        "fit: axial_link_emod_kpa = {emod:.4e} kPa gives Table 5's floor {floor:.1} kPa (paper {target:.1})"
    );
    Ok(emod)
}

fn fmt(v: Option<f64>) -> String {
    match v {
        Some(x) if x.abs() >= 100.0 => format!("{x:.0}"),
        Some(x) if x.abs() >= 1.0 => format!("{x:.2}"),
        Some(x) => format!("{x:.3}"),
        None => "—".into(),
    }
}

fn main() -> Result<()> {
    let args = Args::parse();
    let paper = Floors::paper()?;
    let out = args.common.out("sec3_floors");
    let mut all = hypotheses();
    for h in &args.extra {
        all.push(Hypothesis::parse(h)?);
    }
    if args.fit {
        let h1 = all
            .iter()
            .find(|h| h.id == "H1")
            .expect("H1 is listed")
            .clone();
        let emod = fit(&args, &h1, &paper, &out)?;
        let mut fitted = h1.clone();
        fitted.id = "H1fit".into();
        fitted.title =
            format!("H1 with k_l fitted to Table 5's floor: axial_link_emod_kpa {emod:.4e}");
        fitted.set.push(format!("axial_link_emod_kpa={emod:?}"));
        all.push(fitted);
    }
    let chosen: Vec<&Hypothesis> = all
        .iter()
        .filter(|h| args.only.is_empty() || args.only.contains(&h.id) || h.id == "H1fit")
        .collect();
    let mut results = Vec::new();
    for h in &chosen {
        println!("== {}: {}", h.id, h.title);
        let floors = run(&args, &h.set, &out.join(&h.id))?;
        println!("   cases {:.1} min in all", floors.minutes);
        results.push(floors);
    }
    print_table(&paper, &chosen, &results);
    for (h, f) in chosen.iter().zip(&results) {
        let verdict = if f.explains(&paper) {
            "explains"
        } else {
            "does not explain"
        };
        println!(
            "{}: {verdict} the paper's floors (within × 1.5, T7 ratio in [1.2, 3.2], φ spread ≤ 6°)",
            h.id
        );
    }
    Ok(())
}

/// The floors of every protocol beside the paper's, one row per quantity.
fn print_table(paper: &Floors, chosen: &[&Hypothesis], results: &[Floors]) {
    print!("{:<34}{:>9}", "quantity", "paper");
    for h in chosen {
        print!("{:>9}", h.id);
    }
    println!();
    let ours: Vec<_> = results.iter().map(Floors::rows).collect();
    for (k, (label, value)) in paper.rows().into_iter().enumerate() {
        print!("{label:<34}{:>9}", fmt(value));
        for rows in &ours {
            print!("{:>9}", fmt(rows[k].1));
        }
        println!();
    }
    print!("{:<34}{:>9}", "cases' wall time, summed [min]", "");
    for f in results {
        print!("{:>9.1}", f.minutes);
    }
    println!();
}
