//! Perspective and orthographic projection to clip space (notes: "Normalize Perspective").
//!
//! The general frustum matrix, for the convention of this crate (camera looks down −z,
//! w = −z_eye, OpenGL clip space):
//!
//! ```text
//! | 2n/(r−l)   0          (r+l)/(r−l)    0          |
//! | 0          2n/(t−b)   (t+b)/(t−b)    0          |
//! | 0          0          −(f+n)/(f−n)   −2fn/(f−n) |
//! | 0          0          −1             0          |
//! ```
//!
//! The notes print it for a camera looking down +z (w = +z): their matrix is ours times
//! diag(1, 1, −1, 1). Their row 2, column 3 reads −(top+bottom)/(right−left); the correct
//! entry is −(top+bottom)/(top−bottom) (`../shared/seed/README.md`).
//!
//! With d = −z_eye > 0 the distance in front of the camera, the resulting NDC depth is the
//! notes' z' = (d(f+n) − 2fn) / (d(f−n)): −1 at the near plane, +1 at the far plane,
//! non-linear in d (see [`ndc_depth`]).
//!
//! The panoramic projections ([`Projection::Spherical`], [`Projection::Cylindrical`]) are
//! not linear maps of the homogeneous point and have no such matrix: their mapping is in
//! [`crate::camera::panoramic`]; the ray tracers render them and the rasterizer refuses them.

use crate::math::{Mat4, Vec4};
use crate::{Error, Result};

/// How a camera projects eye space to clip space.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Projection {
    /// Symmetric perspective from a vertical field of view; the horizontal extent follows
    /// from the image aspect ratio.
    Perspective {
        /// Vertical field of view, degrees.
        vfov_deg: f32,
        /// Near plane distance (> 0).
        near: f32,
        /// Far plane distance (> near).
        far: f32,
    },
    /// A general (possibly off-centre) perspective frustum; bounds are on the near plane.
    Frustum {
        /// Left bound at the near plane.
        left: f32,
        /// Right bound at the near plane.
        right: f32,
        /// Bottom bound at the near plane.
        bottom: f32,
        /// Top bound at the near plane.
        top: f32,
        /// Near plane distance (> 0).
        near: f32,
        /// Far plane distance (> near).
        far: f32,
    },
    /// Orthographic (parallel) projection of a box `half_height` tall above and below the
    /// axis; the half width follows from the aspect ratio.
    Orthographic {
        /// Half the height of the view volume, world units.
        half_height: f32,
        /// Near plane distance (may be ≤ 0 for orthographic).
        near: f32,
        /// Far plane distance (> near).
        far: f32,
    },
    /// The full 360° × 180° latitude–longitude (equirectangular) panorama about the eye:
    /// longitude 0 along the view direction and growing to the right, latitude +90° at the
    /// top row ([`crate::camera::panoramic`]). Ray tracers only.
    ///
    /// | field | type | default | meaning |
    /// | --- | --- | --- | --- |
    /// | `near` | float > 0 | 0.1 | nearest distance along a ray |
    /// | `far` | float > near | 1000 | farthest distance along a ray |
    ///
    /// Python: `lambert.Camera(eye=[0, 1, 0], look_at=[0, 1, -1], projection="spherical")`.
    Spherical {
        /// Nearest distance along a ray (> 0).
        near: f32,
        /// Farthest distance along a ray (> near).
        far: f32,
    },
    /// A (partial) cylindrical panorama: `hfov_deg` about the camera's y axis, unrolled from
    /// the unit cylinder with square pixels, so the vertical extent follows from the aspect
    /// ratio ([`crate::camera::panoramic`]). Ray tracers only.
    ///
    /// | field | type | default | meaning |
    /// | --- | --- | --- | --- |
    /// | `hfov_deg` | float in (0, 360] | 360 | horizontal field of view, degrees |
    /// | `near` | float > 0 | 0.1 | nearest distance along a ray |
    /// | `far` | float > near | 1000 | farthest distance along a ray |
    ///
    /// Python: `lambert.Camera(eye=[0, 1, 0], look_at=[0, 1, -1], projection="cylindrical", hfov_deg=180)`.
    Cylindrical {
        /// Horizontal field of view, degrees, in (0, 360].
        hfov_deg: f32,
        /// Nearest distance along a ray (> 0).
        near: f32,
        /// Farthest distance along a ray (> near).
        far: f32,
    },
}

