//! The scene file: what the user asked for, in the paper's units where a field's name says so.
//!
//! A scene is a RON file whose top-level value is [`Scene`]. Every struct has defaults for every
//! field (so a scene names only what it changes) and rejects unknown fields. Field names carry
//! their unit (`_kpa`, `_mm`, `_g_cm3`, `_m_s`); [`validate`] converts them to SI once and checks
//! every range. `docs/scene.md` is the user-facing reference of this schema.

pub mod estimate;
pub mod overrides;
pub mod validate;

use crate::error::{Error, Result};
pub use crate::params::{Output, TestKind, VtkOutput};
use serde::{Deserialize, Deserializer, Serialize};
use std::io::Read;
use std::path::{Path, PathBuf};

/// A whole scene: specimen, contact law, boundaries, test protocol, numerics and outputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scene {
    /// The build the scene is for: 2 (discs, `loess-dem`) or 3 (spheres, `loess-dem3d`;
    /// docs/dimensions.md). Written out only when 3, so that a 2D scene reads as before.
    #[serde(skip_serializing_if = "is_two")]
    pub dimension: u8,
    /// Name of the scene, used for the default output folder `out/<name>/`.
    pub name: String,
    /// Seed of the ChaCha8 random stream (placement, bond selection). Same seed, same run.
    pub seed: u64,
    /// Grain material and particle size distribution.
    pub material: Material,
    /// Specimen size and how its particles are obtained.
    pub specimen: Specimen,
    /// How the specimen is packed: frictional radius expansion under a small isotropic stress.
    pub generation: Generation,
    /// The contact law between grains (and, with its own friction, grains and boundaries).
    pub contact: Contact,
    /// Lateral boundary and platens.
    pub boundary: Boundary,
    /// The laboratory test to run.
    pub protocol: Protocol,
    /// Time integration and neighbour search settings.
    pub numerics: Numerics,
    /// Which outputs to write.
    pub output: Output,
    /// Parameter sweep run by `loess-dem sweep` (ignored by `run`).
    pub sweep: Option<Sweep>,
    /// Resource limits checked before anything is allocated.
    pub limits: Limits,
}

/// Resource limits: a scene whose estimate exceeds one is refused before any allocation, with
/// the estimate and the limit in the message. Raise one here to run such a scene on purpose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Limits {
    /// Most particles (grains and membrane discs) of one test.
    pub max_particles: u64,
    /// Most time steps the shearing of one test is estimated to take, and the most
    /// `protocol.max_stage_steps` may allow.
    pub max_steps: f64,
    /// Most memory the tests of one run are estimated to hold at once \[GiB\].
    pub max_memory_gib: f64,
    /// Most core time the shearing of a run's tests is estimated to take \[core-hours\].
    pub max_core_hours: f64,
    /// Most cases of a sweep.
    pub max_sweep_cases: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_particles: 2_000_000,
            max_steps: 1.0e9,
            max_memory_gib: 8.0,
            max_core_hours: 1000.0,
            max_sweep_cases: 100_000,
        }
    }
}

/// A parameter study: every case is the scene with some fields overridden.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Sweep {
    /// How the value lists combine.
    pub mode: SweepMode,
    /// The swept fields, each with its values.
    pub parameters: Vec<SweepParameter>,
}

impl Default for Sweep {
    fn default() -> Self {
        Sweep {
            mode: SweepMode::Grid,
            parameters: Vec::new(),
        }
    }
}

/// How the value lists of a sweep combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SweepMode {
    /// Every combination; the first parameter varies slowest.
    Grid,
    /// The k-th values of every list together; the lists have equal lengths.
    Zip,
}

/// One swept field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepParameter {
    /// The field, as for `--set`: a dotted path or a unique field name.
    pub key: String,
    /// Its values.
    pub values: Vec<f64>,
}

