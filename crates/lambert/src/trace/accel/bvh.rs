//! The bounding volume hierarchy: a binned-SAH binary tree collapsed into a 4-wide tree (built
//! in place by [`super::build`]), stored as one flat array of [`Node4`] (laid out in
//! [`super::node`]: 128 bytes, one aligned pair of cache lines: the four child boxes in
//! structure-of-arrays form and four u32 child references).
//!
//! Collapsing: starting from a binary node's two children, the inner child of largest surface
//! area is repeatedly replaced by its own two children until there are four (or only leaves).
//! This tree serves any primitives known by their boxes (the top level over instances and
//! shapes); triangle meshes use the same splits collapsed 8 wide ([`super::bvh8`]), which
//! visits a third fewer nodes and is faster where 256-bit operations run at full width
//! (Zen 3, Intel; on Zen 1, which splits them in two, it measured slower).
//!
//! A child reference is a node index or, with the top bit set ([`LEAF`]), a range of the
//! primitive order (the encoding is in [`super::node`]).
//!
//! Traversal: the four slab tests of a node run together (the loops over the lanes vectorize),
//! with the ray's reciprocal direction and per-axis near/far planes chosen by its signs; the
//! far distance is scaled by 1 + 2γ₃ (Ize, "Robust BVH Ray Traversal", JCGT 2013) so rounding
//! never culls a box the ray touches. Children hit are visited nearest first; the others go on
//! a stack with their entry distance, and are skipped on popping once a closer hit is known
//! (one child hit: no sorting; two: one comparison; three or four: an insertion sort).
//! Shadow rays (`any`) stop at the first hit, visiting children in lane order (nearest first
//! was slower on incoherent rays). The stack is sized by the tree's depth (32, 64 or 256
//! entries).

use super::build::build_wide;
use super::node::{tree_depth, Node4, LEAF};
use super::TraversalStats;
use crate::geometry::{Aabb, Ray};
use crate::math::Vec4;

/// The far-distance scale 1 + 2γ₃ of robust traversal.
pub(crate) const ROBUST: f32 = 1.0 + 2.0 * (3.0 * f32::EPSILON * 0.5) / (1.0 - 3.0 * f32::EPSILON * 0.5);
/// Traversal stack depth (the build bounds the tree depth well below it).
const STACK: usize = 256;
/// The stack of shallow trees (depth ≤ 21), cheaper to set up per ray.
const SMALL_STACK: usize = 64;
/// The stack of trees of depth ≤ 10 (up to about a million triangles).
const TINY_STACK: usize = 32;

/// The 4-wide BVH over primitives known by their boxes.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    pub(crate) nodes: Vec<Node4>,
    /// Levels of 4-wide nodes (a traversal stack needs at most 3 per level, plus one).
    depth: u32,
    /// Leaf order → primitive id.
    order: Vec<u32>,
}

/// The per-ray constants of the box test.
#[derive(Clone, Copy, Debug)]
pub struct RayBox {
    org: [Vec4; 3],
    inv: [Vec4; 3],
    /// Index into `Node4::b` of the near plane per axis (0/2/4 for +d, 1/3/5 for −d).
    near: [usize; 3],
}

impl RayBox {
    /// The constants for `ray`; zero direction components become ±1e-30 so the reciprocals
    /// stay finite.
    #[inline]
    pub fn new(ray: &Ray) -> Self {
        let d = ray.dir.to_array();
        let inv = d.map(|c| 1.0 / if c.abs() < 1e-30 { 1e-30f32.copysign(c) } else { c });
        let near = [0, 1, 2].map(|a| 2 * a + (inv[a] < 0.0) as usize);
        let o = ray.origin.to_array();
        Self { org: o.map(Vec4::splat), inv: inv.map(Vec4::splat), near }
    }

