//! Still geometry flattened into one world-space triangle accelerator.
//!
//! A scene of a few small objects (a Cornell box: eight meshes of 2 to 12 triangles) spends
//! most of its traversal in the two-level structure itself: the top level's nodes, then per
//! candidate object a ray mapped into object space and a second, tiny BVH. Meshes that are
//! not instanced gain nothing from that indirection, so [`super::scene::TraceScene`] puts the
//! triangles of every object that is a mesh used by no other object, does not move and has no
//! bounding volume into ONE [`TriangleAccel`] over their world-space positions (transformed
//! once, at build), and keeps the rest (instanced meshes, whose point is to be stored once;
//! shapes; moving objects; objects under a bounding volume) on the object path.
//!
//! The flat structure's triangle ids are its own (the flattened objects' triangles one object
//! after the other); [`FlatGeometry::local`] maps a hit back to its object and the object's
//! own triangle, so hits carry the same object, primitive and material as before, and
//! [`object_space_hit`] recomputes a transformed object's hit on that triangle in object
//! space, so its t and barycentrics are the object path's too.

use super::accel::triangle::{PackedTri, RayTri};
use super::accel::{AccelKind, TriangleAccel, TriangleHit};
use crate::geometry::{Mesh, Ray};
use crate::math::{Mat4, Vec3};

/// One object to flatten: its index, its mesh and its world-from-object matrix (`None` for
/// the identity, whose positions are copied as they are).
pub(super) struct FlatPart<'a> {
    /// The object's index in the scene.
    pub object: u32,
    /// Its mesh.
    pub mesh: &'a Mesh,
    /// World from object space, unless the identity.
    pub world_from_object: Option<Mat4>,
}

/// The flattened objects' triangles in world space, in one accelerator.
pub(super) struct FlatGeometry {
    /// The accelerator over every flattened triangle (ids: positions in the flat order).
    pub accel: TriangleAccel,
    /// The flattened objects, in the order of their triangles.
    objects: Vec<u32>,
    /// The first flat triangle of each of `objects` (non-decreasing).
    starts: Vec<u32>,
}

impl FlatGeometry {
    /// The most triangles (and vertices) one flat structure holds: triangle ids are `u32`
    /// and `u32::MAX` marks an unused lane of a block.
    pub const MAX_TRIANGLES: usize = u32::MAX as usize - 1;

    /// Builds the accelerator of kind `kind` over the triangles of `parts`, whose triangle
    /// and vertex counts must each sum to at most [`FlatGeometry::MAX_TRIANGLES`]. An index
    /// out of its mesh's range gives a degenerate triangle (never hit), as in the object's
    /// own accelerator.
    pub fn build(kind: AccelKind, parts: &[FlatPart]) -> Self {
        use rayon::prelude::*;
        let vertices: usize = parts.iter().map(|p| p.mesh.positions.len()).sum();
        let triangles: usize = parts.iter().map(|p| p.mesh.indices.len()).sum();
        let mut positions: Vec<Vec3> = Vec::with_capacity(vertices);
        let mut indices: Vec<[u32; 3]> = Vec::with_capacity(triangles);
        let (mut objects, mut starts) = (Vec::with_capacity(parts.len()), Vec::with_capacity(parts.len()));
        for part in parts {
            let base = positions.len() as u32;
            let n = part.mesh.positions.len() as u32;
            objects.push(part.object);
            starts.push(indices.len() as u32);
            match &part.world_from_object {
                Some(m) => positions.par_extend(part.mesh.positions.par_iter().map(|p| m.transform_point3(*p))),
                None => positions.extend_from_slice(&part.mesh.positions),
            }
            indices.par_extend(
                part.mesh.indices.par_iter().map(|tri| tri.map(|k| if k < n { base + k } else { u32::MAX })),
            );
        }
        let accel = TriangleAccel::build(kind, &positions, &indices);
        FlatGeometry { accel, objects, starts }
    }

    /// The object of flat triangle `prim`, and the hit `h` on it with the object's own
    /// triangle index.
    #[inline]
    pub fn local(&self, h: TriangleHit) -> (u32, TriangleHit) {
        // The last object starting at or before the triangle (objects without triangles
        // share their start with the next one).
        let i = self.starts.partition_point(|&s| s <= h.prim) - 1;
        (self.objects[i], TriangleHit { prim: h.prim - self.starts[i], ..h })
    }

    /// Heap bytes: the accelerator and the maps back to the objects.
    pub fn memory_bytes(&self) -> usize {
        self.accel.memory_bytes() + (self.objects.capacity() + self.starts.capacity()) * std::mem::size_of::<u32>()
    }
}

/// The hit `th` of a flattened object on its triangle `th.prim` of `mesh`, found in world
/// space, as the object path finds it: the same triangle tested against `object_ray` (the ray
/// in the object's space), so t, the barycentrics and everything computed from them do not
/// depend on whether the object was flattened. Rounding apart the two tests agree; on the
/// rare ray that grazes an edge and misses in object space the world-space hit stands.
#[inline]
pub(super) fn object_space_hit(mesh: &Mesh, object_ray: &Ray, th: TriangleHit) -> TriangleHit {
    let tri = PackedTri::new(&mesh.positions, mesh.indices[th.prim as usize], th.prim);
    RayTri::new(object_ray).intersect(&tri, f32::NEG_INFINITY, f32::INFINITY).map_or(th, |h| TriangleHit {
        t: h.t,
        prim: th.prim,
        b1: h.b1,
        b2: h.b2,
    })
}
