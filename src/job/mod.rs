//! A whole job: validate the scene, prepare the specimen, run one test per confining pressure
//! in parallel, analyse, and write the outputs as it goes; checkpoint, interrupt and resume.

pub mod checkpoint;
mod describe;

pub use describe::describe;
use std::sync::Arc;

use crate::analysis::mohr_coulomb;
use crate::error::{Error, Result};
use crate::output;
use crate::output::folders::RunFolder;
use crate::output::{CurveWriter, vtk};
use crate::params::Params;
use crate::protocol::observer::Saved as SavedState;
use crate::protocol::{
    self, Monitor, Observer, Packings, SpecimenReport, SpecimenState, Task, TestCheckpoint,
    TestRun, TestState,
};
use crate::records::Record;
use crate::report::{FailedTest, OedometerSummary, Status, Summary, TestSummary};
use crate::scene::{Scene, validate};
use crate::store;
use crate::units::to_kpa;
use crate::world::World;
use rayon::prelude::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

/// The summary of the run of `scene` that an earlier invocation completed in `dir`: its
/// `summary.json` says complete and its `scene.resolved.ron` is `scene`'s, so that a
/// resumed study runs a changed case again instead of keeping the old one's results.
pub fn completed(dir: &Path, scene: &Scene) -> Option<Summary> {
    let summary = Summary::read(&RunFolder::new(dir).summary()).ok()?;
    (summary.status == Status::Complete && ran(dir, scene)).then_some(summary)
}

/// Whether the run in `dir` was of `scene`: its `scene.resolved.ron` is `scene`'s, every
/// default filled in.
pub fn ran(dir: &Path, scene: &Scene) -> bool {
    std::fs::read_to_string(RunFolder::new(dir).scene()).is_ok_and(|r| r == scene.to_ron())
}

/// Options of a job beyond the scene.
#[derive(Debug, Clone, Default)]
pub struct JobOptions {
    /// Output folder.
    pub out_dir: PathBuf,
    /// Worker threads (`None` = one per core).
    pub threads: Option<usize>,
    /// When each test writes a checkpoint (an interrupt writes one anyway).
    pub checkpoint: checkpoint::Every,
    /// Clear a non-empty output folder instead of refusing it.
    pub force: bool,
    /// Packings shared with other runs: a store on disk ([`Packings::stored`]) or those of
    /// other simulations in this process [default: the job's own].
    pub packings: Option<Arc<Packings>>,
}

impl JobOptions {
    /// Options writing into `out_dir`, one thread per core, no periodic checkpoint.
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        JobOptions {
            out_dir: out_dir.into(),
            ..JobOptions::default()
        }
    }
}

/// Runs `scene` (read from `scene_path`) and writes its outputs into `options.out_dir`, on a
/// thread pool of its own. The folder must be empty or new (or `force` clears it), so that no
/// run mixes its files with an earlier one's. A failed test is reported in the summary and
/// makes the job return its error, after everything else is written.
pub fn run(
    scene: &Scene,
    scene_path: &Path,
    options: &JobOptions,
    monitor: &dyn Monitor,
) -> Result<Summary> {
    let out = &options.out_dir;
    prepare_folder(out, options.force)?;
    let pool = thread_pool(options.threads, scene_path)?;
    let shared = options.packings.as_deref();
    pool.install(|| run_in(scene, scene_path, out, options.checkpoint, monitor, shared))
}

/// Continues the interrupted (or killed) job in `options.out_dir` from its checkpoints: the
/// finished tests are kept, the others continue from their last checkpoint, or start from
/// the checkpointed specimen. The result is the one the uninterrupted job gives.
pub fn resume(options: &JobOptions, monitor: &dyn Monitor) -> Result<Summary> {
    let scene_path = RunFolder::new(&options.out_dir).scene();
    let pool = thread_pool(options.threads, &scene_path)?;
    let shared = options.packings.as_deref();
    pool.install(|| resume_here(&options.out_dir, options.checkpoint, monitor, shared))
}

