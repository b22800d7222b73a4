//! The trace-side scene: what the ray tracer intersects.
//!
//! - Objects that are meshes used by no other object, still and without a bounding volume
//!   are flattened ([`super::flat`]): their triangles, in world space, share ONE
//!   [`TriangleAccel`], traversed before the top level.
//! - Every other mesh used by an object gets ONE [`TriangleAccel`] in object space, shared by
//!   all objects (instances) that use it; an instance is intersected by mapping the ray into
//!   its object space (the direction is not renormalized, so t stays the world ray's
//!   parameter).
//! - Every analytic shape uses its routine from [`crate::trace::intersect`].
//! - A top-level [`Accel`] (of the kind of the `accel` setting) over the other objects' world
//!   bounds finds candidate objects: a BVH of BVHs for instanced meshes. Infinite planes
//!   have no bounds and are tested for every ray.
//! - Optionally (setting `bounding_volume`), each object gets a bounding volume
//!   ([`crate::trace::bounds`]) tested before the object's own intersection; the statistics
//!   count how many object tests it saved.
//! - A moving object (one with [`crate::scene::Object::motion`] keys that differ) is
//!   intersected by mapping each ray into its object space by the transform interpolated at
//!   the ray's time; its top-level bounds hold its whole motion ([`Motion::bounds`]: every
//!   key time, so any shutter), and it has no bounding volume. In a frustum packet its rays
//!   (whose times differ) are intersected one by one. Still objects are traced as before.

use super::accel::packet::{Spans, SIZE as PACKET};
use super::accel::{Accel, AccelKind, TraversalStats, TriangleAccel, TriangleHit};
use super::bounds::{BoundingVolume, BoundingVolumeKind};
use super::flat::{object_space_hit, FlatGeometry, FlatPart};
use super::hit::Hit;
use super::intersect::{intersect_shape, is_bounded, SurfaceHit};
use crate::geometry::{Aabb, Mesh, Ray, Shape};
use crate::math::{Mat2, Mat3, Mat4, Motion, Vec2, Vec3};
use crate::scene::{Geometry, Scene};
use std::borrow::Cow;
use std::f32::consts::PI;
use std::sync::Arc;

/// Counters of one render (or one ray), summed over threads.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TraceStats {
    /// Accelerator work: nodes (cells) visited and primitives tested, both levels.
    pub traversal: TraversalStats,
    /// Bounding-volume tests run.
    pub volume_tests: u64,
    /// Object tests the bounding volumes saved (the volume was missed).
    pub volume_rejects: u64,
    /// Object intersection tests run (instances and shapes; flattened meshes are traversed
    /// as triangles of one structure, their work counted in `traversal` only).
    pub object_tests: u64,
}

impl std::ops::AddAssign for TraceStats {
    fn add_assign(&mut self, o: Self) {
        self.traversal += o.traversal;
        self.volume_tests += o.volume_tests;
        self.volume_rejects += o.volume_rejects;
        self.object_tests += o.object_tests;
    }
}

impl TraceStats {
    /// Node visits plus primitive tests: the traversal cost.
    pub fn cost(&self) -> u64 {
        self.traversal.nodes_visited + self.traversal.prims_tested
    }
}

/// A mesh as the ray tracer needs it.
struct TraceMesh {
    /// Its object-space accelerator; `None` when its one object is flattened.
    accel: Option<TriangleAccel>,
    /// Vertex normals to read instead of the mesh's: computed ones (object space) when it
    /// has none; for the mesh of a flattened object (which no other object uses) its normals,
    /// given or computed, carried to world space and normalized once at build as a hit
    /// carries them (12 bytes a vertex, for three matrix products and square roots a hit).
    normals: Option<Vec<Vec3>>,
    /// Whether `normals` are in world space.
    normals_in_world: bool,
}

enum ObjectGeometry {
    Mesh(u32),
    Shape(Shape),
}

