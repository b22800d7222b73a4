//! Warps: maps from the unit square [0, 1)² to the domains a Monte Carlo renderer samples,
//! each with its density and, where one exists in closed form, its inverse.
//!
//! A warp turns a uniform (or low-discrepancy) point `u` into a point distributed by a known
//! density p, so an estimator can weight by 1/p. Every warp below is measure-preserving up to
//! its stated density, bijective on the interior of the square (so stratification and the
//! net property of the input carry over to the output), and its inverse maps the output back
//! to `u` (used by tests and by samplers that need a point's primary-sample coordinates).
//!
//! | warp | domain | density | inverse |
//! | --- | --- | --- | --- |
//! | [`disk`] (Shirley–Chiu concentric) | unit disk | 1/π w.r.t. area | [`disk_inverse`] |
//! | [`sphere`] | unit sphere | 1/(4π) w.r.t. solid angle | [`sphere_inverse`] |
//! | [`hemisphere`] | z ≥ 0 hemisphere | 1/(2π) | [`hemisphere_inverse`] |
//! | [`cosine_hemisphere`] (Malley) | z ≥ 0 hemisphere | cos θ/π | [`cosine_hemisphere_inverse`] |
//! | [`cap`] | cos θ ≥ cos θ_max | 1/(2π(1 − cos θ_max)) | [`cap_inverse`] |
//! | [`triangle`] (Heitz 2019) | reference triangle | 2 w.r.t. area (1/area) | [`triangle_inverse`] |
//! | [`phong`] | z ≥ 0 hemisphere | (n+1)/(2π) cosⁿ α | [`phong_inverse`] |
//! | [`blinn_phong_half`] | z ≥ 0 hemisphere | (n+2)/(2π) cosⁿ⁺¹ θ_h | [`blinn_phong_half_inverse`] |
//!
//! Conventions: directions are unit [`Vec3`]s in a local frame whose +z axis is the lobe's
//! axis (the normal, or the mirror direction for Phong); θ is the polar angle from +z and
//! φ = atan2(y, x) ∈ [0, 2π) the azimuth, with φ = 2π u₁ for the warps that separate. A
//! [`Frame`] carries a local direction to world space and back. Densities of directions are
//! with respect to solid angle and are 0 outside the warp's domain; densities of points are
//! with respect to area. Inputs are in [0, 1)²; `u = 1` on an axis is tolerated and lands on
//! the domain's boundary.
//!
//! # The two glossy lobes and their normalization
//!
//! - Phong (about the mirror direction r̂, α the angle from r̂): p(ω) = (n+1)/(2π) cosⁿ α on
//!   the hemisphere about r̂, since ∫ cosⁿ α dω = 2π/(n+1). The marginal of cos α is
//!   (n+1) tⁿ, so cos α = u₀^(1/(n+1)). Directions below the surface are the integrator's
//!   concern: the lobe is sampled about r̂ whole.
//! - Blinn–Phong (about the normal, θ_h the half vector's polar angle): the normalized
//!   normal distribution D(ĥ) = (n+2)/(2π) cosⁿ θ_h, the microfacet normalization
//!   ∫ D(ĥ) cos θ_h dω_h = 1 (the (n+8)/(8π) of the Phong-style energy normalization is a
//!   different, approximate normalization of the reflectance and is not used here). The half
//!   vector is sampled from D cos θ_h: p_h(ĥ) = (n+2)/(2π) cosⁿ⁺¹ θ_h, i.e.
//!   cos θ_h = u₀^(1/(n+2)). This is the Phong density with exponent n+1; it is kept as its
//!   own function so the exponent convention stays with the model. The reflected direction
//!   ω_o = 2(ω_i·ĥ)ĥ − ω_i then has density p_h / (4 |ω_o·ĥ|) ([`half_to_reflected_pdf`]).
//!
//! References: P. Shirley, K. Chiu, "A Low Distortion Map Between Disk and Square" (1997);
//! E. Heitz, "A Low-Distortion Map Between Triangle and Square" (2019); pbrt-v4
//! `src/pbrt/util/sampling.h` (`SampleUniformDiskConcentric`, `InvertUniformDiskConcentricSample`,
//! `SampleUniformTriangle`); T. Duff et al., "Building an Orthonormal Basis, Revisited" (2017).

