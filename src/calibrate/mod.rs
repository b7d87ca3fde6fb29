//! Calibration of micro-parameters against laboratory curves (paper §4, docs/calibration.md):
//! a calibration file names a base scene, the lab curves and the parameters to fit; the search
//! ([`search`]) asks for the misfit ([`misfit`]) of points, each simulated at every seed in
//! memory ([`crate::job::simulate`]) and logged ([`evaluations`]) as soon as it finishes.

pub mod evaluations;
pub mod gaussian_process;
pub mod lab;
pub mod misfit;
pub mod noise;
pub mod posterior;
pub mod search;
pub mod surrogate;
#[cfg(test)]
mod tests;
pub mod wet_dry;

mod evaluator;
mod figures;
mod problem;

pub use problem::{Calibration, MAX_BUDGET, Parameter, Problem};

use crate::error::{Error, Result};
use crate::output;
use crate::output::folders::CalibrationFolder;
use crate::protocol::{Monitor, Packings};
use evaluations::Log;
use evaluator::Evaluator;
use search::{Method, Stop};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

/// Where and how a calibration runs.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Output folder: `evaluations.csv`, `calibration.json`, figures.
    pub out: PathBuf,
    /// Clear an output folder that holds another calibration.
    pub force: bool,
    /// Sweep folders (of [`Problem::start_sweep`]) whose cases are read into the log first.
    pub from_sweeps: Vec<PathBuf>,
    /// Packings shared with other runs: a store on disk ([`Packings::stored`]) or those of
    /// other simulations in this process [default: the calibration's own].
    pub packings: Option<Arc<Packings>>,
    /// Simulate each batch of points on this cluster, as a job array, instead of here; the
    /// answer is the same [default: here].
    pub cluster: Option<crate::cluster::Cluster>,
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
    /// Standard deviation of `per_seed` (0 for one seed): how far the seeds' specimens
    /// disagree, a part of the uncertainty only.
    pub spread: f64,
    /// The posterior: mean, standard deviation and credible interval (docs/calibration.md,
    /// *Uncertainty*); `None` for the start only, or when too few replicate specimens ran to
    /// measure the noise.
    pub posterior: Option<posterior::Marginal>,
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
    /// Lab confining pressures \[kPa\].
    pub confining_kpa: Vec<f64>,
    /// Lab peak deviatoric stress at each \[kPa\].
    pub lab_peak_kpa: Vec<f64>,
    /// The best point's strength at each, mean over the seeds \[kPa\].
    pub strength_kpa: Vec<f64>,
    /// The posterior's correlations, noise, warnings and advice.
    pub uncertainty: Option<posterior::Uncertainty>,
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
    /// Wall-clock time of this invocation \[s\].
    pub wall_seconds: f64,
}

/// Runs the calibration into `options.out`: the log read back (and the sweeps given), the
/// search, then `calibration.json`, the best curves and the figures.
pub fn run(problem: &Problem, options: &Options, monitor: &dyn Monitor) -> Result<Report> {
    let start = Instant::now();
    let folder = CalibrationFolder::new(&options.out);
    prepare_folder(problem, &folder, options.force)?;
    let log = Log::open(
        &folder.evaluations(),
        &problem.keys(),
        &problem.confining_kpa(),
    )?;
    let packings = options.packings.clone().unwrap_or_default();
    let evaluator = Evaluator::new(problem, &log, packings, monitor, options);
    for dir in &options.from_sweeps {
        evaluator.import(dir)?;
    }
    let settings = problem.settings();
    let (stop, visited) = search::run(&settings, &evaluator)?;
    let (estimate, at, best) = evaluator.estimate(&visited)?;
    let posterior = evaluator.posterior(&settings, &visited, &at, &options.out)?;
    let found = evaluator::Search {
        estimate,
        at,
        best,
        stop,
        visited,
    };
    let report = evaluator.report(&settings, found, posterior.as_ref(), start)?;
    // An earlier invocation that reached the same estimate wrote its curves already.
    let earlier = std::fs::read_to_string(folder.report())
        .ok()
        .and_then(|t| serde_json::from_str::<Report>(&t).ok())
        .filter(|r| estimate_of(r) == estimate_of(&report));
    output::write_json(&folder.report(), &report)?;
    evaluator.draw(&report, &options.out, earlier.is_some())?;
    if let Some(p) = &posterior {
        figures::posterior(problem, &report, p, &folder.figure("posterior"))?;
    }
    Ok(report)
}

/// Makes `out` ready: new, or holding this same calibration (it resumes), or cleared by
/// `force`; writes the resolved inputs that identify it.
fn prepare_folder(problem: &Problem, folder: &CalibrationFolder, force: bool) -> Result<()> {
    let out = folder.root();
    // The files' paths are left out: scene.resolved.ron and lab.csv hold what they say, so
    // a folder (or the files) moved elsewhere still resumes.
    let pathless = Calibration {
        scene: PathBuf::new(),
        lab: PathBuf::new(),
        ..problem.calibration.clone()
    };
    let inputs = [
        (
            folder.calibration(),
            ron::ser::to_string_pretty(&pathless, Default::default())
                .expect("a calibration always serialises"),
        ),
        (folder.scene(), problem.scene.to_ron()),
        (folder.lab(), lab::to_csv(&problem.lab)),
    ];
    let busy = std::fs::read_dir(out).is_ok_and(|mut d| d.next().is_some());
    if busy {
        let differs = (inputs.iter())
            .find(|(file, text)| std::fs::read_to_string(file).ok().as_ref() != Some(text));
        match (differs, force) {
            (None, _) if !force => return Ok(()),
            (Some((file, _)), false) => {
                let name = file.file_name().unwrap_or_default().to_string_lossy();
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
    for (file, text) in &inputs {
        output::write_text(file, text)?;
    }
    Ok(())
}

/// The estimated values of a report, by their bits.
fn estimate_of(report: &Report) -> Vec<u64> {
    report
        .parameters
        .iter()
        .map(|p| p.value.to_bits())
        .collect()
}
