//! The likelihood's noise: how far the misfit of the truth itself lies from zero, because
//! the lab's specimen is not ours.
//!
//! At the search's estimate, the fitted seeds and the stand-in specimens (other seeds of the
//! same scene) are replicates of one material. Any `n_s` of them (as many as the fit has
//! seeds) scored against any others laid out as the lab (each sampled at a lab specimen's
//! strains) give one draw of the misfit a calibration sees at the true parameters. The lab
//! itself is one more such lab, scored by the stand-ins only (the fit's seeds were tuned to
//! it): a lab specimen unlike ours widens the noise as it should. Every lab weighs the same;
//! the draws' weighted mean and standard deviation are the noise model. When the lab has
//! several specimens at a pressure, their misfits against each other measure the soil's own
//! scatter, and scale the noise up if it exceeds our specimens'.

use super::Problem;
use super::lab::LabCurve;
use crate::records::Record;
use serde::{Deserialize, Serialize};

/// Most draws of the null misfit kept (combinations beyond, evenly thinned).
const MAX_DRAWS: usize = 400;

/// The misfit at the truth, as replicate specimens measure it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Noise {
    /// Mean misfit of replicates against replicates, as the fit scores them.
    pub mean: f64,
    /// Its standard deviation between draws: the likelihood's.
    pub sd: f64,
    /// Seeds of the simulated replicates (the fit's, then the stand-ins').
    pub replicates: Vec<u64>,
    /// Draws of the misfit (combinations of replicates, and of stand-ins against the lab)
    /// behind `mean` and `sd`.
    pub draws: usize,
    /// The lab specimens' misfit against each other over our replicates' at the same
    /// strains, when the lab has several per pressure (the noise is scaled by it if above 1).
    pub lab_scatter_ratio: Option<f64>,
}

/// The subsets of `k` of `0..n`, in lexicographic order.
fn subsets(n: usize, k: usize) -> Vec<Vec<usize>> {
    let mut all = Vec::new();
    let mut current = Vec::with_capacity(k);
    fn walk(n: usize, k: usize, from: usize, current: &mut Vec<usize>, all: &mut Vec<Vec<usize>>) {
        if current.len() == k {
            all.push(current.clone());
            return;
        }
        for i in from..n {
            current.push(i);
            walk(n, k, i + 1, current, all);
            current.pop();
        }
    }
    walk(n, k, 0, &mut current, &mut all);
    all
}

/// The lab's curves with their specimens replaced by `replicates[slot]`'s curves: the `j`-th
/// specimen (in file order) of each pressure by the `j`-th replicate given.
fn stand_in(problem: &Problem, replicates: &[&[Vec<Record>]]) -> Vec<LabCurve> {
    let mut seen = vec![0usize; problem.confining_kpa().len()];
    (problem.lab.iter().zip(problem.pressure_of()))
        .map(|(curve, &p)| {
            let slot = seen[p];
            seen[p] += 1;
            curve.resampled(&replicates[slot][p])
        })
        .collect()
}

/// The lab's most specimens at one pressure.
fn lab_specimens(problem: &Problem) -> usize {
    let pressures = problem.confining_kpa().len();
    (0..pressures)
        .map(|p| problem.pressure_of().iter().filter(|&&q| q == p).count())
        .max()
        .unwrap_or(1)
}

/// The weighted mean and standard deviation of `groups` of values, each group weighing the
/// same whatever its size (with the small-sample correction of `n` effective values).
fn mean_sd(groups: &[Vec<f64>]) -> (f64, f64) {
    let weighted: Vec<(f64, f64)> = (groups.iter().filter(|g| !g.is_empty()))
        .flat_map(|g| g.iter().map(move |&v| (v, 1.0 / g.len() as f64)))
        .collect();
    let total: f64 = weighted.iter().map(|w| w.1).sum();
    let mean = weighted.iter().map(|(v, w)| v * w).sum::<f64>() / total;
    let var = weighted
        .iter()
        .map(|(v, w)| w * (v - mean).powi(2))
        .sum::<f64>()
        / total;
    // Kish's effective count of the draws.
    let squares: f64 = weighted.iter().map(|w| w.1 * w.1).sum();
    let n = total * total / squares;
    (mean, (var * n / (n - 1.0).max(1.0)).sqrt())
}