    /// The slab tests of a node's four boxes for t in [tmin, tmax]: a bit mask of the boxes hit
    /// and their entry distances.
    #[inline(always)]
    fn test(&self, n: &Node4, tmin: f32, tmax: f32) -> (u32, Vec4) {
        let [nx, ny, nz] = self.near;
        let x0 = (n.b[nx] - self.org[0]) * self.inv[0];
        let x1 = (n.b[nx ^ 1] - self.org[0]) * self.inv[0];
        let y0 = (n.b[ny] - self.org[1]) * self.inv[1];
        let y1 = (n.b[ny ^ 1] - self.org[1]) * self.inv[1];
        let z0 = (n.b[nz] - self.org[2]) * self.inv[2];
        let z1 = (n.b[nz ^ 1] - self.org[2]) * self.inv[2];
        let tn = x0.max(y0).max(z0.max(Vec4::splat(tmin)));
        let tf = x1.min(y1).min(z1.min(Vec4::splat(tmax))) * ROBUST;
        (tn.cmple(tf).bitmask(), tn)
    }
}

impl Bvh {
    /// Builds the tree over `bounds` (primitive i has box `bounds[i]`; empty boxes are left
    /// out).
    pub fn build(bounds: &[Aabb]) -> Self {
        Self::build_with(bounds.len(), |i| bounds[i])
    }

    /// Builds the tree over primitives `0 .. n` whose boxes `bound(i)` gives (called once
    /// per primitive, in parallel).
    pub fn build_with(n: usize, bound: impl Fn(usize) -> Aabb + Sync) -> Self {
        let Some((mut nodes, order)) = build_wide::<Node4>(n, bound) else {
            return Self::default();
        };
        nodes.shrink_to_fit();
        let depth = tree_depth(&nodes);
        Self { nodes, depth, order }
    }

    /// Levels of 4-wide nodes (0 for an empty tree).
    pub fn depth(&self) -> u32 {
        self.depth
    }

    /// Leaf order → primitive id.
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// Heap bytes of the nodes and the order.
    pub fn memory_bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<Node4>() + self.order.capacity() * 4
    }

    /// The number of 4-wide nodes.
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
        if self.depth as usize * 3 < TINY_STACK {
            self.closest_n::<TINY_STACK>(ray, tmin, tmax, stats, leaf)
        } else if self.depth as usize * 3 < SMALL_STACK {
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
        let rb = RayBox::new(ray);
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
                    let tn = tn.to_array();
                    let a = mask.trailing_zeros() as usize;
                    let rest = mask & (mask - 1);
                    if rest == 0 {
                        // One child hit (the common case deep in the tree): no sorting.
                        node = n.child[a];
                        continue;
                    }
                    let b = rest.trailing_zeros() as usize;
                    if rest & (rest - 1) == 0 {
                        // Two: the nearer next, the farther on the stack (ties: lane order).
                        let (near, far) = if tn[b] < tn[a] { (b, a) } else { (a, b) };
                        if sp < N {
                            stack[sp] = (n.child[far], tn[far]);
                            sp += 1;
                        }
                        node = n.child[near];
                        continue;
                    }
                    // Three or four: sorted nearest first.
                    let mut kids = [(0u32, 0.0f32); 4];
                    let mut k = 0;
                    for (i, (&t, &c)) in tn.iter().zip(&n.child).enumerate() {
                        if mask & (1 << i) != 0 {
                            let mut j = k;
                            while j > 0 && kids[j - 1].1 > t {
                                kids[j] = kids[j - 1];
                                j -= 1;
                            }
                            kids[j] = (c, t);
                            k += 1;
                        }
                    }
                    for &kid in kids[1..k].iter().rev() {
                        if sp < N {
                            stack[sp] = kid;
                            sp += 1;
                        }
                    }
                    node = kids[0].0;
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
        if self.depth as usize * 3 < TINY_STACK {
            self.any_n::<TINY_STACK>(ray, tmin, tmax, stats, leaf)
        } else if self.depth as usize * 3 < SMALL_STACK {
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
        let rb = RayBox::new(ray);
        let mut stack = [0u32; N];
        let mut sp = 0usize;
        let mut node = 0u32;
        let mut visited = 0u64;
        let found = loop {
            if node & LEAF == 0 {
                let n = &self.nodes[node as usize];
                visited += 1;
                let (mask, _) = rb.test(n, tmin, tmax);
                let mut m = mask;
                if m != 0 {
                    // Lane order (nearest first was slower on the incoherent rays, 2026-12-20:
                    // more nodes visited for fewer triangles tested).
                    node = n.child[m.trailing_zeros() as usize];
                    m &= m - 1;
                    while m != 0 {
                        let c = n.child[m.trailing_zeros() as usize];
                        if sp < N {
                            stack[sp] = c;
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