/// Whether a scene is for the 2D build, which it need not say.
fn is_two(dimension: &u8) -> bool {
    *dimension == 2
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            dimension: 2,
            name: "scene".into(),
            seed: 1,
            material: Material::default(),
            specimen: Specimen::default(),
            generation: Generation::default(),
            contact: Contact::default(),
            boundary: Boundary::default(),
            protocol: Protocol::default(),
            numerics: Numerics::default(),
            output: Output::default(),
            sweep: None,
            limits: Limits::default(),
        }
    }
}

/// Grain material: density, porosity and particle size distribution (SPEC §1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Material {
    /// Dry density ρd of the soil [g/cm³]; gives the 3D void ratio `e = Gs ρw / ρd − 1`.
    pub dry_density_g_cm3: f64,
    /// Specific gravity Gs of the grains; grain density `ρs = Gs · 1000 kg/m³`.
    pub specific_gravity: f64,
    /// How the 2D porosity of the disc specimen is obtained.
    pub porosity_2d: Porosity2d,
    /// Size bands of the particle size distribution (unscaled diameters).
    pub psd: Vec<SizeBand>,
    /// Factor by which every diameter is scaled up (PFC practice; 19.1 reproduces Table 1).
    pub size_factor: f64,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            dry_density_g_cm3: 1.7,
            specific_gravity: 2.716,
            porosity_2d: Porosity2d::Table1,
            psd: vec![
                SizeBand::new(0.048, 0.066, 0.179),
                SizeBand::new(0.024, 0.048, 0.614),
                SizeBand::new(0.012, 0.024, 0.207),
            ],
            size_factor: 19.1,
        }
    }
}

/// How the 2D porosity `n2d` is chosen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Porosity2d {
    /// The paper's Table 1 value for the dry density (1.4, 1.5, 1.6 or 1.7 g/cm³).
    Table1,
    /// An explicit 2D porosity in (0, 1).
    Value(f64),
    /// SPEC §1's reconstruction of Eq. 11–13 from the limiting void ratios.
    Reconstructed {
        /// Loosest void ratio `e_max`.
        e_max: f64,
        /// Densest void ratio `e_min`.
        e_min: f64,
    },
}

/// One band of the particle size distribution: diameters uniform in `[d_min, d_max]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SizeBand {
    /// Smallest diameter of the band \[mm\], before the size factor.
    pub d_min_mm: f64,
    /// Largest diameter of the band \[mm\], before the size factor.
    pub d_max_mm: f64,
    /// Fraction of the particles in this band (the fractions are normalised to sum to 1).
    pub fraction: f64,
}

impl SizeBand {
    /// A band from its diameters \[mm\] and fraction.
    pub fn new(d_min_mm: f64, d_max_mm: f64, fraction: f64) -> Self {
        SizeBand {
            d_min_mm,
            d_max_mm,
            fraction,
        }
    }
}

/// Specimen size and the source of its particles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Specimen {
    /// Specimen width \[mm\] (39.1 mm in the paper).
    pub width_mm: f64,
    /// Specimen height \[mm\] (80 mm in the paper).
    pub height_mm: f64,
    /// Specimen depth \[mm\], 3D only [default: the width, a square section].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depth_mm: Option<f64>,
    /// The specimen's shape, 3D only: `Cuboid` (default) or `Cylinder`, of diameter
    /// `width_mm`, as the lab's specimens.
    #[serde(skip_serializing_if = "SpecimenShape::is_cuboid")]
    pub shape: SpecimenShape,
    /// Where the particles come from.
    pub particles: Particles,
    /// Grain friction while an imported packing (`FromCsv`) relaxes in its fixed box to
    /// `generation.equilibrium_ratio`: `None` is the contact's `fric`, so that a jammed
    /// packing keeps its stress; `Some(0.0)` relaxes it frictionless.
    pub relax_friction: Option<f64>,
}

impl Default for Specimen {
    fn default() -> Self {
        Specimen {
            width_mm: 39.1,
            height_mm: 80.0,
            depth_mm: None,
            shape: SpecimenShape::Cuboid,
            particles: Particles::Generate,
            relax_friction: None,
        }
    }
}

