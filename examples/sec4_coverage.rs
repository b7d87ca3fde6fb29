//! Paper §4, how far the calibration's credible intervals can be trusted: synthetic targets
//! at random (bond rate, bond shear strength), each made on a lab specimen whose seed the
//! fit never sees, are fitted with the bundled two-parameter recipe (σ3 = 100 and 400 kPa
//! to 3 % strain, the modulus term, seeds 1 and 2, budget 30), and the 90 % intervals are
//! checked against the truth. Prints the table (coverage, widths, evaluations and wall time
//! per target) and writes `coverage.csv`; every target's calibration folder continues when
//! the example runs again.
//! `cargo run --release --example sec4_coverage [-- --quick] [-- --targets 10] [-- --from 4]
//! [-- --truth 0.75,700]`

use clap::Parser;
use loess_dem::calibrate::misfit::Objective;
use loess_dem::calibrate::{self, Calibration, Parameter, Problem, lab};
use loess_dem::error::{Error, Result};
use loess_dem::output::progress::Bars;
use loess_dem::output::write_text;
use loess_dem::protocol::Packings;
use loess_dem::scene::{Scene, overrides};
use rand::{Rng, SeedableRng};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Options.
#[derive(Debug, Parser)]
struct Args {
    /// Reduced specimen (size factor 40, about 1,550 discs) instead of size factor 30
    /// (about 2,750).
    #[arg(long)]
    quick: bool,
    /// Random targets.
    #[arg(long, default_value_t = 10)]
    targets: usize,
    /// Start at this target (the draw is the same): to share the targets between runs.
    #[arg(long, default_value_t = 0)]
    from: usize,
    /// Seed of the targets' draw.
    #[arg(long, default_value_t = 1)]
    draw_seed: u64,
    /// One given target instead, `BOND_RATE,CB_SHEARS_KPA` (its lab seed is 7).
    #[arg(long, value_delimiter = ',')]
    truth: Option<Vec<f64>>,
    /// Budget of each calibration.
    #[arg(long, default_value_t = 30)]
    budget: usize,
    /// Output folder [default: out/paper/sec4_coverage, with `_quick` for --quick].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Keep the packings in this folder for later runs.
    #[arg(long)]
    packings: Option<PathBuf>,
    /// Worker threads, 1 to 256 [default, or 0: all cores].
    #[arg(long, value_parser = loess_dem::job::parse_threads)]
    threads: Option<usize>,
    /// No progress bars.
    #[arg(long)]
    quiet: bool,
}

/// The fitted parameters and their bounds (the README's recipe).
fn parameters() -> Vec<Parameter> {
    vec![
        Parameter {
            key: "bond_rate".into(),
            min: 0.2,
            max: 1.0,
        },
        Parameter {
            key: "cb_shears_kpa".into(),
            min: 200.0,
            max: 1000.0,
        },
    ]
}

/// The lab seed of target `k`: none of the fit's seeds (1, 2) or stand-ins (1001–1003).
fn lab_seed(k: usize) -> u64 {
    501 + k as u64
}

