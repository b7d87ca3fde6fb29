//! Why a stage ended.

use serde::{Deserialize, Serialize};

/// The reason a stage stopped; every report carries one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum StopReason {
    /// The unbalanced-force ratio (and, in consolidation, the stress error) fell under
    /// tolerance.
    Equilibrium {
        /// Unbalanced-force ratio reached.
        ratio: f64,
    },
    /// The step limit was reached before equilibrium; the run goes on from there.
    MaxSteps(u64),
    /// The stage does not apply to this test.
    Skipped,
}
