//! Panoramic projections: the spherical (equirectangular, latitude–longitude) and the
//! cylindrical camera, which no 4 × 4 matrix expresses (the ray tracers render them; the
//! rasterizer refuses them).
//!
//! With (u, v) = (x / W, y / H) the window position as a fraction of the image (pixel
//! (0, 0) at the top-left, y down) and camera space as everywhere (looking down −z, +y up,
//! +x right):
//!
//! - **Spherical** (360° × 180°): longitude λ = 2π(u − ½) and latitude φ = π(½ − v), so
//!   longitude 0 is the camera's view direction (the centre column), longitude grows to the
//!   right (towards +x), the top row is latitude +90° (straight up, +y) and the bottom row
//!   −90°. The direction is d = (cos φ sin λ, sin φ, −cos φ cos λ); the mapping is the same
//!   as the equirectangular environment maps' ([`crate::texture::environment::equirect_uv`],
//!   whose v is 1 − this v), so a spherical render is an environment map as it is. The solid
//!   angle per unit (u, v) is dω = 2π² cos φ du dv.
//! - **Cylindrical** (a partial panorama): the image is unrolled from the unit cylinder
//!   about the camera's y axis. The angle about the axis is θ = Θ(u − ½) for the horizontal
//!   field of view Θ ≤ 360°, the height on the cylinder h = h_max(1 − 2v), and the direction
//!   D = (sin θ, h, −cos θ) normalized. Pixels are square on the cylinder, so the vertical
//!   extent follows from the aspect ratio: h_max = (Θ / 2)(H / W) (a 360° image twice as wide
//!   as tall reaches h = ±π/2, ±57.5°). A patch dθ dh of the cylinder at distance
//!   r = √(1 + h²), seen at angle cos = 1/r, subtends dω = dθ dh / (1 + h²)^{3/2}.
//!
//! The near and far distances of a panoramic projection are distances along the ray (the
//! view volume is a spherical shell), which is also how its depth output is defined.

use crate::camera::Projection;
use crate::math::Vec3;
use std::f32::consts::{PI, TAU};

/// A panoramic projection's mapping for an image of a given aspect ratio.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Panorama {
    /// Latitude–longitude over the whole sphere.
    Spherical,
    /// The unit cylinder about the camera's y axis.
    Cylindrical {
        /// Horizontal field of view Θ, radians (≤ 2π).
        hfov: f32,
        /// The height h_max of the top row on the unit cylinder.
        half_height: f32,
    },
}

impl Panorama {
    /// The mapping of `projection` for an image of `aspect` = W / H, `None` for the planar
    /// projections.
    pub fn new(projection: &Projection, aspect: f32) -> Option<Self> {
        match *projection {
            Projection::Spherical { .. } => Some(Panorama::Spherical),
            Projection::Cylindrical { hfov_deg, .. } => {
                let hfov = hfov_deg.to_radians();
                Some(Panorama::Cylindrical { hfov, half_height: 0.5 * hfov / aspect })
            }
            Projection::Perspective { .. } | Projection::Frustum { .. } | Projection::Orthographic { .. } => None,
        }
    }

    /// The unit camera-space direction at image fraction (u, v) (see the module docs).
    #[inline]
    pub fn direction(&self, u: f32, v: f32) -> Vec3 {
        match *self {
            Panorama::Spherical => {
                let (lon, lat) = (TAU * (u - 0.5), PI * (0.5 - v));
                let (sl, cl) = lon.sin_cos();
                let (sp, cp) = lat.sin_cos();
                Vec3::new(cp * sl, sp, -cp * cl)
            }
            Panorama::Cylindrical { hfov, half_height } => {
                let (st, ct) = (hfov * (u - 0.5)).sin_cos();
                Vec3::new(st, half_height * (1.0 - 2.0 * v), -ct).normalize()
            }
        }
    }

    /// The derivatives of [`Panorama::direction`] with respect to u and v.
    #[inline]
    pub fn derivatives(&self, u: f32, v: f32) -> (Vec3, Vec3) {
        match *self {
            Panorama::Spherical => {
                let (lon, lat) = (TAU * (u - 0.5), PI * (0.5 - v));
                let (sl, cl) = lon.sin_cos();
                let (sp, cp) = lat.sin_cos();
                let d_lon = Vec3::new(cp * cl, 0.0, cp * sl);
                let d_lat = Vec3::new(-sp * sl, cp, sp * cl);
                (d_lon * TAU, d_lat * -PI)
            }
            Panorama::Cylindrical { hfov, half_height } => {
                let (st, ct) = (hfov * (u - 0.5)).sin_cos();
                let d = Vec3::new(st, half_height * (1.0 - 2.0 * v), -ct);
                let len = d.length();
                let unit = d / len;
                let normalized = |dd: Vec3| (dd - unit * unit.dot(dd)) / len;
                (normalized(Vec3::new(ct, 0.0, st) * hfov), normalized(Vec3::new(0.0, -2.0 * half_height, 0.0)))
            }
        }
    }

