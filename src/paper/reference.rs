//! The paper's tables, read from `tests/reference/*.csv` (a header row, then numbers).

use super::{Quantity, Reference};
use crate::error::{Error, Result};
use std::path::Path;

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

    /// Parses a CSV of numbers; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Table> {
        let bad = |line: usize, reason: String| Error::CsvFile {
            path: path.to_path_buf(),
            line,
            reason,
        };
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let columns = reader
            .headers()
            .map_err(|e| bad(1, e.to_string()))?
            .iter()
            .map(str::to_string)
            .collect();
        let rows = reader
            .records()
            .enumerate()
            .map(|(k, r)| {
                let r = r.map_err(|e| bad(k + 2, e.to_string()))?;
                r.iter()
                    .map(|cell| {
                        cell.trim()
                            .parse()
                            .map_err(|_| bad(k + 2, format!("`{cell}` is not a number")))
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

/// Equal up to rounding of the printed tables.
fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// The paper's value of `quantity` for the case with swept `values` of `keys`, if a table
/// holds it; `dir` holds the reference CSVs.
pub fn lookup(
    references: &[Reference],
    keys: &[String],
    values: &[f64],
    quantity: Quantity,
    dir: &Path,
) -> Result<Option<f64>> {
    let value_of = |key: &str| keys.iter().position(|k| k == key).map(|i| values[i]);
    for r in references {
        let applies = r
            .when
            .iter()
            .all(|&(key, v)| value_of(key).is_some_and(|x| same(x, v)));
        let Some(&(_, column, scale)) = r.values.iter().find(|(q, _, _)| *q == quantity) else {
            continue;
        };
        if !applies {
            continue;
        }
        let path = dir.join(r.file);
        let table = Table::read(&path)?;
        let wanted = table.column(column, &path)?;
        let mut matches = vec![true; table.rows.len()];
        for &(key, col, key_scale) in r.keys {
            // A key the sweep does not vary matches no row of this table.
            let x = value_of(key).unwrap_or(f64::NAN);
            for (m, v) in matches.iter_mut().zip(table.column(col, &path)?) {
                *m &= same(v * key_scale, x);
            }
        }
        if let Some(row) = matches.iter().position(|&m| m) {
            return Ok(Some(wanted[row] * scale));
        }
    }
    Ok(None)
}

/// Folder of the reference CSVs in this source tree.
pub fn default_dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/reference"))
}
