//! Parameter sweeps: one job per case, cases in parallel, one table for the whole study.
//!
//! A case is the scene with the swept fields overridden ([`crate::scene::overrides`]). Its
//! result depends only on the scene and its values, never on which other cases ran or on the
//! thread count, so `--shard K/N` (every N-th case, from case K) on several machines and
//! [`merge`] of their folders give the same `sweep.csv` as one machine.

use crate::error::{Error, Result};
use crate::job;
use crate::output;
use crate::output::folders::{RunFolder, SweepFolder};
use crate::protocol::{Monitor, Packings};
use crate::report::{Status, Summary};
use crate::scene::{Scene, SweepMode, overrides, validate};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One case of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Case {
    /// Index in the full sweep.
    pub index: usize,
    /// The value of each swept key, in the sweep's order.
    pub values: Vec<f64>,
}

impl Case {
    /// Its output folder within the sweep's: `case_NNN`.
    pub fn folder(&self) -> String {
        format!("case_{:03}", self.index)
    }
}

/// What one case produced (a row of `sweep.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// The case.
    pub case: Case,
    /// Its output folder, relative to the sweep's.
    pub folder: String,
    /// Confining pressures that finished \[kPa\].
    pub confining_kpa: Vec<f64>,
    /// Strength at each of them \[kPa\].
    pub strength_kpa: Vec<f64>,
    /// Modulus of the first test \[kPa\].
    pub modulus_kpa: Option<f64>,
    /// Mohr–Coulomb cohesion \[kPa\].
    pub cohesion_kpa: Option<f64>,
    /// Mohr–Coulomb friction angle [°].
    pub friction_angle_deg: Option<f64>,
    /// R² of the Mohr–Coulomb fit.
    pub r2: Option<f64>,
    /// Wall-clock time of the case \[s\].
    pub wall_seconds: f64,
    /// The error that stopped the case, if any.
    pub error: Option<String>,
}

/// `sweep.json`: the swept keys and every case's result, by case index.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepReport {
    /// Scene name.
    pub scene: String,
    /// Swept keys.
    pub keys: Vec<String>,
    /// Number of cases in the whole sweep (all shards).
    pub total_cases: usize,
    /// Results, sorted by case index.
    pub cases: Vec<CaseResult>,
}

/// Every case of the scene's sweep, in order.
pub fn cases(scene: &Scene, path: &Path) -> Result<Vec<Case>> {
    let invalid = |reason: String| Error::Invalid {
        path: path.to_path_buf(),
        field: "sweep".into(),
        reason,
    };
    let sweep = scene.sweep.as_ref().ok_or_else(|| {
        invalid("the scene declares no sweep: add sweep: Some((parameters: [...]))".into())
    })?;
    let lists: Vec<&Vec<f64>> = sweep.parameters.iter().map(|p| &p.values).collect();
    if lists.is_empty() || lists.iter().any(|l| l.is_empty()) {
        return Err(invalid(
            "needs at least one parameter, each with at least one value".into(),
        ));
    }
    let mut fields: Vec<String> = Vec::new();
    for p in &sweep.parameters {
        let field = overrides::resolve_key(scene, &p.key, path)?;
        if let Some(k) = fields.iter().position(|f| *f == field) {
            return Err(invalid(format!(
                "keys `{}` and `{}` both set `{field}`; sweep each field once",
                sweep.parameters[k].key, p.key
            )));
        }
        fields.push(field);
    }
    // Counted before any case is built: a grid's size is the product of its lists.
    let count = match sweep.mode {
        SweepMode::Zip => Some(lists[0].len()),
        SweepMode::Grid => lists.iter().try_fold(1usize, |n, l| n.checked_mul(l.len())),
    };
    let limit = scene.limits.max_sweep_cases;
    if count.is_none_or(|n| n as u64 > limit) {
        let size = lists
            .iter()
            .map(|l| l.len().to_string())
            .collect::<Vec<_>>();
        return Err(invalid(format!(
            "{:?} of {} values gives more than limits.max_sweep_cases = {limit} cases",
            sweep.mode,
            size.join(" × ")
        )));
    }
    let values: Vec<Vec<f64>> = match sweep.mode {
        SweepMode::Zip => {
            let n = lists[0].len();
            if lists.iter().any(|l| l.len() != n) {
                return Err(invalid("Zip needs value lists of equal length".into()));
            }
            (0..n)
                .map(|k| lists.iter().map(|l| l[k]).collect())
                .collect()
        }
        SweepMode::Grid => lists.iter().fold(vec![Vec::new()], |acc, list| {
            acc.iter()
                .flat_map(|prefix| {
                    list.iter().map(move |&v| {
                        let mut row = prefix.clone();
                        row.push(v);
                        row
                    })
                })
                .collect()
        }),
    };
    Ok(values
        .into_iter()
        .enumerate()
        .map(|(index, values)| Case { index, values })
        .collect())
}

