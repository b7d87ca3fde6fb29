//! One test, consolidation then shearing, as a state that can be saved between any two steps
//! and continued bit for bit: everything a step reads is in [`TestState`].

use super::consolidate::Consolidation;
use super::observer::Observer;
use super::shear::Shearing;
use super::{CHECK_EVERY, StopReason, set_boundaries, test_step_params};
use crate::error::{Error, Result};
use crate::params::Params;
use crate::params::TestKind;
use crate::records::Record;
use crate::step::StepPipeline;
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

    /// Steps of the current stage so far.
    fn stage_steps(&self) -> u64 {
        match &self.stage {
            Stage::Consolidation(c) => c.steps,
            Stage::Shearing(s) => s.steps,
        }
    }

    /// Runs the test from its state to the end: every [`CHECK_EVERY`] steps the observer
    /// gets the progress, a checkpoint when it asks for one, and on an interrupt a
    /// checkpoint and an [`Error::Interrupted`].
    pub fn run(mut self, params: &Params, observer: &dyn Observer) -> Result<TestRun> {
        let task = format!("σ3 = {} kPa", to_kpa(self.confining));
        let sp = test_step_params(params, self.world.discs.mean_grain_radius());
        let mut pipeline = StepPipeline::new();
        loop {
            let (world, confining) = (&mut self.world, self.confining);
            match &mut self.stage {
                Stage::Consolidation(c) => {
                    if let Some(stop) = c.step(world, &mut pipeline, &sp, params, confining)? {
                        observer.frame(confining, 0.0, world)?;
                        let done = (stop, c.steps);
                        let shear = Shearing::start(
                            world,
                            confining,
                            self.lateral,
                            done,
                            params,
                            observer,
                        )?;
                        self.stage = Stage::Shearing(shear);
                    }
                }
                Stage::Shearing(s) => {
                    if s.step(world, &mut pipeline, &sp, params, observer)? {
                        let strain = s.meter.axial_strain(world);
                        observer.frame(confining, strain, world)?;
                        observer.progress(&task, "shearing", 1.0);
                        let run = self.finish();
                        observer.checkpoint(&TestCheckpoint::Done(run.clone()))?;
                        return Ok(run);
                    }
                }
            }
            if self.stage_steps().is_multiple_of(CHECK_EVERY) {
                self.observe(&task, params, observer)?;
            }
        }
    }

    /// Reports progress; writes a checkpoint when due; stops on an interrupt.
    fn observe(&self, task: &str, params: &Params, observer: &dyn Observer) -> Result<()> {
        let strain = match &self.stage {
            Stage::Consolidation(c) => {
                observer.progress(task, "consolidation", c.progress(params));
                0.0
            }
            Stage::Shearing(s) => {
                observer.progress(task, "shearing", s.progress(&self.world, params));
                let strain = s.meter.axial_strain(&self.world);
                if observer.frame_due(self.confining, strain) {
                    observer.frame(self.confining, strain, &self.world)?;
                }
                strain
            }
        };
        let interrupted = observer.interrupted();
        if interrupted || observer.checkpoint_due(self.confining, strain) {
            observer.checkpoint(&TestCheckpoint::Running(Box::new(self.clone())))?;
        }
        if interrupted {
            return Err(Error::Interrupted {
                step: self.world.clock.step,
            });
        }
        Ok(())
    }

    /// The result of a test whose shearing has ended.
    fn finish(self) -> TestRun {
        let Stage::Shearing(s) = self.stage else {
            unreachable!("a test finishes in shearing")
        };
        TestRun {
            confining: self.confining,
            records: s.records,
            consolidation: s.consolidation.0,
            steps: [s.consolidation.1, s.steps],
            refreshes: self.world.verlet.refreshes - self.refreshes0,
            dt: self.world.clock.dt,
            ramp: s.ramp,
        }
    }
}
