//! [`TriangleAccel`]: the acceleration structures of [`super`] over a triangle mesh, with the
//! watertight ray–triangle test of [`super::triangle`] built in (the fast path, and the bottom
//! level of instancing).
//!
//! List and grid keep the triangles in mesh order; the BVH copies them into its leaf order,
//! four to a block ([`Tri4`]) that one 4-wide test checks at once. Besides ray-by-ray
//! queries, coherent rays with one origin are traced as frustum packets ([`super::packet`]):
//! in runs of consecutive rays ([`TriangleAccel::intersect_packets_into`]) or in square
//! tiles of an image ([`TriangleAccel::intersect_image_into`]), with the ray-by-ray results.

use super::bvh::Bvh8;
use super::grid::Grid;
use super::list::List;
use super::packet;
use super::triangle::{PackedTri, RayTri, Tri4};
use super::{AccelKind, TraversalStats, TriangleHit};
use crate::geometry::{Aabb, Ray};
use crate::math::Vec3;

/// The fast path for triangle meshes (the bottom level of instancing).
#[derive(Clone, Debug)]
pub struct TriangleAccel {
    /// The triangles in mesh order, for list and grid.
    tris: Vec<PackedTri>,
    /// The BVH's triangles in leaf order, four to a block; BVH leaves index blocks.
    blocks: Vec<Tri4>,
    imp: Imp,
}

/// The structure: list and grid over `tris`, or the 8-wide BVH over `blocks` (its leaves
/// index blocks).
#[derive(Clone, Debug)]
enum Imp {
    List(List),
    Grid(Grid),
    Bvh(Bvh8),
}

impl TriangleAccel {
    /// Builds the structure over the triangles `indices` of `positions`. Triangles with an
    /// index out of range become degenerate (never hit).
    pub fn build(kind: AccelKind, positions: &[Vec3], indices: &[[u32; 3]]) -> TriangleAccel {
        use rayon::prelude::*;
        let tri = |i: usize| PackedTri::new(positions, indices[i], i as u32);
        let bound = |t: &PackedTri| Aabb::from_points(&[Vec3::from(t.p0), Vec3::from(t.p1), Vec3::from(t.p2)]);
        if kind != AccelKind::Bvh {
            let tris: Vec<PackedTri> = (0..indices.len()).into_par_iter().map(tri).collect();
            let bounds: Vec<Aabb> = tris.par_iter().map(bound).collect();
            let imp = match kind {
                AccelKind::List => Imp::List(List::new(bounds.len())),
                _ => Imp::Grid(Grid::build(&bounds)),
            };
            return TriangleAccel { imp, tris, blocks: Vec::new() };
        }
        // The BVH reads the triangles straight from the mesh, and copies them into its leaf
        // order four to a block: each leaf's blocks are listed in node order, then filled in
        // parallel.
        let mut b = Bvh8::build_with(indices.len(), |i| bound(&tri(i)));
        let mut src: Vec<(u32, u32)> = Vec::with_capacity(indices.len() / 3);
        b.remap_leaves(|first, count| {
            let start = src.len() as u32;
            for f in (first..first + count).step_by(4) {
                src.push((f, (first + count - f).min(4)));
            }
            (start, src.len() as u32 - start)
        });
        let order = b.order();
        let blocks: Vec<Tri4> = src
            .par_iter()
            .map(|&(f, n)| {
                let get = |k: u32| tri(order[(f + k.min(n - 1)) as usize] as usize);
                Tri4::new(&[get(0), get(1), get(2), get(3)][..n as usize])
            })
            .collect();
        b.forget_order();
        let blocks = super::pages::on_huge_pages(blocks);
        b.nodes = super::pages::on_huge_pages(std::mem::take(&mut b.nodes));
        TriangleAccel { tris: Vec::new(), blocks, imp: Imp::Bvh(b) }
    }

    /// The structure's kind.
    pub fn kind(&self) -> AccelKind {
        match self.imp {
            Imp::List(_) => AccelKind::List,
            Imp::Grid(_) => AccelKind::Grid,
            Imp::Bvh(_) => AccelKind::Bvh,
        }
    }

