//! The empirical illumination model of the notes ("Illumination").
//!
//! I_total = I_ambient + Σ_lights (I_diffuse + I_specular) + emission, with, per light of
//! colour × intensity L (times its attenuation and spot factor):
//!
//! - I_ambient = surface_a · light_a (for every ambient light),
//! - I_diffuse = surface_d · L · max(n̂·l̂, 0),
//! - I_specular = surface_s · L · (v̂·r̂)^n_shiny, r̂ = 2(n̂·l̂)n̂ − l̂ (Phong), or
//!   surface_s · L · (n̂·Ĥ)^n_shiny, Ĥ = (l̂ + v̂)/‖l̂ + v̂‖ (Blinn); only where n̂·l̂ > 0.
//!
//! Here l̂ points from the surface **towards** the light (`to_light`). The notes write the
//! point-light direction as (p − p_l)/‖p − p_l‖, which points away from the light; the
//! diffuse and specular terms need (p_l − p)/‖p_l − p‖, which is what we use.
//! v̂ (`to_eye`) points from the surface towards the viewer.
//!
//! Point and spot lights attenuate by 1/(k_c + k_l d + k_q d²); with a finite `range` they
//! are also windowed by clamp(1 − (d/range)⁴, 0, 1)² (glTF's recommendation) so they reach
//! exactly zero there. Spot lights scale by smoothstep(cos θ_outer, cos θ_inner, cos θ).

use super::SpecularModel;
use crate::math::approx::{exp2_approx, log2_approx};
use crate::math::Vec3;
use crate::scene::Light;

/// The geometric inputs of illumination at one point.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint {
    /// Position, world space.
    pub position: Vec3,
    /// Unit shading normal, world space, facing the viewer's side.
    pub normal: Vec3,
    /// Unit vector from the point towards the viewer.
    pub to_eye: Vec3,
}

/// The reflectances at one point, after textures and vertex colours are applied.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceMaterial {
    /// surface_a.
    pub ambient: Vec3,
    /// surface_d.
    pub diffuse: Vec3,
    /// surface_s.
    pub specular: Vec3,
    /// n_shiny.
    pub shininess: f32,
    /// Emitted radiance, added unlit.
    pub emission: Vec3,
}

impl SurfaceMaterial {
    /// The reflectances of `material` at a point of vertex colour `vertex_color` (which
    /// multiplies the ambient and diffuse colours; `Vec3::ONE` for none).
    #[inline]
    pub fn new(material: &crate::scene::Material, vertex_color: Vec3) -> Self {
        Self {
            ambient: material.ambient * vertex_color,
            diffuse: material.diffuse * vertex_color,
            specular: material.specular,
            shininess: material.shininess,
            emission: material.emission,
        }
    }
}

/// Answers whether a light reaches a point: shadow maps in the rasterizer, shadow rays in
/// the ray tracer.
pub trait Occluder {
    /// The fraction in [0, 1] of light `light_index` that reaches `position`.
    fn visibility(&self, light_index: usize, position: Vec3, to_light: Vec3, light_distance: f32) -> f32;
}

/// Every light reaches every point.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoOcclusion;

impl Occluder for NoOcclusion {
    #[inline]
    fn visibility(&self, _: usize, _: Vec3, _: Vec3, _: f32) -> f32 {
        1.0
    }
}

/// Unit direction towards the light, distance to it (∞ for directional lights) and the
/// light's radiance-like strength at the point, or `None` for ambient lights and points the
/// light cannot reach (outside a spot cone or beyond its range).
#[inline(always)]
pub fn incident(light: &Light, p: Vec3) -> Option<(Vec3, f32, Vec3)> {
    match light {
        Light::Ambient { .. } | Light::Area { .. } => None,
        &Light::Directional { direction, color, intensity } => Some((-direction, f32::INFINITY, color * intensity)),
        &Light::Point { position, color, intensity, attenuation, range } => {
            let d = position - p;
            let dist = d.length();
            if dist <= 0.0 || dist >= range {
                return None;
            }
            let f = attenuation.factor(dist) * range_window(dist, range);
            Some((d / dist, dist, color * (intensity * f)))
        }
        &Light::Spot { position, direction, inner_angle, outer_angle, color, intensity, attenuation, range } => {
            let d = position - p;
            let dist = d.length();
            if dist <= 0.0 || dist >= range {
                return None;
            }
            let to_light = d / dist;
            let cos_theta = (-to_light).dot(direction);
            let (c_out, c_in) = (outer_angle.cos(), inner_angle.cos());
            let cone = smoothstep(c_out, c_in, cos_theta);
            if cone <= 0.0 {
                return None;
            }
            let f = attenuation.factor(dist) * range_window(dist, range) * cone;
            Some((to_light, dist, color * (intensity * f)))
        }
    }
}

