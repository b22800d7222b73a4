//! Ray packets: four rays traced together through the 4-wide BVH, one SSE lane per ray
//! (glam's `Vec4`), for coherent rays such as the primary rays of neighbouring pixels.
//!
//! A node's four children are tested one after the other, each box against the four rays at
//! once (the slab test of [`super::bvh`] with per-lane near/far planes, so the rays need not
//! share an octant); a child is entered when any active ray hits it, nearest first by the
//! smallest entry distance among the rays. Leaves run the watertight test of
//! [`super::triangle`] on the four rays at once, with the same operations in the same order as
//! the single-ray test, so every lane computes exactly what the single ray would (the f64
//! fallback of edge functions that are exactly 0 runs the single-ray test for that lane).
//! The four rays must share the test's axis permutation (kx, ky, kz); packets that do not
//! are traced ray by ray. Results equal the single-ray queries, up to the choice between
//! triangles hit at exactly the same t.

use super::bvh::{Bvh, LEAF, ROBUST};
use super::triangle::{PackedTri, RayTri, Tri4};
use super::{TraversalStats, TriangleHit};
use crate::geometry::Ray;
use crate::math::Vec4;

/// The lanes of a bit mask.
#[inline(always)]
fn lanes(m: u32) -> glam::BVec4A {
    glam::BVec4A::new(m & 1 != 0, m & 2 != 0, m & 4 != 0, m & 8 != 0)
}

/// Rays per packet.
pub const WIDTH: usize = 4;
const STACK: usize = 256;

/// The per-packet constants.
struct Packet {
    org: [Vec4; 3],
    inv: [Vec4; 3],
    tri: [RayTri; WIDTH],
    /// The shared permutation.
    k: [usize; 3],
    sx: Vec4,
    sy: Vec4,
    sz: Vec4,
}

impl Packet {
    /// The constants, or `None` when the rays do not share the triangle test's permutation.
    fn new(rays: &[Ray; WIDTH]) -> Option<Self> {
        let tri = rays.each_ref().map(RayTri::new);
        let k = [tri[0].kx, tri[0].ky, tri[0].kz];
        if tri.iter().any(|t| [t.kx, t.ky, t.kz] != k) {
            return None;
        }
        let lanes = |f: &dyn Fn(&Ray) -> f32| Vec4::new(f(&rays[0]), f(&rays[1]), f(&rays[2]), f(&rays[3]));
        let inv1 = |c: f32| 1.0 / if c.abs() < 1e-30 { 1e-30f32.copysign(c) } else { c };
        Some(Self {
            org: [lanes(&|r| r.origin.x), lanes(&|r| r.origin.y), lanes(&|r| r.origin.z)],
            inv: [lanes(&|r| inv1(r.dir.x)), lanes(&|r| inv1(r.dir.y)), lanes(&|r| inv1(r.dir.z))],
            sx: Vec4::new(tri[0].sx, tri[1].sx, tri[2].sx, tri[3].sx),
            sy: Vec4::new(tri[0].sy, tri[1].sy, tri[2].sy, tri[3].sy),
            sz: Vec4::new(tri[0].sz, tri[1].sz, tri[2].sz, tri[3].sz),
            tri,
            k,
        })
    }

    /// Child `i` of a node against the rays with t in [tmin, tfar]: the lanes hit and the
    /// entry distances.
    #[inline(always)]
    fn test_box(&self, b: &[Vec4; 6], i: usize, tmin: Vec4, tfar: Vec4) -> (u32, Vec4) {
        let s = |row: usize| Vec4::splat(b[row][i]);
        let xa = (s(0) - self.org[0]) * self.inv[0];
        let xb = (s(1) - self.org[0]) * self.inv[0];
        let ya = (s(2) - self.org[1]) * self.inv[1];
        let yb = (s(3) - self.org[1]) * self.inv[1];
        let za = (s(4) - self.org[2]) * self.inv[2];
        let zb = (s(5) - self.org[2]) * self.inv[2];
        let tn = xa.min(xb).max(ya.min(yb)).max(za.min(zb).max(tmin));
        let tf = xa.max(xb).min(ya.max(yb)).min(za.max(zb).min(tfar)) * ROBUST;
        (tn.cmple(tf).bitmask(), tn)
    }

