//! The command line: one options struct per subcommand, each carried out by its `run`.

mod cluster;

use clap::{Parser, Subcommand};
use loess_dem::error::Result;
use loess_dem::job::{self, JobOptions};
use loess_dem::math::DIM;
use loess_dem::output::folders::{CalibrationFolder, RunFolder, SweepFolder};
use loess_dem::output::progress::Bars;
use loess_dem::protocol::{Packings, observer};
use loess_dem::report::Summary;
use loess_dem::scene::{Scene, overrides, validate};
use std::path::{Path, PathBuf};

/// loess-dem: 2D bonded-disc DEM of compacted loess (linear contact bond model with a bond rate).
#[derive(Debug, Parser)]
#[command(version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scene: generate, bond, consolidate and shear at every confining pressure.
    Run(RunArgs),
    /// Continue an interrupted run from the checkpoints in its output folder; the result is
    /// the one the uninterrupted run gives.
    Resume(ResumeArgs),
    /// Run the scene's parameter sweep: one case per combination, cases in parallel.
    Sweep(SweepArgs),
    /// Join the sweep.json of shard folders into one sweep.csv and sweep.json.
    Merge(MergeArgs),
    /// Write the grains of a run's checkpoints as particle CSVs (`x_m,y_m,radius_m`, loadable
    /// with `FromCsv`): the bonded specimen and every running test at its last checkpoint.
    Snapshot(SnapshotArgs),
    /// Draw the stress–strain, volumetric and Mohr-circle figures (SVG and PNG) of a run's or
    /// a sweep's output folder.
    Plot(PlotArgs),
    /// Fit scene parameters (bond rate, strengths, ...) to lab stress–strain curves: a
    /// space-filling start, then Brent or Nelder–Mead (docs/calibration.md). Running the same
    /// command again continues from `evaluations.csv`.
    Calibrate(CalibrateArgs),
    /// The bond rate of a compacted loess after wet–dry cycles, from the laws fitted to the
    /// paper's Table 10, and the biaxial series run at it (paper §4).
    Predict(PredictArgs),
    /// Validate a scene and print what it derives, without running it.
    Check(CheckArgs),
}

/// The options of `run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Scene file (RON).
    pub scene: PathBuf,
    /// Output folder [default: out/<scene name>/].
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub runner: Runner,
    /// Seed of the random stream, replacing the scene's.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Override a scene field, e.g. `--set bond_rate=0.4` or
    /// `--set protocol.confining_kpa=[100,300]` (repeatable; see docs/scene.md).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
    /// Write checkpoints of the genesis and of each test this often: `15m` (wall-clock
    /// minutes) or `0.5%` (a test's axial strain); repeatable, the first due wins. Ctrl-C
    /// writes one anyway.
    #[arg(long, value_name = "EVERY")]
    pub checkpoint_every: Vec<String>,
    /// Clear a non-empty output folder first (without it, such a folder is refused).
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    pub store: PackingStore,
}

/// The options of `resume`.
#[derive(Debug, clap::Args)]
pub struct ResumeArgs {
    /// Output folder of the interrupted run.
    pub dir: PathBuf,
    #[command(flatten)]
    pub runner: Runner,
    /// Write checkpoints this often, as for `run`.
    #[arg(long, value_name = "EVERY")]
    pub checkpoint_every: Vec<String>,
}

/// The options of `sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// Scene file (RON) with a `sweep`.
    pub scene: PathBuf,
    /// Output folder [default: out/<scene name>/].
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub runner: Runner,
    /// Override a scene field in every case (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
    /// Run only the cases whose index is K modulo N (K from 0), each shard into a folder of
    /// its own (joined with `merge`).
    #[arg(long, value_name = "K/N", conflicts_with = "cases")]
    pub shard: Option<loess_dem::sweep::Shard>,
    /// Run only these cases (comma-separated indices) into the sweep's folder, which other
    /// processes share (a Slurm task's share); the table is then written by --collect.
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub cases: Option<Vec<usize>>,
    /// Run nothing: write the table of the cases that have results in the output folder,
    /// and name those that have none (exit status 4 when a case failed or has no result).
    #[arg(long, conflicts_with_all = ["resume", "cases", "shard", "slurm"])]
    pub collect: bool,
    /// Continue an unfinished sweep in the output folder: completed cases are kept,
    /// interrupted ones continue from their checkpoints, the others run again (and a
    /// case whose scene changed since runs again from the start).
    #[arg(long)]
    pub resume: bool,
    /// Write each case's checkpoints this often, as for `run` (a killed sweep then resumes
    /// its running cases where they were).
    #[arg(long, value_name = "EVERY")]
    pub checkpoint_every: Vec<String>,
    #[command(flatten)]
    pub store: PackingStore,
    #[command(flatten)]
    pub cluster: cluster::ClusterArgs,
}