/// The scene of one case: the sweep removed, the values set, the name suffixed.
pub fn case_scene(scene: &Scene, case: &Case, path: &Path) -> Result<Scene> {
    let mut s = scene.clone();
    let keys: Vec<String> = keys(scene);
    s.sweep = None;
    s.name = format!("{}_case{:03}", scene.name, case.index);
    for (key, &value) in keys.iter().zip(&case.values) {
        overrides::set_number(&mut s, key, value, path)?;
    }
    Ok(s)
}

/// [`case_scene`], validated as its run will validate it; the error names the case.
fn valid_case_scene(scene: &Scene, case: &Case, path: &Path) -> Result<Scene> {
    let named = |e: Error| Error::Invalid {
        path: path.to_path_buf(),
        field: "sweep".into(),
        reason: format!("case {} ({:?}): {e}", case.index, case.values),
    };
    let s = case_scene(scene, case, path).map_err(named)?;
    validate::validate(&s, path).map_err(named)?;
    Ok(s)
}

/// Validates every case of the scene's sweep, as `sweep` does before running any; returns
/// their number.
pub fn validate_cases(scene: &Scene, path: &Path) -> Result<usize> {
    let all = cases(scene, path)?;
    for case in &all {
        valid_case_scene(scene, case, path)?;
    }
    Ok(all.len())
}

fn keys(scene: &Scene) -> Vec<String> {
    scene
        .sweep
        .iter()
        .flat_map(|s| s.parameters.iter().map(|p| p.key.clone()))
        .collect()
}

/// A shard `K/N`: cases whose index is K modulo N (K from 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, `0 ≤ k < n`.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        let (k, n) = s
            .split_once('/')
            .ok_or("a shard is written K/N, e.g. 0/4")?;
        let (k, n): (usize, usize) = (
            k.trim()
                .parse()
                .map_err(|_| format!("K in {s} is not a number"))?,
            n.trim()
                .parse()
                .map_err(|_| format!("N in {s} is not a number"))?,
        );
        if n == 0 || k >= n {
            return Err(format!("{s}: needs 0 <= K < N"));
        }
        Ok(Shard { k, n })
    }
}

/// How a sweep runs, beside its scene and folder.
#[derive(Debug, Clone, Default)]
pub struct SweepOptions {
    /// Worker threads [default: one per core].
    pub threads: Option<usize>,
    /// Only this shard's cases [default: all].
    pub shard: Option<Shard>,
    /// Only the cases of these indices [default: all]. The table is then not written: the
    /// folder is shared with the processes that run the other cases (a cluster's tasks), and
    /// [`collect`] reads it when they are done.
    pub cases: Option<Vec<usize>>,
    /// How often each case writes its tests' checkpoints, so that [`resume`] continues an
    /// interrupted case where it was [default: only on SIGINT or SIGTERM].
    pub checkpoint: job::checkpoint::Every,
    /// Packings shared with other runs: a store on disk ([`Packings::stored`]) or those of
    /// other simulations in this process [default: the sweep's own].
    pub packings: Option<Arc<Packings>>,
}

/// Runs the sweep of `scene` (or one shard of it) into `out`, cases in parallel; every case
/// that fails is reported with its error and the others are kept.
pub fn run(
    scene: &Scene,
    path: &Path,
    out: &Path,
    options: &SweepOptions,
    monitor: &dyn Monitor,
) -> Result<SweepReport> {
    execute(scene, path, out, options, monitor, false)
}

