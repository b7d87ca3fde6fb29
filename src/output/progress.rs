//! Terminal progress: one bar per task (a test of a run, or a case of a sweep).

use crate::protocol::Monitor;
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use std::collections::BTreeMap;
use std::sync::Mutex;

/// Terminal progress bars, one per task; hidden when stderr is not a terminal or `--quiet`.
pub struct Bars {
    multi: Option<MultiProgress>,
    bars: Mutex<BTreeMap<String, ProgressBar>>,
}

impl Bars {
    /// Bars drawn on stderr, or none when `quiet`.
    pub fn new(quiet: bool) -> Self {
        Bars {
            multi: (!quiet).then(MultiProgress::new),
            bars: Mutex::new(BTreeMap::new()),
        }
    }

    /// Removes the bars from the terminal.
    pub fn clear(&self) {
        if let Some(m) = &self.multi {
            let _ = m.clear();
        }
    }
}

impl Monitor for Bars {
    fn progress(&self, task: &str, stage: &str, fraction: f64) {
        let Some(multi) = &self.multi else { return };
        let mut bars = self.bars.lock().expect("progress lock is never poisoned");
        let bar = bars.entry(task.to_string()).or_insert_with(|| {
            let b = multi.add(ProgressBar::new(1000));
            b.set_style(
                ProgressStyle::with_template(
                    "{prefix:>16} {msg:<13} [{bar:30}] {percent:>3}% {elapsed_precise}",
                )
                .expect("the template is valid")
                .progress_chars("=> "),
            );
            b.set_prefix(task.to_string());
            b
        });
        bar.set_message(stage.to_string());
        bar.set_position((fraction.clamp(0.0, 1.0) * 1000.0) as u64);
    }
}
