//! Every range and compatibility check of a scene, and its conversion to SI [`Params`].

use super::{Lateral, Particles, Porosity2d, Scene, Stiffness};
use crate::error::{Error, Result};
use crate::math::Vec2;
use crate::params::*;
use crate::specimen::porosity;
use std::path::Path;

const KPA: f64 = 1.0e3;
/// Most particles a scene may ask for (about 1 GiB of state per test).
pub const MAX_PARTICLES: usize = 2_000_000;
/// Most steps a stage may be given.
const MAX_STAGE_STEPS: u64 = 1_000_000_000_000;
const MM: f64 = 1.0e-3;
/// Density of water [kg/m³].
const WATER_DENSITY: f64 = 1000.0;

/// Checks `scene` (read from `path`) and converts it to SI parameters.
pub fn validate(scene: &Scene, path: &Path) -> Result<Params> {
    let check = Checker { path };
    let m = &scene.material;
    check.positive("material.dry_density_g_cm3", m.dry_density_g_cm3)?;
    check.positive("material.specific_gravity", m.specific_gravity)?;
    check.positive("material.size_factor", m.size_factor)?;
    let void_ratio_3d = porosity::void_ratio(m.specific_gravity, m.dry_density_g_cm3);
    check.range_open(
        "material.dry_density_g_cm3",
        void_ratio_3d,
        0.0,
        f64::INFINITY,
        || {
            format!(
                "{} g/cm³ is at or above the grain density {} g/cm³",
                m.dry_density_g_cm3, m.specific_gravity
            )
        },
    )?;
    let porosity_2d = match &m.porosity_2d {
        Porosity2d::Table1 => porosity::table1_porosity_2d(m.dry_density_g_cm3).ok_or_else(|| {
            check.invalid(
                "material.porosity_2d",
                format!(
                    "Table1 has no entry for ρd = {} g/cm³ (it lists 1.4, 1.5, 1.6, 1.7); give Value(n2d) or Reconstructed(e_max: .., e_min: ..)",
                    m.dry_density_g_cm3
                ),
            )
        })?,
        Porosity2d::Value(n) => *n,
        Porosity2d::Reconstructed { e_max, e_min } => {
            if !(e_max > e_min && *e_min > 0.0) {
                return Err(check.invalid(
                    "material.porosity_2d",
                    format!("needs e_max > e_min > 0, got e_max = {e_max}, e_min = {e_min}"),
                ));
            }
            porosity::reconstructed_porosity_2d(void_ratio_3d, *e_max, *e_min)
        }
    };
    check.range_open("material.porosity_2d", porosity_2d, 0.0, 1.0, || {
        format!("2D porosity {porosity_2d} must lie in (0, 1)")
    })?;
    if m.psd.is_empty() {
        return Err(check.invalid("material.psd", "needs at least one size band".into()));
    }
    let total: f64 = m.psd.iter().map(|b| b.fraction).sum();
    let mut bands = Vec::with_capacity(m.psd.len());
    for (k, b) in m.psd.iter().enumerate() {
        let field = format!("material.psd[{k}]");
        if !(b.d_min_mm > 0.0 && b.d_max_mm >= b.d_min_mm && b.d_max_mm.is_finite()) {
            return Err(check.invalid(
                &field,
                format!(
                    "needs 0 < d_min_mm <= d_max_mm, got {} and {}",
                    b.d_min_mm, b.d_max_mm
                ),
            ));
        }
        if !(b.fraction >= 0.0 && b.fraction.is_finite()) {
            return Err(check.invalid(
                &format!("{field}.fraction"),
                format!("must be >= 0, got {}", b.fraction),
            ));
        }
        bands.push(Band {
            d_min: b.d_min_mm * MM * m.size_factor,
            d_max: b.d_max_mm * MM * m.size_factor,
            fraction: b.fraction / total,
        });
    }
    if !(total.is_finite() && total > 0.0) {
        return Err(check.invalid(
            "material.psd",
            format!("the fractions must add up to a finite number > 0, got {total}"),
        ));
    }
    let material = MaterialParams {
        grain_density: m.specific_gravity * WATER_DENSITY,
        void_ratio_3d,
        porosity_2d,
        bands,
    };

    let s = &scene.specimen;
    check.positive("specimen.width_mm", s.width_mm)?;
    check.positive("specimen.height_mm", s.height_mm)?;
    let (width, height) = (s.width_mm * MM, s.height_mm * MM);
    let particles = match &s.particles {
        Particles::Generate => None,
        Particles::FromCsv(file) => {
            let file = path.parent().unwrap_or(Path::new(".")).join(file);
            Some(read_particles(&file, width, height)?)
        }
    };
    let count = match &particles {
        Some(list) => list.len() as f64,
        None => {
            let d = material.mean_diameter();
            4.0 * width * height * (1.0 - porosity_2d) / (std::f64::consts::PI * d * d)
        }
    };
    if !(count.round() >= 1.0 && count <= MAX_PARTICLES as f64) {
        return Err(check.invalid(
            "specimen",
            format!(
                "gives {count:.3e} particles (Eq. 7); between 1 and {MAX_PARTICLES} are allowed: check width_mm, height_mm, size_factor and psd"
            ),
        ));
    }

    let c = &scene.contact;
    let stiffness = match c.stiffness {
        Stiffness::Deformability { emod_kpa, kratio } => {
            check.positive("contact.stiffness.emod_kpa", emod_kpa)?;
            check.positive("contact.stiffness.kratio", kratio)?;
            StiffnessModel::Deformability {
                emod: emod_kpa * KPA,
                kratio,
            }
        }
        Stiffness::Direct {
            kn_n_per_m,
            ks_n_per_m,
        } => {
            check.positive("contact.stiffness.kn_n_per_m", kn_n_per_m)?;
            check.non_negative("contact.stiffness.ks_n_per_m", ks_n_per_m)?;
            StiffnessModel::Direct {
                kn: kn_n_per_m,
                ks: ks_n_per_m,
            }
        }
    };
    check.non_negative("contact.fric", c.fric)?;
    check.non_negative("contact.bond.cb_tens_kpa", c.bond.cb_tens_kpa)?;
    check.non_negative("contact.bond.cb_shears_kpa", c.bond.cb_shears_kpa)?;
    check.range_closed("contact.bond.bond_rate", c.bond.bond_rate, 0.0, 1.0)?;
    check.non_negative("contact.bond.bonding_gap_ratio", c.bond.bonding_gap_ratio)?;
    check.range_half_open("contact.damping.local", c.damping.local, 0.0, 1.0)?;
    // Beyond critical damping the explicit dashpot needs a smaller step than dt_crit.
    check.range_closed(
        "contact.damping.viscous_normal",
        c.damping.viscous_normal,
        0.0,
        1.0,
    )?;
    check.range_closed(
        "contact.damping.viscous_shear",
        c.damping.viscous_shear,
        0.0,
        1.0,
    )?;
    let law = ContactLaw {
        stiffness,
        fric: c.fric,
        cb_tens: c.bond.cb_tens_kpa * KPA,
        cb_shears: c.bond.cb_shears_kpa * KPA,
        viscous_normal: c.damping.viscous_normal,
        viscous_shear: c.damping.viscous_shear,
        local_damping: c.damping.local,
    };
    let bonding = BondingParams {
        rate: c.bond.bond_rate,
        gap_ratio: c.bond.bonding_gap_ratio,
    };

    let b = &scene.boundary;
    check.non_negative("boundary.platen_friction", b.platen_friction)?;
    let lateral = match &b.lateral {
        Lateral::Membrane(mem) => {
            let diameter = match mem.disc_diameter_mm {
                Some(d) => {
                    check.positive("boundary.lateral.disc_diameter_mm", d)?;
                    d * MM
                }
                None => material.min_diameter(),
            };
            check.positive(
                "boundary.lateral.link_stiffness_n_per_m",
                mem.link_stiffness_n_per_m,
            )?;
            check.non_negative("boundary.lateral.friction", mem.friction)?;
            check.range_closed(
                "boundary.lateral.damping_ratio",
                mem.damping_ratio,
                0.0,
                1.0,
            )?;
            let discs = height / diameter + 2.0;
            if discs > MAX_PARTICLES as f64 {
                return Err(check.invalid(
                    "boundary.lateral.disc_diameter_mm",
                    format!("gives {discs:.3e} membrane discs per side; at most {MAX_PARTICLES}"),
                ));
            }
            LateralParams::Membrane {
                radius: 0.5 * diameter,
                link_stiffness: mem.link_stiffness_n_per_m,
                friction: mem.friction,
                damping: mem.damping_ratio,
            }
        }
        Lateral::RigidWalls { friction } => {
            check.non_negative("boundary.lateral.friction", *friction)?;
            LateralParams::RigidWalls {
                friction: *friction,
            }
        }
    };

    let p = &scene.protocol;
    if p.confining_kpa.is_empty() {
        return Err(check.invalid(
            "protocol.confining_kpa",
            "needs at least one confining pressure".into(),
        ));
    }
    for (k, &s3) in p.confining_kpa.iter().enumerate() {
        let field = format!("protocol.confining_kpa[{k}]");
        check.non_negative(&field, s3)?;
        if p.confining_kpa[..k].contains(&s3) {
            return Err(check.invalid(&field, format!("{s3} kPa is listed twice")));
        }
    }
    check.positive("protocol.loading_rate_m_s", p.loading_rate_m_s)?;
    check.range_open("protocol.final_strain", p.final_strain, 0.0, 0.9, || {
        format!("must lie in (0, 0.9), got {}", p.final_strain)
    })?;
    if let Some(f) = p.post_peak_stop {
        check.range_open("protocol.post_peak_stop", f, 0.0, 1.0, || {
            format!("must lie in (0, 1) (a fraction of the peak q), got {f}")
        })?;
    }
    check.range_open(
        "protocol.record_strain_interval",
        p.record_strain_interval,
        0.0,
        p.final_strain,
        || {
            format!(
                "must lie in (0, final_strain = {}), got {}",
                p.final_strain, p.record_strain_interval
            )
        },
    )?;
    check.non_negative("protocol.loading_ramp_transits", p.loading_ramp_transits)?;
    check.positive(
        "protocol.consolidation_stress_tol",
        p.consolidation_stress_tol,
    )?;
    check.positive("protocol.consolidation_ratio", p.consolidation_ratio)?;
    if !(1..=MAX_STAGE_STEPS).contains(&p.max_stage_steps) {
        return Err(check.invalid(
            "protocol.max_stage_steps",
            format!(
                "must lie in [1, {MAX_STAGE_STEPS}], got {}",
                p.max_stage_steps
            ),
        ));
    }
    check.range_open(
        "protocol.servo_gain",
        p.servo_gain,
        0.0,
        1.0 + 1e-12,
        || format!("must lie in (0, 1], got {}", p.servo_gain),
    )?;
    check.positive("protocol.servo_max_velocity_m_s", p.servo_max_velocity_m_s)?;
    let [lo, hi] = p.modulus_window;
    if !(0.0 <= lo && lo < hi && hi <= 1.0) {
        return Err(check.invalid(
            "protocol.modulus_window",
            format!("needs 0 <= low < high <= 1, got [{lo}, {hi}]"),
        ));
    }
    let protocol = ProtocolParams {
        test: p.test,
        confining: p.confining_kpa.iter().map(|s| s * KPA).collect(),
        loading_rate: p.loading_rate_m_s,
        loading_ramp_transits: p.loading_ramp_transits,
        final_strain: p.final_strain,
        post_peak_stop: p.post_peak_stop,
        record_interval: p.record_strain_interval,
        consolidation_stress_tol: p.consolidation_stress_tol,
        consolidation_ratio: p.consolidation_ratio,
        max_stage_steps: p.max_stage_steps,
        servo: ServoParams {
            gain: p.servo_gain,
            max_velocity: p.servo_max_velocity_m_s,
        },
        modulus_window: p.modulus_window,
    };

    let n = &scene.numerics;
    // Central differences are stable up to √2 sqrt(m/k) for a pair and 2/√3 for the coupled
    // shear–rotation mode at kratio 1: beyond 1 the run can blow up.
    check.range_open("numerics.dt_safety", n.dt_safety, 0.0, 1.0 + 1e-12, || {
        format!("must lie in (0, 1], got {}", n.dt_safety)
    })?;
    check.positive("numerics.verlet_skin_ratio", n.verlet_skin_ratio)?;
    check.positive("numerics.density_scaling", n.density_scaling)?;
    check.positive("numerics.max_overlap_ratio", n.max_overlap_ratio)?;
    if let Some(dt) = n.dt_s {
        check.positive("numerics.dt_s", dt)?;
    }
    let numerics = NumericsParams {
        dt_safety: n.dt_safety,
        fixed_dt: n.dt_s,
        skin_ratio: n.verlet_skin_ratio,
        density_scaling: n.density_scaling,
        max_overlap_ratio: n.max_overlap_ratio,
    };

    Ok(Params {
        name: scene.name.clone(),
        seed: scene.seed,
        material,
        specimen: SpecimenParams {
            width,
            height,
            particles,
        },
        generation: generation(&check, &scene.generation)?,
        law,
        bonding,
        boundary: BoundaryParams {
            lateral,
            platen_friction: b.platen_friction,
        },
        protocol,
        numerics,
        output: scene.output.clone(),
    })
}