impl Projection {
    /// Checks the parameters: finite, near < far, positive near for perspective and
    /// panoramas, a non-empty frustum, a field of view in (0°, 180°) (a cylinder's horizontal
    /// one in (0°, 360°]).
    ///
    /// # Errors
    /// Names the offending parameter.
    pub fn validate(&self) -> Result<()> {
        let finite = |name: &str, v: f32| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(Error::invalid(format!("camera.{name}"), format!("{v} is not finite")))
            }
        };
        let (near, far) = match *self {
            Projection::Perspective { vfov_deg, near, far } => {
                finite("fov_deg", vfov_deg)?;
                if !(vfov_deg > 0.0 && vfov_deg < 180.0) {
                    return Err(Error::invalid("camera.fov_deg", format!("{vfov_deg} is not in (0, 180)")));
                }
                (near, far)
            }
            Projection::Frustum { left, right, bottom, top, near, far } => {
                for (n, v) in [("left", left), ("right", right), ("bottom", bottom), ("top", top)] {
                    finite(n, v)?;
                }
                if left >= right || bottom >= top {
                    return Err(Error::invalid(
                        "camera.frustum",
                        format!("empty frustum: left {left} right {right} bottom {bottom} top {top}"),
                    ));
                }
                (near, far)
            }
            Projection::Orthographic { half_height, near, far } => {
                finite("half_height", half_height)?;
                if half_height <= 0.0 {
                    return Err(Error::invalid("camera.half_height", format!("{half_height} is not > 0")));
                }
                finite("near", near)?;
                finite("far", far)?;
                if near >= far {
                    return Err(Error::invalid("camera.far", format!("far {far} is not > near {near}")));
                }
                if !(far - near).is_finite() {
                    return Err(Error::invalid("camera.far", format!("far − near ({far} − {near}) overflows")));
                }
                return Ok(());
            }
            Projection::Spherical { near, far } => (near, far),
            Projection::Cylindrical { hfov_deg, near, far } => {
                finite("hfov_deg", hfov_deg)?;
                if !(hfov_deg > 0.0 && hfov_deg <= 360.0) {
                    return Err(Error::invalid("camera.hfov_deg", format!("{hfov_deg} is not in (0, 360]")));
                }
                (near, far)
            }
        };
        finite("near", near)?;
        finite("far", far)?;
        if near <= 0.0 {
            return Err(Error::invalid("camera.near", format!("{near} is not > 0 for a {} camera", self.name())));
        }
        if far <= near {
            return Err(Error::invalid("camera.far", format!("far {far} is not > near {near}")));
        }
        Ok(())
    }

    /// (near, far).
    pub fn near_far(&self) -> (f32, f32) {
        match *self {
            Projection::Perspective { near, far, .. }
            | Projection::Frustum { near, far, .. }
            | Projection::Orthographic { near, far, .. }
            | Projection::Spherical { near, far }
            | Projection::Cylindrical { near, far, .. } => (near, far),
        }
    }

    /// True for the two perspective variants.
    pub fn is_perspective(&self) -> bool {
        match self {
            Projection::Perspective { .. } | Projection::Frustum { .. } => true,
            Projection::Orthographic { .. } | Projection::Spherical { .. } | Projection::Cylindrical { .. } => false,
        }
    }

    /// True for the panoramic variants (spherical, cylindrical), which have no matrix.
    pub fn is_panoramic(&self) -> bool {
        matches!(self, Projection::Spherical { .. } | Projection::Cylindrical { .. })
    }

    /// The projection's name in scene files (`projection = "..."`).
    pub fn name(&self) -> &'static str {
        match self {
            Projection::Perspective { .. } => "perspective",
            Projection::Frustum { .. } => "frustum",
            Projection::Orthographic { .. } => "orthographic",
            Projection::Spherical { .. } => "spherical",
            Projection::Cylindrical { .. } => "cylindrical",
        }
    }

    /// The same projection with other near and far planes (a frustum keeps its angles).
    pub fn with_near_far(&self, new_near: f32, new_far: f32) -> Projection {
        match *self {
            Projection::Perspective { vfov_deg, .. } => {
                Projection::Perspective { vfov_deg, near: new_near, far: new_far }
            }
            Projection::Frustum { left, right, bottom, top, near, .. } => {
                let s = new_near / near;
                Projection::Frustum {
                    left: left * s,
                    right: right * s,
                    bottom: bottom * s,
                    top: top * s,
                    near: new_near,
                    far: new_far,
                }
            }
            Projection::Orthographic { half_height, .. } => {
                Projection::Orthographic { half_height, near: new_near, far: new_far }
            }
            Projection::Spherical { .. } => Projection::Spherical { near: new_near, far: new_far },
            Projection::Cylindrical { hfov_deg, .. } => {
                Projection::Cylindrical { hfov_deg, near: new_near, far: new_far }
            }
        }
    }

    /// The bounds (left, right, bottom, top) at the near plane (perspective) or of the view
    /// box (orthographic), for an image of the given aspect. For a panorama, the angular
    /// extent: longitude and latitude (radians) of a spherical image, the angle about the
    /// axis and the height on the unit cylinder of a cylindrical one.
    pub fn bounds(&self, aspect: f32) -> [f32; 4] {
        match *self {
            Projection::Perspective { vfov_deg, near, .. } => {
                let top = near * (vfov_deg.to_radians() * 0.5).tan();
                let right = top * aspect;
                [-right, right, -top, top]
            }
            Projection::Frustum { left, right, bottom, top, .. } => [left, right, bottom, top],
            Projection::Orthographic { half_height, .. } => {
                let hw = half_height * aspect;
                [-hw, hw, -half_height, half_height]
            }
            Projection::Spherical { .. } => {
                let (pi, half_pi) = (std::f32::consts::PI, std::f32::consts::FRAC_PI_2);
                [-pi, pi, -half_pi, half_pi]
            }
            Projection::Cylindrical { hfov_deg, .. } => {
                let half = 0.5 * hfov_deg.to_radians();
                [-half, half, -half / aspect, half / aspect]
            }
        }
    }

    /// The clip-from-camera matrix for an image of the given aspect (width / height).
    ///
    /// A panoramic projection has none (see the module docs); for one, this is the matrix of
    /// the 90° square perspective view along its axis (the central cube face), whose depth
    /// z_ndc of a point is the one the panorama's depth output gives at the same distance
    /// on the axis. Check [`Projection::is_panoramic`] before projecting points with it.
    pub fn matrix(&self, aspect: f32) -> Mat4 {
        let (n, f) = self.near_far();
        if self.is_panoramic() {
            return frustum_matrix(-n, n, -n, n, n, f);
        }
        let [l, r, b, t] = self.bounds(aspect);
        if self.is_perspective() {
            frustum_matrix(l, r, b, t, n, f)
        } else {
            orthographic_matrix(l, r, b, t, n, f)
        }
    }
}

