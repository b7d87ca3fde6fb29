//! Run time against error, replicated: one biaxial series (the scene's confining pressures)
//! at a ladder of numerical settings, each rung changing one setting of the base scene,
//! against a converged reference (the base at a quarter of its loading rate and half its
//! time-step factor).
//!
//! Every setting runs on `--seeds` specimens (the scene's seed and the next ones). On each
//! seed, every setting that leaves the grains alone shears the one packing that seed's genesis
//! made (`Packings::share`), so that a rung's error is its test's own, not a new specimen's:
//! the error is the mean over seeds of the paired relative difference from the reference, with
//! its standard error. The base scene is a rung of its own; its standard error is the noise
//! floor. A rung is *within 2 %* when its mean error is, and *shown within 2 %* when its mean
//! error plus twice its standard error is at most 2 %. A rung's cost is its *work*, the
//! grains × steps of its tests (as a multiple of the base's): it is what the wall time is
//! proportional to on a quiet machine, without the noise of a shared one. After the ladder come the `--rung` settings, which change several at once,
//! and then a combined rung that takes every setting's cheapest value shown within 2 %, when
//! two or more settings have one cheaper than the base.
//!
//! `cargo run --release --example time_vs_error -- [SCENE.ron] [--quick] [--seeds N]
//! [--set KEY=VALUE]… [--rung KEY=VALUE[,KEY=VALUE]…]… [--out DIR] [--threads N]` (default
//! scene: `scenes/reference_rho17.ron`; `--quick`: grains 40/19.1 times larger). Seeds run
//! one after another, rungs one after another within a seed, each with the whole pool for its
//! pressures. A run whose folder already holds a complete `summary.json` of the same scene is
//! read, not run again, so the same command resumes an interrupted study, or adds rungs to a
//! finished one. Writes `time_vs_error.csv` (one row per rung; rewritten after each seed) and
//! `time_vs_error.{svg,png}` (strength error against work, with the Pareto front), and prints
//! the cheapest rung within 2 % and the cheapest shown within 2 %, and how much cheaper each is
//! than the base and the reference.
//!
//! Every run stops once q is down to 70 % of its peak (`post_peak_stop`), as the paper
//! scenes do, so the curves are compared over the strain both runs reached.

use clap::Parser;
use loess_dem::Result;
use loess_dem::analysis::curves;
use loess_dem::output::folders::RunFolder;
use loess_dem::output::plot::{self, Chart, Series, Style};
use loess_dem::protocol::Packings;
use loess_dem::scene::{Scene, overrides, validate};
use loess_dem::sweep::{Case, CaseResult};
use std::path::{Path, PathBuf};

/// The ladder: a setting and the values tried besides the base's, coarsest first.
const LADDER: [(&str, &[f64]); 6] = [
    ("loading_rate_m_s", &[0.1, 0.05, 0.01]),
    ("dt_safety", &[1.0, 0.6, 0.4]),
    ("density_scaling", &[1000.0, 100.0, 10.0]),
    ("contact.damping.local", &[0.9, 0.5, 0.3]),
    ("verlet_skin_ratio", &[0.8, 0.4, 0.1]),
    ("size_factor", &[60.0, 30.0]),
];

/// Settings common to every run.
const COMMON: [&str; 1] = ["post_peak_stop=Some(0.7)"];

/// The error bound of "within 2 %", as a fraction.
const TARGET: f64 = 0.02;

/// Options.
#[derive(Parser)]
struct Args {
    /// Base scene.
    #[arg(default_value = "scenes/reference_rho17.ron")]
    scene: PathBuf,
    /// Grains 40/19.1 times larger (the paper examples' `--quick`).
    #[arg(long)]
    quick: bool,
    /// Specimens (seeds) every setting runs on.
    #[arg(long, default_value_t = 3)]
    seeds: u64,
    /// Extra `key=value` overrides of the base scene, applied after --quick.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    overrides: Vec<String>,
    /// Output folder.
    #[arg(long, default_value = "out/time_vs_error")]
    out: PathBuf,
    /// Worker threads for the pressures of one run [default: all cores].
    #[arg(long)]
    threads: Option<usize>,
    /// An extra rung changing several settings at once, after the ladder (repeatable).
    #[arg(long = "rung", value_name = "KEY=VALUE[,KEY=VALUE]…", value_parser = Setting::parse)]
    rungs: Vec<Setting>,
}

