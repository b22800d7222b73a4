//! The notes' empirical material made energy-conserving, for the path tracer: a BSDF with
//! the same parameters as the illumination model (diffuse and specular colours, shininess,
//! reflectivity, transparency, index of refraction, filter colour).
//!
//! - Diffuse: f_d = k_d / π (Lambert's law with the 1/π that makes a white surface reflect
//!   exactly what it receives).
//! - Specular, the normalized lobes of the shading module's model: Blinn
//!   f_s = k_s (n + 2)/(8π) (n̂·ĥ)ⁿ (the microfacet form D(ĥ)/4 with the normalized
//!   distribution D = (n + 2)/(2π) cosⁿ θ_h and the implicit shadowing G = (n̂·l̂)(n̂·v̂)), Phong
//!   f_s = k_s (n + 2)/(2π) (r̂·v̂)ⁿ (Lafortune's modified Phong: it reflects exactly k_s of
//!   the light arriving along the normal, less elsewhere).
//! - Mirror reflection weighted by `reflectivity` k_r and a smooth dielectric weighted by
//!   `transparency` k_t, split between reflection and refraction by the exact Fresnel
//!   reflectance (the Whitted tracer's), refraction filtered by the `transmission` colour.
//!
//! The empirical model adds these terms (I = I_local + k_r I_r + k_t I_t), which can reflect
//! more light than arrives; here all weights are scaled by 1 / max(1, max(k_d + k_s) + k_r + k_t)
//! (the largest channel), so no material creates energy and a diffuse material is exactly
//! k_d / π. Directions are world-space unit vectors pointing away from the surface: `wo`
//! towards the viewer, `wi` towards the light.

use super::optics::{fresnel_dielectric, reflect, refract};
use super::{SpecularModel, SurfaceMaterial};
use crate::math::{Vec2, Vec3};
use crate::sampling::warp::{self, Frame};
use std::f32::consts::PI;

/// A sampled direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    /// The new direction, away from the surface.
    pub wi: Vec3,
    /// f cos θ / pdf: the factor the path's throughput is multiplied by.
    pub weight: Vec3,
    /// The density per solid angle (of the whole mixture, for multiple importance sampling);
    /// meaningless for delta lobes.
    pub pdf: f32,
    /// Whether the direction came from a delta lobe (mirror or dielectric).
    pub delta: bool,
    /// Whether it goes through the surface.
    pub transmitted: bool,
}

/// The BSDF at one surface point.
#[derive(Clone, Copy, Debug)]
pub struct Bsdf {
    /// The shading frame (z the shading normal, on the side of `wo`).
    frame: Frame,
    /// The geometric normal on the side of `wo`.
    ng: Vec3,
    kd: Vec3,
    ks: Vec3,
    exponent: f32,
    model: SpecularModel,
    kr: f32,
    kt: f32,
    filter: Vec3,
    /// Index of refraction outside / inside (the side of `wo` first).
    n1: f32,
    n2: f32,
    /// Lobe choice probabilities: diffuse, specular, mirror, dielectric.
    p: [f32; 4],
}

