//! Material genesis (SPEC §1): frictional radius expansion to a small isotropic stress `p0`,
//! then friction reduction under a radius servo until the porosity reaches its target, with
//! the floaters grown back into the network.
//!
//! In a fixed box the porosity follows from the radius multiplier alone, so holding `p0`
//! while the friction falls lets the grains rearrange into a denser packing at the same
//! stress: the friction that reaches the target porosity is found by lowering it in steps
//! (Chareyre's REFD method), from a saved state whenever a step overshoots.

use super::executor::{CHECK_EVERY, Flow, Progress, Stage, force_floor};
use super::observer::Observer;
use super::settings;
use super::stop::StopReason;
use crate::error::{Error, Result};
use crate::math::{self, DIM};
use crate::params::{ContactLaw, GenerationParams, Params};
use crate::specimen::GROWTH_START;
use crate::step::law::{self, pairing, pairing::PairKinds};
use crate::step::{StepParams, StepPipeline};
use crate::units::to_kpa;
use crate::world::World;
use crate::world::discs::Disc;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Radius growth from [`GROWTH_START`] to full size takes at least this many critical time
/// steps, whatever the safety factor: a faster growth pushes discs together faster than they
/// can part.
pub const GROWTH_CRITICAL_STEPS: f64 = 3200.0;

/// Specimens up to this many mean diameters across grow at the rate of
/// [`GROWTH_CRITICAL_STEPS`]; larger ones proportionally slower, since the grains must move
/// proportionally further to make room (the paper's specimen is 116 across).
pub const GROWTH_DIAMETERS_ACROSS: f64 = 120.0;

/// Fraction of the stress error the radius servo corrects over one check interval: the
/// overlaps answer a radius change at once, the grains' rearrangement over many steps.
const SERVO_GAIN: f64 = 0.5;

/// Largest boost of the servo gain.
const MAX_BOOST: f64 = 1.0e6;

/// A friction step that overshoots the target porosity is retried from the state saved
/// before it, at most this many times over the whole genesis.
const MAX_REFINEMENTS: u32 = 8;

/// Floater growth rounds at most, each followed by a new equilibrium.
const MAX_FLOATER_ROUNDS: u32 = 20;

/// A grown floater overlaps its nearest neighbour by this fraction of its radius, so that
/// it touches it once the servo has settled.
const FLOATER_OVERLAP: f64 = 0.01;

/// A floater grows only to a neighbour within this fraction of the mean radius (or the
/// Verlet skin, if smaller): a fixed reach, so that genesis does not depend on the skin.
const FLOATER_REACH: f64 = 0.1;

/// Steps of radius growth at a time-step safety factor, for a specimen `across` mean
/// diameters along its longer side.
pub fn growth_steps(dt_safety: f64, across: f64) -> u64 {
    let size = (across / GROWTH_DIAMETERS_ACROSS).max(1.0);
    (GROWTH_CRITICAL_STEPS * size / dt_safety).ceil() as u64
}

/// One equilibrium of genesis at a grain friction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrictionStage {
    /// Grain friction μ_g of the stage.
    pub friction: f64,
    /// Porosity at its equilibrium.
    pub porosity: f64,
    /// Mean stress at its equilibrium \[kPa\].
    pub stress_kpa: f64,
    /// Floater fraction at its equilibrium.
    pub floater_fraction: f64,
    /// Steps it took.
    pub steps: u64,
    /// Whether the specimen went on from it (`false`: it overshot the target porosity and
    /// genesis went back to the stage before).
    pub kept: bool,
}

/// What genesis produced (SPEC §1's report).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GenesisReport {
    /// Target porosity.
    pub target_porosity: f64,
    /// Porosity reached.
    pub porosity: f64,
    /// Grain friction μ_g at the end.
    pub friction: f64,
    /// Mean stress at the end \[kPa\] (Love's formula over the contacts).
    pub stress_kpa: f64,
    /// Mechanical coordination: force-carrying contacts per grain, floaters excluded.
    pub mechanical_coordination: f64,
    /// Fraction of grains with fewer than 2 force-carrying contacts.
    pub floater_fraction: f64,
    /// Floater growth rounds over the whole genesis.
    pub floater_rounds: u32,
    /// Every equilibrium, in order.
    pub stages: Vec<FrictionStage>,
    /// Steps of genesis.
    pub steps: u64,
    /// Wall time of genesis \[s\] (since its resume, for a resumed one).
    pub seconds: f64,
    /// How the last equilibrium ended.
    pub stop: StopReason,
}

