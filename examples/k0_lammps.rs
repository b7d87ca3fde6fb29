//! Our oedometer against LAMMPS: K0 compression of the shared 7,000-disc packing with
//! frictional walls (`scenes/k0_lammps.ron`, `tests/reference/lammps/`), to 1 % strain. Prints
//! the top, bottom and lateral stresses of both codes at 0.25, 0.5 and 1 % and draws both
//! curves into `out/k0_lammps/k0_lammps.{svg,png}`.
//! `cargo run --release --example k0_lammps`

use loess_dem::analysis::curves;
use loess_dem::error::Result;
use loess_dem::output::plot::{self, Chart, Series, Style};
use loess_dem::scene::Scene;
use loess_dem::tables::Table;
use std::path::Path;

fn main() -> loess_dem::Result<()> {
    run()
}

fn run() -> Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = root.join("scenes/k0_lammps.ron");
    let scene = Scene::load(&path)?;
    let t0 = std::time::Instant::now();
    let sim = loess_dem::job::simulate(&scene, &path, &(), None)?;
    println!(
        "ours: {} discs, {:.0} s",
        sim.summary.particles,
        t0.elapsed().as_secs_f64()
    );
    let reference = root.join("tests/reference/lammps/k0_frictional_walls.csv");
    let table = Table::read(&reference)?;
    let col = |name: &str| table.column(name, &reference);
    let e = col("axial_strain")?;
    let (left, right) = (col("sigma_xx_left_kpa")?, col("sigma_xx_right_kpa")?);
    let theirs: [Vec<f64>; 3] = [
        col("sigma_yy_top_kpa")?,
        col("sigma_yy_bottom_kpa")?,
        left.iter()
            .zip(&right)
            .map(|(l, r)| 0.5 * (l + r))
            .collect(),
    ];
    let records = &sim.curves[0];
    let ours: [Vec<f64>; 3] = [
        records.iter().map(|r| r.sigma_top_kpa).collect(),
        records.iter().map(|r| r.sigma_bottom_kpa).collect(),
        records.iter().map(|r| r.sigma3_kpa).collect(),
    ];
    let strain: Vec<f64> = records.iter().map(|r| r.axial_strain).collect();
    let at = |xs: &[f64], ys: &[f64], x: f64| {
        let points: Vec<(f64, f64)> = xs.iter().copied().zip(ys.iter().copied()).collect();
        curves::interpolate(&points, x, |&p| p)
    };
    let names = ["top", "bottom", "lateral"];
    println!(
        "{:>7} {:>8} {:>9} {:>9} {:>7}",
        "ε [%]", "stress", "ours", "LAMMPS", "error"
    );
    for x in [0.0025, 0.005, 0.01] {
        for (j, name) in names.iter().enumerate() {
            let (a, b) = (at(&strain, &ours[j], x), at(&e, &theirs[j], x));
            println!(
                "{:>7.2} {name:>8} {a:>9.1} {b:>9.1} {:>+6.1} %",
                100.0 * x,
                100.0 * (a - b) / b
            );
        }
    }
    let mut series = Vec::new();
    for (j, name) in names.iter().enumerate() {
        series.push(Series {
            name: format!("{name}, loess-dem"),
            points: strain
                .iter()
                .zip(&ours[j])
                .map(|(&x, &y)| (100.0 * x, y))
                .collect(),
            style: Style::Line,
            colour: j,
        });
        series.push(Series {
            name: format!("{name}, LAMMPS"),
            points: e
                .iter()
                .zip(&theirs[j])
                .map(|(&x, &y)| (100.0 * x, y))
                .collect(),
            style: Style::Markers,
            colour: j,
        });
    }
    let out = Path::new("out/k0_lammps");
    std::fs::create_dir_all(out).map_err(|e| loess_dem::Error::io(out, e))?;
    let chart = Chart {
        title: "K0 compression of the 7,000-disc packing, frictional walls".into(),
        x_label: "axial strain [%]".into(),
        y_label: "wall stress [kPa]".into(),
        series,
    };
    let files = plot::draw_charts(&out.join("k0_lammps"), &[chart])?;
    println!("figure: {}", files[1].display());
    Ok(())
}
