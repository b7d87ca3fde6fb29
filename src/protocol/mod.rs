//! The test stages (SPEC §4): generate → bond → membrane → consolidate → shear. Each is a
//! [`Stage`] that [`executor::run`] steps, checks every [`CHECK_EVERY`] steps and can
//! checkpoint between any two steps: genesis (or an imported packing's relaxation) in
//! [`packing`], a test's consolidation and shearing in [`test`](mod@test). Each stage ends with a
//! [`StopReason`].

pub mod boundaries;
pub mod consolidate;
pub mod executor;
pub mod genesis;
pub mod observer;
pub mod packing;
pub mod packings;
pub mod preparation;
pub mod settings;
pub mod shear;
pub mod stop;
pub mod test;

pub use executor::{CHECK_EVERY, Stage};
pub use observer::{Monitor, Observer, Task};
pub use packing::SpecimenState;
pub use packings::Packings;
pub use preparation::{SpecimenReport, prepare, prepare_shared};
pub use settings::{step_params, test_step_params};
pub use shear::ramp_time;
pub use stop::StopReason;
pub use test::{TestCheckpoint, TestRun, TestState, run_test};
