//! The search's objective: each point simulated in memory at every seed, scored, logged and
//! cached; the estimate and the figures from the log.

use super::evaluations::{self, Evaluation, Log};
use super::gaussian_process::GaussianProcess;
use super::noise::Noise;
use super::posterior::{self, Grid, Posterior};
use super::search::{self, Method, Settings, Stop};
use super::{Estimate, Fitted, Problem, Report, misfit, surrogate};
use crate::cluster::Cluster;
use crate::cluster::sweep::SweepJob;
use crate::error::{Error, Result};
use crate::job::{self, Simulation};
use crate::output::folders::{CalibrationFolder, SweepFolder};
use crate::output::{CurveWriter, plot};
use crate::protocol::{Monitor, Packings};
use crate::records::Record;
use rayon::prelude::*;
use std::collections::HashMap;
use std::hash::Hasher;
use std::path::Path;
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The posterior's refinement ends when a round moves no interval bound by more than this
/// share of its range.
const SETTLED: f64 = 0.02;

/// What the search found.
pub(super) struct Search {
    /// How the estimate was taken.
    pub estimate: Estimate,
    /// The estimate (unit cube).
    pub at: Vec<f64>,
    /// The evaluated point of least misfit (unit cube).
    pub best: Vec<f64>,
    /// Why the search ended.
    pub stop: Stop,
    /// The points it asked for (unit cube), in order.
    pub visited: Vec<Vec<f64>>,
}

/// The search's objective: points simulated at every seed, from the log when it has them.
pub(super) struct Evaluator<'a> {
    problem: &'a Problem,
    log: &'a Log,
    /// Specimens shared by the points (the fitted bond parameters do not change genesis).
    packings: Arc<Packings>,
    /// The curves of the points simulated in this invocation, by point and seed.
    curves: Mutex<HashMap<evaluations::Key, Vec<Vec<Record>>>>,
    monitor: &'a dyn Monitor,
    /// Where the points are simulated: here, or on this cluster.
    cluster: Option<&'a Cluster>,
    /// The calibration's folder.
    out: &'a Path,
}

impl search::Objective for Evaluator<'_> {
    fn misfits(&self, points: &[Vec<f64>]) -> Result<Vec<f64>> {
        let values: Vec<Vec<f64>> = points.iter().map(|u| self.problem.values(u)).collect();
        let seeds = &self.problem.calibration.seeds;
        let todo: Vec<(Vec<f64>, u64)> = values
            .iter()
            .flat_map(|v| seeds.iter().map(move |&s| (v.clone(), s)))
            .collect();
        self.simulate(&todo)?;
        let misfits = values.iter().map(|v| self.mean_misfit(v)).collect();
        self.progress();
        Ok(misfits)
    }
}

impl<'a> Evaluator<'a> {
    /// An evaluator logging into `log`, its specimens made as the points need them (or
    /// taken from `packings`).
    pub(super) fn new(
        problem: &'a Problem,
        log: &'a Log,
        packings: Arc<Packings>,
        monitor: &'a dyn Monitor,
        options: &'a super::Options,
    ) -> Self {
        Evaluator {
            problem,
            log,
            packings,
            curves: Mutex::default(),
            monitor,
            cluster: options.cluster.as_ref(),
            out: &options.out,
        }
    }

    /// Simulates the points (values, seed) of `batch` that the log does not have, here or
    /// on the cluster, and logs them.
    fn simulate(&self, batch: &[(Vec<f64>, u64)]) -> Result<()> {
        let todo: Vec<&(Vec<f64>, u64)> = (batch.iter())
            .filter(|(v, s)| self.log.get(&evaluations::key(v, *s)).is_none())
            .collect();
        let Some(first) = todo.first() else {
            return Ok(());
        };
        if let Some(cluster) = self.cluster {
            return self.on_cluster(cluster, &todo);
        }
        // The first point's seeds make the specimens; the rest then share them.
        let shared = todo.iter().take_while(|p| p.0 == first.0).count();
        for part in [&todo[..shared], &todo[shared..]] {
            part.par_iter()
                .map(|(v, s)| self.evaluate(v, *s))
                .collect::<Result<Vec<()>>>()?;
        }
        Ok(())
    }

