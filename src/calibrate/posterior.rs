//! The posterior of the fitted parameters, from the surrogate of the misfit and the noise of
//! the specimens (docs/calibration.md, *Uncertainty*).
//!
//! With a uniform prior over the bounds, a point `u` whose surrogate misfit is `μ(u)` (with
//! the surrogate's variance `v(u)`) has the likelihood
//!
//! ```text
//! L(u) = exp( −½ (μ(u) − m_ref)₊² / (σ² + v(u)) ),    m_ref = max(m₀, min μ)
//! ```
//!
//! where `m₀` and `σ` are the mean and standard deviation of the misfit that replicate
//! specimens score against each other ([`super::noise`]): a point that fits the lab as well
//! as the truth typically does is fully likely, one a few `σ` worse is not. When no point
//! fits that well (the model misses the lab by more than the specimens scatter), the best
//! one is the reference and the output says so.

use super::gaussian_process::GaussianProcess;
use super::noise::Noise;
use serde::{Deserialize, Serialize};

/// The posterior of a calibration, with what it was built from (for the figures).
#[derive(Debug, Clone)]
pub struct Posterior {
    /// Its summary.
    pub summary: Summary,
    /// Its warnings and advice.
    pub identifiability: Identifiability,
    /// The likelihood's noise.
    pub noise: Noise,
    /// The stand-in specimens' misfits against the lab at the estimate.
    pub stand_in_misfits: Vec<f64>,
    /// Points the refinement added to the search's.
    pub refinement_points: usize,
    /// The surrogate.
    pub surrogate: GaussianProcess,
    /// The posterior on its grid.
    pub grid: Grid,
    /// The points (unit cube, mean misfit) the surrogate was fitted to.
    pub points: Vec<(Vec<f64>, f64)>,
}

/// The uncertainty of a calibration as `calibration.json` gives it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Uncertainty {
    /// The parameters' posterior correlation matrix.
    pub correlation: Vec<Vec<f64>>,
    /// The likelihood's noise, from replicate specimens.
    pub noise: Noise,
    /// The likelihood's reference misfit.
    pub reference_misfit: f64,
    /// The least misfit of the surrogate over the bounds.
    pub least_misfit: f64,
    /// The stand-in specimens' misfits against the lab at the estimate (out of the fit).
    pub stand_in_misfits: Vec<f64>,
    /// The surrogate's length scales, as shares of each parameter's range.
    pub surrogate_lengths: Vec<f64>,
    /// Its nugget, over its signal variance.
    pub surrogate_nugget: f64,
    /// Points the posterior's refinement added to the search's.
    pub refinement_points: usize,
    /// What the posterior cannot tell apart, with the numbers.
    pub warnings: Vec<String>,
    /// What would separate them.
    pub advice: Vec<String>,
}

impl Posterior {
    /// What `calibration.json` keeps of it.
    pub fn uncertainty(&self) -> Uncertainty {
        Uncertainty {
            correlation: self.summary.correlation.clone(),
            noise: self.noise.clone(),
            reference_misfit: self.summary.reference_misfit,
            least_misfit: self.summary.least_misfit,
            stand_in_misfits: self.stand_in_misfits.clone(),
            surrogate_lengths: self.surrogate.lengths.clone(),
            surrogate_nugget: self.surrogate.nugget,
            refinement_points: self.refinement_points,
            warnings: self.identifiability.warnings.clone(),
            advice: self.identifiability.advice.clone(),
        }
    }
}

/// Probability inside a credible interval.
pub const CREDIBILITY: f64 = 0.9;
/// An interval wider than this share of its bounds leaves the parameter not identified.
pub const WIDE: f64 = 0.5;
/// Correlations beyond this magnitude put two parameters on a ridge.
pub const RIDGE: f64 = 0.9;
/// Most grid nodes of the posterior (fewer per axis in more dimensions).
const NODES: f64 = 20_000.0;