/// The radius servo: every grain's radius is its shape radius times one multiplier. The
/// multiplier first grows at the growth rate until the mean stress reaches `p0` (or full
/// size); from then on it drives the mean stress to `p0`.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct RadiusServo {
    shape: Vec<f64>,
    scale: f64,
    rate: f64,
    max_rate: f64,
    target: f64,
    growing: bool,
    /// Gain multiplier: doubles while the stress error keeps its sign, resets when it flips.
    boost: f64,
    last_error: f64,
    /// The refresh count whose records [`RadiusServo::restamp`] last remade, if any.
    stamped: Option<u64>,
}

impl RadiusServo {
    /// Moves the multiplier by a step of growth or of the servo, and sets the radii.
    fn step(&mut self, world: &mut World) {
        self.scale += if self.growing {
            self.max_rate
        } else {
            self.rate
        };
        self.apply(world);
    }

    /// Sets every grain's radius, counting the growth against the Verlet skin.
    fn apply(&self, world: &mut World) {
        for (d, &r) in world.discs.discs.iter_mut().zip(&self.shape) {
            d.radius = r * self.scale;
        }
        let v = &mut world.verlet;
        if v.radius_ref.len() == world.discs.len() {
            v.max_growth = world
                .discs
                .discs
                .iter()
                .zip(&v.radius_ref)
                .map(|(d, &r0)| d.radius - r0)
                .fold(0.0, f64::max);
        }
    }

    /// Remakes every contact record's properties from the shape radii, history kept, once
    /// after each neighbour refresh. A refresh makes its new records from the radii of its
    /// step, and which step that is depends on the skin; the shape radii do not change with
    /// the multiplier (nor the masses, until genesis ends), so the records are then the same
    /// bits whatever the skin. A new record is not yet touching (the skin lets a pair in
    /// before it touches), so remaking it a step after its refresh changes no force.
    fn restamp(&mut self, world: &mut World, law: &ContactLaw, kinds: &PairKinds) {
        if self.stamped != Some(world.verlet.refreshes) {
            pairing::rebuild(world, law, kinds, &self.shape);
            self.stamped = Some(world.verlet.refreshes);
        }
    }

    /// Sets the rate for the next check interval: a fraction [`SERVO_GAIN`] of the change
    /// that would bring the mean stress to `p0` if the packing answered elastically, times
    /// the boost, capped at the growth rate. A loose packing answers far more softly than
    /// its contacts' stiffness says (it rearranges); the boost finds how softly.
    fn update(&mut self, world: &World) {
        let (stress, stiffness) = stress_and_stiffness(world);
        let error = self.target - stress;
        self.growing &= error > 0.0 && self.scale < 1.0;
        if self.growing {
            return;
        }
        self.boost = if error * self.last_error > 0.0 {
            (2.0 * self.boost).min(MAX_BOOST)
        } else {
            1.0
        };
        self.last_error = error;
        let wanted = if stiffness > 0.0 {
            self.boost * SERVO_GAIN * self.scale * error / (stiffness * CHECK_EVERY as f64)
        } else {
            self.max_rate
        };
        self.rate = wanted.clamp(-self.max_rate, self.max_rate);
    }
}

/// Mean stress `p = Σ F_n l / 2A` (Love's formula; `l` the branch length, the centre distance
/// between grains, the radius at a wall) and its stiffness against the radius multiplier,
/// `s dp/ds = Σ k_n l² / 2A` (`k_n` the contact's normal [`law::stiffness`]), over the
/// force-carrying contacts [Pa].
fn stress_and_stiffness(world: &World) -> (f64, f64) {
    let discs = &world.discs.discs;
    let (mut stress, mut stiffness) = (0.0, 0.0);
    for (p, c) in world.contacts.iter().filter(|(_, c)| c.force_n > 0.0) {
        let (a, b) = (&discs[p.i.index()], &discs[p.j.index()]);
        let l = (b.pos - a.pos).norm();
        stress += c.force_n * l;
        stiffness += law::stiffness(c).normal * (a.radius + b.radius).powi(2);
    }
    for (p, c) in world.wall_contacts.iter().filter(|(_, c)| c.force_n > 0.0) {
        let r = discs[p.j.index()].radius;
        stress += c.force_n * r;
        stiffness += law::stiffness(c).normal * r * r;
    }
    // Love's `2A` in 2D, `3V` in 3D.
    let volume = DIM as f64 * world.enclosed_volume();
    (stress / volume, stiffness / volume)
}

