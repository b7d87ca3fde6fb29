//! The paper's value of a quantity for a study's case, looked up in its tables
//! ([`Table::paper`]).

use super::{Quantity, Reference};
use crate::error::Result;
use crate::tables::Table;
use std::path::Path;

/// Equal up to rounding of the printed tables.
fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// The paper's value of `quantity` for the case with swept `values` of `keys`, if a table
/// holds it.
pub fn lookup(
    references: &[Reference],
    keys: &[String],
    values: &[f64],
    quantity: Quantity,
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
        let path = Path::new(r.file);
        let table = Table::paper(r.file)?;
        let wanted = table.column(column, path)?;
        let mut matches = vec![true; table.rows.len()];
        for &(key, col, key_scale) in r.keys {
            // A key the sweep does not vary matches no row of this table.
            let x = value_of(key).unwrap_or(f64::NAN);
            for (m, v) in matches.iter_mut().zip(table.column(col, path)?) {
                *m &= same(v * key_scale, x);
            }
        }
        if let Some(row) = matches.iter().position(|&m| m) {
            return Ok(Some(wanted[row] * scale));
        }
    }
    Ok(None)
}
