//! Binned SAH construction (Wald, "On fast Construction of SAH-based Bounding Volume
//! Hierarchies", 2007) of the 4-wide BVH of [`super::bvh`] and the 8-wide one of
//! [`super::bvh::Bvh8`] (nodes laid out as in [`super::node`]), multi-threaded with rayon.
//!
//! The tree is a binary SAH tree collapsed to W = 4 or 8 children per node, built in place: a
//! node's children are the two sides of its split, then repeatedly the side of largest
//! surface area that splits again replaced by its own two sides, up to W (the binary splits
//! do not depend on W, so both widths have the same leaves in the same order); nodes are
//! written root first, each child's subtree after it in slot order (depth first), straight
//! into the node array.
//!
//! At each node ([`sah`]) the primitive centroids are binned into [`BINS`] equal bins (16
//! for nodes of at most 64 primitives, 8 for at most 16) along each of the three axes; every
//! bin boundary is a candidate plane, scored by the surface area heuristic counted in blocks
//! of four triangles (the leaves are tested four at a time, [`super::triangle::Tri4`]), as
//! Embree does, which steers splits towards full blocks:
//!
//! ```text
//! cost(split) = C_trav + (A_left · B(N_left) + A_right · B(N_right)) / A_node     (C_trav = 1)
//! cost(leaf)  = B(N),   B(N) = ⌈N / 4⌉ · TRI4_COST
//! ```
//!
//! A node becomes a leaf when the leaf is no dearer than the best split and it holds at most
//! [`MAX_LEAF`] primitives, and always at [`LEAF_ALWAYS`] or fewer; below depth [`SAH_DEPTH`]
//! the split is SAH, deeper (pathological inputs) it is the median by count, so the tree depth
//! stays bounded.
//!
//! Speed: nodes of at least [`SAMPLE_MIN`] primitives bin an evenly spaced sample of about
//! [`SAMPLE`] of them (the rays cast no slower on the benchmark meshes; the partition visits every
//! primitive and computes both sides' exact boxes), so each level reads the primitives once;
//! the partition decides a side with one scalar test equivalent to the bin index; primitive
//! records are 32 bytes (the id in the box's fourth lane); in nodes of more than
//! [`PARALLEL_MIN`] primitives both sides of a split choose their own splits in parallel
//! (`rayon::join`) and the children's subtrees are built in parallel into vectors of their
//! own, appended in slot order with their indices shifted (the same layout); the primitives'
//! boxes are gathered and bounded in parallel.

mod sah;

#[cfg(test)]
use super::node::Node4;
use super::node::{leaf_ref, Bx, WideNode, LEAF};
use crate::geometry::Aabb;
use crate::math::{Vec3A, Vec4};

/// Bins per axis.
pub const BINS: usize = 32;
/// The most primitives in a leaf.
pub const MAX_LEAF: usize = 8;
/// Nodes of at most this many primitives are always leaves (splitting them gains little in
/// a 4-wide tree and costs build time and memory).
pub const LEAF_ALWAYS: usize = 4;
/// Depth below which splits are SAH; deeper nodes split at the median by count.
pub const SAH_DEPTH: u32 = 40;
/// Subtrees at least this big are built in parallel.
pub const PARALLEL_MIN: usize = 4096;
/// Nodes at least this big bin an evenly spaced sample of about [`SAMPLE`] primitives
/// instead of all of them (the partition still visits every one).
pub const SAMPLE_MIN: usize = 256;
/// The sample size of big nodes.
pub const SAMPLE: usize = 64;
/// Slices at least this big are bounded in parallel, in chunks of [`BOUND_CHUNK`].
const PARALLEL_BOUND: usize = 1 << 16;
const BOUND_CHUNK: usize = 1 << 15;

