//! Coherent ray packets: up to [`SIZE`] rays with one origin (the primary rays of neighbouring
//! pixels of a pinhole camera, or of one pixel's samples) traced together through the 8-wide
//! BVH of triangle meshes (or the 4-wide one of other primitives) as a frustum, so the inner nodes are fetched and tested once for the whole packet
//! instead of once per ray.
//!
//! **Inner nodes: interval arithmetic.** The rays share the origin o and the sign of each
//! direction component, so per axis they share the near and far planes of every box, and the
//! reciprocal directions lie in [inv_lo, inv_hi]. For a plane at b the single-ray distance is
//! fl(fl(b − o) · inv); rounding is monotone, so over the packet it lies between
//! fl(fl(b − o) · inv_lo) and fl(fl(b − o) · inv_hi). The packet enters a box's child when
//!
//! ```text
//! max over axes (min over rays t_near)  ≤  min over axes (max over rays t_far) · (1 + 2γ₃)
//! ```
//!
//! which holds whenever any one ray's slab test of [`super::bvh`] holds (the same products,
//! the same robust scale), so no ray loses a box it would have entered alone. Children are
//! visited nearest first by this packet entry distance; stack entries are skipped once they
//! lie beyond every ray's current hit.
//!
//! **Leaves: ray by ray.** A leaf is reached with its box (the parent's child slot); the
//! rays are tested against that box four at a time with exactly the single-ray slab test and
//! each ray's own hit distance, and only the rays that enter it run the watertight triangle
//! test of [`super::triangle`] on its blocks. So every ray tests every leaf it would have
//! tested alone, with the same arithmetic: the hits equal the single-ray queries, up to the
//! choice between triangles hit at exactly the same t.
//!
//! Packets whose rays do not share an origin and direction signs are traced ray by ray.

use super::bvh::{Bvh, Bvh8, Slab, ROBUST};
use super::node::{Node4, Node8, WideNode, LEAF};
use super::triangle::{RayTri, Tri4};
use super::{TraversalStats, TriangleHit};
use crate::geometry::Ray;
use crate::math::Vec4;
use wide::f32x8;

/// Side of the square image tiles of [`super::TriangleAccel::intersect_image_into`].
pub const TILE: usize = 4;
/// Rays per packet.
pub const SIZE: usize = TILE * TILE;
/// Groups of four rays per packet (the leaf box tests run four rays at a time).
const GROUPS: usize = SIZE / 4;
/// Traversal stack sizes: a 4-wide tree of depth d needs 3d + 1 entries, an 8-wide one
/// 7d + 1; the smaller stack is cheaper to set up per packet.
const SMALL_STACK: usize = 64;
const STACK: usize = 512;

/// A traversal stack entry: a child reference, its parent node and slot (`parent << 3 | slot`,
/// to find a leaf's box), and the packet's entry distance.
#[derive(Clone, Copy)]
struct Entry {
    r: u32,
    parent: u32,
    t: f32,
}

/// Each packet ray's parameter interval, by position in the packet.
#[derive(Clone, Copy, Debug)]
pub struct Spans {
    /// The rays' lower bounds.
    pub tmin: [f32; SIZE],
    /// The rays' upper bounds.
    pub tmax: [f32; SIZE],
}

impl Spans {
    /// The same interval for every ray.
    pub fn uniform(tmin: f32, tmax: f32) -> Self {
        Self { tmin: [tmin; SIZE], tmax: [tmax; SIZE] }
    }

    /// The smallest tmin of the first `n` rays, and their tmin four rays at a time.
    fn lower(&self, n: usize) -> (f32, [Vec4; GROUPS]) {
        let lo = self.tmin[..n].iter().fold(f32::INFINITY, |m, &t| m.min(t));
        (lo, std::array::from_fn(|g| Vec4::from_slice(&self.tmin[4 * g..4 * g + 4])))
    }

    /// The tmax of the first `n` rays four at a time; later lanes −∞ (done).
    fn upper(&self, n: usize) -> [Vec4; GROUPS] {
        std::array::from_fn(|g| {
            Vec4::from_array(std::array::from_fn(
                |l| if 4 * g + l < n { self.tmax[4 * g + l] } else { f32::NEG_INFINITY },
            ))
        })
    }
}

