//! Run time against error: one biaxial series (the scene's confining pressures) at a ladder of
//! numerical settings, each rung changing one setting of the base scene, against a converged
//! reference (the base at a 4 times slower loading rate and half its time-step factor). Rungs
//! run one after another, each with the whole pool for its pressures, so their wall times
//! compare.
//!
//! `cargo run --release --example time_vs_error -- [SCENE.ron] [--quick] [--out DIR] [--threads N]`
//! (default scene: `scenes/reference_rho17.ron`; `--quick`: grains 40/19.1 times larger).
//! Writes `time_vs_error.csv` (one row per rung: wall time, relative errors in strength,
//! modulus, c and φ, and the RMS difference of the q–ε curves) and `time_vs_error.{svg,png}`
//! (strength error against wall time, with the Pareto front), and prints the cheapest rung
//! within 2 % strength error. Two more rows measure the noise floor: the base against itself
//! with a 1 % shorter and a 1 % longer time step, which carry no bias, so their error is the
//! chaotic scatter of a brittle peak; errors below it do not rank the settings.
//!
//! Every run stops once q is down to 70 % of its peak (`post_peak_stop`), as the paper
//! scenes do, so the curves are compared over the strain both runs reached.

use clap::Parser;
use loess_dem::Result;
use loess_dem::output::plot::{self, Chart, Series, Style};
use loess_dem::scene::{Scene, overrides};
use loess_dem::sweep::{Case, CaseResult};
use std::path::{Path, PathBuf};

/// The ladder: a setting and the values tried, coarsest first.
const LADDER: [(&str, &[f64]); 6] = [
    ("loading_rate_m_s", &[0.1, 0.05, 0.02, 0.01]),
    ("dt_safety", &[1.0, 0.8, 0.6, 0.4]),
    ("density_scaling", &[1000.0, 100.0, 10.0]),
    ("contact.damping.local", &[0.9, 0.5, 0.3]),
    ("verlet_skin_ratio", &[0.8, 0.4, 0.1]),
    ("size_factor", &[60.0, 30.0]),
];

/// The setting name of the noise-floor rows: the base's dt_safety times these, against the base.
const NOISE: &str = "noise_dt_safety_x";

/// The time-step factors of the noise-floor rows.
const NOISE_FACTORS: [f64; 2] = [0.99, 1.01];

/// Settings common to every run.
const COMMON: [&str; 1] = ["post_peak_stop=Some(0.7)"];

/// One rung's errors against the reference.
struct Rung {
    setting: String,
    value: f64,
    wall_s: f64,
    strength: f64,
    modulus: f64,
    cohesion: f64,
    phi: f64,
    rms_q: f64,
}

fn main() -> loess_dem::Result<()> {
    run()
}

/// Options.
#[derive(Parser)]
struct Args {
    /// Base scene.
    #[arg(default_value = "scenes/reference_rho17.ron")]
    scene: PathBuf,
    /// Grains 40/19.1 times larger (the paper examples' `--quick`).
    #[arg(long)]
    quick: bool,
    /// Output folder.
    #[arg(long, default_value = "out/time_vs_error")]
    out: PathBuf,
    /// Worker threads for the pressures of one rung [default: all cores].
    #[arg(long)]
    threads: Option<usize>,
}

fn run() -> Result<()> {
    let args = Args::parse();
    let path = &args.scene;
    let mut base = Scene::load(path)?;
    let quick: &[&str] = if args.quick {
        loess_dem::paper::figures::QUICK
    } else {
        &[]
    };
    for a in COMMON.iter().chain(quick) {
        overrides::apply(&mut base, a, path)?;
    }
    let mut reference = base.clone();
    reference.protocol.loading_rate_m_s /= 4.0;
    reference.numerics.dt_safety /= 2.0;
    let ref_dir = args.out.join("reference");
    let reference = one_case(&reference, path, &ref_dir, args.threads)?;
    let ref_curves = curves(&ref_dir)?;
    let mut rungs = noise_floor(&base, path, &args)?;
    for (key, values) in LADDER {
        for &value in values {
            let mut scene = base.clone();
            overrides::apply(&mut scene, &format!("{key}={value}"), path)?;
            let dir = args.out.join(format!("{}_{value}", key.replace('.', "_")));
            match one_case(&scene, path, &dir, args.threads) {
                Ok(c) => rungs.push(errors(
                    key,
                    value,
                    &c,
                    &reference,
                    &curves(&dir)?,
                    &ref_curves,
                )),
                Err(e) => println!("{key} = {value}: failed: {e}"),
            }
        }
    }
    write(&rungs, &args.out)
}

