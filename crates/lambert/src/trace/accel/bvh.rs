//! The bounding volume hierarchy: a binned-SAH binary tree collapsed into a W-wide tree (built
//! in place by [`super::build`]), stored as one flat array of nodes laid out in
//! [`super::node`]: [`Node4`] (128 bytes, one aligned pair of cache lines: the four child
//! boxes in structure-of-arrays form and four u32 child references) or [`Node8`] (the same
//! for eight children, 256 bytes).
//!
//! Collapsing: starting from a binary node's two children, the inner child of largest surface
//! area is repeatedly replaced by its own two children until there are W (or only leaves).
//! The 4-wide tree ([`Bvh`]) serves any primitives known by their boxes (the top level over
//! instances and shapes); triangle meshes ([`super::TriangleAccel`]) use the same splits
//! collapsed 8 wide ([`Bvh8`]): with 256-bit lanes (`wide::f32x8`, one AVX instruction per
//! operation on x86-64-v3) eight slab tests cost what four do, and a ray visits about a third
//! fewer nodes, each a dependent load. Measured on a Zen 3 against the 4-wide tree, one
//! thread, the peers' incoherent rays: 1.3M triangles 14.4 → 9.4 nodes per ray; 20k triangles
//! closest hit 13 % and any hit 15 % faster; frustum packets of primary rays
//! ([`super::packet`], which traverse either width) about 10 % faster. (On Zen 1, which splits
//! 256-bit operations in two, the 8-wide tree measured slower.)
//!
//! A child reference is a node index or, with the top bit set ([`LEAF`]), a range of the
//! primitive order (the encoding is in [`super::node`]).
//!
//! Traversal: the slab tests of a node's children run together in SIMD lanes, with the ray's
//! reciprocal direction and per-axis near/far planes chosen by its signs; the far distance is
//! scaled by 1 + 2γ₃ (Ize, "Robust BVH Ray Traversal", JCGT 2013) so rounding never culls a
//! box the ray touches. Children hit are visited nearest first; the others go on a stack with
//! their entry distance, and are skipped on popping once a closer hit is known (one child
//! hit: no sorting; two: one comparison; more: an insertion sort on the stack's top; ties in
//! lane order). Shadow rays (`any`) stop at the first hit, visiting children in lane order
//! (nearest first was slower on incoherent rays). The stack is sized by the tree's depth
//! (W − 1 entries per level, plus one: 32, 64, 128 or 512 entries).

use super::build::build_wide;
use super::node::{remap_leaves, tree_bounds, tree_depth, tree_sah_cost, Node4, Node8, WideNode, LEAF};
use super::TraversalStats;
use crate::geometry::{Aabb, Ray};
use crate::math::Vec4;
use wide::f32x8;

/// The far-distance scale 1 + 2γ₃ of robust traversal.
pub(crate) const ROBUST: f32 = 1.0 + 2.0 * (3.0 * f32::EPSILON * 0.5) / (1.0 - 3.0 * f32::EPSILON * 0.5);

/// A W-wide BVH over primitives known by their boxes: 4-wide by default, [`Bvh8`] for
/// triangle meshes.
#[derive(Clone, Debug)]
pub struct Bvh<N = Node4> {
    pub(crate) nodes: Vec<N>,
    /// Levels of nodes (a traversal stack needs at most W − 1 per level, plus one).
    depth: u32,
    /// Leaf order → primitive id.
    order: Vec<u32>,
}

/// The 8-wide BVH of triangle meshes.
pub type Bvh8 = Bvh<Node8>;

impl<N> Default for Bvh<N> {
    fn default() -> Self {
        Self { nodes: Vec::new(), depth: 0, order: Vec::new() }
    }
}

/// The per-ray constants of the box test, splatted for either width.
#[derive(Clone, Copy, Debug)]
pub struct RayBox {
    org4: [Vec4; 3],
    inv4: [Vec4; 3],
    org8: [f32x8; 3],
    inv8: [f32x8; 3],
    /// Index into the node's planes of the near plane per axis (0/2/4 for +d, 1/3/5 for −d).
    near: [usize; 3],
}