    /// The watertight test of `tri` on the four rays with t in (tmin, tfar): the lanes hit and
    /// (t, b1, b2) per lane.
    #[inline(always)]
    fn test_tri(&self, tri: &PackedTri, tmin: Vec4, tfar: Vec4, active: u32) -> (u32, Vec4, Vec4, Vec4) {
        let [kx, ky, kz] = self.k;
        let rel = |p: &[f32; 3], k: usize| Vec4::splat(p[k]) - self.org[k];
        let (a_kz, b_kz, c_kz) = (rel(&tri.p0, kz), rel(&tri.p1, kz), rel(&tri.p2, kz));
        let ax = rel(&tri.p0, kx) - self.sx * a_kz;
        let ay = rel(&tri.p0, ky) - self.sy * a_kz;
        let bx = rel(&tri.p1, kx) - self.sx * b_kz;
        let by = rel(&tri.p1, ky) - self.sy * b_kz;
        let cx = rel(&tri.p2, kx) - self.sx * c_kz;
        let cy = rel(&tri.p2, ky) - self.sy * c_kz;
        let u = cx * by - cy * bx;
        let v = ax * cy - ay * cx;
        let w = bx * ay - by * ax;
        let zero = Vec4::ZERO;
        let exact = (u.cmpeq(zero) | v.cmpeq(zero) | w.cmpeq(zero)).bitmask() & active;
        let neg = u.cmplt(zero) | v.cmplt(zero) | w.cmplt(zero);
        let pos = u.cmpgt(zero) | v.cmpgt(zero) | w.cmpgt(zero);
        let det = u + v + w;
        let t_scaled = u * (self.sz * a_kz) + v * (self.sz * b_kz) + w * (self.sz * c_kz);
        let inv = Vec4::ONE / det;
        let t = t_scaled * inv;
        let ok = !(neg & pos) & det.cmpne(zero) & t.cmpgt(tmin) & t.cmplt(tfar);
        let mut mask = ok.bitmask() & active & !exact;
        let (mut t, mut b1, mut b2) = (t, v * inv, w * inv);
        // Lanes with an edge function exactly 0: the single-ray test (with its f64 fallback).
        let mut m = exact;
        while m != 0 {
            let l = m.trailing_zeros() as usize;
            m &= m - 1;
            if let Some(h) = self.tri[l].intersect(tri, tmin[l], tfar[l]) {
                t[l] = h.t;
                b1[l] = h.b1;
                b2[l] = h.b2;
                mask |= 1 << l;
            }
        }
        (mask, t, b1, b2)
    }
}

/// The triangles of a leaf's blocks, one by one.
#[inline(always)]
fn lanes_of(blocks: &[Tri4]) -> impl Iterator<Item = PackedTri> + '_ {
    blocks.iter().flat_map(|b| (0..4).filter(move |l| b.valid() & (1 << l) != 0).map(move |l| b.lane(l)))
}