struct TraceObject {
    geometry: ObjectGeometry,
    world_from_object: Mat4,
    object_from_world: Mat4,
    normal_matrix: Mat3,
    identity: bool,
    volume: Option<BoundingVolume>,
    scale: f32,
    material: u32,
    /// The keyframes of a moving object (`world_from_object` etc. are then unused).
    motion: Option<Motion>,
    /// Whether its triangles are in the flat structure (not in the top level).
    flat: bool,
}

/// The nearest hit before the details are computed.
#[derive(Clone, Copy)]
enum LocalHit {
    Triangle(TriangleHit),
    Shape(SurfaceHit),
}

impl LocalHit {
    fn t(&self) -> f32 {
        match self {
            LocalHit::Triangle(h) => h.t,
            LocalHit::Shape(h) => h.t,
        }
    }
}

/// The ray tracer's view of a [`Scene`]: owns (a share of) the scene and every acceleration
/// structure, so it can be kept and reused across renders and cameras.
pub struct TraceScene {
    scene: Arc<Scene>,
    meshes: Vec<Option<TraceMesh>>,
    objects: Vec<TraceObject>,
    /// The flattened objects' triangles, when there are any.
    flat: Option<FlatGeometry>,
    top: Accel,
    /// Top-level primitive → object index.
    top_objects: Vec<u32>,
    unbounded: Vec<u32>,
    accel: AccelKind,
    volume_kind: BoundingVolumeKind,
}

/// Points whose convex hull contains the shape (object space), or none for the plane.
fn shape_hull_points(shape: &Shape) -> Vec<Vec3> {
    match *shape {
        Shape::Sphere { center, .. } => {
            // The tessellation's vertices pushed out so its faces clear the sphere: every
            // face spans less than π/16 of arc, so the faces stay at distance ≥ R cos(π/16).
            let grow = 1.0 / (PI / 16.0).cos();
            shape.tessellate().positions.iter().map(|p| center + (*p - center) * grow).collect()
        }
        Shape::Disk { center, .. } => {
            // The inscribed 64-gon's circumscribed twin: vertices at r / cos(π/64).
            let grow = 1.0 / (PI / crate::geometry::shape::TESSELLATION_SEGMENTS as f32).cos();
            shape.tessellate().positions.iter().map(|p| center + (*p - center) * grow).collect()
        }
        Shape::Quad { corner, edge_u, edge_v } => {
            vec![corner, corner + edge_u, corner + edge_u + edge_v, corner + edge_v]
        }
        Shape::Cuboid { min, max } => (0..8)
            .map(|i| {
                Vec3::new(
                    if i & 1 == 0 { min.x } else { max.x },
                    if i & 2 == 0 { min.y } else { max.y },
                    if i & 4 == 0 { min.z } else { max.z },
                )
            })
            .collect(),
        Shape::Plane { .. } => Vec::new(),
    }
}

impl TraceScene {
    /// Builds the flat structure, the meshes' accelerators (in parallel), the objects'
    /// bounding volumes and the top-level accelerator. The scene must be valid
    /// ([`Scene::validate`]).
    pub fn build(scene: Arc<Scene>, accel: AccelKind, volume_kind: BoundingVolumeKind) -> Self {
        Self::build_with(scene, accel, volume_kind, true)
    }

