//! Axis-aligned bounding box: the per-axis minimum and maximum of the points; the ray test
//! is the slab test of three axis slabs.

use super::{pad, slab};
use crate::geometry::{Aabb, Ray};
use crate::math::Vec3;

/// An axis-aligned bounding box (padded).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AabbVolume {
    /// The box.
    pub aabb: Aabb,
}

impl AabbVolume {
    /// The box around `points` (non-empty).
    pub fn from_points(points: &[Vec3]) -> Self {
        let b = Aabb::from_points(points);
        let p = pad(b.extent().max_element() + b.min.abs().max(b.max.abs()).max_element());
        Self { aabb: Aabb { min: b.min - p, max: b.max + p } }
    }

    /// Whether `p` is inside.
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.aabb.min).all() && p.cmple(self.aabb.max).all()
    }

    /// Whether the ray may hit the inside for t in (tmin, tmax).
    #[inline]
    pub fn hit(&self, ray: &Ray, tmin: f32, tmax: f32) -> bool {
        let (mut t0, mut t1) = (tmin, tmax);
        [Vec3::X, Vec3::Y, Vec3::Z]
            .iter()
            .enumerate()
            .all(|(k, n)| slab(*n, self.aabb.min[k], self.aabb.max[k], ray, &mut t0, &mut t1))
    }
}
