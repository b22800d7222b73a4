//! Ray–quad (parallelogram) intersection: p = corner + s·edge_u + t·edge_v, s, t ∈ [0, 1].
//!
//! With the plane normal N = edge_u × edge_v, the plane hit p gives the coordinates
//! s = ((p − corner) × edge_v)·N / N·N and t = (edge_u × (p − corner))·N / N·N (the
//! components of p − corner along the edges, exact for non-orthogonal edges).

use super::{plane, SurfaceHit};
use crate::geometry::Ray;
use crate::math::{Vec2, Vec3};

/// The hit of `ray` with the parallelogram, `tmin < t < tmax`; uv = (s, t), the front side
/// facing edge_u × edge_v.
pub fn intersect(ray: &Ray, corner: Vec3, edge_u: Vec3, edge_v: Vec3, tmin: f32, tmax: f32) -> Option<SurfaceHit> {
    let nn = edge_u.cross(edge_v);
    let len2 = nn.length_squared();
    if len2 <= 0.0 {
        return None;
    }
    let t = plane::intersect_t(ray, nn, -nn.dot(corner), tmin, tmax)?;
    let p = ray.at(t);
    let rel = p - corner;
    let s = rel.cross(edge_v).dot(nn) / len2;
    let v = edge_u.cross(rel).dot(nn) / len2;
    if !(0.0..=1.0).contains(&s) || !(0.0..=1.0).contains(&v) {
        return None;
    }
    let point = corner + edge_u * s + edge_v * v;
    Some(SurfaceHit { t, point, normal: nn / len2.sqrt(), uv: Vec2::new(s, v), dpdu: edge_u, dpdv: edge_v, face: 0 })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::intersect::test_util::Lcg;

    #[test]
    fn skewed_quad_coordinates() {
        let (c, eu, ev) = (Vec3::new(1.0, 0.0, 0.0), Vec3::new(2.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0));
        let mut rng = Lcg(11);
        for _ in 0..500 {
            let (s, v) = (rng.range(-0.2, 1.2), rng.range(-0.2, 1.2));
            let target = c + eu * s + ev * v;
            let r = Ray::new(target + Vec3::new(0.3, -0.2, 4.0), Vec3::new(-0.3, 0.2, -4.0));
            let hit = intersect(&r, c, eu, ev, 0.0, f32::INFINITY);
            let inside = (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&v);
            let margin = [s, 1.0 - s, v, 1.0 - v].iter().map(|x| x.abs()).fold(f32::INFINITY, f32::min);
            if margin > 1e-4 {
                assert_eq!(hit.is_some(), inside, "{s} {v}");
            }
            if let Some(h) = hit {
                assert!((h.t - 1.0).abs() < 1e-5 && (h.uv - Vec2::new(s, v)).length() < 1e-4);
                assert!((h.normal - Vec3::Z).length() < 1e-6);
            }
        }
    }
}