/// A 3D specimen's shape.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SpecimenShape {
    /// A cuboid, `width × height × depth`, inside six rigid walls.
    #[default]
    Cuboid,
    /// A cylinder of diameter `width` and the height, about the vertical axis: generated in
    /// a rigid tube, tested inside a membrane (docs/dimensions.md).
    Cylinder,
}

impl SpecimenShape {
    /// Whether it is the default cuboid.
    pub fn is_cuboid(&self) -> bool {
        *self == SpecimenShape::Cuboid
    }
}

/// Source of the particles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Particles {
    /// Material genesis: count by Eq. 7, random placement, frictional radius expansion to the
    /// target porosity (the `generation` section).
    Generate,
    /// An explicit list `x_m,y_m,radius_m` (header line required), inside the box
    /// `[0, width] × [0, height]` (a wall overlap below half a radius is allowed); a relative
    /// path is taken from the scene file's folder.
    FromCsv(PathBuf),
}

/// Material genesis (SPEC §1): the discs grow with grain friction `friction_start` until the
/// mean stress reaches `stress_kpa`; a radius servo then holds it there while the friction is
/// lowered step by step until the porosity reaches the target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Generation {
    /// Isotropic stress p0 installed and held by the radius servo \[kPa\].
    pub stress_kpa: f64,
    /// The mean stress counts as installed within this relative error of p0.
    pub stress_tolerance: f64,
    /// Grain friction at the start of growth (the loosest packing reachable).
    pub friction_start: f64,
    /// Factor in (0, 1) by which the grain friction is lowered while the packing is too loose.
    pub friction_factor: f64,
    /// Below this grain friction the next reduction goes straight to 0 (frictionless).
    pub friction_min: f64,
    /// The porosity is reached within this absolute tolerance of the target.
    pub porosity_tolerance: f64,
    /// Each equilibrium ends when the unbalanced-force ratio falls below this.
    pub equilibrium_ratio: f64,
    /// Largest fraction of floaters (grains with fewer than 2 contacts) left in the specimen;
    /// above it they grow under the servo until they touch their neighbours.
    pub floater_limit: f64,
    /// Fix the grains' rotation during genesis (rolling resistance taken to its limit): a
    /// packing of rotating discs jams too dense at p0 for the looser dry densities. The
    /// grains rotate freely from bonding on.
    pub fixed_rotation: bool,
}

impl Default for Generation {
    fn default() -> Self {
        Generation {
            stress_kpa: 10.0,
            stress_tolerance: 0.05,
            friction_start: 1.0,
            friction_factor: 0.8,
            friction_min: 0.01,
            porosity_tolerance: 0.002,
            equilibrium_ratio: 1.0e-2,
            floater_limit: 0.05,
            fixed_rotation: true,
        }
    }
}

/// The linear contact bond model (SPEC §2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Contact {
    /// How the spring stiffnesses are set.
    pub stiffness: Stiffness,
    /// Coulomb friction coefficient between grains once unbonded.
    pub fric: f64,
    /// Rolling resistance between grains (default `None`: discs roll freely).
    pub rolling: Rolling,
    /// Contact bonds and the bond rate.
    pub bond: Bond,
    /// Damping.
    pub damping: Damping,
}

/// Rolling resistance between grains: the moment slot of the contact law.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Rolling {
    /// Discs roll freely: no moment at a contact (the paper's model).
    #[default]
    None,
    /// PFC's `rrlinear`: a moment spring `k_r = kr_ratio · ks R̄²` on the relative
    /// rotation, capped at `μ_r R̄ F_n`, with `R̄ = R_A R_B / (R_A + R_B)`.
    Linear {
        /// Rolling friction coefficient μ_r, ≥ 0.
        mu_r: f64,
        /// Rolling stiffness over `ks R̄²`, > 0 (default 1, PFC's).
        #[serde(default = "one")]
        kr_ratio: f64,
    },
}

fn one() -> f64 {
    1.0
}

