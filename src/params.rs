//! Checked parameters in SI units: what the engine reads. Built once from a scene by
//! [`crate::scene::validate`]; plain data with public fields. The scene names the kinds that
//! need no checking ([`TestKind`], [`Output`]) from here, so that the engine reads no scene type.

use crate::math::Vector;
use serde::{Deserialize, Serialize};

/// Everything a run needs, checked and in SI units.
#[derive(Debug, Clone)]
pub struct Params {
    /// Scene name.
    pub name: String,
    /// Seed of the random stream.
    pub seed: u64,
    /// Grains and size distribution.
    pub material: MaterialParams,
    /// Specimen box and particle source.
    pub specimen: SpecimenParams,
    /// Material genesis.
    pub generation: GenerationParams,
    /// Contact law between grains.
    pub law: ContactLaw,
    /// Bond installation.
    pub bonding: BondingParams,
    /// Boundaries.
    pub boundary: BoundaryParams,
    /// Test protocol.
    pub protocol: ProtocolParams,
    /// Integration and neighbour settings.
    pub numerics: NumericsParams,
    /// Outputs asked for.
    pub output: Output,
}

/// Grain material (SPEC §1).
#[derive(Debug, Clone)]
pub struct MaterialParams {
    /// Grain density ρs = Gs ρw [kg/m³].
    pub grain_density: f64,
    /// 3D void ratio from the dry density, Eq. 9.
    pub void_ratio_3d: f64,
    /// Target porosity of the specimen: Table 1's n2d in 2D, n3d (Eq. 8) in 3D.
    pub porosity: f64,
    /// Size bands after the size factor, fractions normalised to 1.
    pub bands: Vec<Band>,
}

/// One size band \[m\].
#[derive(Debug, Clone, Copy)]
pub struct Band {
    /// Smallest diameter \[m\].
    pub d_min: f64,
    /// Largest diameter \[m\].
    pub d_max: f64,
    /// Number fraction of the band.
    pub fraction: f64,
}

impl MaterialParams {
    /// Mean diameter D of Eq. 7: band mid-points weighted by the fractions \[m\].
    pub fn mean_diameter(&self) -> f64 {
        self.bands
            .iter()
            .map(|b| 0.5 * (b.d_min + b.d_max) * b.fraction)
            .sum()
    }

    /// Smallest diameter of the distribution \[m\].
    pub fn min_diameter(&self) -> f64 {
        self.bands
            .iter()
            .map(|b| b.d_min)
            .fold(f64::INFINITY, f64::min)
    }

    /// Largest diameter of the distribution \[m\].
    pub fn max_diameter(&self) -> f64 {
        self.bands.iter().map(|b| b.d_max).fold(0.0, f64::max)
    }
}

/// Specimen box and where its particles come from.
#[derive(Debug, Clone)]
pub struct SpecimenParams {
    /// Width \[m\].
    pub width: f64,
    /// Height \[m\].
    pub height: f64,
    /// Depth \[m\] (3D; a cylinder's is its width).
    #[cfg(feature = "dim3")]
    pub depth: f64,
    /// The specimen's shape (3D): a cuboid, or a cylinder of diameter `width`.
    #[cfg(feature = "dim3")]
    pub shape: crate::scene::SpecimenShape,
    /// Explicit particles `(centre, radius)` \[m\], or `None` to generate.
    pub particles: Option<Vec<(Vector, f64)>>,
    /// Grain friction of an imported packing's relaxation.
    pub relax_friction: f64,
}

impl SpecimenParams {
    /// The box's size: width and height (and depth in 3D) \[m\]; a cylinder's bounding box.
    pub fn size(&self) -> Vector {
        #[cfg(feature = "dim2")]
        return Vector::new(self.width, self.height);
        #[cfg(feature = "dim3")]
        return Vector::new(self.width, self.height, self.depth);
    }

