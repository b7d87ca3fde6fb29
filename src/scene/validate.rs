//! Every range and compatibility check of a scene, and its conversion to SI [`Params`]: one
//! validator per scene section, each checking the file's values and their SI conversions
//! (finite, positive where physical, within ranges that a run can finish), then the
//! resource estimate against the scene's `limits`.

use super::estimate::Estimate;
use super::{Lateral, Limits, Particles, Porosity2d, Scene, Stiffness};
use crate::error::{Error, Result};
use crate::math::DIM;
use crate::math::Vector;
use crate::output::PARTICLE_HEADER;
use crate::params::*;
use crate::specimen::{porosity, psd};
use crate::units::{KPA, MM, WATER_DENSITY};
use std::path::Path;

/// Smallest difference between two confining pressures \[kPa\]: the Mohr–Coulomb fit's
/// smallest span, below which it is ill-conditioned.
pub const MIN_PRESSURE_GAP_KPA: f64 = crate::analysis::mohr_coulomb::MIN_SPAN_KPA;
/// Most records of one test's curve (`final_strain / record_strain_interval`).
pub const MAX_RECORDS: f64 = 1.0e5;
/// Largest fraction of the smallest radius a platen or a servoed wall may move in one step.
const MAX_WALL_STEP: f64 = 0.1;
/// Largest particle file read [bytes] (two million discs of three numbers each fit well below).
const MAX_PARTICLE_FILE_BYTES: u64 = 512 << 20;
/// Largest ratio of the specimen's height to its width, or of its width to its height.
const MAX_ASPECT: f64 = 1.0e3;
/// Longest scene name (it names a folder).
const MAX_NAME_LEN: usize = 100;

/// Checks `scene` (read from `path`) and converts it to SI parameters.
pub fn validate(scene: &Scene, path: &Path) -> Result<Params> {
    let check = Checker { path };
    dimension(&check, scene.dimension)?;
    name(&check, &scene.name)?;
    limits(&check, &scene.limits)?;
    let material = material(&check, &scene.material)?;
    let (law, bonding) = contact(&check, &scene.contact, scene.seed)?;
    let numerics = numerics(&check, &scene.numerics, scene.contact.damping.local)?;
    let specimen = specimen(
        &check,
        &scene.specimen,
        &material,
        &scene.limits,
        &law,
        &numerics,
    )?;
    let params = Params {
        name: scene.name.clone(),
        seed: scene.seed,
        boundary: boundary(&check, &scene.boundary, &material, &law)?,
        material,
        specimen,
        generation: generation(&check, &scene.generation)?,
        law,
        bonding,
        protocol: protocol(&check, &scene.protocol, &scene.limits)?,
        numerics,
        output: output(&check, &scene.output, &scene.protocol)?,
    };
    lateral_fits_shape(&check, &params)?;
    resources(&check, &params, &scene.limits)?;
    Ok(params)
}

/// A 3D specimen's lateral boundary must fit its shape: a membrane wraps a cylinder, rigid
/// servo walls bound a cuboid; a cylinder's tube serves an oedometer as it stands.
#[cfg(feature = "dim3")]
fn lateral_fits_shape(check: &Checker, params: &Params) -> Result<()> {
    let cylinder = params.specimen.shape == super::SpecimenShape::Cylinder;
    let membrane = matches!(params.boundary.lateral, LateralParams::Membrane { .. });
    let oedometer = params.protocol.test == TestKind::Oedometer;
    match (cylinder, membrane) {
        (false, true) => Err(check.invalid(
            "boundary.lateral",
            "the 3D membrane wraps a cylinder: set specimen.shape: Cylinder, or use RigidWalls(friction: ..) on the cuboid".into(),
        )),
        (true, false) if !oedometer => Err(check.invalid(
            "boundary.lateral",
            "a cylinder's lateral boundary in a triaxial test is the membrane (Membrane(..)); rigid servo walls need specimen.shape: Cuboid".into(),
        )),
        _ => Ok(()),
    }
}

/// The 2D specimen has one shape, checked with the specimen.
#[cfg(feature = "dim2")]
fn lateral_fits_shape(_check: &Checker, _params: &Params) -> Result<()> {
    Ok(())
}

/// The scene's dimension must be this build's: the other build runs it.
fn dimension(check: &Checker, dimension: u8) -> Result<()> {
    let other = match dimension {
        2 => "loess-dem",
        3 => "loess-dem3d (cargo run --release -p loess-dem3d --)",
        _ => return Err(check.invalid("dimension", format!("{dimension}: 2 or 3"))),
    };
    if usize::from(dimension) != DIM {
        return Err(check.invalid(
            "dimension",
            format!("{dimension}: this is the {DIM}D build; run the scene with {other} (docs/dimensions.md)"),
        ));
    }
    Ok(())
}