impl RayBox {
    /// The constants for `ray`; zero direction components become ±1e-30 so the reciprocals
    /// stay finite.
    #[inline(always)]
    pub fn new(ray: &Ray) -> Self {
        let d = ray.dir.to_array();
        let inv = d.map(|c| 1.0 / if c.abs() < 1e-30 { 1e-30f32.copysign(c) } else { c });
        let near = [0, 1, 2].map(|a| 2 * a + (inv[a] < 0.0) as usize);
        let o = ray.origin.to_array();
        Self {
            org4: o.map(Vec4::splat),
            inv4: inv.map(Vec4::splat),
            org8: o.map(f32x8::splat),
            inv8: inv.map(f32x8::splat),
            near,
        }
    }
}

/// A node the single-ray traversal tests: its children's slab tests for t in [tmin, tmax],
/// a bit mask of the boxes hit and their entry distances (lanes beyond the width unused).
pub(crate) trait Slab: WideNode {
    fn slab(&self, rb: &RayBox, tmin: f32, tmax: f32) -> (u32, [f32; 8]);
}

impl Slab for Node4 {
    #[inline(always)]
    fn slab(&self, rb: &RayBox, tmin: f32, tmax: f32) -> (u32, [f32; 8]) {
        let [nx, ny, nz] = rb.near;
        let (o, i) = (&rb.org4, &rb.inv4);
        let x0 = (self.b[nx] - o[0]) * i[0];
        let x1 = (self.b[nx ^ 1] - o[0]) * i[0];
        let y0 = (self.b[ny] - o[1]) * i[1];
        let y1 = (self.b[ny ^ 1] - o[1]) * i[1];
        let z0 = (self.b[nz] - o[2]) * i[2];
        let z1 = (self.b[nz ^ 1] - o[2]) * i[2];
        let tn = x0.max(y0).max(z0.max(Vec4::splat(tmin)));
        let tf = x1.min(y1).min(z1.min(Vec4::splat(tmax))) * ROBUST;
        let t = tn.to_array();
        (tn.cmple(tf).bitmask(), [t[0], t[1], t[2], t[3], 0.0, 0.0, 0.0, 0.0])
    }
}

impl Slab for Node8 {
    #[inline(always)]
    fn slab(&self, rb: &RayBox, tmin: f32, tmax: f32) -> (u32, [f32; 8]) {
        let [nx, ny, nz] = rb.near;
        let (o, i) = (&rb.org8, &rb.inv8);
        let row = |r: usize| f32x8::from(self.b[r]);
        let x0 = (row(nx) - o[0]) * i[0];
        let x1 = (row(nx ^ 1) - o[0]) * i[0];
        let y0 = (row(ny) - o[1]) * i[1];
        let y1 = (row(ny ^ 1) - o[1]) * i[1];
        let z0 = (row(nz) - o[2]) * i[2];
        let z1 = (row(nz ^ 1) - o[2]) * i[2];
        let tn = x0.fast_max(y0).fast_max(z0.fast_max(f32x8::splat(tmin)));
        let tf = x1.fast_min(y1).fast_min(z1.fast_min(f32x8::splat(tmax))) * f32x8::splat(ROBUST);
        (tn.simd_le(tf).to_bitmask(), tn.to_array())
    }
}

/// Dispatches `$call::<STACK>` on the smallest stack the tree's depth needs.
macro_rules! with_stack {
    ($self:ident, $call:ident($($arg:expr),*)) => {{
        let need = $self.depth as usize * (N::WIDTH - 1) + 1;
        if need <= 32 {
            $self.$call::<32>($($arg),*)
        } else if need <= 64 {
            $self.$call::<64>($($arg),*)
        } else if need <= 128 {
            $self.$call::<128>($($arg),*)
        } else {
            $self.$call::<512>($($arg),*)
        }
    }};
}

impl Bvh {
    /// Builds the 4-wide tree over `bounds` (primitive i has box `bounds[i]`; empty boxes are
    /// left out).
    pub fn build(bounds: &[Aabb]) -> Self {
        Self::build_with(bounds.len(), |i| bounds[i])
    }
}

