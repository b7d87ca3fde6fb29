//! Laboratory stress–strain curves: the CSV a calibration fits, one curve per confining
//! pressure.

use crate::error::{Error, Result};
use crate::records::Record;
use std::path::Path;

/// Largest lab curve file read [bytes].
const MAX_LAB_BYTES: u64 = 16 << 20;

/// The columns of a lab curve file; `volumetric_strain` may be left out.
pub const COLUMNS: [&str; 4] = [
    "confining_kpa",
    "axial_strain",
    "deviatoric_kpa",
    "volumetric_strain",
];

/// Fewest points of one curve.
pub const MIN_POINTS: usize = 3;

/// One laboratory test: its confining pressure and its curve.
#[derive(Debug, Clone, PartialEq)]
pub struct LabCurve {
    /// Confining pressure σ3 \[kPa\].
    pub confining_kpa: f64,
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
}

/// Reads a lab curve file: a header naming [`COLUMNS`] (in any order, `volumetric_strain`
/// optional), then one row per point; the rows of one confining pressure form one curve, in
/// increasing strain. Errors name the file, line, column and reason.
pub fn read(path: &Path) -> Result<Vec<LabCurve>> {
    let text = crate::scene::read_text(path, MAX_LAB_BYTES)?;
    let bad = |line: usize, reason: String| Error::CsvFile {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let header = reader.headers().map_err(|e| bad(1, e.to_string()))?.clone();
    let find = |name: &str| header.iter().position(|h| h == name);
    let mut at = [0usize; 3];
    for (slot, name) in at.iter_mut().zip(COLUMNS) {
        *slot = find(name).ok_or_else(|| {
            bad(
                1,
                format!(
                    "no `{name}` column: the header must name {} (and optionally {})",
                    COLUMNS[..3].join(", "),
                    COLUMNS[3]
                ),
            )
        })?;
    }
    let vol = find(COLUMNS[3]);
    let mut curves: Vec<LabCurve> = Vec::new();
    for row in reader.records() {
        let row = row.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line() as usize);
            bad(line, e.to_string())
        })?;
        let line = row.position().map_or(0, |p| p.line() as usize);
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
        let curve = match curves.iter_mut().find(|c| c.confining_kpa == s3) {
            Some(c) => c,
            None => {
                curves.push(LabCurve {
                    confining_kpa: s3,
                    points: Vec::new(),
                    volumetric: vol.map(|_| Vec::new()),
                });
                curves.last_mut().expect("just pushed")
            }
        };
        if curve.points.last().is_some_and(|p| p.0 >= strain) {
            let reason = format!(
                "column {} (`axial_strain`): {strain} does not increase along the curve at σ3 = {s3} kPa",
                at[1] + 1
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
            "the curve at σ3 = {} kPa has {} points; at least {MIN_POINTS} are needed",
            c.confining_kpa,
            c.points.len()
        );
        return Err(Error::Input {
            path: path.to_path_buf(),
            reason,
        });
    }
    if let Some(c) = curves.iter().find(|c| c.peak_kpa() <= 0.0) {
        let reason = format!(
            "the curve at σ3 = {} kPa never rises above q = 0",
            c.confining_kpa
        );
        return Err(Error::Input {
            path: path.to_path_buf(),
            reason,
        });
    }
    curves.sort_by(|a, b| a.confining_kpa.total_cmp(&b.confining_kpa));
    Ok(curves)
}

/// Writes curves in the lab format (`confining_kpa,axial_strain,deviatoric_kpa`, and
/// `volumetric_strain` when every curve has it), e.g. a simulation's as synthetic lab data.
pub fn to_csv(curves: &[LabCurve]) -> String {
    let volumetric = curves.iter().all(|c| c.volumetric.is_some());
    let columns = if volumetric {
        &COLUMNS[..]
    } else {
        &COLUMNS[..3]
    };
    let mut text = columns.join(",") + "\n";
    for c in curves {
        for (k, (e, q)) in c.points.iter().enumerate() {
            text += &format!("{},{e},{q}", c.confining_kpa);
            if let Some(v) = c.volumetric.as_ref().filter(|_| volumetric) {
                text += &format!(",{}", v[k]);
            }
            text += "\n";
        }
    }
    text
}