/// Mean stress of the contact network \[Pa\]: Love's formula `p = Σ F_n l / 2A` over the
/// force-carrying contacts (`l` the branch length, `A` the enclosed area).
pub fn mean_stress(world: &World) -> f64 {
    stress_and_stiffness(world).0
}

/// Contacts of each grain that carry force or a bond, walls included.
pub fn contacts_per_grain(world: &World) -> Vec<u32> {
    let mut n = vec![0u32; world.discs.grains];
    for (p, _) in world
        .contacts
        .iter()
        .filter(|(_, c)| c.force_n > 0.0 || c.is_bonded())
    {
        for k in [p.i.index(), p.j.index()] {
            if let Some(x) = n.get_mut(k) {
                *x += 1;
            }
        }
    }
    for (p, _) in world.wall_contacts.iter().filter(|(_, c)| c.force_n > 0.0) {
        n[p.j.index()] += 1;
    }
    n
}

/// Fraction of grains with fewer than 2 force-carrying contacts.
pub fn floater_fraction(world: &World) -> f64 {
    let n = contacts_per_grain(world);
    n.iter().filter(|&&k| k < 2).count() as f64 / n.len().max(1) as f64
}

/// Mechanical coordination `(2C − N₁) / (N − N₀ − N₁)`: contacts per grain with the grains
/// of no or one contact left out, and their single contacts with them.
pub fn mechanical_coordination(world: &World) -> f64 {
    let n = contacts_per_grain(world);
    let ends: u32 = n.iter().sum();
    let (n0, n1) = (
        n.iter().filter(|&&k| k == 0).count(),
        n.iter().filter(|&&k| k == 1).count(),
    );
    let carrying = n.len() - n0 - n1;
    if carrying == 0 {
        0.0
    } else {
        (ends as f64 - n1 as f64) / carrying as f64
    }
}

/// The state genesis can go back to: before a friction step that may overshoot, and before a
/// floater round.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct RestorePoint {
    world: World,
    shape: Vec<f64>,
    scale: f64,
}

/// Floater elimination at the end of genesis, once the porosity is in its band.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Floaters {
    /// Rounds kept.
    rounds: u32,
    /// How the friction stage that reached the band ended.
    friction_stop: StopReason,
    /// How the last round kept ended.
    stop: StopReason,
    /// The state before the round under way, to go back to if it leaves the band.
    before: Option<RestorePoint>,
}

/// A genesis in progress, between two steps: the grains at their current radii, the radius
/// servo, the friction search and every equilibrium so far. Everything a step reads is here,
/// so that a checkpoint of it continues bit for bit.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Genesis {
    world: World,
    servo: RadiusServo,
    search: FrictionSearch,
    /// Grain friction μ_g of the equilibrium under way.
    friction: f64,
    /// Mean of the target radii: it sets the Verlet skin throughout.
    mean_radius: f64,
    /// The floor of the unbalanced-force ratio of the equilibrium under way (from the radii
    /// at its start).
    floor: f64,
    /// Steps of the equilibrium under way, and of the whole genesis.
    equilibrium_steps: u64,
    steps: u64,
    /// Friction steps retried from a restore point.
    refinements: u32,
    /// Every friction equilibrium so far.
    stages: Vec<FrictionStage>,
    /// The state before the last friction step, to go back to on an overshoot.
    restore: Option<RestorePoint>,
    /// Floater elimination, once under way.
    floaters: Option<Floaters>,
}

