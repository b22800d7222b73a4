//! Bounding sphere (Ritter 1990): start from the two far-apart points found by two sweeps,
//! then grow the sphere just enough to include every point outside it. Within about 5–20 %
//! of the minimal radius, in linear time.
//!
//! Ray test: the ray misses when its closest approach to the centre is farther than r,
//! or when the chord [t_c − h, t_c + h] lies outside (tmin, tmax).

use super::pad;
use crate::geometry::Ray;
use crate::math::Vec3;

/// A sphere around a set of points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundingSphere {
    /// Centre.
    pub center: Vec3,
    /// Radius (padded).
    pub radius: f32,
}

impl BoundingSphere {
    /// Ritter's sphere around `points` (non-empty).
    pub fn from_points(points: &[Vec3]) -> Self {
        let far = |from: Vec3| {
            points.iter().copied().fold(from, |b, p| {
                if (p - from).length_squared() > (b - from).length_squared() {
                    p
                } else {
                    b
                }
            })
        };
        let a = far(points[0]);
        let b = far(a);
        let mut center = (a + b) * 0.5;
        let mut radius = (b - a).length() * 0.5;
        for &p in points {
            let d = (p - center).length();
            if d > radius {
                let new_r = (radius + d) * 0.5;
                center += (p - center) * ((new_r - radius) / d);
                radius = new_r;
            }
        }
        // Rounding in the updates: grow to the farthest point exactly, then pad.
        let r = points.iter().map(|p| (*p - center).length()).fold(radius, f32::max);
        Self { center, radius: r + pad(r + center.abs().max_element()) }
    }

    /// Whether `p` is inside.
    pub fn contains(&self, p: Vec3) -> bool {
        (p - self.center).length() <= self.radius
    }

    /// Whether the ray may hit the inside for t in (tmin, tmax).
    #[inline]
    pub fn hit(&self, ray: &Ray, tmin: f32, tmax: f32) -> bool {
        let a = ray.dir.length_squared();
        let dp = self.center - ray.origin;
        let tc = ray.dir.dot(dp) / a;
        let off = dp - ray.dir * tc;
        let h2 = self.radius * self.radius - off.length_squared();
        if h2 < 0.0 {
            return false;
        }
        let h = (h2 / a).sqrt();
        tc + h >= tmin && tc - h <= tmax
    }
}
