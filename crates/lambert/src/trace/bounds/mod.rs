//! Bounding volumes (notes: "Acceleration Methods: Bounding volumes ... Sphere,
//! Axis-Aligned Bounding Box, Oriented Bounding Box, Slabs/K-dops"): a simple volume around a
//! complex object, tested before the object's own intersection so most misses are cheap.
//!
//! Each volume is built from points (the object's world-space vertices, or points whose hull
//! contains an analytic shape) and has a ray test answering "may the ray hit what is inside,
//! for t in (tmin, tmax)?". The tests are conservative: every volume is padded by a few
//! ulps of its size ([`PAD_REL`]) so rounding never makes one miss what the object hits.
//!
//! | kind | file | ray test |
//! | --- | --- | --- |
//! | `sphere` | [`sphere`] | Ritter's sphere; the ray's closest approach ≤ r |
//! | `aabb` | [`aabb`] | three axis slabs |
//! | `obb` | [`obb`] | three slabs along the principal axes (PCA) of the points |
//! | `kdop` | [`kdop`] | 7 slabs: the axes and the 4 cube diagonals (a 14-DOP) |

pub mod aabb;
pub mod kdop;
pub mod obb;
pub mod sphere;

use crate::geometry::Ray;
use crate::math::Vec3;

pub use aabb::AabbVolume;
pub use kdop::Kdop;
pub use obb::Obb;
pub use sphere::BoundingSphere;

/// Relative padding of every volume: its extent grows by this fraction of its size (plus
/// [`PAD_ABS`]) on every side.
pub const PAD_REL: f32 = 1e-5;
/// Absolute padding, world units.
pub const PAD_ABS: f32 = 1e-6;

crate::names::named_enum! {
    /// Which bounding volume the ray tracer tests before each object (setting
    /// `bounding_volume`).
    #[derive(Default)]
    pub enum BoundingVolumeKind: "bounding volume" {
        /// No per-object test.
        #[default]
        None = "none",
        /// A bounding sphere.
        Sphere = "sphere",
        /// An axis-aligned bounding box.
        Aabb = "aabb",
        /// An oriented bounding box.
        Obb = "obb",
        /// A k-DOP of 7 slab directions.
        Kdop = "kdop",
    }
}

/// A built bounding volume.
#[derive(Clone, Debug, PartialEq)]
pub enum BoundingVolume {
    /// A sphere.
    Sphere(BoundingSphere),
    /// An axis-aligned box.
    Aabb(AabbVolume),
    /// An oriented box.
    Obb(Obb),
    /// A k-DOP.
    Kdop(Kdop),
}

impl BoundingVolume {
    /// The volume of kind `kind` around `points`; `None` for [`BoundingVolumeKind::None`] or
    /// no points.
    pub fn build(kind: BoundingVolumeKind, points: &[Vec3]) -> Option<Self> {
        if points.is_empty() {
            return None;
        }
        Some(match kind {
            BoundingVolumeKind::None => return None,
            BoundingVolumeKind::Sphere => Self::Sphere(BoundingSphere::from_points(points)),
            BoundingVolumeKind::Aabb => Self::Aabb(AabbVolume::from_points(points)),
            BoundingVolumeKind::Obb => Self::Obb(Obb::from_points(points)),
            BoundingVolumeKind::Kdop => Self::Kdop(Kdop::from_points(points)),
        })
    }

    /// Whether the ray may hit something inside for t in (tmin, tmax).
    #[inline]
    pub fn hit(&self, ray: &Ray, tmin: f32, tmax: f32) -> bool {
        match self {
            Self::Sphere(v) => v.hit(ray, tmin, tmax),
            Self::Aabb(v) => v.hit(ray, tmin, tmax),
            Self::Obb(v) => v.hit(ray, tmin, tmax),
            Self::Kdop(v) => v.hit(ray, tmin, tmax),
        }
    }

    /// Whether `p` is inside (for tests).
    pub fn contains(&self, p: Vec3) -> bool {
        match self {
            Self::Sphere(v) => v.contains(p),
            Self::Aabb(v) => v.contains(p),
            Self::Obb(v) => v.contains(p),
            Self::Kdop(v) => v.contains(p),
        }
    }
}

