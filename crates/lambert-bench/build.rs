//! Tells the tests whether the peer scripts' inputs (`$PEERS_ROOT/inputs`, by default
//! `~/.cache/lambert-peers/inputs`, made by `bash ../shared/bench/peers/setup.sh`) are
//! there: tests that compare against them are compiled as ignored, with the reason in the
//! test summary, when they are not.

use std::path::PathBuf;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(peers_inputs)");
    println!("cargo::rerun-if-env-changed=PEERS_ROOT");
    let inputs = match std::env::var_os("PEERS_ROOT") {
        Some(root) => PathBuf::from(root).join("inputs"),
        None => PathBuf::from(std::env::var_os("HOME").unwrap_or_default()).join(".cache/lambert-peers/inputs"),
    };
    println!("cargo::rerun-if-changed={}", inputs.display());
    if inputs.join("sphere_20k.ply").is_file() && inputs.join("sphere_1m.ply").is_file() {
        println!("cargo::rustc-cfg=peers_inputs");
    }
}
