//! Geometric optics for the ray tracer (notes: "Ray tracing", "Refraction"): mirror
//! reflection, Snell refraction with total internal reflection, and Fresnel weights.
//!
//! Directions follow the crate's naming rule: `incident` points along the incoming ray
//! (towards the surface), the normal `n` is unit length and faces the incoming ray
//! (n·incident ≤ 0).
//!
//! - Reflection: r̂ = l̂ − 2(n̂·l̂)n̂ for the incident direction l̂ (the Phong r̂ = 2(n̂·l̂)n̂ − l̂ of
//!   [`super::illumination::reflect_about`] is the same formula for l̂ pointing away).
//! - Refraction (the notes' transmission formula): n = n₁/n₂, c₁ = −v·n, c₂ = √(1 − n²(1 − c₁²)),
//!   t = n v + (n c₁ − c₂) n; total internal reflection exactly when n²(1 − c₁²) > 1.
//! - Fresnel (beyond the notes): the exact unpolarised dielectric reflectance
//!   F = ½(r_s² + r_p²) and Schlick's approximation F₀ + (1 − F₀)(1 − cos θ)⁵.

use crate::math::Vec3;

/// Mirror reflection r̂ = l̂ − 2(n̂·l̂)n̂ of the incident direction `incident` about unit `n`.
#[inline]
pub fn reflect(incident: Vec3, n: Vec3) -> Vec3 {
    incident - 2.0 * n.dot(incident) * n
}

/// Refraction of the unit incident direction `v` at a surface with unit normal `n` facing
/// it, from a medium of index `n1` into one of index `n2`: t = n v + (n c₁ − c₂) n with
/// n = n₁/n₂, c₁ = −v·n, c₂ = √(1 − n²(1 − c₁²)). `None` on total internal reflection, i.e.
/// exactly when n²(1 − c₁²) > 1.
#[inline]
pub fn refract(v: Vec3, n: Vec3, n1: f32, n2: f32) -> Option<Vec3> {
    let eta = n1 / n2;
    let c1 = -v.dot(n);
    let k = eta * eta * (1.0 - c1 * c1);
    if k > 1.0 {
        return None;
    }
    let c2 = (1.0 - k).sqrt();
    Some(eta * v + (eta * c1 - c2) * n)
}

/// The sine of the critical angle for light going from `n1` into `n2` (n₂/n₁), or `None`
/// when n₁ ≤ n₂ (no total internal reflection).
pub fn critical_sine(n1: f32, n2: f32) -> Option<f32> {
    (n1 > n2).then(|| n2 / n1)
}

/// Exact Fresnel reflectance of an unpolarised wave at a dielectric interface, for the
/// cosine `cos_i` = c₁ of the angle of incidence, from index `n1` into `n2`:
/// r_s = (n₁ cos i − n₂ cos t)/(n₁ cos i + n₂ cos t), r_p = (n₂ cos i − n₁ cos t)/(n₂ cos i + n₁ cos t),
/// F = ½(r_s² + r_p²); 1 under total internal reflection.
pub fn fresnel_dielectric(cos_i: f32, n1: f32, n2: f32) -> f32 {
    let cos_i = cos_i.clamp(0.0, 1.0);
    let eta = n1 / n2;
    let sin_t2 = eta * eta * (1.0 - cos_i * cos_i);
    if sin_t2 > 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin_t2).sqrt();
    let rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t);
    let rp = (n2 * cos_i - n1 * cos_t) / (n2 * cos_i + n1 * cos_t);
    (0.5 * (rs * rs + rp * rp)).clamp(0.0, 1.0)
}

/// Schlick's approximation F₀ + (1 − F₀)(1 − cos θ)⁵ with F₀ = ((n₁ − n₂)/(n₁ + n₂))², where
/// cos θ is the cosine on the denser side (the transmitted angle when n₁ > n₂); 1 under total
/// internal reflection.
pub fn fresnel_schlick(cos_i: f32, n1: f32, n2: f32) -> f32 {
    let cos_i = cos_i.clamp(0.0, 1.0);
    let f0 = ((n1 - n2) / (n1 + n2)).powi(2);
    let cos = if n1 > n2 {
        let eta = n1 / n2;
        let sin_t2 = eta * eta * (1.0 - cos_i * cos_i);
        if sin_t2 > 1.0 {
            return 1.0;
        }
        (1.0 - sin_t2).sqrt()
    } else {
        cos_i
    };
    f0 + (1.0 - f0) * (1.0 - cos).powi(5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_mirrors_about_the_normal() {
        let v = Vec3::new(1.0, -1.0, 0.0).normalize();
        let r = reflect(v, Vec3::Y);
        assert!((r - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-6);
        // Same as the Phong formula for the negated direction.
        let n = Vec3::new(0.2, 1.0, 0.3).normalize();
        let l = Vec3::new(-0.4, -0.8, 0.1).normalize();
        assert!((reflect(l, n) - super::super::illumination::reflect_about(-l, n)).length() < 1e-6);
    }

    #[test]
    fn refraction_obeys_snell() {
        for deg in [0.0f32, 10.0, 30.0, 60.0, 85.0] {
            let a = deg.to_radians();
            let v = Vec3::new(a.sin(), -a.cos(), 0.0);
            let t = refract(v, Vec3::Y, 1.0, 1.5).unwrap();
            assert!((t.length() - 1.0).abs() < 1e-5);
            let sin_t = t.x;
            assert!((a.sin() - 1.5 * sin_t).abs() < 1e-5, "{deg}: n1 sin i = n2 sin t");
            assert!(t.y < 0.0, "transmitted ray continues through the surface");
        }
    }

    #[test]
    fn total_internal_reflection_exactly_beyond_the_critical_angle() {
        let (n1, n2) = (1.5f32, 1.0f32);
        let crit = critical_sine(n1, n2).unwrap().asin();
        for delta in [-1e-3f32, 1e-3] {
            let a = crit + delta;
            let v = Vec3::new(a.sin(), -a.cos(), 0.0);
            assert_eq!(refract(v, Vec3::Y, n1, n2).is_none(), delta > 0.0, "delta {delta}");
        }
        assert!(critical_sine(1.0, 1.5).is_none());
        assert_eq!(fresnel_dielectric(crit.cos() - 1e-3, n1, n2), 1.0);
    }

    #[test]
    fn fresnel_at_normal_incidence_and_grazing() {
        let f0 = 0.04f32; // ((1 − 1.5)/(1 + 1.5))²
        assert!((fresnel_dielectric(1.0, 1.0, 1.5) - f0).abs() < 1e-6);
        assert!((fresnel_schlick(1.0, 1.0, 1.5) - f0).abs() < 1e-6);
        assert!(fresnel_dielectric(0.0, 1.0, 1.5) > 0.99);
        assert!(fresnel_schlick(0.0, 1.0, 1.5) > 0.99);
        // Schlick stays close to the exact curve.
        for i in 0..=20 {
            let c = i as f32 / 20.0;
            assert!((fresnel_dielectric(c, 1.0, 1.5) - fresnel_schlick(c, 1.0, 1.5)).abs() < 0.05, "{c}");
        }
    }
}
