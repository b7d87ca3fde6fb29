//! Figures of a finished run, as SVG and PNG: deviatoric stress and volumetric strain against
//! axial strain for every σ3, and the Mohr circles at failure with the fitted envelope.

use crate::error::{Error, Result};
use crate::records::Record;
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
    if dir.join("curves.csv").exists() {
        return plot_run(dir);
    }
    let mut cases: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| Error::io(dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("curves.csv").exists())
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
    let records = read_curves(&dir.join("curves.csv"))?;
    let mut tests: Vec<(f64, Vec<&Record>)> = Vec::new();
    for r in &records {
        match tests.iter_mut().find(|(s3, _)| *s3 == r.confining_kpa) {
            Some((_, rs)) => rs.push(r),
            None => tests.push((r.confining_kpa, vec![r])),
        }
    }
    let mut files = Vec::new();
    let curves = |pick: fn(&Record) -> f64| -> Vec<(String, Vec<(f64, f64)>)> {
        tests
            .iter()
            .map(|(s3, rs)| {
                let points = rs
                    .iter()
                    .map(|r| (100.0 * r.axial_strain, pick(r)))
                    .collect();
                (format!("σ3 = {s3} kPa"), points)
            })
            .collect()
    };
    let q = curves(|r| r.deviatoric_kpa);
    let v = curves(|r| 100.0 * r.volumetric_strain);
    let stress = Lines {
        title: "Deviatoric stress",
        y_label: "q [kPa]",
        series: &q,
    };
    let volume = Lines {
        title: "Volumetric strain (compression +)",
        y_label: "εv [%]",
        series: &v,
    };
    let envelope = read_envelope(&dir.join("summary.json"))?;
    for ext in ["svg", "png"] {
        let mut write = |name: &str, figure: &dyn Fn(&Path) -> Result<()>| -> Result<()> {
            let file = dir.join(format!("{name}.{ext}"));
            figure(&file)?;
            files.push(file);
            Ok(())
        };
        write("stress_strain", &|f| draw(f, &stress))?;
        write("volumetric", &|f| draw(f, &volume))?;
        if let Some(env) = &envelope {
            write("mohr", &|f| draw(f, env))?;
        }
    }
    Ok(files)
}

fn read_curves(path: &Path) -> Result<Vec<Record>> {
    let bad = |line: usize, reason: String| Error::CsvFile {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut reader = csv::Reader::from_path(path).map_err(|e| bad(1, e.to_string()))?;
    reader
        .deserialize()
        .enumerate()
        .map(|(k, r)| r.map_err(|e| bad(k + 2, e.to_string())))
        .collect()
}

/// Failure circles `(σ3, σ1f)` [kPa] and the envelope `(c, φ°)` from `summary.json`.
struct Envelope {
    circles: Vec<(f64, f64)>,
    cohesion: f64,
    phi_deg: f64,
}

fn read_envelope(path: &Path) -> Result<Option<Envelope>> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(None);
    };
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| Error::Invalid {
        path: path.to_path_buf(),
        field: "summary.json".into(),
        reason: e.to_string(),
    })?;
    let mc = &v["mohr_coulomb"];
    let (Some(cohesion), Some(phi_deg)) = (
        mc["cohesion_kpa"].as_f64(),
        mc["friction_angle_deg"].as_f64(),
    ) else {
        return Ok(None);
    };
    let circles = v["tests"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|t| {
            Some((
                t["confining_kpa"].as_f64()?,
                t["sigma1_at_strength_kpa"].as_f64()?,
            ))
        })
        .collect();
    Ok(Some(Envelope {
        circles,
        cohesion,
        phi_deg,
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
fn draw(file: &Path, figure: &impl Figure) -> Result<()> {
    let failed = |e: String| Error::Io {
        path: file.to_path_buf(),
        source: std::io::Error::other(e),
    };
    if file.extension().is_some_and(|e| e == "svg") {
        let area = SVGBackend::new(file, SIZE).into_drawing_area();
        figure.paint(&area).map_err(failed)?;
        area.present().map_err(|e| failed(e.to_string()))
    } else {
        let area = BitMapBackend::new(file, SIZE).into_drawing_area();
        figure.paint(&area).map_err(failed)?;
        area.present().map_err(|e| failed(e.to_string()))
    }
}

/// Curves against axial strain, one per σ3.
struct Lines<'a> {
    title: &'a str,
    y_label: &'a str,
    series: &'a [(String, Vec<(f64, f64)>)],
}

impl Figure for Lines<'_> {
    fn paint<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), String> {
        lines(
            area,
            self.title,
            "axial strain [%]",
            self.y_label,
            self.series,
        )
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

/// One line per series, with a legend.
fn lines<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> std::result::Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    area.fill(&WHITE).map_err(e)?;
    let all = series.iter().flat_map(|(_, p)| p.iter());
    let (x_max, y_min, y_max) = all.fold((0.0f64, 0.0f64, 0.0f64), |(a, b, c), &(x, y)| {
        (a.max(x), b.min(y), c.max(y))
    });
    let pad = 0.05 * (y_max - y_min).max(1e-9);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..x_max.max(1e-9), (y_min - pad)..(y_max + pad))
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .draw()
        .map_err(e)?;
    for (k, (name, points)) in series.iter().enumerate() {
        let color = Palette99::pick(k).to_rgba();
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                color.stroke_width(2),
            ))
            .map_err(e)?
            .label(name.as_str())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2)));
    }
    chart
        .configure_series_labels()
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