/// [`run`] into the folder of an earlier, unfinished run of the same sweep: a case whose
/// `summary.json` says it completed is kept, a case with a checkpoint continues from it
/// (the same bits as an uninterrupted case), and the others run again. A case whose folder
/// holds a run of another scene than the case's now (`scene.resolved.ron`) is cleared and
/// runs again.
pub fn resume(
    scene: &Scene,
    path: &Path,
    out: &Path,
    options: &SweepOptions,
    monitor: &dyn Monitor,
) -> Result<SweepReport> {
    execute(scene, path, out, options, monitor, true)
}

/// [`run`] or [`resume`].
fn execute(
    scene: &Scene,
    path: &Path,
    out: &Path,
    options: &SweepOptions,
    monitor: &dyn Monitor,
    resume: bool,
) -> Result<SweepReport> {
    let all = cases(scene, path)?;
    let total_cases = all.len();
    let mine: Vec<Case> = all
        .into_iter()
        .filter(|c| options.shard.is_none_or(|s| c.index % s.n == s.k))
        .filter(|c| options.cases.as_ref().is_none_or(|l| l.contains(&c.index)))
        .collect();
    if let Some(unknown) = (options.cases.iter().flatten()).find(|&&k| k >= total_cases) {
        return Err(Error::Input {
            path: path.to_path_buf(),
            reason: format!(
                "--cases names case {unknown}, but the sweep has {total_cases} (0 to {})",
                total_cases - 1
            ),
        });
    }
    // Check every case before running any.
    let scenes: Vec<Scene> = mine
        .iter()
        .map(|c| valid_case_scene(scene, c, path))
        .collect::<Result<_>>()?;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let pool = job::thread_pool(options.threads, path)?;
    let packings = options.packings.clone().unwrap_or_default();
    let every = options.checkpoint;
    if resume {
        // Packings under way go to the shared packings first, so that whichever case makes
        // one continues it (a checkpoint that cannot be read is reported by its case).
        for case in &mine {
            let _ =
                job::resume_packing(SweepFolder::new(out).case(&case.folder()).root(), &packings);
        }
    }
    let cases: Vec<CaseResult> = pool.install(|| {
        mine.par_iter()
            .zip(&scenes)
            .map(|(case, s)| {
                let folder = case.folder();
                let dir = SweepFolder::new(out).case(&folder).root().to_path_buf();
                let earlier = if resume {
                    Earlier::of(&dir, s)
                } else {
                    Earlier::Nothing
                };
                let start = std::time::Instant::now();
                let result = match earlier {
                    Earlier::Completed(done) => {
                        let secs = done.wall_seconds;
                        return CaseResult::from_run(case.clone(), folder, Ok(*done), secs);
                    }
                    Earlier::Interrupted => job::resume_here(&dir, every, monitor, Some(&packings)),
                    Earlier::OtherScene => std::fs::remove_dir_all(&dir)
                        .map_err(|e| Error::io(&dir, e))
                        .and_then(|()| {
                            job::run_here(s, path, &dir, every, monitor, Some(&packings))
                        }),
                    Earlier::Nothing => {
                        job::run_here(s, path, &dir, every, monitor, Some(&packings))
                    }
                };
                let secs = start.elapsed().as_secs_f64();
                // An interrupt is not a failure: the case continues.
                let interrupted = matches!(result, Err(Error::Interrupted { .. }));
                let row = CaseResult::from_run(case.clone(), folder, result, secs);
                keep_error(&dir, row.error.as_deref().filter(|_| !interrupted));
                row
            })
            .collect()
    });
    let report = SweepReport {
        scene: scene.name.clone(),
        keys: keys(scene),
        total_cases,
        cases,
    };
    if options.cases.is_none() {
        write(&report, out)?;
    }
    Ok(report)
}

/// What the case folders of a sweep hold, read without running anything.
#[derive(Debug, Clone)]
pub struct Collected {
    /// The completed and the failed cases, as the sweep's table has them.
    pub report: SweepReport,
    /// The cases with no result yet: never run, under way, stopped, or run for another scene
    /// than theirs now.
    pub unfinished: Vec<Case>,
}

