//! The hit record: everything shading and later features (texturing, ray differentials,
//! AOVs) need about the nearest surface a ray meets.

use crate::math::{Vec2, Vec3};

/// Relative size of the offset that moves a secondary ray's origin off the surface it
/// starts on: the origin is pushed along the geometric normal, to the side the new ray
/// leaves by, by `ORIGIN_OFFSET_REL · max(‖p‖∞, s)` where s is the largest world coordinate
/// of the object's bounds. The computed hit point is within a few tens of ulps (2⁻²⁴
/// relative) of the true surface for the vertex magnitudes involved (the watertight triangle
/// test, the object-to-world transform and the barycentric reconstruction each add a few), so
/// 10⁻⁴ leaves a margin of about 10³ against self-intersection (acne) while only occluders
/// closer than that to the surface can be skipped (leaking), i.e. only at contact.
pub const ORIGIN_OFFSET_REL: f32 = 1e-4;

/// A ray's nearest hit, in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter (world-space distance for unit rays).
    pub t: f32,
    /// The hit point, world space (reconstructed from barycentrics for triangles, projected
    /// onto the surface for analytic shapes, so it is more precise than o + t d).
    pub point: Vec3,
    /// Unit geometric normal of the front side (the side that is counter-clockwise for
    /// triangles, outward for closed shapes), world space. Not flipped towards the ray.
    pub geometric_normal: Vec3,
    /// Unit shading normal, world space: interpolated vertex normals for meshes, the
    /// analytic normal for shapes. Not flipped towards the ray.
    pub shading_normal: Vec3,
    /// Texture coordinates (the mesh's uvs, or the shape's parameterisation).
    pub uv: Vec2,
    /// ∂p/∂u, world space (for texture filtering and ray differentials).
    pub dpdu: Vec3,
    /// ∂p/∂v, world space.
    pub dpdv: Vec3,
    /// Vertex colour at the hit (`Vec3::ONE` when the mesh has none).
    pub vertex_color: Vec3,
    /// Index of the object (the instance) in the scene.
    pub object: u32,
    /// Index of the primitive within the object: the triangle, or the box face.
    pub primitive: u32,
    /// The object's material.
    pub material: u32,
    /// The distance scale of the object, for [`Hit::offset_origin`].
    pub scale: f32,
}

impl Hit {
    /// True when the ray of direction `dir` hit the back side.
    #[inline]
    pub fn is_back_face(&self, dir: Vec3) -> bool {
        dir.dot(self.geometric_normal) > 0.0
    }

    /// The size of the origin offset at this hit (see [`ORIGIN_OFFSET_REL`]).
    #[inline]
    pub fn offset(&self) -> f32 {
        ORIGIN_OFFSET_REL * self.point.abs().max_element().max(self.scale)
    }

    /// An origin for a ray leaving the surface in direction `dir`: the hit point moved off
    /// the surface to the side `dir` points to.
    #[inline]
    pub fn offset_origin(&self, dir: Vec3) -> Vec3 {
        let n = if dir.dot(self.geometric_normal) >= 0.0 { self.geometric_normal } else { -self.geometric_normal };
        self.point + n * self.offset()
    }
}
