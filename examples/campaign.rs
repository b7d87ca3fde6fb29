//! The whole paper as one campaign: every §3 study and the §4 wet–dry series submitted at
//! once (with `--slurm`, each as a job array, so that the campaign takes about as long as
//! its slowest case on a large enough cluster), followed to their end, and their tables
//! gathered into `campaign.md` in `docs/reproduction.md`'s form, with the case times and the
//! campaign's wall time estimated on N nodes.
//!
//! `cargo run --release --example campaign -- [--quick] --slurm [--slurm-file FILE]
//! [--cores-per-node 32]`; without `--slurm` the studies run here, one after the other.

mod common;

use clap::Parser;
use loess_dem::calibrate::wet_dry::WetDry;
use loess_dem::cluster::{self, Slurm, sweep::SweepJob};
use loess_dem::error::{Error, Result};
use loess_dem::output::progress::Bars;
use loess_dem::output::write_text;
use loess_dem::paper::{self, compare};
use loess_dem::scene::Scene;
use loess_dem::sweep::SweepReport;
use std::path::PathBuf;

/// Options: a paper example's, and the cluster the estimate is for.
#[derive(Debug, Parser)]
struct Args {
    #[command(flatten)]
    common: common::Args,
    /// Cores of one node of the cluster the wall time is estimated for.
    #[arg(long, default_value_t = 32)]
    cores_per_node: usize,
}

/// One study of the campaign: its id, caption, scene and output folder.
struct Study {
    id: &'static str,
    title: String,
    scene: Scene,
    path: PathBuf,
    out: PathBuf,
}

