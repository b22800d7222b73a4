//! Emitters: the pieces of an area light's surface, in world space, with the routines that
//! sample a point on them as seen from a shading point and give that sample's density.
//!
//! Densities are per unit solid angle at the shading point, the measure the integrators
//! combine (multiple importance sampling compares them with the BSDF's). A sphere seen from
//! outside is sampled uniformly within the cone it subtends (pbrt-v4's `Sphere::Sample`),
//! the rest uniformly by area: triangles, parallelograms (quads and box faces), ellipses
//! (disks under the object's transform) and ellipsoids (spheres under a non-uniform scale,
//! through the area scale of the transform: dA' = |det M| ‖M⁻ᵀ n̂‖ dA, Nanson's formula).
//! An area density p_A becomes p_A d² / |cos θ'| per solid angle, θ' the angle between the
//! emitter's normal and the direction back to the shading point.

use crate::math::{Mat3, Mat4, Vec2, Vec3};
use crate::sampling::warp;

/// The shape of one emitter, world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EmitterShape {
    /// A sphere, emitting outwards.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: f32,
    },
    /// The image of the unit-radius object sphere at `center_object` of radius
    /// `radius_object` under a transform that is not a similarity.
    Ellipsoid {
        /// World from object.
        world_from_object: Mat4,
        /// Object from world.
        object_from_world: Mat4,
        /// The normal matrix M⁻ᵀ.
        normal_matrix: Mat3,
        /// |det M|.
        det: f32,
        /// The sphere's centre, object space.
        center: Vec3,
        /// Its radius, object space.
        radius: f32,
    },
    /// A triangle p0 + s e1 + t e2 (s, t ≥ 0, s + t ≤ 1); front e1 × e2.
    Triangle {
        /// First vertex.
        p0: Vec3,
        /// p1 − p0.
        e1: Vec3,
        /// p2 − p0.
        e2: Vec3,
    },
    /// A parallelogram corner + s eu + t ev (s, t ∈ [0, 1]); front eu × ev.
    Parallelogram {
        /// One corner.
        corner: Vec3,
        /// First edge.
        eu: Vec3,
        /// Second edge.
        ev: Vec3,
    },
    /// An ellipse centre + x a + y b (x² + y² ≤ 1); front a × b.
    Ellipse {
        /// Centre.
        center: Vec3,
        /// First semi-axis.
        a: Vec3,
        /// Second semi-axis.
        b: Vec3,
    },
}

/// One emitting surface of an area light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Emitter {
    /// Where it is.
    pub shape: EmitterShape,
    /// The radiance leaving its front side (linear RGB).
    pub radiance: Vec3,
    /// Its area (an estimate for ellipsoids).
    pub area: f32,
    /// The object it belongs to.
    pub object: u32,
}

/// A point sampled on an emitter, seen from a shading point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmitterSample {
    /// The point, world space.
    pub point: Vec3,
    /// The emitter's unit front normal there.
    pub normal: Vec3,
    /// Unit direction from the shading point to the sampled point.
    pub to_light: Vec3,
    /// Distance from the shading point to the sampled point.
    pub distance: f32,
    /// Density of the sample per unit solid angle at the shading point.
    pub pdf: f32,
    /// The radiance arriving from it (zero when the shading point sees its back).
    pub radiance: Vec3,
}

impl Emitter {
    /// An emitter of radiance `radiance` on `shape`, part of `object`.
    pub fn new(shape: EmitterShape, radiance: Vec3, object: u32) -> Self {
        let area = match shape {
            EmitterShape::Sphere { radius, .. } => 4.0 * std::f32::consts::PI * radius * radius,
            EmitterShape::Ellipsoid { det, radius, .. } => {
                4.0 * std::f32::consts::PI * radius * radius * det.powf(2.0 / 3.0)
            }
            EmitterShape::Triangle { e1, e2, .. } => 0.5 * e1.cross(e2).length(),
            EmitterShape::Parallelogram { eu, ev, .. } => eu.cross(ev).length(),
            EmitterShape::Ellipse { a, b, .. } => std::f32::consts::PI * a.cross(b).length(),
        };
        Self { shape, radiance, area, object }
    }

