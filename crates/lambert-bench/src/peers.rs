//! Inputs of the ray-casting benchmark beside Embree and Mitsuba (`../shared/bench/peers/`):
//! the peers' primary rays, their incoherent rays ([`read_rays_f32`] reads
//! `$PEERS_ROOT/inputs/rays_incoherent.f32`; [`incoherent_rays`] is a seeded equivalent made
//! in Rust for when that file is absent), a scene flattened into world-space triangles, and a
//! reader for the peers' `.npy` reference arrays.
//!
//! [`peer_primary_rays`] reproduces `common.py`'s `primary_rays`: the camera basis
//! fwd = normalize(target − eye), right = normalize(fwd × up), up' = right × fwd; for pixel
//! (i, j), row 0 at the top,
//!
//! ```text
//! x = ((i + 0.5) / w · 2 − 1) · tan(vfov / 2) · w / h,   y = (1 − (j + 0.5) / h · 2) · tan(vfov / 2)
//! d = normalize(x · right + y · up' + fwd)
//! ```
//!
//! in f64 in numpy's order, rounded to f32 at the end, with origins at the eye.

use crate::scenes::{BENCH_EYE, BENCH_VFOV_DEG};
use lambert::{Geometry, Ray, Scene, Vec3};
use std::path::{Path, PathBuf};

type D3 = [f64; 3];

fn cross(a: D3, b: D3) -> D3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn normalized(v: D3) -> D3 {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

/// The peers' primary rays for a `w`×`h` image, row-major with row 0 at the top: origins at
/// the eye (0, 0, 3), unit directions (see the module docs).
pub fn peer_primary_rays(w: u32, h: u32) -> Vec<Ray> {
    let eye = [BENCH_EYE.x as f64, BENCH_EYE.y as f64, BENCH_EYE.z as f64];
    let fwd = normalized([-eye[0], -eye[1], -eye[2]]);
    let right = normalized(cross(fwd, [0.0, 1.0, 0.0]));
    let up = cross(right, fwd);
    let th = ((BENCH_VFOV_DEG as f64).to_radians() / 2.0).tan();
    let aspect = w as f64 / h as f64;
    let origin = BENCH_EYE;
    let mut rays = Vec::with_capacity(w as usize * h as usize);
    for j in 0..h {
        let y = (1.0 - (j as f64 + 0.5) / h as f64 * 2.0) * th;
        for i in 0..w {
            let x = ((i as f64 + 0.5) / w as f64 * 2.0 - 1.0) * th * aspect;
            let d = [0, 1, 2].map(|k| x * right[k] + y * up[k] + fwd[k]);
            let d = normalized(d);
            rays.push(Ray::new(origin, Vec3::new(d[0] as f32, d[1] as f32, d[2] as f32)));
        }
    }
    rays
}

/// `$PEERS_ROOT` (default `~/.cache/lambert-peers`), where the peers keep `inputs/` and `out/`
/// (as `common.py` finds it).
pub fn peers_root() -> PathBuf {
    match std::env::var_os("PEERS_ROOT") {
        Some(root) => PathBuf::from(root),
        None => PathBuf::from(std::env::var_os("HOME").unwrap_or_default()).join(".cache/lambert-peers"),
    }
}

/// The peers' incoherent rays, `$PEERS_ROOT/inputs/rays_incoherent.f32` (written by
/// `common.incoherent_rays()`).
pub fn peer_incoherent_rays_path() -> PathBuf {
    peers_root().join("inputs/rays_incoherent.f32")
}

/// Rays from a file of little-endian float32 records `ox oy oz dx dy dz` (24 bytes each), the
/// format of `common.incoherent_rays()`.
///
/// # Errors
/// The file cannot be read, its length is not a multiple of 24, or a value is not finite.
pub fn read_rays_f32(path: &Path) -> lambert::Result<Vec<Ray>> {
    let bytes = std::fs::read(path).map_err(|e| lambert::Error::io(path, e))?;
    let bad = |why: String| lambert::Error::invalid(path.display().to_string(), why);
    if bytes.len() % 24 != 0 {
        return Err(bad(format!("{} bytes: not a whole number of 24-byte rays", bytes.len())));
    }
    let f = |c: &[u8]| f32::from_le_bytes([c[0], c[1], c[2], c[3]]);
    let mut rays = Vec::with_capacity(bytes.len() / 24);
    for (i, r) in bytes.chunks_exact(24).enumerate() {
        let v: [f32; 6] = std::array::from_fn(|k| f(&r[4 * k..4 * k + 4]));
        if !v.iter().all(|x| x.is_finite()) {
            return Err(bad(format!("ray {i} has a non-finite value")));
        }
        rays.push(Ray::new(Vec3::new(v[0], v[1], v[2]), Vec3::new(v[3], v[4], v[5])));
    }
    Ok(rays)
}

/// `n` rays with the distribution of `common.incoherent_rays()` (origins uniform in the ball
/// of radius 0.5 about the origin, directions uniform on the unit sphere), from a SplitMix64
/// stream seeded with `seed`: not numpy's PCG64, so not the same rays as the peers' file, but
/// the same workload, for when that file is absent. Deterministic.
pub fn incoherent_rays(n: usize, seed: u64) -> Vec<Ray> {
    let mut state = seed;
    let mut uniform = move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let unit = |u: &mut dyn FnMut() -> f64| {
        let z = 2.0 * u() - 1.0;
        let phi = std::f64::consts::TAU * u();
        let s = (1.0 - z * z).max(0.0).sqrt();
        [s * phi.cos(), s * phi.sin(), z]
    };
    (0..n)
        .map(|_| {
            let d = unit(&mut uniform);
            let u = unit(&mut uniform);
            let r = 0.5 * uniform().cbrt();
            let v = |a: [f64; 3], s: f64| Vec3::new((a[0] * s) as f32, (a[1] * s) as f32, (a[2] * s) as f32);
            Ray::new(v(u, r), v(d, 1.0))
        })
        .collect()
}

/// Every mesh object of `scene` as world-space triangles (positions, indices); analytic
/// shapes are skipped.
pub fn world_triangles(scene: &Scene) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut pos = Vec::new();
    let mut idx = Vec::new();
    for o in &scene.objects {
        let Geometry::Mesh(id) = o.geometry else { continue };
        let Some(m) = scene.meshes.get(id as usize) else { continue };
        let base = pos.len() as u32;
        pos.extend(m.positions.iter().map(|&p| o.world_from_object.point(p)));
        idx.extend(m.indices.iter().map(|t| t.map(|i| i + base)));
    }
    (pos, idx)
}

