//! Ray–polygon intersection (notes: plane hit, then inside test).
//!
//! The polygon's plane n·x + m = 0 has Newell's normal n = Σ (vᵢ − vᵢ₊₁) × (vᵢ + vᵢ₊₁) / 2
//! (robust for non-planar input and any vertex count) and m = −n·v₀. After the plane hit p,
//! the polygon and p are projected onto the coordinate plane that drops n's largest
//! component, and the crossing-number test counts the edges a ray from p along +u crosses:
//! p is inside when the count is odd (works for concave polygons too).

use super::{plane, SurfaceHit};
use crate::geometry::Ray;
use crate::math::{Vec2, Vec3};

/// Newell's normal of a polygon (not normalized; its length is twice the area for planar
/// polygons).
pub fn newell_normal(vertices: &[Vec3]) -> Vec3 {
    let mut n = Vec3::ZERO;
    for (i, a) in vertices.iter().enumerate() {
        let b = vertices[(i + 1) % vertices.len()];
        n += Vec3::new((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    n
}

/// The crossing-number test of a 2D point against a 2D polygon.
pub fn inside_2d(p: Vec2, poly: impl Iterator<Item = Vec2> + Clone) -> bool {
    let mut inside = false;
    let mut prev = poly.clone().last();
    for b in poly {
        let Some(a) = prev else { return false };
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if p.x < x {
                inside = !inside;
            }
        }
        prev = Some(b);
    }
    inside
}

/// The hit of `ray` with the polygon `vertices` (at least 3, in order), `tmin < t < tmax`.
/// The front side faces Newell's normal (counter-clockwise seen from the front); uv are the
/// two projected coordinates.
pub fn intersect(ray: &Ray, vertices: &[Vec3], tmin: f32, tmax: f32) -> Option<SurfaceHit> {
    if vertices.len() < 3 {
        return None;
    }
    let n = newell_normal(vertices).try_normalize()?;
    let t = plane::intersect_t(ray, n, -n.dot(vertices[0]), tmin, tmax)?;
    let p = ray.at(t);
    let a = n.abs();
    let (i, j) = if a.x >= a.y && a.x >= a.z {
        (1, 2)
    } else if a.y >= a.z {
        (2, 0)
    } else {
        (0, 1)
    };
    let proj = |v: Vec3| Vec2::new(v[i], v[j]);
    if !inside_2d(proj(p), vertices.iter().map(|v| proj(*v))) {
        return None;
    }
    let (mut du, mut dv) = (Vec3::ZERO, Vec3::ZERO);
    du[i] = 1.0;
    dv[j] = 1.0;
    Some(SurfaceHit { t, point: p, normal: n, uv: proj(p), dpdu: du, dpdv: dv, face: 0 })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::intersect::test_util::Lcg;

    #[test]
    fn concave_polygon() {
        // An L shape in the z = 0 plane.
        let l = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(2.0, 1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(1.0, 2.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
        ];
        let shoot = |x: f32, y: f32| intersect(&Ray::new(Vec3::new(x, y, 3.0), -Vec3::Z), &l, 0.0, f32::INFINITY);
        let h = shoot(0.5, 1.5).unwrap();
        assert!((h.t - 3.0).abs() < 1e-6 && (h.normal - Vec3::Z).length() < 1e-6);
        assert!(shoot(1.5, 0.5).is_some());
        assert!(shoot(1.5, 1.5).is_none(), "the notch");
        assert!(shoot(-0.1, 0.5).is_none());
    }

    #[test]
    fn matches_a_brute_force_triangle_fan() {
        // A convex hexagon against point-in-triangle tests of its fan.
        let hex: Vec<Vec3> = (0..6)
            .map(|k| {
                let a = k as f32 * std::f32::consts::TAU / 6.0;
                Vec3::new(a.cos(), 0.5, a.sin())
            })
            .rev()
            .collect();
        let mut rng = Lcg(3);
        for _ in 0..2000 {
            let (x, z) = (rng.range(-1.2, 1.2), rng.range(-1.2, 1.2));
            let r = Ray::new(Vec3::new(x, 2.0, z), -Vec3::Y);
            let hit = intersect(&r, &hex, 0.0, f32::INFINITY);
            let p = Vec2::new(x, z);
            let brute = (1..5).any(|k| {
                let [a, b, c] = [hex[0], hex[k], hex[k + 1]].map(|v| Vec2::new(v.x, v.z));
                let s = |u: Vec2, v: Vec2| (v - u).perp_dot(p - u);
                let (d0, d1, d2) = (s(a, b), s(b, c), s(c, a));
                (d0 >= 0.0 && d1 >= 0.0 && d2 >= 0.0) || (d0 <= 0.0 && d1 <= 0.0 && d2 <= 0.0)
            });
            // Skip points within float noise of an edge.
            let edge_dist = (0..6)
                .map(|k| {
                    let (a, b) = (Vec2::new(hex[k].x, hex[k].z), Vec2::new(hex[(k + 1) % 6].x, hex[(k + 1) % 6].z));
                    ((b - a).perp_dot(p - a) / (b - a).length()).abs()
                })
                .fold(f32::INFINITY, f32::min);
            if edge_dist > 1e-4 {
                assert_eq!(hit.is_some(), brute, "{p}");
            }
            if let Some(h) = hit {
                assert!((h.t - 1.5).abs() < 1e-6 && (h.normal - Vec3::Y).length() < 1e-5);
            }
        }
    }
}