/// The options of `merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Shard output folders.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Folder for the merged table.
    #[arg(long, default_value = "out/merged")]
    pub out: PathBuf,
}

/// The options of `snapshot`.
#[derive(Debug, clap::Args)]
pub struct SnapshotArgs {
    /// Output folder of a run with checkpoints (`--checkpoint-every`, or interrupted).
    pub dir: PathBuf,
}

/// The options of `plot`.
#[derive(Debug, clap::Args)]
pub struct PlotArgs {
    /// Output folder of `run` (with curves.csv) or of `sweep` (with case folders).
    pub dir: PathBuf,
}

/// The options of `calibrate`.
#[derive(Debug, clap::Args)]
pub struct CalibrateArgs {
    /// Calibration file (RON).
    pub calibration: PathBuf,
    /// Output folder [default: out/calibration/<file name>/].
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub runner: Runner,
    /// Clear an output folder that holds another calibration.
    #[arg(long)]
    pub force: bool,
    /// Write the start (every start point at every seed) as a sweep scene to this file
    /// and stop: run it with `loess-dem sweep --shard K/N`, then pass its folders with
    /// --from-sweep.
    #[arg(long, value_name = "FILE")]
    pub write_start: Option<PathBuf>,
    /// Read the finished cases of a start sweep's folder into the log first (repeatable:
    /// one per shard).
    #[arg(long, value_name = "DIR")]
    pub from_sweep: Vec<PathBuf>,
    #[command(flatten)]
    pub store: PackingStore,
    /// With --slurm, each batch of points the search asks for (the start, then the simplex's
    /// or Brent's points) goes out as a job array, followed to its end (--wait is implied).
    #[command(flatten)]
    pub cluster: cluster::ClusterArgs,
}

/// The options of `predict`.
#[derive(Debug, clap::Args)]
pub struct PredictArgs {
    /// Dry density [g/cm³], from 1.4 to 1.7 (between the table's densities, the laws and
    /// Table 1's porosity are interpolated linearly).
    #[arg(long)]
    pub density: f64,
    /// Wet–dry cycles (0: intact; beyond 12 the law is extrapolated).
    #[arg(long)]
    pub cycles: f64,
    /// Scene of the specimen and test [default: the §4 scene, Table 8's parameters,
    /// scenes/paper/sec4_wet_dry.ron; in 3D scenes/3d/sec6_3d_wet_dry.ron].
    pub scene: Option<PathBuf>,
    /// Print the bond rate only; do not run the series.
    #[arg(long)]
    pub bond_rate_only: bool,
    /// Override a scene field, as for `run` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
    /// Output folder [default: out/predict_rho<ρd>_n<N>/].
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub runner: Runner,
    /// Clear a non-empty output folder first.
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    pub store: PackingStore,
}

/// The options of `check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// Scene file (RON).
    pub scene: PathBuf,
    /// Override a scene field first, as for `run` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
}

/// How a command runs: its worker threads and its progress bars.
#[derive(Debug, clap::Args)]
pub struct Runner {
    /// Worker threads, 1 to 256 (0 or none: one per core); results do not depend on it.
    #[arg(long, value_parser = job::parse_threads)]
    pub threads: Option<usize>,
    /// No progress bars.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `--packings DIR`: where generated packings are kept across runs.
#[derive(Debug, clap::Args)]
pub struct PackingStore {
    /// Keep generated packings in this folder, and take a packing from it when a later run
    /// of this build asks for the same genesis (the same seed, material, box, generation
    /// settings, stiffness, dashpots and numerics): the run then skips genesis, with the same
    /// result.
    #[arg(long, value_name = "DIR")]
    packings: Option<PathBuf>,
}

/// Prints the library's warnings (`log::warn!`, e.g. a packing store that cannot be
/// written) on stderr.
struct Warnings;

impl log::Log for Warnings {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn
    }

    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            eprintln!("warning: {}", record.args());
        }
    }

    fn flush(&self) {}
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    static WARNINGS: Warnings = Warnings;
    if log::set_logger(&WARNINGS).is_ok() {
        log::set_max_level(log::LevelFilter::Warn);
    }
    match cli.command {
        Command::Run(args) => args.run(),
        Command::Resume(args) => args.run(),
        Command::Sweep(args) => args.run(),
        Command::Merge(args) => args.run(),
        Command::Snapshot(args) => args.run(),
        Command::Plot(args) => args.run(),
        Command::Calibrate(args) => args.run(),
        Command::Predict(args) => args.run(),
        Command::Check(args) => args.run(),
    }
}

