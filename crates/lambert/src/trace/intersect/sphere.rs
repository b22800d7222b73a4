//! Ray–sphere intersection (notes: "Ray-Sphere Intersection").
//!
//! With Δp = c − o and a unit d the notes give t = d·Δp ± √((d·Δp)² − (‖Δp‖² − r²)). For a
//! general d the roots of (d·d) t² − 2 (d·Δp) t + (‖Δp‖² − r²) = 0 are
//! t = (b ± √D)/a with a = d·d, b = d·Δp and
//!
//! D = b² − a(‖Δp‖² − r²) = a (r² − ‖Δp − (b/a) d‖²),
//!
//! the second form being the "precision improvements" of Ray Tracing Gems (ch. 7, after
//! Hearn and Baker): it subtracts two squares of the size of r² instead of two of the size of
//! ‖Δp‖², so a far sphere loses no digits. The root further from zero is q/a with
//! q = b + sign(b)√D, the other c/q (no cancellation). The hit point is projected back onto
//! the sphere, c + r (p − c)/‖p − c‖.

use super::SurfaceHit;
use crate::geometry::Ray;
use crate::math::{Vec2, Vec3};
use std::f32::consts::{PI, TAU};

/// Both roots t₀ ≤ t₁ of the ray–sphere equation, or `None` if the ray misses.
#[inline]
pub fn roots(ray: &Ray, center: Vec3, radius: f32) -> Option<(f32, f32)> {
    let a = ray.dir.length_squared();
    if a <= 0.0 {
        return None;
    }
    let dp = center - ray.origin;
    let b = ray.dir.dot(dp);
    let f = dp - (b / a) * ray.dir;
    let disc = a * (radius * radius - f.length_squared());
    if disc < 0.0 {
        return None;
    }
    let c = dp.length_squared() - radius * radius;
    let q = b + disc.sqrt().copysign(b);
    let (t0, t1) = if q == 0.0 { (0.0, 0.0) } else { (c / q, q / a) };
    Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
}