/// The targets: uniform over the middle 80 % of each range (a truth on a bound tells
/// nothing of an interval's width on that side).
fn targets(args: &Args) -> Vec<(Vec<f64>, u64)> {
    if let Some(truth) = &args.truth {
        return vec![(truth.clone(), 7)];
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(args.draw_seed);
    (0..args.targets)
        .map(|k| {
            let truth = (parameters().iter())
                .map(|p| {
                    let range = p.max - p.min;
                    p.min + range * rng.random_range(0.1..0.9)
                })
                .collect();
            (truth, lab_seed(k))
        })
        .collect()
}

/// One target's outcome.
struct Row {
    truth: Vec<f64>,
    lab_seed: u64,
    report: calibrate::Report,
    /// Wall time of every invocation that worked on it \[s\].
    wall_seconds: f64,
}

/// Adds this invocation's `seconds` to the target's tally in `dir` and returns the total.
fn tally(dir: &Path, seconds: f64) -> Result<f64> {
    let file = dir.join("wall_seconds.txt");
    let before: f64 = std::fs::read_to_string(&file)
        .ok()
        .and_then(|t| t.trim().parse().ok())
        .unwrap_or(0.0);
    write_text(&file, &format!("{}\n", before + seconds))?;
    Ok(before + seconds)
}

fn main() -> Result<()> {
    let args = Args::parse();
    if args.truth.as_ref().is_some_and(|t| t.len() != 2) {
        return Err(Error::Calibration(
            "--truth takes two numbers, BOND_RATE,CB_SHEARS_KPA (e.g. 0.75,700)".into(),
        ));
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let base = root.join("scenes/quickstart.ron");
    let size = if args.quick { 40.0 } else { 30.0 };
    let out = args.out.clone().unwrap_or_else(|| {
        let suffix = if args.quick { "_quick" } else { "" };
        PathBuf::from(format!("out/paper/sec4_coverage{suffix}"))
    });
    std::fs::create_dir_all(&out).map_err(|e| Error::io(&out, e))?;
    let set: Vec<String> = [
        format!("size_factor={size}"),
        "protocol.confining_kpa=[100, 400]".into(),
        "final_strain=0.03".into(),
    ]
    .to_vec();
    let packings = match &args.packings {
        Some(dir) => Arc::new(Packings::stored(dir)?),
        None => Arc::default(),
    };
    let pool = loess_dem::job::thread_pool(args.threads, &base)?;
    let mut rows = Vec::new();
    pool.install(|| -> Result<()> {
        for (k, (truth, seed)) in targets(&args).into_iter().enumerate().skip(args.from) {
            let name = match &args.truth {
                Some(_) => format!("truth_{}_{}", truth[0], truth[1]),
                None => format!("target_{k:02}"),
            };
            let dir = out.join(&name);
            std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
            let t0 = std::time::Instant::now();
            let report = calibrate_target(&args, &base, &set, &truth, seed, &dir, &packings)?;
            let wall_seconds = tally(&dir, t0.elapsed().as_secs_f64())?;
            rows.push(Row {
                truth,
                lab_seed: seed,
                report,
                wall_seconds,
            });
            print_table(&rows, size);
        }
        Ok(())
    })?;
    write_text(&out.join("coverage.csv"), &csv(&rows))?;
    println!("table in {}", out.join("coverage.csv").display());
    Ok(())
}

/// Makes the target's lab curves (once) and calibrates against them in `dir`.
fn calibrate_target(
    args: &Args,
    base: &Path,
    set: &[String],
    truth: &[f64],
    seed: u64,
    dir: &Path,
    packings: &Arc<Packings>,
) -> Result<calibrate::Report> {
    let lab_path = dir.join("lab.csv");
    if !lab_path.exists() {
        let mut scene = Scene::load(base)?;
        for s in set {
            overrides::apply(&mut scene, s, base)?;
        }
        for (p, &v) in parameters().iter().zip(truth) {
            overrides::set_number(&mut scene, &p.key, v, base)?;
        }
        scene.seed = seed;
        let curves = lab::synthetic(&scene, base, Some(packings))?;
        write_text(&lab_path, &lab::to_csv(&curves))?;
    }
    let calibration = Calibration {
        scene: base.to_path_buf(),
        set: set.to_vec(),
        lab: std::path::absolute(&lab_path).map_err(|e| Error::io(&lab_path, e))?,
        parameters: parameters(),
        objective: Objective {
            modulus_weight: 1.0,
            ..Objective::default()
        },
        seeds: vec![1, 2],
        budget: args.budget,
        ..Calibration::default()
    };
    let file = dir.join("recipe.cal.ron");
    let text = ron::ser::to_string_pretty(&calibration, Default::default())
        .expect("a calibration serialises");
    write_text(&file, &text)?;
    let problem = Problem::new(calibration, &file)?;
    let options = calibrate::Options {
        out: dir.join("calibration"),
        packings: Some(packings.clone()),
        ..calibrate::Options::default()
    };
    loess_dem::protocol::observer::install_interrupt_handler();
    let bars = Bars::new(args.quiet);
    let report = calibrate::run(&problem, &options, &bars);
    bars.clear();
    report
}

/// Whether parameter `k`'s interval holds the truth, and its width as a share of the bounds.
fn covered(row: &Row, k: usize) -> Option<(bool, f64)> {
    let q = row.report.parameters[k].posterior.as_ref()?;
    let t = row.truth[k];
    Some((q.interval[0] <= t && t <= q.interval[1], q.share_of_bounds))
}

/// Prints the table so far, and the coverage.
fn print_table(rows: &[Row], size: f64) {
    println!("\nsize factor {size}: {} targets", rows.len());
    println!(
        "| target | lab seed | truth BR, cb_shears | estimate | BR 90 % interval | cb_shears 90 % interval | in? | widths (share of bounds) | corr | warnings | points | simulations | wall [min], all runs |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut hits = [0usize; 3];
    for (k, row) in rows.iter().enumerate() {
        let r = &row.report;
        let p = &r.parameters;
        let cover = [covered(row, 0), covered(row, 1)];
        let inside = cover.map(|c| c.is_some_and(|c| c.0));
        for (h, hit) in hits
            .iter_mut()
            .zip([inside[0], inside[1], inside[0] && inside[1]])
        {
            *h += usize::from(hit);
        }
        let widths = cover.map(|c| c.map_or("—".into(), |c| format!("{:.0} %", 100.0 * c.1)));
        let uncertainty = r.uncertainty.as_ref();
        println!(
            "| {k} | {} | {:.3}, {:.0} | {:.3}, {:.0} | {} | {} | {}{} | {}, {} | {} | {} | {} | {} | {:.1} |",
            row.lab_seed,
            row.truth[0],
            row.truth[1],
            p[0].value,
            p[1].value,
            interval(p, 0),
            interval(p, 1),
            if inside[0] { "BR " } else { "" },
            if inside[1] { "cb" } else { "" },
            widths[0],
            widths[1],
            uncertainty.map_or("—".into(), |u| format!("{:+.2}", u.correlation[0][1])),
            uncertainty.map_or(0, |u| u.warnings.len()),
            r.evaluations,
            r.simulations,
            row.wall_seconds / 60.0
        );
    }
    let n = rows.len();
    println!(
        "coverage of the 90 % intervals: bond rate {}/{n}, cb_shears {}/{n}, both {}/{n}",
        hits[0], hits[1], hits[2]
    );
}

/// Parameter `k`'s interval, the bond rate to three decimals, the strength to 1 kPa.
fn interval(p: &[calibrate::Fitted], k: usize) -> String {
    let decimals = if k == 0 { 3 } else { 0 };
    p[k].posterior.as_ref().map_or("—".into(), |q| {
        format!(
            "[{:.decimals$}, {:.decimals$}]",
            q.interval[0], q.interval[1]
        )
    })
}

/// `coverage.csv`: one row per target.
fn csv(rows: &[Row]) -> String {
    let mut text = String::from(
        "lab_seed,truth_bond_rate,truth_cb_shears_kpa,bond_rate,cb_shears_kpa,bond_rate_lo,bond_rate_hi,cb_shears_lo,cb_shears_hi,bond_rate_in,cb_shears_in,bond_rate_share,cb_shears_share,correlation,warnings,evaluations,simulations,wall_seconds\n",
    );
    for row in rows {
        let r = &row.report;
        let q = |k: usize| r.parameters[k].posterior.clone();
        let (a, b) = (q(0), q(1));
        let field = |m: &Option<calibrate::posterior::Marginal>,
                     f: fn(&calibrate::posterior::Marginal) -> f64| {
            m.as_ref().map_or(String::new(), |m| f(m).to_string())
        };
        let cover = [covered(row, 0), covered(row, 1)];
        text += &format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.1}\n",
            row.lab_seed,
            row.truth[0],
            row.truth[1],
            r.parameters[0].value,
            r.parameters[1].value,
            field(&a, |m| m.interval[0]),
            field(&a, |m| m.interval[1]),
            field(&b, |m| m.interval[0]),
            field(&b, |m| m.interval[1]),
            cover[0].is_some_and(|c| c.0),
            cover[1].is_some_and(|c| c.0),
            field(&a, |m| m.share_of_bounds),
            field(&b, |m| m.share_of_bounds),
            r.uncertainty
                .as_ref()
                .map_or(String::new(), |u| u.correlation[0][1].to_string()),
            r.uncertainty.as_ref().map_or(0, |u| u.warnings.len()),
            r.evaluations,
            r.simulations,
            row.wall_seconds
        );
    }
    text
}
