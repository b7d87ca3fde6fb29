//! Figures of a finished run, as SVG and PNG: deviatoric stress and volumetric strain against
//! axial strain for every σ3, and the Mohr circles at failure with the fitted envelope.

use crate::error::{Error, Result};
use crate::output::folders::RunFolder;
use crate::records::Record;
use crate::tables;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Pixel size of every figure.
const SIZE: (u32, u32) = (900, 600);

/// Where a TrueType font for the labels is looked for, after `$LOESS_DEM_FONT`.
const FONTS: [&str; 5] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/System/Library/Fonts/Supplemental/Arial.ttf",
    "C:\\Windows\\Fonts\\arial.ttf",
];

/// Registers the label font once: the first of `$LOESS_DEM_FONT` and [`FONTS`] that loads.
fn register_font() -> Result<()> {
    static FONT: std::sync::OnceLock<std::result::Result<(), String>> = std::sync::OnceLock::new();
    FONT.get_or_init(|| {
        let candidates = std::env::var("LOESS_DEM_FONT")
            .into_iter()
            .chain(FONTS.map(String::from));
        for path in candidates {
            if let Ok(bytes) = std::fs::read(&path) {
                // plotters keeps fonts for the life of the program.
                let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                if plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok() {
                    return Ok(());
                }
            }
        }
        Err(format!(
            "no TrueType font found for the labels (tried {}); set LOESS_DEM_FONT to a .ttf file",
            FONTS.join(", ")
        ))
    })
    .clone()
    .map_err(|reason| Error::Invalid {
        path: PathBuf::from("LOESS_DEM_FONT"),
        field: "font".into(),
        reason,
    })
}

/// Draws the figures of the run in `dir` (or of every case of a sweep in `dir`); returns the
/// files written.
pub fn plot(dir: &Path) -> Result<Vec<PathBuf>> {
    register_font()?;
    if RunFolder::new(dir).curves().exists() {
        return plot_run(dir);
    }
    let mut cases: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| Error::io(dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| RunFolder::new(p).curves().exists())
        .collect();
    cases.sort();
    if cases.is_empty() {
        return Err(Error::Invalid {
            path: dir.to_path_buf(),
            field: "DIR".into(),
            reason: "holds no curves.csv (a run's folder) nor case folders with one (a sweep's)"
                .into(),
        });
    }
    let mut files = Vec::new();
    for case in cases {
        files.extend(plot_run(&case)?);
    }
    Ok(files)
}

/// The figures of one run folder.
fn plot_run(dir: &Path) -> Result<Vec<PathBuf>> {
    let run = RunFolder::new(dir);
    let records = read_curves(&run.curves())?;
    let tests = by_test(&records);
    let curves = |pick: fn(&Record) -> f64| -> Vec<Series> {
        tests
            .iter()
            .enumerate()
            .map(|(k, (s3, rs))| Series {
                name: format!("σ3 = {s3} kPa"),
                points: rs
                    .iter()
                    .map(|r| (100.0 * r.axial_strain, pick(r)))
                    .collect(),
                style: Style::Line,
                colour: k,
            })
            .collect()
    };
    let mut files = stress_strain(
        &run.figure("stress_strain"),
        "Deviatoric stress",
        curves(|r| r.deviatoric_kpa),
    )?;
    files.extend(draw_charts(
        &run.figure("volumetric"),
        &[Chart {
            title: "Volumetric strain (compression +)".into(),
            x_label: STRAIN.into(),
            y_label: "εv [%]".into(),
            series: curves(|r| 100.0 * r.volumetric_strain),
        }],
    )?);
    if let Some(env) = read_envelope(&run.summary())? {
        for ext in ["svg", "png"] {
            let file = run.figure("mohr").with_extension(ext);
            draw(&file, SIZE, &env)?;
            files.push(file);
        }
    }
    Ok(files)
}

/// The records of each test (σ3) of a run, in the order the tests first appear.
pub fn by_test(records: &[Record]) -> Vec<(f64, Vec<&Record>)> {
    let mut tests: Vec<(f64, Vec<&Record>)> = Vec::new();
    for r in records {
        match tests.iter_mut().find(|(s3, _)| *s3 == r.confining_kpa) {
            Some((_, rs)) => rs.push(r),
            None => tests.push((r.confining_kpa, vec![r])),
        }
    }
    tests
}

