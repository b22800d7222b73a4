//! The layout of the 4-wide BVH nodes, shared by the builder ([`super::build`]) and the
//! traversals ([`super::bvh`], [`super::packet`]): [`Node4`] (128 bytes, one aligned pair of
//! cache lines: the four child boxes in structure-of-arrays form and four u32 child
//! references), the child references, and the box ([`Bx`]) a child slot is written from.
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

/// Writes child slot `slot` of `node`: its box and reference.
pub(crate) fn set_child(node: &mut Node4, slot: usize, bx: Bx, child: u32) {
    let lanes = [bx.lo.x, bx.hi.x, bx.lo.y, bx.hi.y, bx.lo.z, bx.hi.z];
    for (row, v) in node.b.iter_mut().zip(lanes) {
        row[slot] = v;
    }
    node.child[slot] = child;
}

/// The reference of a binary leaf.
pub(crate) fn leaf_ref(first: u32, count: u32) -> u32 {
    LEAF | (first << 4) | count
}
