//! What every `examples/sec*.rs` program shares: its options, and the run of a study's sweep
//! (full size, or reduced with `--quick`) with our values printed beside the paper's.

use clap::Parser;
use loess_dem::cluster::{self, Cluster, Slurm, sweep::SweepJob};
use loess_dem::error::{Error, Result};
use loess_dem::job::checkpoint::Every;
use loess_dem::output::folders::SweepFolder;
use loess_dem::output::progress::Bars;
use loess_dem::paper::{self, Study, compare, figures};
use loess_dem::protocol::Packings;
use loess_dem::scene::{Scene, overrides};
use loess_dem::sweep;
use std::path::{Path, PathBuf};

#[allow(dead_code)] // only the wet–dry examples run it
pub mod wet_dry;

/// Options of a paper example.
#[derive(Debug, Parser)]
pub struct Args {
    /// Reduced specimen for a fast look: grains 2.1 times larger, about 1,550 discs.
    #[arg(long)]
    pub quick: bool,
    /// Output folder [default: out/paper/<study>, with `_quick` for --quick].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads (cases and pressures run in parallel), 1 to 256 [default, or 0: all cores].
    #[arg(long, value_parser = loess_dem::job::parse_threads)]
    pub threads: Option<usize>,
    /// Extra `key=value` scene overrides, applied after --quick.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
    /// Do not run: compare the sweep already in the output folder (its `sweep.json`, from an
    /// earlier run, `loess-dem sweep` or `loess-dem merge`; without one, the cases completed
    /// there so far).
    #[arg(long)]
    pub compare_only: bool,
    /// Continue an unfinished run in the output folder: completed cases of the same scene are
    /// kept and a case with a checkpoint continues from it (`loess-dem sweep --resume`).
    #[arg(long, conflicts_with = "compare_only")]
    pub resume: bool,
    /// Write each case's test checkpoints this often (`15m`, or `0.5%` of axial strain), so
    /// that --resume continues a killed run's cases where they were (`loess-dem sweep
    /// --checkpoint-every`).
    #[arg(long, value_name = "EVERY")]
    pub checkpoint_every: Vec<String>,
    /// Keep generated packings in this folder and take them from there when a later run asks
    /// for the same genesis (`loess-dem sweep --packings`).
    #[arg(long, value_name = "DIR")]
    pub packings: Option<PathBuf>,
    /// Run the PFC-protocol preset of the study, `scenes/paper_pfc/` (docs/reproduction.md,
    /// "Where the paper's floors come from"), instead of the physical one of `scenes/paper/`.
    #[arg(long)]
    pub pfc: bool,
    /// Run the cases on Slurm as a job array and follow it to its end (docs/cluster.md);
    /// run again, it sends only the cases left. The tasks run `loess-dem`, built beside
    /// this program (`cargo build --release`).
    #[arg(long, conflicts_with = "compare_only")]
    pub slurm: bool,
    /// Slurm settings (RON, docs/cluster.md) [default: 2 CPUs per task, the cluster's
    /// partition and time limit].
    #[arg(long, value_name = "FILE", requires = "slurm")]
    pub slurm_file: Option<PathBuf>,
}

impl Args {
    /// The scene at `path` with --quick and the --set overrides applied.
    pub fn scene(&self, path: &Path) -> Result<Scene> {
        let mut scene = Scene::load(path)?;
        let quick = if self.quick {
            paper::figures::QUICK
        } else {
            &[]
        };
        for a in quick
            .iter()
            .copied()
            .chain(self.overrides.iter().map(String::as_str))
        {
            overrides::apply(&mut scene, a, path)?;
        }
        Ok(scene)
    }

    /// The output folder of the study `id`: `out/paper/<id>`, with `_pfc` for --pfc and
    /// `_quick` for --quick.
    pub fn out(&self, id: &str) -> PathBuf {
        let pfc = if self.pfc { "_pfc" } else { "" };
        let quick = if self.quick { "_quick" } else { "" };
        self.out
            .clone()
            .unwrap_or_else(|| Path::new("out/paper").join(format!("{id}{pfc}{quick}")))
    }

    /// The scene file of the paper study `id` under the protocol --pfc picks.
    pub fn paper_scene(&self, id: &str) -> PathBuf {
        let preset = if self.pfc {
            figures::Preset::Pfc
        } else {
            figures::Preset::Physical
        };
        figures::preset_path(id, preset)
    }

