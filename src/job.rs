//! A whole job: validate the scene, prepare the specimen, run one test per confining pressure
//! in parallel, analyse, and write the outputs as it goes.

use crate::analysis::{curves, mohr_coulomb};
use crate::error::{Error, Result};
use crate::output;
use crate::params::Params;
use crate::protocol::{self, Monitor, Packings, SpecimenReport, StopReason, TestRun};
use crate::scene::{Scene, validate};
use crate::units::to_kpa;
use crate::world::World;
use rayon::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The analysed outcome of one test.
#[derive(Debug, Clone, Serialize)]
pub struct TestSummary {
    /// Confining pressure [kPa].
    pub confining_kpa: f64,
    /// Deviatoric stress at failure [kPa].
    pub strength_kpa: f64,
    /// Measured axial stress σ1 at failure [kPa] (the Mohr–Coulomb fit's σ1f).
    pub sigma1_at_strength_kpa: f64,
    /// Axial strain at failure.
    pub strain_at_strength: f64,
    /// `"softening"` or `"hardening"`.
    pub curve_type: curves::CurveType,
    /// Modulus of the initial linear part [kPa].
    pub modulus_kpa: Option<f64>,
    /// Fit window of the modulus, as fractions of the strength.
    pub modulus_window: [f64; 2],
    /// Disc–disc contacts when bonds were installed.
    pub contacts_at_bonding: usize,
    /// Bonds installed.
    pub bonds_installed: usize,
    /// Achieved bond rate `bonds / contacts`.
    pub bond_rate_installed: f64,
    /// Steps of consolidation plus shearing.
    pub steps: u64,
    /// Steps of consolidation.
    pub consolidation_steps: u64,
    /// Why consolidation ended.
    pub consolidation_stop: StopReason,
    /// Time step of shearing [s].
    pub dt_s: f64,
    /// Duration of the platens' ramp-up to the loading rate [s].
    pub ramp_s: f64,
    /// Neighbour list refreshes over the test.
    pub neighbour_refreshes: u64,
    /// Mean measured lateral stress over the shear records [kPa].
    pub sigma3_mean_kpa: f64,
    /// Largest relative deviation of a record's measured σ3 from the target.
    pub sigma3_max_error: f64,
    /// Wall-clock time of this test [s].
    pub wall_seconds: f64,
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Scene name.
    pub scene: String,
    /// Seed used.
    pub seed: u64,
    /// Grains in the specimen.
    pub particles: usize,
    /// Wall-clock time of the whole job [s].
    pub wall_seconds: f64,
    /// Density scaling factor used (1 = physical density).
    pub density_scaling: f64,
    /// Generation and bonding report.
    pub specimen: SpecimenReport,
    /// One entry per confining pressure that finished, in scene order.
    pub tests: Vec<TestSummary>,
    /// Mohr–Coulomb fit over the finished tests (≥ 3 pressures), or null.
    pub mohr_coulomb: Option<mohr_coulomb::MohrCoulomb>,
    /// Why there is no Mohr–Coulomb fit of a biaxial series, or null.
    pub mohr_coulomb_note: Option<String>,
    /// Tests that failed, with their errors.
    pub failed: Vec<FailedTest>,
}

/// A test that stopped with an error.
#[derive(Debug, Clone, Serialize)]
pub struct FailedTest {
    /// Confining pressure [kPa].
    pub confining_kpa: f64,
    /// The error.
    pub error: String,
}

/// Options of a job beyond the scene.
#[derive(Debug, Clone)]
pub struct JobOptions {
    /// Output folder.
    pub out_dir: PathBuf,
    /// Worker threads (`None` = one per core).
    pub threads: Option<usize>,
}

/// Runs `scene` (read from `scene_path`) and writes its outputs into `options.out_dir`, on a
/// thread pool of its own. A failed test is reported in the summary and makes the job return
/// its error, after everything else is written.
pub fn run(
    scene: &Scene,
    scene_path: &Path,
    options: &JobOptions,
    monitor: &dyn Monitor,
) -> Result<Summary> {
    let pool = thread_pool(options.threads, scene_path)?;
    pool.install(|| run_here(scene, scene_path, &options.out_dir, monitor, None))
}