    /// [`TraceScene::build`], with `flatten` false keeping every object on the object path
    /// (instanced, as if every mesh were shared): the reference the flat structure is tested
    /// against, and the same hits up to rounding.
    pub fn build_with(scene: Arc<Scene>, accel: AccelKind, volume_kind: BoundingVolumeKind, flatten: bool) -> Self {
        use rayon::prelude::*;
        let mut users = vec![0u32; scene.meshes.len()];
        for o in &scene.objects {
            if let Geometry::Mesh(id) = o.geometry {
                users[id as usize] += 1;
            }
        }
        let built: Vec<(TraceObject, Option<Aabb>)> = scene
            .objects
            .par_iter()
            .map(|o| {
                let motion = o.motion.clone().filter(Motion::moves);
                let m = o.world_from_object_at(f32::NEG_INFINITY).matrix();
                let (geometry, bounded) = match &o.geometry {
                    Geometry::Mesh(id) => (ObjectGeometry::Mesh(*id), true),
                    Geometry::Shape(s) => (ObjectGeometry::Shape(*s), is_bounded(s)),
                };
                let (bounds, volume) = if !bounded {
                    (None, None)
                } else {
                    let local_points: Cow<[Vec3]> = match &o.geometry {
                        Geometry::Mesh(id) => Cow::Borrowed(&scene.meshes[*id as usize].positions),
                        Geometry::Shape(s) => Cow::Owned(shape_hull_points(s)),
                    };
                    if let Some(motion) = &motion {
                        (Some(motion.bounds(&local_points)), None)
                    } else if volume_kind == BoundingVolumeKind::None {
                        let b = Aabb::from_points(local_points.iter()).transformed(&o.world_from_object);
                        (Some(b), None)
                    } else {
                        let world: Vec<Vec3> = local_points.iter().map(|p| m.transform_point3(*p)).collect();
                        (Some(Aabb::from_points(&world)), BoundingVolume::build(volume_kind, &world))
                    }
                };
                let scale = match (&bounds, &o.geometry) {
                    (Some(b), _) if !b.is_empty() => b.min.abs().max(b.max.abs()).max_element(),
                    (_, Geometry::Shape(Shape::Plane { point, .. })) => m.transform_point3(*point).abs().max_element(),
                    _ => 0.0,
                };
                let still = o.world_from_object_at(f32::NEG_INFINITY);
                let object_from_world = still.inverse_matrix();
                // A singular transform leaves the object unhittable on the object path (its
                // rays in object space are not finite); it stays there.
                let flat = flatten
                    && volume_kind == BoundingVolumeKind::None
                    && motion.is_none()
                    && matches!(o.geometry, Geometry::Mesh(id) if users[id as usize] == 1)
                    && object_from_world.is_finite()
                    && m.determinant() != 0.0;
                let obj = TraceObject {
                    geometry,
                    world_from_object: m,
                    object_from_world,
                    normal_matrix: still.normal_matrix(),
                    identity: m == Mat4::IDENTITY && motion.is_none(),
                    volume,
                    scale,
                    material: o.material,
                    motion,
                    flat,
                };
                (obj, bounds)
            })
            .collect();
        let mut objects = Vec::with_capacity(built.len());
        let (mut top_bounds, mut top_objects, mut unbounded) = (Vec::new(), Vec::new(), Vec::new());
        let mut parts = Vec::new();
        let (mut flat_triangles, mut flat_vertices) = (0usize, 0usize);
        for (i, (mut obj, bounds)) in built.into_iter().enumerate() {
            if let (true, ObjectGeometry::Mesh(id)) = (obj.flat, &obj.geometry) {
                let mesh = &scene.meshes[*id as usize];
                flat_triangles += mesh.indices.len();
                flat_vertices += mesh.positions.len();
                if flat_triangles.max(flat_vertices) <= FlatGeometry::MAX_TRIANGLES {
                    let world_from_object = (!obj.identity).then_some(obj.world_from_object);
                    parts.push(FlatPart { object: i as u32, mesh, world_from_object });
                } else {
                    obj.flat = false;
                }
            }
            match bounds {
                _ if obj.flat => {}
                Some(b) => {
                    top_bounds.push(b);
                    top_objects.push(i as u32);
                }
                None => unbounded.push(i as u32),
            }
            objects.push(obj);
        }
        // Per mesh in use: an object-space accelerator when its objects are on the object
        // path, else (its one object flattened) that object's normal matrix for its normals.
        let mut mesh_users: Vec<Option<Option<Mat3>>> = vec![None; scene.meshes.len()];
        for obj in &objects {
            if let ObjectGeometry::Mesh(id) = obj.geometry {
                mesh_users[id as usize] = Some(obj.flat.then_some(obj.normal_matrix));
            }
        }
        let meshes: Vec<Option<TraceMesh>> = scene
            .meshes
            .par_iter()
            .zip(mesh_users.par_iter())
            .map(|(mesh, user)| {
                let flat = (*user)?;
                let computed = mesh.normals.is_none().then(|| {
                    let mut m =
                        Mesh { positions: mesh.positions.clone(), indices: mesh.indices.clone(), ..Default::default() };
                    m.compute_normals();
                    m.normals.unwrap_or_default()
                });
                let normals = match flat {
                    Some(nm) => {
                        // As `hit_details` carries a vertex normal to world space.
                        let own = computed.as_deref().or(mesh.normals.as_deref()).unwrap_or_default();
                        Some(own.iter().map(|n| (nm * *n).normalize_or(Vec3::Z)).collect())
                    }
                    None => computed,
                };
                let accel = flat.is_none().then(|| TriangleAccel::build(accel, &mesh.positions, &mesh.indices));
                Some(TraceMesh { accel, normals, normals_in_world: flat.is_some() })
            })
            .collect();
        let flat = (!parts.is_empty()).then(|| FlatGeometry::build(accel, &parts));
        let top = Accel::build(accel, &top_bounds);
        TraceScene { scene, meshes, objects, flat, top, top_objects, unbounded, accel, volume_kind }
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The accelerator kind.
    pub fn accel_kind(&self) -> AccelKind {
        self.accel
    }

    /// The bounding-volume kind.
    pub fn volume_kind(&self) -> BoundingVolumeKind {
        self.volume_kind
    }

    /// How many objects are flattened into the one world-space structure.
    pub fn flattened_objects(&self) -> usize {
        self.objects.iter().filter(|o| o.flat).count()
    }

    /// Bytes of all acceleration structures (the flat one, the top level and every mesh's).
    pub fn memory_bytes(&self) -> usize {
        let meshes: usize =
            self.meshes.iter().flatten().filter_map(|m| m.accel.as_ref()).map(|a| a.memory_bytes()).sum();
        self.flat.as_ref().map_or(0, FlatGeometry::memory_bytes) + self.top.memory_bytes() + meshes
    }

    /// The object-space accelerator of mesh `id` (of an object on the object path).
    #[inline]
    fn mesh_accel(&self, id: u32) -> Option<&TriangleAccel> {
        self.meshes[id as usize].as_ref()?.accel.as_ref()
    }

    #[inline]
    fn object_ray(&self, obj: &TraceObject, ray: &Ray) -> Ray {
        if obj.identity {
            *ray
        } else {
            let moved;
            let m = match &obj.motion {
                Some(motion) => {
                    moved = motion.at(ray.time).inverse_matrix();
                    &moved
                }
                None => &obj.object_from_world,
            };
            Ray::with_time(m.transform_point3(ray.origin), m.transform_vector3(ray.dir), ray.time)
        }
    }

    /// The bounding-volume test; false when it rejects the object.
    #[inline]
    fn volume_passes(obj: &TraceObject, ray: &Ray, tmin: f32, tmax: f32, stats: &mut TraceStats) -> bool {
        if let Some(v) = &obj.volume {
            stats.volume_tests += 1;
            if !v.hit(ray, tmin, tmax) {
                stats.volume_rejects += 1;
                return false;
            }
        }
        stats.object_tests += 1;
        true
    }

    fn intersect_object(&self, o: u32, ray: &Ray, tmin: f32, tmax: f32, stats: &mut TraceStats) -> Option<LocalHit> {
        let obj = &self.objects[o as usize];
        if !Self::volume_passes(obj, ray, tmin, tmax, stats) {
            return None;
        }
        let r = self.object_ray(obj, ray);
        match &obj.geometry {
            ObjectGeometry::Mesh(id) => {
                self.mesh_accel(*id)?.intersect(&r, tmin, tmax, &mut stats.traversal).map(LocalHit::Triangle)
            }
            ObjectGeometry::Shape(s) => intersect_shape(s, &r, tmin, tmax).map(LocalHit::Shape),
        }
    }

    fn occludes_object(&self, o: u32, ray: &Ray, tmin: f32, tmax: f32, stats: &mut TraceStats) -> bool {
        let obj = &self.objects[o as usize];
        if !Self::volume_passes(obj, ray, tmin, tmax, stats) {
            return false;
        }
        let r = self.object_ray(obj, ray);
        match &obj.geometry {
            ObjectGeometry::Mesh(id) => {
                self.mesh_accel(*id).is_some_and(|a| a.occluded(&r, tmin, tmax, &mut stats.traversal))
            }
            ObjectGeometry::Shape(s) => intersect_shape(s, &r, tmin, tmax).is_some(),
        }
    }

    /// The nearest hit with `tmin < t < tmax`.
    pub fn intersect(&self, ray: &Ray, tmin: f32, tmax: f32, stats: &mut TraceStats) -> Option<Hit> {
        let mut best: Option<(u32, LocalHit)> = None;
        let mut t_far = tmax;
        for &o in &self.unbounded {
            if let Some(h) = self.intersect_object(o, ray, tmin, t_far, stats) {
                t_far = h.t();
                best = Some((o, h));
            }
        }
        if let Some(flat) = &self.flat {
            if let Some(h) = flat.accel.intersect(ray, tmin, t_far, &mut stats.traversal) {
                t_far = h.t;
                let (o, h) = flat.local(h);
                best = Some((o, LocalHit::Triangle(h)));
            }
        }
        if !self.top_objects.is_empty() {
            let mut inner = TraceStats::default();
            self.top.intersect(ray, tmin, t_far, &mut stats.traversal, |prim, tmax| {
                let o = self.top_objects[prim as usize];
                let h = self.intersect_object(o, ray, tmin, tmax, &mut inner)?;
                best = Some((o, h));
                Some(h.t())
            });
            *stats += inner;
        }
        let (o, h) = best?;
        Some(self.hit_details(o, ray, h))
    }

    /// The nearest hits of a packet of rays `rays[idx[k]]` (at most [`PACKET`], one origin,
    /// such as a tile of primary rays), each within its span `spans` (by position k), into
    /// `out[idx[k]]`: the flat structure, the top level and the meshes are traversed as
    /// frustum packets (`super::accel::packet`), shapes and bounding volumes ray by ray. The
    /// hits are those
    /// of [`TraceScene::intersect`], up to the choice between surfaces hit at exactly the same
    /// t. False (and `out` untouched) when the rays cannot form a packet or the top level is
    /// not a BVH: trace them one by one.
    ///
    /// # Panics
    /// When an index of `idx` is out of range of `rays` or `out` (a caller's bug, not input).
    pub fn intersect_packet(
        &self,
        rays: &[Ray],
        idx: &[usize],
        spans: &Spans,
        out: &mut [Option<Hit>],
        stats: &mut TraceStats,
    ) -> bool {
        let n = idx.len().min(PACKET);
        let mut best: [Option<(u32, LocalHit)>; PACKET] = [None; PACKET];
        let ray = |k: usize| &rays[idx[k]];
        if self.accel != AccelKind::Bvh {
            return false;
        }
        // The flat structure first, as one packet; its hits bound the top level's spans.
        let mut within = *spans;
        if let Some(flat) = &self.flat {
            let local: [Ray; PACKET] =
                std::array::from_fn(|k| if k < n { *ray(k) } else { Ray::new(Vec3::ZERO, Vec3::Z) });
            let order: [usize; PACKET] = std::array::from_fn(|i| i);
            let mut hits = [None; PACKET];
            if !flat.accel.packet_closest(&local[..n], &order[..n], spans, &mut hits, &mut stats.traversal) {
                return false;
            }
            for (k, h) in hits[..n].iter().enumerate() {
                if let Some(h) = *h {
                    within.tmax[k] = h.t;
                    let (o, h) = flat.local(h);
                    best[k] = Some((o, LocalHit::Triangle(h)));
                }
            }
        }
        // (The top level forms the packet the flat structure formed: the same rays.)
        let mut inner = TraceStats::default();
        let top_level = self.flat.is_none() || !self.top_objects.is_empty();
        let ok = !top_level
            || self.top.packet_closest(rays, &idx[..n], &within, &mut stats.traversal, |prim, lanes, tfar| {
                let o = self.top_objects[prim as usize];
                let obj = &self.objects[o as usize];
                // The bounding volume, ray by ray.
                let mut pass = 0u32;
                for k in (0..n).filter(|k| lanes & (1 << k) != 0) {
                    if Self::volume_passes(obj, ray(k), spans.tmin[k], tfar[k], &mut inner) {
                        pass |= 1 << k;
                    }
                }
                if pass == 0 {
                    return;
                }
                match &obj.geometry {
                    ObjectGeometry::Mesh(id) if obj.motion.is_some() => {
                        // A moving instance: each ray in object space at its own time.
                        let Some(accel) = self.mesh_accel(*id) else { return };
                        for k in (0..n).filter(|k| pass & (1 << k) != 0) {
                            let r = self.object_ray(obj, ray(k));
                            if let Some(h) = accel.intersect(&r, spans.tmin[k], tfar[k], &mut inner.traversal) {
                                tfar[k] = h.t;
                                best[k] = Some((o, LocalHit::Triangle(h)));
                            }
                        }
                    }
                    ObjectGeometry::Mesh(id) => {
                        let Some(accel) = self.mesh_accel(*id) else { return };
                        // The rays in object space (one origin still) and their current spans.
                        let mut local = [Ray::new(Vec3::ZERO, Vec3::Z); PACKET];
                        let mut lanes_of = [0usize; PACKET];
                        let mut sub = Spans::uniform(0.0, 0.0);
                        let mut count = 0;
                        for k in (0..n).filter(|k| pass & (1 << k) != 0) {
                            local[count] = self.object_ray(obj, ray(k));
                            lanes_of[count] = k;
                            (sub.tmin[count], sub.tmax[count]) = (spans.tmin[k], tfar[k]);
                            count += 1;
                        }
                        let order: [usize; PACKET] = std::array::from_fn(|i| i);
                        let mut hits = [None; PACKET];
                        accel.closest_of_packet(
                            &local[..count],
                            &order[..count],
                            &sub,
                            &mut hits,
                            &mut inner.traversal,
                        );
                        for (h, &k) in hits[..count].iter().zip(&lanes_of) {
                            if let Some(h) = h.filter(|h| h.t < tfar[k]) {
                                tfar[k] = h.t;
                                best[k] = Some((o, LocalHit::Triangle(h)));
                            }
                        }
                    }
                    ObjectGeometry::Shape(shape) => {
                        for k in (0..n).filter(|k| pass & (1 << k) != 0) {
                            let r = self.object_ray(obj, ray(k));
                            if let Some(h) = intersect_shape(shape, &r, spans.tmin[k], tfar[k]) {
                                tfar[k] = h.t;
                                best[k] = Some((o, LocalHit::Shape(h)));
                            }
                        }
                    }
                }
            });
        if !ok {
            return false;
        }
        *stats += inner;
        for (k, b) in best[..n].iter_mut().enumerate() {
            let r = ray(k);
            let mut t_far = b.as_ref().map_or(spans.tmax[k], |(_, h)| h.t());
            for &o in &self.unbounded {
                if let Some(h) = self.intersect_object(o, r, spans.tmin[k], t_far, stats) {
                    t_far = h.t();
                    *b = Some((o, h));
                }
            }
            out[idx[k]] = b.map(|(o, h)| self.hit_details(o, r, h));
        }
        true
    }

    /// Whether anything is hit with `tmin < t < tmax` (early exit).
    pub fn occluded(&self, ray: &Ray, tmin: f32, tmax: f32, stats: &mut TraceStats) -> bool {
        for &o in &self.unbounded {
            if self.occludes_object(o, ray, tmin, tmax, stats) {
                return true;
            }
        }
        if self.flat.as_ref().is_some_and(|f| f.accel.occluded(ray, tmin, tmax, &mut stats.traversal)) {
            return true;
        }
        if self.top_objects.is_empty() {
            return false;
        }
        let mut inner = TraceStats::default();
        let found = self.top.occluded(ray, tmin, tmax, &mut stats.traversal, |prim, tmax| {
            self.occludes_object(self.top_objects[prim as usize], ray, tmin, tmax, &mut inner)
        });
        *stats += inner;
        found
    }

    fn hit_details(&self, o: u32, ray: &Ray, h: LocalHit) -> Hit {
        let obj = &self.objects[o as usize];
        // A moving object's transform at the ray's time.
        let (m, normal_matrix) = match &obj.motion {
            Some(motion) => {
                let t = motion.at(ray.time);
                (t.matrix(), t.normal_matrix())
            }
            None => (obj.world_from_object, obj.normal_matrix),
        };
        let m = &m;
        let world_normal = |n: Vec3, fallback: Vec3| (normal_matrix * n).normalize_or(fallback);
        match h {
            LocalHit::Shape(s) => {
                let gn = world_normal(s.normal, Vec3::Z);
                // Only the sphere curves: n = (p − c)/r, so ∂n/∂u = (∂p/∂u)/r.
                let (dndu, dndv) = match obj.geometry {
                    ObjectGeometry::Shape(Shape::Sphere { radius, .. }) if radius > 0.0 => {
                        (normal_matrix * (s.dpdu / radius), normal_matrix * (s.dpdv / radius))
                    }
                    _ => (Vec3::ZERO, Vec3::ZERO),
                };
                Hit {
                    t: s.t,
                    point: m.transform_point3(s.point),
                    geometric_normal: gn,
                    shading_normal: gn,
                    uv: s.uv,
                    uv1: s.uv,
                    uv1_from_uv: Mat2::IDENTITY,
                    dpdu: m.transform_vector3(s.dpdu),
                    dpdv: m.transform_vector3(s.dpdv),
                    dndu,
                    dndv,
                    vertex_color: Vec3::ONE,
                    tangent: crate::math::Vec4::ZERO,
                    object: o,
                    primitive: s.face,
                    material: obj.material,
                    scale: obj.scale,
                    time: ray.time,
                }
            }
            LocalHit::Triangle(th) => {
                let ObjectGeometry::Mesh(id) = obj.geometry else { unreachable!("triangle hits come from meshes") };
                let tm = self.meshes[id as usize].as_ref().expect("a hit mesh was built");
                let mesh = &self.scene.meshes[id as usize];
                let th =
                    if obj.flat && !obj.identity { object_space_hit(mesh, &self.object_ray(obj, ray), th) } else { th };
                let normals = tm.normals.as_deref().or(mesh.normals.as_deref()).unwrap_or_default();
                let idx = mesh.indices[th.prim as usize].map(|k| k as usize);
                let b = Vec3::new(1.0 - th.b1 - th.b2, th.b1, th.b2);
                let [p0, p1, p2] = idx.map(|k| mesh.positions[k]);
                let p_obj = p0 * b.x + p1 * b.y + p2 * b.z;
                let (e1, e2) = (p1 - p0, p2 - p0);
                // (`normalize_or` with the fallback computed only when it is needed.)
                let gn =
                    (normal_matrix * e1.cross(e2)).try_normalize().unwrap_or_else(|| -ray.dir.normalize_or(Vec3::Z));
                // As the rasterizer: each vertex normal to world space and normalized, then
                // interpolated and normalized.
                let vn = if tm.normals_in_world {
                    idx.map(|k| normals[k])
                } else {
                    idx.map(|k| world_normal(normals[k], Vec3::Z))
                };
                let sn = (vn[0] * b.x + vn[1] * b.y + vn[2] * b.z).normalize_or(Vec3::Z);
                let lerp2 = |a: &[Vec2]| a[idx[0]] * b.x + a[idx[1]] * b.y + a[idx[2]] * b.z;
                let (uv, dpdu, dpdv, dndu, dndv) = match mesh.uvs.as_deref() {
                    Some(uvs) => {
                        let (d1, d2) = (uvs[idx[1]] - uvs[idx[0]], uvs[idx[2]] - uvs[idx[0]]);
                        let (du, dv) = crate::geometry::mesh::uv_tangents(e1, e2, d1, d2);
                        // The interpolated normal is linear over the triangle too (before
                        // normalizing): the same solve gives its derivatives (world space).
                        let (nu, nv) = crate::geometry::mesh::uv_tangents(vn[1] - vn[0], vn[2] - vn[0], d1, d2);
                        (lerp2(uvs), du, dv, nu, nv)
                    }
                    None => (Vec2::new(th.b1, th.b2), e1, e2, vn[1] - vn[0], vn[2] - vn[0]),
                };
                let vertex_color = match mesh.colors.as_deref() {
                    Some(c) => c[idx[0]] * b.x + c[idx[1]] * b.y + c[idx[2]] * b.z,
                    None => Vec3::ONE,
                };
                // The second set, and its Jacobian against the first over the triangle.
                let (uv1, uv1_from_uv) = match mesh.uvs1.as_deref() {
                    Some(uvs1) => {
                        let corners0 = match mesh.uvs.as_deref() {
                            Some(uvs) => idx.map(|k| uvs[k]),
                            None => [Vec2::ZERO, Vec2::X, Vec2::Y],
                        };
                        let a = Mat2::from_cols(corners0[1] - corners0[0], corners0[2] - corners0[0]);
                        let c = Mat2::from_cols(uvs1[idx[1]] - uvs1[idx[0]], uvs1[idx[2]] - uvs1[idx[0]]);
                        let j = if a.determinant().abs() > 1e-20 { c * a.inverse() } else { Mat2::ZERO };
                        (lerp2(uvs1), if j.is_finite() { j } else { Mat2::ZERO })
                    }
                    None => (uv, Mat2::IDENTITY),
                };
                // As the rasterizer: each vertex tangent to world space and normalized, then
                // interpolated; the first corner's handedness, flipped by a mirroring transform.
                let tangent = match mesh.tangents.as_deref() {
                    Some(t) => {
                        let w = |k: usize| m.transform_vector3(t[k].truncate()).normalize_or_zero();
                        let xyz = w(idx[0]) * b.x + w(idx[1]) * b.y + w(idx[2]) * b.z;
                        xyz.extend(if m.determinant() < 0.0 { -t[idx[0]].w } else { t[idx[0]].w })
                    }
                    None => crate::math::Vec4::ZERO,
                };
                Hit {
                    t: th.t,
                    point: m.transform_point3(p_obj),
                    geometric_normal: gn,
                    shading_normal: sn,
                    uv,
                    uv1,
                    uv1_from_uv,
                    dpdu: m.transform_vector3(dpdu),
                    dpdv: m.transform_vector3(dpdv),
                    dndu,
                    dndv,
                    vertex_color,
                    tangent,
                    object: o,
                    primitive: th.prim,
                    material: obj.material,
                    scale: obj.scale,
                    time: ray.time,
                }
            }
        }
    }
}