/// [`resume`] on the current rayon pool (a sweep resumes its cases this way, sharing their
/// packings through `shared`). A run stopped in its genesis continues the genesis.
pub fn resume_here(
    out: &Path,
    every: checkpoint::Every,
    monitor: &dyn Monitor,
    shared: Option<&Packings>,
) -> Result<Summary> {
    let start = Instant::now();
    let saved = Saved::read(out)?;
    let job = Job::new(&saved.params, &saved.scene, out, every);
    let tests = saved
        .tests
        .into_iter()
        .map(|(s3, t)| (s3.to_bits(), t))
        .collect();
    let (world, report) = match saved.specimen {
        Some(specimen) => (specimen.world, specimen.report),
        None => {
            let Some(packing) = saved.packing else {
                return Err(Error::Input {
                    path: RunFolder::new(out).specimen_checkpoint(),
                    reason: "no checkpoint here: the run was stopped before one was written \
                             (run it again)"
                        .into(),
                });
            };
            let own = Packings::default();
            let packings = shared.unwrap_or(&own);
            packings.resume_from(&saved.params, packing);
            job.prepare(monitor, Some(packings))?
        }
    };
    job.run(world, report, tests, monitor, start)
}

/// Hands the packing under way that a checkpoint in `out` holds (a run stopped in its
/// genesis) to `packings`, so that whichever case of a sweep makes that packing continues it;
/// a folder without one is left alone.
pub fn resume_packing(out: &Path, packings: &Packings) -> Result<()> {
    let folder = RunFolder::new(out);
    if folder.packing_checkpoint().exists() && !folder.specimen_checkpoint().exists() {
        let saved = Saved::read(out)?;
        if let Some(packing) = saved.packing {
            packings.resume_from(&saved.params, packing);
        }
    }
    Ok(())
}

/// What a run's folder holds for a resume or a snapshot: its scene and the checkpoints.
struct Saved {
    params: Params,
    /// The resolved scene, as the checkpoints were written for it.
    scene: String,
    specimen: Option<checkpoint::SpecimenCheckpoint>,
    /// The packing under way, when the run stopped before the specimen was bonded.
    packing: Option<SpecimenState>,
    /// Each test's checkpoint, with its σ3 [Pa], in the scene's order.
    tests: Vec<(f64, TestCheckpoint)>,
}

impl Saved {
    /// Reads `out/scene.resolved.ron` and every checkpoint written for it.
    fn read(out: &Path) -> Result<Self> {
        let folder = RunFolder::new(out);
        let scene_path = folder.scene();
        let scene = Scene::load(&scene_path)?;
        let params = validate::validate(&scene, &scene_path)?;
        let ron = scene.to_ron();
        let specimen_file = folder.specimen_checkpoint();
        // A world that names bodies it does not have is refused here, naming its file.
        let consistent = |path: &Path, world: &crate::world::World| {
            world.check_tables().map_err(|reason| Error::Input {
                path: path.to_path_buf(),
                reason,
            })
        };
        let specimen = match specimen_file.exists() {
            true => {
                let s: checkpoint::SpecimenCheckpoint = store::read(&specimen_file, &ron)?;
                consistent(&specimen_file, &s.world)?;
                Some(s)
            }
            false => None,
        };
        let packing_file = folder.packing_checkpoint();
        let packing = match specimen.is_none() && packing_file.exists() {
            true => Some(SpecimenState::read(&packing_file, &ron, &params)?),
            false => None,
        };
        let mut tests = Vec::new();
        for &s3 in &params.protocol.confining {
            let path = folder.test_checkpoint(s3);
            if path.exists() {
                let test: TestCheckpoint = store::read(&path, &ron)?;
                if let TestCheckpoint::Running(state) = &test {
                    consistent(&path, &state.world)?;
                }
                tests.push((s3, test));
            }
        }
        Ok(Saved {
            params,
            scene: ron,
            specimen,
            packing,
            tests,
        })
    }
}