/// Closest hits of four rays; `None` when they cannot be traced as a packet.
pub(crate) fn closest4(
    bvh: &Bvh,
    blocks: &[Tri4],
    rays: &[Ray; WIDTH],
    tmin: f32,
    tmax: f32,
    stats: &mut TraversalStats,
) -> Option<[Option<TriangleHit>; WIDTH]> {
    let p = Packet::new(rays)?;
    let mut out = [None; WIDTH];
    if bvh.nodes.is_empty() {
        return Some(out);
    }
    let tmin4 = Vec4::splat(tmin);
    let mut tfar = Vec4::splat(tmax);
    let (mut hb1, mut hb2) = (Vec4::ZERO, Vec4::ZERO);
    let mut prim = [u32::MAX; WIDTH];
    let mut stack = [(0u32, 0.0f32); STACK];
    let mut sp = 0;
    let mut node = 0u32;
    let (mut visited, mut tested) = (0u64, 0u64);
    loop {
        if node & LEAF == 0 {
            let n = &bvh.nodes[node as usize];
            visited += 1;
            let mut kids = [(0u32, 0.0f32); 4];
            let mut k = 0;
            for i in 0..4 {
                let (m, tn) = p.test_box(&n.b, i, tmin4, tfar);
                if m != 0 {
                    let d = Vec4::select(lanes(m), tn, Vec4::INFINITY).min_element();
                    let mut j = k;
                    while j > 0 && kids[j - 1].1 > d {
                        kids[j] = kids[j - 1];
                        j -= 1;
                    }
                    kids[j] = (n.child[i], d);
                    k += 1;
                }
            }
            if k > 0 {
                for &kid in kids[1..k].iter().rev() {
                    if sp < STACK {
                        stack[sp] = kid;
                        sp += 1;
                    }
                }
                node = kids[0].0;
                continue;
            }
        } else {
            let count = node & 15;
            let first = ((node & !LEAF) >> 4) as usize;
            for tri in lanes_of(&blocks[first..first + count as usize]) {
                tested += 1;
                let (m, t, b1, b2) = p.test_tri(&tri, tmin4, tfar, 0b1111);
                if m != 0 {
                    let sel = lanes(m);
                    tfar = Vec4::select(sel, t, tfar);
                    hb1 = Vec4::select(sel, b1, hb1);
                    hb2 = Vec4::select(sel, b2, hb2);
                    for (l, id) in prim.iter_mut().enumerate() {
                        if m & (1 << l) != 0 {
                            *id = tri.prim;
                        }
                    }
                }
            }
        }
        let far = tfar.max_element();
        loop {
            if sp == 0 {
                stats.nodes_visited += visited;
                stats.prims_tested += tested;
                for (l, o) in out.iter_mut().enumerate() {
                    if prim[l] != u32::MAX {
                        *o = Some(TriangleHit { t: tfar[l], prim: prim[l], b1: hb1[l], b2: hb2[l] });
                    }
                }
                return Some(out);
            }
            sp -= 1;
            let (r, d) = stack[sp];
            if d <= far {
                node = r;
                break;
            }
        }
    }
}

/// Any-hit answers of four rays; `None` when they cannot be traced as a packet.
pub(crate) fn occluded4(
    bvh: &Bvh,
    blocks: &[Tri4],
    rays: &[Ray; WIDTH],
    tmin: f32,
    tmax: f32,
    stats: &mut TraversalStats,
) -> Option<[bool; WIDTH]> {
    let p = Packet::new(rays)?;
    if bvh.nodes.is_empty() {
        return Some([false; WIDTH]);
    }
    let tmin4 = Vec4::splat(tmin);
    let tmax4 = Vec4::splat(tmax);
    // Lanes still looking for a hit; a lane that found one gets tfar = −∞ (never hits again).
    let mut active = 0b1111u32;
    let mut tfar = tmax4;
    let mut stack = [0u32; STACK];
    let mut sp = 0;
    let mut node = 0u32;
    let (mut visited, mut tested) = (0u64, 0u64);
    'walk: loop {
        if node & LEAF == 0 {
            let n = &bvh.nodes[node as usize];
            visited += 1;
            let mut next = None;
            for i in 0..4 {
                let (m, _) = p.test_box(&n.b, i, tmin4, tfar);
                if m != 0 {
                    if let Some(prev) = next.replace(n.child[i]) {
                        if sp < STACK {
                            stack[sp] = prev;
                            sp += 1;
                        }
                    }
                }
            }
            if let Some(c) = next {
                node = c;
                continue;
            }
        } else {
            let count = node & 15;
            let first = ((node & !LEAF) >> 4) as usize;
            for tri in lanes_of(&blocks[first..first + count as usize]) {
                tested += 1;
                let (m, ..) = p.test_tri(&tri, tmin4, tmax4, active);
                if m != 0 {
                    active &= !m;
                    tfar = Vec4::select(lanes(active), tmax4, Vec4::NEG_INFINITY);
                    if active == 0 {
                        break 'walk;
                    }
                }
            }
        }
        if sp == 0 {
            break;
        }
        sp -= 1;
        node = stack[sp];
    }
    stats.nodes_visited += visited;
    stats.prims_tested += tested;
    Some([0, 1, 2, 3].map(|l| active & (1 << l) == 0))
}
