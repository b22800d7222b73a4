//! The hit record: everything shading and later features (texturing, ray differentials,
//! AOVs) need about the nearest surface a ray meets.

use crate::geometry::Ray;
use crate::math::{Vec2, Vec3};

/// Relative size of the offset that moves a secondary ray's origin off the surface it
/// starts on: the origin is pushed along the geometric normal, to the side the new ray
/// leaves by, by `ORIGIN_OFFSET_REL · max(‖p‖∞, s)` where s is the largest world coordinate
/// of the object's bounds. The computed hit point is within a few tens of ulps (2⁻²⁴
/// relative) of the true surface for the vertex magnitudes involved (the watertight triangle
/// test, the object-to-world transform and the barycentric reconstruction each add a few), so
/// 2·10⁻⁵ leaves a margin of over 10² against self-intersection (acne) while only occluders
/// closer than that to the surface can be skipped (leaking), i.e. only at contact.
pub const ORIGIN_OFFSET_REL: f32 = 2e-5;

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
    /// The second set's coordinates (the mesh's `uvs1`; `uv` without them).
    pub uv1: Vec2,
    /// ∂uv1/∂uv over the hit's triangle (uv1 is affine in uv on a triangle), which carries
    /// the footprint to the second set; the identity without a second set.
    pub uv1_from_uv: crate::math::Mat2,
    /// ∂p/∂u, world space (for texture filtering and ray differentials).
    pub dpdu: Vec3,
    /// ∂p/∂v, world space.
    pub dpdv: Vec3,
    /// ∂n/∂u of the shading normal (before normalizing), world space: zero on flat
    /// surfaces; what bends a curved mirror's reflected ray differentials.
    pub dndu: Vec3,
    /// ∂n/∂v.
    pub dndv: Vec3,
    /// Vertex colour at the hit (`Vec3::ONE` when the mesh has none).
    pub vertex_color: Vec3,
    /// The mesh's interpolated tangent frame at the hit, world space (xyz along ∂p/∂u, w the
    /// handedness; see [`crate::geometry::Mesh::tangents`]); zero when it has none.
    pub tangent: crate::math::Vec4,
    /// Index of the object (the instance) in the scene.
    pub object: u32,
    /// Index of the primitive within the object: the triangle, or the box face.
    pub primitive: u32,
    /// The object's material.
    pub material: u32,
    /// The distance scale of the object, for [`Hit::offset_origin`].
    pub scale: f32,
    /// The time of the ray that found the hit (motion blur): secondary rays from the hit
    /// travel at it too.
    pub time: f32,
}

impl Hit {
    /// The shading normal as both renderers light the hit seen along `dir`: the face normal
    /// for flat shading, the interpolated one otherwise (`default` unless the material sets a
    /// mode), flipped on the back faces of double-sided materials.
    pub fn lit_normal(
        &self,
        material: &crate::scene::Material,
        default: crate::shading::ShadingMode,
        dir: Vec3,
    ) -> Vec3 {
        let n = match material.shading.unwrap_or(default) {
            crate::shading::ShadingMode::Flat => self.geometric_normal,
            crate::shading::ShadingMode::Gouraud | crate::shading::ShadingMode::Phong => self.shading_normal,
        };
        if self.is_back_face(dir) && material.double_sided {
            -n
        } else {
            n
        }
    }

    /// True when the ray of direction `dir` hit the back side.
    #[inline]
    pub fn is_back_face(&self, dir: Vec3) -> bool {
        dir.dot(self.geometric_normal) > 0.0
    }

    /// The size of the origin offset at this hit (see `ORIGIN_OFFSET_REL`).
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

    /// Ray differentials (Igehy 1999, as pbrt): how the hit point moves on the hit's tangent
    /// plane n·p = n·p_hit when the pixel position moves, for the ray `ray` whose origin and
    /// direction change with the pixel by `rd`, and from that (∂u/∂x, ∂v/∂x) and
    /// (∂u/∂y, ∂v/∂y) by solving ∂p/∂x = ∂p/∂u ∂u/∂x + ∂p/∂v ∂v/∂x in the two coordinates
    /// where the normal is smallest.
    ///
    /// With t = (n·p_hit − n·o)/(n·d): ∂t/∂x = −n·(∂o/∂x + t ∂d/∂x)/(n·d) and
    /// ∂p/∂x = ∂o/∂x + t ∂d/∂x + (∂t/∂x) d, the exact derivative (not a finite difference
    /// over a pixel), so it equals the rasterizer's plane-equation derivatives. Zero where the
    /// ray is parallel to the plane or the parameterisation is degenerate.
    pub fn differentials(&self, ray: &Ray, rd: &RayDifferential) -> Differentials {
        let n = self.geometric_normal;
        let den = n.dot(ray.dir);
        if den == 0.0 || !den.is_finite() {
            return Differentials::default();
        }
        let t = n.dot(self.point - ray.origin) / den;
        let moved = |dodx: Vec3, dddx: Vec3| {
            let a = dodx + dddx * t;
            let dp = a - ray.dir * (n.dot(a) / den);
            if dp.is_finite() {
                dp
            } else {
                Vec3::ZERO
            }
        };
        let (dpdx, dpdy) = (moved(rd.dodx, rd.dddx), moved(rd.dody, rd.dddy));
        let a = n.abs();
        let (i, j) = if a.x > a.y && a.x > a.z {
            (1, 2)
        } else if a.y > a.z {
            (0, 2)
        } else {
            (0, 1)
        };
        let (m00, m01, m10, m11) = (self.dpdu[i], self.dpdv[i], self.dpdu[j], self.dpdv[j]);
        let det = m00 * m11 - m01 * m10;
        let solve = |v: Vec3| {
            if det.abs() < 1e-20 {
                return Vec2::ZERO;
            }
            let uv = Vec2::new((m11 * v[i] - m01 * v[j]) / det, (m00 * v[j] - m10 * v[i]) / det);
            if uv.is_finite() {
                uv
            } else {
                Vec2::ZERO
            }
        };
        let (duvdx, duvdy) = (solve(dpdx), solve(dpdy));
        let dndx = self.dndu * duvdx.x + self.dndv * duvdx.y;
        let dndy = self.dndu * duvdy.x + self.dndv * duvdy.y;
        Differentials { dpdx, dpdy, duvdx, duvdy, dndx, dndy }
    }
}

