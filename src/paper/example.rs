//! The body of every `examples/sec*.rs` program: run a study's sweep (full size, or reduced
//! with `--quick`), print our values beside the paper's, write the table and draw the figures.

use super::{Comparison, Study, compare, reference};
use crate::error::{Error, Result};
use crate::output::plot::{Series, Style};
use crate::output::progress::Bars;
use crate::output::{self, plot};
use crate::scene::{Scene, overrides};
use crate::sweep::{self, SweepReport};
use clap::Parser;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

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
    #[arg(long, value_parser = crate::cli::threads_arg)]
    pub threads: Option<usize>,
    /// Extra `key=value` scene overrides, applied after --quick.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
    /// Do not run: compare the sweep already in the output folder (its `sweep.json`, from an
    /// earlier run, `loess-dem sweep` or `loess-dem merge`).
    #[arg(long)]
    pub compare_only: bool,
}

/// What `--quick` changes: grains 40/19.1 ≈ 2.1 times larger, so about 4.4 times fewer of them
/// (1,553 instead of 6,811) and a 2.1 times longer time step.
pub const QUICK: &[&str] = &["size_factor=40"];

/// The scene file of `study` in this source tree.
pub fn scene_path(study: &Study) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes/paper")
        .join(format!("{}.ron", study.id))
}

/// Runs the example of the study `id` with the command-line arguments; prints errors.
pub fn main(id: &str) -> ExitCode {
    let args = Args::parse();
    let Some(study) = super::study(id) else {
        eprintln!("error: no study named {id}");
        return ExitCode::FAILURE;
    };
    crate::cli::exit_code(run(study, &args))
}

/// Runs `study` as `args` ask and writes its outputs: the sweep (`sweep.csv`, a folder per
/// case), `paper_table.csv`, `paper_figure.{svg,png}`, the stress–strain curves of every case.
pub fn run(study: &'static Study, args: &Args) -> Result<()> {
    let path = scene_path(study);
    let mut scene = Scene::load(&path)?;
    let quick = if args.quick { QUICK } else { &[] };
    for a in quick
        .iter()
        .copied()
        .chain(args.overrides.iter().map(String::as_str))
    {
        overrides::apply(&mut scene, a, &path)?;
    }
    let suffix = if args.quick { "_quick" } else { "" };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out/paper").join(format!("{}{suffix}", study.id)));
    let start = std::time::Instant::now();
    let report = if args.compare_only {
        sweep::read(&out)?
    } else {
        let bars = Bars::new(args.quiet);
        let result = sweep::run(&scene, &path, &out, args.threads, None, &bars);
        bars.clear();
        result?
    };
    let comparison = compare::compare(study, &report, reference::default_dir())?;
    print!("{}", comparison.text());
    write(&comparison, &report, &out)?;
    let verb = if args.compare_only { "compared" } else { "ran" };
    println!(
        "{verb} {} cases in {:.1} min; outputs in {}",
        report.cases.len(),
        start.elapsed().as_secs_f64() / 60.0,
        out.display()
    );
    match report.cases.iter().filter(|c| c.error.is_some()).count() {
        0 => Ok(()),
        failed => Err(Error::CasesFailed {
            failed,
            total: report.cases.len(),
        }),
    }
}

/// Writes the comparison table and its figure, the per-case figures and, for a study at one
/// confining pressure, every case's stress–strain curve in one figure.
pub fn write(comparison: &Comparison, report: &SweepReport, out: &Path) -> Result<()> {
    output::write_text(&out.join("paper_table.csv"), &comparison.csv())?;
    plot::draw_charts(&out.join("paper_figure"), &comparison.charts())?;
    let mut curves = Vec::new();
    for c in report.cases.iter().filter(|c| c.error.is_none()) {
        let dir = out.join(&c.folder);
        if !dir.join("curves.csv").exists() {
            // A merged sweep keeps its case folders in the shards' folders.
            println!("{}: no curves here, no figures for it", dir.display());
            continue;
        }
        plot::plot(&dir)?;
        let records = plot::read_curves(&dir.join("curves.csv"))?;
        if c.confining_kpa.len() == 1 {
            let name = report
                .keys
                .iter()
                .zip(&c.case.values)
                .map(|(k, v)| format!("{k} {v}"))
                .collect::<Vec<_>>()
                .join(", ");
            let points = records
                .iter()
                .map(|r| (100.0 * r.axial_strain, r.deviatoric_kpa))
                .collect();
            curves.push(Series {
                name,
                points,
                style: Style::Line,
                colour: curves.len(),
            });
        }
    }
    if !curves.is_empty() {
        plot::stress_strain(
            &out.join("stress_strain_cases"),
            comparison.study.title,
            curves,
        )?;
    }
    Ok(())
}