impl Collected {
    /// The indices of the cases without a complete result (failed or unfinished), in order:
    /// those a resumed sweep runs again.
    pub fn not_complete(&self) -> Vec<usize> {
        let failed = self.report.cases.iter().filter(|c| c.error.is_some());
        let mut left: Vec<usize> = (failed.map(|c| c.case.index))
            .chain(self.unfinished.iter().map(|c| c.index))
            .collect();
        left.sort_unstable();
        left
    }
}

/// The cases of the sweep of `scene` (read from `path`) that have a result in `out`, read
/// without running anything: the table so far of a sweep still running or stopped (its
/// `sweep.json` is only written at its end), or of cases run by separate processes into
/// one folder, as a cluster's tasks do. A case whose tests failed is a row with its error;
/// cases not finished, or finished for another scene than theirs now, are `unfinished`.
pub fn collect(scene: &Scene, path: &Path, out: &Path) -> Result<Collected> {
    let all = cases(scene, path)?;
    let total_cases = all.len();
    let (mut rows, mut unfinished) = (Vec::new(), Vec::new());
    for case in all {
        let s = valid_case_scene(scene, &case, path)?;
        let folder = case.folder();
        let run = SweepFolder::new(out).case(&folder);
        if !job::ran(run.root(), &s) {
            unfinished.push(case);
            continue;
        }
        let summary = Summary::read(&run.summary()).ok();
        let secs = summary.as_ref().map_or(0.0, |s| s.wall_seconds);
        match (summary, std::fs::read_to_string(run.error())) {
            (Some(summary), _) if summary.status == Status::Complete => {
                rows.push(CaseResult::from_run(case, folder, Ok(summary), secs));
            }
            // The error its run stopped with (`keep_error`), before its summary or after.
            (_, Ok(error)) => rows.push(CaseResult::failed(case, folder, error, secs)),
            _ => unfinished.push(case),
        }
    }
    let report = SweepReport {
        scene: scene.name.clone(),
        keys: keys(scene),
        total_cases,
        cases: rows,
    };
    Ok(Collected { report, unfinished })
}

/// Records in the case's folder `dir` why its run failed, for [`collect`]; the record of
/// an earlier failure goes once the case has run again. Best effort: the row is the result.
fn keep_error(dir: &Path, error: Option<&str>) {
    let file = RunFolder::new(dir).error();
    let _ = match error {
        Some(e) => output::write_text(&file, e),
        None => std::fs::remove_file(&file).map_err(|e| Error::io(&file, e)),
    };
}

/// What a resumed sweep finds in a case's folder.
enum Earlier {
    /// Nothing of a run (or not a resume).
    Nothing,
    /// A completed run of the case's scene, kept.
    Completed(Box<Summary>),
    /// A run of the case's scene with a checkpoint, continued.
    Interrupted,
    /// A run of another scene (the sweep's scene changed since), cleared and run again.
    OtherScene,
}

impl Earlier {
    fn of(dir: &Path, scene: &Scene) -> Earlier {
        let folder = RunFolder::new(dir);
        if !folder.scene().exists() {
            Earlier::Nothing
        } else if !job::ran(dir, scene) {
            Earlier::OtherScene
        } else if let Some(done) = job::completed(dir, scene) {
            Earlier::Completed(Box::new(done))
        } else if folder.specimen_checkpoint().exists() || folder.packing_checkpoint().exists() {
            Earlier::Interrupted
        } else {
            Earlier::Nothing
        }
    }
}

impl CaseResult {
    /// The row of `case`, run into `folder` in `secs`, from the run's summary or its error.
    pub fn from_run(case: Case, folder: String, result: Result<Summary>, secs: f64) -> Self {
        match result {
            Ok(s) => CaseResult {
                case,
                folder,
                confining_kpa: s.tests.iter().map(|t| t.confining_kpa).collect(),
                strength_kpa: s.tests.iter().map(|t| t.strength_kpa).collect(),
                modulus_kpa: s.tests.first().and_then(|t| t.modulus_kpa),
                cohesion_kpa: s.mohr_coulomb.map(|m| m.cohesion_kpa),
                friction_angle_deg: s.mohr_coulomb.map(|m| m.friction_angle_deg),
                r2: s.mohr_coulomb.map(|m| m.r2),
                wall_seconds: secs,
                error: None,
            },
            Err(e) => CaseResult::failed(case, folder, e.to_string(), secs),
        }
    }