impl RunArgs {
    /// Carries out `loess-dem run`.
    fn run(self) -> Result<()> {
        let RunArgs {
            scene,
            out,
            runner: Runner { threads, quiet },
            seed,
            overrides,
            checkpoint_every,
            force,
            store,
        } = self;
        let mut s = load(&scene, &overrides)?;
        if let Some(seed) = seed {
            s.seed = seed;
        }
        let out_dir = out.unwrap_or_else(|| RunFolder::default_root(&s.name));
        let options = JobOptions {
            threads,
            checkpoint: job::checkpoint::Every::from_args(&checkpoint_every, &scene)?,
            force,
            packings: Packings::store_at(store.packings.as_deref())?,
            ..JobOptions::new(out_dir)
        };
        report(&options, quiet, |bars| job::run(&s, &scene, &options, bars))
    }
}

impl ResumeArgs {
    /// Carries out `loess-dem resume`.
    fn run(self) -> Result<()> {
        let ResumeArgs {
            dir,
            runner: Runner { threads, quiet },
            checkpoint_every,
        } = self;
        let options = JobOptions {
            threads,
            checkpoint: job::checkpoint::Every::from_args(&checkpoint_every, &dir)?,
            ..JobOptions::new(dir)
        };
        report(&options, quiet, |bars| job::resume(&options, bars))
    }
}

impl SweepArgs {
    /// Carries out `loess-dem sweep`.
    fn run(self) -> Result<()> {
        let SweepArgs {
            scene,
            out,
            runner: Runner { threads, quiet },
            overrides,
            shard,
            cases,
            collect,
            resume,
            checkpoint_every,
            store,
            cluster,
        } = self;
        let s = load(&scene, &overrides)?;
        let out_dir = out.unwrap_or_else(|| RunFolder::default_root(&s.name));
        if collect {
            return collect_sweep(&s, &scene, &out_dir);
        }
        if let Some(on) = cluster.cluster(&checkpoint_every, store.packings.as_deref())? {
            return cluster::sweep(cluster.wait, quiet, &on, &s, &scene, &out_dir);
        }
        let options = loess_dem::sweep::SweepOptions {
            threads,
            shard,
            cases: cases.clone(),
            checkpoint: job::checkpoint::Every::from_args(&checkpoint_every, &scene)?,
            packings: Packings::store_at(store.packings.as_deref())?,
        };
        observer::install_interrupt_handler();
        let bars = Bars::new(quiet);
        let sweep = if resume {
            loess_dem::sweep::resume
        } else {
            loess_dem::sweep::run
        };
        let result = sweep(&s, &scene, &out_dir, &options, &bars);
        bars.clear();
        let report = result?;
        // With --cases the folder's table is --collect's, once every share has run.
        let print = |report| match &cases {
            Some(_) => print_cases(report),
            None => print_sweep(report, &out_dir),
        };
        if observer::interrupt_requested() {
            print(&report).ok();
            eprintln!(
                "interrupted; continue with:\n  loess-dem sweep {} --out {} --resume",
                scene.display(),
                out_dir.display()
            );
            return Err(loess_dem::Error::Interrupted { step: 0 });
        }
        print(&report)
    }
}

impl MergeArgs {
    /// Carries out `loess-dem merge`.
    fn run(self) -> Result<()> {
        let MergeArgs { dirs, out } = self;
        let report = loess_dem::sweep::merge(&dirs, &out)?;
        print_sweep(&report, &out)
    }
}

impl SnapshotArgs {
    /// Carries out `loess-dem snapshot`.
    fn run(self) -> Result<()> {
        let SnapshotArgs { dir } = self;
        for (file, what) in job::snapshot(&dir)? {
            println!("{}: {what}", file.display());
        }
        Ok(())
    }
}

