//! `posterior.svg`/`.png`: the posterior drawn. For one parameter, its density beside the
//! misfit's surrogate through the evaluated points; for two, the regions of 50 % and 90 %
//! posterior probability and a contour of the misfit surface over the evaluated points,
//! with the credible intervals' box; for more, each parameter's marginal density.

use super::posterior::{self, CREDIBILITY, Posterior};
use super::{Problem, Report};
use crate::error::Result;
use crate::output::plot::{self, Chart, Series, Style};
use std::path::Path;

/// Draws the posterior of `report` into `stem`.svg and `stem`.png.
pub(super) fn posterior(
    problem: &Problem,
    report: &Report,
    posterior: &Posterior,
    stem: &Path,
) -> Result<()> {
    let keys = problem.keys();
    let charts = match keys.len() {
        1 => vec![
            density(problem, report, posterior, 0),
            misfit(problem, posterior),
        ],
        2 => vec![regions(problem, report, posterior)],
        d => (0..d)
            .map(|k| density(problem, report, posterior, k))
            .collect(),
    };
    plot::draw_charts(stem, &charts)?;
    Ok(())
}

/// A vertical line at `x` from 0 to `top`.
fn vertical(name: String, x: f64, top: f64, colour: usize) -> Series {
    Series {
        name,
        points: vec![(x, 0.0), (x, top)],
        style: Style::Line,
        colour,
    }
}

/// Parameter `k`'s marginal density, its credible interval and the estimate.
fn density(problem: &Problem, report: &Report, posterior: &Posterior, k: usize) -> Chart {
    let p = &problem.calibration.parameters[k];
    let range = p.max - p.min;
    let mass = posterior.grid.marginal(k);
    let cell = range / mass.len() as f64;
    let points: Vec<(f64, f64)> = (mass.iter().enumerate())
        .map(|(i, m)| (p.min + (i as f64 + 0.5) * cell, m / cell))
        .collect();
    let top = points.iter().map(|q| q.1).fold(0.0, f64::max);
    let marginal = &posterior.summary.marginals[k];
    let [lo, hi] = marginal.interval;
    Chart {
        title: format!(
            "posterior of {}: {:.0} % in [{lo:.4}, {hi:.4}]",
            p.key,
            100.0 * CREDIBILITY
        ),
        x_label: p.key.clone(),
        y_label: "posterior density".into(),
        series: vec![
            Series {
                name: "posterior".into(),
                points,
                style: Style::Line,
                colour: 0,
            },
            vertical(format!("{:.0} % interval", 100.0 * CREDIBILITY), lo, top, 1),
            vertical(String::new(), hi, top, 1),
            vertical("estimate".into(), report.parameters[k].value, top, 2),
        ],
    }
}

/// The misfit's surrogate (mean and ± 2 standard deviations) through the evaluated points,
/// and the likelihood's reference (one parameter).
fn misfit(problem: &Problem, posterior: &Posterior) -> Chart {
    let p = &problem.calibration.parameters[0];
    let x = |u: f64| p.min + u * (p.max - p.min);
    let grid = &posterior.grid;
    let curve = |sign: f64| -> Vec<(f64, f64)> {
        (grid.nodes.iter().zip(&grid.misfit).zip(&grid.misfit_sd))
            .map(|((u, m), s)| (x(u[0]), m + sign * 2.0 * s))
            .collect()
    };
    let reference = posterior.summary.reference_misfit;
    let noise = &posterior.noise;
    Chart {
        title: "misfit: evaluated, surrogate, and the specimens' noise".into(),
        x_label: p.key.clone(),
        y_label: "misfit".into(),
        series: vec![
            Series {
                name: "evaluated points".into(),
                points: (posterior.points.iter())
                    .filter(|q| q.1 < super::misfit::FAILED)
                    .map(|q| (x(q.0[0]), q.1))
                    .collect(),
                style: Style::Points,
                colour: 0,
            },
            Series {
                name: "surrogate".into(),
                points: curve(0.0),
                style: Style::Line,
                colour: 1,
            },
            Series {
                name: "± 2 sd".into(),
                points: curve(1.0),
                style: Style::Line,
                colour: 3,
            },
            Series {
                name: String::new(),
                points: curve(-1.0),
                style: Style::Line,
                colour: 3,
            },
            Series {
                name: format!(
                    "specimens' misfit {:.3} ± {:.3}",
                    noise.mean.max(reference),
                    noise.sd
                ),
                points: vec![(p.min, reference), (p.max, reference)],
                style: Style::Line,
                colour: 2,
            },
        ],
    }
}

/// The 50 % and 90 % regions of highest posterior density over two parameters.
fn regions(problem: &Problem, report: &Report, posterior: &Posterior) -> Chart {
    let params = &problem.calibration.parameters;
    let (a, b) = (&params[0], &params[1]);
    let xy = |u: &[f64]| {
        (
            a.min + u[0] * (a.max - a.min),
            b.min + u[1] * (b.max - b.min),
        )
    };
    let grid = &posterior.grid;
    let mut series = vec![Series {
        name: "evaluated points".into(),
        points: posterior.points.iter().map(|q| xy(&q.0)).collect(),
        style: Style::Points,
        colour: 0,
    }];
    for (probability, colour) in [(0.5, 1), (CREDIBILITY, 3)] {
        let level = grid.level(probability);
        let segments = posterior::contour(&grid.weights, grid.per_axis, level);
        series.push(Series {
            name: format!("{:.0} % region", 100.0 * probability),
            points: (segments.iter().flatten())
                .map(|&(x, y)| xy(&[x, y]))
                .collect(),
            style: Style::Segments,
            colour,
        });
    }
    // The misfit surface's contour two noise deviations above the reference (negated, so
    // that the region inside it, of lower misfit, is the one closed along the bounds).
    let level = posterior.summary.reference_misfit + 2.0 * posterior.noise.sd;
    let negated: Vec<f64> = grid.misfit.iter().map(|m| -m).collect();
    let segments = posterior::contour(&negated, grid.per_axis, -level);
    series.push(Series {
        name: format!("misfit {level:.3} (reference + 2 sd)"),
        points: segments
            .iter()
            .flatten()
            .map(|&(x, y)| xy(&[x, y]))
            .collect(),
        style: Style::Segments,
        colour: 5,
    });
    let m = &posterior.summary.marginals;
    let ([x0, x1], [y0, y1]) = (m[0].interval, m[1].interval);
    series.push(Series {
        name: format!("{:.0} % intervals", 100.0 * CREDIBILITY),
        points: vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)],
        style: Style::Line,
        colour: 4,
    });
    series.push(Series {
        name: "estimate".into(),
        points: vec![(report.parameters[0].value, report.parameters[1].value)],
        style: Style::Markers,
        colour: 2,
    });
    Chart {
        title: format!(
            "posterior: correlation {:+.2}",
            posterior.summary.correlation[0][1]
        ),
        x_label: a.key.clone(),
        y_label: b.key.clone(),
        series,
    }
}
