//! Calibration of micro-parameters against laboratory curves (paper §4, docs/calibration.md):
//! a calibration file names a base scene, the lab curves and the parameters to fit; the search
//! ([`search`]) asks for the misfit ([`misfit`]) of points, each simulated at every seed in
//! memory ([`crate::job::simulate`]) and logged ([`evaluations`]) as soon as it finishes.

pub mod evaluations;
pub mod lab;
pub mod misfit;
pub mod search;
pub mod surrogate;
pub mod wet_dry;

use crate::error::{Error, Result};
use crate::job::{self, Simulation};
use crate::output::{self, CurveWriter, plot};
use crate::protocol::{Monitor, Packings};
use crate::records::Record;
use crate::scene::{self, Scene, Sweep, SweepMode, SweepParameter, overrides};
use evaluations::{Evaluation, Log};
use lab::LabCurve;
use misfit::Objective;
use rayon::prelude::*;
use search::{Method, Settings, Stop};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

/// Largest calibration file read [bytes].
const MAX_CALIBRATION_BYTES: u64 = 1 << 20;
/// Most evaluations a budget may allow.
pub const MAX_BUDGET: usize = 10_000;

/// A calibration file (RON; docs/calibration.md). Paths are relative to the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Calibration {
    /// The base scene.
    pub scene: PathBuf,
    /// `key=value` overrides of the base scene, before the fitted parameters (as `--set`).
    pub set: Vec<String>,
    /// The lab curves (CSV: `confining_kpa,axial_strain,deviatoric_kpa[,volumetric_strain]`).
    pub lab: PathBuf,
    /// The parameters to fit, each a scene key with its bounds.
    pub parameters: Vec<Parameter>,
    /// Weights of the objective's peak and modulus terms.
    pub objective: Objective,
    /// How the start is refined.
    pub method: Method,
    /// Seeds of the replicate specimens each point is simulated on.
    pub seeds: Vec<u64>,
    /// Latin-hypercube start points [default: 5 for one parameter, 4 per parameter above].
    pub start_points: Option<usize>,
    /// Most distinct points simulated (each at every seed), the start included.
    pub budget: usize,
    /// Grid step of the search, as a fraction of each parameter's range.
    pub resolution: f64,
    /// Nelder–Mead stops when its simplex's misfits have this standard deviation.
    pub tolerance: f64,
    /// Seed of the start's Latin-hypercube permutations.
    pub start_seed: u64,
}

impl Default for Calibration {
    fn default() -> Self {
        Calibration {
            scene: PathBuf::new(),
            set: Vec::new(),
            lab: PathBuf::new(),
            parameters: Vec::new(),
            objective: Objective::default(),
            method: Method::Auto,
            seeds: vec![1],
            start_points: None,
            budget: 30,
            resolution: 1e-3,
            tolerance: 2e-3,
            start_seed: 1,
        }
    }
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// The scene key, as for `--set` (`bond_rate`, `cb_tens_kpa`, `contact.fric`, ...).
    pub key: String,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// A calibration read and checked: the base scene set up for the lab curves.
#[derive(Debug, Clone)]
pub struct Problem {
    /// The calibration file.
    pub path: PathBuf,
    /// What it asks for.
    pub calibration: Calibration,
    /// The base scene with its overrides, the lab's pressures, shearing to the lab's
    /// largest strain without a post-peak stop.
    pub scene: Scene,
    /// The base scene's file.
    pub scene_path: PathBuf,
    /// The lab curves, by increasing σ3.
    pub lab: Vec<LabCurve>,
}

impl Problem {
    /// Reads and checks the calibration file at `path`, its scene and its lab curves.
    pub fn load(path: &Path) -> Result<Problem> {
        let text = scene::read_text(path, MAX_CALIBRATION_BYTES)?;
        let calibration: Calibration = scene::parse_ron(&text, path)?;
        Problem::new(calibration, path)
    }