/// The 4-wide tree over primitives `0 .. n` (primitive i has box `bound(i)`), its root
/// first and the rest depth first, and the primitive order its leaves index (`order[i]` =
/// primitive id). Primitives with empty or non-finite boxes are left out (no ray can hit
/// them). `None` when no primitive is left. The boxes are gathered in parallel.
pub(crate) fn build_wide<N: WideNode>(n: usize, bound: impl Fn(usize) -> Aabb + Sync) -> Option<(Vec<N>, Vec<u32>)> {
    use rayon::prelude::*;
    let usable = |b: &Aabb| !b.is_empty() && b.min.is_finite() && b.max.is_finite();
    // Unusable boxes become an empty PrimRef, dropped after.
    let mut refs: Vec<PrimRef> = (0..n)
        .into_par_iter()
        .map(|i| Some(bound(i)).filter(usable).map_or(PrimRef::UNUSED, |b| PrimRef::new(&b, i as u32)))
        .collect();
    if refs.par_iter().any(PrimRef::unused) {
        refs.retain(|r| !r.unused());
    }
    if refs.is_empty() {
        return None;
    }
    let (bounds, cb) = bounds_of(&refs);
    let mut nodes = Vec::with_capacity(refs.len() / 8);
    match Ctx.decide(&mut refs, 0, bounds, cb) {
        None => {
            let mut root = N::EMPTY;
            root.set_child(0, bounds, leaf_ref(0, refs.len() as u32));
            nodes.push(root);
        }
        Some(split) => {
            Ctx.wide(&mut refs, 0, 0, split, &mut nodes);
        }
    }
    Some((nodes, refs.par_iter().map(PrimRef::id).collect()))
}

/// A primitive's box and id in 32 bytes (the id in the fourth lane of the lower corner): the
/// build partitions an array of these in place, so every pass reads memory in order (the
/// layout of Embree's `PrimRef`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct PrimRef {
    lo: Vec4,
    hi: Vec4,
}

impl PrimRef {
    /// The mark of a primitive left out (an empty box).
    const UNUSED: Self = Self { lo: Vec4::INFINITY, hi: Vec4::NEG_INFINITY };

    fn unused(&self) -> bool {
        self.hi.x < self.lo.x
    }

    fn new(b: &Aabb, id: u32) -> Self {
        Self { lo: b.min.extend(f32::from_bits(id)), hi: b.max.extend(0.0) }
    }

    #[inline(always)]
    fn id(&self) -> u32 {
        self.lo.w.to_bits()
    }

    /// The box; the id's lane is zeroed first (its bits may be a subnormal or NaN, which
    /// must never reach arithmetic: subnormal operands are very slow).
    #[inline(always)]
    fn bx(&self) -> Bx {
        Bx { lo: xyz(self.lo), hi: Vec3A::from_vec4(self.hi) }
    }

    #[inline(always)]
    fn centroid(&self) -> Vec3A {
        (xyz(self.lo) + Vec3A::from_vec4(self.hi)) * 0.5
    }
}

/// The first three lanes of `v`, the fourth zeroed.
#[inline(always)]
fn xyz(v: Vec4) -> Vec3A {
    Vec3A::from_vec4(Vec4::select(glam::BVec4A::new(true, true, true, false), v, Vec4::ZERO))
}

struct Ctx;

/// A child of a 4-wide node under construction: a range of the node's primitives, its box,
/// its binary depth, and its own split (`None`: a leaf).
#[derive(Clone, Copy)]
struct Part {
    start: usize,
    len: usize,
    bounds: Bx,
    depth: u32,
    split: Option<Split>,
}

/// The SAH cost of a leaf of `n` triangles, in single-test units: the leaf's triangles are
/// tested four at a time, one 4-wide test costing about [`TRI4_COST`] single ones.
fn leaf_cost(n: usize) -> f32 {
    n.div_ceil(4) as f32 * TRI4_COST
}

/// The cost of one 4-wide triangle test in single-test units.
pub const TRI4_COST: f32 = 2.0;

