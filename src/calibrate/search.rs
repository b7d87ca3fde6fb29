//! The search of a calibration: a Latin-hypercube start evaluated side by side, then Brent's
//! method (one parameter) or Nelder–Mead (several) from the best start points, with
//! `argmin`'s solvers. Points live in the unit cube of the parameters' bounds, snapped to a
//! grid of the calibration's resolution (a noisy objective gains nothing from finer steps,
//! and a snapped point is found again in the cache).

use crate::error::{Error, Result};
use argmin::core::{CostFunction, Executor, State, TerminationReason};
use argmin::solver::brent::BrentOpt;
use argmin::solver::neldermead::NelderMead;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::collections::HashSet;

/// How the start is refined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Method {
    /// Brent for one parameter, Nelder–Mead for several.
    #[default]
    Auto,
    /// Brent's method, in the bracket of the best start point's neighbours (one parameter).
    Brent,
    /// Nelder–Mead, from a simplex on the best start point.
    NelderMead,
    /// The start only (e.g. a first look, or a start run as a sweep on a cluster).
    StartOnly,
}

/// Why the search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    /// The method met its tolerance.
    Converged,
    /// The evaluation budget is spent.
    Budget,
    /// Only the start was asked for.
    StartOnly,
}

/// What the search evaluates: the mean misfit of points of the unit cube, side by side.
pub trait Objective {
    /// The misfit of each point (in the unit cube, already snapped).
    fn misfits(&self, points: &[Vec<f64>]) -> Result<Vec<f64>>;
}

/// The search's settings.
#[derive(Debug, Clone)]
pub struct Settings {
    /// Number of parameters.
    pub dims: usize,
    /// Latin-hypercube start points.
    pub start_points: usize,
    /// Most distinct points evaluated, the start included.
    pub budget: usize,
    /// Grid step of the unit cube.
    pub resolution: f64,
    /// Nelder–Mead stops when its simplex's misfits have this standard deviation.
    pub tolerance: f64,
    /// Seed of the start's permutations.
    pub seed: u64,
    /// The refinement.
    pub method: Method,
}

impl Settings {
    /// The Latin-hypercube start, snapped to the grid.
    pub fn start(&self) -> Vec<Vec<f64>> {
        latin_hypercube(self.start_points, self.dims, self.seed)
            .iter()
            .map(|u| self.snap(u))
            .collect()
    }

    /// `u` clamped into the unit cube and rounded to the grid.
    pub fn snap(&self, u: &[f64]) -> Vec<f64> {
        let r = self.resolution;
        u.iter()
            .map(|&x| ((x.clamp(0.0, 1.0) / r).round() * r).clamp(0.0, 1.0))
            .collect()
    }
}

/// A centred Latin hypercube of `n` points in `dims` dimensions: each axis cut into `n`
/// strata, one point at the middle of each, strata paired across axes by seeded permutations.
pub fn latin_hypercube(n: usize, dims: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let axes: Vec<Vec<usize>> = (0..dims)
        .map(|d| {
            let mut strata: Vec<usize> = (0..n).collect();
            // The first axis in order, so a one-parameter start is a sorted even grid.
            if d > 0 {
                strata.shuffle(&mut rng);
            }
            strata
        })
        .collect();
    (0..n)
        .map(|k| {
            axes.iter()
                .map(|a| (a[k] as f64 + 0.5) / n as f64)
                .collect()
        })
        .collect()
}

/// A point of the unit cube as an exact key.
fn bits(u: &[f64]) -> Vec<u64> {
    u.iter().map(|x| x.to_bits()).collect()
}

/// The budget ran out; the search ends with what it has.
#[derive(Debug, thiserror::Error)]
#[error("evaluation budget spent")]
struct BudgetSpent;

/// The distinct points the search asked for, in order.
#[derive(Default)]
struct Visited {
    keys: HashSet<Vec<u64>>,
    points: Vec<Vec<f64>>,
}

impl Visited {
    fn add(&mut self, u: &[f64]) {
        if self.keys.insert(bits(u)) {
            self.points.push(u.to_vec());
        }
    }
}

/// An `argmin` cost function over the objective, counting distinct points against the
/// budget.
struct Cost<'a> {
    objective: &'a dyn Objective,
    settings: &'a Settings,
    seen: &'a RefCell<Visited>,
}