impl Noise {
    /// The noise model from `replicates` (seed, one test per pressure), all simulated at one
    /// point, of which the first `fit_seeds` are the fit's; `None` if they are too few to
    /// stand in for the lab beside a model set.
    pub fn measure(
        problem: &Problem,
        replicates: &[(u64, Vec<Vec<Record>>)],
        fit_seeds: usize,
    ) -> Option<Noise> {
        let n = replicates.len();
        let specimens = lab_specimens(problem);
        if n < fit_seeds + specimens {
            return None;
        }
        let score = |lab: &[LabCurve], model: &[usize]| {
            let sum: f64 = (model.iter())
                .map(|&m| problem.misfit_against(lab, &replicates[m].1))
                .sum();
            sum / model.len() as f64
        };
        // The draws grouped by their lab: a set of replicates, or the lab itself (last).
        let mut groups: Vec<(Vec<usize>, Vec<f64>)> = Vec::new();
        for model in subsets(n, fit_seeds) {
            let rest: Vec<usize> = (0..n).filter(|i| !model.contains(i)).collect();
            for labs in subsets(rest.len(), specimens) {
                let members: Vec<usize> = labs.iter().map(|&i| rest[i]).collect();
                let curves: Vec<&[Vec<Record>]> =
                    members.iter().map(|&i| &replicates[i].1[..]).collect();
                let draw = score(&stand_in(problem, &curves), &model);
                match groups.iter_mut().find(|g| g.0 == members) {
                    Some(g) => g.1.push(draw),
                    None => groups.push((members, vec![draw])),
                }
            }
        }
        let stand_ins = subsets(n - fit_seeds, fit_seeds).into_iter().map(|model| {
            let model: Vec<usize> = model.iter().map(|i| i + fit_seeds).collect();
            score(&problem.lab, &model)
        });
        groups.push((Vec::new(), stand_ins.collect()));
        // Thinned evenly, so that every lab keeps its share of the draws.
        let count: usize = groups.iter().map(|g| g.1.len()).sum();
        let step = count.div_ceil(MAX_DRAWS);
        let groups: Vec<Vec<f64>> = (groups.into_iter())
            .map(|g| g.1.into_iter().step_by(step).collect())
            .collect();
        let draws = groups.iter().map(Vec::len).sum();
        let (mut mean, mut sd) = mean_sd(&groups);
        let lab_scatter_ratio = lab_scatter(problem, replicates);
        if let Some(r) = lab_scatter_ratio.filter(|&r| r > 1.0) {
            (mean, sd) = (mean * r, sd * r);
        }
        Some(Noise {
            mean,
            sd,
            replicates: replicates.iter().map(|r| r.0).collect(),
            draws,
            lab_scatter_ratio,
        })
    }
}

/// The lab specimens' mean misfit against each other (pairs at one pressure) over our
/// replicates' against each other at the same strains; `None` with one specimen a pressure.
fn lab_scatter(problem: &Problem, replicates: &[(u64, Vec<Vec<Record>>)]) -> Option<f64> {
    let window = problem.scene.protocol.modulus_window;
    let objective = &problem.calibration.objective;
    let (mut lab, mut ours, mut pairs) = (0.0, 0.0, 0usize);
    let curves: Vec<(&LabCurve, usize)> = problem
        .lab
        .iter()
        .zip(problem.pressure_of().iter().copied())
        .collect();
    for (a, &(lab_a, p)) in curves.iter().enumerate() {
        for &(lab_b, q) in &curves[a + 1..] {
            if p != q {
                continue;
            }
            lab += objective.misfit(lab_a, &lab_b.records(), window);
            let n = replicates.len();
            let mut mine = 0.0;
            for i in 0..n {
                let j = (i + 1) % n;
                let standin = lab_a.resampled(&replicates[j].1[p]);
                mine += objective.misfit(&standin, &replicates[i].1[p], window) / n as f64;
            }
            ours += mine;
            pairs += 1;
        }
    }
    (pairs > 0 && ours > 0.0).then(|| lab / ours)
}