use std::f32::consts::{FRAC_1_PI, FRAC_PI_2, FRAC_PI_4, TAU};

use crate::math::{Vec2, Vec3};

/// 1/(4π), the uniform density on the unit sphere.
const INV_4PI: f32 = 0.25 * FRAC_1_PI;
/// 1/(2π), the uniform density on the hemisphere.
const INV_2PI: f32 = 0.5 * FRAC_1_PI;

/// The azimuth φ = atan2(y, x) of `d`, wrapped into [0, 2π).
#[inline]
fn azimuth(d: Vec3) -> f32 {
    let phi = d.y.atan2(d.x);
    if phi < 0.0 {
        phi + TAU
    } else {
        phi
    }
}

/// The unit direction with polar cosine `cos_theta` and azimuth 2π `u1`.
#[inline]
fn spherical(cos_theta: f32, u1: f32) -> Vec3 {
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let (s, c) = (TAU * u1).sin_cos();
    Vec3::new(sin_theta * c, sin_theta * s, cos_theta)
}

/// The azimuth of `d` as a square coordinate φ/(2π) ∈ [0, 1).
#[inline]
fn azimuth_to_square(d: Vec3) -> f32 {
    // φ = 2π − ε rounds to 1.0 in f32 after the division; keep the result in [0, 1).
    (azimuth(d) * INV_2PI).min(ONE_BELOW)
}

/// The largest f32 below 1, so that inverses stay in [0, 1).
const ONE_BELOW: f32 = 1.0 - f32::EPSILON / 2.0;

/// How far outside its domain a point may be and still have the domain's density: the warps'
/// f32 arithmetic can land a sample a few ulps outside (a rim point of the disk with
/// |p|² = 1 + 2⁻²³, a cap direction one ulp below cos θ_max), and such a sample must not get
/// density 0. Eight ulps of 1; the mass this adds to a density is of the same order, far
/// below any estimator's noise.
const DOMAIN_SLACK: f32 = 8.0 * f32::EPSILON;

// ---------------------------------------------------------------------------------------
// Orthonormal frame
// ---------------------------------------------------------------------------------------

/// An orthonormal basis (t̂, b̂, n̂) about a unit normal: carries the local directions of the
/// warps (lobe axis +z) to world space and back.
///
/// The tangents are glam's `Vec3::any_orthonormal_pair`, which is the branchless
/// construction of Duff et al., "Building an Orthonormal Basis, Revisited" (2017): continuous
/// except across n_z = 0's sign flip and exact to a few ulps for any unit n̂ (unlike Frisvad's
/// 2012 version, which loses precision near n̂ = −z). The frame is right-handed: t̂ × b̂ = n̂.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// The first tangent t̂ (local +x).
    pub t: Vec3,
    /// The second tangent b̂ (local +y).
    pub b: Vec3,
    /// The normal n̂ (local +z).
    pub n: Vec3,
}

impl Frame {
    /// The frame about the unit vector `n` (debug builds check it is unit length).
    pub fn from_normal(n: Vec3) -> Self {
        debug_assert!(n.is_normalized(), "Frame::from_normal needs a unit normal, got {n}");
        let (t, b) = n.any_orthonormal_pair();
        Frame { t, b, n }
    }

    /// A local direction (x along t̂, y along b̂, z along n̂) in world space.
    #[inline]
    pub fn world_from_local(self, local: Vec3) -> Vec3 {
        self.t * local.x + self.b * local.y + self.n * local.z
    }

    /// A world direction in local coordinates (the transpose of [`Frame::world_from_local`]).
    #[inline]
    pub fn local_from_world(self, world: Vec3) -> Vec3 {
        Vec3::new(world.dot(self.t), world.dot(self.b), world.dot(self.n))
    }
}