/// How a ray changes with the pixel position: the derivatives of its origin and direction
/// with respect to window x and y (one pixel step; y points down).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RayDifferential {
    /// ∂o/∂x.
    pub dodx: Vec3,
    /// ∂d/∂x.
    pub dddx: Vec3,
    /// ∂o/∂y.
    pub dody: Vec3,
    /// ∂d/∂y.
    pub dddy: Vec3,
}

/// Screen-space derivatives at a hit, for texture filtering.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Differentials {
    /// ∂p/∂x: how far the surface point moves for one pixel step in x.
    pub dpdx: Vec3,
    /// ∂p/∂y.
    pub dpdy: Vec3,
    /// (∂u/∂x, ∂v/∂x).
    pub duvdx: Vec2,
    /// (∂u/∂y, ∂v/∂y).
    pub duvdy: Vec2,
    /// ∂n/∂x of the (unnormalized) shading normal.
    pub dndx: Vec3,
    /// ∂n/∂y.
    pub dndy: Vec3,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differentials_on_a_plane_facing_the_camera() {
        // A plane z = −2 with u = x/4, v = y/4 (dp/du = 4 x̂, dp/dv = 4 ŷ), rays from the
        // origin: the neighbour ray 0.01 to the side meets it 0.02 away.
        let hit = Hit {
            t: 2.0,
            point: Vec3::new(0.0, 0.0, -2.0),
            geometric_normal: Vec3::Z,
            shading_normal: Vec3::Z,
            uv: Vec2::new(0.5, 0.5),
            uv1: Vec2::new(0.5, 0.5),
            uv1_from_uv: crate::math::Mat2::IDENTITY,
            dpdu: Vec3::X * 4.0,
            dpdv: Vec3::Y * 4.0,
            dndu: Vec3::ZERO,
            dndv: Vec3::ZERO,
            vertex_color: Vec3::ONE,
            tangent: crate::math::Vec4::ZERO,
            object: 0,
            primitive: 0,
            material: 0,
            scale: 2.0,
            time: 0.0,
        };
        // the ray through the point turns by 0.01 per pixel: the point moves 0.02.
        let ray = Ray::new(Vec3::ZERO, -Vec3::Z);
        let rd =
            RayDifferential { dddx: Vec3::new(0.01, 0.0, 0.0), dddy: Vec3::new(0.0, 0.01, 0.0), ..Default::default() };
        let d = hit.differentials(&ray, &rd);
        assert!((d.dpdx - Vec3::new(0.02, 0.0, 0.0)).length() < 1e-6);
        assert!((d.duvdx - Vec2::new(0.005, 0.0)).length() < 1e-6);
        assert!((d.duvdy - Vec2::new(0.0, 0.005)).length() < 1e-6);
        // A moving origin (an orthographic camera) moves the point by as much.
        let shift = RayDifferential { dodx: Vec3::new(0.1, 0.0, 0.0), ..Default::default() };
        assert!((hit.differentials(&ray, &shift).dpdx - Vec3::new(0.1, 0.0, 0.0)).length() < 1e-6);
        // A ray parallel to the plane gives zero, not NaN.
        let flat = hit.differentials(&Ray::new(Vec3::ZERO, Vec3::X), &rd);
        assert_eq!(flat.dpdx, Vec3::ZERO);
    }

    #[test]
    fn offset_origin_leaves_on_the_requested_side() {
        let hit = Hit {
            t: 1.0,
            point: Vec3::new(3.0, 0.0, 0.0),
            geometric_normal: Vec3::Y,
            shading_normal: Vec3::Y,
            uv: Vec2::ZERO,
            uv1: Vec2::ZERO,
            uv1_from_uv: crate::math::Mat2::IDENTITY,
            dpdu: Vec3::X,
            dpdv: Vec3::Z,
            dndu: Vec3::ZERO,
            dndv: Vec3::ZERO,
            vertex_color: Vec3::ONE,
            tangent: crate::math::Vec4::ZERO,
            object: 0,
            primitive: 0,
            material: 0,
            scale: 10.0,
            time: 0.0,
        };
        assert!(hit.offset_origin(Vec3::new(0.3, 1.0, 0.0)).y > 0.0);
        assert!(hit.offset_origin(Vec3::new(0.3, -1.0, 0.0)).y < 0.0);
        assert!((hit.offset() - ORIGIN_OFFSET_REL * 10.0).abs() < 1e-9);
        assert!(hit.is_back_face(-Vec3::new(0.0, -1.0, 0.0)));
    }
}
