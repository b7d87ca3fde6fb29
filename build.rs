//! Fingerprints the source this program is built from (`LOESS_DEM_BUILD`): every file under
//! `src/` and the locked dependencies. Checkpoints and stored packings carry it, so that a
//! build of other code never continues from them (its steps would not give the same bits).

use std::hash::{DefaultHasher, Hasher};
use std::path::{Path, PathBuf};

fn main() {
    let mut files = vec![PathBuf::from("Cargo.lock")];
    collect(Path::new("src"), &mut files);
    files.sort();
    let mut hash = DefaultHasher::new();
    for f in &files {
        hash.write(f.to_string_lossy().as_bytes());
        hash.write(&std::fs::read(f).unwrap_or_default());
    }
    println!("cargo:rustc-env=LOESS_DEM_BUILD={:016x}", hash.finish());
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=Cargo.lock");
}

/// Every file under `dir`, recursively.
fn collect(dir: &Path, files: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for path in entries.filter_map(|e| e.ok()).map(|e| e.path()) {
        if path.is_dir() {
            collect(&path, files);
        } else {
            files.push(path);
        }
    }
}