/// Label of the axial-strain axis.
const STRAIN: &str = "axial strain [%]";

/// Draws deviatoric stress–strain curves into `stem`.svg and `stem`.png.
pub fn stress_strain(stem: &Path, title: &str, series: Vec<Series>) -> Result<Vec<PathBuf>> {
    draw_charts(
        stem,
        &[Chart {
            title: title.into(),
            x_label: STRAIN.into(),
            y_label: "q [kPa]".into(),
            series,
        }],
    )
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    /// A line through the points.
    Line,
    /// Crosses only.
    Markers,
    /// Circles only.
    Points,
    /// A line with a marker at each point.
    LineMarkers,
    /// Separate segments, between points 0 and 1, 2 and 3, ... (a contour).
    Segments,
}

/// A named set of points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// The points, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// How to draw them.
    pub style: Style,
    /// Index in the colour palette (ours and the paper's of one case share a colour).
    pub colour: usize,
}

/// One panel: axes, title and series.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// Caption.
    pub title: String,
    /// Horizontal axis label.
    pub x_label: String,
    /// Vertical axis label.
    pub y_label: String,
    /// What is drawn.
    pub series: Vec<Series>,
}

/// Draws `charts` side by side into `stem`.svg and `stem`.png; returns the two files.
pub fn draw_charts(stem: &Path, charts: &[Chart]) -> Result<Vec<PathBuf>> {
    register_font()?;
    let size = (SIZE.0 * charts.len().max(1) as u32, SIZE.1);
    ["svg", "png"]
        .into_iter()
        .map(|ext| {
            let file = stem.with_extension(ext);
            draw(&file, size, &Panels(charts))?;
            Ok(file)
        })
        .collect()
}

/// Charts laid out in one row.
struct Panels<'a>(&'a [Chart]);

impl Figure for Panels<'_> {
    fn paint<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), String> {
        let areas = area.split_evenly((1, self.0.len().max(1)));
        self.0
            .iter()
            .zip(&areas)
            .try_for_each(|(chart, area)| lines(area, chart))
    }
}

/// Reads the records of a `curves.csv`.
pub fn read_curves(path: &Path) -> Result<Vec<Record>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    (tables::reader(&text).deserialize())
        .map(|r| r.map_err(|e| tables::error(path, e, 0)))
        .collect()
}

/// The records of each test of a `curves.csv`, in the order the tests first appear.
pub fn read_tests(path: &Path) -> Result<Vec<Vec<Record>>> {
    let records = read_curves(path)?;
    let tests = by_test(&records).into_iter();
    Ok(tests
        .map(|(_, r)| r.into_iter().cloned().collect())
        .collect())
}

/// Failure circles `(σ3, σ1f)` [kPa] and the envelope `(c, φ°)` from `summary.json`.
struct Envelope {
    circles: Vec<(f64, f64)>,
    cohesion: f64,
    phi_deg: f64,
}

fn read_envelope(path: &Path) -> Result<Option<Envelope>> {
    if !path.exists() {
        return Ok(None);
    }
    let summary = crate::report::Summary::read(path)?;
    Ok(summary.mohr_coulomb.map(|mc| Envelope {
        circles: summary
            .tests
            .iter()
            .map(|t| (t.confining_kpa, t.sigma1_at_strength_kpa))
            .collect(),
        cohesion: mc.cohesion_kpa,
        phi_deg: mc.friction_angle_deg,
    }))
}

/// Something drawable on any plotters backend.
trait Figure {
    fn paint<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), String>;
}

/// Renders `figure` into `file` with the backend its extension names.
fn draw(file: &Path, size: (u32, u32), figure: &impl Figure) -> Result<()> {
    let failed = |e: String| Error::Io {
        path: file.to_path_buf(),
        source: std::io::Error::other(e),
    };
    if file.extension().is_some_and(|e| e == "svg") {
        let area = SVGBackend::new(file, size).into_drawing_area();
        figure.paint(&area).map_err(failed)?;
        area.present().map_err(|e| failed(e.to_string()))
    } else {
        let area = BitMapBackend::new(file, size).into_drawing_area();
        figure.paint(&area).map_err(failed)?;
        area.present().map_err(|e| failed(e.to_string()))
    }
}

