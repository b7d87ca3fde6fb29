//! What `check` shows of a scene before it runs: the quantities it resolves to (counts,
//! sizes, porosity, time step) and its estimated steps, memory and core time.

use crate::error::Result;
use crate::math::DIM;
use crate::params::Params;
use crate::scene::estimate::Estimate;
use crate::units::{to_kpa, to_mm};

/// What `check` prints: what the run will use (counts, sizes, porosity, time step) and its
/// estimated steps, memory and core time. An imported packing is built to give its own
/// porosity, sizes and the time step its first step takes.
pub fn describe(p: &Params) -> Result<String> {
    let m = &p.material;
    let e = Estimate::of(p);
    let (porosity, mean_d, r_min, r_max, dt_crit, dt_note) = match &p.specimen.particles {
        Some(list) => {
            let mut world = crate::specimen::build(p)?.world;
            let mean_radius = world.discs.mean_grain_radius();
            let sp = crate::protocol::step_params(p, mean_radius);
            crate::step::StepPipeline::new().refresh(&mut world, &sp, sp.skin);
            let radii = list.iter().map(|&(_, r)| r);
            (
                world.porosity(),
                2.0 * mean_radius,
                radii.clone().fold(f64::INFINITY, f64::min),
                radii.fold(0.0, f64::max),
                crate::step::critical_dt(&world, &p.law),
                "the file's contacts, as the first step sets it",
            )
        }
        None => (
            m.porosity,
            m.mean_diameter(),
            e.min_radius,
            0.5 * m.max_diameter(),
            e.dt_crit,
            "est.: the smallest disc with 4 neighbours",
        ),
    };
    let dt = crate::step::time_step(p.numerics.fixed_dt, p.numerics.dt_safety, || dt_crit);
    let source = if p.specimen.particles.is_some() {
        "from file"
    } else {
        "Eq. 7"
    };
    let mut s = String::new();
    let mut line = |k: &str, v: String| s.push_str(&format!("{k:<28}{v}\n"));
    line("scene", p.name.clone());
    line("void ratio e (3D)", format!("{:.3}", m.void_ratio_3d));
    line(
        &format!("{DIM}D porosity n{DIM}d"),
        format!(
            "{porosity:.3} ({})",
            if p.specimen.particles.is_some() {
                "of the file"
            } else {
                "target"
            }
        ),
    );
    line("mean diameter", format!("{:.4} mm", to_mm(mean_d)));
    line("particles", format!("{} ({source})", e.grains.round()));
    if e.membrane_discs > 0.0 {
        line("membrane discs", format!("{}", e.membrane_discs.round()));
    }
    line(
        "diameter range",
        format!("{:.4} – {:.4} mm", to_mm(2.0 * r_min), to_mm(2.0 * r_max)),
    );
    line("critical time step", format!("{dt_crit:.3e} s ({dt_note})"));
    line(
        "time step",
        format!(
            "{dt:.3e} s ({})",
            match p.numerics.fixed_dt {
                Some(_) => "numerics.dt_s".to_string(),
                None => format!("dt_safety {}", p.numerics.dt_safety),
            }
        ),
    );
    if p.specimen.particles.is_none() {
        let g = &p.generation;
        line(
            "genesis",
            format!(
                "p0 {} kPa; μ_g from {}, lowered × {:.2}–{:.2} a stage, to n{DIM}d {:.3} ± {}; rotation {}",
                to_kpa(g.stress),
                g.friction_start,
                g.friction_factor,
                g.friction_factor.powi(4),
                m.porosity,
                g.porosity_tolerance,
                if g.fixed_rotation { "fixed" } else { "free" }
            ),
        );
    }
    line("contact sub-models", sub_models(&p.law));
    line("density scaling", format!("{}", p.numerics.density_scaling));
    line(
        "confining pressures",
        format!(
            "{:?} kPa",
            p.protocol
                .confining
                .iter()
                .map(|&s| to_kpa(s))
                .collect::<Vec<_>>()
        ),
    );
    let shear_steps = e.shear_steps * e.dt / dt;
    line("shear steps per test (est.)", format!("{shear_steps:.3e}"));
    line(
        "memory (est.)",
        format!("{:.1} MiB", e.memory_bytes / f64::from(1u32 << 20)),
    );
    line(
        "core time, shearing (est.)",
        format!(
            "{:.2} core-hours for {} tests (genesis and consolidation come on top)",
            e.core_seconds * e.dt / dt / 3600.0,
            p.protocol.confining.len()
        ),
    );
    Ok(s)
}

/// The contact law's sub-models that differ from the paper's, in one line.
fn sub_models(law: &crate::params::ContactLaw) -> String {
    use crate::params::StrengthScatter;
    let mut on = Vec::new();
    if let Some(r) = law.rolling {
        on.push(format!(
            "rolling μ_r {} (k_r = {} ks R̄²)",
            r.mu_r, r.kr_ratio
        ));
    }
    if law.bond_friction != 0.0 {
        let phi = law.bond_friction.atan().to_degrees();
        on.push(format!("Mohr–Coulomb bonds φ_b {phi:.1}°"));
    }
    match law.scatter {
        StrengthScatter::None => {}
        StrengthScatter::Normal { cv, .. } => on.push(format!("bond strengths normal, cv {cv}")),
        StrengthScatter::Weibull { modulus, .. } => {
            on.push(format!("bond strengths Weibull, m {modulus}"))
        }
    }
    if on.is_empty() {
        "none (the paper's law)".into()
    } else {
        on.join("; ")
    }
}