impl PlotArgs {
    /// Carries out `loess-dem plot`.
    fn run(self) -> Result<()> {
        let PlotArgs { dir } = self;
        let files = loess_dem::output::plot::plot(&dir)?;
        println!("{} figures in {}", files.len(), dir.display());
        Ok(())
    }
}

impl CalibrateArgs {
    /// Carries out `loess-dem calibrate`.
    fn run(self) -> Result<()> {
        let CalibrateArgs {
            calibration,
            out,
            runner: Runner { threads, quiet },
            force,
            write_start,
            from_sweep,
            store,
            cluster,
        } = self;
        let problem = loess_dem::calibrate::Problem::load(&calibration)?;
        if let Some(file) = write_start {
            let sweep = problem.start_sweep();
            loess_dem::output::write_text(&file, &sweep.to_ron())?;
            println!(
                "{}: {} cases (start points × seeds); run them with\n  loess-dem sweep {} --shard K/N --out DIR_K\nthen continue with\n  loess-dem calibrate {} --from-sweep DIR_0 --from-sweep DIR_1 ...",
                file.display(),
                loess_dem::sweep::cases(&sweep, &file)?.len(),
                file.display(),
                calibration.display()
            );
            return Ok(());
        }
        let options = loess_dem::calibrate::Options {
            out: out.unwrap_or_else(|| CalibrationFolder::default_root(&calibration)),
            force,
            from_sweeps: from_sweep,
            packings: Packings::store_at(store.packings.as_deref())?,
            cluster: cluster.cluster(&[], store.packings.as_deref())?,
        };
        observer::install_interrupt_handler();
        let pool = job::thread_pool(threads, &calibration)?;
        let bars = Bars::new(quiet);
        let result = pool.install(|| loess_dem::calibrate::run(&problem, &options, &bars));
        bars.clear();
        if let Err(loess_dem::Error::Interrupted { .. }) = &result {
            eprintln!(
                "the evaluations so far are in {}; continue with the same command",
                CalibrationFolder::new(&options.out).evaluations().display()
            );
        }
        print_calibration(&result?, &options.out);
        Ok(())
    }
}

impl PredictArgs {
    /// Carries out `loess-dem predict`.
    fn run(self) -> Result<()> {
        let PredictArgs {
            density,
            cycles,
            scene,
            bond_rate_only,
            overrides,
            out,
            runner: Runner { threads, quiet },
            force,
            store,
        } = self;
        use loess_dem::calibrate::wet_dry;
        let laws = wet_dry::WetDry::paper();
        let (base, path) = match &scene {
            Some(p) => (Scene::load(p)?, p.clone()),
            None => {
                let (text, name) = wet_dry::PREDICT_SCENE;
                let path = PathBuf::from(format!("<built-in {name}>"));
                (Scene::parse(text, &path)?, path)
            }
        };
        let prediction = laws.predict(base, &path, density, cycles)?;
        println!(
            "bond rate after {cycles} wet–dry cycles at ρd {density} g/cm³: {:.4}",
            prediction.bond_rate
        );
        for d in &laws.densities {
            let law = d.law;
            println!(
                "  law of ρd {}: BR∞ {:.3}, N₀ {:.2} cycles, R² {:.3}",
                d.dry_density_g_cm3, law.br_inf, law.n0, law.r2
            );
        }
        if cycles > wet_dry::TABLE10_CYCLES {
            println!(
                "  note: beyond Table 10's {} cycles, the law is extrapolated",
                wet_dry::TABLE10_CYCLES
            );
        }
        if let Some(n) = prediction.interpolated_porosity {
            println!("  porosity n2d {n:.4}, linear between Table 1's densities");
        }
        if bond_rate_only {
            return Ok(());
        }
        let mut s = prediction.scene;
        for o in &overrides {
            overrides::apply(&mut s, o, &path)?;
        }
        let out_dir = out.unwrap_or_else(|| RunFolder::default_root(&s.name));
        let options = JobOptions {
            threads,
            force,
            packings: Packings::store_at(store.packings.as_deref())?,
            ..JobOptions::new(out_dir)
        };
        report(&options, quiet, |bars| job::run(&s, &path, &options, bars))
    }
}