/// Writes the grains of the checkpoints in `out` as particle CSVs beside them: the bonded
/// specimen (`snapshot_specimen.csv`) and each running test (`snapshot_<σ3>kpa.csv`);
/// returns each file with what it holds.
pub fn snapshot(out: &Path) -> Result<Vec<(PathBuf, String)>> {
    let saved = Saved::read(out)?;
    let folder = RunFolder::new(out);
    let mut written = Vec::new();
    if let Some(specimen) = &saved.specimen {
        let file = folder.specimen_snapshot();
        output::write_particles(&file, specimen.world.discs.grains())?;
        written.push((file, "the bonded specimen".to_string()));
    }
    for (s3, test) in &saved.tests {
        if let TestCheckpoint::Running(state) = test {
            let file = folder.test_snapshot(*s3);
            output::write_particles(&file, state.world.discs.grains())?;
            let at = match &state.stage {
                protocol::test::Stage::Consolidation(c) => {
                    format!("consolidation, step {}", c.steps)
                }
                protocol::test::Stage::Shearing(s) => format!(
                    "shearing, axial strain {:.5}",
                    s.meter.axial_strain(&state.world)
                ),
            };
            written.push((file, format!("σ3 = {} kPa, {at}", to_kpa(*s3))));
        }
    }
    if written.is_empty() {
        return Err(Error::Input {
            path: folder.checkpoints(),
            reason: "no checkpoint to take a snapshot of: run with --checkpoint-every".into(),
        });
    }
    Ok(written)
}

/// Makes `out` ready for a new run: created if missing; refused if it holds anything,
/// unless `force` clears it.
fn prepare_folder(out: &Path, force: bool) -> Result<()> {
    let io = |e| Error::io(out, e);
    let busy = std::fs::read_dir(out).is_ok_and(|mut d| d.next().is_some());
    if busy {
        if !force {
            return Err(Error::Input {
                path: out.to_path_buf(),
                reason: "the output folder is not empty: choose another --out, add --force to clear it, or `loess-dem resume` an interrupted run there".into(),
            });
        }
        std::fs::remove_dir_all(out).map_err(io)?;
    }
    std::fs::create_dir_all(out).map_err(io)
}

/// Writes `scene.resolved.ron` into `out`; returns its text.
fn write_scene(scene: &Scene, out: &Path) -> Result<String> {
    let ron = scene.to_ron();
    output::write_text(&RunFolder::new(out).scene(), &ron)?;
    Ok(ron)
}

/// Most worker threads `--threads` accepts: far beyond any core count, and a pool of more
/// takes seconds to start.
pub const MAX_THREADS: usize = 256;

/// Parses `--threads`: 0 (one per core) to [`MAX_THREADS`].
pub fn parse_threads(s: &str) -> std::result::Result<usize, String> {
    let n: usize = s
        .parse()
        .map_err(|_| format!("`{s}` is not a whole number"))?;
    within_thread_limit(n)
}

/// `n` threads if at most [`MAX_THREADS`], else why not.
fn within_thread_limit(n: usize) -> std::result::Result<usize, String> {
    if n > MAX_THREADS {
        return Err(format!(
            "{n} threads: at most {MAX_THREADS} (0 = one per core)"
        ));
    }
    Ok(n)
}

/// A rayon pool of `threads` workers (`None`: one per core).
pub fn thread_pool(threads: Option<usize>, scene_path: &Path) -> Result<rayon::ThreadPool> {
    if let Some(Err(reason)) = threads.map(within_thread_limit) {
        return Err(Error::Invalid {
            path: scene_path.to_path_buf(),
            field: "--threads".into(),
            reason,
        });
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| Error::Invalid {
            path: scene_path.to_path_buf(),
            field: "--threads".into(),
            reason: e.to_string(),
        })
}

/// [`run`] on the current rayon pool, checkpointing as `every` asks (a sweep runs its cases
/// this way, side by side, sharing their packings through `shared`).
pub fn run_here(
    scene: &Scene,
    scene_path: &Path,
    out: &Path,
    every: checkpoint::Every,
    monitor: &dyn Monitor,
    shared: Option<&Packings>,
) -> Result<Summary> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    run_in(scene, scene_path, out, every, monitor, shared)
}

/// The body of [`run`] and [`run_here`], into the existing folder `out`.
fn run_in(
    scene: &Scene,
    scene_path: &Path,
    out: &Path,
    every: checkpoint::Every,
    monitor: &dyn Monitor,
    shared: Option<&Packings>,
) -> Result<Summary> {
    let start = Instant::now();
    let params = validate::validate(scene, scene_path)?;
    let ron = write_scene(scene, out)?;
    let job = Job::new(&params, &ron, out, every);
    let (world, specimen) = job.prepare(monitor, shared)?;
    job.run(world, specimen, HashMap::new(), monitor, start)
}

/// One job's settings and files, shared by its tests.
struct Job<'a> {
    params: &'a Params,
    /// The resolved scene, which names the job in its checkpoints.
    scene: &'a str,
    folder: RunFolder,
    every: checkpoint::Every,
}