    /// Checks `calibration` (read from `path`) and sets its scene up.
    pub fn new(calibration: Calibration, path: &Path) -> Result<Problem> {
        let invalid = |field: &str, reason: String| Error::Invalid {
            path: path.to_path_buf(),
            field: field.into(),
            reason,
        };
        let c = &calibration;
        let dir = path.parent().unwrap_or(Path::new("."));
        for (field, p) in [("scene", &c.scene), ("lab", &c.lab)] {
            if p.as_os_str().is_empty() {
                return Err(invalid(
                    field,
                    "required: a file, relative to this one".into(),
                ));
            }
        }
        let scene_path = dir.join(&c.scene);
        let mut scene = Scene::load(&scene_path)?;
        for s in &c.set {
            overrides::apply(&mut scene, s, path)?;
        }
        let lab = lab::read(&dir.join(&c.lab))?;
        if c.parameters.is_empty() {
            return Err(invalid(
                "parameters",
                "name at least one, e.g. [(key: \"bond_rate\", min: 0.2, max: 1.0)]".into(),
            ));
        }
        let mut fields = Vec::new();
        for (k, p) in c.parameters.iter().enumerate() {
            let field = overrides::resolve_key(&scene, &p.key, path)?;
            if fields.contains(&field) {
                return Err(invalid(
                    &format!("parameters[{k}].key"),
                    format!("`{field}` is fitted twice"),
                ));
            }
            fields.push(field);
            if !(p.min.is_finite() && p.max.is_finite() && p.min < p.max) {
                return Err(invalid(
                    &format!("parameters[{k}]"),
                    format!(
                        "needs finite bounds with min < max, got [{}, {}]",
                        p.min, p.max
                    ),
                ));
            }
        }
        let mut seeds = c.seeds.clone();
        seeds.sort_unstable();
        seeds.dedup();
        if seeds.len() != c.seeds.len() || seeds.is_empty() {
            return Err(invalid("seeds", "at least one, each once".into()));
        }
        if !(1..=MAX_BUDGET).contains(&c.budget) {
            let reason = format!("must lie in [1, {MAX_BUDGET}], got {}", c.budget);
            return Err(invalid("budget", reason));
        }
        if c.start_points == Some(0) {
            return Err(invalid("start_points", "at least 1".into()));
        }
        if !(c.resolution > 0.0 && c.resolution <= 0.1) {
            let reason = format!("must lie in (0, 0.1], got {}", c.resolution);
            return Err(invalid("resolution", reason));
        }
        let weights = [
            ("tolerance", c.tolerance),
            ("objective.peak_weight", c.objective.peak_weight),
            ("objective.modulus_weight", c.objective.modulus_weight),
        ];
        for (field, w) in weights {
            if !(w.is_finite() && w >= 0.0) {
                return Err(invalid(field, format!("must be finite and ≥ 0, got {w}")));
            }
        }
        if c.method == Method::Brent && c.parameters.len() != 1 {
            let reason = format!("Brent fits one parameter; {} are named", c.parameters.len());
            return Err(invalid("method", reason));
        }
        scene.protocol.confining_kpa = lab.iter().map(|l| l.confining_kpa).collect();
        scene.protocol.final_strain = lab.iter().map(LabCurve::final_strain).fold(0.0, f64::max);
        scene.protocol.post_peak_stop = None;
        scene.sweep = None;
        let window = scene.protocol.modulus_window;
        if c.objective.modulus_weight > 0.0
            && let Some(l) = lab
                .iter()
                .find(|l| misfit::lab_modulus(l, window).is_none())
        {
            return Err(invalid(
                "objective.modulus_weight",
                format!(
                    "the lab curve at σ3 = {} kPa has too few points in the modulus window {window:?} of its peak",
                    l.confining_kpa
                ),
            ));
        }
        let problem = Problem {
            path: path.to_path_buf(),
            calibration,
            scene,
            scene_path,
            lab,
        };
        // Every bound must give a valid scene, so that no point of the search is refused.
        let d = problem.calibration.parameters.len();
        for u in [vec![0.0; d], vec![1.0; d]] {
            let s = problem.scene_at(&problem.values(&u), seeds[0])?;
            crate::scene::validate::validate(&s, &problem.scene_path)?;
        }
        Ok(problem)
    }

    /// The fitted keys, as the calibration names them.
    pub fn keys(&self) -> Vec<String> {
        let params = &self.calibration.parameters;
        params.iter().map(|p| p.key.clone()).collect()
    }

    /// The point of the unit cube at the parameters' `values`.
    pub fn unit(&self, values: &[f64]) -> Vec<f64> {
        let params = &self.calibration.parameters;
        params
            .iter()
            .zip(values)
            .map(|(p, &v)| (v - p.min) / (p.max - p.min))
            .collect()
    }