impl CheckArgs {
    /// Carries out `loess-dem check`.
    fn run(self) -> Result<()> {
        let CheckArgs { scene, overrides } = self;
        let s = load(&scene, &overrides)?;
        let params = validate::validate(&s, &scene)?;
        let cases = match s.sweep {
            Some(_) => Some(loess_dem::sweep::validate_cases(&s, &scene)?),
            None => None,
        };
        print!("{}", job::describe(&params)?);
        if let Some(n) = cases {
            println!("{:<28}{n} cases, every one valid", "sweep");
        }
        Ok(())
    }
}

/// The exit status of a program's result; an error is printed on stderr first.
pub fn exit_code(result: Result<()>) -> std::process::ExitCode {
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::from(e.exit_code())
        }
    }
}

/// Runs a job under the interrupt handler and progress bars, then prints its summary; an
/// interrupted job says how to resume it.
fn report(
    options: &JobOptions,
    quiet: bool,
    job: impl FnOnce(&Bars) -> Result<Summary>,
) -> Result<()> {
    observer::install_interrupt_handler();
    let bars = Bars::new(quiet);
    let result = job(&bars);
    bars.clear();
    if let Err(loess_dem::Error::Interrupted { .. }) = &result {
        let out = options.out_dir.display();
        let folder = RunFolder::new(&options.out_dir);
        if folder.specimen_checkpoint().exists() {
            eprintln!(
                "checkpoints, curves so far and summary.json (status interrupted) are in {out}; continue with:\n  loess-dem resume {out}"
            );
        } else if folder.packing_checkpoint().exists() {
            eprintln!(
                "interrupted in the specimen's genesis; its checkpoint is in {out}/checkpoint; continue with:\n  loess-dem resume {out}"
            );
        } else {
            eprintln!("interrupted before anything was checkpointed: run the scene again");
        }
    }
    let summary = result?;
    println!(
        "{}: {} particles, {:.1} s; outputs in {}",
        summary.scene,
        summary.particles,
        summary.wall_seconds,
        options.out_dir.display()
    );
    println!("  {}", specimen_line(&summary.specimen));
    for t in &summary.tests {
        println!(
            "  σ3 = {:>6.1} kPa: strength {:>8.1} kPa at ε_a = {:.3} ({:?}), modulus {} kPa, measured σ3 {:.1} kPa",
            t.confining_kpa,
            t.strength_kpa,
            t.strain_at_strength,
            t.curve_type,
            t.modulus_kpa.map_or("–".into(), |m| format!("{m:.0}")),
            t.sigma3_mean_kpa
        );
    }
    if let Some(mc) = summary.mohr_coulomb {
        println!(
            "  Mohr–Coulomb: c = {:.1} kPa, φ = {:.2}°, R² = {:.4}",
            mc.cohesion_kpa, mc.friction_angle_deg, mc.r2
        );
    }
    if let Some(k0) = &summary.oedometer {
        for p in &k0.points {
            println!(
                "  ε_a = {:.4}: σ1 {:.1} kPa (top {:.1}, bottom {:.1}), σ3 {:.1} kPa, K0 {:.3}, M {:.0} kPa",
                p.axial_strain,
                p.sigma1_kpa,
                p.sigma_top_kpa,
                p.sigma_bottom_kpa,
                p.sigma3_kpa,
                p.k0,
                p.constrained_modulus_kpa
            );
        }
    }
    if let Some(note) = &summary.mohr_coulomb_note {
        println!("  Mohr–Coulomb: none, {note}");
    }
    Ok(())
}