// ---------------------------------------------------------------------------------------
// Disk
// ---------------------------------------------------------------------------------------

/// The concentric map of Shirley and Chiu (1997): the square [0, 1)² to the unit disk,
/// uniform in area. Concentric squares map to concentric circles, so strata stay compact
/// (unlike the polar map r = √u₀, whose strata near the centre are slivers).
///
/// With (a, b) = 2u − 1: where |a| > |b|, r = a and φ = (π/4)(b/a); elsewhere r = b and
/// φ = π/2 − (π/4)(a/b); the point is r (cos φ, sin φ).
#[inline]
pub fn disk(u: Vec2) -> Vec2 {
    let o = 2.0 * u - Vec2::ONE;
    if o == Vec2::ZERO {
        return Vec2::ZERO;
    }
    let (r, phi) =
        if o.x.abs() > o.y.abs() { (o.x, FRAC_PI_4 * (o.y / o.x)) } else { (o.y, FRAC_PI_2 - FRAC_PI_4 * (o.x / o.y)) };
    let (s, c) = phi.sin_cos();
    Vec2::new(r * c, r * s)
}

/// The density of [`disk`] w.r.t. area: 1/π inside the unit disk, 0 outside (with a few
/// ulps of slack at the rim).
#[inline]
pub fn disk_pdf(p: Vec2) -> f32 {
    if p.length_squared() <= 1.0 + DOMAIN_SLACK {
        FRAC_1_PI
    } else {
        0.0
    }
}

/// The inverse of [`disk`]: the square point that maps to the disk point `p`.
///
/// The sign of the dominant coordinate chooses between the two opposite wedges that share a
/// formula: r takes that sign, and the angle is measured from the ray through −p there.
#[inline]
pub fn disk_inverse(p: Vec2) -> Vec2 {
    let len = p.length();
    let o = if len == 0.0 {
        Vec2::ZERO
    } else if p.x.abs() > p.y.abs() {
        // Wedge |a| > |b|: r = a = ±|p|, φ = atan2(±y, ±x) ∈ (−π/4, π/4).
        let s = p.x.signum();
        let r = s * len;
        let phi = (s * p.y).atan2(s * p.x);
        Vec2::new(r, r * phi / FRAC_PI_4)
    } else {
        // Wedge |b| ≥ |a|: r = b = ±|p|, φ = atan2(±y, ±x) ∈ [π/4, 3π/4].
        let s = p.y.signum();
        let r = s * len;
        let phi = (s * p.y).atan2(s * p.x);
        Vec2::new(r * (FRAC_PI_2 - phi) / FRAC_PI_4, r)
    };
    ((o + Vec2::ONE) * 0.5).clamp(Vec2::ZERO, Vec2::splat(ONE_BELOW))
}

// ---------------------------------------------------------------------------------------
// Sphere, hemisphere, cosine hemisphere, cap
// ---------------------------------------------------------------------------------------

/// The uniform sphere: z = 1 − 2u₀, φ = 2π u₁ (Archimedes: z is uniform on a sphere).
#[inline]
pub fn sphere(u: Vec2) -> Vec3 {
    spherical(1.0 - 2.0 * u.x, u.y)
}

/// The density of [`sphere`] w.r.t. solid angle: 1/(4π).
#[inline]
pub fn sphere_pdf(_d: Vec3) -> f32 {
    INV_4PI
}

/// The inverse of [`sphere`] for a unit direction.
#[inline]
pub fn sphere_inverse(d: Vec3) -> Vec2 {
    Vec2::new(((1.0 - d.z) * 0.5).clamp(0.0, ONE_BELOW), azimuth_to_square(d))
}

/// The uniform hemisphere about +z: cos θ = u₀, φ = 2π u₁.
#[inline]
pub fn hemisphere(u: Vec2) -> Vec3 {
    spherical(u.x, u.y)
}