/// The rows that measure the scatter itself: the base scene against itself with its time step
/// 1 % shorter and 1 % longer. A brittle peak is chaotic: so small a change carries no bias, so
/// its error is the floor below which the ladder's errors say nothing.
fn noise_floor(base: &Scene, path: &Path, args: &Args) -> Result<Vec<Rung>> {
    let base_dir = args.out.join("base");
    let result = one_case(base, path, &base_dir, args.threads)?;
    let base_curves = curves(&base_dir)?;
    let mut rows = Vec::new();
    for factor in NOISE_FACTORS {
        let mut scene = base.clone();
        scene.numerics.dt_safety *= factor;
        let dir = args.out.join(format!("noise_dt_x{factor}"));
        let c = one_case(&scene, path, &dir, args.threads)?;
        rows.push(errors(
            NOISE,
            factor,
            &c,
            &result,
            &curves(&dir)?,
            &base_curves,
        ));
    }
    Ok(rows)
}

/// Runs `scene` alone (its sweep, if any, ignored) into `dir`; its result as a sweep row.
fn one_case(scene: &Scene, path: &Path, dir: &Path, threads: Option<usize>) -> Result<CaseResult> {
    let start = std::time::Instant::now();
    let pool = loess_dem::job::thread_pool(threads, path)?;
    let summary = pool.install(|| loess_dem::job::run_here(scene, path, dir, &(), None))?;
    let case = Case {
        index: 0,
        values: Vec::new(),
    };
    let secs = start.elapsed().as_secs_f64();
    Ok(CaseResult::from_run(case, String::new(), Ok(summary), secs))
}

/// The q–ε curve (strain, q [kPa]) of each test of a run, with its σ3.
type Curves = Vec<(f64, Vec<(f64, f64)>)>;

/// The curves of a run folder.
fn curves(dir: &Path) -> Result<Curves> {
    let records = plot::read_curves(&dir.join("curves.csv"))?;
    Ok(plot::by_test(&records)
        .into_iter()
        .map(|(s3, rs)| {
            let points = rs
                .iter()
                .map(|r| (r.axial_strain, r.deviatoric_kpa))
                .collect();
            (s3, points)
        })
        .collect())
}

/// q at strain `e` on a curve of at least two points, by linear interpolation.
fn at(curve: &[(f64, f64)], e: f64) -> f64 {
    let k = curve.partition_point(|p| p.0 < e).clamp(1, curve.len() - 1);
    let ((e0, q0), (e1, q1)) = (curve[k - 1], curve[k]);
    q0 + (q1 - q0) * (e - e0) / (e1 - e0).max(1e-15)
}

/// RMS difference of two curves over the strain both reached, relative to the reference peak
/// (NaN when either curve has fewer than two records).
fn rms(curve: &[(f64, f64)], reference: &[(f64, f64)]) -> f64 {
    if curve.len() < 2 || reference.len() < 2 {
        return f64::NAN;
    }
    let end = curve
        .last()
        .map_or(0.0, |p| p.0)
        .min(reference.last().map_or(0.0, |p| p.0));
    let n = 200;
    let sum: f64 = (1..=n)
        .map(|k| {
            let e = end * k as f64 / n as f64;
            (at(curve, e) - at(reference, e)).powi(2)
        })
        .sum();
    let peak = reference.iter().map(|p| p.1).fold(0.0, f64::max);
    (sum / n as f64).sqrt() / peak
}