impl<'a> Job<'a> {
    fn new(params: &'a Params, scene: &'a str, out: &'a Path, every: checkpoint::Every) -> Self {
        Job {
            params,
            scene,
            folder: RunFolder::new(out),
            every,
        }
    }

    /// Prepares the bonded specimen, writing the packing's checkpoints (when due, and on an
    /// interrupt) into the job's folder.
    fn prepare(
        &self,
        monitor: &dyn Monitor,
        shared: Option<&Packings>,
    ) -> Result<(World, SpecimenReport)> {
        let observer = PackingObserver {
            job: self,
            monitor,
            last: Mutex::new(Instant::now()),
        };
        protocol::prepare_shared(self.params, &observer, shared)
    }

    /// Runs every test from the bonded specimen `world`, or from its checkpoint in `saved`
    /// (by the bits of σ3), then analyses and writes the summary.
    fn run(
        &self,
        world: World,
        specimen: SpecimenReport,
        mut saved: HashMap<u64, TestCheckpoint>,
        monitor: &dyn Monitor,
        start: Instant,
    ) -> Result<Summary> {
        let params = self.params;
        if params.output.specimen {
            output::write_particles(&self.folder.specimen(), world.discs.grains())?;
        }
        let confining = &params.protocol.confining;
        let starts: Vec<Option<TestCheckpoint>> = confining
            .iter()
            .map(|s| saved.remove(&s.to_bits()))
            .collect();
        let observer = JobObserver::new(self, monitor, &starts, &world)?;
        let specimen_saved = checkpoint::SpecimenCheckpoint {
            world,
            report: specimen,
        };
        if self.every.any() {
            observer.save_specimen(&specimen_saved)?;
        }
        let runs: Vec<(Result<TestRun>, f64)> = confining
            .par_iter()
            .zip(starts)
            .map(|(&s3, from)| {
                let t0 = Instant::now();
                let run = match from {
                    Some(TestCheckpoint::Done(run)) => Ok(run),
                    Some(TestCheckpoint::Running(state)) => state.run(params, &observer),
                    None => TestState::start(specimen_saved.world.clone(), s3, params, &observer)
                        .and_then(|state| state.run(params, &observer)),
                };
                (run, t0.elapsed().as_secs_f64())
            })
            .collect();
        let interrupted = runs
            .iter()
            .any(|(r, _)| matches!(r, Err(Error::Interrupted { .. })));
        if interrupted {
            // The finished tests are kept for the resume; the specimen, if not yet written.
            observer.save_specimen(&specimen_saved)?;
            for (run, _) in runs.iter() {
                if let Ok(run) = run {
                    observer.save(&TestCheckpoint::Done(run.clone()))?;
                }
            }
        }
        self.finish(runs, specimen_saved.report, interrupted, start)
    }

    /// Joins the curves, analyses every finished test and writes `summary.json`; removes the
    /// checkpoints of a job that completed.
    fn finish(
        &self,
        runs: Vec<(Result<TestRun>, f64)>,
        specimen: SpecimenReport,
        interrupted: bool,
        start: Instant,
    ) -> Result<Summary> {
        let params = self.params;
        if params.output.curves {
            let parts: Vec<PathBuf> = params
                .protocol
                .confining
                .iter()
                .map(|&s| self.folder.part(s))
                .collect();
            output::join_curves(&parts, &self.folder.curves())?;
        }
        let runs = runs
            .into_iter()
            .map(|(r, secs)| r.map(|r| (r, secs)))
            .collect();
        let (summary, _, first_error) = analyse(params, runs, specimen, interrupted, start);
        output::write_json(&self.folder.summary(), &summary)?;
        if summary.status == Status::Complete {
            let dir = self.folder.checkpoints();
            if dir.exists() {
                std::fs::remove_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
            }
        }
        match first_error {
            Some(e) => Err(e),
            None => Ok(summary),
        }
    }
}

