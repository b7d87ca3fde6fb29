//! Reading ParaView frames back with `vtkio`, for the tests of both packages.

use std::path::Path;
use vtkio::model::{Attribute, DataSet, Piece, PolyDataPiece, Vtk};

/// The first piece of the PolyData file at `path`.
pub fn piece(path: &Path) -> PolyDataPiece {
    let vtk = Vtk::import(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let DataSet::PolyData { pieces, .. } = vtk.data else {
        panic!("{} is not PolyData", path.display());
    };
    match pieces.into_iter().next() {
        Some(Piece::Inline(p)) => *p,
        _ => panic!("{} has no inline piece", path.display()),
    }
}

/// The data array `name` of `attributes`, as f64.
pub fn array(attributes: &[Attribute], name: &str) -> Vec<f64> {
    attributes
        .iter()
        .find_map(|a| match a {
            Attribute::DataArray(d) if d.name == name => d.data.clone().cast_into::<f64>(),
            _ => None,
        })
        .unwrap_or_else(|| panic!("no array {name}"))
}