/// Prints a calibration's result.
fn print_calibration(r: &loess_dem::calibrate::Report, out: &Path) {
    for p in &r.parameters {
        println!(
            "{} = {:.4} (in [{}, {}]; each seed's own estimate {:?}, spread {:.4})",
            p.key, p.value, p.bounds[0], p.bounds[1], p.per_seed, p.spread
        );
        if let Some(q) = &p.posterior {
            println!(
                "    posterior mean {:.4}, sd {:.4}, {:.0} % credible interval [{:.4}, {:.4}] ({:.0} % of the bounds)",
                q.mean,
                q.sd,
                100.0 * loess_dem::calibrate::posterior::CREDIBILITY,
                q.interval[0],
                q.interval[1],
                100.0 * q.share_of_bounds
            );
        }
    }
    println!(
        "misfit {:.4} (per seed {:?}); {} points, {} simulations ({} failed), stop: {:?}, {:.1} s",
        r.misfit, r.misfit_per_seed, r.evaluations, r.simulations, r.failed, r.stop, r.wall_seconds
    );
    for ((s3, lab), ours) in r
        .confining_kpa
        .iter()
        .zip(&r.lab_peak_kpa)
        .zip(&r.strength_kpa)
    {
        println!("  σ3 = {s3:>6.1} kPa: lab peak {lab:>8.1} kPa, fitted strength {ours:>8.1} kPa");
    }
    match &r.uncertainty {
        Some(u) => {
            println!(
                "noise: replicate specimens score {:.4} ± {:.4} against each other ({} draws of seeds {:?}); {} points refined the posterior",
                u.noise.mean, u.noise.sd, u.noise.draws, u.noise.replicates, u.refinement_points
            );
            if r.parameters.len() > 1 {
                println!("posterior correlation {:.2?}", u.correlation);
            }
            for w in &u.warnings {
                println!("warning: {w}");
            }
            for a in &u.advice {
                println!("  would separate them: {a}");
            }
        }
        None => println!(
            "no posterior: the start only was asked for, or the estimate failed on one of the seeds, or too few stand-ins ran to measure the noise"
        ),
    }
    println!("outputs in {}", out.display());
}

/// Reads a scene and applies the `--set` overrides.
fn load(path: &Path, assignments: &[String]) -> Result<Scene> {
    let mut scene = Scene::load(path)?;
    for a in assignments {
        overrides::apply(&mut scene, a, path)?;
    }
    Ok(scene)
}

/// `sweep --collect`: writes the table of the cases with results in `out`, and names the
/// others; a case that failed or has no result makes an error.
fn collect_sweep(scene: &Scene, path: &Path, out: &Path) -> Result<()> {
    let collected = loess_dem::sweep::collect(scene, path, out)?;
    loess_dem::sweep::write(&collected.report, out)?;
    let printed = print_sweep(&collected.report, out);
    if collected.unfinished.is_empty() {
        return printed;
    }
    let left: Vec<usize> = collected.unfinished.iter().map(|c| c.index).collect();
    println!("  no result yet: cases {left:?}");
    Err(loess_dem::Error::CasesUnfinished {
        left: collected.not_complete().len(),
        total: collected.report.total_cases,
    })
}

/// Prints a sweep's table location and its failed cases; failed cases make an error.
fn print_sweep(report: &loess_dem::sweep::SweepReport, out: &Path) -> Result<()> {
    print!("table in {}; ", SweepFolder::new(out).table().display());
    print_cases(report)
}

/// Prints how many of a sweep's cases ran and which failed; failed cases make an error.
fn print_cases(report: &loess_dem::sweep::SweepReport) -> Result<()> {
    let failed: Vec<_> = report.cases.iter().filter(|c| c.error.is_some()).collect();
    println!(
        "{}: {} of {} cases, {} failed",
        report.scene,
        report.cases.len(),
        report.total_cases,
        failed.len(),
    );
    for c in &failed {
        println!(
            "  case {}: {}",
            c.case.index,
            c.error.as_deref().unwrap_or_default()
        );
    }
    match failed.len() {
        0 => Ok(()),
        n => Err(loess_dem::Error::CasesFailed {
            failed: n,
            total: report.cases.len(),
        }),
    }
}

/// One line on the specimen a run packed and bonded (SPEC §1–2's report).
fn specimen_line(r: &loess_dem::protocol::SpecimenReport) -> String {
    let b = &r.bonds;
    let bonds = format!(
        "{} bonds on {} contacts ({} across a gap)",
        b.installed, b.contacts_at_bonding, b.spanning_gap
    );
    let stored = if r.stored {
        " (by an earlier run: taken from the packing store)"
    } else {
        ""
    };
    match &r.genesis {
        Some(g) => format!(
            "specimen: n{DIM}d {:.4} (target {:.4}), mechanical coordination {:.2}, floaters {:.1} %, \
             μ_g {:.3}, {:.2} kPa at bonding, genesis {} steps in {:.1} s{stored}; {bonds}",
            g.porosity,
            g.target_porosity,
            g.mechanical_coordination,
            100.0 * g.floater_fraction,
            g.friction,
            r.stress_kpa,
            g.steps,
            g.seconds
        ),
        None => format!(
            "specimen (imported): n{DIM}d {:.4}, {:.2} kPa, settled in {} steps; {bonds}",
            r.porosity, r.stress_kpa, r.steps
        ),
    }
}
