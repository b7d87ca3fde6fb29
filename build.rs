//! Fingerprints what this program is built from (`LOESS_DEM_BUILD`): every file under `src/`,
//! the manifests and the locked dependencies, the package (the 2D or the 3D build of that
//! source), the compiler and the target. Checkpoints and stored packings carry it, so that a
//! build of other code never continues from them (its steps need not give the same bits).
//! Both packages run it: `crates/loess-dem3d` names it as its build script.

use std::hash::{DefaultHasher, Hasher};
use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    let package = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("run by cargo"));
    // The source tree's root: this package's folder, or the one two above crates/loess-dem3d.
    let root = package
        .ancestors()
        .find(|dir| dir.join("src/lib.rs").is_file())
        .expect("src/lib.rs above the package")
        .to_path_buf();
    let mut files = vec![
        root.join("Cargo.toml"),
        root.join("Cargo.lock"),
        package.join("Cargo.toml"),
    ];
    collect(&root.join("src"), &mut files);
    files.sort();
    files.dedup();
    let mut hash = DefaultHasher::new();
    hash.write(
        std::env::var("CARGO_PKG_NAME")
            .unwrap_or_default()
            .as_bytes(),
    );
    for f in &files {
        let bytes = std::fs::read(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        hash.write(
            f.strip_prefix(&root)
                .unwrap_or(f)
                .to_string_lossy()
                .as_bytes(),
        );
        hash.write(&bytes);
    }
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let version = Command::new(&rustc).arg("-vV").output().map(|o| o.stdout);
    hash.write(&version.unwrap_or_else(|e| panic!("{rustc} -vV: {e}")));
    hash.write(std::env::var("TARGET").unwrap_or_default().as_bytes());
    println!("cargo:rustc-env=LOESS_DEM_BUILD={:016x}", hash.finish());
    for watched in [
        root.join("src"),
        root.join("Cargo.toml"),
        root.join("Cargo.lock"),
    ] {
        println!("cargo:rerun-if-changed={}", watched.display());
    }
    println!(
        "cargo:rerun-if-changed={}",
        package.join("Cargo.toml").display()
    );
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