impl Cost<'_> {
    /// The misfit of `u`, or `BudgetSpent` when it is new and the budget is spent.
    fn misfit(&self, u: &[f64]) -> std::result::Result<f64, argmin::core::Error> {
        match self.admit(&[u.to_vec()])? {
            Some(misfits) => Ok(misfits[0]),
            None => Err(BudgetSpent.into()),
        }
    }

    /// The misfits of `points`, simulated side by side, if the budget holds all of them
    /// that are new; `None` (and nothing simulated) if it does not.
    fn admit(&self, points: &[Vec<f64>]) -> Result<Option<Vec<f64>>> {
        let points: Vec<Vec<f64>> = points.iter().map(|u| self.settings.snap(u)).collect();
        let mut seen = self.seen.borrow_mut();
        let new: HashSet<Vec<u64>> = (points.iter().map(|u| bits(u)))
            .filter(|k| !seen.keys.contains(k))
            .collect();
        if seen.points.len() + new.len() > self.settings.budget {
            return Ok(None);
        }
        points.iter().for_each(|u| seen.add(u));
        drop(seen);
        self.objective.misfits(&points).map(Some)
    }
}

impl CostFunction for Cost<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, u: &Vec<f64>) -> std::result::Result<f64, argmin::core::Error> {
        self.misfit(u)
    }
}

/// Brent's method over the one parameter, in the unit interval.
struct Line<'a>(Cost<'a>);

impl CostFunction for Line<'_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, u: &f64) -> std::result::Result<f64, argmin::core::Error> {
        self.0.misfit(&[*u])
    }
}

/// Runs the search: the start side by side, then the method; every point goes through
/// `objective` (which caches and logs). Returns why it stopped, and the distinct points it
/// asked for, in order (the same on a run continued from the cache).
pub fn run(settings: &Settings, objective: &dyn Objective) -> Result<(Stop, Vec<Vec<f64>>)> {
    let mut start = settings.start();
    start.truncate(settings.budget);
    let misfits = objective.misfits(&start)?;
    let seen = RefCell::new(Visited::default());
    start.iter().for_each(|u| seen.borrow_mut().add(u));
    let stop = refine(settings, objective, &start, &misfits, &seen)?;
    Ok((stop, seen.into_inner().points))
}

/// The method's refinement of the start (`misfits` at the points `start`).
fn refine(
    settings: &Settings,
    objective: &dyn Objective,
    start: &[Vec<f64>],
    misfits: &[f64],
    seen: &RefCell<Visited>,
) -> Result<Stop> {
    let method = match (settings.method, settings.dims) {
        (Method::Auto, 1) => Method::Brent,
        (Method::Auto, _) => Method::NelderMead,
        (m, _) => m,
    };
    if method == Method::StartOnly {
        return Ok(Stop::StartOnly);
    }
    let cost = Cost {
        objective,
        settings,
        seen,
    };
    let best = (0..start.len())
        .min_by(|&a, &b| misfits[a].total_cmp(&misfits[b]))
        .expect("the budget allows at least one start point");
    let result = match method {
        Method::Brent => {
            // The bracket: the best start point's neighbours on the sorted grid.
            let x = start[best][0];
            let below = start
                .iter()
                .map(|u| u[0])
                .filter(|&v| v < x)
                .fold(0.0, f64::max);
            let above = start
                .iter()
                .map(|u| u[0])
                .filter(|&v| v > x)
                .fold(1.0, f64::min);
            let solver = BrentOpt::new(below, above).set_tolerance(1e-8, settings.resolution);
            Executor::new(Line(cost), solver)
                .configure(|s| s.max_iters(settings.budget as u64))
                .run()
                .map(|r| r.state().get_termination_reason().cloned())
        }
        _ => {
            let simplex = simplex(&start[best], settings);
            // Nelder–Mead unwraps the misfits of its first simplex (`argmin` 0.10), so they
            // are simulated here, side by side, and it finds them cached.
            if cost.admit(&simplex)?.is_none() {
                return Ok(Stop::Budget);
            }
            let solver = NelderMead::new(simplex)
                .with_sd_tolerance(settings.tolerance)
                .map_err(|e| Error::Calibration(e.to_string()))?;
            Executor::new(cost, solver)
                .configure(|s| s.max_iters(settings.budget as u64))
                .run()
                .map(|r| r.state().get_termination_reason().cloned())
        }
    };
    match result {
        Ok(Some(TerminationReason::MaxItersReached)) => Ok(Stop::Budget),
        Ok(_) => Ok(Stop::Converged),
        Err(e) if e.is::<BudgetSpent>() => Ok(Stop::Budget),
        Err(e) => match e.downcast::<Error>() {
            Ok(e) => Err(e),
            Err(e) => Err(Error::Calibration(e.to_string())),
        },
    }
}

/// Nelder–Mead's first simplex: `x` and one vertex a quarter of the range away along each
/// axis (inward from a bound).
fn simplex(x: &[f64], settings: &Settings) -> Vec<Vec<f64>> {
    let step = 0.25;
    let mut vertices = vec![x.to_vec()];
    for d in 0..x.len() {
        let mut v = x.to_vec();
        v[d] = if v[d] + step <= 1.0 {
            v[d] + step
        } else {
            v[d] - step
        };
        vertices.push(settings.snap(&v));
    }
    vertices
}