impl Genesis {
    /// Genesis of `world`, which holds the grains at [`GROWTH_START`] of `target_radii` in
    /// their rigid, frictionless box, at the start friction.
    pub fn new(mut world: World, target_radii: Vec<f64>, params: &Params) -> Self {
        let g = &params.generation;
        let mean_radius = target_radii.iter().sum::<f64>() / target_radii.len().max(1) as f64;
        let across = params.specimen.size().max() / (2.0 * mean_radius);
        let growth = growth_steps(params.numerics.dt_safety, across);
        let kinds = step_params(params, mean_radius, g.friction_start).kinds;
        pairing::set_friction(&mut world, &kinds);
        let mut genesis = Genesis {
            world,
            servo: RadiusServo {
                shape: target_radii,
                scale: GROWTH_START,
                rate: 0.0,
                max_rate: (1.0 - GROWTH_START) / growth as f64,
                target: g.stress,
                growing: true,
                boost: 1.0,
                last_error: 0.0,
                stamped: None,
            },
            search: FrictionSearch::new(params.material.porosity, g),
            friction: g.friction_start,
            mean_radius,
            floor: 0.0,
            equilibrium_steps: 0,
            steps: 0,
            refinements: 0,
            stages: Vec::new(),
            restore: None,
            floaters: None,
        };
        genesis.begin_equilibrium();
        genesis
    }

    /// Steps of genesis so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The packed world, once genesis is done.
    pub fn into_world(self) -> World {
        self.world
    }

    /// Starts an equilibrium at the current friction, radii and masses.
    fn begin_equilibrium(&mut self) {
        self.equilibrium_steps = 0;
        self.floor = force_floor(&self.world);
    }

    /// The state to go back to if the next step overshoots.
    fn save(&self) -> RestorePoint {
        RestorePoint {
            world: self.world.clone(),
            shape: self.servo.shape.clone(),
            scale: self.servo.scale,
        }
    }
}

/// The step settings of genesis at grain friction `friction`: the plain law (rolling
/// resistance is the test's, as its friction is, so that the cases of a sub-model study
/// shear one packing) and the skin of the target radii.
fn step_params(params: &Params, mean_radius: f64, friction: f64) -> StepParams {
    let mut sp = settings::step_params(params, mean_radius);
    sp.law.rolling = None;
    sp.kinds.grain_friction = friction;
    sp.rotation = !params.generation.fixed_rotation;
    sp
}

/// A genesis run under its parameters: the [`Stage`] of the specimen's genesis. Each step is
/// one step of the equilibrium under way; the end of one decides the next: a lower friction,
/// a retry from the restore point, a floater round, or the end.
pub struct Packer<'a> {
    /// The genesis.
    pub state: Genesis,
    params: &'a Params,
    sp: StepParams,
    started: Instant,
}

impl<'a> Packer<'a> {
    /// Runs `state` under `params`.
    pub fn new(state: Genesis, params: &'a Params) -> Self {
        let sp = step_params(params, state.mean_radius, state.friction);
        Packer {
            state,
            params,
            sp,
            started: Instant::now(),
        }
    }

    /// Sets the grain friction of every existing contact and of the pairs still to come.
    fn set_friction(&mut self, mu: f64) {
        self.state.friction = mu;
        self.sp.kinds.grain_friction = mu;
        pairing::set_friction(&mut self.state.world, &self.sp.kinds);
    }

    /// Goes back to `point`, with a fresh pipeline for the world it restores.
    fn restore(&mut self, point: &RestorePoint, pipeline: &mut StepPipeline) {
        let s = &mut self.state;
        s.world = point.world.clone();
        s.servo.shape.clone_from(&point.shape);
        s.servo.scale = point.scale;
        s.servo.stamped = None;
        *pipeline = StepPipeline::new();
    }

    /// Why the equilibrium under way has ended, if it has: `p0` and the unbalanced-force
    /// ratio within tolerance at a check (the radii grown), or the stage's step limit.
    fn ended(&self) -> Option<StopReason> {
        let (g, s) = (&self.params.generation, &self.state);
        let k = s.equilibrium_steps;
        if k.is_multiple_of(CHECK_EVERY) {
            let error = (mean_stress(&s.world) - g.stress).abs() / g.stress;
            let ratio = s.world.unbalanced_ratio(s.floor);
            if !s.servo.growing && error < g.stress_tolerance && ratio < g.equilibrium_ratio {
                return Some(StopReason::Equilibrium { ratio });
            }
        }
        let max = self.params.protocol.max_stage_steps;
        (k >= max).then_some(StopReason::MaxSteps(max))
    }