/// The density of [`hemisphere`] w.r.t. solid angle: 1/(2π) for z ≥ 0, else 0.
#[inline]
pub fn hemisphere_pdf(d: Vec3) -> f32 {
    if d.z >= 0.0 {
        INV_2PI
    } else {
        0.0
    }
}

/// The inverse of [`hemisphere`] for a unit direction with z ≥ 0.
#[inline]
pub fn hemisphere_inverse(d: Vec3) -> Vec2 {
    Vec2::new(d.z.clamp(0.0, ONE_BELOW), azimuth_to_square(d))
}

/// The cosine-weighted hemisphere about +z by Malley's method: a uniform point of the
/// concentric [`disk`] lifted onto the hemisphere, z = √(1 − x² − y²). Projection onto the
/// disk divides solid angle by cos θ, so the uniform area density 1/π becomes cos θ/π.
#[inline]
pub fn cosine_hemisphere(u: Vec2) -> Vec3 {
    let p = disk(u);
    let z = (1.0 - p.length_squared()).max(0.0).sqrt();
    Vec3::new(p.x, p.y, z)
}

/// The density of [`cosine_hemisphere`] w.r.t. solid angle: cos θ/π for z ≥ 0, else 0.
#[inline]
pub fn cosine_hemisphere_pdf(d: Vec3) -> f32 {
    d.z.max(0.0) * FRAC_1_PI
}

/// The inverse of [`cosine_hemisphere`]: the disk inverse of the direction's (x, y).
#[inline]
pub fn cosine_hemisphere_inverse(d: Vec3) -> Vec2 {
    disk_inverse(Vec2::new(d.x, d.y))
}

/// A spherical cap about +z, uniform in solid angle: directions with cos θ ≥ `cos_theta_max`,
/// by z = 1 − u₀ (1 − cos θ_max), φ = 2π u₁. This is the cone a sphere light subtends
/// (cos θ_max = √(1 − r²/d²)); `cos_theta_max` = −1 gives the whole sphere.
///
/// `cos_theta_max` must lie in [−1, 1); debug builds check it.
#[inline]
pub fn cap(u: Vec2, cos_theta_max: f32) -> Vec3 {
    debug_assert!((-1.0..1.0).contains(&cos_theta_max), "cap needs cos θ_max in [-1, 1), got {cos_theta_max}");
    let one_minus_cos = u.x * (1.0 - cos_theta_max);
    // sin θ from 1 − cos θ without cancellation: sin² = (1 − cos)(1 + cos).
    let sin_theta = (one_minus_cos * (2.0 - one_minus_cos)).max(0.0).sqrt();
    let (s, c) = (TAU * u.y).sin_cos();
    Vec3::new(sin_theta * c, sin_theta * s, 1.0 - one_minus_cos)
}

/// The density of [`cap`] w.r.t. solid angle: 1/(2π (1 − cos θ_max)) inside the cap, else 0
/// (with a few ulps of slack at the rim).
#[inline]
pub fn cap_pdf(d: Vec3, cos_theta_max: f32) -> f32 {
    if d.z >= cos_theta_max - DOMAIN_SLACK {
        INV_2PI / (1.0 - cos_theta_max)
    } else {
        0.0
    }
}

/// The inverse of [`cap`] for a unit direction inside the cap.
#[inline]
pub fn cap_inverse(d: Vec3, cos_theta_max: f32) -> Vec2 {
    Vec2::new(((1.0 - d.z) / (1.0 - cos_theta_max)).clamp(0.0, ONE_BELOW), azimuth_to_square(d))
}

// ---------------------------------------------------------------------------------------
// Triangle
// ---------------------------------------------------------------------------------------