/// The triangles packets are traced against: the BVH and its leaves' blocks.
#[derive(Clone, Copy)]
pub(crate) struct Target<'a> {
    pub bvh: &'a Bvh8,
    pub blocks: &'a [Tri4],
}

/// How consecutive rays form packets.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Grouping {
    /// Runs of [`SIZE`] consecutive rays.
    Runs,
    /// [`TILE`]×[`TILE`] tiles of an image stored row-major in rows of `width` rays (the last
    /// row may be short): tiles left to right in bands of [`TILE`] rows, top to bottom; tiles
    /// at the right and bottom edges are smaller.
    Tiles { width: usize },
}

/// Calls `f` with the ray indices of each packet of `len` rays grouped as `grouping`.
pub(crate) fn for_each_group(len: usize, grouping: Grouping, mut f: impl FnMut(&[usize])) {
    let mut idx = [0usize; SIZE];
    match grouping {
        Grouping::Runs => {
            for start in (0..len).step_by(SIZE) {
                let n = SIZE.min(len - start);
                for (k, i) in idx[..n].iter_mut().enumerate() {
                    *i = start + k;
                }
                f(&idx[..n]);
            }
        }
        Grouping::Tiles { width } => {
            let width = width.max(1);
            let rows = len.div_ceil(width);
            for y0 in (0..rows).step_by(TILE) {
                for x0 in (0..width).step_by(TILE) {
                    let mut n = 0;
                    for y in y0..(y0 + TILE).min(rows) {
                        for x in x0..(x0 + TILE).min(width) {
                            let i = y * width + x;
                            if i < len {
                                idx[n] = i;
                                n += 1;
                            }
                        }
                    }
                    if n > 0 {
                        f(&idx[..n]);
                    }
                }
            }
        }
    }
}

/// The per-packet constants.
struct Frustum {
    n: usize,
    org: [Vec4; 3],
    inv_lo: [Vec4; 3],
    inv_hi: [Vec4; 3],
    /// Index into `Node4::b` of the near plane per axis (0/2/4 for +d, 1/3/5 for −d).
    near: [usize; 3],
    /// The rays' reciprocal directions, four rays per group (unused lanes repeat ray 0).
    inv4: [[Vec4; 3]; GROUPS],
    /// `org`, `inv_lo` and `inv_hi` in eight lanes, for 8-wide nodes.
    org8: [f32x8; 3],
    inv_lo8: [f32x8; 3],
    inv_hi8: [f32x8; 3],
}

impl Frustum {
    /// The constants, or `None` when the rays do not share an origin and direction signs.
    /// The reciprocals are those of [`super::bvh::RayBox`] (zero components become ±1e-30),
    /// four rays at a time.
    fn new(rays: &[Ray], idx: &[usize]) -> Option<Self> {
        let first = &rays[*idx.first()?];
        let o = first.origin;
        let tiny = Vec4::splat(1e-30);
        let mut inv4 = [[Vec4::ZERO; 3]; GROUPS];
        for (g, inv) in inv4.iter_mut().enumerate() {
            let r = |l: usize| idx.get(g * 4 + l).map_or(first, |&i| &rays[i]);
            let (r0, r1, r2, r3) = (r(0), r(1), r(2), r(3));
            if r0.origin != o || r1.origin != o || r2.origin != o || r3.origin != o {
                return None;
            }
            for (a, v) in inv.iter_mut().enumerate() {
                let d = Vec4::new(r0.dir[a], r1.dir[a], r2.dir[a], r3.dir[a]);
                let safe = Vec4::select(d.abs().cmplt(tiny), tiny.copysign(d), d);
                *v = Vec4::ONE / safe;
            }
        }
        let mut near = [0; 3];
        let (mut lo, mut hi) = ([Vec4::ZERO; 3], [Vec4::ZERO; 3]);
        for a in 0..3 {
            let any = inv4.iter().fold(0, |m, g| m | g[a].is_negative_bitmask());
            let all = inv4.iter().fold(0b1111, |m, g| m & g[a].is_negative_bitmask());
            if any != 0 && all != 0b1111 {
                return None;
            }
            near[a] = 2 * a + (any != 0) as usize;
            let (l, h) = inv4.iter().fold((Vec4::INFINITY, Vec4::NEG_INFINITY), |(l, h), g| (l.min(g[a]), h.max(g[a])));
            lo[a] = Vec4::splat(l.min_element());
            hi[a] = Vec4::splat(h.max_element());
        }
        let o = o.to_array();
        let eight = |v: [Vec4; 3]| v.map(|v| f32x8::splat(v.x));
        Some(Self {
            n: idx.len().min(SIZE),
            org: o.map(Vec4::splat),
            inv_lo: lo,
            inv_hi: hi,
            near,
            inv4,
            org8: o.map(f32x8::splat),
            inv_lo8: eight(lo),
            inv_hi8: eight(hi),
        })
    }

