//! A study's sweep beside the paper's table: one row per case, the fitted lines, the figure.

use super::{Quantity, Study, reference};
use crate::analysis::fit_line;
use crate::error::{Error, Result};
use crate::output::plot::{Chart, Series, Style};
use crate::sweep::{CaseResult, SweepReport};

/// One case: its swept values, our value and the paper's for each of the study's quantities.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Case index in the sweep.
    pub case: usize,
    /// Swept values, in the sweep's key order.
    pub values: Vec<f64>,
    /// Our value of each quantity (`None` if the case failed or has no such value).
    pub ours: Vec<Option<f64>>,
    /// The paper's value of each quantity, where a table holds it.
    pub paper: Vec<Option<f64>>,
}

/// A least-squares line `y = slope x + intercept` through one series.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// Series name, with "ours" or "paper".
    pub series: String,
    /// Slope.
    pub slope: f64,
    /// Intercept.
    pub intercept: f64,
    /// Coefficient of determination.
    pub r2: f64,
}

/// A series of a figure: its name, our points and the paper's.
type Pair = (String, Vec<(f64, f64)>, Vec<(f64, f64)>);

/// The whole comparison of a study.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The study.
    pub study: &'static Study,
    /// Swept keys.
    pub keys: Vec<String>,
    /// One row per case, by case index.
    pub rows: Vec<Row>,
}

/// Our value of `q` in a case's result.
fn ours(c: &CaseResult, q: Quantity) -> Option<f64> {
    if c.error.is_some() {
        return None;
    }
    match q {
        Quantity::Modulus => c.modulus_kpa,
        Quantity::Strength => c.strength_kpa.first().copied(),
        Quantity::Cohesion => c.cohesion_kpa,
        Quantity::FrictionAngle => c.friction_angle_deg,
        Quantity::Minutes => Some(c.wall_seconds / 60.0),
    }
}

/// Puts the sweep `report` of `study` beside the paper's tables.
pub fn compare(study: &'static Study, report: &SweepReport) -> Result<Comparison> {
    if report.keys != study.keys {
        return Err(Error::Invalid {
            path: "sweep.json".into(),
            field: "keys".into(),
            reason: format!(
                "study {} sweeps {:?}, in that order; this sweep has {:?}",
                study.id, study.keys, report.keys
            ),
        });
    }
    let rows = report
        .cases
        .iter()
        .map(|c| {
            let paper = study
                .quantities
                .iter()
                .map(|&q| reference::lookup(study.references, &report.keys, &c.case.values, q))
                .collect::<Result<_>>()?;
            Ok(Row {
                case: c.case.index,
                values: c.case.values.clone(),
                ours: study.quantities.iter().map(|&q| ours(c, q)).collect(),
                paper,
            })
        })
        .collect::<Result<_>>()?;
    Ok(Comparison {
        study,
        keys: report.keys.clone(),
        rows,
    })
}

impl Comparison {
    /// Column names of [`Self::csv`].
    fn header(&self) -> Vec<String> {
        let mut h = vec!["case".to_string()];
        h.extend(self.keys.iter().cloned());
        for q in self.study.quantities {
            let n = q.name();
            h.extend([
                format!("{n}_ours"),
                format!("{n}_paper"),
                format!("{n}_ratio"),
            ]);
        }
        h
    }

