//! One time step, in order: neighbours → contact law → membrane pressure and servos →
//! integration. [`StepPipeline::step`] is the only sequencer; it holds only scratch (Rapier's
//! mirror of the bodies, the disc pass's buffers), so a fresh pipeline continues a world
//! exactly. The disc pass and the integration run in chunks on the current rayon pool, with
//! results bitwise the same for any thread count ([`forces`]).

pub mod forces;
pub mod geometry;
pub mod integrate;
pub mod law;
#[cfg(feature = "dim2")]
pub mod membrane_pressure;
/// The 3D membrane's forces: the shell's, in place of the 2D chains'.
#[cfg(feature = "dim3")]
#[path = "shell_pressure.rs"]
pub mod membrane_pressure;
pub mod neighbours;
pub mod servo;

use crate::error::{Error, Result};
use crate::params::{ContactLaw, ServoParams};
use crate::world::contacts::{Contact, Pair, WallId};
use crate::world::discs::Disc;
#[cfg(feature = "dim3")]
use crate::world::membrane::Membrane;
use crate::world::{World, Wrench};
use law::pairing::PairKinds;
use neighbours::BroadPhase;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Contacts or discs per parallel task: a few microseconds of work, well above rayon's cost
/// per task (256 and 512 measured the same, 2,048 slower: docs/performance.md).
pub const CHUNK: usize = 512;

/// Step pipelines alive in this process: each steps its world on one thread at a time.
static PIPELINES: AtomicUsize = AtomicUsize::new(0);

/// Counts its pipeline in [`PIPELINES`] for as long as the pipeline lives, so that pipelines
/// stepping side by side split their work only onto threads left over.
#[derive(Debug)]
struct Counted;

impl Default for Counted {
    fn default() -> Self {
        PIPELINES.fetch_add(1, Ordering::Relaxed);
        Counted
    }
}

impl Drop for Counted {
    fn drop(&mut self) {
        PIPELINES.fetch_sub(1, Ordering::Relaxed);
    }
}

/// Whether `len` items are worth splitting into chunks on the current rayon pool: more than
/// one chunk, more than one thread, and a thread that no pipeline keeps busy. (The pressures
/// of a series, run side by side, fill every thread until the last ones; then the split is
/// what speeds them.) Which way a step goes never changes its result.
fn worth_splitting(len: usize) -> bool {
    let threads = rayon::current_num_threads();
    len > CHUNK && threads > 1 && PIPELINES.load(Ordering::Relaxed) < threads
}

/// Settings of the step loop, fixed during a stage.
#[derive(Debug, Clone, Copy)]
pub struct StepParams {
    /// The contact law.
    pub law: ContactLaw,
    /// Properties by pair kind.
    pub kinds: PairKinds,
    /// Servo gain and speed cap.
    pub servo: ServoParams,
    /// Time step as a fraction of the critical one.
    pub dt_safety: f64,
    /// A fixed time step \[s\] instead, when set.
    pub fixed_dt: Option<f64>,
    /// Verlet skin \[m\].
    pub skin: f64,
    /// Overlap / smaller radius that counts as an instability.
    pub max_overlap_ratio: f64,
    /// Whether the grains rotate (genesis may fix their rotation).
    pub rotation: bool,
    /// Local damping coefficient α of the grains' integration.
    pub local_damping: f64,
}

impl StepParams {
    /// What to change after an instability: the setting that sets the time step here.
    fn remedy(&self) -> &'static str {
        match self.fixed_dt {
            Some(_) => {
                "lower numerics.dt_s (fixed here, so dt_safety does not apply) or the loading rate"
            }
            None => "lower numerics.dt_safety or the loading rate",
        }
    }
}

/// The step sequencer; holds only scratch.
#[derive(Default)]
pub struct StepPipeline {
    broad_phase: Option<BroadPhase>,
    disc_pass: forces::DiscPass,
    wall_pass: forces::WallPass,
    timings: Option<StageTimes>,
    _counted: Counted,
}

