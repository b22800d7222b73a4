//! `testing::displaced_icosphere` against the peers' own files (make_inputs.py's binary PLY),
//! when they exist in `$PEERS_ROOT/inputs` (default `~/.cache/lambert-peers/inputs`; made by
//! `bash ../shared/bench/peers/setup.sh`). Without them the tests print a message and pass.

use lambert::Vec3;
use lambert_bench::{displaced_icosphere, SPHERE_1M_SUBDIVISIONS, SPHERE_20K_SUBDIVISIONS};
use std::path::PathBuf;

/// The largest difference allowed between our f32 values and the script's. Both compute in
/// f64 in the same order and round once, so values agree exactly unless a libm `sin` differs
/// from numpy's in the last f64 bit, which moves an f32 by at most one ulp (≤ 1.2e-7 here).
const POSITION_TOLERANCE: f32 = 2.5e-7;
/// Normals are normalized sums of many face normals: one ulp of a position can move them a
/// little more.
const NORMAL_TOLERANCE: f32 = 1e-5;

fn peers_inputs() -> PathBuf {
    match std::env::var_os("PEERS_ROOT") {
        Some(root) => PathBuf::from(root).join("inputs"),
        None => PathBuf::from(std::env::var_os("HOME").unwrap_or_default()).join(".cache/lambert-peers/inputs"),
    }
}

struct Ply {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    indices: Vec<[u32; 3]>,
}

/// Reads make_inputs.py's fixed layout: float x y z nx ny nz, then uchar 3 + three int32.
fn read_peers_ply(data: &[u8]) -> Ply {
    let marker = b"end_header\n";
    let end = data.windows(marker.len()).position(|w| w == marker).expect("no end_header") + marker.len();
    let header = std::str::from_utf8(&data[..end]).expect("header is ASCII");
    let count = |element: &str| -> usize {
        header
            .lines()
            .find_map(|l| l.strip_prefix(&format!("element {element} ")))
            .and_then(|n| n.trim().parse().ok())
            .unwrap_or_else(|| panic!("no element {element}"))
    };
    let (nv, nf) = (count("vertex"), count("face"));
    assert_eq!(data.len(), end + nv * 24 + nf * 13, "unexpected PLY layout");
    let f32_at = |o: usize| f32::from_le_bytes(data[o..o + 4].try_into().unwrap());
    let mut ply = Ply { positions: Vec::with_capacity(nv), normals: Vec::with_capacity(nv), indices: vec![] };
    for i in 0..nv {
        let o = end + 24 * i;
        ply.positions.push(Vec3::new(f32_at(o), f32_at(o + 4), f32_at(o + 8)));
        ply.normals.push(Vec3::new(f32_at(o + 12), f32_at(o + 16), f32_at(o + 20)));
    }
    let base = end + 24 * nv;
    for i in 0..nf {
        let o = base + 13 * i;
        assert_eq!(data[o], 3, "face {i} is not a triangle");
        let idx = |k: usize| i32::from_le_bytes(data[o + 1 + 4 * k..o + 5 + 4 * k].try_into().unwrap()) as u32;
        ply.indices.push([idx(0), idx(1), idx(2)]);
    }
    ply
}

fn compare(name: &str, level: u32) {
    let path = peers_inputs().join(format!("{name}.ply"));
    let data = std::fs::read(&path).unwrap_or_else(|e| {
        panic!("{}: {e} (run bash ../shared/bench/peers/setup.sh, then rebuild the tests)", path.display())
    });
    let ply = read_peers_ply(&data);
    let mesh = displaced_icosphere(level);
    assert_eq!(mesh.positions.len(), ply.positions.len(), "{name}: vertex count");
    assert_eq!(mesh.indices.len(), ply.indices.len(), "{name}: triangle count");
    if let Some(t) = (0..mesh.indices.len()).find(|&t| mesh.indices[t] != ply.indices[t]) {
        panic!("{name}: triangle {t} is {:?}, the peers' is {:?}", mesh.indices[t], ply.indices[t]);
    }
    let normals = mesh.normals.as_ref().expect("icosphere has normals");
    let (mut exact, mut max_p, mut max_n) = (0usize, 0f32, 0f32);
    for ((p, n), (q, m)) in mesh.positions.iter().zip(normals).zip(ply.positions.iter().zip(&ply.normals)) {
        exact += (p == q) as usize;
        max_p = max_p.max((*p - *q).abs().max_element());
        max_n = max_n.max((*n - *m).abs().max_element());
    }
    eprintln!(
        "{name}: {} triangles identical; {exact}/{} positions bit-identical, max |Δp| {max_p:e}, max |Δn| {max_n:e}",
        mesh.indices.len(),
        mesh.positions.len()
    );
    assert!(max_p <= POSITION_TOLERANCE, "{name}: positions differ by up to {max_p}");
    assert!(max_n <= NORMAL_TOLERANCE, "{name}: normals differ by up to {max_n}");
}

#[test]
#[cfg_attr(not(peers_inputs), ignore = "needs the peers' inputs: bash ../shared/bench/peers/setup.sh")]
fn sphere_20k_matches_make_inputs_py() {
    compare("sphere_20k", SPHERE_20K_SUBDIVISIONS);
}

#[test]
#[cfg_attr(not(peers_inputs), ignore = "needs the peers' inputs: bash ../shared/bench/peers/setup.sh")]
fn sphere_1m_matches_make_inputs_py() {
    compare("sphere_1m", SPHERE_1M_SUBDIVISIONS);
}