    /// The rays of group `g` that enter the box of `planes` within (tmin, their own hit
    /// distance): exactly the single-ray slab test.
    #[inline(always)]
    fn enters(&self, planes: &[Vec4; 6], g: usize, tmin: Vec4, tfar: Vec4) -> u32 {
        let inv = &self.inv4[g];
        let tn = (planes[0] * inv[0]).max(planes[2] * inv[1]).max((planes[4] * inv[2]).max(tmin));
        let tf = (planes[1] * inv[0]).min(planes[3] * inv[1]).min((planes[5] * inv[2]).min(tfar)) * ROBUST;
        tn.cmple(tf).bitmask()
    }
}

/// A node of either width as the packet traversal tests it.
trait PacketNode {
    /// The packet's test of the node's children for t in [tmin, tmax]: the children some ray
    /// may enter and the packet's entry distances (lanes beyond the width unused).
    fn test(&self, f: &Frustum, tmin: f32, tmax: f32) -> (u32, [f32; 8]);
}

impl PacketNode for Node4 {
    #[inline(always)]
    fn test(&self, f: &Frustum, tmin: f32, tmax: f32) -> (u32, [f32; 8]) {
        let (mut tn, mut tf) = (Vec4::splat(tmin), Vec4::splat(tmax));
        for a in 0..3 {
            let dn = self.b[f.near[a]] - f.org[a];
            let df = self.b[f.near[a] ^ 1] - f.org[a];
            tn = tn.max((dn * f.inv_lo[a]).min(dn * f.inv_hi[a]));
            tf = tf.min((df * f.inv_lo[a]).max(df * f.inv_hi[a]));
        }
        let t = tn.to_array();
        (tn.cmple(tf * ROBUST).bitmask(), [t[0], t[1], t[2], t[3], 0.0, 0.0, 0.0, 0.0])
    }
}

impl PacketNode for Node8 {
    #[inline(always)]
    fn test(&self, f: &Frustum, tmin: f32, tmax: f32) -> (u32, [f32; 8]) {
        let (mut tn, mut tf) = (f32x8::splat(tmin), f32x8::splat(tmax));
        for a in 0..3 {
            let dn = f32x8::from(self.b[f.near[a]]) - f.org8[a];
            let df = f32x8::from(self.b[f.near[a] ^ 1]) - f.org8[a];
            tn = tn.fast_max((dn * f.inv_lo8[a]).fast_min(dn * f.inv_hi8[a]));
            tf = tf.fast_min((df * f.inv_lo8[a]).fast_max(df * f.inv_hi8[a]));
        }
        (tn.simd_le(tf * f32x8::splat(ROBUST)).to_bitmask(), tn.to_array())
    }
}

impl Frustum {
    /// Child `slot` of node `n` as distances from the origin to its planes, splatted, in the
    /// order near x, far x, near y, far y, near z, far z: the per-leaf half of the slab test.
    #[inline(always)]
    fn leaf_planes(&self, n: &impl WideNode, slot: usize) -> [Vec4; 6] {
        let [nx, ny, nz] = self.near;
        let d = |row: usize, a: usize| Vec4::splat(n.plane(row, slot) - self.org[a][0]);
        [d(nx, 0), d(nx ^ 1, 0), d(ny, 1), d(ny ^ 1, 1), d(nz, 2), d(nz ^ 1, 2)]
    }
}

/// The traversal shared by closest and any hit: `leaf(first, count, parent, slot, tfar)`
/// handles a leaf (blocks `first .. first + count`) and returns false to end the traversal;
/// `tfar` holds each ray's current hit distance (−∞ for a ray that is done).
#[inline(always)]
fn traverse<N: PacketNode + Slab>(
    bvh: &Bvh<N>,
    f: &Frustum,
    tmin: f32,
    tfar: &mut [Vec4; GROUPS],
    stats: &mut TraversalStats,
    leaf: impl FnMut(&Frustum, &N, usize, u32, u32, &mut [Vec4; GROUPS]) -> bool,
) {
    if bvh.depth() as usize * (N::WIDTH - 1) < SMALL_STACK {
        traverse_n::<SMALL_STACK, N>(bvh, f, tmin, tfar, stats, leaf)
    } else {
        traverse_n::<STACK, N>(bvh, f, tmin, tfar, stats, leaf)
    }
}