/// How a bond's shear strength depends on the normal force: the bond-strength slot.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ShearStrength {
    /// `F_s,max = cb_shears A_c` whatever the normal force (the paper's contact bond).
    #[default]
    Constant,
    /// Mohr–Coulomb, `F_s,max = cb_shears A_c + tan(φ_b) F_n` (PFC's parallel-bond
    /// `pb_coh` and `pb_fa`): stronger in compression, weaker in tension.
    MohrCoulomb {
        /// Bond friction angle φ_b [°], in [0, 90).
        phi_b_deg: f64,
    },
}

/// The scatter of bond strengths about `cb_tens` and `cb_shears`, drawn per bond from the
/// scene's seed.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum StrengthScatter {
    /// Every bond has the scene's strengths.
    #[default]
    None,
    /// Normal factors of mean 1 and coefficient of variation `cv`, in [0, 0.5] (redrawn
    /// below zero).
    Normal {
        /// Coefficient of variation.
        cv: f64,
    },
    /// Weibull factors of mean 1 and modulus (shape) `m`, in [1, 100]: cv 0.36 at m 3,
    /// 0.12 at m 10.
    Weibull {
        /// Weibull modulus.
        m: f64,
    },
}

impl Default for Contact {
    fn default() -> Self {
        Contact {
            stiffness: Stiffness::Deformability {
                emod_kpa: 5.0e5,
                kratio: 3.0,
            },
            fric: 0.6,
            rolling: Rolling::None,
            bond: Bond::default(),
            damping: Damping::default(),
        }
    }
}

/// Spring stiffness model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Stiffness {
    /// PFC's deformability method: `kn = Emod A_c / L`, `ks = kn / kratio`.
    Deformability {
        /// Effective modulus Emod \[kPa\].
        emod_kpa: f64,
        /// Normal-to-shear stiffness ratio kn/ks.
        kratio: f64,
    },
    /// Fixed stiffnesses for every contact, as LAMMPS and YADE users give them.
    Direct {
        /// Normal stiffness kn [N/m].
        kn_n_per_m: f64,
        /// Shear stiffness ks [N/m].
        ks_n_per_m: f64,
    },
}

/// Contact bonds: strengths, bond rate and bonding gap.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Bond {
    /// Tensile bond strength cb_tens \[kPa\]; force strength `cb_tens · A_c`.
    pub cb_tens_kpa: f64,
    /// Shear bond strength cb_shears \[kPa\]; force strength `cb_shears · A_c`.
    pub cb_shears_kpa: f64,
    /// Bond rate BR = bonded / all contacts at installation (Eq. 6), in [0, 1].
    pub bond_rate: f64,
    /// Grain pairs closer than this gap at the end of generation count as contacts when bonds
    /// are installed, as a fraction of the mean radius.
    pub bonding_gap_ratio: f64,
    /// PFC's absolute mode: a bond's reference is zero overlap, so one installed across a gap
    /// `g` starts in tension `kn g` (default `false`: stress-free, PFC's incremental mode).
    pub absolute_install: bool,
    /// Contacts that form after installation (during consolidation and shearing) are born
    /// bonded with the same strengths, as when PFC's contact model assignment table carries
    /// the bond method; they are not counted in the bond rate (default `false`).
    pub bond_new_contacts: bool,
    /// How the shear strength depends on the normal force (default `Constant`).
    pub shear_strength: ShearStrength,
    /// How each bond's strengths scatter about the means (default `None`).
    pub strength_scatter: StrengthScatter,
}

impl Default for Bond {
    fn default() -> Self {
        Bond {
            cb_tens_kpa: 2000.0,
            cb_shears_kpa: 2000.0,
            bond_rate: 1.0,
            bonding_gap_ratio: 0.01,
            absolute_install: false,
            bond_new_contacts: false,
            shear_strength: ShearStrength::Constant,
            strength_scatter: StrengthScatter::None,
        }
    }
}

