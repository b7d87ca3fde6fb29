//! Wet–dry damage (paper §4): the calibrated bond rates of Table 10 against the number of
//! wet–dry cycles at four dry densities, one degradation law per density
//! ([`crate::analysis::degradation`]), and the bond rate they predict for any density between
//! and any number of cycles.

use crate::analysis::curves;
use crate::analysis::degradation::{self, Degradation};
use crate::error::{Error, Result};
use crate::math::DIM;
use crate::scene::{Porosity2d, Scene, Sweep, SweepMode, SweepParameter, overrides};
use crate::specimen::porosity::{self, table1_porosity_2d};
use crate::tables::Table;
use std::path::Path;

/// The paper's Table 10, built into the program ([`Table::paper`]).
pub const TABLE10: &str = "table10_bond_rate_calibration.csv";

/// Cycles of the table's last column: a prediction beyond them extrapolates the law.
pub const TABLE10_CYCLES: f64 = 12.0;

/// The path of [`PREDICT_SCENE`] in the source tree, per dimension.
#[cfg(feature = "dim2")]
macro_rules! predict_scene_path {
    () => {
        "scenes/paper/sec4_wet_dry.ron"
    };
}
#[cfg(feature = "dim3")]
macro_rules! predict_scene_path {
    () => {
        "scenes/3d/sec6_3d_wet_dry.ron"
    };
}

/// The scene `predict` runs unless given one: the §4 study's specimen and biaxial series (in
/// 3D its twin on the cylinder), and its path in the source tree.
pub const PREDICT_SCENE: (&str, &str) = (
    include_str!(concat!("../../", predict_scene_path!())),
    predict_scene_path!(),
);

/// A scene set to the state a compacted loess reaches after some wet–dry cycles.
#[derive(Debug, Clone)]
pub struct Prediction {
    /// The laws' bond rate for that state.
    pub bond_rate: f64,
    /// The 2D porosity, when the scene asked for Table 1's and the density lies between
    /// Table 1's (linear between them); always `None` in 3D.
    pub interpolated_porosity: Option<f64>,
    /// The scene at that density, porosity and bond rate, named after the state.
    pub scene: Scene,
}

/// One dry density's calibrated bond rates and their law.
#[derive(Debug, Clone, PartialEq)]
pub struct Density {
    /// Dry density [g/cm³].
    pub dry_density_g_cm3: f64,
    /// `(wet–dry cycles, calibrated bond rate)`.
    pub points: Vec<(f64, f64)>,
    /// The fitted law.
    pub law: Degradation,
}

/// The laws of every density of a table, by increasing density.
#[derive(Debug, Clone, PartialEq)]
pub struct WetDry {
    /// One entry per density column.
    pub densities: Vec<Density>,
}

impl WetDry {
    /// Every cell of the table, density by density: (ρd [g/cm³], cycles, calibrated BR).
    pub fn cells(&self) -> Vec<(f64, f64, f64)> {
        (self.densities.iter())
            .flat_map(|d| d.points.iter().map(|&(n, br)| (d.dry_density_g_cm3, n, br)))
            .collect()
    }

    /// The biaxial series of §4: one case per cell of [`WetDry::cells`], at its density and
    /// its table's bond rate (`Zip`ped).
    pub fn series(&self) -> Sweep {
        let cells = self.cells();
        let list = |f: fn(&(f64, f64, f64)) -> f64| cells.iter().map(f).collect::<Vec<f64>>();
        Sweep {
            mode: SweepMode::Zip,
            parameters: vec![
                SweepParameter {
                    key: "dry_density_g_cm3".into(),
                    values: list(|c| c.0),
                },
                SweepParameter {
                    key: "bond_rate".into(),
                    values: list(|c| c.2),
                },
            ],
        }
    }

    /// The laws of the paper's Table 10.
    pub fn paper() -> WetDry {
        (Table::paper(TABLE10))
            .and_then(|t| WetDry::from_table(&t, Path::new(TABLE10)))
            .expect("the shipped Table 10 is well formed")
    }

    /// Reads a table of `wet_dry_cycles` and one `br_rho_<a>_<b>` column per dry density
    /// `a.b` g/cm³, and fits each column's law.
    pub fn parse(text: &str, path: &Path) -> Result<WetDry> {
        WetDry::from_table(&Table::parse(text, path)?, path)
    }

