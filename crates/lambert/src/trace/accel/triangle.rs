//! The watertight ray–triangle test of Woop, Benthin and Wald, "Watertight Ray/Triangle
//! Intersection", JCGT 2(1), 2013.
//!
//! Per ray (once, [`RayTri::new`]): the axis `kz` where |d| is largest, `kx`, `ky` the next two
//! (swapped when d[kz] < 0 so the winding is kept), and the shear
//!
//! ```text
//! Sx = d[kx] / d[kz],   Sy = d[ky] / d[kz],   Sz = 1 / d[kz]
//! ```
//!
//! that maps the ray to the +z axis through the origin. Per triangle, each vertex relative to
//! the origin, A = p0 − o (and B, C), is sheared, Ax = A[kx] − Sx·A[kz], Ay = A[ky] − Sy·A[kz],
//! and the 2D edge functions at the origin are
//!
//! ```text
//! U = Cx·By − Cy·Bx,   V = Ax·Cy − Ay·Cx,   W = Bx·Ay − By·Ax
//! ```
//!
//! The ray hits when U, V, W do not have mixed signs and det = U + V + W ≠ 0; then
//! t = (U·Az + V·Bz + W·Cz) / det with Az = Sz·A[kz], and the barycentrics of vertices 1 and 2
//! are b1 = V / det, b2 = W / det. An edge shared by two triangles gives exactly opposite edge
//! functions in both (the same sheared vertices, the same products, no fused multiply-add),
//! so a ray through the edge is never lost between them; when an edge function is exactly 0
//! it is recomputed in f64, as the paper does, so the sign test is exact on edges and
//! vertices. Both faces hit (no culling).

use crate::geometry::Ray;
use crate::math::{Vec3, Vec4};

/// A triangle in the layout the test reads: its three vertices and its primitive id.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PackedTri {
    /// Vertex 0.
    pub p0: [f32; 3],
    /// Vertex 1.
    pub p1: [f32; 3],
    /// Vertex 2.
    pub p2: [f32; 3],
    /// The triangle's index in the mesh.
    pub prim: u32,
}

impl PackedTri {
    /// The triangle `prim` of a mesh. Out-of-range indices give a degenerate triangle at the
    /// origin (never hit) rather than a panic.
    pub fn new(positions: &[Vec3], tri: [u32; 3], prim: u32) -> Self {
        let p = |i: u32| positions.get(i as usize).copied().unwrap_or(Vec3::ZERO).to_array();
        Self { p0: p(tri[0]), p1: p(tri[1]), p2: p(tri[2]), prim }
    }
}

/// Up to four triangles in structure-of-arrays form (`p[vertex][axis]`, one lane per
/// triangle) for [`RayTri::intersect4`], 160 bytes; an unused lane has the id `u32::MAX`.
#[derive(Clone, Copy, Debug)]
pub struct Tri4 {
    p: [[Vec4; 3]; 3],
    pub(crate) prim: [u32; 4],
}

impl Tri4 {
    /// Packs up to four triangles (more are ignored).
    pub fn new(tris: &[PackedTri]) -> Self {
        let mut t = Self { p: [[Vec4::ZERO; 3]; 3], prim: [u32::MAX; 4] };
        for (l, tri) in tris.iter().take(4).enumerate() {
            for (v, p) in [tri.p0, tri.p1, tri.p2].iter().enumerate() {
                for (k, c) in p.iter().enumerate() {
                    t.p[v][k][l] = *c;
                }
            }
            t.prim[l] = tri.prim;
        }
        t
    }

    /// Lane `l` as a single triangle.
    pub fn lane(&self, l: usize) -> PackedTri {
        let v = |i: usize| [self.p[i][0][l], self.p[i][1][l], self.p[i][2][l]];
        PackedTri { p0: v(0), p1: v(1), p2: v(2), prim: self.prim[l] }
    }

    /// Bit mask of the lanes holding a triangle.
    pub fn valid(&self) -> u32 {
        let p = &self.prim;
        (0..4).fold(0, |m, l| m | ((p[l] != u32::MAX) as u32) << l)
    }
}

/// The per-ray constants of the test.
#[derive(Clone, Copy, Debug)]
pub struct RayTri {
    pub(crate) org: [f32; 3],
    pub(crate) kx: usize,
    pub(crate) ky: usize,
    pub(crate) kz: usize,
    pub(crate) sx: f32,
    pub(crate) sy: f32,
    pub(crate) sz: f32,
}

