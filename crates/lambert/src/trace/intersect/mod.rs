//! Ray–primitive intersection, one routine per shape, each with its equation in its docs:
//!
//! - [`sphere`]: |o + t d − c|² = r² in a numerically robust form;
//! - [`plane`]: n·x + m = 0;
//! - [`polygon`]: the plane hit, then a crossing-number inside test;
//! - [`disk`]: the plane hit, then ‖p − c‖ ≤ r;
//! - [`quad`]: p = corner + s·edge_u + t·edge_v with s, t ∈ [0, 1];
//! - [`cuboid`]: the slab test on an axis-aligned box.
//!
//! Triangles (watertight) are in `crate::trace::accel`. Every routine takes a ray in the
//! shape's object space whose direction need NOT be unit length (an instance's world-space
//! ray mapped by the inverse transform keeps the world ray's parameter t), and returns the
//! nearest hit with `tmin < t < tmax`.

pub mod cuboid;
pub mod disk;
pub mod plane;
pub mod polygon;
pub mod quad;
pub mod sphere;

use crate::geometry::{Ray, Shape};
use crate::math::{Vec2, Vec3};

/// A ray's hit on an analytic shape, in the shape's object space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceHit {
    /// Ray parameter.
    pub t: f32,
    /// The hit point (refined onto the surface where the shape allows).
    pub point: Vec3,
    /// Unit geometric normal of the front side (outward for closed shapes).
    pub normal: Vec3,
    /// Surface parameters.
    pub uv: Vec2,
    /// ∂p/∂u.
    pub dpdu: Vec3,
    /// ∂p/∂v.
    pub dpdv: Vec3,
    /// Which face of the shape was hit (the box's 0..6 in the order +x, −x, +y, −y, +z, −z;
    /// 0 for the others).
    pub face: u32,
}

/// The nearest hit of `ray` on `shape` with `tmin < t < tmax`.
pub fn intersect_shape(shape: &Shape, ray: &Ray, tmin: f32, tmax: f32) -> Option<SurfaceHit> {
    match *shape {
        Shape::Sphere { center, radius } => sphere::intersect(ray, center, radius, tmin, tmax),
        Shape::Plane { point, normal, size } => plane::intersect_shape(ray, point, normal, size, tmin, tmax),
        Shape::Cuboid { min, max } => cuboid::intersect(ray, min, max, tmin, tmax),
        Shape::Disk { center, normal, radius } => disk::intersect(ray, center, normal, radius, tmin, tmax),
        Shape::Quad { corner, edge_u, edge_v } => quad::intersect(ray, corner, edge_u, edge_v, tmin, tmax),
    }
}

/// Whether `shape` is bounded (everything but the infinite plane).
pub fn is_bounded(shape: &Shape) -> bool {
    match shape {
        Shape::Plane { .. } => false,
        Shape::Sphere { .. } | Shape::Cuboid { .. } | Shape::Disk { .. } | Shape::Quad { .. } => true,
    }
}

#[cfg(test)]
pub(crate) mod test_util {
    use crate::math::Vec3;

    /// A small deterministic generator for the property tests of this module.
    pub struct Lcg(pub u64);

    impl Lcg {
        pub fn f(&mut self) -> f32 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((self.0 >> 40) as f32) / (1u64 << 24) as f32
        }
        pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
            lo + (hi - lo) * self.f()
        }
        pub fn vec(&mut self, lo: f32, hi: f32) -> Vec3 {
            Vec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
        }
        pub fn unit(&mut self) -> Vec3 {
            loop {
                let v = self.vec(-1.0, 1.0);
                let l = v.length();
                if l > 0.1 && l <= 1.0 {
                    return v / l;
                }
            }
        }
    }
}