    /// [`WetDry::parse`] of a table read already.
    pub fn from_table(table: &Table, path: &Path) -> Result<WetDry> {
        let cycles = table.column("wet_dry_cycles", path)?;
        let mut densities = Vec::new();
        for name in table.columns.iter().filter(|c| c.starts_with("br_rho_")) {
            let rho: f64 = name["br_rho_".len()..]
                .replace('_', ".")
                .parse()
                .map_err(|_| Error::Invalid {
                    path: path.to_path_buf(),
                    field: name.clone(),
                    reason: "a density column is named br_rho_<a>_<b> for a.b g/cm³".into(),
                })?;
            let points: Vec<(f64, f64)> = cycles
                .iter()
                .copied()
                .zip(table.column(name, path)?)
                .collect();
            let law = degradation::fit(&points).ok_or_else(|| Error::Invalid {
                path: path.to_path_buf(),
                field: name.clone(),
                reason: "needs at least two cycles with different bond rates".into(),
            })?;
            densities.push(Density {
                dry_density_g_cm3: rho,
                points,
                law,
            });
        }
        densities.sort_by(|a, b| a.dry_density_g_cm3.total_cmp(&b.dry_density_g_cm3));
        Ok(WetDry { densities })
    }

    /// The bond rate after `cycles` at `density`: the law of that density, or linear between
    /// the laws of the two densities around it; an error outside the table's densities.
    pub fn bond_rate(&self, density: f64, cycles: f64) -> std::result::Result<f64, String> {
        if !(cycles.is_finite() && cycles >= 0.0) {
            return Err(format!(
                "--cycles must be a finite number ≥ 0, got {cycles}"
            ));
        }
        let rho: Vec<f64> = self.densities.iter().map(|d| d.dry_density_g_cm3).collect();
        let rates: Vec<(f64, f64)> = (rho.iter().zip(&self.densities))
            .map(|(&r, d)| (r, d.law.at(cycles)))
            .collect();
        between(&rates, density).ok_or_else(|| {
            format!(
                "--density {density}: the calibrated laws cover {} to {} g/cm³",
                rho[0],
                rho[rho.len() - 1]
            )
        })
    }

    /// `scene` (read from `path`) set to `density` after `cycles`: the laws' bond rate, and
    /// in 2D Table 1's porosity between its densities when the scene takes Table 1's. Errors
    /// name the command's `--density`/`--cycles`.
    pub fn predict(
        &self,
        mut scene: Scene,
        path: &Path,
        density: f64,
        cycles: f64,
    ) -> Result<Prediction> {
        let invalid = |reason: String| Error::Invalid {
            path: "--density/--cycles".into(),
            field: "predict".into(),
            reason,
        };
        let bond_rate = self.bond_rate(density, cycles).map_err(invalid)?;
        overrides::set_number(&mut scene, "dry_density_g_cm3", density, path)?;
        overrides::set_number(&mut scene, "bond_rate", bond_rate, path)?;
        let mut interpolated_porosity = None;
        // Spheres pack n3d from the density itself (Eq. 8); discs take Table 1's n2d.
        if DIM == 2
            && scene.material.porosity_2d == Porosity2d::Table1
            && table1_porosity_2d(density).is_none()
        {
            let n = porosity_2d(density)
                .ok_or_else(|| invalid(format!("no Table 1 porosity at {density} g/cm³")))?;
            scene.material.porosity_2d = Porosity2d::Value(n);
            interpolated_porosity = Some(n);
        }
        scene.name = format!("predict_rho{density}_n{cycles}");
        Ok(Prediction {
            bond_rate,
            interpolated_porosity,
            scene,
        })
    }
}

/// The 2D porosity of Table 1 at `density`, linear between its densities.
pub fn porosity_2d(density: f64) -> Option<f64> {
    between(porosity::table1(), density)
}

/// `y` at `x` on the points `(x, y)` (by increasing `x`), linear between them; `None` outside.
fn between(points: &[(f64, f64)], x: f64) -> Option<f64> {
    let (first, last) = (points.first()?.0, points.last()?.0);
    (first..=last)
        .contains(&x)
        .then(|| curves::interpolate(points, x, |&p| p))
}