    /// The image fraction (u, v) that camera-space direction `d` maps to (the inverse of
    /// [`Panorama::direction`]), `None` for a zero or non-finite direction and for one
    /// outside a cylindrical image (beyond its field of view, or straight up or down).
    #[inline]
    pub fn window(&self, d: Vec3) -> Option<[f32; 2]> {
        let len = d.length();
        if !(len > 0.0 && len.is_finite()) {
            return None;
        }
        let d = d / len;
        match *self {
            Panorama::Spherical => {
                let u = 0.5 + d.x.atan2(-d.z) / TAU;
                let v = 0.5 - d.y.clamp(-1.0, 1.0).asin() / PI;
                Some([u, v])
            }
            Panorama::Cylindrical { hfov, half_height } => {
                let horizontal = d.x.hypot(d.z);
                if horizontal <= 0.0 {
                    return None;
                }
                let u = 0.5 + d.x.atan2(-d.z) / hfov;
                let v = 0.5 * (1.0 - d.y / horizontal / half_height);
                (u.is_finite() && v.is_finite()).then_some([u, v])
            }
        }
    }

    /// The solid angle per unit image area dω / (du dv) at camera-space unit direction `d`
    /// (2π² cos φ, or Θ · 2h_max / (1 + h²)^{3/2}; see the module docs).
    #[inline]
    pub fn solid_angle_density(&self, d: Vec3) -> f32 {
        match *self {
            Panorama::Spherical => 2.0 * PI * PI * d.x.hypot(d.z),
            Panorama::Cylindrical { hfov, half_height } => {
                let horizontal = d.x.hypot(d.z);
                let h = d.y / horizontal;
                hfov * 2.0 * half_height / (1.0 + h * h).powf(1.5)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn projections() -> [Panorama; 3] {
        let cyl = |deg: f32, aspect: f32| {
            Panorama::new(&Projection::Cylindrical { hfov_deg: deg, near: 0.1, far: 10.0 }, aspect).unwrap()
        };
        [Panorama::Spherical, cyl(360.0, 2.0), cyl(120.0, 1.5)]
    }

    #[test]
    fn the_conventions_hold() {
        let s = Panorama::Spherical;
        assert!(s.direction(0.5, 0.5).abs_diff_eq(-Vec3::Z, 1e-6), "centre = view direction");
        assert!(s.direction(0.75, 0.5).abs_diff_eq(Vec3::X, 1e-6), "longitude grows to the right");
        assert!(s.direction(0.3, 0.0).abs_diff_eq(Vec3::Y, 1e-6), "top row = +90°");
        assert!(s.direction(0.3, 1.0).abs_diff_eq(-Vec3::Y, 1e-6));
        // The same mapping as the environment maps' (their v points up).
        for d in [Vec3::new(0.3, 0.4, -0.5), Vec3::new(-0.7, -0.2, 0.4)] {
            let [u, v] = s.window(d).unwrap();
            let e = crate::texture::environment::equirect_uv(d);
            assert!((u - e.x).abs() < 1e-5 && (1.0 - v - e.y).abs() < 1e-5);
        }
    }

    #[test]
    fn directions_and_windows_round_trip() {
        for p in projections() {
            for i in 0..17 {
                for j in 1..16 {
                    let (u, v) = ((i as f32 + 0.5) / 17.0, j as f32 / 16.0);
                    let d = p.direction(u, v);
                    assert!((d.length() - 1.0).abs() < 1e-5);
                    let [u2, v2] = p.window(d).expect("inside");
                    assert!((u - u2).abs() < 1e-4 && (v - v2).abs() < 1e-4, "{p:?} {u},{v}: {u2},{v2}");
                }
            }
        }
    }

    #[test]
    fn derivatives_and_solid_angles_match_finite_differences() {
        let h = 1e-3;
        for p in projections() {
            for (u, v) in [(0.3f32, 0.4f32), (0.6, 0.7), (0.5, 0.5)] {
                let (du, dv) = p.derivatives(u, v);
                let fu = (p.direction(u + h, v) - p.direction(u - h, v)) / (2.0 * h);
                let fv = (p.direction(u, v + h) - p.direction(u, v - h)) / (2.0 * h);
                assert!(du.abs_diff_eq(fu, 2e-2) && dv.abs_diff_eq(fv, 2e-2), "{p:?}: {du} {fu} {dv} {fv}");
                // |∂d/∂u × ∂d/∂v| is the solid angle per unit image area.
                let density = du.cross(dv).length();
                let d = p.direction(u, v);
                assert!((density / p.solid_angle_density(d) - 1.0).abs() < 1e-3, "{p:?}");
            }
        }
    }

    #[test]
    fn the_sphere_integrates_to_four_pi() {
        let (n, p) = (400, Panorama::Spherical);
        let mut sum = 0.0f64;
        for j in 0..n {
            let d = p.direction(0.5, (j as f32 + 0.5) / n as f32);
            sum += f64::from(p.solid_angle_density(d)) / n as f64;
        }
        assert!((sum / (4.0 * std::f64::consts::PI) - 1.0).abs() < 1e-4, "{sum}");
    }
}