/// The perspective frustum matrix (see the module docs).
///
/// The depth entries −(f+n)/(f−n) and −2fn/(f−n) are computed as written unless f + n or
/// 2fn overflow f32 (a far plane near 3·10³⁸), and then in the equivalent forms
/// −(1 + n/f)/(1 − n/f) and −2n·(f/(f−n)), which stay finite for every valid n < f.
pub fn frustum_matrix(l: f32, r: f32, b: f32, t: f32, n: f32, f: f32) -> Mat4 {
    let c = -(f + n) / (f - n);
    let c = if c.is_finite() { c } else { -(1.0 + n / f) / (1.0 - n / f) };
    let d = -2.0 * f * n / (f - n);
    let d = if d.is_finite() { d } else { -2.0 * n * (f / (f - n)) };
    Mat4::from_cols(
        Vec4::new(2.0 * n / (r - l), 0.0, 0.0, 0.0),
        Vec4::new(0.0, 2.0 * n / (t - b), 0.0, 0.0),
        Vec4::new((r + l) / (r - l), (t + b) / (t - b), c, -1.0),
        Vec4::new(0.0, 0.0, d, 0.0),
    )
}

/// The orthographic matrix: maps the box [l, r] × [b, t] × [−n, −f] to NDC [−1, 1]³, w = 1.
pub fn orthographic_matrix(l: f32, r: f32, b: f32, t: f32, n: f32, f: f32) -> Mat4 {
    Mat4::from_cols(
        Vec4::new(2.0 / (r - l), 0.0, 0.0, 0.0),
        Vec4::new(0.0, 2.0 / (t - b), 0.0, 0.0),
        Vec4::new(0.0, 0.0, -2.0 / (f - n), 0.0),
        Vec4::new(-(r + l) / (r - l), -(t + b) / (t - b), -(f + n) / (f - n), 1.0),
    )
}

/// The notes' NDC depth of a point at distance `d` = −z_eye in front of a perspective
/// camera: z' = (d(f+n) − 2fn) / (d(f−n)).
pub fn ndc_depth(d: f32, near: f32, far: f32) -> f32 {
    (d * (far + near) - 2.0 * far * near) / (d * (far - near))
}

