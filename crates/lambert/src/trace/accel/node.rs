//! The layout of the 4- and 8-wide BVH nodes, shared by the builder ([`super::build`]) and the
//! traversals ([`super::bvh`], [`super::bvh::Bvh8`], [`super::packet`]): [`Node4`] (128 bytes, one
//! aligned pair of cache lines: the four child boxes in structure-of-arrays form and four u32
//! child references) and [`Node8`] (the same for eight, 256 bytes), the child references,
//! the box ([`Bx`]) a child slot is written from, and what the builder and the statistics
//! need of either width ([`WideNode`]).
//!
//! A child reference is either a node index or, with the top bit set, a leaf:
//! `LEAF | first << 4 | count` (count ≤ 15, first < 2²⁷), the range `first .. first + count`
//! of the primitive order. Unused slots are empty leaves with an empty box.

use crate::math::{Vec3A, Vec4};

/// Top bit of a child reference: a leaf.
pub const LEAF: u32 = 1 << 31;
/// An unused child slot: an empty leaf.
const EMPTY_CHILD: u32 = LEAF;

/// A 4-wide node: child boxes as [min x, max x, min y, max y, min z, max z] × 4 lanes.
/// The lanes are glam's `Vec4` (an SSE register), so the four tests are SIMD instructions.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct Node4 {
    pub(crate) b: [Vec4; 6],
    pub(crate) child: [u32; 4],
}

pub(crate) const EMPTY_NODE: Node4 = Node4 {
    b: [Vec4::INFINITY, Vec4::NEG_INFINITY, Vec4::INFINITY, Vec4::NEG_INFINITY, Vec4::INFINITY, Vec4::NEG_INFINITY],
    child: [EMPTY_CHILD; 4],
};

/// A box in SIMD-friendly form.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bx {
    pub lo: Vec3A,
    pub hi: Vec3A,
}

impl Bx {
    pub const EMPTY: Self = Self { lo: Vec3A::splat(f32::INFINITY), hi: Vec3A::splat(f32::NEG_INFINITY) };

    #[inline]
    pub fn union(self, o: Self) -> Self {
        Self { lo: self.lo.min(o.lo), hi: self.hi.max(o.hi) }
    }

    #[inline]
    pub fn grow(&mut self, p: Vec3A) {
        self.lo = self.lo.min(p);
        self.hi = self.hi.max(p);
    }

    /// Half the surface area (0 for an empty box).
    #[inline]
    pub fn half_area(&self) -> f32 {
        let e = (self.hi - self.lo).max(Vec3A::ZERO);
        e.x * e.y + e.y * e.z + e.z * e.x
    }
}

/// An 8-wide node: child boxes as [min x, max x, min y, max y, min z, max z] × 8 lanes
/// (loops over the lanes that LLVM turns into 256-bit instructions), 256 bytes.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct Node8 {
    pub(crate) b: [[f32; 8]; 6],
    pub(crate) child: [u32; 8],
}

/// What the builder needs of a node of either width.
pub(crate) trait WideNode: Copy + Send + Sync {
    /// Children per node.
    const WIDTH: usize;
    /// A node whose slots are all unused.
    const EMPTY: Self;
    /// Writes child slot `slot`: its box and reference.
    fn set_child(&mut self, slot: usize, bx: Bx, child: u32);
    /// The child references.
    fn children(&self) -> &[u32];
    /// The child references, to rewrite.
    fn children_mut(&mut self) -> &mut [u32];
    /// Plane `row` ([min x, max x, min y, max y, min z, max z]) of child `slot`.
    fn plane(&self, row: usize, slot: usize) -> f32;
}

/// The number of node levels of a tree stored root first (0 for an empty tree).
pub(crate) fn tree_depth<N: WideNode>(nodes: &[N]) -> u32 {
    if nodes.is_empty() {
        return 0;
    }
    let mut deepest = 0;
    let mut todo = vec![(0u32, 1u32)];
    while let Some((n, d)) = todo.pop() {
        deepest = deepest.max(d);
        for &c in nodes[n as usize].children() {
            if c & LEAF == 0 {
                todo.push((c, d + 1));
            }
        }
    }
    deepest
}