    /// The specimen's volume \[m³\] (its area times the discs' unit thickness in 2D).
    pub fn volume(&self) -> f64 {
        self.size().product() * self.section_fraction()
    }

    /// The specimen's section over its bounding box's: 1 for a box, `π/4` for a cylinder.
    pub fn section_fraction(&self) -> f64 {
        #[cfg(feature = "dim3")]
        if self.shape == crate::scene::SpecimenShape::Cylinder {
            return std::f64::consts::FRAC_PI_4;
        }
        1.0
    }

    /// Whether a disc of radius `r` centred at `p` lies inside the specimen's shape (the
    /// bounding box is the placement's own bound).
    pub fn holds(&self, p: Vector, r: f64) -> bool {
        #[cfg(feature = "dim2")]
        let shape = crate::scene::SpecimenShape::Cuboid;
        #[cfg(feature = "dim3")]
        let shape = self.shape;
        shape_holds(shape, self.width, p, r)
    }
}

/// Whether a disc of radius `r` centred at `p` lies inside a specimen of `shape`, `width`
/// across: in a cylinder, within its tube about the box's vertical axis; a cuboid is its
/// bounding box, which the caller bounds.
pub fn shape_holds(shape: crate::scene::SpecimenShape, width: f64, p: Vector, r: f64) -> bool {
    #[cfg(feature = "dim3")]
    if shape == crate::scene::SpecimenShape::Cylinder {
        let half = 0.5 * width;
        let off = crate::math::radial(p - Vector::new(half, 0.0, half));
        return off.norm() <= half - r;
    }
    let _ = (shape, width, p, r);
    true
}

/// Material genesis in SI (SPEC §1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GenerationParams {
    /// Isotropic stress p0 held by the radius servo \[Pa\].
    pub stress: f64,
    /// Relative error of the mean stress that counts as p0.
    pub stress_tolerance: f64,
    /// Grain friction at the start of growth.
    pub friction_start: f64,
    /// Factor by which the friction is lowered while the packing is too loose.
    pub friction_factor: f64,
    /// Below this friction the next reduction is to 0.
    pub friction_min: f64,
    /// Absolute porosity tolerance.
    pub porosity_tolerance: f64,
    /// Equilibrium unbalanced-force ratio.
    pub equilibrium_ratio: f64,
    /// Largest floater fraction left.
    pub floater_limit: f64,
    /// Whether the grains' rotation is fixed during genesis.
    pub fixed_rotation: bool,
}

#[cfg(feature = "dim2")]
pub use crate::math::THICKNESS;

/// How contact spring stiffnesses are set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StiffnessModel {
    /// `kn = Emod A_c / L`, `ks = kn / kratio` (SPEC §2).
    Deformability {
        /// Effective modulus \[Pa\].
        emod: f64,
        /// kn / ks.
        kratio: f64,
    },
    /// The same kn, ks [N/m] for every contact.
    Direct {
        /// Normal stiffness [N/m].
        kn: f64,
        /// Shear stiffness [N/m].
        ks: f64,
    },
}

/// The contact law's slots (SPEC §2): stiffness, friction, bond strengths, dashpots, and the
/// sub-models beyond the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    /// Spring stiffness model.
    pub stiffness: StiffnessModel,
    /// Coulomb friction coefficient between grains.
    pub fric: f64,
    /// Tensile bond strength as a stress \[Pa\].
    pub cb_tens: f64,
    /// Shear bond strength as a stress \[Pa\].
    pub cb_shears: f64,
    /// Normal dashpot, fraction of critical damping (0 = off).
    pub viscous_normal: f64,
    /// Shear dashpot, fraction of critical damping (0 = off).
    pub viscous_shear: f64,
    /// Mass-proportional normal dashpot γn [1/s] (0 = off).
    pub normal_gamma: f64,
    /// Grain pairs that come into the neighbour lists get a [`Bond::Ready`]: they are born
    /// bonded when they touch. Off in `Params::law`; a test's stages turn it on from
    /// [`BondingParams::new_contacts`], so that genesis never bonds.
    ///
    /// [`Bond::Ready`]: crate::world::contacts::Bond::Ready
    pub bond_new_contacts: bool,
    /// Rolling resistance between grains, or `None` for free rolling.
    pub rolling: Option<Rolling>,
    /// The bonds' shear strength grows with compression by this `tan φ_b` (0: constant).
    pub bond_friction: f64,
    /// How each bond's strengths scatter about `cb_tens`, `cb_shears`.
    pub scatter: StrengthScatter,
}