/// A hit of [`RayTri::intersect`]: t and the barycentrics of vertices 1 and 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriHit {
    /// Ray parameter.
    pub t: f32,
    /// Barycentric weight of vertex 1.
    pub b1: f32,
    /// Barycentric weight of vertex 2.
    pub b2: f32,
}

impl RayTri {
    /// The constants for `ray` (its direction must be non-zero and finite).
    #[inline]
    pub fn new(ray: &Ray) -> Self {
        let d = ray.dir;
        let a = d.abs();
        let kz = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let sz = 1.0 / d[kz];
        Self { org: ray.origin.to_array(), kx, ky, kz, sx: d[kx] * sz, sy: d[ky] * sz, sz }
    }

    /// The hit with `tri` for t in (tmin, tmax), if any.
    #[inline(always)]
    pub fn intersect(&self, tri: &PackedTri, tmin: f32, tmax: f32) -> Option<TriHit> {
        let o = &self.org;
        let rel = |p: &[f32; 3]| [p[0] - o[0], p[1] - o[1], p[2] - o[2]];
        let (a, b, c) = (rel(&tri.p0), rel(&tri.p1), rel(&tri.p2));
        let (kx, ky, kz) = (self.kx, self.ky, self.kz);
        let ax = a[kx] - self.sx * a[kz];
        let ay = a[ky] - self.sy * a[kz];
        let bx = b[kx] - self.sx * b[kz];
        let by = b[ky] - self.sy * b[kz];
        let cx = c[kx] - self.sx * c[kz];
        let cy = c[ky] - self.sy * c[kz];
        let mut u = cx * by - cy * bx;
        let mut v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        if u == 0.0 || v == 0.0 || w == 0.0 {
            let e = |px: f32, py: f32, qx: f32, qy: f32| (px as f64 * qy as f64 - py as f64 * qx as f64) as f32;
            u = e(cx, cy, bx, by);
            v = e(ax, ay, cx, cy);
            w = e(bx, by, ax, ay);
        }
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        let az = self.sz * a[kz];
        let bz = self.sz * b[kz];
        let cz = self.sz * c[kz];
        let t_scaled = u * az + v * bz + w * cz;
        let inv = 1.0 / det;
        let t = t_scaled * inv;
        // NaN (a degenerate or non-finite triangle) fails both comparisons.
        if t > tmin && t < tmax {
            Some(TriHit { t, b1: v * inv, b2: w * inv })
        } else {
            None
        }
    }
}

