//! One test, consolidation then shearing, as a state that can be saved between any two steps
//! and continued bit for bit: everything a step reads is in [`TestState`].

use super::boundaries::set_boundaries;
use super::consolidate::Consolidation;
use super::executor::{self, Flow, Progress, Stage as Staged};
use super::observer::{Observer, Saved, Task};
use super::settings::test_step_params;
use super::shear::Shearing;
use super::stop::StopReason;
use crate::error::Result;
use crate::params::{Params, TestKind};
use crate::records::Record;
use crate::step::{StepParams, StepPipeline};
use crate::units::to_kpa;
use crate::world::{LateralDrive, World};
use serde::{Deserialize, Serialize};

/// One biaxial (or oedometer) test's outcome, before analysis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TestRun {
    /// Confining pressure \[Pa\].
    pub confining: f64,
    /// Records of the shearing stage.
    pub records: Vec<Record>,
    /// Why consolidation stopped.
    pub consolidation: StopReason,
    /// Steps of consolidation and of shearing.
    pub steps: [u64; 2],
    /// Neighbour refreshes over the test.
    pub refreshes: u64,
    /// Time step of the shear stage \[s\].
    pub dt: f64,
    /// Duration of the platens' ramp-up \[s\].
    pub ramp: f64,
}

/// The stage a test is in, with its own state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Stage {
    /// Consolidating to σ3.
    Consolidation(Consolidation),
    /// Shearing.
    Shearing(Shearing),
}

/// A test in progress: its world, its boundary and its stage.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TestState {
    /// Confining pressure \[Pa\].
    pub confining: f64,
    /// The world of this test.
    pub world: World,
    /// The lateral boundary's drive during the test.
    pub lateral: LateralDrive,
    /// Neighbour refreshes of the world when the test started.
    pub refreshes0: u64,
    /// The current stage.
    pub stage: Stage,
}

/// What a test's checkpoint holds: its state while it runs, its result once done.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum TestCheckpoint {
    /// The test, between two steps.
    Running(Box<TestState>),
    /// The test's result.
    Done(TestRun),
}

impl TestCheckpoint {
    /// Confining pressure of the test \[Pa\].
    pub fn confining(&self) -> f64 {
        match self {
            TestCheckpoint::Running(s) => s.confining,
            TestCheckpoint::Done(r) => r.confining,
        }
    }
}

impl TestState {
    /// A test at `confining` \[Pa\] on a copy of the bonded specimen: boundaries on, ready to
    /// consolidate (the oedometer starts shearing from the generated state).
    pub fn start(
        mut world: World,
        confining: f64,
        params: &Params,
        observer: &dyn Observer,
    ) -> Result<Self> {
        let refreshes0 = world.verlet.refreshes;
        let lateral = set_boundaries(&mut world, confining, params);
        let stage = match params.protocol.test {
            TestKind::Oedometer => Stage::Shearing(Shearing::start(
                &mut world,
                confining,
                lateral,
                (StopReason::Skipped, 0),
                params,
                observer,
            )?),
            TestKind::Biaxial => {
                Stage::Consolidation(Consolidation::start(&mut world, confining, lateral))
            }
        };
        observer.frame(confining, 0.0, &world)?;
        Ok(TestState {
            confining,
            world,
            lateral,
            refreshes0,
            stage,
        })
    }

    /// Runs the test from its state to the end, under the executor; its result then goes
    /// to the observer as the test's last checkpoint.
    pub fn run(self, params: &Params, observer: &dyn Observer) -> Result<TestRun> {
        let task = Task::Test(self.confining);
        let mut testing = Testing {
            sp: test_step_params(params, self.world.discs.mean_grain_radius()),
            state: self,
            params,
        };
        let run = executor::run(&mut testing, task, observer)?;
        let done = TestCheckpoint::Done(run.clone());
        let saved = Saved {
            state: &done,
            strain: run.records.last().map_or(0.0, |r| r.axial_strain),
            finished: true,
        };
        observer.checkpoint(task, &saved)?;
        Ok(run)
    }

    /// The result of a test whose shearing has ended.
    fn finish(&mut self) -> TestRun {
        let Stage::Shearing(s) = &mut self.stage else {
            unreachable!("a test finishes in shearing")
        };
        TestRun {
            confining: self.confining,
            records: std::mem::take(&mut s.records),
            consolidation: s.consolidation.0,
            steps: [s.consolidation.1, s.steps],
            refreshes: self.world.verlet.refreshes - self.refreshes0,
            dt: self.world.clock.dt,
            ramp: s.ramp,
        }
    }
}

/// Runs one test on a copy of the bonded specimen: consolidation to `confining` \[Pa\], then
/// shearing to the final strain, with `observer` told of each record.
pub fn run_test(
    world: World,
    confining: f64,
    params: &Params,
    observer: &dyn Observer,
) -> Result<TestRun> {
    TestState::start(world, confining, params, observer)?.run(params, observer)
}

/// A test run under its parameters: the executor's [`Staged`] of consolidation, then shearing.
struct Testing<'a> {
    state: TestState,
    params: &'a Params,
    sp: StepParams,
}

impl Staged for Testing<'_> {
    type Output = TestRun;

    fn step(
        &mut self,
        pipeline: &mut StepPipeline,
        observer: &dyn Observer,
    ) -> Result<Flow<TestRun>> {
        let (params, sp) = (self.params, &self.sp);
        let s = &mut self.state;
        let (world, confining) = (&mut s.world, s.confining);
        match &mut s.stage {
            Stage::Consolidation(c) => {
                if let Some(stop) = c.step(world, pipeline, sp, params, confining)? {
                    observer.frame(confining, 0.0, world)?;
                    let done = (stop, c.steps);
                    let shear =
                        Shearing::start(world, confining, s.lateral, done, params, observer)?;
                    s.stage = Stage::Shearing(shear);
                }
            }
            Stage::Shearing(sh) => {
                if sh.step(world, pipeline, sp, params, observer)? {
                    let strain = sh.meter.axial_strain(world);
                    observer.frame(confining, strain, world)?;
                    observer.progress(&label(confining), "shearing", 1.0);
                    return Ok(Flow::Done(s.finish()));
                }
            }
        }
        Ok(Flow::Continue)
    }

    fn steps(&self) -> u64 {
        match &self.state.stage {
            Stage::Consolidation(c) => c.steps,
            Stage::Shearing(s) => s.steps,
        }
    }

    fn progress(&self) -> Progress {
        let (s, params) = (&self.state, self.params);
        let (stage, fraction) = match &s.stage {
            Stage::Consolidation(c) => ("consolidation", c.progress(params)),
            Stage::Shearing(sh) => ("shearing", sh.progress(&s.world, params)),
        };
        Progress {
            task: label(s.confining),
            stage,
            fraction,
        }
    }

    fn strain(&self) -> Option<f64> {
        match &self.state.stage {
            Stage::Consolidation(_) => None,
            Stage::Shearing(s) => Some(s.meter.axial_strain(&self.state.world)),
        }
    }

    fn world(&self) -> &World {
        &self.state.world
    }

    fn checkpoint(&self) -> impl Serialize {
        TestCheckpoint::Running(Box::new(self.state.clone()))
    }
}

/// The progress bar's name of the test at `confining` \[Pa\].
fn label(confining: f64) -> String {
    format!("σ3 = {} kPa", to_kpa(confining))
}