/// A 2D little-endian int32 `.npy` array (as the peers' `embree_<mesh>_primid.npy`): its
/// shape (rows, columns) and values in row-major order.
///
/// # Errors
/// The file cannot be read, is not an `.npy` file, or is not a C-order `<i4` 2D array.
pub fn read_npy_i32(path: &Path) -> lambert::Result<((usize, usize), Vec<i32>)> {
    let (dims, values) = read_npy_i32_nd(path)?;
    let [rows, cols] = dims[..] else {
        return Err(lambert::Error::invalid(path.display().to_string(), "not a 2D array".to_string()));
    };
    Ok(((rows, cols), values))
}

/// A 1D little-endian int32 `.npy` array (as the peers' `embree_<mesh>_incoherent_primid.npy`).
///
/// # Errors
/// As [`read_npy_i32`], for a 1D array.
pub fn read_npy_i32_1d(path: &Path) -> lambert::Result<Vec<i32>> {
    let (dims, values) = read_npy_i32_nd(path)?;
    if dims.len() != 1 {
        return Err(lambert::Error::invalid(path.display().to_string(), "not a 1D array".to_string()));
    }
    Ok(values)
}

/// A C-order little-endian int32 `.npy` array of any rank: its shape and values.
fn read_npy_i32_nd(path: &Path) -> lambert::Result<(Vec<usize>, Vec<i32>)> {
    let bytes = std::fs::read(path).map_err(|e| lambert::Error::io(path, e))?;
    let bad = |why: &str| lambert::Error::invalid(path.display().to_string(), why.to_string());
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err(bad("not an .npy file (no \\x93NUMPY magic)"));
    }
    let (hlen, hstart) = match bytes[6] {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        2 | 3 if bytes.len() >= 12 => (u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize, 12),
        v => return Err(bad(&format!("unsupported .npy version {v}"))),
    };
    let header = bytes.get(hstart..hstart + hlen).ok_or_else(|| bad("header runs past the end"))?;
    let header = std::str::from_utf8(header).map_err(|_| bad("header is not text"))?;
    if !header.contains("'descr': '<i4'") {
        return Err(bad("descr is not '<i4'"));
    }
    if !header.contains("'fortran_order': False") {
        return Err(bad("Fortran order is not supported"));
    }
    let shape_at = header.find("'shape': (").ok_or_else(|| bad("no shape"))? + "'shape': (".len();
    let shape_end = header[shape_at..].find(')').ok_or_else(|| bad("unterminated shape"))? + shape_at;
    let dims: Vec<usize> = header[shape_at..shape_end]
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse::<usize>().map_err(|_| bad("shape is not integers")))
        .collect::<lambert::Result<_>>()?;
    let data = &bytes[hstart + hlen..];
    let n = dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d)).ok_or_else(|| bad("shape overflows"))?;
    if data.len() != n * 4 {
        return Err(bad(&format!("{} data bytes for shape {dims:?}", data.len())));
    }
    let values = data.chunks_exact(4).map(|c| i32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
    Ok((dims, values))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primary_rays_follow_common_py() {
        let rays = peer_primary_rays(4, 2);
        assert_eq!(rays.len(), 8);
        // Row 0 is the top: y > 0; column 0 is the left: x < 0; all look down −z.
        assert!(rays[0].dir.y > 0.0 && rays[0].dir.x < 0.0 && rays[0].dir.z < 0.0);
        assert!(rays[7].dir.y < 0.0 && rays[7].dir.x > 0.0);
        let th = (45f64.to_radians() / 2.0).tan();
        let (x, y) = ((0.5 / 4.0 * 2.0 - 1.0) * th * 2.0, (1.0 - 0.5 / 2.0 * 2.0) * th);
        let n = (x * x + y * y + 1.0).sqrt();
        assert_eq!(rays[0].dir, Vec3::new((x / n) as f32, (y / n) as f32, (-1.0 / n) as f32));
        assert!(rays.iter().all(|r| r.origin == BENCH_EYE && (r.dir.length() - 1.0).abs() < 1e-6));
    }

    #[test]
    fn ray_files_round_trip_and_generated_rays_start_inside() {
        let rays = incoherent_rays(1000, 1);
        assert_eq!(rays, incoherent_rays(1000, 1));
        assert!(rays.iter().all(|r| r.origin.length() <= 0.5 + 1e-6 && (r.dir.length() - 1.0).abs() < 1e-5));
        let mean = rays.iter().fold(Vec3::ZERO, |a, r| a + r.dir) / 1000.0;
        assert!(mean.length() < 0.1, "directions uniform: mean {mean}");
        let dir = std::env::temp_dir().join(format!("lambert-rays-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("r.f32");
        let bytes: Vec<u8> =
            rays.iter().flat_map(|r| [r.origin, r.dir]).flat_map(|v| v.to_array()).flat_map(f32::to_le_bytes).collect();
        std::fs::write(&path, &bytes).unwrap();
        assert_eq!(read_rays_f32(&path).unwrap(), rays);
        std::fs::write(&path, &bytes[..bytes.len() - 4]).unwrap();
        assert!(read_rays_f32(&path).unwrap_err().to_string().contains("24-byte"));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn npy_reader_reads_int32_and_rejects_others() {
        let dir = std::env::temp_dir().join(format!("lambert-npy-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut header = "{'descr': '<i4', 'fortran_order': False, 'shape': (2, 3), }".to_string();
        while !(10 + header.len() + 1).is_multiple_of(64) {
            header.push(' ');
        }
        header.push('\n');
        let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
        bytes.extend((header.len() as u16).to_le_bytes());
        bytes.extend(header.as_bytes());
        for v in [-1i32, 0, 1, 2, 3, 1 << 20] {
            bytes.extend(v.to_le_bytes());
        }
        let good = dir.join("a.npy");
        std::fs::write(&good, &bytes).unwrap();
        assert_eq!(read_npy_i32(&good).unwrap(), ((2, 3), vec![-1, 0, 1, 2, 3, 1 << 20]));
        assert!(read_npy_i32_1d(&good).unwrap_err().to_string().contains("1D"));
        let flat = bytes.clone();
        let mut flat = String::from_utf8_lossy(&flat[10..10 + header.len()]).replace("(2, 3)", "(6,)  ").into_bytes();
        flat.splice(0..0, bytes[..10].iter().copied());
        flat.extend(&bytes[10 + header.len()..]);
        let one = dir.join("c.npy");
        std::fs::write(&one, &flat).unwrap();
        assert_eq!(read_npy_i32_1d(&one).unwrap(), vec![-1, 0, 1, 2, 3, 1 << 20]);
        let short = dir.join("b.npy");
        std::fs::write(&short, &bytes[..bytes.len() - 2]).unwrap();
        assert!(read_npy_i32(&short).unwrap_err().to_string().contains("b.npy"));
        std::fs::write(&short, b"hello").unwrap();
        assert!(read_npy_i32(&short).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