/// Analyses the tests of a job (each finished one with its wall time [s], in the scene's
/// order of σ3) into its summary; returns the finished tests' records beside it, and the
/// error that decides the job's outcome (an interrupt only when nothing else failed).
fn analyse(
    params: &Params,
    runs: Vec<Result<(TestRun, f64)>>,
    specimen: SpecimenReport,
    interrupted: bool,
    start: Instant,
) -> (Summary, Vec<TestRun>, Option<Error>) {
    let mut tests = Vec::new();
    let mut oedometer = None;
    let mut failed = Vec::new();
    let mut first_error = None;
    let mut finished = Vec::new();
    let k0 = params.protocol.test == crate::params::TestKind::Oedometer;
    for (&s3, run) in params.protocol.confining.iter().zip(runs) {
        match run {
            Ok((run, secs)) => {
                if k0 {
                    let e = params.protocol.final_strain;
                    oedometer = Some(OedometerSummary::of(&run, secs, e));
                } else {
                    tests.push(TestSummary::of(&run, &specimen, params, secs));
                }
                finished.push(run);
            }
            Err(e) => {
                failed.push(FailedTest {
                    confining_kpa: to_kpa(s3),
                    error: e.to_string(),
                });
                // An interrupt is the job's outcome; other errors come first.
                if !matches!(e, Error::Interrupted { .. }) || first_error.is_none() {
                    first_error = Some(e);
                }
            }
        }
    }
    let points: Vec<(f64, f64)> = tests
        .iter()
        .map(|t| (t.confining_kpa, t.sigma1_at_strength_kpa))
        .collect();
    let fit = match params.protocol.test {
        crate::params::TestKind::Biaxial => mohr_coulomb::fit(&points).map_err(Some),
        crate::params::TestKind::Oedometer => Err(None),
    };
    let status = match (&first_error, interrupted) {
        (_, true) => Status::Interrupted,
        (Some(_), false) => Status::Failed,
        (None, false) => Status::Complete,
    };
    let summary = Summary {
        status,
        scene: params.name.clone(),
        seed: params.seed,
        particles: specimen.particles,
        wall_seconds: start.elapsed().as_secs_f64(),
        density_scaling: params.numerics.density_scaling,
        mohr_coulomb: fit.as_ref().ok().copied(),
        mohr_coulomb_note: fit.err().flatten(),
        specimen,
        tests,
        oedometer,
        failed,
    };
    (summary, finished, first_error)
}

/// A job run in memory: its summary and every finished test's records.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// What `summary.json` would hold.
    pub summary: Summary,
    /// Each finished test's records (what `curves.csv` would hold), in the scene's order.
    pub curves: Vec<Vec<Record>>,
}

/// Runs `scene` in memory on the current rayon pool: no files, tests side by side, the
/// packing taken from `shared` when an earlier simulation of the same genesis made it. The
/// result is the one [`run`] writes; a test's error is returned (an interrupt as
/// [`Error::Interrupted`]).
pub fn simulate(
    scene: &Scene,
    scene_path: &Path,
    monitor: &dyn Monitor,
    shared: Option<&Packings>,
) -> Result<Simulation> {
    let start = Instant::now();
    let params = validate::validate(scene, scene_path)?;
    let observer = InMemory(monitor);
    let (world, specimen) = protocol::prepare_shared(&params, &observer, shared)?;
    let runs: Vec<Result<(TestRun, f64)>> = params
        .protocol
        .confining
        .par_iter()
        .map(|&s3| {
            let t0 = Instant::now();
            let run = protocol::run_test(world.clone(), s3, &params, &observer)?;
            Ok((run, t0.elapsed().as_secs_f64()))
        })
        .collect();
    let (summary, finished, error) = analyse(&params, runs, specimen, false, start);
    match error {
        Some(e) => Err(e),
        None => Ok(Simulation {
            summary,
            curves: finished.into_iter().map(|r| r.records).collect(),
        }),
    }
}

/// The observer of [`simulate`]: progress to the monitor, interrupts from the signal handler.
struct InMemory<'a>(&'a dyn Monitor);

impl Monitor for InMemory<'_> {
    fn progress(&self, task: &str, stage: &str, fraction: f64) {
        self.0.progress(task, stage, fraction);
    }
}

impl Observer for InMemory<'_> {
    fn interrupted(&self) -> bool {
        protocol::observer::interrupt_requested()
    }
}

/// The observer of a job's packing: progress to the monitor, its checkpoints (when due, and on
/// an interrupt) to `checkpoint/packing.bin`, interrupts from the signal handler.
struct PackingObserver<'a> {
    job: &'a Job<'a>,
    monitor: &'a dyn Monitor,
    /// When the last checkpoint was written.
    last: Mutex<Instant>,
}