impl Figure for Envelope {
    fn paint<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), String> {
        mohr(area, self)
    }
}

/// One chart: every series with its style, and a legend.
fn lines<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
) -> std::result::Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    area.fill(&WHITE).map_err(e)?;
    let all = chart.series.iter().flat_map(|s| s.points.iter());
    let (x_min, x_max, y_min, y_max) = all.fold((0.0f64, 0.0f64, 0.0f64, 0.0f64), |b, &(x, y)| {
        (b.0.min(x), b.1.max(x), b.2.min(y), b.3.max(y))
    });
    let pad = |lo: f64, hi: f64| 0.05 * (hi - lo).max(1e-9);
    let (px, py) = (pad(x_min, x_max), pad(y_min, y_max));
    let x_lo = if x_min < 0.0 { x_min - px } else { 0.0 };
    let mut plot = ChartBuilder::on(area)
        .caption(&chart.title, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x_lo..(x_max + px), (y_min - py)..(y_max + py))
        .map_err(e)?;
    plot.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .draw()
        .map_err(e)?;
    for s in &chart.series {
        let color = Palette99::pick(s.colour).to_rgba();
        let points = s.points.iter().copied();
        let drawn = match s.style {
            Style::Line => plot.draw_series(LineSeries::new(points, color.stroke_width(2))),
            Style::Markers => {
                plot.draw_series(points.map(|p| Cross::new(p, 6, color.stroke_width(2))))
            }
            Style::Points => {
                plot.draw_series(points.map(|p| Circle::new(p, 4, color.stroke_width(2))))
            }
            Style::LineMarkers => {
                plot.draw_series(LineSeries::new(points, color.stroke_width(2)).point_size(4))
            }
            Style::Segments => plot.draw_series(
                (s.points.chunks_exact(2)).map(|c| PathElement::new(c, color.stroke_width(2))),
            ),
        };
        let style = s.style;
        let drawn = drawn.map_err(e)?;
        // A series without a name continues the one before it in the legend.
        if s.name.is_empty() {
            continue;
        }
        drawn
            .label(s.name.as_str())
            .legend(move |(x, y)| -> DynElement<'static, DB, (i32, i32)> {
                let stroke = color.stroke_width(2);
                match style {
                    Style::Markers => Cross::new((x + 10, y), 5, stroke).into_dyn(),
                    Style::Points => Circle::new((x + 10, y), 4, stroke).into_dyn(),
                    Style::Line | Style::LineMarkers | Style::Segments => {
                        PathElement::new([(x, y), (x + 20, y)], stroke).into_dyn()
                    }
                }
            });
    }
    plot.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(e)
}

/// Mohr circles at failure and the envelope `τ = c + σ tan φ`.
fn mohr<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    env: &Envelope,
) -> std::result::Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    area.fill(&WHITE).map_err(e)?;
    let s_max = env.circles.iter().map(|c| c.1).fold(1.0, f64::max) * 1.05;
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!(
                "Mohr circles: c = {:.1} kPa, φ = {:.2}°",
                env.cohesion, env.phi_deg
            ),
            ("sans-serif", 24),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..s_max, 0.0..0.6 * s_max)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("normal stress σ [kPa]")
        .y_desc("shear stress τ [kPa]")
        .draw()
        .map_err(e)?;
    for (k, &(s3, s1)) in env.circles.iter().enumerate() {
        let (centre, radius) = (0.5 * (s1 + s3), 0.5 * (s1 - s3));
        let arc = (0..=180).map(|d| {
            let a = (d as f64).to_radians();
            (centre + radius * a.cos(), radius * a.sin())
        });
        let color = Palette99::pick(k).to_rgba();
        chart
            .draw_series(LineSeries::new(arc, color.stroke_width(2)))
            .map_err(e)?;
    }
    let tan = env.phi_deg.to_radians().tan();
    chart
        .draw_series(LineSeries::new(
            [(0.0, env.cohesion), (s_max, env.cohesion + s_max * tan)],
            BLACK.stroke_width(2),
        ))
        .map_err(e)?;
    Ok(())
}