/// The name makes the default output folder `out/<name>/`: a plain file name, so that no
/// output leaves `out/`.
fn name(check: &Checker, name: &str) -> Result<()> {
    let safe = |c: char| c.is_ascii_alphanumeric() || "_-.".contains(c);
    if name.is_empty()
        || name.len() > MAX_NAME_LEN
        || name.starts_with('.')
        || !name.chars().all(safe)
    {
        return Err(check.invalid(
            "name",
            format!(
                "{name:?} is not a plain folder name: use 1 to {MAX_NAME_LEN} of the letters A–Z, a–z, digits, `_`, `-` and `.`, not starting with `.`"
            ),
        ));
    }
    Ok(())
}

/// The `limits` section: each a positive number.
fn limits(check: &Checker, l: &Limits) -> Result<()> {
    check.at_least("limits.max_particles", l.max_particles, 1)?;
    check.positive("limits.max_steps", l.max_steps)?;
    check.positive("limits.max_memory_gib", l.max_memory_gib)?;
    check.positive("limits.max_core_hours", l.max_core_hours)?;
    check.at_least("limits.max_sweep_cases", l.max_sweep_cases, 1)
}

/// The `material` section (SPEC §1).
fn material(check: &Checker, m: &super::Material) -> Result<MaterialParams> {
    check.positive("material.dry_density_g_cm3", m.dry_density_g_cm3)?;
    let grain_density = check.positive_si(
        "material.specific_gravity",
        m.specific_gravity,
        WATER_DENSITY,
    )?;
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
    #[cfg(feature = "dim2")]
    let porosity = porosity_2d(check, m, void_ratio_3d)?;
    // Spheres pack the 3D porosity itself, Eq. 8 from the dry density.
    #[cfg(feature = "dim3")]
    let porosity = match m.porosity_2d {
        Porosity2d::Table1 => porosity::porosity(void_ratio_3d),
        _ => {
            return Err(check.invalid(
                "material.porosity_2d",
                "a 3D specimen packs n3d from the dry density (Eq. 8): leave porosity_2d out"
                    .into(),
            ));
        }
    };
    if m.psd.is_empty() {
        return Err(check.invalid("material.psd", "needs at least one size band".into()));
    }
    let mut total = 0.0;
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
        check.non_negative(&format!("{field}.fraction"), b.fraction)?;
        let scaled = b.d_min_mm * MM * m.size_factor;
        if !(scaled > 0.0 && (b.d_max_mm * MM * m.size_factor).is_finite()) {
            return Err(check.invalid(
                &field,
                format!(
                    "its diameters times size_factor {} are {scaled:e} m, not a finite length > 0",
                    m.size_factor
                ),
            ));
        }
        total += b.fraction;
    }
    if !(total.is_finite() && total > 0.0) {
        return Err(check.invalid(
            "material.psd",
            format!("the fractions must add up to a finite number > 0, got {total}"),
        ));
    }
    // A band of fraction 0 gives no disc: it must not set the smallest size either.
    let bands = m
        .psd
        .iter()
        .filter(|b| b.fraction > 0.0)
        .map(|b| Band {
            d_min: b.d_min_mm * MM * m.size_factor,
            d_max: b.d_max_mm * MM * m.size_factor,
            fraction: b.fraction / total,
        })
        .collect();
    Ok(MaterialParams {
        grain_density,
        void_ratio_3d,
        porosity,
        bands,
    })
}

/// The target 2D porosity, `material.porosity_2d` (SPEC §1).
#[cfg(feature = "dim2")]
fn porosity_2d(check: &Checker, m: &super::Material, void_ratio_3d: f64) -> Result<f64> {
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
            if !(e_max > e_min && *e_min > 0.0 && e_max.is_finite()) {
                return Err(check.invalid(
                    "material.porosity_2d",
                    format!("needs e_max > e_min > 0, both finite, got e_max = {e_max}, e_min = {e_min}"),
                ));
            }
            porosity::reconstructed_porosity_2d(void_ratio_3d, *e_max, *e_min)
        }
    };
    // Discs do not pack looser than about 0.35 even with rotation fixed (docs/reproduction.md);
    // far looser targets would only make a box of mostly empty cells.
    check.range_open("material.porosity_2d", porosity_2d, 0.0, 0.9, || {
        format!("2D porosity {porosity_2d} must lie in (0, 0.9)")
    })?;
    Ok(porosity_2d)
}