/// The posterior on a regular grid of cell centres over the unit cube.
#[derive(Debug, Clone)]
pub struct Grid {
    /// Cells per axis.
    pub per_axis: usize,
    /// Unit-cube coordinates of each node.
    pub nodes: Vec<Vec<f64>>,
    /// Each node's posterior probability (they sum to 1).
    pub weights: Vec<f64>,
    /// Each node's surrogate misfit.
    pub misfit: Vec<f64>,
    /// Each node's surrogate standard deviation of the misfit.
    pub misfit_sd: Vec<f64>,
}

/// One parameter's marginal posterior (in the parameter's units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Marginal {
    /// Posterior mean.
    pub mean: f64,
    /// Posterior standard deviation.
    pub sd: f64,
    /// The central credible interval of [`CREDIBILITY`].
    pub interval: [f64; 2],
    /// The interval's share of the bounds.
    pub share_of_bounds: f64,
}

/// What the posterior says of the parameters together.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Each parameter's marginal.
    pub marginals: Vec<Marginal>,
    /// Their correlation matrix.
    pub correlation: Vec<Vec<f64>>,
    /// The likelihood's reference misfit `m_ref`.
    pub reference_misfit: f64,
    /// The lowest surrogate misfit over the bounds.
    pub least_misfit: f64,
}

impl Grid {
    /// The posterior of `surrogate` under `noise`, on a grid of cells over `dims`
    /// parameters.
    pub fn new(surrogate: &GaussianProcess, noise: &Noise, dims: usize) -> Grid {
        let per_axis = (NODES.powf(1.0 / dims as f64).floor() as usize).clamp(5, 401);
        let nodes = cells(per_axis, dims);
        let predicted: Vec<(f64, f64)> = nodes.iter().map(|u| surrogate.predict(u)).collect();
        let least = predicted.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let reference = noise.mean.max(least);
        let log_l: Vec<f64> = (predicted.iter())
            .map(|&(m, v)| {
                let variance = (noise.sd.powi(2) + v).max(f64::MIN_POSITIVE);
                -0.5 * (m - reference).max(0.0).powi(2) / variance
            })
            .collect();
        let top = log_l.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mut weights: Vec<f64> = log_l.iter().map(|l| (l - top).exp()).collect();
        let total: f64 = weights.iter().sum();
        weights.iter_mut().for_each(|w| *w /= total);
        Grid {
            per_axis,
            nodes,
            weights,
            misfit: predicted.iter().map(|p| p.0).collect(),
            misfit_sd: predicted.iter().map(|p| p.1.sqrt()).collect(),
        }
    }

    /// The posterior's summary, `bounds` mapping the unit cube to the parameters, under the
    /// `noise` it was built with.
    pub fn summary(&self, bounds: &[[f64; 2]], noise: &Noise) -> Summary {
        let d = bounds.len();
        let value = |u: &[f64], k: usize| bounds[k][0] + u[k] * (bounds[k][1] - bounds[k][0]);
        let mean: Vec<f64> = (0..d).map(|k| self.expect(|u| value(u, k))).collect();
        let cov =
            |a: usize, b: usize| self.expect(|u| (value(u, a) - mean[a]) * (value(u, b) - mean[b]));
        let sd: Vec<f64> = (0..d).map(|k| cov(k, k).sqrt()).collect();
        let correlation = (0..d)
            .map(|a| {
                (0..d)
                    .map(|b| {
                        let c = cov(a, b) / (sd[a] * sd[b]);
                        if c.is_finite() {
                            c
                        } else {
                            f64::from(u8::from(a == b))
                        }
                    })
                    .collect()
            })
            .collect();
        let marginals = (0..d)
            .map(|k| {
                let range = bounds[k][1] - bounds[k][0];
                let tail = 0.5 * (1.0 - CREDIBILITY);
                let [lo, hi] = [tail, 1.0 - tail].map(|q| value(&self.unit_quantile(k, q), k));
                Marginal {
                    mean: mean[k],
                    sd: sd[k],
                    interval: [lo, hi],
                    share_of_bounds: (hi - lo) / range,
                }
            })
            .collect();
        let least_misfit = self.misfit.iter().copied().fold(f64::INFINITY, f64::min);
        Summary {
            marginals,
            correlation,
            reference_misfit: noise.mean.max(least_misfit),
            least_misfit,
        }
    }

