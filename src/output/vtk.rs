//! ParaView frames of a test: per frame, the discs as points and the contacts as lines, in XML
//! PolyData files (`.vtp`, written with `vtkio`), and one `.pvd` collection per test whose
//! time is the axial strain, so that ParaView plays the series against the strain.

use crate::error::{Error, Result};
use crate::math::{DIM, Tangent, Vector};
use crate::world::World;
use crate::world::contacts::{Bond, BreakMode};
use std::path::{Path, PathBuf};
use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataSet, Piece, PolyDataPiece, Version, VertexNumbers, Vtk,
};

/// Bond state of a contact line: `bond` cell data.
pub mod bond_state {
    /// Never bonded.
    pub const NONE: u8 = 0;
    /// Intact bond.
    pub const INTACT: u8 = 1;
    /// Broken in tension.
    pub const TENSION: u8 = 2;
    /// Broken in shear.
    pub const SHEAR: u8 = 3;
}

/// The frames of one test, in `dir`: `grains_NNNN.vtp`, `contacts_NNNN.vtp` and
/// `series.pvd`.
pub struct Series {
    dir: PathBuf,
    /// The grains' positions at bonding: the origin of their displacement.
    reference: Vec<Vector>,
    /// Strain and file stem of every frame written.
    frames: Vec<(f64, String)>,
}

impl Series {
    /// A series in `dir` (created), measuring displacements from `reference`. A series that
    /// `dir` holds already (a resumed test's) keeps its frames up to strain `from` (the
    /// checkpoint's: its frame, if one was due there, came before it).
    pub fn new(dir: &Path, reference: Vec<Vector>, from: f64) -> Result<Self> {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        let old = std::fs::read_to_string(dir.join("series.pvd")).unwrap_or_default();
        let frames = old
            .lines()
            .filter(|l| l.contains("part=\"0\""))
            .filter_map(|l| {
                let strain: f64 = l.split('"').nth(1)?.parse().ok()?;
                let stem = l.split("grains_").nth(1)?.split('.').next()?;
                (strain <= from).then(|| (strain, stem.to_string()))
            })
            .collect();
        Ok(Series {
            dir: dir.to_path_buf(),
            reference,
            frames,
        })
    }

    /// Writes a frame of `world` at axial strain `strain`, and the collection so far.
    pub fn write(&mut self, world: &World, strain: f64) -> Result<()> {
        let stem = format!("{:04}", self.frames.len());
        export(
            &self.dir.join(format!("grains_{stem}.vtp")),
            discs(world, &self.reference),
        )?;
        export(
            &self.dir.join(format!("contacts_{stem}.vtp")),
            contacts(world),
        )?;
        self.frames.push((strain, stem));
        let mut pvd = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n",
        );
        for (strain, stem) in &self.frames {
            for (part, kind) in ["grains", "contacts"].iter().enumerate() {
                pvd.push_str(&format!(
                    "    <DataSet timestep=\"{strain:e}\" part=\"{part}\" file=\"{kind}_{stem}.vtp\"/>\n"
                ));
            }
        }
        pvd.push_str("  </Collection>\n</VTKFile>\n");
        super::write_text(&self.dir.join("series.pvd"), &pvd)
    }

    /// The strain of the last frame, if any.
    pub fn last_strain(&self) -> Option<f64> {
        self.frames.last().map(|f| f.0)
    }

    /// Frames written so far.
    pub fn len(&self) -> usize {
        self.frames.len()
    }

    /// Whether no frame was written yet.
    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }
}

fn export(path: &Path, piece: PolyDataPiece) -> Result<()> {
    let vtk = Vtk {
        version: Version::new_xml(1, 0),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        data: DataSet::PolyData {
            meta: None,
            pieces: vec![Piece::Inline(Box::new(piece))],
        },
        file_path: None,
    };
    vtk.export(path).map_err(|e| Error::Input {
        path: path.to_path_buf(),
        reason: format!("could not write the VTK frame: {e}"),
    })
}

/// Every disc centre (in 2D in the plane z = 0).
fn points(world: &World) -> Vec<f64> {
    vectors(world.discs.discs.iter().map(|d| d.pos))
}