/// A rung's errors against the reference; strengths and curves paired by σ3.
fn errors(
    key: &str,
    value: f64,
    c: &CaseResult,
    reference: &CaseResult,
    q: &Curves,
    ref_q: &Curves,
) -> Rung {
    let rel = |a: Option<f64>, b: Option<f64>| {
        a.zip(b).map_or(f64::NAN, |(a, b)| (a - b).abs() / b.abs())
    };
    let strength = c
        .confining_kpa
        .iter()
        .zip(&c.strength_kpa)
        .filter_map(|(s3, &s)| {
            let k = reference.confining_kpa.iter().position(|r| r == s3)?;
            Some((s - reference.strength_kpa[k]).abs() / reference.strength_kpa[k])
        })
        .fold(0.0, f64::max);
    let rms_q = q
        .iter()
        .filter_map(|(s3, curve)| {
            let r = ref_q.iter().find(|(r3, _)| r3 == s3)?;
            Some(rms(curve, &r.1))
        })
        .fold(0.0, f64::max);
    Rung {
        setting: key.into(),
        value,
        wall_s: c.wall_seconds,
        strength,
        modulus: rel(c.modulus_kpa, reference.modulus_kpa),
        cohesion: rel(c.cohesion_kpa, reference.cohesion_kpa),
        // φ can sit near zero: its error is a difference in degrees.
        phi: c
            .friction_angle_deg
            .zip(reference.friction_angle_deg)
            .map_or(f64::NAN, |(a, b)| (a - b).abs()),
        rms_q,
    }
}

/// The CSV, the figure, and the cheapest rung within 2 % strength error.
fn write(rungs: &[Rung], out: &Path) -> Result<()> {
    let mut csv = String::from(
        "setting,value,wall_s,strength_err,modulus_err,cohesion_err,phi_err_deg,rms_q_err\n",
    );
    for r in rungs {
        csv += &format!(
            "{},{},{:.1},{:.4},{:.4},{:.4},{:.4},{:.4}\n",
            r.setting, r.value, r.wall_s, r.strength, r.modulus, r.cohesion, r.phi, r.rms_q
        );
    }
    loess_dem::output::write_text(&out.join("time_vs_error.csv"), &csv)?;
    print!("{csv}");
    let mut series: Vec<Series> = LADDER
        .iter()
        .enumerate()
        .map(|(k, (key, _))| Series {
            name: key.to_string(),
            points: rungs
                .iter()
                .filter(|r| r.setting == *key)
                .map(|r| (r.wall_s, 100.0 * r.strength))
                .collect(),
            style: Style::Points,
            colour: k,
        })
        .collect();
    let (ladder, noise): (Vec<&Rung>, Vec<&Rung>) = rungs.iter().partition(|r| r.setting != NOISE);
    let floor = noise.iter().map(|r| r.strength).fold(0.0, f64::max);
    let front = pareto(&ladder);
    series.push(Series {
        name: "Pareto front".into(),
        points: front
            .iter()
            .map(|r| (r.wall_s, 100.0 * r.strength))
            .collect(),
        style: Style::Line,
        colour: LADDER.len(),
    });
    let wall = ladder.iter().map(|r| r.wall_s);
    series.push(Series {
        name: "noise floor".into(),
        points: vec![
            (wall.clone().fold(f64::INFINITY, f64::min), 100.0 * floor),
            (wall.fold(0.0, f64::max), 100.0 * floor),
        ],
        style: Style::Line,
        colour: LADDER.len() + 1,
    });
    plot::draw_charts(
        &out.join("time_vs_error"),
        &[Chart {
            title: "strength error against wall time".into(),
            x_label: "wall time of the 4-σ3 series [s]".into(),
            y_label: "largest strength error over σ3 [%]".into(),
            series,
        }],
    )?;
    println!(
        "noise floor: {:.1} % strength error from a 1 % change of the time step",
        100.0 * floor
    );
    match ladder
        .iter()
        .filter(|r| r.strength <= 0.02)
        .min_by(|a, b| a.wall_s.total_cmp(&b.wall_s))
    {
        Some(r) => println!(
            "cheapest within 2 % strength error: {} = {} ({:.0} s, {:.2} %)",
            r.setting,
            r.value,
            r.wall_s,
            100.0 * r.strength
        ),
        None => println!("no rung is within 2 % strength error"),
    }
    Ok(())
}

/// The rungs no other rung beats on both wall time and strength error, by wall time.
fn pareto<'a>(rungs: &[&'a Rung]) -> Vec<&'a Rung> {
    let mut sorted: Vec<&Rung> = rungs
        .iter()
        .copied()
        .filter(|r| r.strength.is_finite())
        .collect();
    sorted.sort_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
    let mut best = f64::INFINITY;
    sorted
        .into_iter()
        .filter(|r| {
            let keep = r.strength < best;
            best = best.min(r.strength);
            keep
        })
        .collect()
}