/// Damping of the motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Damping {
    /// PFC local damping coefficient α in [0, 1): `F_d = −α |F| sign(v)` per degree of freedom.
    pub local: f64,
    /// Normal viscous dashpot as a fraction of critical damping (0 = off).
    pub viscous_normal: f64,
    /// Shear viscous dashpot as a fraction of critical damping (0 = off).
    pub viscous_shear: f64,
    /// Mass-proportional normal dashpot `γn` [1/s]: a coefficient `m_eff γn` on top of
    /// `viscous_normal`'s (LAMMPS `gran/hooke/history`'s damping, for comparisons; 0 = off).
    pub normal_gamma_per_s: f64,
}

impl Default for Damping {
    fn default() -> Self {
        Damping {
            local: 0.7,
            viscous_normal: 0.0,
            viscous_shear: 0.0,
            normal_gamma_per_s: 0.0,
        }
    }
}

/// Boundaries of the test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Boundary {
    /// The lateral boundary during consolidation and shearing.
    pub lateral: Lateral,
    /// Friction coefficient between grains and the platens (0 = frictionless).
    pub platen_friction: f64,
}

impl Default for Boundary {
    fn default() -> Self {
        Boundary {
            lateral: Lateral::Membrane(MembraneSpec::default()),
            platen_friction: 0.0,
        }
    }
}

/// Lateral boundary kind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Lateral {
    /// Flexible membrane of bonded disc chains loaded by Eq. 14.
    Membrane(MembraneSpec),
    /// Rigid lateral walls with a stress servo (the PFC "rigid boundary" test).
    RigidWalls {
        /// Friction coefficient between grains and the lateral walls.
        friction: f64,
    },
}

/// The flexible membrane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MembraneSpec {
    /// Diameter of the membrane discs [mm, after scaling]; `None` = the smallest particle diameter.
    pub disc_diameter_mm: Option<f64>,
    /// Stiffness of the lateral link between neighbouring membrane discs [N/m]. The links sum
    /// to nothing over a chain, so they do not change the mean σ3 it applies; they keep a grain
    /// from pushing one membrane disc out into a pocket that traps it.
    pub link_stiffness_n_per_m: f64,
    /// Friction coefficient between grains and membrane discs (0 = frictionless).
    pub friction: f64,
    /// Dashpots of the grain–membrane contacts (normal) and of the links between membrane discs,
    /// as a fraction of critical damping, in [0, 1]. The membrane discs themselves are undamped,
    /// so that the force they pass on averages to σ3; these internal dashpots stop them
    /// chattering.
    pub damping_ratio: f64,
    /// PFC's membrane: the chain carries axial load. Neighbours are joined by bonded contacts
    /// with normal stiffness `k_l` and shear stiffness `k_l / kratio`, the end discs ride on
    /// the platens, the others move freely (the chain may buckle), and the chain's end forces
    /// enter the platen reaction: two chains add about `2 k_l d_m ε / W` to σ1 while they
    /// hold. Default `false`: every disc at its fraction of the height, no axial load.
    pub carries_axial_load: bool,
    /// `k_l = Emod · 1 m` of the axial links, the grains' deformability for two equal discs
    /// \[kPa\]; `None` = the grains' Emod (or their kn, for given stiffnesses).
    pub axial_link_emod_kpa: Option<f64>,
    /// `k_l` of the axial links given directly [N/m], instead of `axial_link_emod_kpa`.
    pub axial_link_n_per_m: Option<f64>,
    /// Tensile and shear strength of an axial link as a stress over `d_m · 1 m` \[kPa\];
    /// `None` = unbreakable.
    pub axial_link_strength_kpa: Option<f64>,
    /// The axial links resist bending, as parallel bonds do: the membrane discs do not turn,
    /// so the links' shear springs hold the chain straight against buckling (default `true`).
    /// `false`: the discs turn and the links are pin joints, as contact bonds alone make
    /// them; such a chain buckles outward as soon as its axial force beats the pressure.
    pub axial_links_bend: bool,
    /// Bond the grain–membrane contacts within the bonding gap when the membrane goes on,
    /// with the grains' bond strengths, all of them (the bond rate does not reach them), as
    /// PFC's bond method applied to every contact does. Default `false`.
    pub bond_grains: bool,
}