impl ContactLaw {
    /// The paper's law of these springs, friction and bond strengths \[Pa\]: no dashpots,
    /// no sub-models, no bonds born later.
    pub fn linear_contact_bond(
        stiffness: StiffnessModel,
        fric: f64,
        cb_tens: f64,
        cb_shears: f64,
    ) -> Self {
        ContactLaw {
            stiffness,
            fric,
            cb_tens,
            cb_shears,
            viscous_normal: 0.0,
            viscous_shear: 0.0,
            normal_gamma: 0.0,
            bond_new_contacts: false,
            rolling: None,
            bond_friction: 0.0,
            scatter: StrengthScatter::None,
        }
    }
}

/// Rolling resistance (PFC's `rrlinear`; docs/scene.md, Sub-models): a moment spring
/// `k_r = kr_ratio · ks R̄²` limited by `μ_r R̄ F_n`, with `R̄ = R_A R_B / (R_A + R_B)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rolling {
    /// Rolling friction coefficient μ_r.
    pub mu_r: f64,
    /// Rolling stiffness over `ks R̄²`.
    pub kr_ratio: f64,
}

/// The scatter of bond strengths: each bond's drawn from a seeded distribution whose mean is
/// the scene's strength (docs/scene.md, Sub-models).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StrengthScatter {
    /// Every bond has the scene's strengths.
    None,
    /// Normal with this coefficient of variation, redrawn below zero.
    Normal {
        /// Coefficient of variation.
        cv: f64,
        /// Seed of the draws.
        seed: u64,
    },
    /// Weibull with this modulus.
    Weibull {
        /// Weibull modulus m (shape).
        modulus: f64,
        /// Seed of the draws.
        seed: u64,
    },
}

/// Bond installation (SPEC §2, Eq. 6).
#[derive(Debug, Clone, Copy)]
pub struct BondingParams {
    /// Target bond rate in [0, 1].
    pub rate: f64,
    /// Bonding gap as a fraction of the mean radius.
    pub gap_ratio: f64,
    /// PFC's absolute mode: a bond's reference is zero overlap, so one across a gap `g`
    /// starts in tension `kn g` (the default is stress-free, PFC's incremental mode).
    pub absolute: bool,
    /// Contacts that form after installation, during consolidation and shearing, are born
    /// bonded with the same strengths (not counted in the bond rate).
    pub new_contacts: bool,
}

/// Lateral boundary during consolidation and shear.
#[derive(Debug, Clone, Copy)]
pub enum LateralParams {
    /// Membrane of disc chains.
    Membrane {
        /// Membrane disc radius \[m\].
        radius: f64,
        /// Lateral link stiffness [N/m].
        link_stiffness: f64,
        /// Grain–membrane friction.
        friction: f64,
        /// Grain–membrane normal dashpot, fraction of critical damping.
        damping: f64,
        /// The links of a chain that carries axial load, or `None` for prescribed heights.
        axial: Option<AxialLinks>,
        /// Bond the grain–membrane contacts when the membrane goes on.
        bond_grains: bool,
    },
    /// Rigid lateral walls.
    RigidWalls {
        /// Grain–wall friction.
        friction: f64,
    },
}

