//! The calibration file and the problem it poses: the base scene set up as the lab tested,
//! the lab curves, the fitted parameters and their unit cube.

use super::lab::{self, LabCurve};
use super::misfit::{self, Objective};
use super::posterior::Evidence;
use super::search::{Method, Settings};
use crate::error::{Error, Result};
use crate::records::Record;
use crate::scene::{self, Scene, Sweep, SweepMode, SweepParameter, overrides};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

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
    /// The lab curves (CSV: `confining_kpa,axial_strain,deviatoric_kpa[,volumetric_strain]
    /// [,specimen]`).
    pub lab: PathBuf,
    /// The parameters to fit, each a scene key with its bounds.
    pub parameters: Vec<Parameter>,
    /// Weights of the objective's peak and modulus terms.
    pub objective: Objective,
    /// How the start is refined.
    pub method: Method,
    /// Seeds of the replicate specimens each point is simulated on.
    pub seeds: Vec<u64>,
    /// Seeds of the specimens simulated at the search's estimate to stand in for the lab:
    /// with `seeds` they measure the misfit's scatter between specimens, the likelihood's
    /// noise (at least as many as the lab has specimens at one pressure).
    pub stand_in_seeds: Vec<u64>,
    /// Points of the budget kept for the posterior, placed where they narrow it most
    /// [default: 4 per parameter]; the posterior also takes what the search leaves.
    pub posterior_points: Option<usize>,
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
            stand_in_seeds: vec![1001, 1002, 1003],
            posterior_points: None,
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
    /// The lab curves, by increasing σ3, then specimen.
    pub lab: Vec<LabCurve>,
    /// The index in [`Problem::confining_kpa`] of each lab curve's pressure.
    pressure_of: Vec<usize>,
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
        let (pressures, pressure_of) = lab::pressures(&lab);
        let specimens = (0..pressures.len())
            .map(|p| pressure_of.iter().filter(|&&q| q == p).count())
            .max()
            .unwrap_or(1);
        let mut stand_ins = c.stand_in_seeds.clone();
        stand_ins.sort_unstable();
        stand_ins.dedup();
        if stand_ins.len() != c.stand_in_seeds.len()
            || stand_ins.len() < specimens
            || stand_ins.iter().any(|s| seeds.contains(s))
        {
            let reason = format!(
                "at least {specimens} (the lab's most specimens at one pressure), each once and none of `seeds`, got {:?}",
                c.stand_in_seeds
            );
            return Err(invalid("stand_in_seeds", reason));
        }
        if !(1..=MAX_BUDGET).contains(&c.budget) {
            let reason = format!("must lie in [1, {MAX_BUDGET}], got {}", c.budget);
            return Err(invalid("budget", reason));
        }
        if c.start_points == Some(0) {
            return Err(invalid("start_points", "at least 1".into()));
        }
        if c.posterior_points.is_some_and(|n| n >= c.budget) {
            let reason = format!("must be below the budget ({})", c.budget);
            return Err(invalid("posterior_points", reason));
        }
        if !(c.resolution > 0.0 && c.resolution <= 0.1) {
            let reason = format!("must lie in (0, 0.1], got {}", c.resolution);
            return Err(invalid("resolution", reason));
        }
        let weights = [
            ("tolerance", c.tolerance),
            ("objective.peak_weight", c.objective.peak_weight),
            ("objective.modulus_weight", c.objective.modulus_weight),
            ("objective.volumetric_weight", c.objective.volumetric_weight),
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
        scene.protocol.confining_kpa = pressures;
        scene.protocol.final_strain = lab.iter().map(LabCurve::final_strain).fold(0.0, f64::max);
        scene.protocol.post_peak_stop = None;
        scene.sweep = None;
        if c.objective.volumetric_weight > 0.0
            && let Some(l) = lab.iter().find(|l| l.volumetric.is_none())
        {
            return Err(invalid(
                "objective.volumetric_weight",
                format!(
                    "the lab curve at σ3 = {} kPa has no volumetric_strain column to fit",
                    l.confining_kpa
                ),
            ));
        }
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
            pressure_of,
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

    /// `key value` of each parameter, joined by commas, each value to the decimals its grid
    /// step resolves (0.004 shows three, 4 kPa none): for titles and progress lines.
    pub fn describe(&self, values: &[f64]) -> String {
        let c = &self.calibration;
        let shown: Vec<String> = c
            .parameters
            .iter()
            .zip(values)
            .map(|(p, v)| {
                let step = c.resolution * (p.max - p.min);
                let decimals = (-step.log10()).ceil().clamp(0.0, 6.0) as usize;
                format!("{} {v:.decimals$}", p.key)
            })
            .collect();
        shown.join(", ")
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

    /// The search's settings; its budget leaves the posterior's points.
    pub fn settings(&self) -> Settings {
        let c = &self.calibration;
        let dims = c.parameters.len();
        Settings {
            dims,
            start_points: c
                .start_points
                .unwrap_or(if dims == 1 { 5 } else { 4 * dims }),
            budget: c.budget - self.posterior_points(),
            resolution: c.resolution,
            tolerance: c.tolerance,
            seed: c.start_seed,
            method: c.method,
        }
    }

    /// Points of the budget kept for the posterior (at most a third of the budget).
    pub fn posterior_points(&self) -> usize {
        let c = &self.calibration;
        (c.posterior_points).unwrap_or((4 * c.parameters.len()).min(c.budget / 3))
    }

    /// The distinct pressures of the lab curves, increasing \[kPa\]: the simulated tests.
    pub fn confining_kpa(&self) -> Vec<f64> {
        self.scene.protocol.confining_kpa.clone()
    }

    /// The misfit of a simulation (one test per pressure) against the lab.
    pub fn misfit(&self, curves: &[Vec<Record>]) -> f64 {
        self.misfit_against(&self.lab, curves)
    }

    /// The misfit of a simulation against `lab`, curves laid out as the lab's (a stand-in
    /// for it): each pressure's mean over its specimens, then the mean over the pressures.
    pub fn misfit_against(&self, lab: &[LabCurve], curves: &[Vec<Record>]) -> f64 {
        let window = self.scene.protocol.modulus_window;
        let objective = &self.calibration.objective;
        let pressures = self.confining_kpa().len();
        let mut sum = vec![0.0; pressures];
        let mut count = vec![0usize; pressures];
        for (curve, &p) in lab.iter().zip(&self.pressure_of) {
            sum[p] += objective.misfit(curve, &curves[p], window);
            count[p] += 1;
        }
        let means = sum.iter().zip(&count).map(|(s, &n)| s / n.max(1) as f64);
        means.sum::<f64>() / pressures as f64
    }

    /// The index in [`Problem::confining_kpa`] of each lab curve's pressure.
    pub fn pressure_of(&self) -> &[usize] {
        &self.pressure_of
    }

    /// What the lab and the objective hold that can tell parameters apart.
    pub fn evidence(&self) -> Evidence {
        let objective = &self.calibration.objective;
        Evidence {
            pressures: self.confining_kpa().len(),
            modulus: objective.modulus_weight > 0.0,
            lab_volumetric: self.lab.iter().all(|l| l.volumetric.is_some()),
            volumetric: objective.volumetric_weight > 0.0,
        }
    }

    /// The sweep scene of the start (every start point at every seed), for a cluster: run it
    /// with `loess-dem sweep --shard K/N`, then `calibrate --from-sweep` reads it back.
    pub fn start_sweep(&self) -> Scene {
        let seeds = &self.calibration.seeds;
        let points: Vec<(Vec<f64>, u64)> = (self.settings().start().iter())
            .flat_map(|u| {
                let values = self.values(u);
                seeds.iter().map(move |&s| (values.clone(), s))
            })
            .collect();
        self.sweep_of(&points, "calibration_start")
    }

    /// The sweep scene whose cases are `points` (values, seed), named after the base scene
    /// and `what`.
    pub fn sweep_of(&self, points: &[(Vec<f64>, u64)], what: &str) -> Scene {
        let mut parameters: Vec<SweepParameter> = (self.keys().into_iter().enumerate())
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
        s.name = format!("{}_{what}", s.name);
        s.sweep = Some(Sweep {
            mode: SweepMode::Zip,
            parameters,
        });
        s
    }
}