    /// The posterior expectation of `f`.
    fn expect(&self, f: impl Fn(&[f64]) -> f64) -> f64 {
        (self.nodes.iter().zip(&self.weights))
            .map(|(u, w)| w * f(u))
            .sum()
    }

    /// Axis `k`'s marginal mass in each of its cells.
    pub fn marginal(&self, k: usize) -> Vec<f64> {
        let mut mass = vec![0.0; self.per_axis];
        for (u, w) in self.nodes.iter().zip(&self.weights) {
            mass[cell_of(u[k], self.per_axis)] += w;
        }
        mass
    }

    /// The `q`-quantile of axis `k`'s marginal, as a unit-cube point (other axes 0): the
    /// mass of a cell spread evenly across it.
    fn unit_quantile(&self, k: usize, q: f64) -> Vec<f64> {
        let mass = self.marginal(k);
        let h = 1.0 / self.per_axis as f64;
        let mut below = 0.0;
        let mut x = 1.0;
        for (i, m) in mass.iter().enumerate() {
            if below + m >= q && *m > 0.0 {
                x = (i as f64 + (q - below) / m) * h;
                break;
            }
            below += m;
        }
        let mut u = vec![0.0; self.nodes[0].len()];
        u[k] = x.clamp(0.0, 1.0);
        u
    }

    /// The posterior weight below which the nodes hold `1 − probability` of the mass: the
    /// level of the highest-density region of `probability`.
    pub fn level(&self, probability: f64) -> f64 {
        let mut sorted = self.weights.clone();
        sorted.sort_by(|a, b| b.total_cmp(a));
        let mut sum = 0.0;
        for w in &sorted {
            sum += w;
            if sum >= probability {
                return *w;
            }
        }
        0.0
    }

    /// The points of the next refinement: `count` nodes, away from `evaluated`, of most
    /// posterior weight times surrogate spread (where knowing the misfit better moves the
    /// posterior most), each next one kept from the last by the kernel's correlation.
    pub fn next_points(
        &self,
        surrogate: &GaussianProcess,
        evaluated: &[Vec<f64>],
        count: usize,
        snap: impl Fn(&[f64]) -> Vec<f64>,
    ) -> Vec<Vec<f64>> {
        let mut score: Vec<f64> = (self.weights.iter().zip(&self.misfit_sd))
            .map(|(w, s)| w * s)
            .collect();
        let mut chosen: Vec<Vec<f64>> = Vec::new();
        for _ in 0..count {
            let best = (0..score.len())
                .filter(|&i| score[i] > 0.0)
                .filter(|&i| {
                    let u = snap(&self.nodes[i]);
                    !evaluated.contains(&u) && !chosen.contains(&u)
                })
                .max_by(|&a, &b| score[a].total_cmp(&score[b]));
            let Some(i) = best else { break };
            let u = self.nodes[i].clone();
            for (s, node) in score.iter_mut().zip(&self.nodes) {
                *s *= 1.0 - surrogate.correlation(node, &u);
            }
            chosen.push(snap(&u));
        }
        chosen
    }
}

/// The cell of `x` ∈ [0, 1] among `n`.
fn cell_of(x: f64, n: usize) -> usize {
    ((x * n as f64) as usize).min(n - 1)
}

/// The centres of `n` cells per axis in `dims` dimensions, the first axis fastest.
fn cells(n: usize, dims: usize) -> Vec<Vec<f64>> {
    let total = n.pow(dims as u32);
    (0..total)
        .map(|mut i| {
            (0..dims)
                .map(|_| {
                    let c = i % n;
                    i /= n;
                    (c as f64 + 0.5) / n as f64
                })
                .collect()
        })
        .collect()
}

/// What the posterior cannot tell apart, in words with the numbers, and what would.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Identifiability {
    /// One line per finding: a parameter not identified, a ridge, a model that misses the lab.
    pub warnings: Vec<String>,
    /// What would separate them (empty when nothing is flagged).
    pub advice: Vec<String>,
}

/// What the lab and objective leave out that could tell parameters apart.
#[derive(Debug, Clone, Copy)]
pub struct Evidence {
    /// Distinct lab pressures.
    pub pressures: usize,
    /// The objective weighs the initial modulus.
    pub modulus: bool,
    /// The lab gives volumetric curves.
    pub lab_volumetric: bool,
    /// The objective weighs them.
    pub volumetric: bool,
}