    /// After an equilibrium that ended with `stop`: too dense goes back to the restore point
    /// and a friction between; in the band, floater elimination; too loose, a lower friction.
    fn next(
        &mut self,
        stop: StopReason,
        pipeline: &mut StepPipeline,
    ) -> Result<Flow<GenesisReport>> {
        let (params, s) = (self.params, &self.state);
        let g = &params.generation;
        let target = params.material.porosity;
        let stage = FrictionStage {
            friction: s.friction,
            porosity: s.world.porosity(),
            stress_kpa: to_kpa(mean_stress(&s.world)),
            floater_fraction: floater_fraction(&s.world),
            steps: s.equilibrium_steps,
            kept: true,
        };
        let (mu, porosity) = (s.friction, stage.porosity);
        if let Some(f) = &s.floaters {
            // A floater round that the servo compacted out of the band is undone, and ends
            // the elimination.
            if porosity < target - g.porosity_tolerance {
                let before = f
                    .before
                    .clone()
                    .expect("a round under way has its restore point");
                self.restore(&before, pipeline);
                return Ok(self.finish());
            }
            let f = self
                .state
                .floaters
                .as_mut()
                .expect("floaters are under way");
            (f.rounds, f.stop) = (f.rounds + 1, stop);
            return Ok(self.floater_round());
        }
        self.state.stages.push(stage);
        if porosity < target - g.porosity_tolerance {
            // Too dense: at the start friction the target is out of reach; later, go back.
            let s = &mut self.state;
            let Some(point) = s
                .restore
                .clone()
                .filter(|_| s.refinements < MAX_REFINEMENTS)
            else {
                return Err(too_loose(g, target, &s.stages));
            };
            s.stages.last_mut().expect("a stage was pushed").kept = false;
            self.restore(&point, pipeline);
            let s = &mut self.state;
            s.refinements += 1;
            s.search.dense = Some((mu, porosity));
            let next = s.search.next();
            self.set_friction(next);
            self.state.begin_equilibrium();
            return Ok(Flow::Continue);
        }
        if porosity <= target + g.porosity_tolerance {
            self.state.floaters = Some(Floaters {
                rounds: 0,
                friction_stop: stop,
                stop: StopReason::Skipped,
                before: None,
            });
            return Ok(self.floater_round());
        }
        if mu == 0.0 {
            #[cfg(feature = "dim2")]
            let raise = "raise material.porosity_2d (or the dry density's 2D porosity)";
            #[cfg(feature = "dim3")]
            let raise = "lower material.dry_density_g_cm3 (its n3d is the target)";
            return Err(Error::Generation(format!(
                "the target porosity {target:.4} is denser than this size distribution packs \
                 without friction ({porosity:.4} at {:.1} kPa); {raise} or widen material.psd",
                to_kpa(g.stress)
            )));
        }
        let point = self.state.save();
        let s = &mut self.state;
        s.restore = Some(point);
        s.search.keep(mu, porosity);
        let next = s.search.next();
        self.set_friction(next);
        self.state.begin_equilibrium();
        Ok(Flow::Continue)
    }

    /// Starts a floater round ([`grow_floaters`], then a new equilibrium) while the floaters
    /// exceed the limit and the porosity has room above the tolerance band's low end; ends
    /// genesis otherwise.
    fn floater_round(&mut self) -> Flow<GenesisReport> {
        let params = self.params;
        let g = &params.generation;
        let low = params.material.porosity - g.porosity_tolerance;
        let s = &mut self.state;
        let rounds = s.floaters.as_ref().map_or(0, |f| f.rounds);
        if rounds >= MAX_FLOATER_ROUNDS || floater_fraction(&s.world) <= g.floater_limit {
            return self.finish();
        }
        let before = s.save();
        // Half the room: the servo compacts the packing again after the growth.
        let budget = 0.5 * (s.world.porosity() - low) * s.world.enclosed_volume();
        let grown = grow_floaters(
            &mut s.world,
            &mut s.servo,
            &params.law,
            &self.sp.kinds,
            self.sp.skin,
            budget,
        );
        if grown == 0 {
            return self.finish();
        }
        if let Some(f) = &mut s.floaters {
            f.before = Some(before);
        }
        s.begin_equilibrium();
        Flow::Continue
    }