/// A setting of the study: the base scene with some `key=value` overrides.
#[derive(Debug, Clone)]
struct Setting {
    /// Folder name and CSV label.
    label: String,
    /// The overrides, as (key, value).
    changes: Vec<(String, f64)>,
}

impl Setting {
    fn new(label: &str, changes: &[(&str, f64)]) -> Self {
        Setting {
            label: label.into(),
            changes: changes.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
        }
    }

    /// A ladder rung: `key` set to `value`.
    fn rung(key: &str, value: f64) -> Self {
        Setting::new(
            &format!("{}_{value}", key.replace('.', "_")),
            &[(key, value)],
        )
    }

    /// A rung of `key=value` changes separated by commas, labelled by its changes' rung
    /// labels joined by `+`.
    fn parse(text: &str) -> std::result::Result<Self, String> {
        let mut changes = Vec::new();
        for word in text.split(',') {
            let (key, value) = word
                .split_once('=')
                .ok_or_else(|| format!("`{word}`: expected KEY=VALUE"))?;
            let value: f64 = value
                .trim()
                .parse()
                .map_err(|_| format!("`{word}`: the value must be a number"))?;
            changes.push((key.trim().to_string(), value));
        }
        let labels: Vec<String> = changes
            .iter()
            .map(|(k, v)| Setting::rung(k, *v).label)
            .collect();
        Ok(Setting {
            label: labels.join("+"),
            changes,
        })
    }

    /// The key a ladder rung changes (`None` for the base, the reference, the combined rung
    /// and a `--rung` of several changes).
    fn ladder_key(&self) -> Option<&str> {
        match self.changes.as_slice() {
            [(key, _)] => Some(key),
            _ => None,
        }
    }

    /// The base scene with this setting's overrides.
    fn scene(&self, base: &Scene, path: &Path) -> Result<Scene> {
        let mut scene = base.clone();
        for (key, value) in &self.changes {
            overrides::apply(&mut scene, &format!("{key}={value}"), path)?;
        }
        Ok(scene)
    }
}

/// One finished run of a setting on one seed.
struct Run {
    result: CaseResult,
    curves: Curves,
    /// Wall time of the tests, the specimen's preparation excluded [s].
    test_wall_s: f64,
    /// Grains × steps of the tests: their cost, free of the machine's noise.
    work: f64,
}

/// A mean over seeds and its standard error (NaN from fewer than two seeds).
#[derive(Debug, Clone, Copy)]
struct Estimate {
    mean: f64,
    se: f64,
}

impl Estimate {
    fn of(xs: &[f64]) -> Self {
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        Estimate {
            mean,
            se: if xs.len() > 1 {
                (var / n).sqrt()
            } else {
                f64::NAN
            },
        }
    }

    /// Whether the mean is within `bound`.
    fn within(&self, bound: f64) -> bool {
        self.mean.abs() <= bound
    }

    /// Whether the bound `|mean| + 2 se` is within `bound`.
    fn shown_within(&self, bound: f64) -> bool {
        self.mean.abs() + 2.0 * self.se <= bound
    }
}

/// One setting's errors against the reference, over the seeds both ran.
struct Rung {
    setting: Setting,
    seeds: usize,
    wall_s: f64,
    /// Mean grains × steps of the tests.
    work: f64,
    /// At the σ3 of the largest mean strength error.
    sigma3_kpa: f64,
    strength: Estimate,
    modulus: Estimate,
    cohesion: Estimate,
    /// In degrees: φ can sit near zero.
    phi: Estimate,
    rms_q: f64,
}

