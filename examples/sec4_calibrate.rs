//! Paper §4, the calibration itself: synthetic lab curves made by our own model at a known
//! bond rate (0.65) on one specimen (seed 7) are fitted back on two others (seeds 1 and 2):
//! the bond rate alone from σ3 = 100 kPa, then the bond rate and the bond shear strength
//! together (truth 500 kPa) from σ3 = 100 and 400 kPa and the initial modulus (from q(ε)
//! alone a lower bond rate with stronger bonds gives the same curve). Prints the recovered
//! values against the truth; writes each calibration's folder (`calibration.json`,
//! `evaluations.csv`, figures) and the calibration files, which `loess-dem calibrate` runs
//! again as they are.
//! `cargo run --release --example sec4_calibrate [-- --quick] [-- --one | --two]`

use clap::Parser;
use loess_dem::calibrate::lab;
use loess_dem::calibrate::misfit::Objective;
use loess_dem::calibrate::{self, Calibration, Parameter, Problem};
use loess_dem::error::Result;
use loess_dem::output::progress::Bars;
use loess_dem::output::write_text;
use loess_dem::scene::{Scene, overrides};
use std::path::{Path, PathBuf};

/// Options.
#[derive(Debug, Parser)]
struct Args {
    /// Reduced specimen (about 1,550 discs instead of 6,800).
    #[arg(long)]
    quick: bool,
    /// Only the one-parameter calibration.
    #[arg(long, conflicts_with = "two")]
    one: bool,
    /// Only the two-parameter calibration.
    #[arg(long)]
    two: bool,
    /// Output folder [default: out/paper/sec4_calibrate, with `_quick` for --quick].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads, 1 to 256 [default, or 0: all cores].
    #[arg(long, value_parser = loess_dem::job::parse_threads)]
    threads: Option<usize>,
    /// No progress bars.
    #[arg(long)]
    quiet: bool,
}

/// The truth.
const BOND_RATE: f64 = 0.65;
const SHEAR_STRENGTH_KPA: f64 = 500.0;
const LAB_SEED: u64 = 7;

fn main() -> loess_dem::Result<()> {
    run(&Args::parse())
}

