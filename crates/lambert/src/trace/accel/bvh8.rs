//! The 8-wide BVH of triangle meshes ([`super::TriangleAccel`]): the same binned-SAH binary
//! tree as the 4-wide [`super::bvh`] (the same splits, so the same leaves and primitive
//! order), collapsed to eight children per node ([`Node8`], 256 bytes: four cache lines).
//! With 256-bit lanes (`wide::f32x8`, one AVX instruction per operation on x86-64-v3) the
//! eight slab tests cost what four do, and a ray visits about a third fewer nodes, each a
//! dependent load. Measured on a Zen 3 against the 4-wide tree, one thread, the peers'
//! incoherent rays: 1.3M triangles 14.4 → 9.4 nodes per ray; 20k triangles closest hit
//! 13 % and any hit 15 % faster; frustum packets of primary rays ([`super::packet`], which
//! traverse either width) about 10 % faster.
//!
//! Traversal is the 4-wide one's: slab tests with the far distance scaled by 1 + 2γ₃
//! ([`ROBUST`]), children hit visited nearest first (one: no sort; two: one comparison; more:
//! an insertion sort) with the others on a stack of (reference, entry distance), skipped
//! when popped beyond the closest hit; shadow rays (`any`) in lane order.

use super::build::build_wide;
use super::bvh::ROBUST;
use super::node::{remap_leaves, tree_bounds, tree_depth, tree_sah_cost, Node8, LEAF};
use super::TraversalStats;
use crate::geometry::{Aabb, Ray};
use wide::f32x8;

/// Traversal stack depth (the build bounds the tree depth well below it).
const STACK: usize = 512;
/// The stack of trees of depth ≤ 18.
const SMALL_STACK: usize = 128;

/// The 8-wide BVH.
#[derive(Clone, Debug, Default)]
pub struct Bvh8 {
    pub(crate) nodes: Vec<Node8>,
    /// Levels of nodes (a traversal stack needs at most 7 per level, plus one).
    depth: u32,
    /// Leaf order → primitive id.
    order: Vec<u32>,
}

/// The per-ray constants of the box test.
#[derive(Clone, Copy, Debug)]
struct RayBox8 {
    org: [f32; 3],
    inv: [f32; 3],
    /// Index into `Node8::b` of the near plane per axis (0/2/4 for +d, 1/3/5 for −d).
    near: [usize; 3],
}

impl RayBox8 {
    #[inline(always)]
    fn new(ray: &Ray) -> Self {
        let d = ray.dir.to_array();
        let inv = d.map(|c| 1.0 / if c.abs() < 1e-30 { 1e-30f32.copysign(c) } else { c });
        let near = [0, 1, 2].map(|a| 2 * a + (inv[a] < 0.0) as usize);
        Self { org: ray.origin.to_array(), inv, near }
    }

    /// The slab tests of a node's eight boxes for t in [tmin, tmax]: a bit mask of the boxes
    /// hit and their entry distances.
    #[inline(always)]
    fn test(&self, n: &Node8, tmin: f32, tmax: f32) -> (u32, [f32; 8]) {
        let [nx, ny, nz] = self.near;
        let row = |r: usize| f32x8::from(n.b[r]);
        let [ox, oy, oz] = self.org.map(f32x8::splat);
        let [ix, iy, iz] = self.inv.map(f32x8::splat);
        let x0 = (row(nx) - ox) * ix;
        let x1 = (row(nx ^ 1) - ox) * ix;
        let y0 = (row(ny) - oy) * iy;
        let y1 = (row(ny ^ 1) - oy) * iy;
        let z0 = (row(nz) - oz) * iz;
        let z1 = (row(nz ^ 1) - oz) * iz;
        let near = x0.fast_max(y0).fast_max(z0.fast_max(f32x8::splat(tmin)));
        let far = x1.fast_min(y1).fast_min(z1.fast_min(f32x8::splat(tmax))) * f32x8::splat(ROBUST);
        (near.simd_le(far).to_bitmask(), near.to_array())
    }
}

impl Bvh8 {
    /// Builds the tree over primitives `0 .. n` whose boxes `bound(i)` gives.
    pub fn build_with(n: usize, bound: impl Fn(usize) -> Aabb + Sync) -> Self {
        let Some((mut nodes, order)) = build_wide::<Node8>(n, bound) else {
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
        self.nodes.capacity() * std::mem::size_of::<Node8>() + self.order.capacity() * 4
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
        if (self.depth as usize) * 7 < SMALL_STACK {
            self.closest_n::<SMALL_STACK>(ray, tmin, tmax, stats, leaf)
        } else {
            self.closest_n::<STACK>(ray, tmin, tmax, stats, leaf)
        }
    }

    #[inline(always)]
    fn closest_n<const N: usize>(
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
        let rb = RayBox8::new(ray);
        let mut t_far = tmax;
        let mut stack = [(0u32, 0.0f32); N];
        let mut sp = 0usize;
        let mut node = 0u32;
        let mut visited = 0u64;
        loop {
            if node & LEAF == 0 {
                let n = &self.nodes[node as usize];
                visited += 1;
                let (mask, tn) = rb.test(n, tmin, t_far);
                if mask != 0 {
                    let a = mask.trailing_zeros() as usize;
                    let rest = mask & (mask - 1);
                    if rest == 0 {
                        node = n.child[a];
                        continue;
                    }
                    let b = rest.trailing_zeros() as usize;
                    if rest & (rest - 1) == 0 {
                        let (near, far) = if tn[b] < tn[a] { (b, a) } else { (a, b) };
                        if sp < N {
                            stack[sp] = (n.child[far], tn[far]);
                            sp += 1;
                        }
                        node = n.child[near];
                        continue;
                    }
                    // Three or more: pushed farthest first (an insertion sort on the stack's
                    // top), the nearest popped straight back as the next node.
                    let base = sp;
                    let mut m = mask;
                    while m != 0 {
                        let i = m.trailing_zeros() as usize;
                        m &= m - 1;
                        if sp >= N {
                            break;
                        }
                        let (c, t) = (n.child[i], tn[i]);
                        let mut j = sp;
                        while j > base && stack[j - 1].1 < t {
                            stack[j] = stack[j - 1];
                            j -= 1;
                        }
                        stack[j] = (c, t);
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
        if (self.depth as usize) * 7 < SMALL_STACK {
            self.any_n::<SMALL_STACK>(ray, tmin, tmax, stats, leaf)
        } else {
            self.any_n::<STACK>(ray, tmin, tmax, stats, leaf)
        }
    }

    #[inline(always)]
    fn any_n<const N: usize>(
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
        let rb = RayBox8::new(ray);
        let mut stack = [0u32; N];
        let mut sp = 0usize;
        let mut node = 0u32;
        let mut visited = 0u64;
        let found = loop {
            if node & LEAF == 0 {
                let n = &self.nodes[node as usize];
                visited += 1;
                let (mut m, _) = rb.test(n, tmin, tmax);
                if m != 0 {
                    node = n.child[m.trailing_zeros() as usize];
                    m &= m - 1;
                    while m != 0 {
                        if sp < N {
                            stack[sp] = n.child[m.trailing_zeros() as usize];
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