/// Wall time spent in each stage of the step, summed over the steps timed \[s\].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    /// Neighbour refreshes (Rapier's broad phase and the table merge) and the new time step.
    pub neighbours: f64,
    /// Disc–disc contacts: geometry and contact law.
    pub disc_contacts: f64,
    /// Wall–disc contacts.
    pub wall_contacts: f64,
    /// Membrane pressure and servos.
    pub boundaries: f64,
    /// Integration of grains, walls and membrane.
    pub integration: f64,
}

/// Splits the wall time of one step between the stages, when timing is on.
struct Stopwatch<'a> {
    times: Option<&'a mut StageTimes>,
    mark: std::time::Instant,
}

impl<'a> Stopwatch<'a> {
    fn start(times: Option<&'a mut StageTimes>) -> Self {
        Stopwatch {
            times,
            mark: std::time::Instant::now(),
        }
    }

    /// Adds the time since the last lap to the stage `slot` picks.
    fn lap(&mut self, slot: fn(&mut StageTimes) -> &mut f64) {
        if let Some(t) = self.times.as_deref_mut() {
            let now = std::time::Instant::now();
            *slot(t) += (now - self.mark).as_secs_f64();
            self.mark = now;
        }
    }
}

impl StepPipeline {
    /// A pipeline with empty scratch.
    pub fn new() -> Self {
        Self::default()
    }

    /// Starts timing each stage of every step from now on (off by default: benchmarks only).
    pub fn time_stages(&mut self) {
        self.timings = Some(StageTimes::default());
    }

    /// The stage times summed since [`Self::time_stages`], if it was called.
    pub fn stage_times(&self) -> Option<StageTimes> {
        self.timings
    }

    /// Refreshes the neighbour lists now, searching `range` \[m\] (at least the skin).
    pub fn refresh(&mut self, world: &mut World, params: &StepParams, range: f64) {
        let length_unit = 2.0 * world.discs.mean_grain_radius();
        let bp = match &mut self.broad_phase {
            Some(bp) if bp.matches(world) => bp,
            slot => slot.insert(BroadPhase::new(world, length_unit)),
        };
        neighbours::refresh(bp, world, &params.law, params.kinds, range.max(params.skin));
    }

    /// Advances `world` by one step.
    pub fn step(&mut self, world: &mut World, params: &StepParams) -> Result<()> {
        let mut times = self.timings.take();
        let mut watch = Stopwatch::start(times.as_mut());
        if neighbours::needs_refresh(world, params.skin) {
            self.refresh(world, params, params.skin);
        }
        world.check_tables().map_err(Error::State)?;
        if world.clock.dt == 0.0 || world.clock.step.is_multiple_of(DT_EVERY) {
            world.clock.dt = time_step(params.fixed_dt, params.dt_safety, || {
                critical_dt(world, &params.law)
            });
        }
        watch.lap(|t| &mut t.neighbours);
        let (dt, step) = (world.clock.dt, world.clock.step);
        world.forces.resize(world.discs.len(), Wrench::default());
        let overlap = self.disc_pass.run(
            &world.discs.discs,
            &mut world.contacts,
            &mut world.forces,
            &mut world.bonds,
            dt,
            step,
            params.max_overlap_ratio,
            law::sub_models(&params.law),
        );
        watch.lap(|t| &mut t.disc_contacts);
        self.wall_pass.run(
            &world.discs.discs,
            &mut world.walls,
            &mut world.wall_contacts,
            &mut world.forces,
            dt,
            step,
        );
        watch.lap(|t| &mut t.wall_contacts);
        #[cfg(feature = "dim2")]
        if let Some(m) = &mut world.membrane {
            membrane_pressure::apply(
                &world.discs.discs,
                m,
                &mut world.forces,
                &mut world.walls,
                dt,
                step,
            );
        }
        #[cfg(feature = "dim3")]
        if let Some(m) = &mut world.membrane {
            membrane_pressure::apply(&world.discs.discs, m, &mut world.forces);
        }
        servo::drive(world, &params.servo, dt);
        watch.lap(|t| &mut t.boundaries);
        let alpha = params.local_damping;
        let grains = world.discs.grains;
        let bad = integrate::grains(
            &mut world.discs.discs[..grains],
            &world.forces[..grains],
            alpha,
            dt,
            params.rotation,
            &mut world.verlet,
        );
        integrate::walls(&mut world.walls, dt);
        if let Some(m) = &world.membrane {
            // Undamped: local damping of these light discs would bias the force they pass on,
            // time-averaged, away from σ3; the damped grains take the energy out.
            integrate::membrane(
                &mut world.discs.discs,
                &world.forces,
                m,
                &world.walls,
                0.0,
                dt,
                &mut world.verlet,
            );
        }
        watch.lap(|t| &mut t.integration);
        self.timings = times;
        world.clock.step += 1;
        world.clock.time += dt;
        if let Some((pair, ratio)) = overlap {
            return Err(Error::Instability {
                step,
                body: format!("discs {} and {}", pair.i, pair.j),
                cause: format!(
                    "overlap is {ratio:.3} of the smaller radius (limit {}); {}",
                    params.max_overlap_ratio,
                    params.remedy()
                ),
            });
        }
        if let Some(k) = bad {
            return Err(Error::Instability {
                step,
                body: format!("disc {k}"),
                cause: format!(
                    "non-finite state, or it moved more than {} of its radius in one step; {}",
                    integrate::MAX_STEP_MOVE,
                    params.remedy()
                ),
            });
        }
        Ok(())
    }
}