    /// The end of genesis: the report, then the grains' masses and contact stiffnesses set
    /// from their final radii.
    fn finish(&mut self) -> Flow<GenesisReport> {
        let (params, s) = (self.params, &mut self.state);
        let f = s
            .floaters
            .as_ref()
            .expect("genesis ends in floater elimination");
        let stop = if f.rounds > 0 {
            f.stop
        } else {
            f.friction_stop
        };
        let report = GenesisReport {
            target_porosity: params.material.porosity,
            porosity: s.world.porosity(),
            friction: s.friction,
            stress_kpa: to_kpa(mean_stress(&s.world)),
            mechanical_coordination: mechanical_coordination(&s.world),
            floater_fraction: floater_fraction(&s.world),
            floater_rounds: f.rounds,
            stages: s.stages.clone(),
            steps: s.steps,
            seconds: self.started.elapsed().as_secs_f64(),
            stop,
        };
        settle_properties(&mut s.world, params, &self.sp.kinds);
        Flow::Done(report)
    }
}

impl Stage for Packer<'_> {
    type Output = GenesisReport;

    fn step(
        &mut self,
        pipeline: &mut StepPipeline,
        _observer: &dyn Observer,
    ) -> Result<Flow<GenesisReport>> {
        let (law, s) = (&self.params.law, &mut self.state);
        s.equilibrium_steps += 1;
        // Right after each check: the rate for the coming interval.
        if s.equilibrium_steps % CHECK_EVERY == 1 {
            s.servo.update(&s.world);
        }
        s.servo.restamp(&mut s.world, law, &self.sp.kinds);
        s.servo.step(&mut s.world);
        pipeline.step(&mut s.world, &self.sp)?;
        s.steps += 1;
        match self.ended() {
            Some(stop) => self.next(stop, pipeline),
            None => Ok(Flow::Continue),
        }
    }

    fn steps(&self) -> u64 {
        self.state.steps
    }

    fn progress(&self) -> Progress {
        let max = self.params.protocol.max_stage_steps;
        Progress {
            task: format!("specimen (μ_g = {:.3})", self.state.friction),
            stage: "generation",
            fraction: (self.state.equilibrium_steps as f64 / max as f64).min(1.0),
        }
    }

    fn world(&self) -> &World {
        &self.state.world
    }

    fn checkpoint(&self) -> impl Serialize {
        &self.state
    }
}

/// The choice of the next grain friction: porosity falls about linearly with ln μ_g, so the
/// next friction is the secant's guess at the target, between the last friction kept (too
/// loose) and the highest one found too dense from there, or extrapolated from the last two
/// kept; at most one `friction_factor` step down without a bracket, at least a tenth of the
/// bracket in from either end.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct FrictionSearch {
    target: f64,
    factor: f64,
    min: f64,
    /// The last two stages kept, `(μ, porosity)`, newest last.
    kept: Vec<(f64, f64)>,
    /// The stage found too dense from the last one kept.
    dense: Option<(f64, f64)>,
}

impl FrictionSearch {
    fn new(target: f64, g: &GenerationParams) -> Self {
        FrictionSearch {
            target,
            factor: g.friction_factor,
            min: g.friction_min,
            kept: Vec::new(),
            dense: None,
        }
    }

    /// Records a stage kept (still too loose).
    fn keep(&mut self, mu: f64, porosity: f64) {
        self.kept.push((mu, porosity));
        if self.kept.len() > 2 {
            self.kept.remove(0);
        }
        self.dense = self.dense.filter(|&(d, _)| d < mu);
    }

    /// The next friction to try from the last stage kept.
    fn next(&self) -> f64 {
        let &(mu, n) = self.kept.last().expect("a stage was kept");
        // ln μ where the line through (ln a, na) and (ln b, nb) meets the target.
        let secant = |(a, na): (f64, f64), (b, nb): (f64, f64)| {
            let (la, lb) = (a.max(1e-12).ln(), b.max(1e-12).ln());
            (na != nb).then(|| la + (self.target - na) * (lb - la) / (nb - na))
        };
        if let Some((d, nd)) = self.dense {
            // Inside a bracket: on ln μ, or on μ itself when its low end is frictionless.
            let (hi, lo) = if d > 0.0 {
                (mu.ln(), d.ln())
            } else {
                (mu, 0.0)
            };
            let guess = lo + (self.target - nd) * (hi - lo) / (n - nd);
            let inside = guess.clamp(lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo));
            return if d > 0.0 { inside.exp() } else { inside };
        }
        let step = self.factor.ln();
        let guess = match self.kept.as_slice() {
            [a, b] if b.1 < a.1 => secant(*a, *b).unwrap_or(mu.ln() + step),
            _ => mu.ln() + step,
        };
        let next = guess.clamp(mu.ln() + 4.0 * step, mu.ln() + step).exp();
        if next < self.min { 0.0 } else { next }
    }
}