/// The nearest hit of `ray` with the sphere, `tmin < t < tmax` (the smaller root, else the
/// larger one when the origin is inside). uv follow the tessellation: u = φ/2π, v = 1 − θ/π
/// with n = (sin θ cos φ, cos θ, −sin θ sin φ).
pub fn intersect(ray: &Ray, center: Vec3, radius: f32, tmin: f32, tmax: f32) -> Option<SurfaceHit> {
    let (t0, t1) = roots(ray, center, radius)?;
    let t = if t0 > tmin && t0 < tmax {
        t0
    } else if t1 > tmin && t1 < tmax {
        t1
    } else {
        return None;
    };
    let rel = ray.at(t) - center;
    let n = rel.normalize_or(Vec3::Y);
    let point = center + n * radius;
    let theta = n.y.clamp(-1.0, 1.0).acos();
    let mut phi = (-n.z).atan2(n.x);
    if phi < 0.0 {
        phi += TAU;
    }
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    let dpdu = Vec3::new(-st * sp, 0.0, -st * cp) * (TAU * radius);
    let dpdv = Vec3::new(ct * cp, -st, -ct * sp) * (-PI * radius);
    Some(SurfaceHit { t, point, normal: n, uv: Vec2::new(phi / TAU, 1.0 - theta / PI), dpdu, dpdv, face: 0 })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::intersect::test_util::Lcg;

    #[test]
    fn head_on_and_from_inside() {
        let r = Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z);
        let h = intersect(&r, Vec3::ZERO, 1.0, 0.0, f32::INFINITY).unwrap();
        assert!((h.t - 4.0).abs() < 1e-6 && (h.normal - Vec3::Z).length() < 1e-6);
        let inside = Ray::new(Vec3::ZERO, Vec3::X);
        let h = intersect(&inside, Vec3::ZERO, 2.0, 0.0, f32::INFINITY).unwrap();
        assert!((h.t - 2.0).abs() < 1e-6 && (h.normal - Vec3::X).length() < 1e-6);
        assert!(intersect(&r, Vec3::ZERO, 1.0, 0.0, 3.9).is_none(), "beyond tmax");
        assert!(intersect(&Ray::new(Vec3::new(0.0, 1.01, 5.0), -Vec3::Z), Vec3::ZERO, 1.0, 0.0, 1e9).is_none());
    }

    #[test]
    fn non_unit_direction_keeps_the_parameter() {
        let r = Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::new(0.0, 0.0, -2.0));
        let h = intersect(&r, Vec3::ZERO, 1.0, 0.0, f32::INFINITY).unwrap();
        assert!((h.t - 2.0).abs() < 1e-6);
    }

    #[test]
    fn far_sphere_is_precise() {
        // A unit sphere 10⁶ units away: the naive ‖Δp‖² − r² form has no digit of r² left.
        let c = Vec3::new(0.0, 0.0, -1.0e6);
        for k in 0..20 {
            let y = -0.95 + 0.1 * k as f32;
            let dir = (c + Vec3::new(0.0, y, 0.0)).normalize();
            let r = Ray::new(Vec3::ZERO, dir);
            let h = intersect(&r, c, 1.0, 0.0, f32::INFINITY).expect("hits");
            let expected = 1.0e6 - (1.0 - y * y).sqrt();
            assert!((h.t - expected).abs() < 0.2, "y {y}: {} vs {expected}", h.t);
            let n = Vec3::new(0.0, y, (1.0 - y * y).sqrt());
            assert!((h.normal - n).length() < 0.1, "{} vs {n}", h.normal);
        }
    }

    #[test]
    fn grazing_rays_and_brute_force() {
        // Against a brute-force march for random rays: a hit is reported exactly where
        // the distance function changes sign.
        let mut rng = Lcg(7);
        let (c, rad) = (Vec3::new(0.3, -0.2, 0.1), 1.3);
        for _ in 0..2000 {
            let o = rng.unit() * 4.0;
            let d = (rng.vec(-1.0, 1.0) - o).normalize();
            let r = Ray::new(o, d);
            let hit = intersect(&r, c, rad, 0.0, f32::INFINITY);
            // Closest approach decides hit or miss.
            let tc = (c - o).dot(d);
            let dmin = (r.at(tc) - c).length();
            if dmin < rad * 0.999 {
                let h = hit.expect("a ray passing inside must hit");
                assert!(((r.at(h.t) - c).length() - rad).abs() < 1e-4);
                // Nothing closer: the point before t is outside.
                assert!((r.at(h.t * 0.999) - c).length() > rad - 1e-4);
            } else if dmin > rad * 1.001 {
                assert!(hit.is_none());
            }
        }
        // Tangent ray: the discriminant is zero (or nearly); never NaN.
        let tangent = Ray::new(Vec3::new(-5.0, 1.0, 0.0), Vec3::X);
        if let Some(h) = intersect(&tangent, Vec3::ZERO, 1.0, 0.0, f32::INFINITY) {
            assert!((h.t - 5.0).abs() < 1e-2 && h.normal.is_finite());
        }
    }

    #[test]
    fn uv_matches_the_tessellation() {
        // The tessellation's vertex at θ, φ has uv (φ/2π, 1 − θ/π).
        let (theta, phi) = (1.0f32, 2.0f32);
        let n = Vec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin());
        let r = Ray::new(n * 3.0, -n);
        let h = intersect(&r, Vec3::ZERO, 1.0, 0.0, f32::INFINITY).unwrap();
        assert!((h.uv - Vec2::new(phi / TAU, 1.0 - theta / PI)).length() < 1e-5);
        assert!(h.dpdu.dot(h.normal).abs() < 1e-4 && h.dpdv.dot(h.normal).abs() < 1e-4);
    }
}
