//! Numeric CSV tables, read one way (a header row, then cells trimmed, `#` lines comments;
//! errors name the file and the line), and the paper's tables, built into the program.

use crate::error::{Error, Result};
use std::path::Path;

/// The paper's tables (Tables 1–10 of Qi et al. 2025), by file name.
const PAPER: [(&str, &str); 10] = [
    (
        "table1_specimens.csv",
        include_str!("paper/table1_specimens.csv"),
    ),
    (
        "table2_emod_modulus_br100.csv",
        include_str!("paper/table2_emod_modulus_br100.csv"),
    ),
    (
        "table3_emod_modulus_br80_br40.csv",
        include_str!("paper/table3_emod_modulus_br80_br40.csv"),
    ),
    (
        "table4_kratio_modulus.csv",
        include_str!("paper/table4_kratio_modulus.csv"),
    ),
    (
        "table5_strength_peak.csv",
        include_str!("paper/table5_strength_peak.csv"),
    ),
    (
        "table6_friction_mohr_coulomb.csv",
        include_str!("paper/table6_friction_mohr_coulomb.csv"),
    ),
    (
        "table7_bond_rate_mohr_coulomb.csv",
        include_str!("paper/table7_bond_rate_mohr_coulomb.csv"),
    ),
    (
        "table8_loading_rate_params.csv",
        include_str!("paper/table8_loading_rate_params.csv"),
    ),
    (
        "table9_loading_rate.csv",
        include_str!("paper/table9_loading_rate.csv"),
    ),
    (
        "table10_bond_rate_calibration.csv",
        include_str!("paper/table10_bond_rate_calibration.csv"),
    ),
];

/// A CSV reader of `text` in the program's dialect: a header row, every cell trimmed, lines
/// that start with `#` skipped.
pub fn reader(text: &str) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes())
}

/// The line of a row that [`reader`] read (0 if unknown).
pub fn line(row: &csv::StringRecord) -> usize {
    row.position().map_or(0, |p| p.line() as usize)
}

/// The error of `e` as [`Error::CsvFile`] in `path`, at the line where the reader stopped
/// (`fallback` when it cannot say).
pub fn error(path: &Path, e: csv::Error, fallback: usize) -> Error {
    Error::CsvFile {
        path: path.to_path_buf(),
        line: e.position().map_or(fallback, |p| p.line() as usize),
        reason: e.to_string(),
    }
}

/// A numeric table: column names and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names, from the header.
    pub columns: Vec<String>,
    /// Rows of numbers, one per line after the header.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Reads a CSV of numbers; every cell must parse.
    pub fn read(path: &Path) -> Result<Table> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Table::parse(&text, path)
    }

    /// The paper's table in file `name` (as `table7_bond_rate_mohr_coulomb.csv`).
    pub fn paper(name: &str) -> Result<Table> {
        let Some((_, text)) = PAPER.iter().find(|(n, _)| *n == name) else {
            return Err(Error::Input {
                path: name.into(),
                reason: format!(
                    "not one of the paper's tables ({})",
                    PAPER.map(|(n, _)| n).join(", ")
                ),
            });
        };
        Table::parse(text, Path::new(name))
    }

    /// Parses a CSV of numbers; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Table> {
        let mut reader = reader(text);
        let columns = reader
            .headers()
            .map_err(|e| error(path, e, 1))?
            .iter()
            .map(str::to_string)
            .collect();
        let rows = reader
            .records()
            .map(|r| {
                let r = r.map_err(|e| error(path, e, 0))?;
                r.iter()
                    .map(|cell| {
                        cell.parse().map_err(|_| Error::CsvFile {
                            path: path.to_path_buf(),
                            line: line(&r),
                            reason: format!("`{cell}` is not a number"),
                        })
                    })
                    .collect()
            })
            .collect::<Result<_>>()?;
        Ok(Table { columns, rows })
    }

    /// The values of column `name`, or an error naming the file and the columns it has.
    pub fn column(&self, name: &str, path: &Path) -> Result<Vec<f64>> {
        let k = self
            .columns
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| Error::Invalid {
                path: path.to_path_buf(),
                field: name.into(),
                reason: format!("no such column; the table has {}", self.columns.join(", ")),
            })?;
        Ok(self.rows.iter().map(|r| r[k]).collect())
    }
}