/// The time step \[s\]: `fixed`, or `safety` times the critical one (computed only then).
pub fn time_step(fixed: Option<f64>, safety: f64, critical: impl FnOnce() -> f64) -> f64 {
    fixed.unwrap_or_else(|| safety * critical())
}

/// Steps between two settings of the time step from the current contacts, counted on the
/// world's clock (so a fresh pipeline continues a world exactly); a world whose `dt` is 0
/// gets one at its next step.
pub const DT_EVERY: u64 = 100;

/// How much link dashpots shorten the stable step of a membrane disc with `L` links, as a
/// factor on `sqrt(m / Σk)`, given the damping ratio `ξ` of the fastest mode: that mode,
/// neighbours moving in opposition, has `ω = sqrt(2 L k_l / m)`, and central differences with
/// a dashpot are stable below `(2 / ω)(sqrt(1 + ξ²) − ξ)`; the undamped bound
/// `sqrt(m / L k_l)` is `√2` below `2 / ω`, which covers `ξ` up to about 0.35.
fn damped_link_factor(xi: f64) -> f64 {
    (std::f64::consts::SQRT_2 * ((1.0 + xi * xi).sqrt() - xi)).min(1.0)
}

/// [`damped_link_factor`] of a carrying chain's discs: two links, so `ξ = c_l / sqrt(k_l m)`;
/// 1 for a prescribed chain, whose links are soft.
#[cfg(feature = "dim2")]
fn damped_chain_factor(chain: &crate::world::membrane::Chain, disc: &Disc) -> f64 {
    let Some(link) = chain.links.first() else {
        return 1.0;
    };
    damped_link_factor(link.cn / (link.kn * disc.mass).sqrt())
}

/// [`damped_link_factor`] of the 3D shell's spheres: four links, so
/// `ξ = c_l sqrt(2 / (k_l m))`. Its links are not soft beside a sphere's small mass: at
/// the default damping ξ is about 1, and the step must be 0.41 of the undamped bound.
#[cfg(feature = "dim3")]
fn damped_shell_factor(shell: &Membrane, disc: &Disc) -> f64 {
    let (k, c) = (shell.link_stiffness, shell.link_damping);
    damped_link_factor(c * (crate::world::membrane::LINKS / (2.0 * k * disc.mass)).sqrt())
}