/// A rayon pool of `threads` workers (`None`: one per core).
pub fn thread_pool(threads: Option<usize>, scene_path: &Path) -> Result<rayon::ThreadPool> {
    if let Some(n) = threads.filter(|&n| n > crate::cli::MAX_THREADS) {
        return Err(Error::Invalid {
            path: scene_path.to_path_buf(),
            field: "--threads".into(),
            reason: format!(
                "{n} threads: at most {} (0 = one per core)",
                crate::cli::MAX_THREADS
            ),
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

/// [`run`] on the current rayon pool (a sweep runs its cases this way, side by side, sharing
/// their packings through `shared`).
pub fn run_here(
    scene: &Scene,
    scene_path: &Path,
    out: &Path,
    monitor: &dyn Monitor,
    shared: Option<&Packings>,
) -> Result<Summary> {
    let start = Instant::now();
    let params = validate::validate(scene, scene_path)?;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    output::write_text(&out.join("scene.resolved.ron"), &scene.to_ron())?;
    run_in_pool(&params, out, monitor, start, shared)
}

fn part_path(out: &Path, confining: f64) -> PathBuf {
    out.join("parts")
        .join(format!("curves_{}kpa.csv", to_kpa(confining)))
}

fn run_in_pool(
    params: &Params,
    out: &Path,
    monitor: &dyn Monitor,
    start: Instant,
    shared: Option<&Packings>,
) -> Result<Summary> {
    let (world, specimen) = protocol::prepare_shared(params, monitor, shared)?;
    if params.output.specimen {
        output::write_particles(&out.join("specimen.csv"), world.discs.grains())?;
    }
    let write_curves = params.output.curves;
    if write_curves {
        let parts_dir = out.join("parts");
        std::fs::create_dir_all(&parts_dir).map_err(|e| Error::io(&parts_dir, e))?;
    }
    let runs: Vec<(Result<TestRun>, f64)> = params
        .protocol
        .confining
        .par_iter()
        .map(|&s3| {
            let t0 = Instant::now();
            let run = run_one(&world, s3, params, out, write_curves, monitor);
            (run, t0.elapsed().as_secs_f64())
        })
        .collect();
    if write_curves {
        let parts: Vec<PathBuf> = params
            .protocol
            .confining
            .iter()
            .map(|&s| part_path(out, s))
            .collect();
        output::join_curves(&parts, &out.join("curves.csv"))?;
    }
    let mut tests = Vec::new();
    let mut failed = Vec::new();
    let mut first_error = None;
    for (&s3, (run, secs)) in params.protocol.confining.iter().zip(runs) {
        match run {
            Ok(run) => tests.push(summarise(&run, &specimen, params, secs)),
            Err(e) => {
                failed.push(FailedTest {
                    confining_kpa: to_kpa(s3),
                    error: e.to_string(),
                });
                first_error.get_or_insert(e);
            }
        }
    }
    let points: Vec<(f64, f64)> = tests
        .iter()
        .map(|t| (t.confining_kpa, t.sigma1_at_strength_kpa))
        .collect();
    let fit = match params.protocol.test {
        crate::scene::TestKind::Biaxial => mohr_coulomb::fit(&points).map_err(Some),
        crate::scene::TestKind::Oedometer => Err(None),
    };
    let summary = Summary {
        scene: params.name.clone(),
        seed: params.seed,
        particles: specimen.particles,
        wall_seconds: start.elapsed().as_secs_f64(),
        density_scaling: params.numerics.density_scaling,
        mohr_coulomb: fit.as_ref().ok().copied(),
        mohr_coulomb_note: fit.err().flatten(),
        specimen,
        tests,
        failed,
    };
    output::write_json(&out.join("summary.json"), &summary)?;
    match first_error {
        Some(e) => Err(e),
        None => Ok(summary),
    }
}

/// One test, its records streamed to its part file when curves are asked for.
fn run_one(
    world: &World,
    s3: f64,
    params: &Params,
    out: &Path,
    write_curves: bool,
    monitor: &dyn Monitor,
) -> Result<TestRun> {
    let mut writer = match write_curves {
        true => Some(output::CurveWriter::create(&part_path(out, s3))?),
        false => None,
    };
    protocol::run_test(
        world.clone(),
        s3,
        params,
        monitor,
        &mut |r| match &mut writer {
            Some(w) => w.write(r),
            None => Ok(()),
        },
    )
}

fn summarise(run: &TestRun, specimen: &SpecimenReport, params: &Params, secs: f64) -> TestSummary {
    let s = curves::strength(&run.records).expect("a test always has its first record");
    let window = params.protocol.modulus_window;
    let target = to_kpa(run.confining);
    let shear = &run.records[1..];
    let sigma3_mean_kpa =
        shear.iter().map(|r| r.sigma3_kpa).sum::<f64>() / shear.len().max(1) as f64;
    let sigma3_max_error = shear
        .iter()
        .map(|r| (r.sigma3_kpa - target).abs() / target.max(1.0))
        .fold(0.0, f64::max);
    let b = &specimen.bonds;
    TestSummary {
        confining_kpa: target,
        strength_kpa: s.strength_kpa,
        sigma1_at_strength_kpa: s.sigma1_kpa,
        strain_at_strength: s.strain,
        curve_type: s.curve_type,
        modulus_kpa: curves::modulus(&run.records, s.strength_kpa, window),
        modulus_window: window,
        contacts_at_bonding: b.contacts_at_bonding,
        bonds_installed: b.installed,
        bond_rate_installed: if b.contacts_at_bonding > 0 {
            b.installed as f64 / b.contacts_at_bonding as f64
        } else {
            0.0
        },
        steps: run.steps[0] + run.steps[1],
        consolidation_steps: run.steps[0],
        consolidation_stop: run.consolidation,
        dt_s: run.dt,
        ramp_s: run.ramp,
        neighbour_refreshes: run.refreshes,
        sigma3_mean_kpa,
        sigma3_max_error,
        wall_seconds: secs,
    }
}
