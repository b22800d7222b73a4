//! Ray–disk intersection: the plane n·x + m = 0 through the centre (m = −n·c), then
//! ‖p − c‖² ≤ r².

use super::{plane, SurfaceHit};
use crate::geometry::Ray;
use crate::math::{Vec2, Vec3};

/// The hit of `ray` with the disk, `tmin < t < tmax`. uv follow the tessellation: the
/// point c + ρ (t̂ cos φ + b̂ sin φ) has uv (0.5 + 0.5 ρ/r cos φ, 0.5 + 0.5 ρ/r sin φ) for the
/// normal's `any_orthonormal_pair` (t̂, b̂).
pub fn intersect(ray: &Ray, center: Vec3, normal: Vec3, radius: f32, tmin: f32, tmax: f32) -> Option<SurfaceHit> {
    let n = normal.normalize();
    let t = plane::intersect_t(ray, n, -n.dot(center), tmin, tmax)?;
    let mut p = ray.at(t);
    p -= n * n.dot(p - center);
    let rel = p - center;
    if rel.length_squared() > radius * radius {
        return None;
    }
    let (tu, tv) = n.any_orthonormal_pair();
    let uv = Vec2::new(0.5 + 0.5 * rel.dot(tu) / radius, 0.5 + 0.5 * rel.dot(tv) / radius);
    Some(SurfaceHit { t, point: p, normal: n, uv, dpdu: tu * (2.0 * radius), dpdv: tv * (2.0 * radius), face: 0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inside_and_outside_the_rim() {
        let (c, n) = (Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.0, 0.0, 2.0));
        let shoot = |x: f32, y: f32| intersect(&Ray::new(c + Vec3::new(x, y, 5.0), -Vec3::Z), c, n, 1.0, 0.0, 1e9);
        let h = shoot(0.0, 0.0).unwrap();
        assert!((h.t - 5.0).abs() < 1e-6 && (h.uv - Vec2::splat(0.5)).length() < 1e-6);
        assert!(shoot(0.7, 0.7).is_some());
        assert!(shoot(0.72, 0.72).is_none());
        assert!(shoot(0.0, 0.999).is_some() && shoot(0.0, 1.001).is_none());
        // From behind it is hit too (the normal is the front side's).
        let back = intersect(&Ray::new(c - Vec3::Z * 2.0, Vec3::Z), c, n, 1.0, 0.0, 1e9).unwrap();
        assert!((back.t - 2.0).abs() < 1e-6 && back.normal.z > 0.0);
    }
}
