//! Replays the committed fuzz inputs through the harness: every file of
//! `fuzz/regressions/<target>/` (inputs that once crashed, hung or exhausted memory, each
//! fixed) and `fuzz/seeds/<target>/`. A panic in the harness fails the test; so does a
//! target with nothing to replay (a moved folder must not pass silently).

use std::path::{Path, PathBuf};

fn fuzz_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz")
}

/// The files of `fuzz/<kind>/<target>/`, sorted (none when the folder is absent).
fn inputs(kind: &str, target: &str) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(fuzz_dir().join(kind).join(target)) else { return Vec::new() };
    let mut files: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).filter(|p| p.is_file()).collect();
    files.sort();
    files
}

fn replay(target: &str) {
    lambert_fuzz::render_every_input();
    let (_, run) = lambert_fuzz::TARGETS.iter().find(|(name, _)| *name == target).expect("a target of the harness");
    let seeds = inputs("seeds", target);
    let regressions = inputs("regressions", target);
    assert!(!seeds.is_empty(), "no seeds in {}", fuzz_dir().join("seeds").join(target).display());
    for file in seeds.iter().chain(&regressions) {
        let data = std::fs::read(file).unwrap();
        eprintln!("replaying {}", file.display());
        run(&data);
    }
    eprintln!("{target}: {} seeds and {} regression inputs replayed", seeds.len(), regressions.len());
}

macro_rules! replay_tests {
    ($($target:ident),*) => {
        $(#[test] fn $target() { replay(stringify!($target)); })*

        #[test]
        fn every_target_is_replayed() {
            let tested = [$(stringify!($target)),*];
            for (name, _) in lambert_fuzz::TARGETS {
                assert!(tested.contains(name), "add {name} to replay_tests!");
            }
        }
    };
}

replay_tests!(obj, ply, ply_gz, gltf, glb, scene, texture, settings);