/// Critical time step (SPEC §5): the smallest `sqrt(m / Σk)` and `sqrt(I / Σ (ks R² + k_r))`
/// over discs, with `k` the stiffer direction of each contact's [`law::stiffness`] (shear
/// when kratio < 1) and `k_r` its rolling stiffness,
/// summing over the disc's current contacts (overlapping or bonded), as PFC does, so that
/// the step does not depend on the Verlet skin; the safety factor covers the contacts that
/// form before the next setting. A disc with no contact counts one contact with its twin.
pub fn critical_dt(world: &World, law: &ContactLaw) -> f64 {
    let discs = &world.discs.discs;
    let mut k = vec![0.0f64; discs.len()];
    let mut k_rot = vec![0.0f64; discs.len()];
    // In contact now (overlapping, by the positions) or held by a bond.
    let touching = |(p, c): &(Pair, &Contact)| {
        let (a, b) = (&discs[p.i.index()], &discs[p.j.index()]);
        c.is_bonded() || (b.pos - a.pos).norm_squared() < (a.radius + b.radius).powi(2)
    };
    for (p, c) in world.contacts.iter().filter(touching) {
        let (i, j) = (p.i.index(), p.j.index());
        let s = law::stiffness(c);
        k[i] += s.max();
        k[j] += s.max();
        k_rot[i] += s.shear * discs[i].radius.powi(2) + s.rolling;
        k_rot[j] += s.shear * discs[j].radius.powi(2) + s.rolling;
    }
    let walls = &world.walls.walls;
    let on_wall = |(p, _): &(Pair<WallId>, &Contact)| {
        geometry::wall_query(&walls[p.i.index()], &discs[p.j.index()], 0.0).is_some()
    };
    for (p, c) in world.wall_contacts.iter().filter(on_wall) {
        let (j, s) = (p.j.index(), law::stiffness(c));
        k[j] += s.max();
        k_rot[j] += s.shear * discs[j].radius.powi(2);
    }
    let rotating = membrane_links(world, &mut k, &mut k_rot);
    let mut dt = f64::INFINITY;
    for (i, d) in discs.iter().enumerate() {
        let twin = law::pair_stiffness(law, d.radius, Some(d.radius));
        let kt = if k[i] > 0.0 { k[i] } else { twin.max() };
        let kr = if k_rot[i] > 0.0 {
            k_rot[i]
        } else {
            twin.shear * d.radius * d.radius + twin.rolling
        };
        dt = dt.min((d.mass / kt).sqrt());
        if kr > 0.0 && (world.discs.is_grain(i) || rotating[i]) {
            dt = dt.min((d.inertia / kr).sqrt());
        }
    }
    dt
}

/// Adds the membrane's links to the discs' stiffnesses for the critical step, `k` in
/// translation and `k_rot` in rotation, and tells which membrane discs turn. 2D: a membrane
/// disc has two links; those of a carrying chain also resist its turning.
#[cfg(feature = "dim2")]
fn membrane_links(world: &World, k: &mut [f64], k_rot: &mut [f64]) -> Vec<bool> {
    let discs = &world.discs.discs;
    let mut rotating = vec![false; discs.len()];
    if let Some(m) = &world.membrane {
        for chain in &m.chains {
            for i in chain.discs() {
                k[i] += 2.0 * m.link_stiffness / damped_chain_factor(chain, &discs[i]).powi(2);
            }
            let links = if m.turns() { &chain.links[..] } else { &[] };
            for (i, link) in (chain.first..).zip(links) {
                let shear = law::stiffness(link).shear;
                k_rot[i] += shear * discs[i].radius.powi(2);
                k_rot[i + 1] += shear * discs[i + 1].radius.powi(2);
                rotating[i] = true;
                rotating[i + 1] = true;
            }
        }
    }
    rotating
}

/// [`membrane_links`] in 3D: a shell sphere has four links, and no shell sphere turns.
#[cfg(feature = "dim3")]
fn membrane_links(world: &World, k: &mut [f64], _k_rot: &mut [f64]) -> Vec<bool> {
    let discs = &world.discs.discs;
    if let Some(m) = &world.membrane {
        for i in m.spheres() {
            let links = crate::world::membrane::LINKS * m.link_stiffness;
            k[i] += links / damped_shell_factor(m, &discs[i]).powi(2);
        }
    }
    vec![false; discs.len()]
}
