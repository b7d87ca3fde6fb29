//! The wet–dry study of paper §4 (Table 10, Figure 20), shared by `sec4_wet_dry` and its 3D
//! twin `sec6_3d_wet_dry`: the degradation law fitted to Table 10 for each dry density, the
//! biaxial series of every (ρd, N) of the table at its bond rate, and the figures of BR, c and
//! φ against N and of the stress–strain curves per N.

use super::Args;
use loess_dem::calibrate::wet_dry::WetDry;
use loess_dem::error::Result;
use loess_dem::output::folders::SweepFolder;
use loess_dem::output::plot::{self, Chart, Series, Style};
use loess_dem::output::write_text;
use loess_dem::sweep::CaseResult;
use std::path::Path;

/// Prints Table 10 for the densities of `laws` with their fitted laws, runs the biaxial series
/// of each of their cells of the table at its bond rate on the scene at `path`, into `out`,
/// prints c and φ per cell, and draws the figures.
pub fn study(args: &Args, laws: &WetDry, path: &Path, out: &Path) -> Result<()> {
    let start = std::time::Instant::now();
    println!("Table 10 and the fitted law BR(N) = BR∞ + (1 − BR∞)·exp(−N/N₀):");
    println!(
        "{:>6} {:>7} {:>8} {:>6}   BR at N = 0, 1, 3, 6, 9, 12 (table / law)",
        "ρd", "BR∞", "N₀", "R²"
    );
    for d in &laws.densities {
        let cells: Vec<String> = d
            .points
            .iter()
            .map(|&(n, br)| format!("{br:.3}/{:.3}", d.law.at(n)))
            .collect();
        println!(
            "{:>6} {:>7.3} {:>8.2} {:>6.3}   {}",
            d.dry_density_g_cm3,
            d.law.br_inf,
            d.law.n0,
            d.law.r2,
            cells.join(" ")
        );
    }
    let mut scene = args.scene(path)?;
    // One case per cell of Table 10, at the table's (calibrated) bond rate.
    let cells = laws.cells();
    scene.sweep = Some(laws.series());
    let report = args.sweep(&scene, path, out)?;
    let by_cell = |&(rho, n, _): &(f64, f64, f64)| -> Option<&CaseResult> {
        let k = cells.iter().position(|c| c.0 == rho && c.1 == n)?;
        report.cases.iter().find(|c| c.case.index == k)
    };
    let mut table = String::from(
        "dry_density_g_cm3,wet_dry_cycles,bond_rate_table10,bond_rate_law,cohesion_kpa,friction_angle_deg,r2",
    );
    for s3 in &scene.protocol.confining_kpa {
        table += &format!(",strength_{s3}kpa");
    }
    table += "\n";
    println!("\nOurs at each (ρd, N), at Table 10's bond rate:");
    println!(
        "{:>6} {:>4} {:>7} {:>9} {:>7} {:>7}",
        "ρd", "N", "BR", "c [kPa]", "φ [°]", "R²"
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    for cell in &cells {
        let Some(case) = by_cell(cell) else { continue };
        let law = laws
            .densities
            .iter()
            .find(|d| d.dry_density_g_cm3 == cell.0)
            .expect("every cell has its density")
            .law;
        table += &format!(
            "{},{},{},{},{},{},{}",
            cell.0,
            cell.1,
            cell.2,
            law.at(cell.1),
            opt(case.cohesion_kpa),
            opt(case.friction_angle_deg),
            opt(case.r2)
        );
        for s in &case.strength_kpa {
            table += &format!(",{s}");
        }
        table += "\n";
        let show =
            |v: Option<f64>, digits: usize| v.map_or("–".into(), |v| format!("{v:.digits$}"));
        println!(
            "{:>6} {:>4} {:>7.4} {:>9} {:>7} {:>7}",
            cell.0,
            cell.1,
            cell.2,
            show(case.cohesion_kpa, 1),
            show(case.friction_angle_deg, 2),
            show(case.r2, 4)
        );
        if let Some(e) = &case.error {
            println!("        failed: {e}");
        }
    }
    write_text(&out.join("wet_dry_table.csv"), &table)?;
    draw(laws, &cells, &report, out, scene.protocol.confining_kpa[0])?;
    println!(
        "{} {} cases in {:.1} min; outputs in {}",
        if args.compare_only { "read" } else { "ran" },
        report.cases.len(),
        start.elapsed().as_secs_f64() / 60.0,
        out.display()
    );
    super::failures(&report)
}

/// The figures: BR against N with the laws; c and φ against N; the stress–strain curves of
/// every N at `s3` [kPa], one panel per density (the paper's Figure 20).
fn draw(
    laws: &WetDry,
    cells: &[(f64, f64, f64)],
    report: &loess_dem::sweep::SweepReport,
    out: &Path,
    s3: f64,
) -> Result<()> {
    let case = |k: usize| {
        report
            .cases
            .iter()
            .find(|c| c.case.index == k && c.error.is_none())
    };
    let mut rates = Vec::new();
    let (mut cohesion, mut friction) = (Vec::new(), Vec::new());
    for (j, d) in laws.densities.iter().enumerate() {
        let name = format!("ρd {}", d.dry_density_g_cm3);
        rates.push(Series {
            name: format!("{name}: Table 10"),
            points: d.points.clone(),
            style: Style::Markers,
            colour: j,
        });
        rates.push(Series {
            name: format!("{name}: BR∞ {:.2}, N₀ {:.1}", d.law.br_inf, d.law.n0),
            points: (0..=120)
                .map(|k| (0.1 * k as f64, d.law.at(0.1 * k as f64)))
                .collect(),
            style: Style::Line,
            colour: j,
        });
        let ours = |f: fn(&CaseResult) -> Option<f64>| -> Vec<(f64, f64)> {
            cells
                .iter()
                .enumerate()
                .filter(|(_, c)| c.0 == d.dry_density_g_cm3)
                .filter_map(|(k, c)| case(k).and_then(f).map(|v| (c.1, v)))
                .collect()
        };
        for (list, f) in [
            (
                &mut cohesion,
                (|c: &CaseResult| c.cohesion_kpa) as fn(&CaseResult) -> Option<f64>,
            ),
            (&mut friction, |c: &CaseResult| c.friction_angle_deg),
        ] {
            let points = ours(f);
            if !points.is_empty() {
                list.push(Series {
                    name: name.clone(),
                    points,
                    style: Style::LineMarkers,
                    colour: j,
                });
            }
        }
    }
    let chart = |title: &str, y: &str, series| Chart {
        title: title.into(),
        x_label: "wet–dry cycles N".into(),
        y_label: y.into(),
        series,
    };
    plot::draw_charts(
        &out.join("bond_rate_laws"),
        &[chart(
            "bond rate (Table 10) and the fitted laws",
            "bond rate",
            rates,
        )],
    )?;
    plot::draw_charts(
        &out.join("cohesion_friction"),
        &[
            chart("cohesion", "c [kPa]", cohesion),
            chart("friction angle", "φ [°]", friction),
        ],
    )?;
    let mut panels = Vec::new();
    for d in &laws.densities {
        let mut series = Vec::new();
        for (k, c) in cells
            .iter()
            .enumerate()
            .filter(|(_, c)| c.0 == d.dry_density_g_cm3)
        {
            let Some(result) = case(k) else { continue };
            let file = SweepFolder::new(out).case(&result.folder).curves();
            let Ok(records) = plot::read_curves(&file) else {
                continue;
            };
            let points = records
                .iter()
                .filter(|r| r.confining_kpa == s3)
                .map(|r| (100.0 * r.axial_strain, r.deviatoric_kpa))
                .collect();
            series.push(Series {
                name: format!("N = {} (BR {:.3})", c.1, c.2),
                points,
                style: Style::Line,
                colour: series.len(),
            });
        }
        // A density none of whose series has run yet (a partial --compare-only) has no panel.
        if series.is_empty() {
            continue;
        }
        panels.push(Chart {
            title: format!("ρd {} g/cm³, σ3 {s3} kPa", d.dry_density_g_cm3),
            x_label: "axial strain [%]".into(),
            y_label: "q [kPa]".into(),
            series,
        });
    }
    plot::draw_charts(&out.join("stress_strain_cycles"), &panels)?;
    Ok(())
}