    /// Simulates `todo` on the cluster, as one sweep (its folder named by the points, so
    /// that a calibration stopped while the sweep ran follows it again), and reads its
    /// cases into the log. Cases that failed are logged as failed; cases the cluster left
    /// without a result stop the calibration, to be continued by running it again.
    fn on_cluster(&self, cluster: &Cluster, todo: &[&(Vec<f64>, u64)]) -> Result<()> {
        let points: Vec<(Vec<f64>, u64)> = todo.iter().map(|&p| p.clone()).collect();
        let mut hash = std::hash::DefaultHasher::new();
        for (v, s) in &points {
            v.iter().for_each(|x| hash.write_u64(x.to_bits()));
            hash.write_u64(*s);
        }
        let calibration = CalibrationFolder::new(self.out);
        let folder = calibration.batch(&format!("batch_{:016x}", hash.finish()));
        let scene = self.problem.sweep_of(&points, "calibration_batch");
        let store = crate::cluster::absolute(&calibration.cluster_packings())?;
        let cluster = Cluster {
            packings: Some(cluster.packings.clone().unwrap_or(store)),
            ..cluster.clone()
        };
        let job = SweepJob::new(&scene, &self.problem.scene_path, folder.root(), &cluster)?;
        let outcome = crate::cluster::sweep::run(&job, &cluster.slurm, self.monitor)?;
        // Failed cases are failed evaluations; cases without a result stop the search.
        let left = outcome.collected.unfinished.len();
        if left > 0 {
            for f in &outcome.failures {
                log::warn!(
                    "task {} of {} ({}): cases {:?}; the end of its log:\n{}",
                    f.task,
                    folder.root().display(),
                    f.state,
                    f.cases,
                    f.log_tail
                );
            }
            return Err(Error::CasesUnfinished {
                left,
                total: points.len(),
            });
        }
        self.import(folder.root())
    }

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
                let strengths = summary.tests.iter().map(|t| t.strength_kpa);
                let e = self.scored(values, seed, &curves, strengths, secs);
                let mut kept = self.curves.lock().unwrap_or_else(|e| e.into_inner());
                kept.insert(e.key(), curves);
                e
            }
            Err(e) => {
                let pressures = problem.confining_kpa().len();
                Evaluation::failed(values, seed, pressures, secs, e.to_string())
            }
        };
        self.log.push(evaluation)
    }

    /// The evaluation of a simulation of `values` at `seed` that gave `curves` (one per
    /// lab pressure) and `strengths` [kPa] in `secs`.
    fn scored(
        &self,
        values: &[f64],
        seed: u64,
        curves: &[Vec<Record>],
        strengths: impl Iterator<Item = f64>,
        secs: f64,
    ) -> Evaluation {
        Evaluation {
            values: values.to_vec(),
            seed,
            misfit: self.problem.misfit(curves),
            strength_kpa: strengths.map(Some).collect(),
            wall_seconds: secs,
            error: None,
        }
    }

    /// The misfit of `values` at `seed`, from the log.
    fn misfit_at(&self, values: &[f64], seed: u64) -> f64 {
        self.log
            .get(&evaluations::key(values, seed))
            .map_or(misfit::FAILED, |e| e.misfit)
    }

    /// The mean misfit of `values` over the seeds (every seed is in the log).
    fn mean_misfit(&self, values: &[f64]) -> f64 {
        let seeds = &self.problem.calibration.seeds;
        let sum: f64 = seeds.iter().map(|&s| self.misfit_at(values, s)).sum();
        sum / seeds.len() as f64
    }

    /// Every point evaluated at every seed, in the log's order.
    fn complete(&self) -> Vec<Vec<f64>> {
        let seeds = &self.problem.calibration.seeds;
        let mut points: Vec<Vec<f64>> = Vec::new();
        for e in self.log.all() {
            if !points.contains(&e.values) {
                points.push(e.values);
            }
        }
        points.retain(|v| {
            seeds
                .iter()
                .all(|&s| self.log.get(&evaluations::key(v, s)).is_some())
        });
        points
    }

    /// Every point evaluated at every seed, with its mean misfit, in the log's order.
    fn points(&self) -> Vec<(Vec<f64>, f64)> {
        let with_misfit = |v: Vec<f64>| {
            let m = self.mean_misfit(&v);
            (v, m)
        };
        self.complete().into_iter().map(with_misfit).collect()
    }

    /// The points `units` (unit cube, evaluated at every seed) with their misfit: the mean
    /// over the seeds, or at `seed` alone.
    fn scored_units(&self, units: &[Vec<f64>], seed: Option<u64>) -> Vec<(Vec<f64>, f64)> {
        let misfit = |v: &[f64]| match seed {
            Some(s) => self.misfit_at(v, s),
            None => self.mean_misfit(v),
        };
        (units.iter())
            .map(|u| (u.clone(), misfit(&self.problem.values(u))))
            .collect()
    }

    /// Reports the best misfit so far to the monitor.
    fn progress(&self) {
        let points = self.points();
        let budget = self.problem.calibration.budget;
        if let Some((v, m)) = points.iter().min_by(|a, b| a.1.total_cmp(&b.1)) {
            let stage = format!("best misfit {m:.4} at {}", self.problem.describe(v));
            self.monitor
                .progress("calibration", &stage, points.len() as f64 / budget as f64);
        }
    }

    /// Reads the completed cases of a start sweep's folder into the log.
    pub(super) fn import(&self, dir: &Path) -> Result<()> {
        let report = crate::sweep::read(dir)?;
        let mut keys = self.problem.keys();
        keys.push("seed".into());
        if report.keys != keys {
            return Err(Error::Input {
                path: SweepFolder::new(dir).report(),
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
            let secs = case.wall_seconds;
            let evaluation = match &case.error {
                Some(error) => {
                    let pressures = self.problem.confining_kpa().len();
                    Evaluation::failed(values, seed, pressures, secs, error.clone())
                }
                None => {
                    let run = SweepFolder::new(dir).case(&case.folder);
                    let curves = plot::read_tests(&run.curves())?;
                    let strengths = case.strength_kpa.iter().copied();
                    let e = self.scored(values, seed, &curves, strengths, secs);
                    let mut kept = self.curves.lock().unwrap_or_else(|e| e.into_inner());
                    kept.insert(e.key(), curves);
                    e
                }
            };
            self.log.push(evaluation)?;
        }
        Ok(())
    }

    /// The search's estimate, in the unit cube, from the points it `visited` (so that a run
    /// continued from the log finds it again): the vertex of the quadratic response surface
    /// through the better half of them ([`surrogate`]), simulated at every seed like any point
    /// (it is the one whose curves are drawn), or the best point where no convex surface
    /// fits; and the best point.
    pub(super) fn estimate(&self, visited: &[Vec<f64>]) -> Result<(Estimate, Vec<f64>, Vec<f64>)> {
        let settings = self.problem.settings();
        let points = self.scored_units(visited, None);
        let best =
            lowest(&points).ok_or_else(|| Error::Calibration("no point was evaluated".into()))?;
        let (estimate, at) = match surrogate::vertex(&points) {
            Some(u) => (Estimate::Surrogate, settings.snap(&u)),
            None => (Estimate::BestPoint, best.clone()),
        };
        search::Objective::misfits(self, std::slice::from_ref(&at))?;
        Ok((estimate, at, best))
    }

    /// The curves of the estimate `at` (unit cube) at the fit's seeds and the stand-ins',
    /// each from this invocation, from `out/replicates/`, or simulated (and logged); a
    /// stand-in that fails is left out.
    fn replicates(&self, at: &[f64], out: &Path) -> Result<Vec<(u64, Vec<Vec<Record>>)>> {
        let problem = self.problem;
        let values = problem.values(at);
        let c = &problem.calibration;
        let seeds: Vec<u64> = c.seeds.iter().chain(&c.stand_in_seeds).copied().collect();
        let folder = CalibrationFolder::new(out);
        let dir = folder.replicates();
        std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        let name: Vec<String> = values
            .iter()
            .map(|v| format!("{:016x}", v.to_bits()))
            .collect();
        let found = |seed: u64| -> Result<Option<Vec<Vec<Record>>>> {
            let file = folder.replicate(&name.join("_"), seed);
            if file.exists() {
                return plot::read_tests(&file).map(Some);
            }
            let key = evaluations::key(&values, seed);
            let failed = self.log.get(&key).is_some_and(|e| e.error.is_some());
            if failed {
                return Ok(None);
            }
            let curves = self.curves_at(&values, seed)?;
            let mut writer = CurveWriter::create(&file)?;
            for r in curves.iter().flatten() {
                writer.write(r)?;
            }
            Ok(Some(curves))
        };
        let missing: Vec<(Vec<f64>, u64)> = (seeds.iter())
            .filter(|&&s| !folder.replicate(&name.join("_"), s).exists())
            .map(|&s| (values.clone(), s))
            .collect();
        self.simulate(&missing)?;
        let curves: Vec<Option<Vec<Vec<Record>>>> =
            seeds.par_iter().map(|&s| found(s)).collect::<Result<_>>()?;
        Ok(seeds
            .into_iter()
            .zip(curves)
            .filter_map(|(s, c)| Some((s, c?)))
            .collect())
    }

    /// The posterior of the parameters: the noise measured at the estimate `at` (unit cube),
    /// then the points of the budget the search left (`visited` its points), placed where
    /// they narrow it most, until its intervals settle; `None` for the start only (it
    /// simulates nothing beyond it) or when too few replicates ran.
    pub(super) fn posterior(
        &self,
        settings: &Settings,
        visited: &[Vec<f64>],
        at: &[f64],
        out: &Path,
    ) -> Result<Option<Posterior>> {
        let problem = self.problem;
        let c = &problem.calibration;
        if settings.method == Method::StartOnly {
            return Ok(None);
        }
        let replicates = self.replicates(at, out)?;
        // The noise needs the fit's own seeds at the estimate, first.
        let fitted = replicates.iter().take(c.seeds.len()).map(|r| r.0);
        if !fitted.eq(c.seeds.iter().copied()) {
            return Ok(None);
        }
        let Some(noise) = Noise::measure(problem, &replicates, c.seeds.len()) else {
            return Ok(None);
        };
        let left = c.budget.saturating_sub(visited.len());
        let mut known = visited.to_vec();
        if !known.iter().any(|u| u.as_slice() == at) {
            known.push(at.to_vec());
        }
        let bounds: Vec<[f64; 2]> = c.parameters.iter().map(|p| [p.min, p.max]).collect();
        let (mut added, mut last): (usize, Option<Vec<[f64; 2]>>) = (0, None);
        loop {
            let points = self.scored_units(&known, None);
            let Some(gp) = GaussianProcess::fit(&points) else {
                return Ok(None);
            };
            let grid = Grid::new(&gp, &noise, settings.dims);
            let summary = grid.summary(&bounds, &noise);
            let intervals: Vec<[f64; 2]> = (summary.marginals.iter().zip(&bounds))
                .map(|(m, b)| m.interval.map(|x| (x - b[0]) / (b[1] - b[0])))
                .collect();
            let settled = last.as_ref().is_some_and(|l| {
                (l.iter().flatten().zip(intervals.iter().flatten()))
                    .all(|(a, b)| (a - b).abs() < SETTLED)
            });
            let room = left.saturating_sub(added).min(settings.dims + 1);
            let next = if settled || room == 0 {
                Vec::new()
            } else {
                grid.next_points(&gp, &known, room, |u| settings.snap(u))
            };
            if next.is_empty() {
                let identifiability = posterior::identifiability(
                    &problem.keys(),
                    &summary,
                    &noise,
                    problem.evidence(),
                );
                let stand_in_misfits = (c.stand_in_seeds.iter())
                    .map(|&s| self.misfit_at(&problem.values(at), s))
                    .collect();
                return Ok(Some(Posterior {
                    summary,
                    identifiability,
                    noise,
                    stand_in_misfits,
                    refinement_points: added,
                    surrogate: gp,
                    grid,
                    points,
                }));
            }
            search::Objective::misfits(self, &next)?;
            added += next.len();
            known.extend(next);
            last = Some(intervals);
        }
    }

    /// The report of the search: the estimate `at` and the best point `best` (unit cube)
    /// taken `estimate`'s way, each seed's own estimate for the spread, and the posterior.
    pub(super) fn report(
        &self,
        settings: &Settings,
        search: Search,
        posterior: Option<&Posterior>,
        start: Instant,
    ) -> Result<Report> {
        let problem = self.problem;
        let seeds = &problem.calibration.seeds;
        let per_seed: Vec<Vec<f64>> = seeds
            .iter()
            .map(|&s| {
                let mine = self.scored_units(&search.visited, Some(s));
                let u = surrogate::vertex(&mine).or_else(|| lowest(&mine));
                problem.values(&u.expect("every seed has the points"))
            })
            .collect();
        let (value, best) = (problem.values(&search.at), problem.values(&search.best));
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
                    posterior: posterior.map(|q| q.summary.marginals[k].clone()),
                }
            })
            .collect();
        let rows = self.log.all();
        let of = |s: u64| {
            self.log
                .get(&evaluations::key(&value, s))
                .expect("just evaluated")
        };
        let strength_kpa = (0..problem.confining_kpa().len())
            .map(|j| {
                let s: Vec<f64> = seeds
                    .iter()
                    .filter_map(|&s| of(s).strength_kpa[j])
                    .collect();
                s.iter().sum::<f64>() / s.len().max(1) as f64
            })
            .collect();
        let misfit_per_seed: Vec<f64> = seeds.iter().map(|&s| of(s).misfit).collect();
        let (pressures, pressure_of) = (problem.confining_kpa(), problem.pressure_of());
        let lab_peak_kpa = (0..pressures.len())
            .map(|p| {
                let peaks: Vec<f64> = (problem.lab.iter().zip(pressure_of))
                    .filter(|(_, q)| **q == p)
                    .map(|(l, _)| l.peak_kpa())
                    .collect();
                peaks.iter().sum::<f64>() / peaks.len() as f64
            })
            .collect();
        Ok(Report {
            parameters,
            estimate: search.estimate,
            misfit: misfit_per_seed.iter().sum::<f64>() / seeds.len() as f64,
            misfit_per_seed,
            seeds: seeds.clone(),
            confining_kpa: pressures,
            lab_peak_kpa,
            strength_kpa,
            uncertainty: posterior.map(Posterior::uncertainty),
            evaluations: self.points().len(),
            simulations: rows.len(),
            failed: rows.iter().filter(|e| e.error.is_some()).count(),
            method: settings.method,
            stop: search.stop,
            wall_seconds: start.elapsed().as_secs_f64(),
        })
    }

    /// The curves of `values` at `seed`: kept from this invocation, or simulated again (a
    /// point read from the log of an earlier one).
    fn curves_at(&self, best: &[f64], seed: u64) -> Result<Vec<Vec<Record>>> {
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
    pub(super) fn draw(&self, report: &Report, out: &Path, written: bool) -> Result<()> {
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
            // An earlier invocation that reached the same estimate wrote its curves already.
            let file = CalibrationFolder::new(out).best_curves(seed);
            let curves = if written && file.exists() {
                plot::read_tests(&file)?
            } else {
                let curves = self.curves_at(&best, seed)?;
                let mut writer = CurveWriter::create(&file)?;
                for r in curves.iter().flatten() {
                    writer.write(r)?;
                }
                curves
            };
            // The figure shows the first seed's curves.
            if k > 0 {
                continue;
            }
            for (j, records) in curves.iter().enumerate() {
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
        let estimate: Vec<f64> = report.parameters.iter().map(|p| p.value).collect();
        plot::stress_strain(
            &CalibrationFolder::new(out).figure("fit"),
            &format!("lab against the fit: {}", self.problem.describe(&estimate)),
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
        plot::draw_charts(&CalibrationFolder::new(out).figure("misfit"), &[chart])?;
        Ok(())
    }
}

/// The point of least misfit.
fn lowest(points: &[(Vec<f64>, f64)]) -> Option<Vec<f64>> {
    points
        .iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|p| p.0.clone())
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