fn run(args: &Args) -> Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let base_path = root.join("scenes/quickstart.ron");
    let size = if args.quick {
        "size_factor=40"
    } else {
        "size_factor=19.1"
    };
    let out = args.out.clone().unwrap_or_else(|| {
        let suffix = if args.quick { "_quick" } else { "" };
        PathBuf::from(format!("out/paper/sec4_calibrate{suffix}"))
    });
    std::fs::create_dir_all(&out).map_err(|e| loess_dem::Error::io(&out, e))?;
    // Ctrl-C or SIGTERM: the running simulations stop at their next check, and the
    // calibrations keep what they evaluated.
    loess_dem::protocol::observer::install_interrupt_handler();
    let bond_rate = Parameter {
        key: "bond_rate".into(),
        min: 0.2,
        max: 1.0,
    };
    let strength = Parameter {
        key: "cb_shears_kpa".into(),
        min: 200.0,
        max: 1000.0,
    };
    // The bond rate from σ3 = 100 kPa alone: at 300 kPa friction carries the peak, and the
    // specimens' own scatter there is worth more bond rate than the whole range. The two
    // parameters trade along a valley of q(ε), at one pressure and at two: many weak bonds
    // pass for fewer strong ones. The initial modulus tells them apart (more bonded contacts
    // stiffen the specimen before any bond breaks), so it joins the objective, and a second,
    // high pressure keeps the bond strength's hold on the peak (docs/reproduction.md, §4).
    let mut runs = Vec::new();
    if !args.two {
        let objective = Objective::default();
        runs.push((
            "bond_rate",
            vec![bond_rate.clone()],
            20,
            "[100]",
            "lab.csv",
            objective,
        ));
    }
    if !args.one {
        let objective = Objective {
            modulus_weight: 1.0,
            ..Objective::default()
        };
        let parameters = vec![bond_rate, strength];
        runs.push((
            "bond_rate_and_strength",
            parameters,
            40,
            "[100, 400]",
            "lab_100_400.csv",
            objective,
        ));
    }
    let pool = loess_dem::job::thread_pool(args.threads, &base_path)?;
    pool.install(|| {
        for (name, parameters, budget, confining, lab_name, objective) in runs {
            let set: Vec<String> =
                [size, &format!("protocol.confining_kpa={confining}"), "final_strain=0.03"]
                    .map(String::from)
                    .to_vec();
            let lab_path = out.join(lab_name);
            if !lab_path.exists() {
                write_lab(&base_path, &set, &lab_path)?;
            }
            let calibration = Calibration {
                scene: base_path.clone(),
                set,
                lab: std::path::absolute(&lab_path).map_err(|e| loess_dem::Error::io(&lab_path, e))?,
                parameters,
                seeds: vec![1, 2],
                objective,
                budget,
                resolution: 0.005,
                ..Calibration::default()
            };
            let file = out.join(format!("{name}.cal.ron"));
            let text = ron::ser::to_string_pretty(&calibration, Default::default())
                .expect("a calibration serialises");
            write_text(&file, &text)?;
            let problem = Problem::new(calibration, &file)?;
            let options = calibrate::Options {
                out: out.join(name),
                ..calibrate::Options::default()
            };
            let bars = Bars::new(args.quiet);
            let report = calibrate::run(&problem, &options, &bars);
            bars.clear();
            let report = report?;
            println!("\n{name}: {:?} estimate, misfit {:.4}, {} points, {} simulations, {:.1} min", report.estimate, report.misfit, report.evaluations, report.simulations, report.wall_seconds / 60.0);
            for p in &report.parameters {
                let truth = if p.key == "bond_rate" { BOND_RATE } else { SHEAR_STRENGTH_KPA };
                println!(
                    "  {:<14} recovered {:>9.4} (truth {truth}, error {:+.1} %; per seed {:?}, spread {:.4})",
                    p.key,
                    p.value,
                    100.0 * (p.value - truth) / truth,
                    p.per_seed,
                    p.spread
                );
                if let Some(q) = &p.posterior {
                    let [lo, hi] = q.interval;
                    let holds = if (lo..=hi).contains(&truth) { "holds" } else { "misses" };
                    println!(
                        "  {:<14} posterior mean {:.4}, 90 % interval [{lo:.4}, {hi:.4}] ({:.0} % of the bounds): {holds} the truth",
                        "",
                        q.mean,
                        100.0 * q.share_of_bounds
                    );
                }
            }
            for w in report.uncertainty.iter().flat_map(|u| &u.warnings) {
                println!("  warning: {w}");
            }
            println!("  calibration file: {} (loess-dem calibrate runs it again)", file.display());
        }
        Ok(())
    })
}

/// Writes the synthetic lab curves: the base scene with `set`, on the lab's specimen, at the
/// true parameters.
fn write_lab(base_path: &Path, set: &[String], lab_path: &Path) -> Result<()> {
    let mut truth = Scene::load(base_path)?;
    for s in set {
        overrides::apply(&mut truth, s, base_path)?;
    }
    truth.seed = LAB_SEED;
    overrides::set_number(&mut truth, "bond_rate", BOND_RATE, base_path)?;
    overrides::set_number(&mut truth, "cb_shears_kpa", SHEAR_STRENGTH_KPA, base_path)?;
    let t0 = std::time::Instant::now();
    let curves = lab::synthetic(&truth, base_path, None)?;
    write_text(lab_path, &lab::to_csv(&curves))?;
    println!(
        "synthetic lab curves {}: BR {BOND_RATE}, cb_shears {SHEAR_STRENGTH_KPA} kPa, seed {LAB_SEED}, {:.0} s",
        lab_path.display(),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