/// The warnings for `summary` of parameters `keys`, with `noise`, and advice from `evidence`.
pub fn identifiability(
    keys: &[String],
    summary: &Summary,
    noise: &Noise,
    evidence: Evidence,
) -> Identifiability {
    let mut warnings = Vec::new();
    for (key, m) in keys.iter().zip(&summary.marginals) {
        if m.share_of_bounds > WIDE {
            warnings.push(format!(
                "{key} is not identified: its {:.0} % interval [{}, {}] covers {:.0} % of its bounds",
                100.0 * CREDIBILITY,
                round(m.interval[0]),
                round(m.interval[1]),
                100.0 * m.share_of_bounds
            ));
        }
    }
    for a in 0..keys.len() {
        for b in a + 1..keys.len() {
            let r = summary.correlation[a][b];
            if r.abs() > RIDGE {
                warnings.push(format!(
                    "{} and {} lie on a ridge (posterior correlation {r:+.2}): the lab's curves fix a combination of them, not each",
                    keys[a], keys[b]
                ));
            }
        }
    }
    let misses = summary.least_misfit - noise.mean;
    if misses > 2.0 * noise.sd {
        warnings.push(format!(
            "no point fits the lab as well as one specimen fits another (least misfit {:.4}, specimens {:.4} ± {:.4}): the intervals are relative to the best fit, and the model or its fixed parameters may not match this soil",
            summary.least_misfit, noise.mean, noise.sd
        ));
    }
    let mut advice = Vec::new();
    if !warnings.is_empty() {
        if evidence.pressures < 2 {
            advice.push("lab curves at more confining pressures: friction and bonds share a peak differently at each".into());
        }
        if !evidence.modulus {
            advice.push("the modulus term (objective.modulus_weight: 1.0): the bond rate stiffens the start, a bond strength does not".into());
        }
        if evidence.lab_volumetric && !evidence.volumetric {
            advice.push(
                "the volumetric curve (objective.volumetric_weight), which the lab file gives"
                    .into(),
            );
        }
        advice.push("larger specimens (a smaller size_factor), more seeds, or more lab specimens per pressure: they narrow the specimens' scatter, the noise every interval is measured against".into());
    }
    Identifiability { warnings, advice }
}

/// `x` to four significant figures, for messages.
fn round(x: f64) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    let scale = 10f64.powi(3 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

/// The segments where the 2D field `values` (on `n`×`n` cell centres, first axis fastest)
/// crosses `level` (marching squares), in unit-cube coordinates. The field is taken as below
/// the level beyond the cube, so a region that reaches a bound closes along it.
pub fn contour(values: &[f64], n: usize, level: f64) -> Vec<[(f64, f64); 2]> {
    // Indices of a grid padded by one cell on every side.
    let inside = |i: usize| (1..=n).contains(&i);
    let at = |i: usize, j: usize| {
        if inside(i) && inside(j) {
            values[(i - 1) + n * (j - 1)] - level
        } else {
            -level.abs().max(f64::MIN_POSITIVE)
        }
    };
    let centre = |i: usize| ((i as f64 - 0.5) / n as f64).clamp(0.0, 1.0);
    let mut segments = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            // Corners counter-clockwise from (i, j); the edge crossings between them.
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let v: Vec<f64> = corners.iter().map(|&(a, b)| at(a, b)).collect();
            let mut crossings = Vec::new();
            for e in 0..4 {
                let (a, b) = (e, (e + 1) % 4);
                if (v[a] >= 0.0) != (v[b] >= 0.0) {
                    let t = v[a] / (v[a] - v[b]);
                    let (pa, pb) = (corners[a], corners[b]);
                    let x = centre(pa.0) + t * (centre(pb.0) - centre(pa.0));
                    let y = centre(pa.1) + t * (centre(pb.1) - centre(pa.1));
                    crossings.push((x, y));
                }
            }
            for pair in crossings.chunks_exact(2) {
                segments.push([pair[0], pair[1]]);
            }
        }
    }
    segments
}
