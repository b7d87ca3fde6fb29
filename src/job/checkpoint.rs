//! Checkpoints: the bonded specimen and each test's state, in `DIR/checkpoint/`, as
//! [`crate::store`] files (atomic, and read back only by a build of the same source for the
//! same resolved scene), and when a test writes one.

use crate::error::{Error, Result};
use crate::protocol::SpecimenReport;
use crate::world::World;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::{Duration, Instant};

/// The bonded specimen every test of a job starts from.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SpecimenCheckpoint {
    /// The world after bonding.
    pub world: World,
    /// Its genesis and bonding report.
    pub report: SpecimenReport,
}

/// When a test writes a checkpoint: every so many minutes of wall time, every so much
/// axial strain, or both (whichever comes first); never when both are `None`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Every {
    /// Wall-clock interval.
    pub wall: Option<Duration>,
    /// Axial strain interval.
    pub strain: Option<f64>,
}

impl Every {
    /// Adds one `--checkpoint-every` value: `15m` or `15min` (minutes of wall time) or `0.5%`
    /// (axial strain).
    pub fn parse_into(&mut self, text: &str) -> std::result::Result<(), String> {
        let t = text.trim();
        let number = |s: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
                .ok_or_else(|| format!("`{text}`: write minutes as 15m, or strain as 0.5%"))
        };
        if let Some(m) = t.strip_suffix("min").or_else(|| t.strip_suffix('m')) {
            self.wall = Some(Duration::from_secs_f64(60.0 * number(m)?));
        } else if let Some(p) = t.strip_suffix('%') {
            self.strain = Some(number(p)? / 100.0);
        } else {
            return Err(format!("`{text}`: write minutes as 15m, or strain as 0.5%"));
        }
        Ok(())
    }

    /// The cadence of a command line's `--checkpoint-every` values; an error names `path`
    /// (the scene or folder they apply to), the option and what it takes.
    pub fn from_args(values: &[String], path: &Path) -> Result<Every> {
        let mut every = Every::default();
        for v in values {
            every.parse_into(v).map_err(|reason| Error::Invalid {
                path: path.to_path_buf(),
                field: "--checkpoint-every".into(),
                reason,
            })?;
        }
        Ok(every)
    }

    /// Whether any checkpoint is asked for.
    pub fn any(&self) -> bool {
        self.wall.is_some() || self.strain.is_some()
    }

    /// Whether a checkpoint is due, the last one having been at `last` (time, strain).
    pub fn due(&self, last: (Instant, f64), strain: f64) -> bool {
        self.wall.is_some_and(|w| last.0.elapsed() >= w)
            || self.strain.is_some_and(|s| strain - last.1 >= s)
    }
}