/// The `generation` section (SPEC §1).
fn generation(check: &Checker, g: &super::Generation) -> Result<GenerationParams> {
    check.positive("generation.stress_kpa", g.stress_kpa)?;
    let fraction = |field: &str, v: f64| {
        check.range_open(field, v, 0.0, 1.0, || {
            format!("must lie in (0, 1), got {v}")
        })
    };
    fraction("generation.stress_tolerance", g.stress_tolerance)?;
    check.positive("generation.friction_start", g.friction_start)?;
    fraction("generation.friction_factor", g.friction_factor)?;
    check.range_half_open(
        "generation.friction_min",
        g.friction_min,
        0.0,
        g.friction_start,
    )?;
    fraction("generation.porosity_tolerance", g.porosity_tolerance)?;
    fraction("generation.equilibrium_ratio", g.equilibrium_ratio)?;
    check.range_closed("generation.floater_limit", g.floater_limit, 0.0, 1.0)?;
    Ok(GenerationParams {
        stress: g.stress_kpa * KPA,
        stress_tolerance: g.stress_tolerance,
        friction_start: g.friction_start,
        friction_factor: g.friction_factor,
        friction_min: g.friction_min,
        porosity_tolerance: g.porosity_tolerance,
        equilibrium_ratio: g.equilibrium_ratio,
        floater_limit: g.floater_limit,
        fixed_rotation: g.fixed_rotation,
    })
}