impl Default for MembraneSpec {
    fn default() -> Self {
        MembraneSpec {
            disc_diameter_mm: None,
            link_stiffness_n_per_m: 1.0e6,
            friction: 0.0,
            damping_ratio: 0.5,
            carries_axial_load: false,
            axial_link_emod_kpa: None,
            axial_link_n_per_m: None,
            axial_link_strength_kpa: None,
            axial_links_bend: true,
            bond_grains: false,
        }
    }
}

/// The laboratory test and its stages (SPEC §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Protocol {
    /// Which test.
    pub test: TestKind,
    /// Confining pressures σ3 \[kPa\]; one biaxial test each, run in parallel.
    pub confining_kpa: Vec<f64>,
    /// Speed of each moving platen toward the specimen centre during shearing [m/s].
    pub loading_rate_m_s: f64,
    /// Which platens move while shearing; `None` is the test's convention (both for
    /// `Biaxial`, the top one for `Oedometer`).
    pub platen_motion: Option<PlatenMotion>,
    /// The platens ramp up to the loading rate over this many elastic wave transits of the
    /// specimen height (0 = start at full speed); peaks count after the ramp.
    pub loading_ramp_transits: f64,
    /// Axial strain at which shearing stops.
    pub final_strain: f64,
    /// Stop shearing early once `q` has fallen below this fraction of its peak so far (the
    /// strength is then the peak; the paper scenes use 0.5 unconfined, 0.7 confined); `None`
    /// shears to `final_strain`.
    pub post_peak_stop: Option<f64>,
    /// Axial strain between two records of the stress–strain curve.
    pub record_strain_interval: f64,
    /// Consolidation ends when every measured boundary stress is within this relative error of σ3.
    pub consolidation_stress_tol: f64,
    /// ... and the unbalanced-force ratio is below this.
    pub consolidation_ratio: f64,
    /// Largest number of steps of one generation or consolidation stage.
    pub max_stage_steps: u64,
    /// Servo gain as a fraction of the stable gain (PFC's α in `G = α A / (Σk Δt)`), in (0, 1].
    pub servo_gain: f64,
    /// Largest servo wall speed [m/s].
    pub servo_max_velocity_m_s: f64,
    /// Fraction of the peak stress bounding the modulus fit window, `[low, high]` (or
    /// `(low, high)`).
    #[serde(deserialize_with = "pair")]
    pub modulus_window: [f64; 2],
}

impl Default for Protocol {
    fn default() -> Self {
        Protocol {
            test: TestKind::Biaxial,
            confining_kpa: vec![100.0, 200.0, 300.0, 400.0],
            loading_rate_m_s: 0.02,
            platen_motion: None,
            loading_ramp_transits: 3.0,
            final_strain: 0.15,
            post_peak_stop: None,
            record_strain_interval: 0.001,
            consolidation_stress_tol: 0.01,
            consolidation_ratio: 1.0e-3,
            max_stage_steps: 2_000_000,
            servo_gain: 0.5,
            servo_max_velocity_m_s: 0.1,
            modulus_window: [0.1, 0.5],
        }
    }
}

/// Which platens move while shearing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum PlatenMotion {
    /// Both platens toward the centre, each at the loading rate.
    Both,
    /// The top platen down at the loading rate, the bottom one fixed (most codes and labs).
    Top,
}

/// Time integration and neighbour search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Numerics {
    /// Time step as a fraction of the critical time step, in (0, 1].
    pub dt_safety: f64,
    /// A fixed time step \[s\] instead of `dt_safety × dt_crit`, for side-by-side comparisons
    /// with other codes; `None` = automatic.
    pub dt_s: Option<f64>,
    /// Verlet skin as a fraction of the mean radius.
    pub verlet_skin_ratio: f64,
    /// Density scaling: every inertial mass is multiplied by this (1 = physical density).
    pub density_scaling: f64,
    /// A disc overlapping another by more than this fraction of the smaller radius is an
    /// instability.
    pub max_overlap_ratio: f64,
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            dt_safety: 0.8,
            dt_s: None,
            verlet_skin_ratio: 0.2,
            density_scaling: 1.0,
            max_overlap_ratio: 0.5,
        }
    }
}