    /// The parameters' values at `u` of the unit cube.
    pub fn values(&self, u: &[f64]) -> Vec<f64> {
        let params = &self.calibration.parameters;
        params
            .iter()
            .zip(u)
            .map(|(p, &x)| p.min + x * (p.max - p.min))
            .collect()
    }

    /// The scene of the parameters `values` at `seed`.
    pub fn scene_at(&self, values: &[f64], seed: u64) -> Result<Scene> {
        let mut s = self.scene.clone();
        for (p, &v) in self.calibration.parameters.iter().zip(values) {
            overrides::set_number(&mut s, &p.key, v, &self.path)?;
        }
        s.seed = seed;
        Ok(s)
    }

    /// The search's settings.
    pub fn settings(&self) -> Settings {
        let c = &self.calibration;
        let dims = c.parameters.len();
        Settings {
            dims,
            start_points: c
                .start_points
                .unwrap_or(if dims == 1 { 5 } else { 4 * dims }),
            budget: c.budget,
            resolution: c.resolution,
            tolerance: c.tolerance,
            seed: c.start_seed,
            method: c.method,
        }
    }

    /// The pressures of the lab curves [kPa].
    pub fn confining_kpa(&self) -> Vec<f64> {
        self.lab.iter().map(|l| l.confining_kpa).collect()
    }

    /// The misfit of a simulation: the mean over the lab's pressures.
    pub fn misfit(&self, curves: &[Vec<Record>]) -> f64 {
        let window = self.scene.protocol.modulus_window;
        let objective = &self.calibration.objective;
        let sum: f64 = self
            .lab
            .iter()
            .zip(curves)
            .map(|(lab, records)| objective.misfit(lab, records, window))
            .sum();
        sum / self.lab.len() as f64
    }

    /// The sweep scene of the start (every start point at every seed), for a cluster: run it
    /// with `loess-dem sweep --shard K/N`, then `calibrate --from-sweep` reads it back.
    pub fn start_sweep(&self) -> Scene {
        let settings = self.settings();
        let start = search::latin_hypercube(settings.start_points, settings.dims, settings.seed);
        let seeds = &self.calibration.seeds;
        let points: Vec<(Vec<f64>, u64)> = start
            .iter()
            .flat_map(|u| {
                let values = self.values(&settings.snap(u));
                seeds.iter().map(move |&s| (values.clone(), s))
            })
            .collect();
        let mut parameters: Vec<SweepParameter> = self
            .keys()
            .into_iter()
            .enumerate()
            .map(|(k, key)| SweepParameter {
                key,
                values: points.iter().map(|p| p.0[k]).collect(),
            })
            .collect();
        parameters.push(SweepParameter {
            key: "seed".into(),
            values: points.iter().map(|p| p.1 as f64).collect(),
        });
        let mut s = self.scene.clone();
        s.name = format!("{}_calibration_start", s.name);
        s.sweep = Some(Sweep {
            mode: SweepMode::Zip,
            parameters,
        });
        s
    }
}

/// Where and how a calibration runs.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Output folder: `evaluations.csv`, `calibration.json`, figures.
    pub out: PathBuf,
    /// Clear an output folder that holds another calibration.
    pub force: bool,
    /// Sweep folders (of [`Problem::start_sweep`]) whose cases are read into the log first.
    pub from_sweeps: Vec<PathBuf>,
}

/// The best value of one parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fitted {
    /// The scene key.
    pub key: String,
    /// The estimate (see [`Report::estimate`]).
    pub value: f64,
    /// The value of the evaluated point of least mean misfit.
    pub best_evaluated: f64,
    /// Its bounds.
    pub bounds: [f64; 2],
    /// Each seed's own estimate, from its misfits alone.
    pub per_seed: Vec<f64>,
    /// Standard deviation of `per_seed` (0 for one seed): the value's uncertainty from the
    /// specimen's randomness.
    pub spread: f64,
}

/// How the estimate was taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Estimate {
    /// The vertex of the quadratic response surface through the better half of the points.
    Surrogate,
    /// The evaluated point of least mean misfit (no convex surface fits the points).
    BestPoint,
}