#[inline(always)]
fn traverse_n<const STACK: usize, N: PacketNode + Slab>(
    bvh: &Bvh<N>,
    f: &Frustum,
    tmin: f32,
    tfar: &mut [Vec4; GROUPS],
    stats: &mut TraversalStats,
    mut leaf: impl FnMut(&Frustum, &N, usize, u32, u32, &mut [Vec4; GROUPS]) -> bool,
) {
    let nodes = &bvh.nodes;
    let bits = N::WIDTH.trailing_zeros();
    let far_of = |tfar: &[Vec4; GROUPS]| tfar.iter().fold(f32::NEG_INFINITY, |m, v| m.max(v.max_element()));
    let mut far = far_of(tfar);
    let mut stack = [Entry { r: 0, parent: 0, t: 0.0 }; STACK];
    let mut sp = 0usize;
    let mut cur = Entry { r: 0, parent: 0, t: tmin };
    let mut visited = 0u64;
    loop {
        if cur.r & LEAF == 0 {
            let n = &nodes[cur.r as usize];
            visited += 1;
            let (mask, tn) = n.test(f, tmin, far);
            if mask != 0 {
                let mut kids = [cur; 8];
                let mut k = 0;
                for (i, &t) in tn.iter().enumerate() {
                    if mask & (1 << i) != 0 {
                        let e = Entry { r: n.children()[i], parent: cur.r << bits | i as u32, t };
                        let mut j = k;
                        while j > 0 && kids[j - 1].t > e.t {
                            kids[j] = kids[j - 1];
                            j -= 1;
                        }
                        kids[j] = e;
                        k += 1;
                    }
                }
                for &kid in kids[1..k].iter().rev() {
                    if sp < STACK {
                        stack[sp] = kid;
                        sp += 1;
                    }
                }
                cur = kids[0];
                continue;
            }
        } else if cur.r & 15 > 0 {
            let n = &nodes[(cur.parent >> bits) as usize];
            let (first, count) = ((cur.r & !LEAF) >> 4, cur.r & 15);
            if !leaf(f, n, (cur.parent & ((1 << bits) - 1)) as usize, first, count, tfar) {
                break;
            }
            far = far_of(tfar);
        }
        // Pop the next entry some ray may still need.
        loop {
            if sp == 0 {
                stats.nodes_visited += visited;
                return;
            }
            sp -= 1;
            if stack[sp].t <= far {
                cur = stack[sp];
                break;
            }
        }
    }
    stats.nodes_visited += visited;
}

/// Closest hits of the rays `rays[idx[k]]` (at most [`SIZE`]) within their `spans` into
/// `out[idx[k]]`; false (and `out` untouched) when they cannot be traced as a packet.
pub(crate) fn closest(
    target: Target,
    rays: &[Ray],
    idx: &[usize],
    spans: &Spans,
    out: &mut [Option<TriangleHit>],
    stats: &mut TraversalStats,
) -> bool {
    let Some(f) = Frustum::new(rays, idx) else { return false };
    let Target { bvh, blocks } = target;
    let n = f.n;
    let mut best: [Option<TriangleHit>; SIZE] = [None; SIZE];
    if !bvh.nodes.is_empty() {
        let (tmin, tmin4) = spans.lower(n);
        let mut tfar = spans.upper(n);
        let mut tested = 0u64;
        let mut tri: [Option<RayTri>; SIZE] = [None; SIZE];
        traverse(bvh, &f, tmin, &mut tfar, stats, |f, node, slot, first, count, tfar| {
            let leaf = &blocks[first as usize..(first + count) as usize];
            let planes = f.leaf_planes(node, slot);
            for (g, tf) in tfar.iter_mut().enumerate() {
                let mut m = f.enters(&planes, g, tmin4[g], *tf);
                while m != 0 {
                    let l = m.trailing_zeros() as usize;
                    m &= m - 1;
                    let i = g * 4 + l;
                    let rt = tri[i].get_or_insert_with(|| RayTri::new(&rays[idx[i]]));
                    for block in leaf {
                        tested += block.valid().count_ones() as u64;
                        if let Some((lane, h)) = rt.intersect4(block, spans.tmin[i], tf[l]) {
                            tf[l] = h.t;
                            best[i] = Some(TriangleHit { t: h.t, prim: block.prim[lane], b1: h.b1, b2: h.b2 });
                        }
                    }
                }
            }
            true
        });
        stats.prims_tested += tested;
    }
    for (&i, h) in idx.iter().zip(&best) {
        out[i] = *h;
    }
    true
}