    /// The cells of every row, as text (empty where a value is missing).
    fn cells(&self) -> Vec<Vec<String>> {
        let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.4}"));
        self.rows
            .iter()
            .map(|r| {
                let mut cells = vec![r.case.to_string()];
                cells.extend(r.values.iter().map(|v| v.to_string()));
                for (o, p) in r.ours.iter().zip(&r.paper) {
                    let ratio = o.zip(*p).map(|(o, p)| o / p);
                    cells.extend([opt(*o), opt(*p), opt(ratio)]);
                }
                cells
            })
            .collect()
    }

    /// The table as CSV: swept values, then ours, the paper's and their ratio per quantity.
    pub fn csv(&self) -> String {
        std::iter::once(self.header())
            .chain(self.cells())
            .map(|r| r.join(",") + "\n")
            .collect()
    }

    /// The table in Markdown, as `docs/reproduction.md` shows it: the swept values, then
    /// ours and the paper's for each quantity.
    pub fn markdown(&self) -> String {
        let mut head = self.keys.clone();
        for q in self.study.quantities {
            head.extend([format!("{} ours", q.name()), format!("{} paper", q.name())]);
        }
        let rule = vec!["---"; head.len()].join(" | ");
        let mut out = format!("| {} |\n| {rule} |\n", head.join(" | "));
        let opt = |v: &Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.4}"));
        for r in &self.rows {
            let mut cells: Vec<String> = r.values.iter().map(|v| v.to_string()).collect();
            for (o, p) in r.ours.iter().zip(&r.paper) {
                cells.extend([opt(o), opt(p)]);
            }
            out += &format!("| {} |\n", cells.join(" | "));
        }
        out
    }

    /// The same table aligned for a terminal, with the fitted lines under it.
    pub fn text(&self) -> String {
        let rows: Vec<Vec<String>> = std::iter::once(self.header()).chain(self.cells()).collect();
        let widths: Vec<usize> = (0..rows[0].len())
            .map(|k| rows.iter().map(|r| r[k].chars().count()).max().unwrap_or(0))
            .collect();
        let mut out = format!("{}\n", self.study.title);
        for r in &rows {
            let line: Vec<String> = r
                .iter()
                .zip(&widths)
                .map(|(c, w)| format!("{c:>w$}"))
                .collect();
            out += &(line.join("  ") + "\n");
        }
        for f in self.fits() {
            out += &format!(
                "fit {}: {} = {:.4} x + {:.4}, R² = {:.4}\n",
                f.series,
                self.study.quantities[0].name(),
                f.slope,
                f.intercept,
                f.r2
            );
        }
        out
    }

    /// The points of quantity `k`, ours and the paper's, per series of the study's layout.
    fn series(&self, k: usize) -> Vec<Pair> {
        let mut out: Vec<Pair> = Vec::new();
        for r in &self.rows {
            for (name, x) in (self.study.layout)(&r.values) {
                let at = match out.iter().position(|s| s.0 == name) {
                    Some(at) => at,
                    None => {
                        out.push((name, Vec::new(), Vec::new()));
                        out.len() - 1
                    }
                };
                if let Some(y) = r.ours[k] {
                    out[at].1.push((x, y));
                }
                if let Some(y) = r.paper[k] {
                    out[at].2.push((x, y));
                }
            }
        }
        for s in &mut out {
            s.1.sort_by(|a, b| a.0.total_cmp(&b.0));
            s.2.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        out
    }

    /// Least-squares lines of the first quantity against the parameter, per series, ours and
    /// the paper's, when the paper reports one (Tables 2 and 5).
    pub fn fits(&self) -> Vec<Fit> {
        if !self.study.linear_fit {
            return Vec::new();
        }
        let mut fits = Vec::new();
        for (name, ours, paper) in self.series(0) {
            for (who, points) in [("ours", ours), ("paper", paper)] {
                if let Some((slope, intercept, r2)) = fit_line(&points) {
                    fits.push(Fit {
                        series: label(&name, who),
                        slope,
                        intercept,
                        r2,
                    });
                }
            }
        }
        fits
    }

    /// One chart per quantity: ours as lines with markers, the paper's as crosses.
    pub fn charts(&self) -> Vec<Chart> {
        (0..self.study.quantities.len())
            .map(|k| {
                let fitted = self.study.linear_fit && k == 0;
                let mut series = Vec::new();
                for (colour, (name, ours, paper)) in self.series(k).into_iter().enumerate() {
                    let style = if fitted {
                        Style::Points
                    } else {
                        Style::LineMarkers
                    };
                    for (who, points, style) in
                        [("ours", ours, style), ("paper", paper, Style::Markers)]
                    {
                        if points.is_empty() {
                            continue;
                        }
                        if fitted && let Some(line) = fitted_line(&points) {
                            series.push(Series {
                                name: label(&name, &format!("{who}, fit")),
                                points: line,
                                style: Style::Line,
                                colour,
                            });
                        }
                        series.push(Series {
                            name: label(&name, who),
                            points,
                            style,
                            colour,
                        });
                    }
                }
                Chart {
                    title: "ours: circles, the paper's: crosses".into(),
                    x_label: self.study.x_label.into(),
                    y_label: self.study.quantities[k].label().into(),
                    series,
                }
            })
            .collect()
    }
}

/// The least-squares line through `points`, drawn across their range.
fn fitted_line(points: &[(f64, f64)]) -> Option<Vec<(f64, f64)>> {
    let (slope, intercept, _) = fit_line(points)?;
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
    Some([lo, hi].map(|x| (x, slope * x + intercept)).to_vec())
}

/// "BR 0.8, ours", or just "ours" for a study with one series.
fn label(series: &str, who: &str) -> String {
    if series.is_empty() {
        who.to_string()
    } else {
        format!("{series}, {who}")
    }
}