    /// The power the emitter sends out, up to a constant factor (luminance × area): the weight
    /// of choosing it among the lights.
    pub fn power(&self) -> f32 {
        super::luminance(self.radiance).max(0.0) * self.area
    }

    /// A point on the emitter for the uniform numbers `u`, seen from `from`; `None` where no
    /// point can be sampled (degenerate shapes, `from` on the surface).
    pub fn sample(&self, from: Vec3, u: Vec2) -> Option<EmitterSample> {
        match self.shape {
            EmitterShape::Sphere { center, radius } => {
                let to_center = center - from;
                let d2 = to_center.length_squared();
                let r2 = radius * radius;
                if d2 <= r2 * 1.0001 {
                    // Inside (or on) the sphere: uniform by area.
                    let n = warp::sphere(u);
                    return self.finish(from, center + n * radius, n, 1.0 / self.area);
                }
                let d = d2.sqrt();
                let sin2 = r2 / d2;
                let cos_max = (1.0 - sin2).max(0.0).sqrt();
                // Uniform in the cone, written with 1 − cos θ_max = sin²/(1 + cos) so that a
                // far, small sphere (cos θ_max rounding to 1) keeps its precision.
                let one_minus_cos = sin2 / (1.0 + cos_max);
                let x = u.x * one_minus_cos; // 1 − cos θ
                let sin_theta = (x * (2.0 - x)).max(0.0).sqrt();
                let (sp, cp) = (2.0 * std::f32::consts::PI * u.y).sin_cos();
                let local = Vec3::new(cp * sin_theta, sp * sin_theta, 1.0 - x);
                let frame = warp::Frame::from_normal(to_center / d);
                let w = frame.world_from_local(local);
                // The cone's direction meets the sphere (nearest root); at the cone's rim, the
                // tangent point.
                let b = w.dot(to_center);
                let disc = (b * b - (d2 - r2)).max(0.0);
                let t = b - disc.sqrt();
                let point = from + w * t;
                let normal = (point - center).normalize_or(-w);
                let pdf = 1.0 / (2.0 * std::f32::consts::PI * one_minus_cos);
                Some(EmitterSample { point, normal, to_light: w, distance: t, pdf, radiance: self.radiance })
            }
            EmitterShape::Ellipsoid { world_from_object, normal_matrix, det, center, radius, .. } => {
                let n_object = warp::sphere(u);
                let point = world_from_object.transform_point3(center + n_object * radius);
                let m = normal_matrix * n_object;
                let scale = det * m.length();
                let pdf_area = 1.0 / (4.0 * std::f32::consts::PI * radius * radius * scale);
                self.finish(from, point, m.normalize_or(n_object), pdf_area)
            }
            EmitterShape::Triangle { p0, e1, e2 } => {
                let b = warp::triangle(u);
                self.finish(from, p0 + e1 * b.x + e2 * b.y, e1.cross(e2).normalize_or(Vec3::Z), 1.0 / self.area)
            }
            EmitterShape::Parallelogram { corner, eu, ev } => {
                self.finish(from, corner + eu * u.x + ev * u.y, eu.cross(ev).normalize_or(Vec3::Z), 1.0 / self.area)
            }
            EmitterShape::Ellipse { center, a, b } => {
                let p = warp::disk(u);
                self.finish(from, center + a * p.x + b * p.y, a.cross(b).normalize_or(Vec3::Z), 1.0 / self.area)
            }
        }
    }

