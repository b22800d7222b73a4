//! The illumination model of [`super::illumination`] for eight surface points at once.
//!
//! [`illuminate8`] evaluates I_total at the lanes of a batch: the lights are the same for
//! every lane, so each light's terms are computed for all eight points together (a
//! directional light's l̂ is one vector; point and spot lights give each lane its own l̂,
//! distance and strength through the scalar [`incident`]). Each lane's result is
//! bit-identical to [`super::illuminate`] at that point: the same operations in the same
//! order, with a lane's skipped terms (light behind the surface, occluded) masked out instead
//! of branched over. The rasterizer's fragment stage shades its fragments this way.

use super::illumination::incident;
use super::{SpecularModel, SurfaceMaterial};
use crate::math::approx::{exp2_approx, log2_approx};
use crate::math::lanes::{V3x8, F8, LANES, M8};
use crate::math::Vec3;
use crate::scene::Light;

/// The geometric inputs of illumination at eight points (see [`super::SurfacePoint`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct SurfacePoints {
    /// Positions, world space.
    pub position: V3x8,
    /// Unit shading normals.
    pub normal: V3x8,
    /// Unit vectors towards the viewer.
    pub to_eye: V3x8,
}

/// The reflectances at eight points (see [`SurfaceMaterial`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct SurfaceMaterials {
    /// surface_a.
    pub ambient: V3x8,
    /// surface_d.
    pub diffuse: V3x8,
    /// surface_s.
    pub specular: V3x8,
    /// n_shiny.
    pub shininess: F8,
    /// Emitted radiance.
    pub emission: V3x8,
}

impl SurfaceMaterials {
    /// `m` in every lane.
    #[inline(always)]
    pub fn splat(m: &SurfaceMaterial) -> Self {
        Self {
            ambient: V3x8::splat(m.ambient),
            diffuse: V3x8::splat(m.diffuse),
            specular: V3x8::splat(m.specular),
            shininess: F8::splat(m.shininess),
            emission: V3x8::splat(m.emission),
        }
    }

    /// Per lane: `a`'s where `m` is set, else `b`'s.
    #[inline(always)]
    pub fn select(m: M8, a: &Self, b: &Self) -> Self {
        Self {
            ambient: m.select3(a.ambient, b.ambient),
            diffuse: m.select3(a.diffuse, b.diffuse),
            specular: m.select3(a.specular, b.specular),
            shininess: m.select(a.shininess, b.shininess),
            emission: m.select3(a.emission, b.emission),
        }
    }

    /// Sets lane `i`.
    #[inline(always)]
    pub fn set(&mut self, i: usize, m: &SurfaceMaterial) {
        self.ambient.set(i, m.ambient);
        self.diffuse.set(i, m.diffuse);
        self.specular.set(i, m.specular);
        self.shininess.0[i] = m.shininess;
        self.emission.set(i, m.emission);
    }
}

/// [`super::illumination::pow_unit`] per lane: x^n for x ∈ (0, 1], 1 for x ≥ 1.
#[inline(always)]
fn pow_unit8(x: F8, n: F8) -> F8 {
    let y = n * x.map(log2_approx);
    let e = y.map(exp2_approx);
    let e = y.lt(F8::splat(-126.0)).select(F8::ZERO, e);
    x.ge(F8::splat(1.0)).select(F8::splat(1.0), e)
}

/// [`super::illumination::specular_factor`] per lane.
#[inline(always)]
fn specular_factor8(model: SpecularModel, n: V3x8, to_light: V3x8, to_eye: V3x8, shininess: F8) -> F8 {
    let (base, none) = match model {
        SpecularModel::Phong => {
            // r̂ = 2(n̂·l̂)n̂ − l̂
            let r = n * (n.dot(to_light) * 2.0) - to_light;
            (to_eye.dot(r), M8::NONE)
        }
        SpecularModel::Blinn => {
            let h = to_light + to_eye;
            let len = h.length();
            (n.dot(h) / len, len.le(F8::splat(1e-12)))
        }
    };
    let f = base.le(F8::ZERO).select(F8::ZERO, pow_unit8(base, shininess));
    none.select(F8::ZERO, f)
}