/// The box around the primitives and the box around their centroids (in parallel for big
/// slices; the result does not depend on how the slice is divided).
fn bounds_of(refs: &[PrimRef]) -> (Bx, Bx) {
    if refs.len() >= PARALLEL_BOUND {
        use rayon::prelude::*;
        return refs
            .par_chunks(BOUND_CHUNK)
            .map(bounds_of)
            .reduce(|| (Bx::EMPTY, Bx::EMPTY), |a, b| (a.0.union(b.0), a.1.union(b.1)));
    }
    let mut bounds = Bx::EMPTY;
    let mut cb = Bx::EMPTY;
    for r in refs {
        bounds = bounds.union(r.bx());
        cb.grow(r.centroid());
    }
    (bounds, cb)
}

/// A split: its position and both sides' primitive and centroid boxes.
#[derive(Clone, Copy)]
struct Split {
    mid: usize,
    left: (Bx, Bx),
    right: (Bx, Bx),
}

impl Ctx {
    /// The split of the node over `idx` (binary depth `depth`, primitive and centroid boxes
    /// `bounds`, `cb`), its primitives partitioned to match; `None` for a leaf.
    fn decide(&self, idx: &mut [PrimRef], depth: u32, bounds: Bx, cb: Bx) -> Option<Split> {
        let n = idx.len();
        if n <= LEAF_ALWAYS {
            return None;
        }
        let ext = cb.hi - cb.lo;
        let median = |idx: &mut [PrimRef]| {
            let (l, r) = idx.split_at(n / 2);
            Split { mid: n / 2, left: bounds_of(l), right: bounds_of(r) }
        };
        Some(if ext.max_element() <= 0.0 {
            // All centroids coincide: no plane separates them.
            if n <= MAX_LEAF {
                return None;
            }
            median(idx)
        } else if depth >= SAH_DEPTH {
            let axis = if ext.x >= ext.y && ext.x >= ext.z {
                0
            } else if ext.y >= ext.z {
                1
            } else {
                2
            };
            idx.select_nth_unstable_by(n / 2, |a, b| a.centroid()[axis].total_cmp(&b.centroid()[axis]));
            median(idx)
        } else {
            // Fewer bins for small nodes: the binning cost stays proportional to the node.
            let split = match n {
                0..=16 => self.sah_split::<8>(idx, &bounds, &cb),
                17..=64 => self.sah_split::<16>(idx, &bounds, &cb),
                _ => self.sah_split::<BINS>(idx, &bounds, &cb),
            };
            match split {
                Some(s) => s,
                None if n <= MAX_LEAF => return None,
                None => median(idx),
            }
        })
    }

    /// The two sides of `split` of the range `idx[start .. start + len]`, each with its own
    /// split (computed now, partitioning its range; both in parallel for big ranges).
    fn sides(&self, idx: &mut [PrimRef], start: usize, len: usize, split: Split, depth: u32) -> (Part, Part) {
        let (l, r) = idx[start..start + len].split_at_mut(split.mid);
        let side = |range: &mut [PrimRef], at: usize, (bounds, cb): (Bx, Bx)| Part {
            start: at,
            len: range.len(),
            bounds,
            depth,
            split: self.decide(range, depth, bounds, cb),
        };
        let right_at = start + split.mid;
        if len >= PARALLEL_MIN {
            rayon::join(|| side(l, start, split.left), || side(r, right_at, split.right))
        } else {
            (side(l, start, split.left), side(r, right_at, split.right))
        }
    }

