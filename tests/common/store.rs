//! The packings the integration tests share: in memory within a test binary, and through a
//! store under the target folder with the other binaries of the same build, so that a
//! specimen that several test files shear is generated once per build. The 3D package's
//! tests read this file too, for their own store.

use loess_dem::protocol::Packings;
use std::path::Path;
use std::sync::{Arc, LazyLock};

/// The shared packings, stored in `packings_<DIM>d` under the target folder. A stored packing
/// has the bits its genesis gives (`protocol::Packings::stored`), and any change to the
/// source generates it again: genesis is most of a reduced test's time.
pub fn packings() -> &'static Arc<Packings> {
    static PACKINGS: LazyLock<Arc<Packings>> = LazyLock::new(|| {
        let folder = format!("packings_{}d", loess_dem::math::DIM);
        let store = Path::new(env!("CARGO_TARGET_TMPDIR")).join(folder);
        Arc::new(Packings::stored(store).expect("the target folder is writable"))
    });
    &PACKINGS
}