impl Monitor for PackingObserver<'_> {
    fn progress(&self, task: &str, stage: &str, fraction: f64) {
        self.monitor.progress(task, stage, fraction);
    }
}

impl Observer for PackingObserver<'_> {
    fn checkpoint_due(&self, _: Task, _: f64) -> bool {
        let last = *self.last.lock().unwrap_or_else(|e| e.into_inner());
        self.job.every.due((last, 0.0), 0.0)
    }

    fn checkpoint(&self, _: Task, saved: &SavedState) -> Result<()> {
        let path = self.job.folder.packing_checkpoint();
        store::write_encoded(&path, self.job.scene, &saved.state.encode())?;
        *self.last.lock().unwrap_or_else(|e| e.into_inner()) = Instant::now();
        Ok(())
    }

    fn interrupted(&self) -> bool {
        protocol::observer::interrupt_requested()
    }
}

/// The job's observer: progress to the monitor, records to the part files, checkpoints to
/// `checkpoint/`, interrupts from the signal handler.
struct JobObserver<'a> {
    job: &'a Job<'a>,
    monitor: &'a dyn Monitor,
    /// Each test's part file, by the bits of σ3 (none when no curves are asked for).
    writers: HashMap<u64, Mutex<CurveWriter>>,
    /// Each test's last checkpoint: wall time and strain.
    last: Mutex<HashMap<u64, (Instant, f64)>>,
    /// Whether the specimen's checkpoint is on disk.
    specimen_saved: Mutex<bool>,
    /// Each test's ParaView series and the strain of its last frame, when asked for.
    frames: Option<Mutex<HashMap<u64, (vtk::Series, f64)>>>,
    /// The grains' positions at bonding, the origin of the frames' displacements.
    reference: Vec<crate::math::Vector>,
}

impl<'a> JobObserver<'a> {
    /// Opens every test's part file, holding the records of a test resumed from `starts`.
    fn new(
        job: &'a Job<'a>,
        monitor: &'a dyn Monitor,
        starts: &[Option<TestCheckpoint>],
        specimen: &World,
    ) -> Result<Self> {
        let mut writers = HashMap::new();
        let confining = &job.params.protocol.confining;
        if job.params.output.curves {
            let parts_dir = job.folder.parts();
            std::fs::create_dir_all(&parts_dir).map_err(|e| Error::io(&parts_dir, e))?;
            for (&s3, from) in confining.iter().zip(starts) {
                let mut writer = CurveWriter::create(&job.folder.part(s3))?;
                for r in from.as_ref().map_or(&[][..], recorded) {
                    writer.write(r)?;
                }
                writers.insert(s3.to_bits(), Mutex::new(writer));
            }
        }
        let now = Instant::now();
        let last = confining
            .iter()
            .zip(starts)
            .map(|(s, from)| {
                let strain = from
                    .as_ref()
                    .map_or(0.0, |c| recorded(c).last().map_or(0.0, |r| r.axial_strain));
                (s.to_bits(), (now, strain))
            })
            .collect();
        let reference: Vec<crate::math::Vector> =
            specimen.discs.grains().iter().map(|d| d.pos).collect();
        let frames = match job.params.output.vtk {
            Some(_) => Some(Mutex::new(resumed_series(
                job, confining, starts, &reference,
            )?)),
            None => None,
        };
        Ok(JobObserver {
            job,
            monitor,
            writers,
            last: Mutex::new(last),
            specimen_saved: Mutex::new(false),
            frames,
            reference,
        })
    }

    /// Writes the specimen's checkpoint, once.
    fn save_specimen(&self, specimen: &checkpoint::SpecimenCheckpoint) -> Result<()> {
        let mut saved = self
            .specimen_saved
            .lock()
            .unwrap_or_else(|e| e.into_inner());
        if !*saved {
            let path = self.job.folder.specimen_checkpoint();
            store::write(&path, self.job.scene, specimen)?;
            *saved = true;
            // The packing under way is done: its checkpoint would only take room.
            let packing = self.job.folder.packing_checkpoint();
            if packing.exists() {
                std::fs::remove_file(&packing).map_err(|e| Error::io(&packing, e))?;
            }
        }
        Ok(())
    }

