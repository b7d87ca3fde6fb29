//! `evaluations.csv`: every simulation of a calibration, appended as it finishes, and read
//! back as the cache of a calibration run again (a point already there is not simulated).

use crate::error::{Error, Result};
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// One simulation of a calibration: a point of the parameters at one seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The parameters' values, in the calibration's order.
    pub values: Vec<f64>,
    /// The scene's seed.
    pub seed: u64,
    /// Its misfit (docs/calibration.md; [`super::misfit::FAILED`] for a failed run).
    pub misfit: f64,
    /// Strength at each lab confining pressure \[kPa\] (`None` for a failed run).
    pub strength_kpa: Vec<Option<f64>>,
    /// Wall-clock time \[s\].
    pub wall_seconds: f64,
    /// The error of a failed run, or `None`.
    pub error: Option<String>,
}

/// A point and seed as an exact key.
pub type Key = (Vec<u64>, u64);

impl Evaluation {
    /// The evaluation of a simulation that stopped with `error`, at `pressures` lab
    /// pressures: scored [`super::misfit::FAILED`], no strengths.
    pub fn failed(
        values: &[f64],
        seed: u64,
        pressures: usize,
        wall_seconds: f64,
        error: String,
    ) -> Self {
        Evaluation {
            values: values.to_vec(),
            seed,
            misfit: super::misfit::FAILED,
            strength_kpa: vec![None; pressures],
            wall_seconds,
            error: Some(error),
        }
    }

    /// The point and seed as an exact key (the bits of every value).
    pub fn key(&self) -> Key {
        key(&self.values, self.seed)
    }
}

/// The exact key of `values` at `seed`.
pub fn key(values: &[f64], seed: u64) -> Key {
    (values.iter().map(|v| v.to_bits()).collect(), seed)
}

/// The file, its header, and the evaluations it holds.
pub struct Log {
    path: PathBuf,
    file: Mutex<std::fs::File>,
    /// Every evaluation, in file order.
    pub rows: Mutex<Vec<Evaluation>>,
    index: Mutex<HashMap<Key, usize>>,
}

/// The header of `evaluations.csv` for parameters `keys` and lab pressures `confining`.
fn header(keys: &[String], confining: &[f64]) -> String {
    let mut cols: Vec<String> = keys.to_vec();
    cols.extend(["seed".into(), "misfit".into()]);
    cols.extend(confining.iter().map(|s| format!("strength_{s}kpa")));
    cols.extend(["wall_seconds".into(), "status".into(), "error".into()]);
    cols.join(",")
}

impl Log {
    /// Opens `path` for appending, reading what it holds; a file written for other parameters
    /// or pressures is refused.
    pub fn open(path: &Path, keys: &[String], confining: &[f64]) -> Result<Log> {
        let head = header(keys, confining);
        let rows = if path.exists() {
            drop_cut_line(path)?;
            read(path, &head, keys.len(), confining.len())?
        } else {
            crate::output::write_text(path, &format!("{head}\n"))?;
            Vec::new()
        };
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|e| Error::io(path, e))?;
        let index = rows.iter().enumerate().map(|(k, r)| (r.key(), k)).collect();
        Ok(Log {
            path: path.to_path_buf(),
            file: Mutex::new(file),
            rows: Mutex::new(rows),
            index: Mutex::new(index),
        })
    }

    /// The evaluation of `key`, if the file holds it.
    pub fn get(&self, key: &Key) -> Option<Evaluation> {
        let index = self.index.lock().unwrap_or_else(|e| e.into_inner());
        let rows = self.rows.lock().unwrap_or_else(|e| e.into_inner());
        index.get(key).map(|&k| rows[k].clone())
    }

    /// Appends `e` as one whole line, flushed at once (a killed calibration keeps it).
    pub fn push(&self, e: Evaluation) -> Result<()> {
        let mut fields: Vec<String> = e.values.iter().map(|v| v.to_string()).collect();
        fields.push(e.seed.to_string());
        fields.push(e.misfit.to_string());
        fields.extend(
            e.strength_kpa
                .iter()
                .map(|s| s.map_or(String::new(), |s| s.to_string())),
        );
        fields.push(format!("{:.3}", e.wall_seconds));
        fields.push(if e.error.is_some() { "failed" } else { "ok" }.into());
        // The error is quoted, its own quotes doubled, its line breaks flattened (RFC 4180).
        let error = e.error.as_deref().unwrap_or("").replace(['\n', '\r'], " ");
        fields.push(format!("\"{}\"", error.replace('"', "\"\"")));
        let line = fields.join(",") + "\n";
        {
            let mut file = self.file.lock().unwrap_or_else(|e| e.into_inner());
            file.write_all(line.as_bytes())
                .and_then(|_| file.flush())
                .map_err(|err| Error::io(&self.path, err))?;
        }
        let mut rows = self.rows.lock().unwrap_or_else(|e| e.into_inner());
        let mut index = self.index.lock().unwrap_or_else(|e| e.into_inner());
        index.insert(e.key(), rows.len());
        rows.push(e);
        Ok(())
    }

    /// Every evaluation so far, in file order.
    pub fn all(&self) -> Vec<Evaluation> {
        self.rows.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}

/// Cuts a last line that a killed calibration left unfinished, so that the next row
/// starts on a line of its own.
fn drop_cut_line(path: &Path) -> Result<()> {
    let text = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    if text.last().is_some_and(|&b| b != b'\n') {
        let keep = text.iter().rposition(|&b| b == b'\n').map_or(0, |k| k + 1);
        let file = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| Error::io(path, e))?;
        file.set_len(keep as u64).map_err(|e| Error::io(path, e))?;
    }
    Ok(())
}

/// Reads the rows of an existing `evaluations.csv` with the header `head`.
fn read(path: &Path, head: &str, params: usize, pressures: usize) -> Result<Vec<Evaluation>> {
    let bad = |line: usize, reason: String| Error::CsvFile {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let text = crate::scene::read_text(path, 1 << 30)?;
    let first = text.lines().next().unwrap_or("");
    if first != head {
        return Err(bad(
            1,
            format!(
                "written for other parameters or pressures (header `{first}`, this calibration's `{head}`): use another --out, or --force to start again"
            ),
        ));
    }
    let mut reader = crate::tables::reader(&text);
    let mut rows = Vec::new();
    for row in reader.records() {
        // A line cut short by a kill is not a result: it is run again.
        let Ok(row) = row else { continue };
        let line = crate::tables::line(&row);
        let num = |k: usize| -> Result<f64> {
            row.get(k)
                .and_then(|f| f.parse::<f64>().ok())
                .ok_or_else(|| bad(line, format!("column {}: not a number", k + 1)))
        };
        let values = (0..params).map(num).collect::<Result<Vec<_>>>()?;
        let seed = row
            .get(params)
            .and_then(|f| f.parse::<u64>().ok())
            .ok_or_else(|| bad(line, format!("column {}: not a seed", params + 1)))?;
        let misfit = num(params + 1)?;
        let strength_kpa = (0..pressures)
            .map(|k| row.get(params + 2 + k).and_then(|f| f.parse().ok()))
            .collect();
        let wall_seconds = num(params + 2 + pressures)?;
        let failed = row.get(params + 3 + pressures) == Some("failed");
        let error = failed.then(|| row.get(params + 4 + pressures).unwrap_or("").to_string());
        rows.push(Evaluation {
            values,
            seed,
            misfit,
            strength_kpa,
            wall_seconds,
            error,
        });
    }
    Ok(rows)
}