/// Largest scene file read \[bytes\]: a scene is a page of text, not a data file.
pub const MAX_SCENE_BYTES: u64 = 1 << 20;

impl Scene {
    /// Reads and parses a scene file; syntax errors carry `file:line:column`.
    pub fn load(path: &Path) -> Result<Scene> {
        Scene::parse(&read_text(path, MAX_SCENE_BYTES)?, path)
    }

    /// Parses scene text; `path` is only used in error messages.
    pub fn parse(text: &str, path: &Path) -> Result<Scene> {
        parse_ron(text, path)
    }

    /// The scene as pretty RON, every default filled in.
    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::new().struct_names(true);
        ron::ser::to_string_pretty(self, config).expect("a Scene always serialises")
    }
}

/// Parses a RON input file's text (a scene, a calibration); syntax errors carry
/// `file:line:column`, and `path` is only used in them.
pub fn parse_ron<T: serde::de::DeserializeOwned>(text: &str, path: &Path) -> Result<T> {
    ron::Options::default()
        .from_str::<T>(text)
        .map_err(|e| Error::SceneSyntax {
            path: path.to_path_buf(),
            line: e.span.start.line,
            column: e.span.start.col,
            message: match e.code {
                // RON's own advice here ("try the raw identifier") misleads: a struct was
                // written as a tuple.
                ron::error::Error::SuggestRawIdentifier(found) => format!(
                    "expected `field: value`, found `{found}`: write this struct's fields by name (see docs/scene.md)"
                ),
                code => code.to_string(),
            },
        })
}

/// Reads a text input of at most `max_bytes`: a regular file, in UTF-8. Refuses before reading
/// more (a device or a huge file), and names the byte, line and column of invalid UTF-8.
pub fn read_text(path: &Path, max_bytes: u64) -> Result<String> {
    let refuse = |reason: String| Error::Input {
        path: path.to_path_buf(),
        reason,
    };
    if path.as_os_str().is_empty() {
        return Err(refuse("the file name is empty".into()));
    }
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
    if !meta.is_file() {
        return Err(refuse(
            "is not a regular file (a folder or a device)".into(),
        ));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(max_bytes + 1).read_to_end(&mut bytes))
        .map_err(|e| Error::io(path, e))?;
    if bytes.len() as u64 > max_bytes {
        return Err(refuse(format!(
            "is larger than the {max_bytes} bytes allowed for this kind of input"
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let before = &e.as_bytes()[..at];
        let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
        let start = before
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |k| k + 1);
        let column = 1 + String::from_utf8_lossy(&before[start..]).chars().count();
        refuse(format!(
            "invalid UTF-8 at byte {at} (line {line}, column {column}); save the file as UTF-8"
        ))
    })
}

/// Reads `[low, high]` or `(low, high)`: docs and users write a list, RON writes a tuple.
fn pair<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<[f64; 2], D::Error> {
    struct Pair;
    impl<'de> serde::de::Visitor<'de> for Pair {
        type Value = [f64; 2];
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            write!(f, "two numbers, [low, high]")
        }
        fn visit_seq<A: serde::de::SeqAccess<'de>>(
            self,
            mut seq: A,
        ) -> std::result::Result<[f64; 2], A::Error> {
            let mut next = |k| {
                seq.next_element::<f64>()?
                    .ok_or_else(|| serde::de::Error::invalid_length(k, &self))
            };
            let pair = [next(0)?, next(1)?];
            match seq.next_element::<f64>()? {
                None => Ok(pair),
                Some(_) => Err(serde::de::Error::invalid_length(3, &self)),
            }
        }
    }
    d.deserialize_any(Pair)
}