/// Rewrites every non-empty leaf `(first, count)` to `f(first, count)` (which must return a
/// count of 1 ..= 15 and a first below 2²⁷), e.g. to index blocks of primitives instead.
pub(crate) fn remap_leaves<N: WideNode>(nodes: &mut [N], mut f: impl FnMut(u32, u32) -> (u32, u32)) {
    for n in nodes {
        for c in n.children_mut() {
            if *c & LEAF != 0 && *c & 15 > 0 {
                let (first, count) = f((*c & !LEAF) >> 4, *c & 15);
                *c = LEAF | (first << 4) | count.min(15);
            }
        }
    }
}

/// The box around everything in a tree (`None` when empty).
pub(crate) fn tree_bounds<N: WideNode>(nodes: &[N]) -> Option<crate::geometry::Aabb> {
    let root = nodes.first()?;
    let planes = |row: usize| (0..N::WIDTH).map(move |s| root.plane(row, s));
    let lo = [0, 1, 2].map(|a| planes(2 * a).fold(f32::INFINITY, f32::min));
    let hi = [0, 1, 2].map(|a| planes(2 * a + 1).fold(f32::NEG_INFINITY, f32::max));
    let b = crate::geometry::Aabb { min: lo.into(), max: hi.into() };
    (!b.is_empty()).then_some(b)
}

/// A tree's surface-area cost in single-triangle-test units: Σ over nodes of their area plus
/// Σ over leaves of area · `leaf_cost(count)`, over the root's area (the expected cost of a
/// ray through the root box, as the build's heuristic counts it; `leaf_cost` is the leaf's
/// cost given its reference's count, e.g. blocks × 4-wide test).
pub(crate) fn tree_sah_cost<N: WideNode>(nodes: &[N], leaf_cost: impl Fn(u32) -> f32) -> f32 {
    let area = |n: &N, slot: usize| {
        let e = |a: usize| (n.plane(2 * a + 1, slot) - n.plane(2 * a, slot)).max(0.0);
        let (x, y, z) = (e(0), e(1), e(2));
        x * y + y * z + z * x
    };
    let Some(b) = tree_bounds(nodes) else { return 0.0 };
    let e = b.max - b.min;
    let root_area = (e.x * e.y + e.y * e.z + e.z * e.x).max(f32::MIN_POSITIVE);
    let mut cost = 1.0f64; // the root node
    for n in nodes {
        for (slot, &c) in n.children().iter().enumerate() {
            let a = area(n, slot) as f64 / root_area as f64;
            if c & LEAF == 0 {
                cost += a;
            } else if c & 15 > 0 {
                cost += a * leaf_cost(c & 15) as f64;
            }
        }
    }
    cost as f32
}

/// The builder's view of a node type of `$w` lanes whose planes are `b[row][slot]`.
macro_rules! wide_node {
    ($node:ident, $w:literal, $empty:expr) => {
        impl WideNode for $node {
            const WIDTH: usize = $w;
            const EMPTY: Self = $empty;
            fn set_child(&mut self, slot: usize, bx: Bx, child: u32) {
                let lanes = [bx.lo.x, bx.hi.x, bx.lo.y, bx.hi.y, bx.lo.z, bx.hi.z];
                for (row, v) in self.b.iter_mut().zip(lanes) {
                    row[slot] = v;
                }
                self.child[slot] = child;
            }
            #[inline(always)]
            fn children(&self) -> &[u32] {
                &self.child
            }
            fn children_mut(&mut self) -> &mut [u32] {
                &mut self.child
            }
            #[inline(always)]
            fn plane(&self, row: usize, slot: usize) -> f32 {
                self.b[row][slot]
            }
        }
    };
}

wide_node!(Node4, 4, EMPTY_NODE);
wide_node!(
    Node8,
    8,
    Node8 {
        b: [
            [f32::INFINITY; 8],
            [f32::NEG_INFINITY; 8],
            [f32::INFINITY; 8],
            [f32::NEG_INFINITY; 8],
            [f32::INFINITY; 8],
            [f32::NEG_INFINITY; 8]
        ],
        child: [EMPTY_CHILD; 8],
    }
);

/// The reference of a binary leaf.
pub(crate) fn leaf_ref(first: u32, count: u32) -> u32 {
    LEAF | (first << 4) | count
}