    /// A point on the emitter by area for the uniform numbers `u` (as light tracing starts
    /// its paths): the point, the unit front normal there and the density per unit area.
    /// Uniform for every shape but the ellipsoid, whose density is that of the uniform object
    /// sphere through the transform's area scale (exact, by Nanson's formula).
    pub fn sample_position(&self, u: Vec2) -> (Vec3, Vec3, f32) {
        match self.shape {
            EmitterShape::Sphere { center, radius } => {
                let n = warp::sphere(u);
                (center + n * radius, n, 1.0 / self.area)
            }
            EmitterShape::Ellipsoid { world_from_object, normal_matrix, det, center, radius, .. } => {
                let n_object = warp::sphere(u);
                let point = world_from_object.transform_point3(center + n_object * radius);
                let m = normal_matrix * n_object;
                let pdf_area = 1.0 / (4.0 * std::f32::consts::PI * radius * radius * det * m.length());
                (point, m.normalize_or(n_object), pdf_area)
            }
            EmitterShape::Triangle { p0, e1, e2 } => {
                let b = warp::triangle(u);
                (p0 + e1 * b.x + e2 * b.y, e1.cross(e2).normalize_or(Vec3::Z), 1.0 / self.area)
            }
            EmitterShape::Parallelogram { corner, eu, ev } => {
                (corner + eu * u.x + ev * u.y, eu.cross(ev).normalize_or(Vec3::Z), 1.0 / self.area)
            }
            EmitterShape::Ellipse { center, a, b } => {
                let p = warp::disk(u);
                (center + a * p.x + b * p.y, a.cross(b).normalize_or(Vec3::Z), 1.0 / self.area)
            }
        }
    }

    /// An area sample turned into a solid-angle one.
    #[inline]
    fn finish(&self, from: Vec3, point: Vec3, normal: Vec3, pdf_area: f32) -> Option<EmitterSample> {
        let d = point - from;
        let d2 = d.length_squared();
        if !(d2 > 0.0 && pdf_area.is_finite() && pdf_area > 0.0) {
            return None;
        }
        let distance = d2.sqrt();
        let to_light = d / distance;
        let cos = -normal.dot(to_light);
        if cos.abs() <= 1e-7 {
            return None;
        }
        let radiance = if cos > 0.0 { self.radiance } else { Vec3::ZERO };
        Some(EmitterSample { point, normal, to_light, distance, pdf: pdf_area * d2 / cos.abs(), radiance })
    }