/// The `specimen` section; reads the particle file of `FromCsv`.
fn specimen(
    check: &Checker,
    s: &super::Specimen,
    material: &MaterialParams,
    limits: &Limits,
    law: &ContactLaw,
    numerics: &NumericsParams,
) -> Result<SpecimenParams> {
    let width = check.positive_si("specimen.width_mm", s.width_mm, MM)?;
    let height = check.positive_si("specimen.height_mm", s.height_mm, MM)?;
    let aspect = height / width;
    if !(1.0 / MAX_ASPECT..=MAX_ASPECT).contains(&aspect) {
        return Err(check.invalid(
            "specimen.height_mm",
            format!(
                "height / width = {aspect:.3e}; at most {MAX_ASPECT} either way (a biaxial specimen is about twice as high as wide)"
            ),
        ));
    }
    #[cfg(feature = "dim2")]
    if s.depth_mm.is_some() {
        return Err(check.invalid(
            "specimen.depth_mm",
            "a 2D specimen has no depth: remove it, or run the scene with the 3D build (loess-dem3d, docs/dimensions.md)".into(),
        ));
    }
    let cylinder = s.shape == super::SpecimenShape::Cylinder;
    #[cfg(feature = "dim2")]
    if cylinder {
        return Err(check.invalid(
            "specimen.shape",
            "a 2D specimen is a rectangle: remove shape, or run the scene with the 3D build (loess-dem3d, docs/dimensions.md)".into(),
        ));
    }
    if cylinder && s.depth_mm.is_some() {
        return Err(check.invalid(
            "specimen.depth_mm",
            "a cylinder's depth is its diameter, width_mm: remove depth_mm".into(),
        ));
    }
    #[cfg(feature = "dim2")]
    let size = Vector::new(width, height);
    #[cfg(feature = "dim3")]
    let depth = match s.depth_mm {
        Some(d) => check.positive_si("specimen.depth_mm", d, MM)?,
        None => width,
    };
    #[cfg(feature = "dim3")]
    let size = Vector::new(width, height, depth);
    let particles = match &s.particles {
        Particles::Generate => None,
        Particles::FromCsv(file) => {
            if file.as_os_str().is_empty() {
                return Err(check.invalid(
                    "specimen.particles",
                    "FromCsv needs a file name, e.g. FromCsv(\"packing.csv\")".into(),
                ));
            }
            let file = check.path.parent().unwrap_or(Path::new(".")).join(file);
            let discs = read_particles(&file, size, s.shape, width)?;
            refuse_overlaps(&file, &discs, numerics.max_overlap_ratio)?;
            Some(
                discs
                    .into_iter()
                    .map(|(pos, r, _)| (pos, r))
                    .collect::<Vec<_>>(),
            )
        }
    };
    if let Some(f) = s.relax_friction {
        check.non_negative("specimen.relax_friction", f)?;
    }
    let specimen = SpecimenParams {
        width,
        height,
        #[cfg(feature = "dim3")]
        depth,
        #[cfg(feature = "dim3")]
        shape: s.shape,
        particles,
        relax_friction: s.relax_friction.unwrap_or(law.fric),
    };
    let count = match &specimen.particles {
        Some(list) => list.len() as f64,
        None => {
            let volume = specimen.volume();
            psd::particle_estimate(volume, material.porosity, material.mean_diameter())
        }
    };
    let max = limits.max_particles as f64;
    if !(count.round() >= 1.0 && count <= max) {
        return Err(check.invalid(
            "specimen",
            format!(
                "gives {count:.3e} particles (Eq. 7); between 1 and limits.max_particles = {max} are allowed: check width_mm, height_mm, size_factor and psd"
            ),
        ));
    }
    Ok(specimen)
}

