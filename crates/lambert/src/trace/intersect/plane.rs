//! Ray–plane intersection (notes: plane n·x + m = 0).
//!
//! Substituting p = o + t d: n·(o + t d) + m = 0, so t = −(n·o + m)/(n·d); no hit when
//! n·d = 0 (the ray is parallel to the plane).

use super::SurfaceHit;
use crate::geometry::Ray;
use crate::math::{Vec2, Vec3};

/// t of the hit with the plane n·x + m = 0, `tmin < t < tmax` (n need not be unit).
#[inline]
pub fn intersect_t(ray: &Ray, n: Vec3, m: f32, tmin: f32, tmax: f32) -> Option<f32> {
    let denom = n.dot(ray.dir);
    if denom == 0.0 {
        return None;
    }
    let t = -(n.dot(ray.origin) + m) / denom;
    (t > tmin && t < tmax).then_some(t)
}

/// The infinite plane through `point` with normal `normal` (uv: coordinates in units of
/// `size` along the tessellation's tangent pair, (0.5, 0.5) at `point`).
pub fn intersect_shape(ray: &Ray, point: Vec3, normal: Vec3, size: f32, tmin: f32, tmax: f32) -> Option<SurfaceHit> {
    let n = normal.normalize();
    let t = intersect_t(ray, n, -n.dot(point), tmin, tmax)?;
    let (tu, tv) = n.any_orthonormal_pair();
    let mut p = ray.at(t);
    p -= n * (n.dot(p - point)); // project onto the plane
    let rel = p - point;
    let uv = Vec2::new(rel.dot(tu) / size + 0.5, rel.dot(tv) / size + 0.5);
    Some(SurfaceHit { t, point: p, normal: n, uv, dpdu: tu * size, dpdv: tv * size, face: 0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_hits() {
        // The plane y = 1 (n = +y, m = −1).
        let r = Ray::new(Vec3::new(0.0, 3.0, 0.0), Vec3::new(1.0, -1.0, 0.0).normalize());
        let t = intersect_t(&r, Vec3::Y, -1.0, 0.0, f32::INFINITY).unwrap();
        assert!((r.at(t) - Vec3::new(2.0, 1.0, 0.0)).length() < 1e-5);
        assert!(intersect_t(&Ray::new(Vec3::Y * 3.0, Vec3::X), Vec3::Y, -1.0, 0.0, 1e9).is_none(), "parallel");
        assert!(intersect_t(&Ray::new(Vec3::Y * 3.0, Vec3::Y), Vec3::Y, -1.0, 0.0, 1e9).is_none(), "behind");
        let h = intersect_shape(&r, Vec3::Y, Vec3::Y * 2.0, 4.0, 0.0, f32::INFINITY).unwrap();
        assert!((h.normal - Vec3::Y).length() < 1e-6 && h.point.y == 1.0);
    }

    #[test]
    fn grazing_and_far_rays_land_on_the_plane() {
        for k in 1..20 {
            let slope = 10f32.powi(-k / 3);
            let r = Ray::new(Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, -slope, 0.0).normalize());
            let h = intersect_shape(&r, Vec3::ZERO, Vec3::Y, 1.0, 0.0, f32::INFINITY).unwrap();
            assert!(h.point.y.abs() < 1e-6, "slope {slope}");
            assert!(((h.point.x - 1.0 / slope) / (1.0 / slope)).abs() < 1e-3);
        }
    }
}
