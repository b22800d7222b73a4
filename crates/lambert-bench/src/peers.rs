//! Inputs of the ray-casting benchmark beside Embree and Mitsuba (`../shared/bench/peers/`):
//! the peers' primary rays, a scene flattened into world-space triangles, and a reader for the
//! peers' `.npy` reference images.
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
use std::path::Path;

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
    let [rows, cols] = dims[..] else {
        return Err(bad("not a 2D array"));
    };
    let data = &bytes[hstart + hlen..];
    let n = rows.checked_mul(cols).ok_or_else(|| bad("shape overflows"))?;
    if data.len() != n * 4 {
        return Err(bad(&format!("{} data bytes for shape ({rows}, {cols})", data.len())));
    }
    let values = data.chunks_exact(4).map(|c| i32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
    Ok(((rows, cols), values))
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
        let short = dir.join("b.npy");
        std::fs::write(&short, &bytes[..bytes.len() - 2]).unwrap();
        assert!(read_npy_i32(&short).unwrap_err().to_string().contains("b.npy"));
        std::fs::write(&short, b"hello").unwrap();
        assert!(read_npy_i32(&short).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