/// A uniform point of a triangle, as barycentrics (b₀, b₁) of vertices 0 and 1 (b₂ =
/// 1 − b₀ − b₁), by Heitz's low-distortion map (2019): where u₀ < u₁, b₀ = u₀/2 and
/// b₁ = u₁ − b₀; elsewhere b₁ = u₁/2 and b₀ = u₀ − b₁. The map is piecewise linear with
/// Jacobian 1/2, so it is exactly uniform, and it distorts strata less than the square-root
/// map (b₀ = 1 − √u₀, b₁ = u₁ √u₀), at the cost of no square root.
///
/// The point b₀ a + b₁ b + b₂ c of a triangle (a, b, c) is then uniform with density 1/area.
#[inline]
pub fn triangle(u: Vec2) -> Vec2 {
    if u.x < u.y {
        let b0 = 0.5 * u.x;
        Vec2::new(b0, u.y - b0)
    } else {
        let b1 = 0.5 * u.y;
        Vec2::new(u.x - b1, b1)
    }
}

/// The density of [`triangle`] w.r.t. area in the barycentric (b₀, b₁) plane: 2 (one over the
/// reference triangle's area 1/2) inside b₀, b₁ ≥ 0, b₀ + b₁ ≤ 1, else 0. For a triangle
/// of area A in space the density of the point is 1/A.
#[inline]
pub fn triangle_pdf(b: Vec2) -> f32 {
    if b.x >= 0.0 && b.y >= 0.0 && b.x + b.y <= 1.0 + DOMAIN_SLACK {
        2.0
    } else {
        0.0
    }
}

/// The inverse of [`triangle`]: the square point whose barycentrics are `b`.
#[inline]
pub fn triangle_inverse(b: Vec2) -> Vec2 {
    let u = if b.x > b.y { Vec2::new(b.x + b.y, 2.0 * b.y) } else { Vec2::new(2.0 * b.x, b.y + b.x) };
    u.clamp(Vec2::ZERO, Vec2::splat(ONE_BELOW))
}

// ---------------------------------------------------------------------------------------
// Phong and Blinn–Phong lobes
// ---------------------------------------------------------------------------------------

/// The normalized Phong lobe about +z (the mirror direction in the local frame): density
/// (n+1)/(2π) cosⁿ α on the hemisphere, by cos α = u₀^(1/(n+1)), φ = 2π u₁. `exponent`
/// (n) must be ≥ 0; n = 0 is the uniform hemisphere (and n = 1 is the cosine lobe).
#[inline]
pub fn phong(u: Vec2, exponent: f32) -> Vec3 {
    debug_assert!(exponent >= 0.0, "Phong exponent must be >= 0, got {exponent}");
    spherical(u.x.powf(1.0 / (exponent + 1.0)), u.y)
}

/// The density of [`phong`] w.r.t. solid angle: (n+1)/(2π) cosⁿ α for cos α = z ≥ 0, else 0.
#[inline]
pub fn phong_pdf(d: Vec3, exponent: f32) -> f32 {
    if d.z >= 0.0 {
        (exponent + 1.0) * INV_2PI * d.z.powf(exponent)
    } else {
        0.0
    }
}

/// The inverse of [`phong`] for a unit direction with z ≥ 0: u₀ = cos^(n+1) α.
#[inline]
pub fn phong_inverse(d: Vec3, exponent: f32) -> Vec2 {
    Vec2::new(d.z.max(0.0).powf(exponent + 1.0).min(ONE_BELOW), azimuth_to_square(d))
}

/// The half vector ĥ of the Blinn–Phong model about +z (the normal), sampled from D(ĥ) cos θ_h
/// with the normalized distribution D(ĥ) = (n+2)/(2π) cosⁿ θ_h: cos θ_h = u₀^(1/(n+2)),
/// φ = 2π u₁ (see the module docs for the normalization). `exponent` (n) must be ≥ 0.
#[inline]
pub fn blinn_phong_half(u: Vec2, exponent: f32) -> Vec3 {
    debug_assert!(exponent >= 0.0, "Blinn–Phong exponent must be >= 0, got {exponent}");
    spherical(u.x.powf(1.0 / (exponent + 2.0)), u.y)
}