/// Reads `x_m,y_m,radius_m` rows; every disc must lie inside the box, give or take less than
/// half its radius of overlap with a wall.
fn read_particles(file: &Path, width: f64, height: f64) -> Result<Vec<(Vec2, f64)>> {
    let text = std::fs::read_to_string(file).map_err(|e| Error::io(file, e))?;
    let bad = |line: usize, reason: String| Error::CsvFile {
        path: file.to_path_buf(),
        line,
        reason,
    };
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, header)) if header.trim().replace(' ', "") == "x_m,y_m,radius_m" => {}
        _ => {
            return Err(bad(
                1,
                "the first line must be the header x_m,y_m,radius_m".into(),
            ));
        }
    }
    let mut discs = Vec::new();
    for (k, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let values: Vec<f64> = line
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|e| bad(k + 1, format!("not three numbers: {e}")))?;
        let [x, y, r] = values[..] else {
            return Err(bad(
                k + 1,
                format!("expected 3 columns, found {}", values.len()),
            ));
        };
        if !(r > 0.0 && r.is_finite()) {
            return Err(bad(k + 1, format!("radius_m must be > 0, got {r}")));
        }
        // Centres inside; a packing pressed against its walls overlaps them a little.
        let inside = |c: f64, len: f64| c - 0.5 * r >= 0.0 && c + 0.5 * r <= len;
        if !(inside(x, width) && inside(y, height)) {
            return Err(bad(
                k + 1,
                format!(
                    "disc ({x}, {y}, r = {r}) is not inside the box [0, {width}] × [0, {height}] m (overlapping a wall by half its radius or more)"
                ),
            ));
        }
        discs.push((Vec2::new(x, y), r));
    }
    if discs.is_empty() {
        return Err(bad(1, "no particles".into()));
    }
    Ok(discs)
}