    /// Appends the 4-wide subtree over `idx` (primitives `first ..` of the order, binary depth
    /// `depth`, split as `split`) to `nodes`, root first, the children's subtrees after it in
    /// slot order; returns the root's index. The node's children are the two sides of the
    /// split, then repeatedly the side of largest surface area that splits again replaced by
    /// its own two sides, up to four (a binary SAH tree collapsed, built in place). Big
    /// nodes build their children's subtrees in parallel into vectors of their own, appended
    /// in slot order with their indices shifted: the layout of one depth-first pass.
    fn wide<N: WideNode>(&self, idx: &mut [PrimRef], first: u32, depth: u32, split: Split, nodes: &mut Vec<N>) -> u32 {
        let n = idx.len();
        let mut parts = [None; 8];
        let parts = &mut parts[..N::WIDTH];
        let (l, r) = self.sides(idx, 0, n, split, depth + 1);
        (parts[0], parts[1]) = (Some(l), Some(r));
        for len in 2..N::WIDTH {
            let mut widest = None;
            let mut area = f32::NEG_INFINITY;
            for (i, p) in parts[..len].iter().enumerate() {
                if let Some(p @ Part { split: Some(_), .. }) = p {
                    if p.bounds.half_area() > area {
                        area = p.bounds.half_area();
                        widest = Some(i);
                    }
                }
            }
            let Some(i) = widest else { break };
            let Some(Part { start, len: plen, depth, split: Some(s), .. }) = parts[i].take() else { break };
            let (l, r) = self.sides(idx, start, plen, s, depth + 1);
            (parts[i], parts[len]) = (Some(l), Some(r));
        }
        let me = nodes.len() as u32;
        nodes.push(N::EMPTY);
        let leaf = |p: &Part| leaf_ref(first + p.start as u32, p.len as u32);
        if n >= PARALLEL_MIN {
            use rayon::prelude::*;
            // Disjoint ranges for the inner children, in address order.
            let mut inner: Vec<(usize, Part)> = parts
                .iter()
                .enumerate()
                .filter_map(|(slot, p)| p.filter(|p| p.split.is_some()).map(|p| (slot, p)))
                .collect();
            inner.sort_by_key(|(_, p)| p.start);
            let mut rest = &mut idx[..];
            let mut at = 0;
            let mut jobs = Vec::with_capacity(inner.len());
            for (slot, p) in inner {
                let (_, tail) = rest.split_at_mut(p.start - at);
                let (mine, tail) = tail.split_at_mut(p.len);
                rest = tail;
                at = p.start + p.len;
                jobs.push((slot, p, mine));
            }
            let mut subs: Vec<(usize, Vec<N>)> = jobs
                .into_par_iter()
                .map(|(slot, p, mine)| {
                    let mut sub = Vec::new();
                    let s = p.split.unwrap_or_else(|| unreachable!("inner parts split"));
                    self.wide(mine, first + p.start as u32, p.depth, s, &mut sub);
                    (slot, sub)
                })
                .collect();
            subs.sort_by_key(|(slot, _)| *slot);
            let mut subs = subs.into_iter().peekable();
            for (slot, p) in parts.iter().enumerate() {
                let Some(p) = p else { break };
                let child = match subs.next_if(|(s, _)| *s == slot) {
                    Some((_, sub)) => {
                        let off = nodes.len() as u32;
                        nodes.extend(sub.into_iter().map(|mut node| {
                            for c in node.children_mut().iter_mut().filter(|c| **c & LEAF == 0) {
                                *c += off;
                            }
                            node
                        }));
                        off
                    }
                    None => leaf(p),
                };
                nodes[me as usize].set_child(slot, p.bounds, child);
            }
        } else {
            for (slot, p) in parts.iter().enumerate() {
                let Some(p) = p else { break };
                let child = match p.split {
                    None => leaf(p),
                    Some(s) => {
                        let range = &mut idx[p.start..p.start + p.len];
                        self.wide(range, first + p.start as u32, p.depth, s, nodes)
                    }
                };
                nodes[me as usize].set_child(slot, p.bounds, child);
            }
        }
        me
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    /// Every leaf's primitives (here, box i has centre (i, i, i)) inside the leaf's box, and
    /// every child box inside its node's box.
    fn count_leaves(nodes: &[Node4], n: u32, outer: Bx, seen: &mut Vec<u32>, order: &[u32]) {
        let node = &nodes[n as usize];
        for slot in 0..4 {
            let b = |row: usize| node.b[row][slot];
            let bx = Bx { lo: Vec3A::new(b(0), b(2), b(4)), hi: Vec3A::new(b(1), b(3), b(5)) };
            let c = node.child[slot];
            if c == LEAF {
                continue;
            }
            assert!(bx.lo.cmpge(outer.lo).all() && bx.hi.cmple(outer.hi).all());
            if c & LEAF == 0 {
                count_leaves(nodes, c, bx, seen, order);
            } else {
                let (first, count) = ((c & !LEAF) >> 4, c & 15);
                assert!(count as usize <= MAX_LEAF);
                for &p in &order[first as usize..(first + count) as usize] {
                    seen.push(p);
                    let c = Vec3A::splat(p as f32);
                    assert!(bx.lo.cmple(c).all() && bx.hi.cmpge(c).all());
                }
            }
        }
    }

    #[test]
    fn every_primitive_lands_in_one_leaf_inside_its_box() {
        let boxes: Vec<Aabb> = (0..10_000)
            .map(|i| {
                let c = Vec3::splat(i as f32);
                Aabb { min: c - 0.25, max: c + 0.25 }
            })
            .chain([Aabb::EMPTY])
            .collect();
        let (nodes, order) = build_wide::<Node4>(boxes.len(), |i| boxes[i]).unwrap();
        assert_eq!(order.len(), 10_000, "the empty box is left out");
        let mut seen = Vec::new();
        let all = Bx { lo: Vec3A::splat(f32::NEG_INFINITY), hi: Vec3A::splat(f32::INFINITY) };
        count_leaves(&nodes, 0, all, &mut seen, &order);
        seen.sort_unstable();
        assert_eq!(seen, (0..10_000).collect::<Vec<u32>>());
        assert!(build_wide::<Node4>(1, |_| Aabb::EMPTY).is_none());
    }

    /// The leaves' ranges of a tree, in primitive-order order.
    fn leaf_ranges<N: WideNode>(nodes: &[N]) -> Vec<(u32, u32)> {
        let mut out: Vec<(u32, u32)> = nodes
            .iter()
            .flat_map(|n| n.children().to_vec())
            .filter(|&c| c & LEAF != 0 && c & 15 > 0)
            .map(|c| ((c & !LEAF) >> 4, c & 15))
            .collect();
        out.sort_unstable();
        out
    }

    #[test]
    fn both_widths_have_the_same_leaves_in_the_same_order() {
        // Boxes scattered over a sphere shell and a slab (above PARALLEL_MIN, so the parallel
        // build is exercised): the 8-wide tree has fewer, fuller nodes over the same leaves.
        let boxes: Vec<Aabb> = (0..20_000u32)
            .map(|i| {
                let (a, b) = (i as f32 * 2.399_963, (i % 97) as f32 / 97.0);
                let c = if i % 3 == 0 {
                    Vec3::new(a.cos() * (1.0 - b * b).sqrt(), a.sin() * (1.0 - b * b).sqrt(), b) * 10.0
                } else {
                    Vec3::new((i % 211) as f32 * 0.1, 0.0, (i / 211) as f32 * 0.1)
                };
                Aabb { min: c - 0.05, max: c + 0.05 }
            })
            .collect();
        let (n4, o4) = build_wide::<Node4>(boxes.len(), |i| boxes[i]).unwrap();
        let (n8, o8) = build_wide::<super::super::node::Node8>(boxes.len(), |i| boxes[i]).unwrap();
        assert_eq!(o4, o8);
        assert_eq!(leaf_ranges(&n4), leaf_ranges(&n8));
        assert!(n8.len() * 3 < n4.len() * 2, "{} 8-wide nodes vs {} 4-wide", n8.len(), n4.len());
        use super::super::node::tree_depth;
        assert!(tree_depth(&n8) < tree_depth(&n4));
    }
}