#[inline(always)]
fn range_window(d: f32, range: f32) -> f32 {
    if range.is_finite() {
        let x = d / range;
        (1.0 - x * x * x * x).clamp(0.0, 1.0).powi(2)
    } else {
        1.0
    }
}

#[inline(always)]
fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    if e1 <= e0 {
        return if x >= e0 { 1.0 } else { 0.0 };
    }
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The specular factor (before surface_s · L) for unit `n`, `to_light`, `to_eye`, where
/// n̂·l̂ > 0.
///
/// This and the small helpers it and [`incident`] call are always inlined: they sit in the
/// per-sample light loop of both renderers, and LLVM's heuristics stopped inlining them when
/// the crate's module layout changed (about 11 % of the culled 1.3M-triangle raster frame
/// went to calls; measured with `perf record` on `lambert bench`).
#[inline(always)]
pub fn specular_factor(model: SpecularModel, n: Vec3, to_light: Vec3, to_eye: Vec3, shininess: f32) -> f32 {
    let base = match model {
        SpecularModel::Phong => {
            let r = crate::shading::illumination::reflect_about(to_light, n);
            to_eye.dot(r)
        }
        SpecularModel::Blinn => {
            let h = to_light + to_eye;
            let len = h.length();
            if len <= 1e-12 {
                return 0.0;
            }
            n.dot(h) / len
        }
    };
    if base <= 0.0 {
        0.0
    } else {
        pow_unit(base, shininess)
    }
}

/// x^n for x ∈ (0, 1] and n ≥ 0, as 2^(n log₂ x) with polynomial log₂ and exp2
/// (relative error below 2·10⁻⁵ · max(1, n·|log₂ x|), far under one 8-bit step), several
/// times faster than `powf`, which dominated per-pixel lighting.
#[inline(always)]
pub fn pow_unit(x: f32, n: f32) -> f32 {
    if x >= 1.0 {
        return 1.0;
    }
    let y = n * log2_approx(x);
    if y < -126.0 {
        return 0.0;
    }
    exp2_approx(y)
}

/// r̂ = 2(n̂·l̂)n̂ − l̂: the mirror direction of `to_light` (pointing away from the surface)
/// about the normal. The ray tracer's r̂ = l̂ − 2(n̂·l̂)n̂ is the same formula for an incoming
/// ray direction l̂ (its negation).
#[inline]
pub fn reflect_about(to_light: Vec3, n: Vec3) -> Vec3 {
    2.0 * n.dot(to_light) * n - to_light
}

