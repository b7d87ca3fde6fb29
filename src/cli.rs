//! Command line: `run` and `check`.

use crate::error::Result;
use crate::job::{self, JobOptions};
use crate::output::progress::Bars;
use crate::params::Params;
use crate::scene::{Scene, TestKind, overrides, validate};
use crate::specimen::psd;
use crate::step::law::linear;
use clap::{Parser, Subcommand};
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
    Run {
        /// Scene file (RON).
        scene: PathBuf,
        /// Output folder [default: out/<scene name>/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads [default: one per core]; results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Seed of the random stream, replacing the scene's.
        #[arg(long)]
        seed: Option<u64>,
        /// Override a scene field, e.g. `--set bond_rate=0.4` or
        /// `--set protocol.confining_kpa=[100,300]` (repeatable; see docs/scene.md).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
        /// No progress bars.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Run the scene's parameter sweep: one case per combination, cases in parallel.
    Sweep {
        /// Scene file (RON) with a `sweep`.
        scene: PathBuf,
        /// Output folder [default: out/<scene name>/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads [default: one per core]; results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Override a scene field in every case (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
        /// Run only the cases whose index is K modulo N (K from 0), e.g. one task of a Slurm array.
        #[arg(long, value_name = "K/N")]
        shard: Option<crate::sweep::Shard>,
        /// No progress bars.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Join the sweep.json of shard folders into one sweep.csv and sweep.json.
    Merge {
        /// Shard output folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Folder for the merged table.
        #[arg(long, default_value = "out/merged")]
        out: PathBuf,
    },
    /// Draw the stress–strain, volumetric and Mohr-circle figures (SVG and PNG) of a run's or
    /// a sweep's output folder.
    Plot {
        /// Output folder of `run` (with curves.csv) or of `sweep` (with case folders).
        dir: PathBuf,
    },
    /// Validate a scene and print what it derives, without running it.
    Check {
        /// Scene file (RON).
        scene: PathBuf,
        /// Override a scene field first, as for `run` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
    },
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Run {
            scene,
            out,
            threads,
            seed,
            overrides,
            quiet,
        } => {
            let mut s = load(&scene, &overrides)?;
            if let Some(seed) = seed {
                s.seed = seed;
            }
            let out_dir = out.unwrap_or_else(|| Path::new("out").join(&s.name));
            let options = JobOptions { out_dir, threads };
            let bars = Bars::new(quiet);
            let result = job::run(&s, &scene, &options, &bars);
            bars.clear();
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
            Ok(())
        }
        Command::Sweep {
            scene,
            out,
            threads,
            overrides,
            shard,
            quiet,
        } => {
            let s = load(&scene, &overrides)?;
            let out_dir = out.unwrap_or_else(|| Path::new("out").join(&s.name));
            let bars = Bars::new(quiet);
            let result = crate::sweep::run(&s, &scene, &out_dir, threads, shard, &bars);
            bars.clear();
            print_sweep(&result?, &out_dir)
        }
        Command::Merge { dirs, out } => {
            let report = crate::sweep::merge(&dirs, &out)?;
            print_sweep(&report, &out)
        }
        Command::Plot { dir } => {
            let files = crate::output::plot::plot(&dir)?;
            println!("{} figures in {}", files.len(), dir.display());
            Ok(())
        }
        Command::Check { scene, overrides } => {
            let s = load(&scene, &overrides)?;
            let params = validate::validate(&s, &scene)?;
            print!("{}", describe(&params));
            Ok(())
        }
    }
}