    /// Writes a test's checkpoint.
    fn save(&self, state: &TestCheckpoint) -> Result<()> {
        let path = self.job.folder.test_checkpoint(state.confining());
        store::write(&path, self.job.scene, state)
    }
}

/// The ParaView series of the tests that resume mid-run, each with the strain of its last
/// kept frame, so that the next frame falls where the uninterrupted test put it.
fn resumed_series(
    job: &Job,
    confining: &[f64],
    starts: &[Option<TestCheckpoint>],
    reference: &[crate::math::Vector],
) -> Result<HashMap<u64, (vtk::Series, f64)>> {
    let mut series = HashMap::new();
    for (&s3, from) in confining.iter().zip(starts) {
        let Some(TestCheckpoint::Running(state)) = from else {
            continue;
        };
        // A consolidation keeps its start frame; a shearing test its frames up to the
        // checkpoint's strain.
        let at = match &state.stage {
            protocol::test::Stage::Consolidation(_) => f64::INFINITY,
            protocol::test::Stage::Shearing(s) => s.meter.axial_strain(&state.world),
        };
        let kept = vtk::Series::new(&job.folder.series(s3), reference.to_vec(), at)?;
        let last = kept.last_strain().unwrap_or(0.0);
        series.insert(s3.to_bits(), (kept, last));
    }
    Ok(series)
}

/// The records a checkpointed test has made so far.
fn recorded(c: &TestCheckpoint) -> &[Record] {
    match c {
        TestCheckpoint::Done(run) => &run.records,
        TestCheckpoint::Running(state) => match &state.stage {
            protocol::test::Stage::Shearing(s) => &s.records,
            protocol::test::Stage::Consolidation(_) => &[],
        },
    }
}

impl Monitor for JobObserver<'_> {
    fn progress(&self, task: &str, stage: &str, fraction: f64) {
        self.monitor.progress(task, stage, fraction);
    }
}

impl Observer for JobObserver<'_> {
    fn record(&self, confining: f64, record: &Record) -> Result<()> {
        match self.writers.get(&confining.to_bits()) {
            Some(w) => w.lock().unwrap_or_else(|e| e.into_inner()).write(record),
            None => Ok(()),
        }
    }

    fn checkpoint_due(&self, task: Task, strain: f64) -> bool {
        let Task::Test(confining) = task else {
            return false;
        };
        let last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        last.get(&confining.to_bits())
            .is_some_and(|&l| self.job.every.due(l, strain))
    }

    fn checkpoint(&self, task: Task, saved: &SavedState) -> Result<()> {
        // A test that ends is saved only when checkpoints are asked for; an interrupted job
        // saves its finished tests itself.
        let Task::Test(confining) = task else {
            return Ok(());
        };
        if saved.finished && !self.job.every.any() {
            return Ok(());
        }
        let path = self.job.folder.test_checkpoint(confining);
        store::write_encoded(&path, self.job.scene, &saved.state.encode())?;
        self.last
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert(confining.to_bits(), (Instant::now(), saved.strain));
        Ok(())
    }

    fn frame_due(&self, confining: f64, strain: f64) -> bool {
        let (Some(frames), Some(vtk)) = (&self.frames, &self.job.params.output.vtk) else {
            return false;
        };
        let frames = frames.lock().unwrap_or_else(|e| e.into_inner());
        frames
            .get(&confining.to_bits())
            .is_none_or(|(_, last)| strain - last >= vtk.every_strain)
    }

    fn frame(&self, confining: f64, strain: f64, world: &World) -> Result<()> {
        let Some(frames) = &self.frames else {
            return Ok(());
        };
        let mut frames = frames.lock().unwrap_or_else(|e| e.into_inner());
        let slot = match frames.entry(confining.to_bits()) {
            std::collections::hash_map::Entry::Occupied(e) => e.into_mut(),
            std::collections::hash_map::Entry::Vacant(e) => {
                // A test that starts now keeps nothing of an earlier attempt's frames (a
                // resumed one has its series already).
                let dir = self.job.folder.series(confining);
                let fresh = vtk::Series::new(&dir, self.reference.clone(), f64::NEG_INFINITY)?;
                e.insert((fresh, strain))
            }
        };
        slot.0.write(world, strain)?;
        slot.1 = strain;
        Ok(())
    }

    fn interrupted(&self) -> bool {
        protocol::observer::interrupt_requested()
    }
}