impl<N: Slab> Bvh<N> {
    /// Builds the tree over primitives `0 .. n` whose boxes `bound(i)` gives (called once
    /// per primitive, in parallel).
    pub fn build_with(n: usize, bound: impl Fn(usize) -> Aabb + Sync) -> Self {
        let Some((mut nodes, order)) = build_wide::<N>(n, bound) else {
            return Self::default();
        };
        nodes.shrink_to_fit();
        let depth = tree_depth(&nodes);
        Self { nodes, depth, order }
    }

    /// Levels of nodes (0 for an empty tree).
    pub fn depth(&self) -> u32 {
        self.depth
    }

    /// Leaf order → primitive id.
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// Drops the leaf order (when the caller has reordered its primitives to match it).
    pub fn forget_order(&mut self) {
        self.order = Vec::new();
    }

    /// Rewrites every non-empty leaf `(first, count)` to `f(first, count)` (see
    /// [`remap_leaves`]).
    pub(crate) fn remap_leaves(&mut self, f: impl FnMut(u32, u32) -> (u32, u32)) {
        remap_leaves(&mut self.nodes, f)
    }

    /// The box around everything in the tree (`None` when empty).
    pub fn bounds(&self) -> Option<Aabb> {
        tree_bounds(&self.nodes)
    }

    /// The tree's surface-area cost (see [`tree_sah_cost`]).
    pub fn sah_cost(&self, leaf_cost: impl Fn(u32) -> f32) -> f32 {
        tree_sah_cost(&self.nodes, leaf_cost)
    }