/// The slab test along unit-or-not axis `n` for the slab lo ≤ n·x ≤ hi: narrows
/// [t0, t1]; false when empty.
#[inline]
pub(crate) fn slab(n: Vec3, lo: f32, hi: f32, ray: &Ray, t0: &mut f32, t1: &mut f32) -> bool {
    let o = n.dot(ray.origin);
    let d = n.dot(ray.dir);
    if d == 0.0 {
        return o >= lo && o <= hi;
    }
    let inv = 1.0 / d;
    let (a, b) = ((lo - o) * inv, (hi - o) * inv);
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    *t0 = t0.max(a);
    *t1 = t1.min(b);
    *t0 <= *t1
}

/// The padding of a volume of size `size`.
#[inline]
pub(crate) fn pad(size: f32) -> f32 {
    size * PAD_REL + PAD_ABS
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::intersect::test_util::Lcg;

    /// Property: for random point clouds and random rays, whenever a ray passes through a
    /// point of the cloud (the object), every volume reports a hit; and far-off rays miss.
    #[test]
    fn volumes_never_miss_what_they_bound() {
        let mut rng = Lcg(99);
        for scene in 0..40 {
            // A random, elongated, rotated cloud.
            let axis = rng.unit();
            let (u, v) = axis.any_orthonormal_pair();
            let scale = Vec3::new(rng.range(0.1, 3.0), rng.range(0.05, 1.0), rng.range(0.01, 0.5));
            let c = rng.vec(-5.0, 5.0);
            let pts: Vec<Vec3> = (0..50)
                .map(|_| {
                    let q = rng.vec(-1.0, 1.0) * scale;
                    c + axis * q.x + u * q.y + v * q.z
                })
                .collect();
            for kind in BoundingVolumeKind::ALL {
                let Some(bv) = BoundingVolume::build(kind, &pts) else {
                    assert_eq!(kind, BoundingVolumeKind::None);
                    continue;
                };
                for p in &pts {
                    assert!(bv.contains(*p), "{kind:?} scene {scene}: {p} outside");
                    for _ in 0..10 {
                        let o = *p + rng.unit() * rng.range(0.5, 20.0);
                        let ray = Ray::new(o, (*p - o).normalize());
                        let t = (*p - o).length();
                        assert!(bv.hit(&ray, 0.0, t * 1.001), "{kind:?}: ray through {p} missed");
                        // Unnormalized directions too.
                        let ray2 = Ray::new(o, (*p - o) * 0.37);
                        assert!(bv.hit(&ray2, 0.0, f32::INFINITY), "{kind:?}: scaled ray missed");
                    }
                }
                // A ray pointing away from everything misses.
                let away = Ray::new(c + Vec3::splat(100.0), Vec3::ONE.normalize());
                assert!(!bv.hit(&away, 0.0, f32::INFINITY), "{kind:?}");
            }
        }
    }

    #[test]
    fn tighter_volumes_reject_more() {
        // A long thin diagonal stick: OBB and k-DOP are much tighter than AABB and sphere.
        let d = Vec3::ONE.normalize();
        let pts: Vec<Vec3> = (0..=100).map(|k| d * (k as f32 * 0.1) + Vec3::new(0.01, -0.01, 0.0)).collect();
        let mut rng = Lcg(1);
        let mut hits = std::collections::HashMap::new();
        for _ in 0..3000 {
            let o = rng.vec(-3.0, 13.0);
            let ray = Ray::new(o, rng.unit());
            for kind in [
                BoundingVolumeKind::Sphere,
                BoundingVolumeKind::Aabb,
                BoundingVolumeKind::Obb,
                BoundingVolumeKind::Kdop,
            ] {
                let bv = BoundingVolume::build(kind, &pts).unwrap();
                *hits.entry(kind).or_insert(0) += bv.hit(&ray, 0.0, f32::INFINITY) as u32;
            }
        }
        assert!(hits[&BoundingVolumeKind::Obb] < hits[&BoundingVolumeKind::Aabb]);
        assert!(hits[&BoundingVolumeKind::Kdop] < hits[&BoundingVolumeKind::Aabb]);
        assert!(hits[&BoundingVolumeKind::Aabb] < hits[&BoundingVolumeKind::Sphere]);
    }
}