/// The bonded links of a membrane chain that carries axial load (SPEC §3, PFC-style).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxialLinks {
    /// Normal stiffness `k_l` [N/m].
    pub kn: f64,
    /// Shear stiffness [N/m]: `k_l` over the grains' stiffness ratio.
    pub ks: f64,
    /// Tensile and shear strength of a link \[N\] (infinite: unbreakable).
    pub strength: f64,
    /// The links resist bending: the membrane discs do not turn, so the shear springs hold
    /// the chain straight, as parallel bonds do; else the discs turn and the links are pin
    /// joints.
    pub bending: bool,
}

/// Boundaries.
#[derive(Debug, Clone, Copy)]
pub struct BoundaryParams {
    /// Lateral boundary.
    pub lateral: LateralParams,
    /// Grain–platen friction.
    pub platen_friction: f64,
}

/// Test protocol in SI.
#[derive(Debug, Clone)]
pub struct ProtocolParams {
    /// Test kind.
    pub test: TestKind,
    /// Confining pressures \[Pa\].
    pub confining: Vec<f64>,
    /// Platen speed [m/s].
    pub loading_rate: f64,
    /// Whether only the top platen moves while shearing.
    pub top_only: bool,
    /// Platen ramp-up as elastic wave transits of the specimen height.
    pub loading_ramp_transits: f64,
    /// Final axial strain.
    pub final_strain: f64,
    /// Shearing stops once `q` falls below this fraction of its peak.
    pub post_peak_stop: Option<f64>,
    /// Strain between records.
    pub record_interval: f64,
    /// Consolidation relative stress tolerance.
    pub consolidation_stress_tol: f64,
    /// Consolidation equilibrium ratio.
    pub consolidation_ratio: f64,
    /// Step limit of one equilibrium of generation, or of consolidation.
    pub max_stage_steps: u64,
    /// Servo settings.
    pub servo: ServoParams,
    /// Modulus fit window as fractions of the strength.
    pub modulus_window: [f64; 2],
}

/// Stress servo of walls (PFC style, SPEC §3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoParams {
    /// Fraction α of the stable gain `A / (Σk Δt)`.
    pub gain: f64,
    /// Largest wall speed [m/s].
    pub max_velocity: f64,
}

/// Numerics.
#[derive(Debug, Clone, Copy)]
pub struct NumericsParams {
    /// dt / dt_critical.
    pub dt_safety: f64,
    /// A fixed time step \[s\], overriding the automatic one.
    pub fixed_dt: Option<f64>,
    /// Verlet skin as a fraction of the mean radius.
    pub skin_ratio: f64,
    /// Inertial mass multiplier.
    pub density_scaling: f64,
    /// Overlap / smaller radius that counts as an instability.
    pub max_overlap_ratio: f64,
    /// Local damping coefficient α of the integrator (SPEC §2).
    pub local_damping: f64,
}

/// Kind of laboratory test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum TestKind {
    /// Biaxial compression at each confining pressure.
    Biaxial,
    /// Oedometer (K0) compression: fixed lateral walls, the top platen moving down.
    Oedometer,
}

/// Which output files to write.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Output {
    /// Write `curves.csv` (and its per-σ3 parts as the run goes).
    pub curves: bool,
    /// Write `specimen.csv`, the bonded specimen `x_m,y_m,radius_m` before consolidation.
    pub specimen: bool,
    /// Write ParaView frames of every test (`vtk/test_<σ3>kpa/series.pvd`); `None` writes none.
    pub vtk: Option<VtkOutput>,
}

/// ParaView output: a frame at the start of each test, at the end of consolidation, every
/// `every_strain` of shearing and at its end.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VtkOutput {
    /// Axial strain between two frames of the shearing.
    pub every_strain: f64,
}

impl Default for VtkOutput {
    fn default() -> Self {
        VtkOutput {
            every_strain: 0.005,
        }
    }
}

impl Default for Output {
    fn default() -> Self {
        Output {
            curves: true,
            specimen: false,
            vtk: None,
        }
    }
}