/// Evaluates I_total at a surface point over all lights.
#[inline]
pub fn illuminate<O: Occluder>(
    sp: &SurfacePoint,
    m: &SurfaceMaterial,
    lights: &[Light],
    model: SpecularModel,
    occluder: &O,
) -> Vec3 {
    let mut total = m.emission;
    for (i, light) in lights.iter().enumerate() {
        if let Light::Ambient { color, intensity } = light {
            total += m.ambient * *color * *intensity;
            continue;
        }
        let Some((to_light, dist, radiance)) = incident(light, sp.position) else { continue };
        let ndl = sp.normal.dot(to_light);
        if ndl <= 0.0 {
            continue;
        }
        let vis = occluder.visibility(i, sp.position, to_light, dist);
        if vis <= 0.0 {
            continue;
        }
        let mut c = m.diffuse * ndl;
        if m.specular != Vec3::ZERO {
            c += m.specular * specular_factor(model, sp.normal, to_light, sp.to_eye, m.shininess);
        }
        total += c * radiance * vis;
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Attenuation;

    fn mat(spec: f32) -> SurfaceMaterial {
        SurfaceMaterial {
            ambient: Vec3::splat(0.2),
            diffuse: Vec3::new(0.8, 0.4, 0.2),
            specular: Vec3::splat(spec),
            shininess: 16.0,
            emission: Vec3::ZERO,
        }
    }

    fn sp(n: Vec3, to_eye: Vec3) -> SurfacePoint {
        SurfacePoint { position: Vec3::ZERO, normal: n.normalize(), to_eye: to_eye.normalize() }
    }

    #[test]
    fn lambert_cosine_law() {
        for angle in [0.0f32, 0.3, 0.9, 1.4] {
            let dir = -Vec3::new(angle.sin(), angle.cos(), 0.0);
            let lights = [Light::Directional { direction: dir, color: Vec3::ONE, intensity: 2.0 }];
            let c = illuminate(&sp(Vec3::Y, Vec3::Y), &mat(0.0), &lights, SpecularModel::Blinn, &NoOcclusion);
            let expected = Vec3::new(0.8, 0.4, 0.2) * 2.0 * angle.cos();
            assert!((c - expected).length() < 1e-5, "{angle}: {c} vs {expected}");
        }
    }

    #[test]
    fn ambient_is_independent_of_geometry() {
        let lights = [Light::Ambient { color: Vec3::new(1.0, 0.5, 0.25), intensity: 1.0 }];
        for n in [Vec3::Y, Vec3::X, -Vec3::Z] {
            let c = illuminate(&sp(n, Vec3::Y), &mat(1.0), &lights, SpecularModel::Phong, &NoOcclusion);
            assert!((c - Vec3::new(0.2, 0.1, 0.05)).length() < 1e-6);
        }
    }

    #[test]
    fn light_behind_the_surface_contributes_nothing() {
        let lights = [Light::Directional { direction: Vec3::Y, color: Vec3::ONE, intensity: 1.0 }];
        let c = illuminate(&sp(Vec3::Y, Vec3::Y), &mat(1.0), &lights, SpecularModel::Blinn, &NoOcclusion);
        assert_eq!(c, Vec3::ZERO);
    }

    #[test]
    fn phong_and_blinn_peak_at_the_mirror_direction() {
        let to_light = Vec3::new(1.0, 1.0, 0.0).normalize();
        let mirror = Vec3::new(-1.0, 1.0, 0.0).normalize();
        for model in [SpecularModel::Phong, SpecularModel::Blinn] {
            let peak = specular_factor(model, Vec3::Y, to_light, mirror, 50.0);
            assert!((peak - 1.0).abs() < 1e-5, "{model}");
            let off = specular_factor(model, Vec3::Y, to_light, Vec3::new(-0.5, 1.0, 0.3).normalize(), 50.0);
            assert!(off < peak);
        }
        // Blinn's half-angle is smaller than Phong's reflection angle: a wider highlight.
        let v = Vec3::new(-0.2, 1.0, 0.5).normalize();
        assert!(
            specular_factor(SpecularModel::Blinn, Vec3::Y, to_light, v, 20.0)
                > specular_factor(SpecularModel::Phong, Vec3::Y, to_light, v, 20.0)
        );
    }

    #[test]
    fn fast_pow_matches_powf() {
        for i in 1..=1000 {
            let x = i as f32 / 1000.0;
            for n in [0.0f32, 1.0, 2.5, 8.0, 32.0, 128.0, 1000.0] {
                let (a, b) = (pow_unit(x, n), x.powf(n));
                assert!(
                    (a - b).abs() <= 2e-5 * b.max(1e-30) * (1.0 + n * x.log2().abs()) + 1e-30,
                    "{x}^{n}: {a} vs {b}"
                );
            }
        }
        assert_eq!(pow_unit(1.0, 50.0), 1.0);
        assert_eq!(pow_unit(1e-30, 100.0), 0.0);
    }

    #[test]
    fn reflection_preserves_length_and_angle() {
        let n = Vec3::new(0.3, 1.0, -0.2).normalize();
        let l = Vec3::new(0.5, 0.4, 0.9).normalize();
        let r = reflect_about(l, n);
        assert!((r.length() - 1.0).abs() < 1e-5);
        assert!((r.dot(n) - l.dot(n)).abs() < 1e-5);
    }

    #[test]
    fn point_light_falls_off_and_uses_the_direction_towards_it() {
        let light = |d: f32| Light::Point {
            position: Vec3::new(0.0, d, 0.0),
            color: Vec3::ONE,
            intensity: 1.0,
            attenuation: Attenuation::INVERSE_SQUARE,
            range: f32::INFINITY,
        };
        let m = mat(0.0);
        let near = illuminate(&sp(Vec3::Y, Vec3::Y), &m, &[light(1.0)], SpecularModel::Blinn, &NoOcclusion);
        let far = illuminate(&sp(Vec3::Y, Vec3::Y), &m, &[light(2.0)], SpecularModel::Blinn, &NoOcclusion);
        assert!((near.x / far.x - 4.0).abs() < 1e-4);
        let (to_light, dist, _) = incident(&light(3.0), Vec3::ZERO).unwrap();
        assert!((to_light - Vec3::Y).length() < 1e-6 && (dist - 3.0).abs() < 1e-6);
    }

    #[test]
    fn spot_cone_and_range() {
        let spot = Light::Spot {
            position: Vec3::new(0.0, 2.0, 0.0),
            direction: -Vec3::Y,
            inner_angle: 0.2,
            outer_angle: 0.4,
            color: Vec3::ONE,
            intensity: 1.0,
            attenuation: Attenuation::NONE,
            range: 10.0,
        };
        assert!(incident(&spot, Vec3::ZERO).is_some());
        assert!(incident(&spot, Vec3::new(2.0, 0.0, 0.0)).is_none(), "45° is outside a 0.4 rad cone");
        let far = Light::Point {
            position: Vec3::new(0.0, 20.0, 0.0),
            color: Vec3::ONE,
            intensity: 1.0,
            attenuation: Attenuation::NONE,
            range: 10.0,
        };
        assert!(incident(&far, Vec3::ZERO).is_none());
    }
}
