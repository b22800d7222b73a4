//! Acceleration structures for ray casting: which primitives a ray may hit, nearest first.
//!
//! Three structures, chosen by the render setting `accel` ([`AccelKind`]):
//! - [`list`]: brute force, every primitive tested (the reference);
//! - [`grid`]: a uniform grid with 3D-DDA traversal and mailboxing;
//! - [`bvh`]: a binned-SAH bounding volume hierarchy ([`build`]), multi-threaded build,
//!   collapsed into a flat 4-wide tree ([`node`]) traversed nearest child first; triangle
//!   meshes get the same tree 8 wide ([`bvh::Bvh8`]), on 2 MiB pages where the system has them
//!   ([`pages`]).
//!
//! Two front ends share them:
//! - [`Accel`]: any set of primitives known by their boxes; the caller supplies the
//!   primitive test as a closure (analytic shapes, instances: the top level);
//! - [`TriangleAccel`] ([`triangle_accel`]): triangle meshes with the watertight
//!   ray–triangle test of [`triangle`] built in, the triangles copied into the structure's
//!   leaf order, four to a block ([`triangle::Tri4`]) that one 4-wide test checks at once
//!   (the fast path, and the bottom level of instancing). Coherent rays with one origin go
//!   faster as frustum packets ([`packet`]): [`TriangleAccel::intersect_image_into`] traces
//!   an image's primary rays in 4×4-pixel tiles (about twice the ray-by-ray throughput on
//!   the benchmark), and [`TriangleAccel::intersect_packets_into`] runs of 16 consecutive
//!   rays; both give the ray-by-ray results. Incoherent rays (diffuse bounces, ambient
//!   occlusion) go faster traced in the order of [`TriangleAccel::coherent_order`] (sorted by
//!   where they leave the structure's box): consecutive rays then share nodes and triangles
//!   in the caches.
//!
//! Every query takes a [`TraversalStats`] that it increments (nodes or cells visited,
//! primitives tested) for the traversal-cost visualisation and the statistics.

pub mod build;
pub mod bvh;
pub mod grid;
pub mod list;
pub mod node;
pub mod packet;
mod pages;
pub mod triangle;
mod triangle_accel;

use crate::geometry::{Aabb, Ray};
use bvh::Bvh;
use grid::Grid;
use list::List;
pub use triangle_accel::TriangleAccel;

crate::names::named_enum! {
    /// Which structure (the render setting `accel`).
    #[derive(Default)]
    pub enum AccelKind: "acceleration structure" {
        /// Brute force: every primitive tested.
        List = "list",
        /// Uniform grid with 3D-DDA traversal.
        Grid = "grid",
        /// Bounding volume hierarchy (binned SAH; 8-wide over triangles, 4-wide otherwise).
        #[default]
        Bvh = "bvh",
    }
}

/// Counters for the traversal-cost visualisation and the statistics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TraversalStats {
    /// BVH nodes (or grid cells) visited.
    pub nodes_visited: u64,
    /// Primitive intersection tests run.
    pub prims_tested: u64,
}

impl std::ops::AddAssign for TraversalStats {
    fn add_assign(&mut self, o: Self) {
        self.nodes_visited += o.nodes_visited;
        self.prims_tested += o.prims_tested;
    }
}

/// A closest hit on a triangle mesh: t, triangle index, barycentrics of vertices 1 and 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    /// Ray parameter of the hit.
    pub t: f32,
    /// Index of the triangle in the mesh.
    pub prim: u32,
    /// Barycentric weight of vertex 1.
    pub b1: f32,
    /// Barycentric weight of vertex 2.
    pub b2: f32,
}

#[derive(Clone, Debug)]
enum Imp {
    List(List),
    Grid(Grid),
    Bvh(Bvh),
}

impl Imp {
    fn build(kind: AccelKind, bounds: &[Aabb]) -> Self {
        match kind {
            AccelKind::List => Imp::List(List::new(bounds.len())),
            AccelKind::Grid => Imp::Grid(Grid::build(bounds)),
            AccelKind::Bvh => Imp::Bvh(Bvh::build(bounds)),
        }
    }

    fn memory_bytes(&self) -> usize {
        match self {
            Imp::List(_) => 0,
            Imp::Grid(g) => g.memory_bytes(),
            Imp::Bvh(b) => b.memory_bytes(),
        }
    }
}

/// Any set of primitives known by their bounds; the caller supplies the primitive test.
#[derive(Clone, Debug)]
pub struct Accel {
    imp: Imp,
}