impl RayTri {
    /// The nearest hit among the four triangles of `t4` for t in (tmin, tmax): its lane and
    /// the hit. Each lane computes exactly what [`RayTri::intersect`] computes for its
    /// triangle (the same operations in the same order; lanes with an edge function exactly 0
    /// run the single test, with its f64 fallback).
    #[inline(always)]
    pub fn intersect4(&self, t4: &Tri4, tmin: f32, tmax: f32) -> Option<(usize, TriHit)> {
        let (kx, ky, kz) = (self.kx, self.ky, self.kz);
        let o = |k: usize| Vec4::splat(self.org[k]);
        let (ox, oy, oz) = (o(kx), o(ky), o(kz));
        let (sx, sy) = (Vec4::splat(self.sx), Vec4::splat(self.sy));
        let sheared = |v: &[Vec4; 3]| {
            let (rx, ry, rz) = (v[kx] - ox, v[ky] - oy, v[kz] - oz);
            (rx - sx * rz, ry - sy * rz, rz)
        };
        let (ax, ay, a_kz) = sheared(&t4.p[0]);
        let (bx, by, b_kz) = sheared(&t4.p[1]);
        let (cx, cy, c_kz) = sheared(&t4.p[2]);
        let u = cx * by - cy * bx;
        let v = ax * cy - ay * cx;
        let w = bx * ay - by * ax;
        let zero = Vec4::ZERO;
        let valid = t4.valid();
        let exact = (u.cmpeq(zero) | v.cmpeq(zero) | w.cmpeq(zero)).bitmask() & valid;
        let neg = u.cmplt(zero) | v.cmplt(zero) | w.cmplt(zero);
        let pos = u.cmpgt(zero) | v.cmpgt(zero) | w.cmpgt(zero);
        let det = u + v + w;
        let sz = Vec4::splat(self.sz);
        let t_scaled = u * (sz * a_kz) + v * (sz * b_kz) + w * (sz * c_kz);
        let inv = Vec4::ONE / det;
        let t = t_scaled * inv;
        let ok = !(neg & pos) & det.cmpne(zero) & t.cmpgt(Vec4::splat(tmin)) & t.cmplt(Vec4::splat(tmax));
        let mut mask = ok.bitmask() & valid & !exact;
        let mut best: Option<(usize, TriHit)> = None;
        let mut t_far = tmax;
        while mask != 0 {
            let l = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            if t[l] < t_far {
                t_far = t[l];
                best = Some((l, TriHit { t: t[l], b1: v[l] * inv[l], b2: w[l] * inv[l] }));
            }
        }
        let mut m = exact;
        while m != 0 {
            let l = m.trailing_zeros() as usize;
            m &= m - 1;
            if let Some(h) = self.intersect(&t4.lane(l), tmin, t_far) {
                t_far = h.t;
                best = Some((l, h));
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri() -> PackedTri {
        PackedTri::new(&[Vec3::ZERO, Vec3::X, Vec3::Y], [0, 1, 2], 7)
    }

    #[test]
    fn hits_inside_with_barycentrics() {
        let ray = Ray::new(Vec3::new(0.25, 0.5, 2.0), Vec3::NEG_Z);
        let h = RayTri::new(&ray).intersect(&tri(), 0.0, f32::INFINITY).unwrap();
        assert!((h.t - 2.0).abs() < 1e-6);
        assert!((h.b1 - 0.25).abs() < 1e-6 && (h.b2 - 0.5).abs() < 1e-6, "{h:?}");
        // From behind as well (no culling), and respecting the interval.
        let back = Ray::new(Vec3::new(0.25, 0.5, -1.0), Vec3::Z);
        assert!((RayTri::new(&back).intersect(&tri(), 0.0, 10.0).unwrap().t - 1.0).abs() < 1e-6);
        assert!(RayTri::new(&back).intersect(&tri(), 0.0, 0.9).is_none());
        assert!(RayTri::new(&back).intersect(&tri(), 1.1, 10.0).is_none());
    }

    #[test]
    fn four_wide_test_equals_the_single_test() {
        let mut rng = crate::sampling::rng::Rng::new(&[99]);
        let mut r = || rng.next_f32() * 2.0 - 1.0;
        for _ in 0..2000 {
            let tris: Vec<PackedTri> = (0..3)
                .map(|i| {
                    let c = Vec3::new(r(), r(), r() - 3.0);
                    let p = [c + Vec3::new(r(), r(), r()), c + Vec3::new(r(), r(), r()), c + Vec3::new(r(), r(), r())];
                    PackedTri::new(&p, [0, 1, 2], i)
                })
                .collect();
            let t4 = Tri4::new(&tris);
            assert_eq!(t4.valid(), 0b111);
            let ray = Ray::new(Vec3::new(r(), r(), r()), Vec3::new(r() * 0.5, r() * 0.5, -1.0).normalize());
            let rt = RayTri::new(&ray);
            let want = tris
                .iter()
                .filter_map(|t| rt.intersect(t, 0.0, 100.0).map(|h| (t.prim, h)))
                .min_by(|a, b| a.1.t.total_cmp(&b.1.t));
            let got = rt.intersect4(&t4, 0.0, 100.0).map(|(l, h)| (t4.lane(l).prim, h));
            assert_eq!(want, got);
        }
    }

    #[test]
    fn misses_outside() {
        for o in [Vec3::new(0.6, 0.6, 1.0), Vec3::new(-0.01, 0.5, 1.0), Vec3::new(0.5, -0.01, 1.0)] {
            assert!(RayTri::new(&Ray::new(o, Vec3::NEG_Z)).intersect(&tri(), 0.0, 10.0).is_none(), "{o}");
        }
    }

    #[test]
    fn shared_edge_is_hit_by_exactly_one_side_or_both() {
        // Two triangles sharing the diagonal of the unit square; rays exactly on the diagonal.
        let pos = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let t0 = PackedTri::new(&pos, [0, 1, 2], 0);
        let t1 = PackedTri::new(&pos, [0, 2, 3], 1);
        for i in 1..100 {
            let s = i as f32 / 100.0;
            let dir = Vec3::new(0.013, -0.021, -1.0).normalize();
            let ray = Ray::new(Vec3::new(s, s, 0.0) - dir * 3.0, dir);
            let rt = RayTri::new(&ray);
            let h = rt.intersect(&t0, 0.0, 10.0).is_some() || rt.intersect(&t1, 0.0, 10.0).is_some();
            assert!(h, "ray through the shared edge at s = {s} missed both triangles");
        }
    }
}