    /// Runs the sweep of `scene` (read from `path`) into `out`, continues it with --resume,
    /// or reads it with --compare-only.
    pub fn sweep(&self, scene: &Scene, path: &Path, out: &Path) -> Result<sweep::SweepReport> {
        if self.compare_only {
            // Without a sweep.json (the sweep has not finished), the cases completed so far.
            return if SweepFolder::new(out).report().exists() {
                sweep::read(out)
            } else {
                sweep::collect(scene, path, out).map(|c| c.report)
            };
        }
        let bars = Bars::new(self.quiet);
        if self.slurm {
            let result = self.on_slurm(scene, path, out, &bars);
            bars.clear();
            return result;
        }
        // Ctrl-C or SIGTERM: the running cases write their checkpoints, for --resume.
        loess_dem::protocol::observer::install_interrupt_handler();
        let run = if self.resume {
            sweep::resume
        } else {
            sweep::run
        };
        let options = sweep::SweepOptions {
            threads: self.threads,
            shard: None,
            cases: None,
            checkpoint: Every::from_args(&self.checkpoint_every, path)?,
            packings: Packings::store_at(self.packings.as_deref())?,
        };
        let result = run(scene, path, out, &options, &bars);
        bars.clear();
        if loess_dem::protocol::observer::interrupt_requested() {
            eprintln!(
                "interrupted; the same command with --resume continues from {}",
                out.display()
            );
            std::process::exit(loess_dem::error::EXIT_INTERRUPTED.into());
        }
        result
    }
}

impl Args {
    /// Runs the sweep's unfinished cases on Slurm to their end; names each task that left
    /// cases without a result.
    fn on_slurm(
        &self,
        scene: &Scene,
        path: &Path,
        out: &Path,
        bars: &Bars,
    ) -> Result<sweep::SweepReport> {
        let cluster = self.cluster()?;
        let job = SweepJob::new(scene, path, out, &cluster)?;
        let outcome = cluster::sweep::run(&job, &cluster.slurm, bars)?;
        for f in &outcome.failures {
            eprintln!(
                "task {} ({}): cases {:?} left without a result; its log ends:\n{}",
                f.task, f.state, f.cases, f.log_tail
            );
        }
        Ok(outcome.collected.report)
    }

    /// The cluster of `--slurm-file` (or Slurm's defaults), its tasks running the
    /// `loess-dem` built beside this example.
    pub fn cluster(&self) -> Result<Cluster> {
        let mut slurm = Slurm::load_or_default(self.slurm_file.as_deref())?;
        if !self.checkpoint_every.is_empty() {
            slurm.checkpoint_every = self.checkpoint_every.clone();
        }
        // Examples live in target/<profile>/examples/, the program in target/<profile>/.
        let exe = std::env::current_exe().map_err(|e| Error::io("the example", e))?;
        let program = (exe.parent().and_then(Path::parent))
            .map(|d| d.join("loess-dem"))
            .filter(|p| p.exists())
            .ok_or_else(|| Error::Input {
                path: exe.clone(),
                reason: "no loess-dem beside this example for the Slurm tasks to run: build it with `cargo build --release`".into(),
            })?;
        let packings = (self.packings.as_deref())
            .map(cluster::absolute)
            .transpose()?;
        Ok(Cluster {
            slurm,
            program,
            packings,
        })
    }
}

/// Runs the example of the study `id` with the command-line arguments.
#[allow(dead_code)] // not every example program is a §3 study
pub fn main(id: &str) -> Result<()> {
    let study = paper::study(id).expect("each example names one of the paper's studies");
    run(study, &Args::parse())
}

/// Runs `study` as `args` ask, prints our values beside the paper's and writes the outputs:
/// the sweep (`sweep.csv`, a folder per case), `paper_table.csv`, `paper_figure.{svg,png}`,
/// the stress–strain curves of every case.
#[allow(dead_code)]
fn run(study: &'static Study, args: &Args) -> Result<()> {
    let path = args.paper_scene(study.id);
    let scene = args.scene(&path)?;
    let out = args.out(study.id);
    let start = std::time::Instant::now();
    let report = args.sweep(&scene, &path, &out)?;
    let comparison = compare::compare(study, &report)?;
    print!("{}", comparison.text());
    for dir in figures::write(&comparison, &report, &out)? {
        println!("{}: no curves here, no figures for it", dir.display());
    }
    let verb = if args.compare_only { "compared" } else { "ran" };
    println!(
        "{verb} {} cases in {:.1} min; outputs in {}",
        report.cases.len(),
        start.elapsed().as_secs_f64() / 60.0,
        out.display()
    );
    failures(&report)
}

/// The sweep's outcome: an error when some cases failed, or (on a cluster) have no result.
pub fn failures(report: &sweep::SweepReport) -> Result<()> {
    let failed = report.cases.iter().filter(|c| c.error.is_some()).count();
    let left = report.total_cases - report.cases.len();
    match (failed, left) {
        (0, 0) => Ok(()),
        (failed, 0) => Err(Error::CasesFailed {
            failed,
            total: report.cases.len(),
        }),
        (failed, left) => Err(Error::CasesUnfinished {
            left: left + failed,
            total: report.total_cases,
        }),
    }
}
