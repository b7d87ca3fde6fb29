//! Laboratory stress–strain curves: the CSV a calibration fits, one curve per confining
//! pressure and specimen (replicate specimens of one pressure are fitted together).

use crate::analysis::curves;
use crate::error::{Error, Result};
use crate::protocol::Packings;
use crate::records::Record;
use crate::scene::Scene;
use crate::tables;
use std::path::Path;

/// Largest lab curve file read [bytes].
const MAX_LAB_BYTES: u64 = 16 << 20;

/// The columns of a lab curve file; `volumetric_strain` and `specimen` may be left out.
pub const COLUMNS: [&str; 5] = [
    "confining_kpa",
    "axial_strain",
    "deviatoric_kpa",
    "volumetric_strain",
    "specimen",
];

/// Fewest points of one curve.
pub const MIN_POINTS: usize = 3;

/// One laboratory test: its confining pressure, its specimen and its curve.
#[derive(Debug, Clone, PartialEq)]
pub struct LabCurve {
    /// Confining pressure σ3 \[kPa\].
    pub confining_kpa: f64,
    /// The specimen's name (the `specimen` column; empty without it).
    pub specimen: String,
    /// `(axial strain, deviatoric stress [kPa])`, strain increasing.
    pub points: Vec<(f64, f64)>,
    /// Volumetric strain at each point (compression positive), when the file gives it.
    pub volumetric: Option<Vec<f64>>,
}

impl LabCurve {
    /// A simulated test's curve, as synthetic lab data: its records' q(ε) and εv(ε).
    pub fn simulated(confining_kpa: f64, records: &[Record]) -> Self {
        LabCurve {
            confining_kpa,
            specimen: String::new(),
            points: records
                .iter()
                .map(|r| (r.axial_strain, r.deviatoric_kpa))
                .collect(),
            volumetric: Some(records.iter().map(|r| r.volumetric_strain).collect()),
        }
    }

    /// The largest deviatoric stress of the curve \[kPa\].
    pub fn peak_kpa(&self) -> f64 {
        self.points.iter().map(|p| p.1).fold(0.0, f64::max)
    }

    /// The largest axial strain of the curve.
    pub fn final_strain(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p.0)
    }

    /// A simulated test's curve sampled at this curve's strains: a replicate specimen that
    /// stands in for this one (linear between records, held past the last).
    pub fn resampled(&self, records: &[Record]) -> Self {
        let at = |e: f64, value: fn(&Record) -> f64| curves::at(records, e, value);
        LabCurve {
            confining_kpa: self.confining_kpa,
            specimen: self.specimen.clone(),
            points: (self.points.iter())
                .map(|&(e, _)| (e, at(e, |r| r.deviatoric_kpa)))
                .collect(),
            volumetric: self.volumetric.as_ref().map(|_| {
                (self.points.iter())
                    .map(|&(e, _)| at(e, |r| r.volumetric_strain))
                    .collect()
            }),
        }
    }

    /// The curve as records of a test (for a lab specimen scored against another).
    pub fn records(&self) -> Vec<Record> {
        let volumetric = |k: usize| self.volumetric.as_ref().map_or(0.0, |v| v[k]);
        (self.points.iter().enumerate())
            .map(|(k, &(e, q))| {
                let mut r = Record::point(self.confining_kpa, e, q);
                r.volumetric_strain = volumetric(k);
                r
            })
            .collect()
    }
}

/// Lab curves made by our own model: `scene` (read from `path`) simulated at its seed and
/// parameters, each test's curve one lab curve (synthetic lab data of a known truth).
pub fn synthetic(scene: &Scene, path: &Path, packings: Option<&Packings>) -> Result<Vec<LabCurve>> {
    let sim = crate::job::simulate(scene, path, &(), packings)?;
    let pressures = &scene.protocol.confining_kpa;
    Ok((sim.curves.iter().zip(pressures))
        .map(|(records, &s3)| LabCurve::simulated(s3, records))
        .collect())
}