fn main() -> loess_dem::Result<()> {
    run()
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
    let extra = args.overrides.iter().map(String::as_str);
    for a in COMMON
        .iter()
        .copied()
        .chain(quick.iter().copied())
        .chain(extra)
    {
        overrides::apply(&mut base, a, path)?;
    }
    let reference = Setting::new(
        "reference",
        &[
            ("loading_rate_m_s", base.protocol.loading_rate_m_s / 4.0),
            ("dt_safety", base.numerics.dt_safety / 2.0),
        ],
    );
    let mut settings = vec![reference, Setting::new("base", &[])];
    for (key, values) in LADDER {
        settings.extend(values.iter().map(|&v| Setting::rung(key, v)));
    }
    settings.extend(args.rungs.iter().cloned());
    // One packing cache per seed, kept for the combined rung.
    let seeds: Vec<(Scene, Packings)> = (0..args.seeds.max(1))
        .map(|k| {
            let mut scene = base.clone();
            scene.seed += k;
            (scene, Packings::default())
        })
        .collect();
    let mut runs: Vec<Vec<Option<Run>>> = settings.iter().map(|_| Vec::new()).collect();
    let mut rungs = Vec::new();
    for (scene, packings) in &seeds {
        for (s, setting) in settings.iter().enumerate() {
            runs[s].push(run_setting(setting, scene, path, packings, &args)?);
        }
        rungs = summarise(&settings, &runs);
        write(&rungs, &args.out)?;
    }
    if let Some(combined) = combine(&rungs) {
        let on_seeds = seeds
            .iter()
            .map(|(scene, packings)| run_setting(&combined, scene, path, packings, &args));
        runs.push(on_seeds.collect::<Result<_>>()?);
        settings.push(combined);
        rungs = summarise(&settings, &runs);
        write(&rungs, &args.out)?;
    }
    let ref_work: Vec<f64> = runs[0].iter().flatten().map(|r| r.work).collect();
    report(&rungs, Estimate::of(&ref_work).mean);
    Ok(())
}

/// Runs `setting` on the base scene `scene` (at one seed), shearing that seed's packing when
/// the setting leaves the grains alone; `None` when the run failed (reported).
fn run_setting(
    setting: &Setting,
    scene: &Scene,
    path: &Path,
    packings: &Packings,
    args: &Args,
) -> Result<Option<Run>> {
    let this = setting.scene(scene, path)?;
    // A setting that builds other grains (size factor, density scaling) makes its own.
    let _ = packings.share(
        &validate::validate(&this, path)?,
        &validate::validate(scene, path)?,
    );
    let seed = scene.seed;
    let dir = args.out.join(&setting.label).join(format!("seed_{seed}"));
    match one_case(&this, path, &dir, args.threads, packings) {
        Ok(run) => Ok(Some(run)),
        Err(e) => {
            println!("{} (seed {seed}): failed: {e}", setting.label);
            Ok(None)
        }
    }
}

/// Runs `scene` alone (its sweep, if any, ignored) into `dir`, or reads the run an earlier
/// invocation completed there.
fn one_case(
    scene: &Scene,
    path: &Path,
    dir: &Path,
    threads: Option<usize>,
    packings: &Packings,
) -> Result<Run> {
    let summary = match loess_dem::job::completed(dir, scene) {
        Some(s) => s,
        None => {
            let pool = loess_dem::job::thread_pool(threads, path)?;
            pool.install(|| {
                loess_dem::job::run_here(scene, path, dir, Default::default(), &(), Some(packings))
            })?
        }
    };
    let case = Case {
        index: 0,
        values: Vec::new(),
    };
    let test_wall_s = summary.wall_seconds - summary.specimen.seconds;
    let steps: u64 = summary.tests.iter().map(|t| t.steps).sum();
    let work = summary.particles as f64 * steps as f64;
    let result = CaseResult::from_run(case, String::new(), Ok(summary), test_wall_s);
    Ok(Run {
        result,
        curves: curves(dir)?,
        test_wall_s,
        work,
    })
}

/// The q–ε curve (strain, q [kPa]) of each test of a run, with its σ3.
type Curves = Vec<(f64, Vec<(f64, f64)>)>;

