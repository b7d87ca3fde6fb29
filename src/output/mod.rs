//! Files: curve CSVs written as the run goes, the summary, the resolved scene, the figures.
//! Computes nothing.

pub mod folders;
pub mod plot;
pub mod progress;
pub mod vtk;

use crate::error::{Error, Result};
use crate::records::Record;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Streams records to a CSV file, flushing each row so a failed run keeps what it wrote.
pub struct CurveWriter {
    path: PathBuf,
    writer: csv::Writer<File>,
}

impl CurveWriter {
    /// Creates (truncates) `path`; the header is written with the first record.
    pub fn create(path: &Path) -> Result<Self> {
        let file = File::create(path).map_err(|e| Error::io(path, e))?;
        Ok(CurveWriter {
            path: path.to_path_buf(),
            writer: csv::Writer::from_writer(file),
        })
    }

    /// Appends one record and flushes it.
    pub fn write(&mut self, record: &Record) -> Result<()> {
        let io = |e: std::io::Error| Error::io(&self.path, e);
        self.writer.serialize(record).map_err(|e| io(e.into()))?;
        self.writer.flush().map_err(io)
    }
}

/// Joins per-test curve files, in the order given, into one CSV with a single header.
pub fn join_curves(parts: &[PathBuf], dest: &Path) -> Result<()> {
    let mut out = String::new();
    for part in parts {
        let Ok(text) = std::fs::read_to_string(part) else {
            continue; // a test that failed before its first record
        };
        let mut lines = text.lines();
        let header = lines.next().unwrap_or_default();
        if out.is_empty() && !header.is_empty() {
            out.push_str(header);
            out.push('\n');
        }
        for line in lines {
            out.push_str(line);
            out.push('\n');
        }
    }
    write_text(dest, &out)
}

/// Writes `text` to `path` atomically: into a temporary file beside it, renamed over it, so
/// that a killed run leaves the old file or the new one, never half of one.
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    let io = |e| Error::io(path, e);
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    let mut f = File::create(&tmp).map_err(io)?;
    f.write_all(text.as_bytes()).map_err(io)?;
    drop(f);
    std::fs::rename(&tmp, path).map_err(io)
}

/// Writes `value` as pretty JSON.
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<()> {
    let text = serde_json::to_string_pretty(value).expect("reports always serialise");
    write_text(path, &(text + "\n"))
}

/// The particle files' header: the centre's coordinates, then the radius.
#[cfg(feature = "dim2")]
pub const PARTICLE_HEADER: &str = "x_m,y_m,radius_m";
/// The particle files' header: the centre's coordinates, then the radius.
#[cfg(feature = "dim3")]
pub const PARTICLE_HEADER: &str = "x_m,y_m,z_m,radius_m";

/// Writes the grains as [`PARTICLE_HEADER`] rows, loadable with `Particles: FromCsv`.
pub fn write_particles(path: &Path, discs: &[crate::world::discs::Disc]) -> Result<()> {
    let mut out = format!("{PARTICLE_HEADER}\n");
    for d in discs {
        for x in d.pos.iter() {
            out.push_str(&format!("{x:e},"));
        }
        out.push_str(&format!("{:e}\n", d.radius));
    }
    write_text(path, &out)
}