/// The inverse of [`ndc_depth`]: the distance in front of the camera of NDC depth z'.
pub fn distance_from_ndc_depth(z_ndc: f32, near: f32, far: f32) -> f32 {
    2.0 * far * near / ((far + near) - z_ndc * (far - near))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn notes_depth_formula_matches_the_matrix() {
        let (n, f) = (0.5, 40.0);
        let m = Projection::Perspective { vfov_deg: 60.0, near: n, far: f }.matrix(1.5);
        for d in [0.5, 0.7, 1.0, 3.0, 10.0, 39.0, 40.0] {
            let c = m * Vec4::new(0.1, -0.2, -d, 1.0);
            assert!((c.w - d).abs() < 1e-6, "w = -z_eye");
            let z = c.z / c.w;
            assert!((z - ndc_depth(d, n, f)).abs() < 1e-5);
            assert!((distance_from_ndc_depth(z, n, f) - d).abs() < 1e-3 * d);
        }
        assert!((ndc_depth(n, n, f) + 1.0).abs() < 1e-6);
        assert!((ndc_depth(f, n, f) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn frustum_corners_map_to_ndc_corners() {
        let (l, r, b, t, n, f) = (-0.3, 0.5, -0.2, 0.4, 0.5, 10.0);
        let m = frustum_matrix(l, r, b, t, n, f);
        let corner = |x: f32, y: f32, d: f32| {
            let c = m * Vec3::new(x * d / n, y * d / n, -d).extend(1.0);
            c.truncate() / c.w
        };
        assert!(corner(l, b, n).abs_diff_eq(Vec3::new(-1.0, -1.0, -1.0), 1e-5));
        assert!(corner(r, t, n).abs_diff_eq(Vec3::new(1.0, 1.0, -1.0), 1e-5));
        assert!(corner(r, b, f).abs_diff_eq(Vec3::new(1.0, -1.0, 1.0), 1e-4));
    }

    #[test]
    fn notes_matrix_is_ours_with_z_flipped() {
        // The notes' matrix (typo fixed), camera looking down +z.
        let (l, r, b, t, n, f) = (-0.3f32, 0.5, -0.2, 0.4, 0.5, 10.0);
        let notes = Mat4::from_cols(
            Vec4::new(2.0 * n / (r - l), 0.0, 0.0, 0.0),
            Vec4::new(0.0, 2.0 * n / (t - b), 0.0, 0.0),
            Vec4::new(-(r + l) / (r - l), -(t + b) / (t - b), (f + n) / (f - n), 1.0),
            Vec4::new(0.0, 0.0, -2.0 * f * n / (f - n), 0.0),
        );
        let flip = Mat4::from_diagonal(Vec4::new(1.0, 1.0, -1.0, 1.0));
        assert!((notes * flip).abs_diff_eq(frustum_matrix(l, r, b, t, n, f), 1e-6));
    }

    #[test]
    fn orthographic_maps_box_to_cube() {
        let m = Projection::Orthographic { half_height: 2.0, near: 1.0, far: 5.0 }.matrix(2.0);
        let p = m * Vec4::new(4.0, -2.0, -5.0, 1.0);
        assert!(p.truncate().abs_diff_eq(Vec3::new(1.0, -1.0, 1.0), 1e-6));
        assert_eq!(p.w, 1.0);
    }

    #[test]
    fn a_far_plane_near_f32_max_gives_a_finite_matrix() {
        let m = Projection::Perspective { vfov_deg: 45.0, near: 0.1, far: 3e38 }.matrix(1.0);
        assert!(m.to_cols_array().iter().all(|v| v.is_finite()), "{m}");
        let c = m * Vec4::new(0.0, 0.0, -5.0, 1.0);
        // z_ndc = 1 − 2n/d for f ≫ d.
        assert!((c.z / c.w - (1.0 - 0.2 / 5.0)).abs() < 1e-6, "{c}");
        // Ordinary planes keep the formula as written (bit for bit).
        let (n, f) = (0.1f32, 1000.0f32);
        let m = Projection::Perspective { vfov_deg: 45.0, near: n, far: f }.matrix(1.0);
        assert_eq!(m.w_axis.z, -2.0 * f * n / (f - n));
        assert!(Projection::Orthographic { half_height: 1.0, near: -3e38, far: 3e38 }.validate().is_err());
    }

    #[test]
    fn validation_names_the_field() {
        let e = Projection::Perspective { vfov_deg: 45.0, near: 0.0, far: 1.0 }.validate().unwrap_err();
        assert!(e.to_string().contains("camera.near"));
        let e = Projection::Perspective { vfov_deg: 200.0, near: 0.1, far: 1.0 }.validate().unwrap_err();
        assert!(e.to_string().contains("fov"));
        assert!(Projection::Frustum { left: 1.0, right: -1.0, bottom: -1.0, top: 1.0, near: 0.1, far: 2.0 }
            .validate()
            .is_err());
    }
}