/// The curves of a run folder.
fn curves(dir: &Path) -> Result<Curves> {
    let records = plot::read_curves(&RunFolder::new(dir).curves())?;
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

/// q at strain `e` on a curve of `(ε, q)` points.
fn at(curve: &[(f64, f64)], e: f64) -> f64 {
    curves::interpolate(curve, e, |&p| p)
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

/// Every setting's errors against the reference, over the seeds both finished.
fn summarise(settings: &[Setting], runs: &[Vec<Option<Run>>]) -> Vec<Rung> {
    (1..settings.len())
        .map(|s| rung(&settings[s], &runs[s], &runs[0]))
        .collect()
}

/// A setting's errors: per seed, the paired difference from the reference's run on that
/// seed; then their mean and standard error over the seeds.
fn rung(setting: &Setting, runs: &[Option<Run>], reference: &[Option<Run>]) -> Rung {
    let pairs: Vec<(&Run, &Run)> = runs
        .iter()
        .zip(reference)
        .filter_map(|(a, b)| a.as_ref().zip(b.as_ref()))
        .collect();
    let over = |f: &dyn Fn(&Run, &Run) -> f64| -> Estimate {
        Estimate::of(&pairs.iter().map(|(a, b)| f(a, b)).collect::<Vec<f64>>())
    };
    let rel =
        |a: Option<f64>, b: Option<f64>| a.zip(b).map_or(f64::NAN, |(a, b)| (a - b) / b.abs());
    // Strength: the σ3 (of the reference's first run) with the largest mean error.
    let pressures = pairs
        .first()
        .map_or(Vec::new(), |(_, r)| r.result.confining_kpa.clone());
    let (sigma3_kpa, strength) = pressures
        .iter()
        .map(|&s3| {
            let at = |r: &Run| {
                let k = r.result.confining_kpa.iter().position(|&x| x == s3);
                k.map(|k| r.result.strength_kpa[k])
            };
            (s3, over(&|a, b| rel(at(a), at(b))))
        })
        .max_by(|x, y| x.1.mean.abs().total_cmp(&y.1.mean.abs()))
        .unwrap_or((f64::NAN, Estimate::of(&[])));
    let rms_q = over(&|a, b| {
        a.curves
            .iter()
            .filter_map(|(s3, curve)| {
                let r = b.curves.iter().find(|(r3, _)| r3 == s3)?;
                Some(rms(curve, &r.1))
            })
            .fold(0.0, f64::max)
    });
    Rung {
        setting: setting.clone(),
        seeds: pairs.len(),
        wall_s: over(&|a, _| a.test_wall_s).mean,
        work: over(&|a, _| a.work).mean,
        sigma3_kpa,
        strength,
        modulus: over(&|a, b| rel(a.result.modulus_kpa, b.result.modulus_kpa)),
        cohesion: over(&|a, b| rel(a.result.cohesion_kpa, b.result.cohesion_kpa)),
        phi: over(&|a, b| {
            let (a, b) = (a.result.friction_angle_deg, b.result.friction_angle_deg);
            a.zip(b).map_or(f64::NAN, |(a, b)| a - b)
        }),
        rms_q: rms_q.mean,
    }
}

/// The combined rung: every ladder setting's cheapest value (in work) shown within 2 % that is
/// cheaper than the base, when two or more settings have one.
fn combine(rungs: &[Rung]) -> Option<Setting> {
    let base = base(rungs)?;
    let picks: Vec<(String, f64)> = LADDER
        .iter()
        .filter_map(|(key, _)| {
            rungs
                .iter()
                .filter(|r| r.setting.ladder_key() == Some(*key))
                .filter(|r| r.strength.shown_within(TARGET) && r.work < base.work)
                .min_by(|a, b| a.work.total_cmp(&b.work))
                .map(|r| r.setting.changes[0].clone())
        })
        .collect();
    (picks.len() >= 2).then(|| Setting {
        label: "combined".into(),
        changes: picks,
    })
}

/// A setting's overrides as `key=value` words (the base: none).
fn describe(s: &Setting) -> String {
    let words: Vec<String> = s.changes.iter().map(|(k, v)| format!("{k}={v}")).collect();
    if words.is_empty() {
        "base".into()
    } else {
        words.join(" ")
    }
}

/// The base's rung, by which every rung's work is measured (`None` before the base ran).
fn base(rungs: &[Rung]) -> Option<&Rung> {
    rungs.iter().find(|r| r.setting.label == "base")
}

/// The CSV and the figure.
fn write(rungs: &[Rung], out: &Path) -> Result<()> {
    let mut csv = String::from(
        "setting,seeds,wall_s,work_per_base,sigma3_kpa,strength_err,strength_se,modulus_err,\
         modulus_se,cohesion_err,cohesion_se,phi_err_deg,phi_se_deg,rms_q_err\n",
    );
    let unit = base(rungs).map_or(f64::NAN, |b| b.work);
    for r in rungs {
        csv += &format!(
            "{},{},{:.1},{:.3},{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.3},{:.3},{:.4}\n",
            describe(&r.setting),
            r.seeds,
            r.wall_s,
            r.work / unit,
            r.sigma3_kpa,
            r.strength.mean,
            r.strength.se,
            r.modulus.mean,
            r.modulus.se,
            r.cohesion.mean,
            r.cohesion.se,
            r.phi.mean,
            r.phi.se,
            r.rms_q
        );
    }
    loess_dem::output::write_text(&out.join("time_vs_error.csv"), &csv)?;
    print!("{csv}");
    let point = |r: &Rung| (r.work / unit, 100.0 * r.strength.mean.abs());
    let mut series: Vec<Series> = LADDER
        .iter()
        .enumerate()
        .map(|(k, (key, _))| Series {
            name: key.to_string(),
            points: (rungs.iter())
                .filter(|r| r.setting.ladder_key() == Some(*key))
                .map(point)
                .collect(),
            style: Style::Points,
            colour: k,
        })
        .collect();
    let others: Vec<&Rung> = rungs
        .iter()
        .filter(|r| r.setting.ladder_key().is_none())
        .collect();
    series.push(Series {
        name: "base, combined and extra rungs".into(),
        points: others.iter().map(|r| point(r)).collect(),
        style: Style::Markers,
        colour: LADDER.len(),
    });
    let all: Vec<&Rung> = rungs.iter().collect();
    series.push(Series {
        name: "Pareto front".into(),
        points: pareto(&all).iter().map(|r| point(r)).collect(),
        style: Style::Line,
        colour: LADDER.len() + 1,
    });
    let work = rungs
        .iter()
        .map(|r| r.work / unit)
        .filter(|w| w.is_finite());
    series.push(Series {
        name: "2 %".into(),
        points: vec![
            (work.clone().fold(f64::INFINITY, f64::min), 100.0 * TARGET),
            (work.fold(0.0, f64::max), 100.0 * TARGET),
        ],
        style: Style::Line,
        colour: LADDER.len() + 2,
    });
    plot::draw_charts(
        &out.join("time_vs_error"),
        &[Chart {
            title: "strength error against work".into(),
            x_label: "grains × steps of the tests of one series, per the base's".into(),
            y_label: "largest mean strength error over σ3 [%]".into(),
            series,
        }],
    )?;
    Ok(())
}

/// The noise floor and the cheapest rung (in work) within 2 %, by its mean error and by its
/// bound, with how much cheaper it is than the base and than the reference, whose tests took
/// `reference_work` grain-steps on average.
fn report(rungs: &[Rung], reference_work: f64) {
    let Some(base) = base(rungs) else {
        return;
    };
    println!(
        "the base against the reference: {:.2} % ± {:.2} % in strength (mean ± standard error \
         over {} seeds; the standard error is the noise floor)",
        100.0 * base.strength.mean,
        100.0 * base.strength.se,
        base.seeds
    );
    let cheapest = |within: &dyn Fn(&Estimate) -> bool| {
        (rungs.iter())
            .filter(|r| within(&r.strength))
            .min_by(|a, b| a.work.total_cmp(&b.work))
    };
    for (name, cheapest) in [
        (
            "with a mean error within 2 %",
            cheapest(&|e| e.within(TARGET)),
        ),
        (
            "shown within 2 % (mean + 2 se)",
            cheapest(&|e| e.shown_within(TARGET)),
        ),
    ] {
        match cheapest {
            Some(r) => println!(
                "cheapest {name}: {} ({:.2} % ± {:.2} %): {:.2} × the base's work, {:.1} × less \
                 than the reference's",
                describe(&r.setting),
                100.0 * r.strength.mean,
                100.0 * r.strength.se,
                r.work / base.work,
                reference_work / r.work
            ),
            None => println!("no rung {name} in strength"),
        }
    }
}

/// The rungs no other rung beats on both work and strength error, by work.
fn pareto<'a>(rungs: &[&'a Rung]) -> Vec<&'a Rung> {
    let mut sorted: Vec<&Rung> = rungs
        .iter()
        .copied()
        .filter(|r| r.strength.mean.is_finite())
        .collect();
    sorted.sort_by(|a, b| a.work.total_cmp(&b.work));
    let mut best = f64::INFINITY;
    sorted
        .into_iter()
        .filter(|r| {
            let keep = r.strength.mean.abs() < best;
            best = best.min(r.strength.mean.abs());
            keep
        })
        .collect()
}