    /// The number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.tris.len() + self.blocks.iter().map(|b| b.valid().count_ones() as usize).sum::<usize>()
    }

    /// The closest hit in (tmin, tmax).
    #[inline]
    pub fn intersect(&self, ray: &Ray, tmin: f32, tmax: f32, stats: &mut TraversalStats) -> Option<TriangleHit> {
        let rt = RayTri::new(ray);
        let tris = &self.tris;
        match &self.imp {
            Imp::List(l) => {
                let mut best = None;
                let mut t_far = tmax;
                stats.prims_tested += l.len() as u64;
                for t in tris {
                    if let Some(h) = rt.intersect(t, tmin, t_far) {
                        t_far = h.t;
                        best = Some(TriangleHit { t: h.t, prim: t.prim, b1: h.b1, b2: h.b2 });
                    }
                }
                best
            }
            Imp::Grid(g) => {
                let mut best = None;
                g.intersect(ray, tmin, tmax, stats, |p, t_far| {
                    let tri = &tris[p as usize];
                    let h = rt.intersect(tri, tmin, t_far)?;
                    best = Some(TriangleHit { t: h.t, prim: tri.prim, b1: h.b1, b2: h.b2 });
                    Some(h.t)
                })?;
                best
            }
            Imp::Bvh(b) => {
                let mut best = None;
                let mut tested = 0u64;
                let blocks = &self.blocks;
                b.closest(ray, tmin, tmax, stats, |first, count, t_far| {
                    for block in &blocks[first as usize..(first + count) as usize] {
                        tested += block.valid().count_ones() as u64;
                        if let Some((l, h)) = rt.intersect4(block, tmin, *t_far) {
                            *t_far = h.t;
                            best = Some((block.prim[l], h));
                        }
                    }
                });
                stats.prims_tested += tested;
                best.map(|(prim, h)| TriangleHit { t: h.t, prim, b1: h.b1, b2: h.b2 })
            }
        }
    }

    /// True when any triangle is hit in (tmin, tmax).
    #[inline]
    pub fn occluded(&self, ray: &Ray, tmin: f32, tmax: f32, stats: &mut TraversalStats) -> bool {
        let rt = RayTri::new(ray);
        let tris = &self.tris;
        match &self.imp {
            Imp::List(l) => l.occluded(stats, |p| rt.intersect(&tris[p as usize], tmin, tmax).is_some()),
            Imp::Grid(g) => {
                g.occluded(ray, tmin, tmax, stats, |p| rt.intersect(&tris[p as usize], tmin, tmax).is_some())
            }
            Imp::Bvh(b) => {
                let mut tested = 0u64;
                let blocks = &self.blocks;
                let found = b.any(ray, tmin, tmax, stats, |first, count| {
                    for block in &blocks[first as usize..(first + count) as usize] {
                        tested += block.valid().count_ones() as u64;
                        if rt.intersect4(block, tmin, tmax).is_some() {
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

    /// Closest hits of many rays, ray by ray (one thread; split the slice across threads for
    /// more).
    pub fn intersect_many(
        &self,
        rays: &[Ray],
        tmin: f32,
        tmax: f32,
        stats: &mut TraversalStats,
    ) -> Vec<Option<TriangleHit>> {
        let mut out = vec![None; rays.len()];
        self.intersect_into(rays, tmin, tmax, &mut out, stats);
        out
    }

    /// [`TriangleAccel::intersect_many`] into `out` (one result per ray; extra slots are left
    /// alone).
    pub fn intersect_into(
        &self,
        rays: &[Ray],
        tmin: f32,
        tmax: f32,
        out: &mut [Option<TriangleHit>],
        stats: &mut TraversalStats,
    ) {
        for (ray, slot) in rays.iter().zip(out.iter_mut()) {
            *slot = self.intersect(ray, tmin, tmax, stats);
        }
    }

    /// Any-hit answers of many rays into `out`, ray by ray.
    pub fn occluded_into(&self, rays: &[Ray], tmin: f32, tmax: f32, out: &mut [bool], stats: &mut TraversalStats) {
        for (ray, slot) in rays.iter().zip(out.iter_mut()) {
            *slot = self.occluded(ray, tmin, tmax, stats);
        }
    }

    /// As [`TriangleAccel::intersect_into`], but with the BVH consecutive rays go through it
    /// [`packet::SIZE`] at a time as a frustum packet (`packet`): for coherent rays with one
    /// origin, such as the primary rays of neighbouring pixels in a row. Packets whose rays do
    /// not share an origin and direction signs are traced ray by ray. The results are the
    /// same as ray by ray, up to the choice between triangles hit at exactly the same t.
    pub fn intersect_packets_into(
        &self,
        rays: &[Ray],
        tmin: f32,
        tmax: f32,
        out: &mut [Option<TriangleHit>],
        stats: &mut TraversalStats,
    ) {
        self.closest_grouped(rays, packet::Grouping::Runs, (tmin, tmax), out, stats);
    }

    /// As [`TriangleAccel::occluded_into`], in frustum packets with the BVH (see
    /// [`TriangleAccel::intersect_packets_into`]).
    pub fn occluded_packets_into(
        &self,
        rays: &[Ray],
        tmin: f32,
        tmax: f32,
        out: &mut [bool],
        stats: &mut TraversalStats,
    ) {
        self.occluded_grouped(rays, packet::Grouping::Runs, (tmin, tmax), out, stats);
    }

    /// Closest hits of an image's rays, row-major in rows of `width` (the last row may be
    /// short), traced as frustum packets of [`packet::TILE`]×[`packet::TILE`] pixels: a square
    /// tile is a tighter frustum than a run of one row. Results as
    /// [`TriangleAccel::intersect_packets_into`].
    pub fn intersect_image_into(
        &self,
        rays: &[Ray],
        width: usize,
        tmin: f32,
        tmax: f32,
        out: &mut [Option<TriangleHit>],
        stats: &mut TraversalStats,
    ) {
        self.closest_grouped(rays, packet::Grouping::Tiles { width }, (tmin, tmax), out, stats);
    }

    /// Any-hit answers of an image's rays in square tiles, as
    /// [`TriangleAccel::intersect_image_into`].
    pub fn occluded_image_into(
        &self,
        rays: &[Ray],
        width: usize,
        tmin: f32,
        tmax: f32,
        out: &mut [bool],
        stats: &mut TraversalStats,
    ) {
        self.occluded_grouped(rays, packet::Grouping::Tiles { width }, (tmin, tmax), out, stats);
    }

    /// Closest hits in packets grouped as `grouping` (see [`TriangleAccel::grouped`]).
    fn closest_grouped(
        &self,
        rays: &[Ray],
        grouping: packet::Grouping,
        (tmin, tmax): (f32, f32),
        out: &mut [Option<TriangleHit>],
        stats: &mut TraversalStats,
    ) {
        self.grouped(
            rays,
            grouping,
            out,
            stats,
            packet::closest,
            |r, s| self.intersect(r, tmin, tmax, s),
            (tmin, tmax),
        );
    }

    /// Any-hit answers in packets grouped as `grouping` (see [`TriangleAccel::grouped`]).
    fn occluded_grouped(
        &self,
        rays: &[Ray],
        grouping: packet::Grouping,
        (tmin, tmax): (f32, f32),
        out: &mut [bool],
        stats: &mut TraversalStats,
    ) {
        self.grouped(
            rays,
            grouping,
            out,
            stats,
            packet::occluded,
            |r, s| self.occluded(r, tmin, tmax, s),
            (tmin, tmax),
        );
    }

    /// One query over `rays` in packets grouped as `grouping`, all within (tmin, tmax):
    /// `packet` for each group with the BVH, `single` ray by ray without one and for the
    /// groups that cannot be frusta.
    #[allow(clippy::too_many_arguments)] // a private helper: two queries' parts
    fn grouped<T>(
        &self,
        rays: &[Ray],
        grouping: packet::Grouping,
        out: &mut [T],
        stats: &mut TraversalStats,
        packet: impl Fn(packet::Target, &[Ray], &[usize], &packet::Spans, &mut [T], &mut TraversalStats) -> bool,
        single: impl Fn(&Ray, &mut TraversalStats) -> T,
        (tmin, tmax): (f32, f32),
    ) {
        let n = rays.len().min(out.len());
        let Imp::Bvh(bvh) = &self.imp else {
            for (r, o) in rays[..n].iter().zip(out.iter_mut()) {
                *o = single(r, stats);
            }
            return;
        };
        let target = packet::Target { bvh, blocks: &self.blocks };
        let spans = packet::Spans::uniform(tmin, tmax);
        packet::for_each_group(n, grouping, |idx| {
            if !packet(target, rays, idx, &spans, out, stats) {
                for &i in idx {
                    out[i] = single(&rays[i], stats);
                }
            }
        });
    }

    /// Closest hits of the rays `rays[idx[k]]` (at most [`packet::SIZE`], within their
    /// `spans`) into `out[idx[k]]`: one frustum packet with the BVH when they share an origin
    /// and direction signs, ray by ray otherwise.
    pub(crate) fn closest_of_packet(
        &self,
        rays: &[Ray],
        idx: &[usize],
        spans: &packet::Spans,
        out: &mut [Option<TriangleHit>],
        stats: &mut TraversalStats,
    ) {
        if self.packet_closest(rays, idx, spans, out, stats) {
            return;
        }
        for (k, &i) in idx.iter().enumerate() {
            out[i] = self.intersect(&rays[i], spans.tmin[k], spans.tmax[k], stats);
        }
    }

    /// Closest hits of the rays `rays[idx[k]]` (at most [`packet::SIZE`], within their
    /// `spans`) into `out[idx[k]]` as one frustum packet; false (`out` and `stats` untouched)
    /// when the structure is not a BVH or the rays do not share an origin and direction signs.
    pub(crate) fn packet_closest(
        &self,
        rays: &[Ray],
        idx: &[usize],
        spans: &packet::Spans,
        out: &mut [Option<TriangleHit>],
        stats: &mut TraversalStats,
    ) -> bool {
        let Imp::Bvh(bvh) = &self.imp else { return false };
        packet::closest(packet::Target { bvh, blocks: &self.blocks }, rays, idx, spans, out, stats)
    }

    /// The BVH's surface-area cost (see `Bvh8::sah_cost`), a leaf's 4-wide blocks costing
    /// `TRI4_COST` (2) each; `None` for list and grid. For comparing builds.
    pub fn sah_cost(&self) -> Option<f32> {
        let Imp::Bvh(b) = &self.imp else { return None };
        Some(b.sah_cost(|blocks| blocks as f32 * super::build::TRI4_COST))
    }

    /// An order of `rays` that traces incoherent rays (diffuse bounces, ambient occlusion)
    /// with better memory locality: the indices `0 .. rays.len()` sorted by the Morton code
    /// (10 bits per axis) of each ray's exit point from the box around the structure (a
    /// stand-in for where it ends), so that consecutive rays tend to visit the same nodes and
    /// triangles. Tracing in this order gives the same results; the caller scatters them back.
    /// Rays that miss the box get the code of their origin. `parallel` sorts with rayon.
    pub fn coherent_order(&self, rays: &[Ray], parallel: bool) -> Vec<u32> {
        use rayon::prelude::*;
        let bounds = match &self.imp {
            Imp::Bvh(b) => b.bounds(),
            _ => None,
        };
        let Some(bounds) = bounds.or_else(|| {
            let pts: Vec<Vec3> = self.tris.iter().flat_map(|t| [t.p0, t.p1, t.p2]).map(Vec3::from).collect();
            let b = Aabb::from_points(&pts);
            (!b.is_empty()).then_some(b)
        }) else {
            return (0..rays.len() as u32).collect();
        };
        let scale = (bounds.max - bounds.min).max(Vec3::splat(f32::MIN_POSITIVE)).recip() * 1023.0;
        let key = |(i, r): (usize, &Ray)| {
            // The far slab distance: where the ray leaves the box (origins inside it here).
            let inv = r.dir.recip();
            let t1 = (bounds.min - r.origin) * inv;
            let t2 = (bounds.max - r.origin) * inv;
            let t_exit = t1.max(t2).min_element();
            let p = if t_exit.is_finite() && t_exit > 0.0 { r.origin + r.dir * t_exit } else { r.origin };
            let q = ((p - bounds.min) * scale).clamp(Vec3::ZERO, Vec3::splat(1023.0));
            let m = morton3(q.x as u32) | morton3(q.y as u32) << 1 | morton3(q.z as u32) << 2;
            (m as u64) << 32 | i as u64
        };
        let mut keys: Vec<u64> = if parallel {
            rays.par_iter().enumerate().map(key).collect()
        } else {
            rays.iter().enumerate().map(key).collect()
        };
        if parallel {
            keys.par_sort_unstable();
        } else {
            keys.sort_unstable();
        }
        keys.into_iter().map(|k| k as u32).collect()
    }

    /// Heap bytes of the structure, the triangle copies included.
    pub fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>()
            + self.tris.capacity() * std::mem::size_of::<PackedTri>()
            + self.blocks.capacity() * std::mem::size_of::<Tri4>()
            + match &self.imp {
                Imp::List(_) => 0,
                Imp::Grid(g) => g.memory_bytes(),
                Imp::Bvh(b) => b.memory_bytes(),
            }
    }
}

/// The bits of a 10-bit `v` spread to every third bit (a Morton code's axis).
fn morton3(v: u32) -> u32 {
    let mut x = v & 0x3ff;
    x = (x | x << 16) & 0x0300_00ff;
    x = (x | x << 8) & 0x0300_f00f;
    x = (x | x << 4) & 0x030c_30c3;
    (x | x << 2) & 0x0924_9249
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quad_is_hit_by_every_kind() {
        let pos = [
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ];
        let idx = [[0, 1, 2], [0, 2, 3]];
        for k in AccelKind::ALL {
            let a = TriangleAccel::build(k, &pos, &idx);
            let mut s = TraversalStats::default();
            let h = a.intersect(&Ray::new(Vec3::new(0.5, -0.5, 2.0), Vec3::NEG_Z), 0.0, f32::INFINITY, &mut s).unwrap();
            assert_eq!((h.prim, h.t), (0, 2.0), "{k}");
            let h = a.intersect(&Ray::new(Vec3::new(-0.5, 0.5, 2.0), Vec3::NEG_Z), 0.0, f32::INFINITY, &mut s).unwrap();
            assert_eq!(h.prim, 1, "{k}");
            assert!(a.occluded(&Ray::new(Vec3::new(0.0, 0.1, -3.0), Vec3::Z), 0.0, 10.0, &mut s), "{k}");
            assert!(!a.occluded(&Ray::new(Vec3::new(0.0, 0.1, -3.0), Vec3::Z), 0.0, 2.9, &mut s), "{k}");
            assert!(a.intersect(&Ray::new(Vec3::new(1.5, 0.0, 2.0), Vec3::NEG_Z), 0.0, 10.0, &mut s).is_none(), "{k}");
            assert!(s.prims_tested > 0, "{k}");
        }
    }

    #[test]
    fn coherent_order_is_a_permutation() {
        let pos = [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.5)];
        let rays: Vec<Ray> = (0..100)
            .map(|i| {
                let a = i as f32 * 0.7;
                Ray::new(Vec3::ZERO, Vec3::new(a.cos(), a.sin(), 0.3 - i as f32 * 0.01).normalize())
            })
            .collect();
        assert_eq!(morton3(0x3ff), 0x0924_9249);
        for k in AccelKind::ALL {
            let a = TriangleAccel::build(k, &pos, &[[0, 1, 2]]);
            for parallel in [false, true] {
                let mut o = a.coherent_order(&rays, parallel);
                o.sort_unstable();
                assert_eq!(o, (0..100).collect::<Vec<u32>>(), "{k}");
            }
        }
    }
}
