//! The ground floor's store: files of serialised state written atomically (a temporary file
//! renamed over the old one) behind a header, and read back only by a build of the same
//! source ([`BUILD`]) for the same resolved scene. Checkpoints and stored packings are such
//! files.

use crate::error::{Error, Result};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

/// Layout version of the stored files; with the program version and [`BUILD`], it must
/// match.
pub const FORMAT: u32 = 3;

/// Fingerprint of what this program was built from (`src/`, `Cargo.toml`, `Cargo.lock`, the
/// compiler and the target; `build.rs`): any other build may step differently, so it
/// continues from no checkpoint of this one.
pub const BUILD: &str = env!("LOESS_DEM_BUILD");

/// What identifies a checkpoint's origin.
#[derive(Debug, Serialize, Deserialize, PartialEq)]
struct Header {
    /// `loess-dem` version that wrote it.
    version: String,
    /// [`FORMAT`] of the file.
    format: u32,
    /// The resolved scene (every default filled in) of the run.
    scene: String,
    /// [`BUILD`] of the program that wrote it.
    build: String,
}

impl Header {
    fn of(scene: &str) -> Self {
        Header {
            version: env!("CARGO_PKG_VERSION").into(),
            format: FORMAT,
            scene: scene.into(),
            build: BUILD.into(),
        }
    }
}

/// Writes `value` with the header of `scene` to `path`, atomically.
pub fn write<T: Serialize>(path: &Path, scene: &str, value: &T) -> Result<()> {
    let value = postcard::to_stdvec(value).expect("stored state serialises");
    write_encoded(path, scene, &value)
}

/// [`write()`] of a value already encoded (postcard), as an erased checkpoint gives it.
pub fn write_encoded(path: &Path, scene: &str, value: &[u8]) -> Result<()> {
    let io = |e| Error::io(path, e);
    let mut bytes = postcard::to_stdvec(&Header::of(scene)).expect("a header serialises");
    bytes.extend_from_slice(value);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(io)?;
    }
    // A name of this writer's own: runs sharing a packing store may write one file at once.
    static WRITES: AtomicU64 = AtomicU64::new(0);
    let n = WRITES.fetch_add(1, Ordering::Relaxed);
    let tmp = path.with_extension(format!("{}.{n}.tmp", std::process::id()));
    std::fs::write(&tmp, bytes).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)
}

/// How old a temporary file of [`write()`] must be to count as a killed writer's: a writer
/// writes it in one call and renames it at once.
pub const STALE_WRITE: Duration = Duration::from_secs(600);

/// Removes the temporary files that writers killed between their write and their rename
/// left in `dir` (older than [`STALE_WRITE`]); what cannot be read or removed is left.
pub fn remove_stale_writes(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let stale = (entry.metadata().and_then(|m| m.modified()).ok())
            .and_then(|t| t.elapsed().ok())
            .is_some_and(|age| age > STALE_WRITE);
        if stale && path.extension().is_some_and(|e| e == "tmp") {
            let _ = std::fs::remove_file(&path);
        }
    }
}

/// Reads the checkpoint at `path`, refusing one written by another version or for another
/// scene than `scene`.
pub fn read<T: DeserializeOwned>(path: &Path, scene: &str) -> Result<T> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let refuse = |reason: String| Error::Input {
        path: path.to_path_buf(),
        reason,
    };
    let (header, rest): (Header, _) = postcard::take_from_bytes(&bytes)
        .map_err(|e| refuse(format!("not a loess-dem checkpoint ({e})")))?;
    let ours = Header::of(scene);
    if (header.version.as_str(), header.format) != (ours.version.as_str(), ours.format) {
        return Err(refuse(format!(
            "written by loess-dem {} (checkpoint format {}); this is {} (format {}): rerun the scene",
            header.version, header.format, ours.version, ours.format
        )));
    }
    if header.build != ours.build {
        return Err(refuse(format!(
            "written by a build of other code (source {}; this is {}): continue it with that \
             build, or remove the folder and run the scene again",
            header.build, ours.build
        )));
    }
    if header.scene != ours.scene {
        return Err(refuse(
            "written for another scene than the folder's scene.resolved.ron: rerun the scene"
                .into(),
        ));
    }
    postcard::from_bytes(rest).map_err(|e| refuse(format!("damaged checkpoint ({e})")))
}
