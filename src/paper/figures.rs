//! The outputs of a paper study beside its sweep: the comparison table, its figure, each
//! case's figures and, for a study at one confining pressure, every case's stress–strain
//! curve in one figure. (The programs that run the studies are `examples/sec*.rs`.)

use super::{Comparison, Study};
use crate::error::Result;
use crate::output::folders::SweepFolder;
use crate::output::plot::{Series, Style};
use crate::output::{self, plot};
use crate::sweep::SweepReport;
use std::path::{Path, PathBuf};

/// What `--quick` changes: grains 40/19.1 ≈ 2.1 times larger, so about 4.4 times fewer of them
/// (1,553 instead of 6,811) and a 2.1 times longer time step.
pub const QUICK: &[&str] = &["size_factor=40"];

/// The scene file of `study` in this source tree.
pub fn scene_path(study: &Study) -> PathBuf {
    preset_path(study.id, Preset::Physical)
}

/// Which protocol a paper scene follows (docs/reproduction.md, "Where the paper's floors
/// come from").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    /// `scenes/paper/`: the physical protocol, the default.
    Physical,
    /// `scenes/paper_pfc/`: PFC's, with the options that carry the paper's floors.
    Pfc,
}

/// The scene file `<id>.ron` of the paper's scenes under `preset`, in this source tree.
pub fn preset_path(id: &str, preset: Preset) -> PathBuf {
    let dir = match preset {
        Preset::Physical => "scenes/paper",
        Preset::Pfc => "scenes/paper_pfc",
    };
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(dir)
        .join(format!("{id}.ron"))
}

/// Writes `paper_table.csv`, `paper_figure.{svg,png}`, the per-case figures and, for a study
/// at one confining pressure, every case's stress–strain curve in one figure. Returns the
/// case folders without curves (a merged sweep keeps them in the shards' folders), which get
/// no figures.
pub fn write(comparison: &Comparison, report: &SweepReport, out: &Path) -> Result<Vec<PathBuf>> {
    let folder = SweepFolder::new(out);
    output::write_text(&folder.paper_table(), &comparison.csv())?;
    plot::draw_charts(&folder.figure("paper_figure"), &comparison.charts())?;
    let mut curves = Vec::new();
    let mut missing = Vec::new();
    for c in report.cases.iter().filter(|c| c.error.is_none()) {
        let run = folder.case(&c.folder);
        if !run.curves().exists() {
            missing.push(run.root().to_path_buf());
            continue;
        }
        plot::plot(run.root())?;
        let records = plot::read_curves(&run.curves())?;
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
            &folder.figure("stress_strain_cases"),
            comparison.study.title,
            curves,
        )?;
    }
    Ok(missing)
}