/// `calibration.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// The estimated parameters.
    pub parameters: Vec<Fitted>,
    /// How they were estimated.
    pub estimate: Estimate,
    /// Their mean misfit (they are simulated at every seed).
    pub misfit: f64,
    /// Their misfit at each seed.
    pub misfit_per_seed: Vec<f64>,
    /// Seeds of the replicates.
    pub seeds: Vec<u64>,
    /// Lab confining pressures [kPa].
    pub confining_kpa: Vec<f64>,
    /// Lab peak deviatoric stress at each [kPa].
    pub lab_peak_kpa: Vec<f64>,
    /// The best point's strength at each, mean over the seeds [kPa].
    pub strength_kpa: Vec<f64>,
    /// Distinct points evaluated at every seed.
    pub evaluations: usize,
    /// Simulations (points × seeds), failed ones included.
    pub simulations: usize,
    /// Simulations that failed (scored [`misfit::FAILED`]).
    pub failed: usize,
    /// The method used.
    pub method: Method,
    /// Why the search ended.
    pub stop: Stop,
    /// Wall-clock time of this invocation [s].
    pub wall_seconds: f64,
}

/// Runs the calibration into `options.out`: the log read back (and the sweeps given), the
/// search, then `calibration.json`, the best curves and the figures.
pub fn run(problem: &Problem, options: &Options, monitor: &dyn Monitor) -> Result<Report> {
    let start = Instant::now();
    prepare_folder(problem, &options.out, options.force)?;
    let log = Log::open(
        &options.out.join("evaluations.csv"),
        &problem.keys(),
        &problem.confining_kpa(),
    )?;
    let evaluator = Evaluator {
        problem,
        log: &log,
        packings: Packings::default(),
        curves: Mutex::default(),
        monitor,
    };
    for dir in &options.from_sweeps {
        evaluator.import(dir)?;
    }
    let settings = problem.settings();
    let stop = search::run(&settings, &evaluator)?;
    let report = evaluator.report(&settings, stop, start)?;
    // An earlier invocation that reached the same estimate wrote its curves already.
    let earlier = std::fs::read_to_string(options.out.join("calibration.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<Report>(&t).ok())
        .filter(|r| estimate_of(r) == estimate_of(&report));
    output::write_json(&options.out.join("calibration.json"), &report)?;
    evaluator.draw(&report, &options.out, earlier.is_some())?;
    Ok(report)
}

/// Makes `out` ready: new, or holding this same calibration (it resumes), or cleared by
/// `force`; writes the resolved inputs that identify it.
fn prepare_folder(problem: &Problem, out: &Path, force: bool) -> Result<()> {
    let inputs = [
        (
            "calibration.resolved.ron",
            ron::ser::to_string_pretty(&problem.calibration, Default::default())
                .expect("a calibration always serialises"),
        ),
        ("scene.resolved.ron", problem.scene.to_ron()),
        ("lab.csv", lab::to_csv(&problem.lab)),
    ];
    let busy = std::fs::read_dir(out).is_ok_and(|mut d| d.next().is_some());
    if busy {
        let differs = inputs.iter().find(|(name, text)| {
            std::fs::read_to_string(out.join(name)).ok().as_ref() != Some(text)
        });
        match (differs, force) {
            (None, _) if !force => return Ok(()),
            (Some((name, _)), false) => {
                return Err(Error::Input {
                    path: out.to_path_buf(),
                    reason: format!(
                        "holds another calibration (its {name} differs from this one's): choose another --out, or add --force to clear it"
                    ),
                });
            }
            _ => std::fs::remove_dir_all(out).map_err(|e| Error::io(out, e))?,
        }
    }
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    for (name, text) in &inputs {
        output::write_text(&out.join(name), text)?;
    }
    Ok(())
}

/// The search's objective: points simulated at every seed, from the log when it has them.
struct Evaluator<'a> {
    problem: &'a Problem,
    log: &'a Log,
    /// Specimens shared by the points (the fitted bond parameters do not change genesis).
    packings: Packings,
    /// The curves of the points simulated in this invocation, by point and seed.
    curves: Mutex<HashMap<evaluations::Key, Vec<Vec<Record>>>>,
    monitor: &'a dyn Monitor,
}

impl search::Objective for Evaluator<'_> {
    fn misfits(&self, points: &[Vec<f64>]) -> Result<Vec<f64>> {
        let values: Vec<Vec<f64>> = points.iter().map(|u| self.problem.values(u)).collect();
        let seeds = &self.problem.calibration.seeds;
        let todo: Vec<(&Vec<f64>, u64)> = values
            .iter()
            .flat_map(|v| seeds.iter().map(move |&s| (v, s)))
            .filter(|(v, s)| self.log.get(&evaluations::key(v, *s)).is_none())
            .collect();
        // The first point's seeds make the specimens; the rest then share them.
        let first = todo.len().min(seeds.len());
        for batch in [&todo[..first], &todo[first..]] {
            batch
                .par_iter()
                .map(|&(v, s)| self.evaluate(v, s))
                .collect::<Result<Vec<()>>>()?;
        }
        let misfits = values.iter().map(|v| self.mean_misfit(v)).collect();
        self.progress();
        Ok(misfits)
    }
}