    /// Heap bytes of the nodes and the order.
    pub fn memory_bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<N>() + self.order.capacity() * 4
    }

    /// The number of nodes.
    #[cfg(test)]
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Closest-hit traversal: `leaf(first, count, &mut t_far)` tests leaf order
    /// `first .. first + count`, lowering `t_far` to any closer hit it finds.
    #[inline(always)]
    pub fn closest(
        &self,
        ray: &Ray,
        tmin: f32,
        tmax: f32,
        stats: &mut TraversalStats,
        leaf: impl FnMut(u32, u32, &mut f32),
    ) {
        with_stack!(self, closest_n(ray, tmin, tmax, stats, leaf))
    }

    #[inline(always)]
    fn closest_n<const S: usize>(
        &self,
        ray: &Ray,
        tmin: f32,
        tmax: f32,
        stats: &mut TraversalStats,
        mut leaf: impl FnMut(u32, u32, &mut f32),
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let rb = RayBox::new(ray);
        let mut t_far = tmax;
        let mut stack = [(0u32, 0.0f32); S];
        let mut sp = 0usize;
        let mut node = 0u32;
        let mut visited = 0u64;
        loop {
            if node & LEAF == 0 {
                let n = &self.nodes[node as usize];
                visited += 1;
                let (mask, tn) = n.slab(&rb, tmin, t_far);
                if mask != 0 {
                    let child = n.children();
                    let a = mask.trailing_zeros() as usize;
                    let rest = mask & (mask - 1);
                    if rest == 0 {
                        // One child hit (the common case deep in the tree): no sorting.
                        node = child[a];
                        continue;
                    }
                    let b = rest.trailing_zeros() as usize;
                    if rest & (rest - 1) == 0 {
                        // Two: the nearer next, the farther on the stack (ties: lane order).
                        let (near, far) = if tn[b] < tn[a] { (b, a) } else { (a, b) };
                        if sp < S {
                            stack[sp] = (child[far], tn[far]);
                            sp += 1;
                        }
                        node = child[near];
                        continue;
                    }
                    // More: pushed farthest lowest (an insertion sort on the stack's top; ties
                    // keep the earlier lane above), the nearest popped straight back.
                    let base = sp;
                    let mut m = mask;
                    while m != 0 && sp < S {
                        let i = m.trailing_zeros() as usize;
                        m &= m - 1;
                        let t = tn[i];
                        let mut j = sp;
                        while j > base && stack[j - 1].1 <= t {
                            stack[j] = stack[j - 1];
                            j -= 1;
                        }
                        stack[j] = (child[i], t);
                        sp += 1;
                    }
                    sp -= 1;
                    node = stack[sp].0;
                    continue;
                }
            } else {
                let count = node & 15;
                if count > 0 {
                    leaf((node & !LEAF) >> 4, count, &mut t_far);
                }
            }
            // Pop the next entry still closer than the best hit.
            loop {
                if sp == 0 {
                    stats.nodes_visited += visited;
                    return;
                }
                sp -= 1;
                let (r, t) = stack[sp];
                if t <= t_far {
                    node = r;
                    break;
                }
            }
        }
    }

    /// Any-hit traversal: `leaf(first, count)` returns true on a hit, which ends it.
    #[inline(always)]
    pub fn any(
        &self,
        ray: &Ray,
        tmin: f32,
        tmax: f32,
        stats: &mut TraversalStats,
        leaf: impl FnMut(u32, u32) -> bool,
    ) -> bool {
        with_stack!(self, any_n(ray, tmin, tmax, stats, leaf))
    }

    #[inline(always)]
    fn any_n<const S: usize>(
        &self,
        ray: &Ray,
        tmin: f32,
        tmax: f32,
        stats: &mut TraversalStats,
        mut leaf: impl FnMut(u32, u32) -> bool,
    ) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let rb = RayBox::new(ray);
        let mut stack = [0u32; S];
        let mut sp = 0usize;
        let mut node = 0u32;
        let mut visited = 0u64;
        let found = loop {
            if node & LEAF == 0 {
                let n = &self.nodes[node as usize];
                visited += 1;
                let (mut m, _) = n.slab(&rb, tmin, tmax);
                if m != 0 {
                    // Lane order (nearest first was slower on the incoherent rays, 2026-12-20:
                    // more nodes visited for fewer triangles tested).
                    let child = n.children();
                    node = child[m.trailing_zeros() as usize];
                    m &= m - 1;
                    while m != 0 {
                        if sp < S {
                            stack[sp] = child[m.trailing_zeros() as usize];
                            sp += 1;
                        }
                        m &= m - 1;
                    }
                    continue;
                }
            } else {
                let count = node & 15;
                if count > 0 && leaf((node & !LEAF) >> 4, count) {
                    break true;
                }
            }
            if sp == 0 {
                break false;
            }
            sp -= 1;
            node = stack[sp];
        };
        stats.nodes_visited += visited;
        found
    }
}

/// A BVH-wide check for tests: every primitive is reachable exactly once.
#[cfg(test)]
pub(crate) fn leaf_ranges(bvh: &Bvh) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    let mut todo = vec![0u32];
    while let Some(n) = todo.pop() {
        for &c in &bvh.nodes[n as usize].child {
            if c & LEAF == 0 {
                todo.push(c);
            } else if c & 15 > 0 {
                out.push(((c & !LEAF) >> 4, c & 15));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn leaves_cover_every_primitive_once() {
        let boxes: Vec<Aabb> = (0..5000)
            .map(|i| {
                let c = Vec3::new((i % 17) as f32, (i / 17 % 13) as f32, (i / 221) as f32);
                Aabb { min: c, max: c + 0.5 }
            })
            .collect();
        let bvh = Bvh::build(&boxes);
        let mut seen: Vec<u32> =
            leaf_ranges(&bvh).iter().flat_map(|&(f, c)| bvh.order()[f as usize..(f + c) as usize].to_vec()).collect();
        seen.sort_unstable();
        assert_eq!(seen, (0..5000).collect::<Vec<u32>>());
        assert!(bvh.node_count() < 5000);
    }

    #[test]
    fn robust_scale_is_two_gamma_three() {
        let gamma3 = |u: f64| 3.0 * u / (1.0 - 3.0 * u);
        let want = 1.0 + 2.0 * gamma3(f32::EPSILON as f64 * 0.5);
        assert!((ROBUST as f64 - want).abs() < 1e-7, "{ROBUST} vs {want}");
    }
}
