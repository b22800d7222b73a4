//! Tells the tests whether the optional shared assets (`../shared/assets` beside the
//! repository) are there: tests that sweep them are compiled as ignored, with the reason in
//! the test summary, when they are not.

use std::path::PathBuf;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(shared_assets)");
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let assets = manifest.join("../../../shared/assets");
    println!("cargo::rerun-if-changed={}", assets.display());
    if assets.is_dir() {
        println!("cargo::rustc-cfg=shared_assets");
    }
}
