//! Ray–box intersection by slabs (Kay and Kajiya): for each axis the ray is inside the
//! slab min ≤ x ≤ max for t between (min − o)/d and (max − o)/d; the box is the
//! intersection of the three intervals [t_near, t_far]. The hit is t_near, or t_far when
//! the origin is inside; its face is the slab that set it.

use super::SurfaceHit;
use crate::geometry::Ray;
use crate::math::{Vec2, Vec3};

/// The interval [t_near, t_far] of the ray inside the box and the axes that set each end,
/// or `None` when the intervals do not overlap. Division by a zero direction component
/// gives ±∞, which the min/max handle (NaN from 0·∞ is avoided by the ordering).
#[inline]
pub fn slab_interval(ray: &Ray, min: Vec3, max: Vec3) -> Option<(f32, usize, f32, usize)> {
    let inv = ray.dir.recip();
    let (mut tn, mut tf) = (f32::NEG_INFINITY, f32::INFINITY);
    let (mut an, mut af) = (0, 0);
    for k in 0..3 {
        let (a, b) = ((min[k] - ray.origin[k]) * inv[k], (max[k] - ray.origin[k]) * inv[k]);
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        // NaN (0 · ∞, origin on the slab plane of a parallel ray) keeps the old bounds.
        if lo > tn {
            tn = lo;
            an = k;
        }
        if hi < tf {
            tf = hi;
            af = k;
        }
    }
    (tn <= tf).then_some((tn, an, tf, af))
}

/// The hit of `ray` with the box, `tmin < t < tmax`. uv are the two other coordinates of the
/// face, normalized to [0, 1].
pub fn intersect(ray: &Ray, min: Vec3, max: Vec3, tmin: f32, tmax: f32) -> Option<SurfaceHit> {
    let (tn, an, tf, af) = slab_interval(ray, min, max)?;
    let (t, axis) = if tn > tmin && tn < tmax {
        (tn, an)
    } else if tf > tmin && tf < tmax {
        (tf, af)
    } else {
        return None;
    };
    let mut p = ray.at(t);
    let mid = (min[axis] + max[axis]) * 0.5;
    let positive = p[axis] > mid;
    p[axis] = if positive { max[axis] } else { min[axis] };
    let p = p.clamp(min, max);
    let mut normal = Vec3::ZERO;
    normal[axis] = if positive { 1.0 } else { -1.0 };
    let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
    let e = max - min;
    let uv = Vec2::new((p[i] - min[i]) / e[i], (p[j] - min[j]) / e[j]);
    let (mut dpdu, mut dpdv) = (Vec3::ZERO, Vec3::ZERO);
    dpdu[i] = e[i];
    dpdv[j] = e[j];
    let face = (2 * axis + usize::from(!positive)) as u32;
    Some(SurfaceHit { t, point: p, normal, uv, dpdu, dpdv, face })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::intersect::test_util::Lcg;

    #[test]
    fn faces_and_inside() {
        let (lo, hi) = (Vec3::new(-1.0, -2.0, -3.0), Vec3::new(1.0, 2.0, 3.0));
        let h = intersect(&Ray::new(Vec3::new(5.0, 0.5, 0.5), -Vec3::X), lo, hi, 0.0, 1e9).unwrap();
        assert!((h.t - 4.0).abs() < 1e-6 && h.normal == Vec3::X && h.face == 0);
        let h = intersect(&Ray::new(Vec3::new(0.0, 0.0, -9.0), Vec3::Z), lo, hi, 0.0, 1e9).unwrap();
        assert!((h.t - 6.0).abs() < 1e-6 && h.normal == -Vec3::Z && h.face == 5);
        let h = intersect(&Ray::new(Vec3::ZERO, Vec3::Y), lo, hi, 0.0, 1e9).unwrap();
        assert!((h.t - 2.0).abs() < 1e-6 && h.normal == Vec3::Y, "from inside: the exit");
        assert!(intersect(&Ray::new(Vec3::new(5.0, 2.5, 0.0), -Vec3::X), lo, hi, 0.0, 1e9).is_none());
        // Axis-parallel ray exactly in a face plane does not produce NaN.
        let graze = intersect(&Ray::new(Vec3::new(5.0, 2.0, 0.0), -Vec3::X), lo, hi, 0.0, 1e9);
        assert!(graze.is_none_or(|h| h.t.is_finite()));
    }

    #[test]
    fn against_brute_force_point_tests() {
        let (lo, hi) = (Vec3::splat(-1.0), Vec3::new(1.0, 0.5, 2.0));
        let mut rng = Lcg(5);
        for _ in 0..2000 {
            let o = rng.unit() * 6.0;
            let d = (rng.vec(-1.5, 1.5) - o).normalize();
            let r = Ray::new(o, d);
            let hit = intersect(&r, lo, hi, 0.0, f32::INFINITY);
            // March the ray finely.
            let inside = |p: Vec3| p.cmpge(lo).all() && p.cmple(hi).all();
            let first = (0..4000).map(|k| k as f32 * 0.003).find(|&t| inside(r.at(t)));
            match (hit, first) {
                (Some(h), Some(t)) => assert!((h.t - t).abs() < 0.004, "{} vs {t}", h.t),
                (None, Some(t)) => {
                    // Only a sliver at an edge may be missed by the slab test's rounding.
                    assert!(!inside(r.at(t + 0.01)), "missed a box at t={t}");
                }
                (Some(h), None) => assert!(h.t.is_finite()),
                (None, None) => {}
            }
        }
    }
}