/// The `generation` section (SPEC §1).
fn generation(check: &Checker, g: &super::Generation) -> Result<GenerationParams> {
    let stress = check.positive_si("generation.stress_kpa", g.stress_kpa, KPA)?;
    // Tolerances have floors: below them round-off and the creep of a loose packing keep an
    // equilibrium from ending before `max_stage_steps`, in every stage of the search.
    check.tolerance("generation.stress_tolerance", g.stress_tolerance, 1e-4)?;
    check.positive("generation.friction_start", g.friction_start)?;
    // At most 0.95 a stage, and down to a millionth of the start: the friction search ends
    // within ln(1e-6)/ln(0.95) ≈ 270 stages.
    check.range_closed("generation.friction_factor", g.friction_factor, 0.01, 0.95)?;
    check.range_half_open(
        "generation.friction_min",
        g.friction_min,
        1e-6 * g.friction_start,
        g.friction_start,
    )?;
    check.tolerance("generation.porosity_tolerance", g.porosity_tolerance, 1e-5)?;
    check.tolerance("generation.equilibrium_ratio", g.equilibrium_ratio, 1e-6)?;
    check.range_closed("generation.floater_limit", g.floater_limit, 0.0, 1.0)?;
    Ok(GenerationParams {
        stress,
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

/// The `contact` section (SPEC §2): the law and the bond installation; the bonds' strength
/// scatter is drawn from `seed`.
fn contact(check: &Checker, c: &super::Contact, seed: u64) -> Result<(ContactLaw, BondingParams)> {
    let stiffness = match c.stiffness {
        Stiffness::Deformability { emod_kpa, kratio } => {
            check.positive("contact.stiffness.kratio", kratio)?;
            StiffnessModel::Deformability {
                emod: check.positive_si("contact.stiffness.emod_kpa", emod_kpa, KPA)?,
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
    let cb_tens = check.non_negative_si("contact.bond.cb_tens_kpa", c.bond.cb_tens_kpa, KPA)?;
    let cb_shears =
        check.non_negative_si("contact.bond.cb_shears_kpa", c.bond.cb_shears_kpa, KPA)?;
    check.range_closed("contact.bond.bond_rate", c.bond.bond_rate, 0.0, 1.0)?;
    // A contact is a touching pair: half a radius of gap is already a neighbour, not a contact,
    // and a wider search would pair every grain with every other.
    check.range_closed(
        "contact.bond.bonding_gap_ratio",
        c.bond.bonding_gap_ratio,
        0.0,
        0.5,
    )?;
    check.range_half_open("contact.damping.local", c.damping.local, 0.0, 1.0)?;
    // Beyond critical damping the explicit dashpot needs a smaller step than dt_crit.
    let d = &c.damping;
    check.range_closed("contact.damping.viscous_normal", d.viscous_normal, 0.0, 1.0)?;
    check.range_closed("contact.damping.viscous_shear", d.viscous_shear, 0.0, 1.0)?;
    let normal_gamma = check.non_negative_si(
        "contact.damping.normal_gamma_per_s",
        d.normal_gamma_per_s,
        1.0,
    )?;
    let law = ContactLaw {
        rolling: rolling(check, &c.rolling, &stiffness)?,
        bond_friction: bond_friction(check, &c.bond.shear_strength)?,
        scatter: scatter(check, &c.bond.strength_scatter, seed)?,
        stiffness,
        fric: c.fric,
        cb_tens,
        cb_shears,
        viscous_normal: d.viscous_normal,
        viscous_shear: d.viscous_shear,
        normal_gamma,
        bond_new_contacts: false,
    };
    let bonding = BondingParams {
        rate: c.bond.bond_rate,
        gap_ratio: c.bond.bonding_gap_ratio,
        absolute: c.bond.absolute_install,
        new_contacts: c.bond.bond_new_contacts,
    };
    Ok((law, bonding))
}

/// The rolling slot, `contact.rolling`: the moment spring needs a shear spring to scale.
fn rolling(
    check: &Checker,
    r: &super::Rolling,
    stiffness: &StiffnessModel,
) -> Result<Option<Rolling>> {
    let super::Rolling::Linear { mu_r, kr_ratio } = *r else {
        return Ok(None);
    };
    check.non_negative("contact.rolling.Linear.mu_r", mu_r)?;
    check.positive("contact.rolling.Linear.kr_ratio", kr_ratio)?;
    if let StiffnessModel::Direct { ks, .. } = *stiffness
        && ks == 0.0
    {
        return Err(check.invalid(
            "contact.rolling",
            "rolling resistance scales the shear stiffness (k_r = kr_ratio · ks R̄²), and \
             contact.stiffness.ks_n_per_m is 0: give a shear stiffness or set rolling: None"
                .into(),
        ));
    }
    Ok(Some(Rolling { mu_r, kr_ratio }))
}

/// The bond-strength slot, `contact.bond.shear_strength`, as `tan φ_b`.
fn bond_friction(check: &Checker, s: &super::ShearStrength) -> Result<f64> {
    match *s {
        super::ShearStrength::Constant => Ok(0.0),
        super::ShearStrength::MohrCoulomb { phi_b_deg } => {
            let field = "contact.bond.shear_strength.MohrCoulomb.phi_b_deg";
            check.range_half_open(field, phi_b_deg, 0.0, 90.0)?;
            Ok(phi_b_deg.to_radians().tan())
        }
    }
}

/// The scatter slot, `contact.bond.strength_scatter`, drawn from the scene's `seed`. A normal
/// cv above 0.5 would redraw more than 2 % of the draws below zero and move the mean; a
/// Weibull modulus below 1 has a cv above 1.
fn scatter(check: &Checker, s: &super::StrengthScatter, seed: u64) -> Result<StrengthScatter> {
    match *s {
        super::StrengthScatter::None => Ok(StrengthScatter::None),
        super::StrengthScatter::Normal { cv } => {
            check.range_closed("contact.bond.strength_scatter.Normal.cv", cv, 0.0, 0.5)?;
            Ok(StrengthScatter::Normal { cv, seed })
        }
        super::StrengthScatter::Weibull { m } => {
            check.range_closed("contact.bond.strength_scatter.Weibull.m", m, 1.0, 100.0)?;
            Ok(StrengthScatter::Weibull { modulus: m, seed })
        }
    }
}

/// The `boundary` section (SPEC §3).
fn boundary(
    check: &Checker,
    b: &super::Boundary,
    material: &MaterialParams,
    law: &ContactLaw,
) -> Result<BoundaryParams> {
    check.non_negative("boundary.platen_friction", b.platen_friction)?;
    let lateral = match &b.lateral {
        Lateral::Membrane(mem) => membrane(check, mem, material, law)?,
        Lateral::RigidWalls { friction } => {
            check.non_negative("boundary.lateral.friction", *friction)?;
            LateralParams::RigidWalls {
                friction: *friction,
            }
        }
    };
    Ok(BoundaryParams {
        lateral,
        platen_friction: b.platen_friction,
    })
}

/// The lateral membrane of `boundary.lateral` (SPEC §3; in 3D the shell of
/// docs/dimensions.md, which carries no axial load and bonds no grain).
fn membrane(
    check: &Checker,
    mem: &super::MembraneSpec,
    material: &MaterialParams,
    law: &ContactLaw,
) -> Result<LateralParams> {
    let diameter = match mem.disc_diameter_mm {
        Some(d) => check.positive_si("boundary.lateral.disc_diameter_mm", d, MM)?,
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
    #[cfg(feature = "dim3")]
    for (field, set) in [
        ("carries_axial_load", mem.carries_axial_load),
        ("bond_grains", mem.bond_grains),
    ] {
        if set {
            return Err(check.invalid(
                &format!("boundary.lateral.{field}"),
                "the 3D shell has no axial links and bonds no grain yet (docs/dimensions.md): remove it".into(),
            ));
        }
    }
    Ok(LateralParams::Membrane {
        radius: 0.5 * diameter,
        link_stiffness: mem.link_stiffness_n_per_m,
        friction: mem.friction,
        damping: mem.damping_ratio,
        axial: axial_links(check, mem, diameter, law)?,
        bond_grains: mem.bond_grains,
    })
}

/// The 3D shell has no axial links: [`membrane`] refused them, and their fields are refused
/// here.
#[cfg(feature = "dim3")]
fn axial_links(
    check: &Checker,
    mem: &super::MembraneSpec,
    _diameter: f64,
    _law: &ContactLaw,
) -> Result<Option<AxialLinks>> {
    let fields = [
        ("axial_link_emod_kpa", mem.axial_link_emod_kpa),
        ("axial_link_n_per_m", mem.axial_link_n_per_m),
        ("axial_link_strength_kpa", mem.axial_link_strength_kpa),
    ];
    match fields.iter().find(|(_, v)| v.is_some()) {
        Some((field, _)) => Err(check.invalid(
            &format!("boundary.lateral.{field}"),
            "the 3D shell has no axial links (docs/dimensions.md): remove it".into(),
        )),
        None => Ok(None),
    }
}

/// The links of a membrane that carries axial load (SPEC §3): `k_l` from its own Emod, given
/// directly, or the grains' deformability for two equal discs (`Emod · t`, or their kn); the
/// shear spring over the grains' stiffness ratio; the strength over `d_m t`. `None` for a
/// prescribed membrane, which refuses the links' fields.
#[cfg(feature = "dim2")]
fn axial_links(
    check: &Checker,
    mem: &super::MembraneSpec,
    diameter: f64,
    law: &ContactLaw,
) -> Result<Option<AxialLinks>> {
    let (emod, given, strength) = (
        mem.axial_link_emod_kpa,
        mem.axial_link_n_per_m,
        mem.axial_link_strength_kpa,
    );
    if !mem.carries_axial_load {
        let fields = [
            ("boundary.lateral.axial_link_emod_kpa", emod),
            ("boundary.lateral.axial_link_n_per_m", given),
            ("boundary.lateral.axial_link_strength_kpa", strength),
        ];
        return match fields.iter().find(|(_, v)| v.is_some()) {
            Some((field, _)) => Err(check.invalid(
                field,
                "applies only to a membrane that carries axial load: set boundary.lateral.carries_axial_load to true, or remove it".into(),
            )),
            None => Ok(None),
        };
    }
    let (grain_kn, shear_ratio) = match law.stiffness {
        StiffnessModel::Deformability { emod, kratio } => (emod * THICKNESS, 1.0 / kratio),
        StiffnessModel::Direct { kn, ks } => (kn, ks / kn),
    };
    let kn = match (emod, given) {
        (Some(_), Some(_)) => {
            return Err(check.invalid(
                "boundary.lateral.axial_link_n_per_m",
                "k_l is given twice: keep axial_link_emod_kpa or axial_link_n_per_m".into(),
            ));
        }
        (Some(e), None) => {
            check.positive_si("boundary.lateral.axial_link_emod_kpa", e, KPA)? * THICKNESS
        }
        (None, Some(k)) => {
            check.positive("boundary.lateral.axial_link_n_per_m", k)?;
            k
        }
        (None, None) => grain_kn,
    };
    let strength = match strength {
        Some(s) => {
            check.positive_si("boundary.lateral.axial_link_strength_kpa", s, KPA)?
                * diameter
                * THICKNESS
        }
        None => f64::INFINITY,
    };
    Ok(Some(AxialLinks {
        kn,
        ks: kn * shear_ratio,
        strength,
        bending: mem.axial_links_bend,
    }))
}

/// The `protocol` section (SPEC §4).
fn protocol(check: &Checker, p: &super::Protocol, limits: &Limits) -> Result<ProtocolParams> {
    if p.confining_kpa.is_empty() {
        return Err(check.invalid(
            "protocol.confining_kpa",
            "needs at least one confining pressure".into(),
        ));
    }
    let mut confining = Vec::with_capacity(p.confining_kpa.len());
    for (k, &s3) in p.confining_kpa.iter().enumerate() {
        let field = format!("protocol.confining_kpa[{k}]");
        confining.push(check.non_negative_si(&field, s3, KPA)?);
        if let Some(&other) = p.confining_kpa[..k]
            .iter()
            .find(|&&o| (o - s3).abs() < MIN_PRESSURE_GAP_KPA)
        {
            return Err(check.invalid(
                &field,
                format!(
                    "{s3} kPa is within {MIN_PRESSURE_GAP_KPA} kPa of {other} kPa, listed before it: pressures must differ by at least {MIN_PRESSURE_GAP_KPA} kPa (closer ones make the Mohr–Coulomb fit ill-conditioned)"
                ),
            ));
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
    let fewest = p.final_strain / MAX_RECORDS;
    check.range_open(
        "protocol.record_strain_interval",
        p.record_strain_interval,
        fewest * (1.0 - 1e-12),
        p.final_strain,
        || {
            format!(
                "must lie in [final_strain / {MAX_RECORDS}, final_strain) = [{fewest:e}, {}) (at most {MAX_RECORDS} records a test), got {}",
                p.final_strain, p.record_strain_interval
            )
        },
    )?;
    check.range_closed(
        "protocol.loading_ramp_transits",
        p.loading_ramp_transits,
        0.0,
        1000.0,
    )?;
    check.tolerance(
        "protocol.consolidation_stress_tol",
        p.consolidation_stress_tol,
        1e-4,
    )?;
    check.tolerance("protocol.consolidation_ratio", p.consolidation_ratio, 1e-7)?;
    let most = limits.max_steps.min(u64::MAX as f64) as u64;
    if !(1..=most).contains(&p.max_stage_steps) {
        return Err(check.invalid(
            "protocol.max_stage_steps",
            format!(
                "must lie in [1, limits.max_steps = {most}], got {}",
                p.max_stage_steps
            ),
        ));
    }
    // Far below 1 the servo takes more than max_stage_steps to move its walls at all.
    check.range_closed("protocol.servo_gain", p.servo_gain, 1e-3, 1.0)?;
    check.positive("protocol.servo_max_velocity_m_s", p.servo_max_velocity_m_s)?;
    let [lo, hi] = p.modulus_window;
    if !(0.0 <= lo && lo < hi && hi <= 1.0) {
        return Err(check.invalid(
            "protocol.modulus_window",
            format!("needs 0 <= low < high <= 1, got [{lo}, {hi}]"),
        ));
    }
    // The oedometer has no confining pressure: one test, its lateral stress measured.
    if p.test == super::TestKind::Oedometer {
        confining = vec![0.0];
    }
    Ok(ProtocolParams {
        test: p.test,
        confining,
        loading_rate: p.loading_rate_m_s,
        top_only: match p.platen_motion {
            Some(m) => m == super::PlatenMotion::Top,
            None => p.test == super::TestKind::Oedometer,
        },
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
    })
}

/// The `numerics` section (SPEC §5).
/// The integrator's settings; `local_damping` is the scene's `contact.damping.local`, checked
/// with the contact section.
fn numerics(check: &Checker, n: &super::Numerics, local_damping: f64) -> Result<NumericsParams> {
    // Central differences are stable up to √2 sqrt(m/k) for a pair and 2/√3 for the coupled
    // shear–rotation mode at kratio 1: beyond 1 the run can blow up.
    check.range_open("numerics.dt_safety", n.dt_safety, 0.0, 1.0 + 1e-12, || {
        format!("must lie in (0, 1], got {}", n.dt_safety)
    })?;
    // Beyond two radii the Verlet lists hold most of the specimen's pairs.
    check.range_open(
        "numerics.verlet_skin_ratio",
        n.verlet_skin_ratio,
        0.0,
        2.0 + 1e-12,
        || format!("must lie in (0, 2], got {}", n.verlet_skin_ratio),
    )?;
    check.positive("numerics.density_scaling", n.density_scaling)?;
    check.range_open(
        "numerics.max_overlap_ratio",
        n.max_overlap_ratio,
        0.0,
        1.0 + 1e-12,
        || format!("must lie in (0, 1], got {}", n.max_overlap_ratio),
    )?;
    if let Some(dt) = n.dt_s {
        check.positive("numerics.dt_s", dt)?;
    }
    Ok(NumericsParams {
        dt_safety: n.dt_safety,
        fixed_dt: n.dt_s,
        skin_ratio: n.verlet_skin_ratio,
        density_scaling: n.density_scaling,
        max_overlap_ratio: n.max_overlap_ratio,
        local_damping,
    })
}

/// Most ParaView frames of one test's shearing.
pub const MAX_FRAMES: f64 = 1.0e4;

/// The `output` section.
fn output(check: &Checker, o: &super::Output, p: &super::Protocol) -> Result<super::Output> {
    if let Some(v) = &o.vtk {
        let fewest = p.final_strain / MAX_FRAMES;
        if !(v.every_strain >= fewest && v.every_strain.is_finite()) {
            return Err(check.invalid(
                "output.vtk.every_strain",
                format!(
                    "must be at least final_strain / {MAX_FRAMES} = {fewest:e} (at most {MAX_FRAMES} frames a test), got {}",
                    num(v.every_strain)
                ),
            ));
        }
    }
    Ok(o.clone())
}

/// The run's estimated needs against `limits`: particles, steps, memory, and wall moves per
/// step that the time step can follow.
fn resources(check: &Checker, p: &Params, limits: &Limits) -> Result<()> {
    let e = Estimate::of(p);
    let particles = e.grains + e.membrane_discs;
    if particles > limits.max_particles as f64 {
        return Err(check.invalid(
            "boundary.lateral.disc_diameter_mm",
            format!(
                "the membrane adds {:.3e} discs to {:.3e} grains, beyond limits.max_particles = {}",
                e.membrane_discs, e.grains, limits.max_particles
            ),
        ));
    }
    let step_cause = if p.numerics.fixed_dt.is_some() {
        "numerics.dt_s"
    } else {
        "the stiffness, density_scaling and grain sizes"
    };
    if e.shear_steps.is_nan() || e.shear_steps > limits.max_steps {
        return Err(check.invalid(
            "protocol.loading_rate_m_s",
            format!(
                "shearing one test would take an estimated {:.3e} steps of {:.3e} s, beyond limits.max_steps = {:e}: raise the loading rate or the time step (set by {step_cause}), or raise the limit on purpose",
                e.shear_steps, e.dt, limits.max_steps
            ),
        ));
    }
    let gib = e.memory_bytes / f64::from(1u32 << 30);
    if gib.is_nan() || gib > limits.max_memory_gib {
        return Err(check.invalid(
            "specimen",
            format!(
                "the run would hold an estimated {gib:.1} GiB ({:.3e} discs in {} tests and the specimen), beyond limits.max_memory_gib = {}",
                particles,
                p.protocol.confining.len(),
                limits.max_memory_gib
            ),
        ));
    }
    let core_hours = e.core_seconds / 3600.0;
    if core_hours.is_nan() || core_hours > limits.max_core_hours {
        return Err(check.invalid(
            "specimen",
            format!(
                "shearing the run's {} tests would take an estimated {core_hours:.3e} core-hours ({particles:.3e} discs, {:.3e} steps each), beyond limits.max_core_hours = {}: check material.size_factor, the specimen's size and the loading rate, or raise the limit on purpose",
                p.protocol.confining.len(),
                e.shear_steps,
                limits.max_core_hours
            ),
        ));
    }
    let reach = MAX_WALL_STEP * e.min_radius / e.dt;
    for (field, v) in [
        ("protocol.loading_rate_m_s", p.protocol.loading_rate),
        (
            "protocol.servo_max_velocity_m_s",
            p.protocol.servo.max_velocity,
        ),
    ] {
        if v > reach {
            return Err(check.invalid(
                field,
                format!(
                    "{} m/s moves a wall by more than {MAX_WALL_STEP} of the smallest radius in one step of {:.3e} s; at most {reach:.3e} m/s",
                    num(v),
                    e.dt
                ),
            ));
        }
    }
    Ok(())
}

/// Reads [`PARTICLE_HEADER`] rows, each with its line; every disc must lie inside the box from
/// the origin to `size`, and inside the specimen's `shape` of `width` across (a cylinder's
/// tube), give or take less than half its radius of overlap with a wall.
fn read_particles(
    file: &Path,
    size: Vector,
    shape: super::SpecimenShape,
    width: f64,
) -> Result<Vec<(Vector, f64, usize)>> {
    let text = super::read_text(file, MAX_PARTICLE_FILE_BYTES)?;
    let bad = |line: usize, reason: String| Error::CsvFile {
        path: file.to_path_buf(),
        line,
        reason,
    };
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, header)) if header.trim().replace(' ', "") == PARTICLE_HEADER => {}
        _ => {
            return Err(bad(
                1,
                format!("the first line must be the header {PARTICLE_HEADER}"),
            ));
        }
    }
    let columns = DIM + 1;
    let words = ["", "", "", "three", "four"];
    let mut discs = Vec::new();
    for (k, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let values: Vec<f64> = line
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|e| bad(k + 1, format!("not {} numbers: {e}", words[columns])))?;
        if values.len() != columns {
            return Err(bad(
                k + 1,
                format!("expected {columns} columns, found {}", values.len()),
            ));
        }
        let (centre, r) = (Vector::from_column_slice(&values[..DIM]), values[DIM]);
        if !(r > 0.0 && r.is_finite()) {
            return Err(bad(k + 1, format!("radius_m must be > 0, got {r}")));
        }
        // Centres inside; a packing pressed against its walls overlaps them a little.
        let inside = |c: f64, len: f64| c - 0.5 * r >= 0.0 && c + 0.5 * r <= len;
        if !centre
            .iter()
            .zip(size.iter())
            .all(|(&c, &len)| inside(c, len))
        {
            let at: Vec<String> = centre.iter().map(|c| c.to_string()).collect();
            let sides: Vec<String> = size.iter().map(|s| format!("[0, {s}]")).collect();
            return Err(bad(
                k + 1,
                format!(
                    "disc ({}, r = {r}) is not inside the box {} m (overlapping a wall by half its radius or more)",
                    at.join(", "),
                    sides.join(" × ")
                ),
            ));
        }
        // Only a cylinder's tube holds less than its box.
        if !shape_holds(shape, width, centre, 0.5 * r) {
            return Err(bad(
                k + 1,
                format!(
                    "sphere ({}, {}, {}; r = {r}) is not inside the cylinder of diameter {width} m about the box's vertical axis (overlapping its wall by half its radius or more)",
                    centre[0],
                    centre[1],
                    centre[DIM - 1],
                ),
            ));
        }
        discs.push((centre, r, k + 1));
    }
    if discs.is_empty() {
        return Err(bad(1, "no particles".into()));
    }
    Ok(discs)
}

/// Refuses what the first step would: two discs of `file` overlapping by more than
/// `max_ratio` of the smaller radius (`numerics.max_overlap_ratio`). A sweep along x over the
/// discs sorted by it finds every such pair.
fn refuse_overlaps(file: &Path, discs: &[(Vector, f64, usize)], max_ratio: f64) -> Result<()> {
    let mut order: Vec<usize> = (0..discs.len()).collect();
    order.sort_by(|&a, &b| discs[a].0.x.total_cmp(&discs[b].0.x));
    let r_max = discs.iter().map(|d| d.1).fold(0.0, f64::max);
    for (k, &a) in order.iter().enumerate() {
        let (pa, ra, _) = discs[a];
        for &b in &order[k + 1..] {
            let (pb, rb, _) = discs[b];
            if pb.x - pa.x > ra + r_max {
                break;
            }
            let ratio = (ra + rb - (pb - pa).norm()) / ra.min(rb);
            if ratio > max_ratio {
                let (first, second) = if discs[a].2 < discs[b].2 {
                    (a, b)
                } else {
                    (b, a)
                };
                return Err(Error::CsvFile {
                    path: file.to_path_buf(),
                    line: discs[second].2,
                    reason: format!(
                        "this disc overlaps the disc of line {} by {ratio:.3} of the smaller radius; a run refuses more than numerics.max_overlap_ratio = {max_ratio} (coincident or duplicated rows?)",
                        discs[first].2
                    ),
                });
            }
        }
    }
    Ok(())
}

/// A number as a message shows it: plain when short, in scientific notation when not.
fn num(v: f64) -> String {
    let plain = format!("{v}");
    if plain.len() <= 12 {
        plain
    } else {
        format!("{v:e}")
    }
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
            Err(self.invalid(
                field,
                format!("must be a finite number > 0, got {}", num(v)),
            ))
        }
    }

    fn non_negative(&self, field: &str, v: f64) -> Result<()> {
        if v >= 0.0 && v.is_finite() {
            Ok(())
        } else {
            Err(self.invalid(
                field,
                format!("must be a finite number >= 0, got {}", num(v)),
            ))
        }
    }

    /// `v` in the file's unit, converted by `unit` to SI: both finite and > 0.
    fn positive_si(&self, field: &str, v: f64, unit: f64) -> Result<f64> {
        self.positive(field, v)?;
        self.finite_si(field, v, unit, 0.0 < v * unit)
    }

    /// `v` in the file's unit, converted by `unit` to SI: both finite and >= 0.
    fn non_negative_si(&self, field: &str, v: f64, unit: f64) -> Result<f64> {
        self.non_negative(field, v)?;
        self.finite_si(field, v, unit, v == 0.0 || 0.0 < v * unit)
    }

    fn finite_si(&self, field: &str, v: f64, unit: f64, nonzero: bool) -> Result<f64> {
        let si = v * unit;
        if si.is_finite() && nonzero {
            Ok(si)
        } else {
            Err(self.invalid(
                field,
                format!("{} is {si:e} in SI units (× {unit:e}), not a number the engine can compute with", num(v)),
            ))
        }
    }

    fn at_least(&self, field: &str, v: u64, lo: u64) -> Result<()> {
        if v >= lo {
            Ok(())
        } else {
            Err(self.invalid(field, format!("must be at least {lo}, got {v}")))
        }
    }

    /// A relative tolerance in `[floor, 1)`.
    fn tolerance(&self, field: &str, v: f64, floor: f64) -> Result<()> {
        if (floor..1.0).contains(&v) {
            Ok(())
        } else {
            Err(self.invalid(
                field,
                format!(
                    "must lie in [{floor:e}, 1), got {} (below {floor:e} the stage cannot end before max_stage_steps)",
                    num(v)
                ),
            ))
        }
    }

    fn range_closed(&self, field: &str, v: f64, lo: f64, hi: f64) -> Result<()> {
        if (lo..=hi).contains(&v) {
            Ok(())
        } else {
            Err(self.invalid(field, format!("must lie in [{lo}, {hi}], got {}", num(v))))
        }
    }

    fn range_half_open(&self, field: &str, v: f64, lo: f64, hi: f64) -> Result<()> {
        if (lo..hi).contains(&v) {
            Ok(())
        } else {
            Err(self.invalid(field, format!("must lie in [{lo}, {hi}), got {}", num(v))))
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