    /// The row of `case`, which stopped with `error` after `secs` in `folder`.
    pub fn failed(case: Case, folder: String, error: String, secs: f64) -> Self {
        CaseResult {
            case,
            folder,
            confining_kpa: Vec::new(),
            strength_kpa: Vec::new(),
            modulus_kpa: None,
            cohesion_kpa: None,
            friction_angle_deg: None,
            r2: None,
            wall_seconds: secs,
            error: Some(error),
        }
    }
}

/// Writes `sweep.json` and `sweep.csv` of a report into `out`.
pub fn write(report: &SweepReport, out: &Path) -> Result<()> {
    let folder = SweepFolder::new(out);
    output::write_json(&folder.report(), report)?;
    output::write_text(&folder.table(), &table(report))
}

/// `sweep.csv`: a row per case, the swept values, strength per σ3, modulus, c, φ, R² and
/// the error. Every byte is the scene's: the wall times are in `sweep.json`, so that a
/// sweep run again, on other machines or a cluster, gives the same file.
pub fn table(report: &SweepReport) -> String {
    let mut pressures: Vec<f64> = report
        .cases
        .iter()
        .flat_map(|c| c.confining_kpa.iter().copied())
        .collect();
    pressures.sort_by(f64::total_cmp);
    pressures.dedup();
    let mut header = vec!["case".to_string()];
    header.extend(report.keys.iter().cloned());
    header.extend(pressures.iter().map(|p| format!("strength_{p}kpa")));
    header.extend(
        [
            "modulus_kpa",
            "cohesion_kpa",
            "friction_angle_deg",
            "r2",
            "error",
        ]
        .map(String::from),
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    let mut text = header.join(",") + "\n";
    for c in &report.cases {
        let mut cells = vec![c.case.index.to_string()];
        cells.extend(c.case.values.iter().map(|v| v.to_string()));
        cells.extend(pressures.iter().map(|p| {
            opt(c
                .confining_kpa
                .iter()
                .position(|q| q == p)
                .map(|k| c.strength_kpa[k]))
        }));
        cells.extend([
            opt(c.modulus_kpa),
            opt(c.cohesion_kpa),
            opt(c.friction_angle_deg),
            opt(c.r2),
            c.error.as_deref().unwrap_or("").replace([',', '\n'], ";"),
        ]);
        text += &(cells.join(",") + "\n");
    }
    text
}

/// Reads the `sweep.json` a sweep (or a shard of one) wrote into `dir`.
pub fn read(dir: &Path) -> Result<SweepReport> {
    let file = SweepFolder::new(dir).report();
    let text = std::fs::read_to_string(&file).map_err(|e| Error::io(&file, e))?;
    serde_json::from_str(&text).map_err(|e| Error::Invalid {
        path: file.clone(),
        field: "sweep.json".into(),
        reason: e.to_string(),
    })
}

/// Joins the `sweep.json` of several shard folders into one report written to `out`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<SweepReport> {
    let mut merged: Option<SweepReport> = None;
    for dir in dirs {
        let part = read(dir)?;
        let file = SweepFolder::new(dir).report();
        match &mut merged {
            None => merged = Some(part),
            Some(m) => {
                if m.keys != part.keys || m.total_cases != part.total_cases {
                    return Err(Error::Invalid {
                        path: file,
                        field: "keys".into(),
                        reason: "this shard belongs to another sweep".into(),
                    });
                }
                m.cases.extend(part.cases);
            }
        }
    }
    let mut report = merged.ok_or_else(|| Error::Invalid {
        path: out.to_path_buf(),
        field: "DIR".into(),
        reason: "merge needs at least one folder".into(),
    })?;
    report.cases.sort_by_key(|c| c.case.index);
    report.cases.dedup_by_key(|c| c.case.index);
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    write(&report, out)?;
    Ok(report)
}