impl Accel {
    /// Builds the structure over primitives `0 .. bounds.len()` with the given boxes
    /// (primitives with empty or non-finite boxes are never reported by grid and BVH).
    pub fn build(kind: AccelKind, bounds: &[Aabb]) -> Accel {
        Accel { imp: Imp::build(kind, bounds) }
    }

    /// The structure's kind.
    pub fn kind(&self) -> AccelKind {
        match self.imp {
            Imp::List(_) => AccelKind::List,
            Imp::Grid(_) => AccelKind::Grid,
            Imp::Bvh(_) => AccelKind::Bvh,
        }
    }

    /// Closest hit in (tmin, tmax): calls `hit(prim, t_max_so_far) -> Option<f32>` for
    /// candidates (it returns the primitive's hit distance if < t_max_so_far); returns (prim, t).
    /// Distances outside (tmin, t_max_so_far) that `hit` returns are ignored.
    pub fn intersect(
        &self,
        ray: &Ray,
        tmin: f32,
        tmax: f32,
        stats: &mut TraversalStats,
        mut hit: impl FnMut(u32, f32) -> Option<f32>,
    ) -> Option<(u32, f32)> {
        match &self.imp {
            Imp::List(l) => l.intersect(tmin, tmax, stats, hit),
            Imp::Grid(g) => g.intersect(ray, tmin, tmax, stats, hit),
            Imp::Bvh(b) => {
                let mut best = None;
                let order = b.order();
                let mut tested = 0u64;
                b.closest(ray, tmin, tmax, stats, |first, count, t_far| {
                    tested += count as u64;
                    for &prim in &order[first as usize..(first + count) as usize] {
                        if let Some(t) = hit(prim, *t_far) {
                            if t > tmin && t < *t_far {
                                *t_far = t;
                                best = Some((prim, t));
                            }
                        }
                    }
                });
                stats.prims_tested += tested;
                best
            }
        }
    }

    /// Any hit in (tmin, tmax), with early exit: `hit(prim, tmax)` tells whether primitive
    /// `prim` is hit in (tmin, tmax).
    pub fn occluded(
        &self,
        ray: &Ray,
        tmin: f32,
        tmax: f32,
        stats: &mut TraversalStats,
        mut hit: impl FnMut(u32, f32) -> bool,
    ) -> bool {
        match &self.imp {
            Imp::List(l) => l.occluded(stats, |p| hit(p, tmax)),
            Imp::Grid(g) => g.occluded(ray, tmin, tmax, stats, |p| hit(p, tmax)),
            Imp::Bvh(b) => {
                let order = b.order();
                let mut tested = 0u64;
                let found = b.any(ray, tmin, tmax, stats, |first, count| {
                    for &prim in &order[first as usize..(first + count) as usize] {
                        tested += 1;
                        if hit(prim, tmax) {
                            return true;
                        }
                    }
                    false
                });
                stats.prims_tested += tested;
                found
            }
        }
    }

    /// Closest-hit traversal for a packet of rays `rays[idx[k]]` with one origin, within
    /// their `spans` (the BVH only): `hit(prim, lanes, tfar)` is called for the candidates,
    /// with the bit mask of the packet positions whose rays may hit `prim`, and lowers
    /// `tfar[k]` to any closer hit it finds for ray k. False (nothing called) when the
    /// structure is not a BVH or the rays cannot form a packet: trace them one by one.
    pub(crate) fn packet_closest(
        &self,
        rays: &[Ray],
        idx: &[usize],
        spans: &packet::Spans,
        stats: &mut TraversalStats,
        mut hit: impl FnMut(u32, u32, &mut [f32; packet::SIZE]),
    ) -> bool {
        let Imp::Bvh(b) = &self.imp else { return false };
        let order = b.order();
        let mut tested = 0;
        let ok = packet::closest_leaves(b, rays, idx, spans, stats, |first, count, lanes, tfar| {
            for &prim in &order[first as usize..(first + count) as usize] {
                tested += 1;
                hit(prim, lanes, tfar);
            }
        });
        stats.prims_tested += tested;
        ok
    }

    /// Heap bytes of the structure.
    pub fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>() + self.imp.memory_bytes()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kind_names_round_trip() {
        for k in AccelKind::ALL {
            assert_eq!(k.name().parse::<AccelKind>().unwrap(), k);
        }
        assert!("octree".parse::<AccelKind>().unwrap_err().to_string().contains("accel"));
        assert_eq!(AccelKind::default(), AccelKind::Bvh);
    }
}