/// The error for a packing denser than the target: at the start friction it cannot be made
/// looser; after a reduction, the refinements ran out. Lists the stages tried.
fn too_loose(g: &GenerationParams, target: f64, stages: &[FrictionStage]) -> Error {
    let last = stages.last().expect("a stage was run");
    let (porosity, mu) = (last.porosity, last.friction);
    let tried: Vec<String> = stages
        .iter()
        .map(|s| format!("{:.4} → {:.4}", s.friction, s.porosity))
        .collect();
    Error::Generation(if stages.len() == 1 {
        format!(
            "the target porosity {target:.4} is looser than this packing reaches at \
             generation.friction_start = {mu} ({porosity:.4} at {:.1} kPa); raise \
             generation.friction_start, fix the rotation (generation.fixed_rotation) or lower \
             the target porosity",
            to_kpa(g.stress)
        )
    } else {
        format!(
            "no grain friction tried reaches the target porosity {target:.4} within ±{} \
             (μ_g → porosity: {}); widen generation.porosity_tolerance or raise \
             generation.friction_factor",
            g.porosity_tolerance,
            tried.join(", ")
        )
    })
}

/// Grows floaters, those with the smallest gap first, until each overlaps its nearest
/// neighbour (grain or wall) within [`FLOATER_REACH`] by [`FLOATER_OVERLAP`] of its radius
/// (PFC's floater elimination, in one increment), as long as the grain area they add stays
/// within `budget` [m²], so that the porosity stays in its tolerance. Returns the number grown.
fn grow_floaters(
    world: &mut World,
    servo: &mut RadiusServo,
    law: &ContactLaw,
    kinds: &PairKinds,
    skin: f64,
    budget: f64,
) -> usize {
    let reach = (FLOATER_REACH * world.discs.mean_grain_radius()).min(skin);
    let counts = contacts_per_grain(world);
    let discs = &world.discs.discs;
    let mut gap = vec![f64::INFINITY; counts.len()];
    for p in world.contacts.pairs() {
        let (i, j) = (p.i.index(), p.j.index());
        if j < gap.len() {
            let g = (discs[j].pos - discs[i].pos).norm() - discs[i].radius - discs[j].radius;
            gap[i] = gap[i].min(g);
            gap[j] = gap[j].min(g);
        }
    }
    for w in &world.walls.walls {
        for (k, d) in discs[..gap.len()].iter().enumerate() {
            gap[k] = gap[k].min(w.distance(d.pos) - d.radius);
        }
    }
    let mut floaters: Vec<usize> = (0..counts.len())
        .filter(|&k| counts[k] < 2 && gap[k] < reach)
        .collect();
    floaters.sort_by(|&a, &b| gap[a].total_cmp(&gap[b]));
    let (mut added, mut grown) = (0.0, 0);
    for k in floaters {
        let r = discs[k].radius;
        let to = r + gap[k].max(0.0) + FLOATER_OVERLAP * r;
        added += math::grown_volume(r, to);
        if added > budget {
            break;
        }
        servo.shape[k] *= to / r;
        grown += 1;
    }
    servo.apply(world);
    pairing::rebuild(world, law, kinds, &servo.shape);
    grown
}

/// Gives every grain the mass of its final radius and rebuilds the contact records' properties
/// from the radii reached.
fn settle_properties(world: &mut World, params: &Params, kinds: &PairKinds) {
    let density = params.material.grain_density * params.numerics.density_scaling;
    let grains = world.discs.grains;
    for d in &mut world.discs.discs[..grains] {
        *d = Disc {
            vel: d.vel,
            angle: d.angle,
            omega: d.omega,
            ..Disc::new(d.pos, d.radius, density)
        };
    }
    pairing::restamp(world, &params.law, kinds);
    world.clock.dt = 0.0; // masses changed: the next step sets a new time step
}