/// Vectors as VTK's three components (in 2D with z = 0).
fn vectors(v: impl Iterator<Item = Vector>) -> Vec<f64> {
    v.flat_map(|v| std::array::from_fn::<f64, 3, _>(|a| if a < DIM { v[a] } else { 0.0 }))
        .collect()
}

/// An angular or tangential quantity (a spin, a shear force): in 2D a scalar, its component
/// out of the plane or along `perp(n)`; in 3D a vector.
fn per_dimension(name: &str, values: impl Iterator<Item = Tangent>) -> Attribute {
    #[cfg(feature = "dim2")]
    return Attribute::scalars(name, 1).with_data(values.collect::<Vec<_>>());
    #[cfg(feature = "dim3")]
    return Attribute::vectors(name).with_data(vectors(values));
}

/// Grains and membrane discs as vertices: `radius`, `velocity`, `spin`, `displacement` since
/// bonding (zero for membrane discs) and `membrane` (1 for a membrane disc).
fn discs(world: &World, reference: &[Vector]) -> PolyDataPiece {
    let discs = &world.discs.discs;
    let n = discs.len() as u64;
    let displacement = discs
        .iter()
        .enumerate()
        .map(|(k, d)| reference.get(k).map_or(Vector::zeros(), |r| d.pos - r));
    let membrane: Vec<u8> = (0..discs.len())
        .map(|k| u8::from(k >= world.discs.grains))
        .collect();
    PolyDataPiece {
        points: points(world).into(),
        verts: Some(VertexNumbers::XML {
            connectivity: (0..n).collect(),
            offsets: (1..=n).collect(),
        }),
        lines: None,
        polys: None,
        strips: None,
        data: Attributes {
            point: vec![
                Attribute::scalars("radius", 1)
                    .with_data(discs.iter().map(|d| d.radius).collect::<Vec<_>>()),
                Attribute::vectors("velocity").with_data(vectors(discs.iter().map(|d| d.vel))),
                per_dimension("spin", discs.iter().map(|d| d.omega)),
                Attribute::vectors("displacement").with_data(vectors(displacement)),
                Attribute::scalars("membrane", 1).with_data(membrane),
            ],
            cell: Vec::new(),
        },
    }
}

/// Disc–disc contacts that carry a force or a bond, or lost one, as lines between the
/// centres: `force_n` (compression positive), `force_s` [N] and `bond` ([`bond_state`]).
fn contacts(world: &World) -> PolyDataPiece {
    let shown: Vec<_> = world
        .contacts
        .iter()
        .filter(|(_, c)| {
            c.force_n != 0.0
                || c.force_s != nalgebra::zero::<Tangent>()
                || !matches!(c.bond, Bond::None | Bond::Ready { .. })
        })
        .collect();
    let state = |b: &Bond| match b {
        Bond::None | Bond::Ready { .. } => bond_state::NONE,
        Bond::Intact { .. } => bond_state::INTACT,
        Bond::Broken {
            mode: BreakMode::Tension,
            ..
        } => bond_state::TENSION,
        Bond::Broken {
            mode: BreakMode::Shear,
            ..
        } => bond_state::SHEAR,
    };
    PolyDataPiece {
        points: points(world).into(),
        verts: None,
        lines: Some(VertexNumbers::XML {
            connectivity: shown
                .iter()
                .flat_map(|(p, _)| [u64::from(p.i.0), u64::from(p.j.0)])
                .collect(),
            offsets: (1..=shown.len() as u64).map(|k| 2 * k).collect(),
        }),
        polys: None,
        strips: None,
        data: Attributes {
            point: Vec::new(),
            cell: vec![
                Attribute::scalars("force_n", 1)
                    .with_data(shown.iter().map(|(_, c)| c.force_n).collect::<Vec<_>>()),
                per_dimension("force_s", shown.iter().map(|(_, c)| c.force_s)),
                Attribute::scalars("bond", 1).with_data(
                    shown
                        .iter()
                        .map(|(_, c)| state(&c.bond))
                        .collect::<Vec<_>>(),
                ),
            ],
        },
    }
}