/// Range checks that name the scene file and field.
struct Checker<'a> {
    path: &'a Path,
}

impl Checker<'_> {
    fn invalid(&self, field: &str, reason: String) -> Error {
        Error::Invalid {
            path: self.path.to_path_buf(),
            field: field.into(),
            reason,
        }
    }

    fn positive(&self, field: &str, v: f64) -> Result<()> {
        if v > 0.0 && v.is_finite() {
            Ok(())
        } else {
            Err(self.invalid(field, format!("must be a finite number > 0, got {v}")))
        }
    }

    fn non_negative(&self, field: &str, v: f64) -> Result<()> {
        if v >= 0.0 && v.is_finite() {
            Ok(())
        } else {
            Err(self.invalid(field, format!("must be a finite number >= 0, got {v}")))
        }
    }

    fn range_closed(&self, field: &str, v: f64, lo: f64, hi: f64) -> Result<()> {
        if (lo..=hi).contains(&v) {
            Ok(())
        } else {
            Err(self.invalid(field, format!("must lie in [{lo}, {hi}], got {v}")))
        }
    }

    fn range_half_open(&self, field: &str, v: f64, lo: f64, hi: f64) -> Result<()> {
        if (lo..hi).contains(&v) {
            Ok(())
        } else {
            Err(self.invalid(field, format!("must lie in [{lo}, {hi}), got {v}")))
        }
    }

    fn range_open(
        &self,
        field: &str,
        v: f64,
        lo: f64,
        hi: f64,
        reason: impl FnOnce() -> String,
    ) -> Result<()> {
        if v > lo && v < hi {
            Ok(())
        } else {
            Err(self.invalid(field, reason()))
        }
    }
}