/// Reads a lab curve file: a header naming [`COLUMNS`] (in any order, `volumetric_strain`
/// and `specimen` optional), then one row per point; the rows of one confining pressure and
/// specimen form one curve, in increasing strain. Errors name the file, line, column and
/// reason. The curves come by increasing σ3, then specimen.
pub fn read(path: &Path) -> Result<Vec<LabCurve>> {
    let text = crate::scene::read_text(path, MAX_LAB_BYTES)?;
    let bad = |line: usize, reason: String| Error::CsvFile {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut reader = tables::reader(&text);
    let header = reader
        .headers()
        .map_err(|e| tables::error(path, e, 1))?
        .clone();
    let find = |name: &str| header.iter().position(|h| h == name);
    let mut at = [0usize; 3];
    for (slot, name) in at.iter_mut().zip(COLUMNS) {
        *slot = find(name).ok_or_else(|| {
            bad(
                1,
                format!(
                    "no `{name}` column: the header must name {} (and optionally {})",
                    COLUMNS[..3].join(", "),
                    COLUMNS[3..].join(", ")
                ),
            )
        })?;
    }
    let vol = find(COLUMNS[3]);
    let specimen_column = find(COLUMNS[4]);
    let mut curves: Vec<LabCurve> = Vec::new();
    for row in reader.records() {
        let row = row.map_err(|e| tables::error(path, e, 0))?;
        let line = tables::line(&row);
        let number = |column: usize| -> Result<f64> {
            let field = row.get(column).unwrap_or("");
            let name = &header[column];
            field
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    bad(
                        line,
                        format!(
                            "column {} (`{name}`): `{field}` is not a finite number",
                            column + 1
                        ),
                    )
                })
        };
        let [s3, strain, q] = [number(at[0])?, number(at[1])?, number(at[2])?];
        if s3 < 0.0 {
            let reason = format!("column {} (`confining_kpa`): {s3} < 0", at[0] + 1);
            return Err(bad(line, reason));
        }
        if !(0.0..1.0).contains(&strain) {
            let reason = format!(
                "column {} (`axial_strain`): {strain} is not a strain in [0, 1) (write 0.05, not 5 %)",
                at[1] + 1
            );
            return Err(bad(line, reason));
        }
        let v = vol.map(number).transpose()?;
        let specimen = specimen_column.map_or("", |k| row.get(k).unwrap_or(""));
        let curve =
            match (curves.iter_mut()).find(|c| c.confining_kpa == s3 && c.specimen == specimen) {
                Some(c) => c,
                None => {
                    curves.push(LabCurve {
                        confining_kpa: s3,
                        specimen: specimen.to_string(),
                        points: Vec::new(),
                        volumetric: vol.map(|_| Vec::new()),
                    });
                    curves.last_mut().expect("just pushed")
                }
            };
        if curve.points.last().is_some_and(|p| p.0 >= strain) {
            let reason = format!(
                "column {} (`axial_strain`): {strain} does not increase along the curve at σ3 = {s3} kPa{}",
                at[1] + 1,
                specimen_label(specimen)
            );
            return Err(bad(line, reason));
        }
        curve.points.push((strain, q));
        if let (Some(list), Some(v)) = (&mut curve.volumetric, v) {
            list.push(v);
        }
    }
    if curves.is_empty() {
        return Err(bad(2, "no data rows".into()));
    }
    if let Some(c) = curves.iter().find(|c| c.points.len() < MIN_POINTS) {
        let reason = format!(
            "the curve at σ3 = {} kPa{} has {} points; at least {MIN_POINTS} are needed",
            c.confining_kpa,
            specimen_label(&c.specimen),
            c.points.len()
        );
        return Err(Error::Input {
            path: path.to_path_buf(),
            reason,
        });
    }
    if let Some(c) = curves.iter().find(|c| c.peak_kpa() <= 0.0) {
        let reason = format!(
            "the curve at σ3 = {} kPa{} never rises above q = 0",
            c.confining_kpa,
            specimen_label(&c.specimen)
        );
        return Err(Error::Input {
            path: path.to_path_buf(),
            reason,
        });
    }
    curves.sort_by(|a, b| {
        (a.confining_kpa.total_cmp(&b.confining_kpa)).then_with(|| a.specimen.cmp(&b.specimen))
    });
    Ok(curves)
}

/// ` (specimen NAME)` for a named specimen, nothing otherwise: for messages.
fn specimen_label(specimen: &str) -> String {
    if specimen.is_empty() {
        String::new()
    } else {
        format!(" (specimen {specimen})")
    }
}

/// The distinct confining pressures of `curves` (by increasing σ3, as [`read`] sorts them)
/// and, for each curve, the index of its pressure.
pub fn pressures(curves: &[LabCurve]) -> (Vec<f64>, Vec<usize>) {
    let mut distinct: Vec<f64> = Vec::new();
    let index = curves
        .iter()
        .map(
            |c| match distinct.iter().position(|&s| s == c.confining_kpa) {
                Some(k) => k,
                None => {
                    distinct.push(c.confining_kpa);
                    distinct.len() - 1
                }
            },
        )
        .collect();
    (distinct, index)
}

/// Writes curves in the lab format (`confining_kpa,axial_strain,deviatoric_kpa`, then
/// `volumetric_strain` when every curve has it and `specimen` when one is named), e.g. a
/// simulation's as synthetic lab data.
pub fn to_csv(curves: &[LabCurve]) -> String {
    let volumetric = curves.iter().all(|c| c.volumetric.is_some());
    let specimen = curves.iter().any(|c| !c.specimen.is_empty());
    let mut columns = COLUMNS[..3].to_vec();
    columns.extend(volumetric.then_some(COLUMNS[3]));
    columns.extend(specimen.then_some(COLUMNS[4]));
    let mut text = columns.join(",") + "\n";
    for c in curves {
        for (k, (e, q)) in c.points.iter().enumerate() {
            text += &format!("{},{e},{q}", c.confining_kpa);
            if let Some(v) = c.volumetric.as_ref().filter(|_| volumetric) {
                text += &format!(",{}", v[k]);
            }
            if specimen {
                text += &format!(",{}", c.specimen);
            }
            text += "\n";
        }
    }
    text
}