impl Evaluator<'_> {
    /// Simulates `values` at `seed` and logs it; an interrupt is not logged.
    fn evaluate(&self, values: &[f64], seed: u64) -> Result<()> {
        let t0 = Instant::now();
        let problem = self.problem;
        let sim = problem
            .scene_at(values, seed)
            .and_then(|s| job::simulate(&s, &problem.scene_path, &(), Some(&self.packings)));
        let secs = t0.elapsed().as_secs_f64();
        let evaluation = match sim {
            Err(e @ Error::Interrupted { .. }) => return Err(e),
            Ok(Simulation { summary, curves }) => {
                let e = Evaluation {
                    values: values.to_vec(),
                    seed,
                    misfit: problem.misfit(&curves),
                    strength_kpa: summary.tests.iter().map(|t| Some(t.strength_kpa)).collect(),
                    wall_seconds: secs,
                    error: None,
                };
                let mut kept = self.curves.lock().unwrap_or_else(|e| e.into_inner());
                kept.insert(e.key(), curves);
                e
            }
            Err(e) => Evaluation {
                values: values.to_vec(),
                seed,
                misfit: misfit::FAILED,
                strength_kpa: vec![None; problem.lab.len()],
                wall_seconds: secs,
                error: Some(e.to_string()),
            },
        };
        self.log.push(evaluation)
    }

    /// The mean misfit of `values` over the seeds (every seed is in the log).
    fn mean_misfit(&self, values: &[f64]) -> f64 {
        let seeds = &self.problem.calibration.seeds;
        let sum: f64 = seeds
            .iter()
            .map(|&s| {
                self.log
                    .get(&evaluations::key(values, s))
                    .map_or(misfit::FAILED, |e| e.misfit)
            })
            .sum();
        sum / seeds.len() as f64
    }

    /// Every point evaluated at every seed, with its mean misfit, in the log's order.
    fn points(&self) -> Vec<(Vec<f64>, f64)> {
        let seeds = &self.problem.calibration.seeds;
        let mut points: Vec<Vec<f64>> = Vec::new();
        for e in self.log.all() {
            if !points.contains(&e.values) {
                points.push(e.values);
            }
        }
        points
            .into_iter()
            .filter(|v| {
                seeds
                    .iter()
                    .all(|&s| self.log.get(&evaluations::key(v, s)).is_some())
            })
            .map(|v| {
                let m = self.mean_misfit(&v);
                (v, m)
            })
            .collect()
    }

    /// Every point evaluated at `seed`, with its misfit there, in the log's order.
    fn points_at(&self, seed: u64) -> Vec<(Vec<f64>, f64)> {
        self.points()
            .into_iter()
            .map(|(v, _)| {
                let m = self
                    .log
                    .get(&evaluations::key(&v, seed))
                    .map_or(misfit::FAILED, |e| e.misfit);
                (v, m)
            })
            .collect()
    }

    /// Reports the best misfit so far to the monitor.
    fn progress(&self) {
        let points = self.points();
        let budget = self.problem.calibration.budget;
        if let Some((v, m)) = points.iter().min_by(|a, b| a.1.total_cmp(&b.1)) {
            let at: Vec<String> = self
                .problem
                .keys()
                .iter()
                .zip(v)
                .map(|(k, x)| format!("{k} {x:.4}"))
                .collect();
            let stage = format!("best misfit {m:.4} at {}", at.join(", "));
            self.monitor
                .progress("calibration", &stage, points.len() as f64 / budget as f64);
        }
    }

    /// Reads the completed cases of a start sweep's folder into the log.
    fn import(&self, dir: &Path) -> Result<()> {
        let report = crate::sweep::read(dir)?;
        let mut keys = self.problem.keys();
        keys.push("seed".into());
        if report.keys != keys {
            return Err(Error::Input {
                path: dir.join("sweep.json"),
                reason: format!(
                    "sweeps {:?}, not this calibration's {keys:?} (write its start with --write-start)",
                    report.keys
                ),
            });
        }
        let d = keys.len() - 1;
        for case in &report.cases {
            let (values, seed) = (&case.case.values[..d], case.case.values[d] as u64);
            if self.log.get(&evaluations::key(values, seed)).is_some() {
                continue;
            }
            let evaluation = match &case.error {
                Some(error) => Evaluation {
                    values: values.to_vec(),
                    seed,
                    misfit: misfit::FAILED,
                    strength_kpa: vec![None; self.problem.lab.len()],
                    wall_seconds: case.wall_seconds,
                    error: Some(error.clone()),
                },
                None => {
                    let records = plot::read_curves(&dir.join(&case.folder).join("curves.csv"))?;
                    let curves: Vec<Vec<Record>> = plot::by_test(&records)
                        .into_iter()
                        .map(|(_, r)| r.into_iter().cloned().collect())
                        .collect();
                    Evaluation {
                        values: values.to_vec(),
                        seed,
                        misfit: self.problem.misfit(&curves),
                        strength_kpa: case.strength_kpa.iter().map(|&s| Some(s)).collect(),
                        wall_seconds: case.wall_seconds,
                        error: None,
                    }
                }
            };
            self.log.push(evaluation)?;
        }
        Ok(())
    }

    /// The report of the search. The estimate is the vertex of the quadratic response surface
    /// through the better half of the points ([`surrogate`]), simulated at every seed like
    /// any point (it is the one whose curves are drawn), or the best point where no convex
    /// surface fits; each seed's own estimate gives the spread.
    fn report(&self, settings: &Settings, stop: Stop, start: Instant) -> Result<Report> {
        let problem = self.problem;
        let seeds = &problem.calibration.seeds;
        let unit = |points: Vec<(Vec<f64>, f64)>| -> Vec<(Vec<f64>, f64)> {
            // Snapped, so that an evaluated point maps back to its own bits.
            let snap = |v: &[f64]| settings.snap(&problem.unit(v));
            points.into_iter().map(|(v, m)| (snap(&v), m)).collect()
        };
        let lowest = |points: &[(Vec<f64>, f64)]| {
            points
                .iter()
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|p| p.0.clone())
        };
        let points = unit(self.points());
        let best =
            lowest(&points).ok_or_else(|| Error::Calibration("no point was evaluated".into()))?;
        let (estimate, at) = match surrogate::vertex(&points) {
            Some(u) => (Estimate::Surrogate, settings.snap(&u)),
            None => (Estimate::BestPoint, best.clone()),
        };
        let misfit = search::Objective::misfits(self, std::slice::from_ref(&at))?[0];
        let per_seed: Vec<Vec<f64>> = seeds
            .iter()
            .map(|&s| {
                let mine = unit(self.points_at(s));
                let u = surrogate::vertex(&mine).or_else(|| lowest(&mine));
                problem.values(&u.expect("every seed has the points"))
            })
            .collect();
        let (value, best) = (problem.values(&at), problem.values(&best));
        let parameters = problem
            .calibration
            .parameters
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let values: Vec<f64> = per_seed.iter().map(|v| v[k]).collect();
                Fitted {
                    key: p.key.clone(),
                    value: value[k],
                    best_evaluated: best[k],
                    bounds: [p.min, p.max],
                    spread: standard_deviation(&values),
                    per_seed: values,
                }
            })
            .collect();
        let rows = self.log.all();
        let of = |s: u64| {
            self.log
                .get(&evaluations::key(&value, s))
                .expect("just evaluated")
        };
        let strength_kpa = (0..problem.lab.len())
            .map(|j| {
                let s: Vec<f64> = seeds
                    .iter()
                    .filter_map(|&s| of(s).strength_kpa[j])
                    .collect();
                s.iter().sum::<f64>() / s.len().max(1) as f64
            })
            .collect();
        Ok(Report {
            parameters,
            estimate,
            misfit,
            misfit_per_seed: seeds.iter().map(|&s| of(s).misfit).collect(),
            seeds: seeds.clone(),
            confining_kpa: problem.confining_kpa(),
            lab_peak_kpa: problem.lab.iter().map(LabCurve::peak_kpa).collect(),
            strength_kpa,
            evaluations: self.points().len(),
            simulations: rows.len(),
            failed: rows.iter().filter(|e| e.error.is_some()).count(),
            method: settings.method,
            stop,
            wall_seconds: start.elapsed().as_secs_f64(),
        })
    }

    /// The best point's curves at `seed`: kept from this invocation, read from the `file` an
    /// earlier one wrote for it (`written`), or simulated again.
    fn best_curves(
        &self,
        best: &[f64],
        seed: u64,
        file: &Path,
        written: bool,
    ) -> Result<Vec<Vec<Record>>> {
        if written && file.exists() {
            let records = plot::read_curves(file)?;
            let tests = plot::by_test(&records).into_iter();
            return Ok(tests
                .map(|(_, r)| r.into_iter().cloned().collect())
                .collect());
        }
        let key = evaluations::key(best, seed);
        if let Some(c) = self
            .curves
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .get(&key)
        {
            return Ok(c.clone());
        }
        let problem = self.problem;
        let scene = problem.scene_at(best, seed)?;
        Ok(job::simulate(&scene, &problem.scene_path, &(), Some(&self.packings))?.curves)
    }

    /// Writes `best_curves_seed<S>.csv` and draws `fit` (lab against the best point's curves)
    /// and `misfit` (every evaluation's misfit, and the best so far).
    fn draw(&self, report: &Report, out: &Path, written: bool) -> Result<()> {
        let best: Vec<f64> = report.parameters.iter().map(|p| p.value).collect();
        let mut series = Vec::new();
        for (j, lab) in self.problem.lab.iter().enumerate() {
            series.push(plot::Series {
                name: format!("lab σ3 {} kPa", lab.confining_kpa),
                points: lab.points.iter().map(|&(e, q)| (100.0 * e, q)).collect(),
                style: plot::Style::Markers,
                colour: j,
            });
        }
        for (k, &seed) in report.seeds.iter().enumerate() {
            let file = out.join(format!("best_curves_seed{seed}.csv"));
            let curves = self.best_curves(&best, seed, &file, written)?;
            let mut writer = CurveWriter::create(&file)?;
            for (j, records) in curves.iter().enumerate() {
                for r in records {
                    writer.write(r)?;
                }
                if k == 0 {
                    series.push(plot::Series {
                        name: format!(
                            "fit σ3 {} kPa (seed {seed})",
                            self.problem.lab[j].confining_kpa
                        ),
                        points: records
                            .iter()
                            .map(|r| (100.0 * r.axial_strain, r.deviatoric_kpa))
                            .collect(),
                        style: plot::Style::Line,
                        colour: j,
                    });
                }
            }
        }
        let at: Vec<String> = report
            .parameters
            .iter()
            .map(|p| format!("{} {:.4}", p.key, p.value))
            .collect();
        plot::stress_strain(
            &out.join("fit"),
            &format!("lab against the fit: {}", at.join(", ")),
            series,
        )?;
        let points = self.points();
        let mut best_so_far = f64::INFINITY;
        let running: Vec<(f64, f64)> = points
            .iter()
            .enumerate()
            .map(|(k, p)| {
                best_so_far = best_so_far.min(p.1);
                ((k + 1) as f64, best_so_far)
            })
            .collect();
        let chart = plot::Chart {
            title: "misfit against evaluations".into(),
            x_label: "evaluation".into(),
            y_label: "misfit".into(),
            series: vec![
                plot::Series {
                    name: "each point".into(),
                    points: points
                        .iter()
                        .enumerate()
                        .map(|(k, p)| ((k + 1) as f64, p.1))
                        .collect(),
                    style: plot::Style::Points,
                    colour: 0,
                },
                plot::Series {
                    name: "best so far".into(),
                    points: running,
                    style: plot::Style::Line,
                    colour: 1,
                },
            ],
        };
        plot::draw_charts(&out.join("misfit"), &[chart])?;
        Ok(())
    }
}

/// The estimated values of a report, by their bits.
fn estimate_of(report: &Report) -> Vec<u64> {
    report
        .parameters
        .iter()
        .map(|p| p.value.to_bits())
        .collect()
}

/// The sample standard deviation (0 for fewer than two values).
fn standard_deviation(values: &[f64]) -> f64 {
    let n = values.len() as f64;
    if values.len() < 2 {
        return 0.0;
    }
    let mean = values.iter().sum::<f64>() / n;
    (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
}