/// Any-hit answers of the rays `rays[idx[k]]` (at most [`SIZE`]) within their `spans` into
/// `out[idx[k]]`; false (and `out` untouched) when they cannot be traced as a packet.
///
/// Its leaf loop is [`closest`]'s with a different action on a hit; sharing it through a
/// closure measured 3 % slower on the benchmark, so the two stay written out.
pub(crate) fn occluded(
    target: Target,
    rays: &[Ray],
    idx: &[usize],
    spans: &Spans,
    out: &mut [bool],
    stats: &mut TraversalStats,
) -> bool {
    let Some(f) = Frustum::new(rays, idx) else { return false };
    let Target { bvh, blocks } = target;
    let n = f.n;
    let mut hit = [false; SIZE];
    if !bvh.nodes.is_empty() {
        let (tmin, tmin4) = spans.lower(n);
        let mut tfar = spans.upper(n);
        let mut left = n;
        let mut tested = 0u64;
        let mut tri: [Option<RayTri>; SIZE] = [None; SIZE];
        traverse(bvh, &f, tmin, &mut tfar, stats, |f, node, slot, first, count, tfar| {
            let leaf = &blocks[first as usize..(first + count) as usize];
            let planes = f.leaf_planes(node, slot);
            for (g, tf) in tfar.iter_mut().enumerate() {
                let mut m = f.enters(&planes, g, tmin4[g], *tf);
                while m != 0 {
                    let l = m.trailing_zeros() as usize;
                    m &= m - 1;
                    let i = g * 4 + l;
                    let rt = tri[i].get_or_insert_with(|| RayTri::new(&rays[idx[i]]));
                    for block in leaf {
                        tested += block.valid().count_ones() as u64;
                        if rt.intersect4(block, spans.tmin[i], spans.tmax[i]).is_some() {
                            // Done: −∞ fails every later box test.
                            hit[i] = true;
                            tf[l] = f32::NEG_INFINITY;
                            left -= 1;
                            break;
                        }
                    }
                }
            }
            left > 0
        });
        stats.prims_tested += tested;
    }
    for (&i, h) in idx.iter().zip(&hit) {
        out[i] = *h;
    }
    true
}

/// Closest-hit traversal of a BVH over any primitives for the rays `rays[idx[k]]` within
/// their `spans`: `hit(first, count, lanes, tfar)` is called for each leaf (leaf-order range
/// `first .. first + count`) with the bit mask of the packet positions whose rays enter its
/// box, and lowers `tfar[k]` to any closer hit it finds for ray k. False (nothing called)
/// when the rays cannot be traced as a packet.
pub(crate) fn closest_leaves(
    bvh: &Bvh,
    rays: &[Ray],
    idx: &[usize],
    spans: &Spans,
    stats: &mut TraversalStats,
    mut hit: impl FnMut(u32, u32, u32, &mut [f32; SIZE]),
) -> bool {
    let Some(f) = Frustum::new(rays, idx) else { return false };
    if bvh.nodes.is_empty() {
        return true;
    }
    let (tmin, tmin4) = spans.lower(f.n);
    let mut tfar = spans.upper(f.n);
    traverse(bvh, &f, tmin, &mut tfar, stats, |f, node, slot, first, count, tfar| {
        let planes = f.leaf_planes(node, slot);
        let lanes = (0..GROUPS).fold(0, |m, g| m | f.enters(&planes, g, tmin4[g], tfar[g]) << (4 * g));
        if lanes != 0 {
            let mut flat: [f32; SIZE] = std::array::from_fn(|i| tfar[i / 4][i % 4]);
            hit(first, count, lanes, &mut flat);
            *tfar = std::array::from_fn(|g| Vec4::from_slice(&flat[4 * g..4 * g + 4]));
        }
        true
    });
    true
}