/// I_total at the `active` lanes of `sp` over all lights, as [`super::illuminate`] computes
/// it at each; `visibility(lane, light, position, to_light, distance)`, when given, is the
/// fraction of a light that reaches a lane's point (shadow maps), asked only for lanes the
/// light faces. Inactive lanes hold unspecified values.
#[inline]
pub fn illuminate8<V: Fn(usize, usize, Vec3, Vec3, f32) -> f32>(
    sp: &SurfacePoints,
    m: &SurfaceMaterials,
    lights: &[Light],
    model: SpecularModel,
    active: M8,
    visibility: Option<V>,
) -> V3x8 {
    let mut total = m.emission;
    let specular = m.specular.nonzero();
    for (li, light) in lights.iter().enumerate() {
        let (to_light, dist, radiance, reaches) = match *light {
            Light::Ambient { color, intensity } => {
                total = total + m.ambient.mul1(color) * intensity;
                continue;
            }
            Light::Directional { direction, color, intensity } => {
                (V3x8::splat(-direction), F8::splat(f32::INFINITY), V3x8::splat(color * intensity), active)
            }
            _ => {
                let (mut l, mut d, mut r, mut ok) = (V3x8::ZERO, F8::ZERO, V3x8::ZERO, M8::NONE);
                for i in (0..LANES).filter(|&i| active.get(i)) {
                    if let Some((to_light, dist, radiance)) = incident(light, sp.position.get(i)) {
                        l.set(i, to_light);
                        d.0[i] = dist;
                        ok.set(i, true);
                        r.set(i, radiance);
                    }
                }
                if !ok.any() {
                    continue;
                }
                (l, d, r, ok)
            }
        };
        let ndl = sp.normal.dot(to_light);
        // As the scalar loop's `if ndl <= 0 { continue }` (a NaN goes on).
        let mut lit = reaches.and(!ndl.le(F8::ZERO));
        let mut vis = F8::splat(1.0);
        if let Some(visibility) = &visibility {
            for i in (0..LANES).filter(|&i| lit.get(i)) {
                vis.0[i] = visibility(i, li, sp.position.get(i), to_light.get(i), dist.0[i]);
            }
            lit = lit.and(!vis.le(F8::ZERO));
        }
        if !lit.any() {
            continue;
        }
        let mut c = m.diffuse * ndl;
        if specular.any() {
            let s = m.specular * specular_factor8(model, sp.normal, to_light, sp.to_eye, m.shininess);
            c = specular.select3(c + s, c);
        }
        total = lit.select3(total + c.mul3(radiance) * vis, total);
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Attenuation;
    use crate::shading::illumination::{illuminate, Occluder, SurfacePoint};

    /// A deterministic pseudo-random stream.
    struct Rng(u64);
    impl Rng {
        fn f(&mut self) -> f32 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((self.0 >> 40) as f32) / (1u64 << 24) as f32
        }
        fn v(&mut self) -> Vec3 {
            Vec3::new(self.f() * 2.0 - 1.0, self.f() * 2.0 - 1.0, self.f() * 2.0 - 1.0)
        }
    }

    /// Half the light reaches points with x > 0.
    struct HalfShadow;
    impl Occluder for HalfShadow {
        fn visibility(&self, light: usize, p: Vec3, _: Vec3, _: f32) -> f32 {
            if p.x > 0.0 && light % 2 == 1 {
                0.0
            } else {
                0.5
            }
        }
    }

    #[test]
    fn eight_lanes_equal_the_scalar_model_bit_for_bit() {
        let mut rng = Rng(7);
        let lights = [
            Light::Ambient { color: Vec3::new(0.2, 0.3, 0.4), intensity: 0.5 },
            Light::Directional { direction: Vec3::new(-1.0, -2.0, -0.5).normalize(), color: Vec3::ONE, intensity: 1.5 },
            Light::Point {
                position: Vec3::new(0.5, 2.0, 1.0),
                color: Vec3::new(1.0, 0.8, 0.6),
                intensity: 3.0,
                attenuation: Attenuation { constant: 1.0, linear: 0.2, quadratic: 0.1 },
                range: 2.5,
            },
            Light::Spot {
                position: Vec3::new(0.0, 0.0, 2.0),
                direction: -Vec3::Z,
                inner_angle: 0.3,
                outer_angle: 0.6,
                color: Vec3::ONE,
                intensity: 2.0,
                attenuation: Attenuation { constant: 1.0, linear: 0.0, quadratic: 0.0 },
                range: f32::INFINITY,
            },
        ];
        for model in [SpecularModel::Blinn, SpecularModel::Phong] {
            for round in 0..200 {
                let (mut sp, mut sm) = (SurfacePoints::default(), SurfaceMaterials::default());
                let mut scalar = Vec::new();
                for i in 0..LANES {
                    let n = rng.v().normalize_or(Vec3::Z);
                    let p = SurfacePoint { position: rng.v() * 1.5, normal: n, to_eye: rng.v().normalize_or(Vec3::Y) };
                    // Some lanes without specular, some with a shininess of 0 or a large one.
                    let spec = if i % 3 == 0 { Vec3::ZERO } else { Vec3::new(rng.f(), rng.f(), 0.5) };
                    let shininess = [0.0, 1.0, 32.0, 500.0][(i + round) % 4];
                    let m = SurfaceMaterial {
                        ambient: rng.v().abs(),
                        diffuse: rng.v().abs(),
                        specular: spec,
                        shininess,
                        emission: Vec3::splat(0.01 * i as f32),
                    };
                    sp.position.set(i, p.position);
                    sp.normal.set(i, p.normal);
                    sp.to_eye.set(i, p.to_eye);
                    sm.set(i, &m);
                    scalar.push((p, m));
                }
                let plain =
                    illuminate8(&sp, &sm, &lights, model, M8::ALL, None::<fn(usize, usize, Vec3, Vec3, f32) -> f32>);
                let shadowed = illuminate8(
                    &sp,
                    &sm,
                    &lights,
                    model,
                    M8::ALL,
                    Some(|_, l, p, t, d| HalfShadow.visibility(l, p, t, d)),
                );
                for (i, (p, m)) in scalar.iter().enumerate() {
                    let want = illuminate(p, m, &lights, model, &crate::shading::NoOcclusion);
                    assert_eq!(
                        plain.get(i).to_array().map(f32::to_bits),
                        want.to_array().map(f32::to_bits),
                        "{model:?} lane {i}"
                    );
                    let want = illuminate(p, m, &lights, model, &HalfShadow);
                    assert_eq!(shadowed.get(i), want, "{model:?} lane {i}, shadowed");
                }
            }
        }
    }

    #[test]
    fn inactive_lanes_ask_for_no_visibility() {
        let lights = [Light::Directional { direction: -Vec3::Z, color: Vec3::ONE, intensity: 1.0 }];
        let sp = SurfacePoints { normal: V3x8::splat(Vec3::Z), to_eye: V3x8::splat(Vec3::Z), ..Default::default() };
        let sm = SurfaceMaterials { diffuse: V3x8::splat(Vec3::ONE), ..Default::default() };
        let asked = std::cell::Cell::new(0u32);
        let c = illuminate8(
            &sp,
            &sm,
            &lights,
            SpecularModel::Blinn,
            M8::first(3),
            Some(|lane: usize, _, _, _, _| {
                assert!(lane < 3);
                asked.set(asked.get() + 1);
                1.0
            }),
        );
        assert_eq!(asked.get(), 3);
        assert_eq!(c.get(0), Vec3::ONE);
    }
}
