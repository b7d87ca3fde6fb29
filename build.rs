//! Fingerprints what this program is built from (`LOESS_DEM_BUILD`): every file under `src/`,
//! the manifest and the locked dependencies, the compiler and the target. Checkpoints and
//! stored packings carry it, so that a build of other code never continues from them (its
//! steps need not give the same bits).

use std::hash::{DefaultHasher, Hasher};
use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    let mut files = vec![PathBuf::from("Cargo.toml"), PathBuf::from("Cargo.lock")];
    collect(Path::new("src"), &mut files);
    files.sort();
    let mut hash = DefaultHasher::new();
    for f in &files {
        let bytes = std::fs::read(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        hash.write(f.to_string_lossy().as_bytes());
        hash.write(&bytes);
    }
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let version = Command::new(&rustc).arg("-vV").output().map(|o| o.stdout);
    hash.write(&version.unwrap_or_else(|e| panic!("{rustc} -vV: {e}")));
    hash.write(std::env::var("TARGET").unwrap_or_default().as_bytes());
    println!("cargo:rustc-env=LOESS_DEM_BUILD={:016x}", hash.finish());
    for watched in ["src", "Cargo.toml", "Cargo.lock"] {
        println!("cargo:rerun-if-changed={watched}");
    }
}

/// Every file under `dir`, recursively.
fn collect(dir: &Path, files: &mut Vec<PathBuf>) {
    let entries = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for path in entries.map(|e| e.expect("a readable folder entry").path()) {
        if path.is_dir() {
            collect(&path, files);
        } else {
            files.push(path);
        }
    }
}