/// The density of [`blinn_phong_half`] w.r.t. the half vector's solid angle:
/// D(ĥ) cos θ_h = (n+2)/(2π) cosⁿ⁺¹ θ_h for z ≥ 0, else 0.
#[inline]
pub fn blinn_phong_half_pdf(h: Vec3, exponent: f32) -> f32 {
    if h.z >= 0.0 {
        (exponent + 2.0) * INV_2PI * h.z.powf(exponent + 1.0)
    } else {
        0.0
    }
}

/// The inverse of [`blinn_phong_half`] for a unit half vector with z ≥ 0: u₀ = cos^(n+2) θ_h.
#[inline]
pub fn blinn_phong_half_inverse(h: Vec3, exponent: f32) -> Vec2 {
    Vec2::new(h.z.max(0.0).powf(exponent + 2.0).min(ONE_BELOW), azimuth_to_square(h))
}

/// The density of the reflected direction ω_o = 2(ω_i·ĥ)ĥ − ω_i given the density `pdf_h`
/// of the half vector ĥ: p_h / (4 |ω_o·ĥ|), the Jacobian of the reflection (Walter et al.
/// 2007, eq. 14). Returns 0 where ω_o·ĥ = 0 (grazing: the density is unbounded there and the
/// sample carries no reflected light).
#[inline]
pub fn half_to_reflected_pdf(pdf_h: f32, wo_dot_h: f32) -> f32 {
    if wo_dot_h == 0.0 {
        0.0
    } else {
        pdf_h / (4.0 * wo_dot_h.abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit direction with polar cosine `z` in the xz plane.
    fn polar(z: f32) -> Vec3 {
        Vec3::new((1.0 - z * z).max(0.0).sqrt(), 0.0, z)
    }

    #[test]
    fn frame_is_orthonormal_and_round_trips() {
        for n in
            [Vec3::Z, -Vec3::Z, Vec3::X, Vec3::new(0.3, -0.5, 0.8).normalize(), Vec3::new(-1e-4, 0.0, -1.0).normalize()]
        {
            let f = Frame::from_normal(n);
            assert!(f.t.dot(f.b).abs() < 1e-6 && f.t.dot(f.n).abs() < 1e-6 && f.b.dot(f.n).abs() < 1e-6);
            assert!(f.t.cross(f.b).distance(f.n) < 1e-5, "right-handed");
            let v = Vec3::new(0.2, -0.7, 0.4);
            assert!(f.local_from_world(f.world_from_local(v)).distance(v) < 1e-6);
            assert!(f.world_from_local(Vec3::Z).distance(n) < 1e-6);
        }
    }

    #[test]
    fn disk_corners_and_centre() {
        assert_eq!(disk(Vec2::splat(0.5)), Vec2::ZERO);
        assert!(disk(Vec2::new(1.0, 0.5)).distance(Vec2::X) < 1e-6);
        assert!(disk(Vec2::new(0.5, 1.0)).distance(Vec2::Y) < 1e-6);
        assert!(disk(Vec2::new(0.0, 0.5)).distance(-Vec2::X) < 1e-6);
        assert!(disk(Vec2::new(0.5, 0.0)).distance(-Vec2::Y) < 1e-6);
    }

    #[test]
    fn triangle_corners() {
        assert_eq!(triangle(Vec2::ZERO), Vec2::ZERO);
        assert_eq!(triangle(Vec2::new(1.0, 0.0)), Vec2::new(1.0, 0.0));
        assert_eq!(triangle(Vec2::new(0.0, 1.0)), Vec2::new(0.0, 1.0));
        assert_eq!(triangle(Vec2::ONE), Vec2::splat(0.5));
    }

    #[test]
    fn phong_with_exponent_one_is_the_cosine_density() {
        for z in [0.0f32, 0.3, 0.9, 1.0] {
            let d = polar(z);
            assert!((phong_pdf(d, 1.0) - cosine_hemisphere_pdf(d) * 1.0).abs() < 1e-6);
            assert!((phong_pdf(d, 0.0) - hemisphere_pdf(d)).abs() < 1e-7);
            assert!((blinn_phong_half_pdf(d, 3.0) - phong_pdf(d, 4.0)).abs() < 1e-6);
        }
    }
}