fn main() -> Result<()> {
    let args = Args::parse();
    let a = &args.common;
    let start = std::time::Instant::now();
    // --out is the campaign's folder, a folder per study in it [default: out/paper/].
    let out = |id: &str| match &a.out {
        Some(root) => root.join(id),
        None => a.out(id),
    };
    let mut studies = Vec::new();
    for s in &paper::STUDIES {
        let path = a.paper_scene(s.id);
        let scene = a.scene(&path)?;
        let title = s.title.to_string();
        studies.push(Study {
            id: s.id,
            title,
            scene,
            path,
            out: out(s.id),
        });
    }
    let path = a.paper_scene("sec4_wet_dry");
    let mut scene = a.scene(&path)?;
    scene.sweep = Some(WetDry::paper().series());
    let title = "§4 wet–dry series at Table 10's bond rates".to_string();
    studies.push(Study {
        id: "sec4_wet_dry",
        title,
        scene,
        path,
        out: out("sec4_wet_dry"),
    });
    let reports = if a.slurm {
        on_slurm(a, &studies)?
    } else {
        here(a, &studies)?
    };
    let mut text = format!(
        "# The paper as one campaign{}\n",
        if a.quick { " (reduced)" } else { "" }
    );
    let mut times = Vec::new();
    for (study, report) in studies.iter().zip(&reports) {
        text += &format!("\n## {}\n\n", study.title);
        match paper::study(study.id) {
            Some(s) => text += &compare::compare(s, report)?.markdown(),
            None => text += &wet_dry_table(report),
        }
        let secs: Vec<f64> = (report.cases.iter())
            .filter(|c| c.error.is_none())
            .map(|c| c.wall_seconds)
            .collect();
        let (shortest, longest) =
            (secs.iter()).fold((f64::INFINITY, 0.0_f64), |(a, b), &t| (a.min(t), b.max(t)));
        text += &format!(
            "\n{} of {} cases with a result, {} of them failed",
            report.cases.len(),
            report.total_cases,
            report.cases.len() - secs.len()
        );
        if !secs.is_empty() {
            text += &format!(
                "; case times {:.1}–{:.1} min, {:.1} min in all",
                shortest / 60.0,
                longest / 60.0,
                secs.iter().sum::<f64>() / 60.0
            );
        }
        text += "\n";
        times.extend(secs);
    }
    let cpus = Slurm::load_or_default(a.slurm_file.as_deref())?.cpus_per_task;
    text += &estimate(&times, cpus, args.cores_per_node);
    let file = out("campaign").with_extension("md");
    if let Some(dir) = file.parent() {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    write_text(&file, &text)?;
    print!("{text}");
    println!(
        "\nran in {:.1} min; the tables in {}",
        start.elapsed().as_secs_f64() / 60.0,
        file.display()
    );
    let reports: Vec<&SweepReport> = reports.iter().collect();
    reports.into_iter().try_for_each(common::failures)
}

/// Runs the studies here, one after the other.
fn here(a: &common::Args, studies: &[Study]) -> Result<Vec<SweepReport>> {
    studies
        .iter()
        .map(|s| a.sweep(&s.scene, &s.path, &s.out))
        .collect()
}

/// Submits every study's sweep at once, then follows each to its end.
fn on_slurm(a: &common::Args, studies: &[Study]) -> Result<Vec<SweepReport>> {
    let cluster = a.cluster()?;
    let jobs: Vec<SweepJob> = (studies.iter())
        .map(|s| SweepJob::new(&s.scene, &s.path, &s.out, &cluster))
        .collect::<Result<_>>()?;
    for (s, job) in studies.iter().zip(&jobs) {
        match cluster::sweep::submit(job, &cluster.slurm)? {
            cluster::sweep::Submitted::New(sub) => {
                println!("{}: array {}, {} tasks", s.id, sub.array, sub.tasks.len())
            }
            cluster::sweep::Submitted::Queued(sub) => {
                println!("{}: array {} still queued", s.id, sub.array)
            }
            cluster::sweep::Submitted::Nothing => println!("{}: every case has completed", s.id),
        }
    }
    let bars = Bars::new(a.quiet);
    let reports = jobs
        .iter()
        .map(|job| cluster::sweep::run(job, &cluster.slurm, &bars).map(|o| o.collected.report))
        .collect();
    bars.clear();
    reports
}

/// The wet–dry series' table: c and φ at each (ρd, N).
fn wet_dry_table(report: &SweepReport) -> String {
    let cells = WetDry::paper().cells();
    let mut out =
        "| ρd | N | BR | c [kPa] | φ [°] |\n| --- | --- | --- | --- | --- |\n".to_string();
    let show = |v: Option<f64>, d: usize| v.map_or("–".into(), |v| format!("{v:.d$}"));
    for c in &report.cases {
        let (rho, n, br) = cells[c.case.index];
        out += &format!(
            "| {rho} | {n} | {br} | {} | {} |\n",
            show(c.cohesion_kpa, 1),
            show(c.friction_angle_deg, 2)
        );
    }
    out
}

/// The campaign's wall time on N nodes of `cores` each, every case a task of `cpus` CPUs
/// that takes the time it took here: the cases placed longest first on the first free
/// slot; the longest case bounds it.
fn estimate(times: &[f64], cpus: usize, cores: usize) -> String {
    let mut sorted = times.to_vec();
    sorted.sort_by(|a, b| b.total_cmp(a));
    let per_node = (cores / cpus.max(1)).max(1);
    let mut out = format!(
        "\n## Wall time on a cluster\n\n{} cases, {:.1} h of case time at {cpus} CPUs per case; the longest {:.1} min. Nodes of {cores} cores, {per_node} cases at a time each, cases placed longest first:\n\n| nodes | wall time [min] |\n| --- | --- |\n",
        times.len(),
        times.iter().sum::<f64>() / 3600.0,
        sorted.first().copied().unwrap_or(0.0) / 60.0
    );
    for nodes in [1, 2, 4, 8, 16, 64] {
        let mut slots = vec![0.0_f64; nodes * per_node];
        for t in &sorted {
            let first = (slots.iter_mut())
                .min_by(|a, b| a.total_cmp(b))
                .expect("one slot at least");
            *first += t;
        }
        let wall = slots.iter().copied().fold(0.0, f64::max);
        out += &format!("| {nodes} | {:.1} |\n", wall / 60.0);
    }
    out
}