    /// The density per solid angle at `from` with which [`Emitter::sample`] picks `point`
    /// (on the emitter, with front normal `normal`).
    pub fn pdf(&self, from: Vec3, point: Vec3, normal: Vec3) -> f32 {
        let d = point - from;
        let d2 = d.length_squared();
        if d2 <= 0.0 {
            return 0.0;
        }
        let pdf_area = match self.shape {
            EmitterShape::Sphere { center, radius } => {
                let to_center = center - from;
                let (c2, r2) = (to_center.length_squared(), radius * radius);
                if c2 > r2 * 1.0001 {
                    let sin2 = r2 / c2;
                    let cos_max = (1.0 - sin2).max(0.0).sqrt();
                    return 1.0 / (2.0 * std::f32::consts::PI * (sin2 / (1.0 + cos_max)));
                }
                1.0 / self.area
            }
            EmitterShape::Ellipsoid { object_from_world, normal_matrix, det, center, radius, .. } => {
                let n_object = (object_from_world.transform_point3(point) - center).normalize_or(Vec3::Z);
                1.0 / (4.0 * std::f32::consts::PI * radius * radius * det * (normal_matrix * n_object).length())
            }
            EmitterShape::Triangle { .. } | EmitterShape::Parallelogram { .. } | EmitterShape::Ellipse { .. } => {
                1.0 / self.area
            }
        };
        let cos = normal.dot(d / d2.sqrt()).abs();
        if cos <= 1e-7 {
            return 0.0;
        }
        pdf_area * d2 / cos
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Sampler;

    /// The solid angle ∫ dω over the emitter's samples, E[1/pdf], against `expected`.
    fn solid_angle(e: &Emitter, from: Vec3, n: u32) -> f32 {
        let mut sum = 0.0f64;
        for i in 0..n {
            let u = Sampler::Sobol.sample_2d(7, [0, 0], i, 0);
            if let Some(s) = e.sample(from, u) {
                sum += 1.0 / s.pdf as f64;
                let back = e.pdf(from, s.point, s.normal);
                assert!((back - s.pdf).abs() <= 2e-3 * s.pdf, "{:?}: pdf {} vs {}", e.shape, back, s.pdf);
            }
        }
        (sum / n as f64) as f32
    }

    #[test]
    fn sphere_cone_sampling_covers_the_subtended_solid_angle() {
        let e = Emitter::new(EmitterShape::Sphere { center: Vec3::new(0.0, 0.0, -3.0), radius: 1.0 }, Vec3::ONE, 0);
        let cos_max = (1.0f32 - 1.0 / 9.0).sqrt();
        let expected = 2.0 * std::f32::consts::PI * (1.0 - cos_max);
        let got = solid_angle(&e, Vec3::ZERO, 4096);
        assert!((got - expected).abs() < 1e-4 * expected.max(1.0), "{got} vs {expected}");
    }

    #[test]
    fn a_far_small_sphere_is_sampled_without_losing_its_cone() {
        // sin² θ_max = 10⁻¹⁰: cos θ_max rounds to 1 in f32.
        let e = Emitter::new(EmitterShape::Sphere { center: Vec3::new(0.0, 1e5, 0.0), radius: 1.0 }, Vec3::ONE, 0);
        let expected = std::f32::consts::PI * 1e-10; // 2π (1 − cos θ_max) ≈ π sin² θ_max
        let got = solid_angle(&e, Vec3::ZERO, 256);
        assert!((got - expected).abs() < 1e-3 * expected, "{got} vs {expected}");
    }

    #[test]
    fn quad_solid_angle_matches_the_analytic_value() {
        // A square of side a centred at height h above the point: Ω = 4 asin(a² / (a² + 4h²))
        // (a = 2, h = 1).
        let e = Emitter::new(
            EmitterShape::Parallelogram {
                corner: Vec3::new(-1.0, 1.0, -1.0),
                eu: Vec3::new(2.0, 0.0, 0.0),
                ev: Vec3::new(0.0, 0.0, 2.0),
            },
            Vec3::ONE,
            0,
        );
        let expected = 4.0 * (4.0f32 / (4.0 + 4.0)).asin();
        let got = solid_angle(&e, Vec3::ZERO, 1 << 14);
        assert!((got - expected).abs() < 0.01 * expected, "{got} vs {expected}");
        // The front faces down (eu × ev = −4y): the point below sees it lit.
        let s = e.sample(Vec3::ZERO, Vec2::splat(0.5)).unwrap();
        assert_eq!(s.radiance, Vec3::ONE);
        let above = e.sample(Vec3::new(0.0, 2.0, 0.0), Vec2::splat(0.5)).unwrap();
        assert_eq!(above.radiance, Vec3::ZERO, "one-sided");
    }

    #[test]
    fn ellipsoid_area_density_matches_the_sphere_under_uniform_scale() {
        // A sphere scaled by 2 through the general path equals the world sphere's area density.
        let m = Mat4::from_scale(Vec3::splat(2.0));
        let e = Emitter::new(
            EmitterShape::Ellipsoid {
                world_from_object: m,
                object_from_world: m.inverse(),
                normal_matrix: Mat3::from_mat4(m).inverse().transpose(),
                det: 8.0,
                center: Vec3::ZERO,
                radius: 1.0,
            },
            Vec3::ONE,
            0,
        );
        assert!((e.area - 16.0 * std::f32::consts::PI).abs() < 1e-3);
        // Seen from outside, E[1/pdf] is the visible solid angle plus the back (hidden) half's:
        // compare the area form against integrating cos/d² over the sphere instead.
        let from = Vec3::new(0.0, 0.0, 10.0);
        let sphere = Emitter::new(EmitterShape::Sphere { center: Vec3::ZERO, radius: 2.0 }, Vec3::ONE, 0);
        let _ = solid_angle(&e, from, 1024); // consistency of sample and pdf
        let lit: f32 = (0..4096)
            .filter_map(|i| e.sample(from, Sampler::Sobol.sample_2d(3, [0, 0], i, 0)))
            .filter(|s| s.radiance != Vec3::ZERO)
            .map(|s| 1.0 / s.pdf)
            .sum::<f32>()
            / 4096.0;
        let expected = solid_angle(&sphere, from, 1024);
        assert!((lit - expected).abs() < 0.02 * expected, "{lit} vs {expected}");
    }

    #[test]
    fn position_samples_cover_the_area() {
        // E[1/p_A] is the area, for every shape (the ellipsoid's exactly, not its estimate).
        let m = Mat4::from_scale(Vec3::new(1.0, 2.0, 3.0));
        let shapes = [
            EmitterShape::Sphere { center: Vec3::ONE, radius: 0.5 },
            EmitterShape::Triangle { p0: Vec3::ZERO, e1: Vec3::X, e2: Vec3::Y * 3.0 },
            EmitterShape::Parallelogram { corner: Vec3::ZERO, eu: Vec3::X * 2.0, ev: Vec3::new(0.5, 1.0, 0.0) },
            EmitterShape::Ellipse { center: Vec3::ZERO, a: Vec3::X * 2.0, b: Vec3::Z },
            EmitterShape::Ellipsoid {
                world_from_object: m,
                object_from_world: m.inverse(),
                normal_matrix: Mat3::from_mat4(m).inverse().transpose(),
                det: 6.0,
                center: Vec3::ZERO,
                radius: 1.0,
            },
        ];
        // The ellipsoid of semi-axes 1, 2, 3: 48.88 (Knud Thomsen's formula is within 1.1 %;
        // this is the exact value by numerical integration).
        let exact = [std::f32::consts::PI, 1.5, 2.0, 2.0 * std::f32::consts::PI, 48.8821];
        for (shape, area) in shapes.into_iter().zip(exact) {
            let e = Emitter::new(shape, Vec3::ONE, 0);
            let n = 1 << 14;
            let sum: f64 = (0..n)
                .map(|i| {
                    let (p, normal, pdf) = e.sample_position(Sampler::Sobol.sample_2d(5, [0, 0], i, 0));
                    assert!((normal.length() - 1.0).abs() < 1e-4 && p.is_finite());
                    1.0 / f64::from(pdf)
                })
                .sum();
            let got = (sum / f64::from(n)) as f32;
            assert!((got - area).abs() < 2e-3 * area, "{shape:?}: {got} vs {area}");
        }
    }

    #[test]
    fn triangle_and_ellipse_samples_lie_on_them() {
        let t = Emitter::new(EmitterShape::Triangle { p0: Vec3::ZERO, e1: Vec3::X, e2: Vec3::Y }, Vec3::ONE, 0);
        assert!((t.area - 0.5).abs() < 1e-6);
        let e = Emitter::new(EmitterShape::Ellipse { center: Vec3::ZERO, a: Vec3::X * 2.0, b: Vec3::Y }, Vec3::ONE, 0);
        assert!((e.area - 2.0 * std::f32::consts::PI).abs() < 1e-5);
        for i in 0..256 {
            let u = Sampler::Random.sample_2d(1, [0, 0], i, 0);
            let s = t.sample(Vec3::new(0.2, 0.2, 1.0), u).unwrap();
            assert!(s.point.z.abs() < 1e-6 && s.point.x >= 0.0 && s.point.y >= 0.0 && s.point.x + s.point.y <= 1.0001);
            let s = e.sample(Vec3::new(0.0, 0.0, 1.0), u).unwrap();
            assert!((s.point.x / 2.0).powi(2) + s.point.y.powi(2) <= 1.0001);
        }
    }
}