impl Bsdf {
    /// The BSDF of material `m` (textured) with mirror weight `kr`, transparency `kt`, filter
    /// colour `filter`, at a point whose unit shading normal is `n` and geometric normal `ng`
    /// (both facing `wo`), going from index `n1` (the side of `wo`) into `n2`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        m: &SurfaceMaterial,
        model: SpecularModel,
        (kr, kt, filter): (f32, f32, Vec3),
        n: Vec3,
        ng: Vec3,
        (n1, n2): (f32, f32),
    ) -> Self {
        let local = (m.diffuse + m.specular).max_element().max(0.0);
        let scale = 1.0 / (local + kr.max(0.0) + kt.max(0.0)).max(1.0);
        let (kd, ks, kr, kt) =
            (m.diffuse.max(Vec3::ZERO) * scale, m.specular.max(Vec3::ZERO) * scale, kr * scale, kt * scale);
        let lum = crate::lighting::luminance;
        let mut p = [lum(kd).max(0.0), lum(ks).max(0.0), kr.max(0.0), kt.max(0.0) * lum(filter).max(0.05)];
        let sum: f32 = p.iter().sum();
        if sum > 0.0 {
            p.iter_mut().for_each(|x| *x /= sum);
        }
        Self {
            frame: Frame::from_normal(n),
            ng,
            kd,
            ks,
            exponent: m.shininess.max(0.0),
            model,
            kr,
            kt,
            filter,
            n1,
            n2,
            p,
        }
    }

    /// Whether the BSDF has a lobe that light sampling can help (diffuse or specular).
    #[inline]
    pub fn has_smooth(&self) -> bool {
        self.p[0] + self.p[1] > 0.0
    }

    /// The shading normal (facing `wo`).
    #[inline]
    pub fn normal(&self) -> Vec3 {
        self.frame.world_from_local(Vec3::Z)
    }

    /// f(wo, wi) of the diffuse and specular lobes (the delta lobes are never evaluated).
    #[inline]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        let n = self.normal();
        let (cos_i, cos_o) = (n.dot(wi), n.dot(wo));
        // Reflection only, on the geometric side of wo as well (no light leaks through).
        if cos_i <= 0.0 || cos_o <= 0.0 || self.ng.dot(wi) <= 0.0 {
            return Vec3::ZERO;
        }
        let mut f = self.kd * (1.0 / PI);
        if self.ks != Vec3::ZERO {
            f += self.ks * self.specular_lobe(n, wo, wi);
        }
        f
    }

    /// The normalized specular lobe's value (without k_s).
    #[inline]
    fn specular_lobe(&self, n: Vec3, wo: Vec3, wi: Vec3) -> f32 {
        let e = self.exponent;
        match self.model {
            SpecularModel::Blinn => {
                let h = (wo + wi).normalize_or(n);
                (e + 2.0) / (8.0 * PI) * n.dot(h).max(0.0).powf(e)
            }
            SpecularModel::Phong => {
                let r = super::illumination::reflect_about(wi, n);
                (e + 2.0) / (2.0 * PI) * r.dot(wo).max(0.0).powf(e)
            }
        }
    }

    /// The density of [`Bsdf::sample`] drawing `wi` through the diffuse and specular lobes.
    #[inline]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let n = self.normal();
        if n.dot(wi) <= 0.0 || n.dot(wo) <= 0.0 {
            return 0.0;
        }
        let local = self.frame.local_from_world(wi);
        let mut pdf = self.p[0] * warp::cosine_hemisphere_pdf(local);
        if self.p[1] > 0.0 {
            pdf += self.p[1] * self.specular_pdf(n, wo, wi);
        }
        pdf
    }

    #[inline]
    fn specular_pdf(&self, n: Vec3, wo: Vec3, wi: Vec3) -> f32 {
        match self.model {
            SpecularModel::Blinn => {
                let h = (wo + wi).normalize_or(n);
                let pdf_h = warp::blinn_phong_half_pdf(self.frame.local_from_world(h), self.exponent);
                warp::half_to_reflected_pdf(pdf_h, wo.dot(h))
            }
            SpecularModel::Phong => {
                let r = reflect(-wo, n);
                let f = Frame::from_normal(r);
                warp::phong_pdf(f.local_from_world(wi), self.exponent)
            }
        }
    }

    /// A direction drawn from the BSDF: a lobe chosen by `u_lobe`, then a direction in it by
    /// `u`. `None` when the material reflects nothing or the direction falls below the
    /// surface.
    pub fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        let [pd, ps, pr, _] = self.p;
        let n = self.normal();
        if u_lobe < pd + ps {
            let wi = if u_lobe < pd {
                self.frame.world_from_local(warp::cosine_hemisphere(u))
            } else {
                match self.model {
                    SpecularModel::Blinn => {
                        let h = self.frame.world_from_local(warp::blinn_phong_half(u, self.exponent));
                        reflect(-wo, h)
                    }
                    SpecularModel::Phong => {
                        Frame::from_normal(reflect(-wo, n)).world_from_local(warp::phong(u, self.exponent))
                    }
                }
            };
            let pdf = self.pdf(wo, wi);
            if pdf.is_nan() || pdf <= 0.0 {
                return None;
            }
            let f = self.eval(wo, wi);
            if f == Vec3::ZERO {
                return None;
            }
            let weight = f * (n.dot(wi) / pdf);
            return Some(BsdfSample { wi, weight, pdf, delta: false, transmitted: false });
        }
        let mirror = |weight: Vec3| {
            let wi = reflect(-wo, n);
            (self.ng.dot(wi) > 0.0).then_some(BsdfSample { wi, weight, pdf: 0.0, delta: true, transmitted: false })
        };
        if u_lobe < pd + ps + pr {
            return mirror(Vec3::splat(self.kr / pr));
        }
        // The dielectric: Fresnel-weighted choice between reflection and refraction.
        let pt = self.p[3];
        let cos = wo.dot(n).clamp(0.0, 1.0);
        let fresnel = fresnel_dielectric(cos, self.n1, self.n2);
        let k = self.kt / pt;
        let u_split = (u_lobe - (pd + ps + pr)) / pt.max(f32::MIN_POSITIVE);
        if u_split < fresnel {
            return mirror(Vec3::splat(k));
        }
        let t = refract(-wo, n, self.n1, self.n2)?.normalize_or(-wo);
        // Radiance is not scaled by (n₁/n₂)² here: the path tracer carries importance from the
        // camera, for which the factor cancels on the way in and out of a closed object.
        (self.ng.dot(t) < 0.0).then_some(BsdfSample {
            wi: t,
            weight: self.filter * k,
            pdf: 0.0,
            delta: true,
            transmitted: true,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Sampler;

    fn material(kd: f32, ks: f32, shininess: f32) -> SurfaceMaterial {
        SurfaceMaterial {
            ambient: Vec3::ZERO,
            diffuse: Vec3::splat(kd),
            specular: Vec3::splat(ks),
            shininess,
            emission: Vec3::ZERO,
        }
    }

    /// ∫ f cos dω by sampling the BSDF (its albedo for `wo`) and by uniform hemisphere
    /// sampling of `eval`.
    fn albedo(b: &Bsdf, wo: Vec3) -> (f32, f32) {
        let n = 1 << 16;
        let (mut sampled, mut uniform) = (0.0f64, 0.0f64);
        for i in 0..n {
            let u = Sampler::Sobol.sample_2d(1, [0, 0], i, 0);
            let ul = Sampler::Sobol.sample(1, [0, 0], i, 2);
            if let Some(s) = b.sample(wo, ul, u) {
                sampled += s.weight.x as f64;
            }
            let wi = warp::hemisphere(u);
            uniform += (b.eval(wo, wi).x * wi.z / warp::hemisphere_pdf(wi)) as f64;
        }
        ((sampled / n as f64) as f32, (uniform / n as f64) as f32)
    }

    #[test]
    fn white_diffuse_reflects_everything_and_the_estimators_agree() {
        let b = Bsdf::new(
            &material(1.0, 0.0, 1.0),
            SpecularModel::Blinn,
            (0.0, 0.0, Vec3::ONE),
            Vec3::Z,
            Vec3::Z,
            (1.0, 1.5),
        );
        let wo = Vec3::new(0.3, 0.1, 1.0).normalize();
        let (s, u) = albedo(&b, wo);
        assert!((s - 1.0).abs() < 1e-3 && (u - 1.0).abs() < 0.01, "{s} {u}");
    }

    #[test]
    fn glossy_lobes_conserve_energy_and_sampling_matches_evaluation() {
        for model in [SpecularModel::Blinn, SpecularModel::Phong] {
            for (kd, ks, e) in [(0.0, 1.0, 10.0), (0.5, 0.5, 50.0), (0.3, 0.7, 200.0)] {
                let b = Bsdf::new(&material(kd, ks, e), model, (0.0, 0.0, Vec3::ONE), Vec3::Z, Vec3::Z, (1.0, 1.5));
                for wo in [Vec3::Z, Vec3::new(0.5, 0.0, 1.0).normalize(), Vec3::new(0.0, 0.9, 0.3).normalize()] {
                    let (s, u) = albedo(&b, wo);
                    assert!(s <= 1.0 + 1e-3, "{model} {kd} {ks} {e}: albedo {s}");
                    assert!((s - u).abs() < 0.03 * s.max(0.1), "{model} {kd} {ks} {e} {wo}: {s} vs {u}");
                }
            }
        }
    }

    #[test]
    fn energy_is_scaled_down_when_the_terms_add_up_past_one() {
        // k_d 0.8 + k_s 0.5 + k_r 0.4 sums to 1.7: everything is scaled by 1/1.7.
        let b = Bsdf::new(
            &material(0.8, 0.5, 20.0),
            SpecularModel::Blinn,
            (0.4, 0.0, Vec3::ONE),
            Vec3::Z,
            Vec3::Z,
            (1.0, 1.5),
        );
        let (s, _) = albedo(&b, Vec3::Z);
        assert!(s <= 1.0 + 1e-3, "{s}");
    }

    #[test]
    fn glass_splits_by_fresnel_and_mirrors_reflect() {
        let glass = Bsdf::new(
            &material(0.0, 0.0, 1.0),
            SpecularModel::Blinn,
            (0.0, 1.0, Vec3::ONE),
            Vec3::Z,
            Vec3::Z,
            (1.0, 1.5),
        );
        let wo = Vec3::Z;
        let (mut refl, mut trans) = (0, 0);
        for i in 0..10_000 {
            let s = glass.sample(wo, (i as f32 + 0.5) / 10_000.0, Vec2::splat(0.5)).unwrap();
            assert!(s.delta);
            if s.transmitted {
                trans += 1;
                assert!((s.wi + Vec3::Z).length() < 1e-5, "normal incidence goes straight through");
            } else {
                refl += 1;
            }
        }
        let f = refl as f32 / 10_000.0;
        assert!((f - 0.04).abs() < 0.002, "F(0) of 1.5 is 0.04, got {f} ({trans} transmitted)");
        let mirror = Bsdf::new(
            &material(0.0, 0.0, 1.0),
            SpecularModel::Blinn,
            (1.0, 0.0, Vec3::ONE),
            Vec3::Z,
            Vec3::Z,
            (1.0, 1.5),
        );
        let wo = Vec3::new(1.0, 0.0, 1.0).normalize();
        let s = mirror.sample(wo, 0.5, Vec2::splat(0.5)).unwrap();
        assert!((s.wi - Vec3::new(-1.0, 0.0, 1.0).normalize()).length() < 1e-5 && s.weight == Vec3::ONE);
    }
}