/// The exit status of a program's result; an error is printed on stderr first.
pub fn exit_code(result: Result<()>) -> std::process::ExitCode {
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

/// Reads a scene and applies the `--set` overrides.
fn load(path: &Path, assignments: &[String]) -> Result<Scene> {
    let mut scene = Scene::load(path)?;
    for a in assignments {
        overrides::apply(&mut scene, a, path)?;
    }
    Ok(scene)
}

/// Prints a sweep's table location and its failed cases; failed cases make an error.
fn print_sweep(report: &crate::sweep::SweepReport, out: &Path) -> Result<()> {
    let failed: Vec<_> = report.cases.iter().filter(|c| c.error.is_some()).collect();
    println!(
        "{}: {} of {} cases, {} failed; table in {}",
        report.scene,
        report.cases.len(),
        report.total_cases,
        failed.len(),
        out.join("sweep.csv").display()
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
        n => Err(crate::Error::CasesFailed {
            failed: n,
            total: report.cases.len(),
        }),
    }
}

/// One line on the specimen a run packed and bonded (SPEC §1–2's report).
fn specimen_line(r: &crate::protocol::SpecimenReport) -> String {
    let b = &r.bonds;
    let bonds = format!(
        "{} bonds on {} contacts ({} across a gap)",
        b.installed, b.contacts_at_bonding, b.spanning_gap
    );
    match &r.genesis {
        Some(g) => format!(
            "specimen: n2d {:.4} (target {:.4}), mechanical coordination {:.2}, floaters {:.1} %, \
             μ_g {:.3}, {:.2} kPa at bonding, genesis {} steps in {:.1} s; {bonds}",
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
            "specimen (imported): n2d {:.4}, {:.2} kPa, settled in {} steps; {bonds}",
            r.porosity, r.stress_kpa, r.steps
        ),
    }
}

/// What `check` prints: derived counts, sizes, time step, steps and memory.
pub fn describe(p: &Params) -> String {
    let m = &p.material;
    let (w, h) = (p.specimen.width, p.specimen.height);
    let (count, source, r_min, r_max) = match &p.specimen.particles {
        Some(list) => {
            let radii = list.iter().map(|&(_, r)| r);
            let r_min = radii.clone().fold(f64::INFINITY, f64::min);
            (list.len(), "from file", r_min, radii.fold(0.0, f64::max))
        }
        None => (
            psd::particle_count(w * h, m.porosity_2d, m.mean_diameter()),
            "Eq. 7",
            0.5 * m.min_diameter(),
            0.5 * m.max_diameter(),
        ),
    };
    let density = m.grain_density * p.numerics.density_scaling;
    let mass = density * std::f64::consts::PI * r_min * r_min * crate::params::THICKNESS;
    let (kn, _) = linear::stiffness(&p.law.stiffness, r_min, Some(r_min));
    // Estimate: the smallest disc with four neighbours of its own size.
    let dt_crit = (mass / (4.0 * kn)).sqrt();
    let dt = p
        .numerics
        .fixed_dt
        .unwrap_or(p.numerics.dt_safety * dt_crit);
    let travel = match p.protocol.test {
        TestKind::Biaxial => 0.5 * p.protocol.final_strain * h,
        TestKind::Oedometer => p.protocol.final_strain * h,
    };
    let shear_steps = travel / p.protocol.loading_rate / dt;
    let tests = p.protocol.confining.len();
    // Per disc: state, force, Verlet reference, Rapier collider; about 3 pairs per disc.
    let bytes_per_disc =
        7 * 8 + 3 * 8 + 3 * 8 + 400 + 3 * std::mem::size_of::<crate::world::contacts::Contact>();
    let mib = (count * bytes_per_disc * (tests + 1)) as f64 / (1 << 20) as f64;
    let mut s = String::new();
    let mut line = |k: &str, v: String| s.push_str(&format!("{k:<28}{v}\n"));
    line("scene", p.name.clone());
    line("void ratio e (3D)", format!("{:.3}", m.void_ratio_3d));
    line("2D porosity n2d", format!("{:.3}", m.porosity_2d));
    line(
        "mean diameter D (Eq. 7)",
        format!("{:.4} mm", m.mean_diameter() * 1e3),
    );
    line("particles", format!("{count} ({source})"));
    line(
        "diameter range",
        format!("{:.4} – {:.4} mm", 2e3 * r_min, 2e3 * r_max),
    );
    line(
        "critical time step (est.)",
        format!("{dt_crit:.3e} s (smallest disc, 4 neighbours)"),
    );
    line(
        "time step",
        format!("{dt:.3e} s (dt / dt_crit = {:.3})", dt / dt_crit),
    );
    if p.specimen.particles.is_none() {
        let g = &p.generation;
        line(
            "genesis",
            format!(
                "p0 {} kPa; μ_g from {}, lowered × {:.2}–{:.2} a stage, to n2d {:.3} ± {}; rotation {}",
                g.stress / 1e3,
                g.friction_start,
                g.friction_factor,
                g.friction_factor.powi(4),
                m.porosity_2d,
                g.porosity_tolerance,
                if g.fixed_rotation { "fixed" } else { "free" }
            ),
        );
    }
    line("density scaling", format!("{}", p.numerics.density_scaling));
    line(
        "confining pressures",
        format!(
            "{:?} kPa",
            p.protocol
                .confining
                .iter()
                .map(|s| s / 1e3)
                .collect::<Vec<_>>()
        ),
    );
    line(
        "shear steps per test (est.)",
        format!("{:.3e}", shear_steps),
    );
    line("memory (est.)", format!("{mib:.1} MiB"));
    s
}
