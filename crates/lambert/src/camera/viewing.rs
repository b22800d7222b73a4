//! The viewing transformation (notes: "Viewing Transformation").
//!
//! From the eye point, the look-at point and the up vector:
//! - look-at direction l̂ = normalize(lookat − eye),
//! - right vector r̂ = normalize(l̂ × up),
//! - true up û = r̂ × l̂,
//! - R_v has rows r̂ᵀ, ûᵀ, −l̂ᵀ (so the camera looks down −z),
//! - V = R_v T(−eye), whose last column is (−r̂·eye, −û·eye, l̂·eye, 1).
//!
//! The notes print the third row of V with +l̂ components; with R_v's third row −l̂ᵀ the
//! product has −l̂ components there and +l̂·eye in the last column, which is what we build.

use crate::math::{Mat3, Mat4, Transform, Vec3, Vec4};
use crate::{Error, Result};

/// Below this, |l̂ × up| means `up` is (nearly) parallel to the view direction:
/// sin of about 0.06°, where the right vector stops being numerically meaningful.
pub const PARALLEL_UP_SINE: f32 = 1e-3;

/// The rotation R_v (rows r̂, û, −l̂) for a camera looking along `look_dir` with `up`.
///
/// # Errors
/// When `look_dir` is zero or `up` is zero or parallel to it.
pub fn view_rotation(look_dir: Vec3, up: Vec3) -> Result<Mat4> {
    let l = crate::math::vector::normalize(look_dir)
        .ok_or_else(|| Error::invalid("camera", "eye point equals look-at point (no view direction)"))?;
    let up = crate::math::vector::normalize(up).ok_or_else(|| Error::invalid("camera.up", "up vector is zero"))?;
    let r = l.cross(up);
    if r.length() < PARALLEL_UP_SINE {
        return Err(Error::invalid("camera.up", "up vector is parallel to the view direction"));
    }
    let r = r.normalize();
    let u = r.cross(l);
    // Rows r̂ᵀ, ûᵀ, −l̂ᵀ; glam builds from columns, so transpose.
    Ok(Mat4::from_cols(r.extend(0.0), u.extend(0.0), (-l).extend(0.0), Vec4::W).transpose())
}

/// The largest coordinate magnitude of an eye or look-at point: beyond it, f32's spacing
/// exceeds 10⁸ units and the view matrix's products overflow or lose the view direction.
pub const MAX_COORDINATE: f32 = 1e18;

/// V = R_v T(−eye): camera (eye) space from world space.
///
/// # Errors
/// When a point is not finite or beyond [`MAX_COORDINATE`], eye == look-at, or `up` is
/// parallel to the view direction.
pub fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> Result<Transform> {
    for (name, p) in [("camera.eye", eye), ("camera.look_at", target)] {
        if !p.is_finite() {
            return Err(Error::invalid(name, format!("{p} is not finite")));
        }
        if p.abs().max_element() > MAX_COORDINATE {
            return Err(Error::invalid(
                name,
                format!("{p} is beyond the largest supported coordinate magnitude ({MAX_COORDINATE:e})"),
            ));
        }
    }
    let rv = view_rotation(target - eye, up)?;
    // V = R_v · T(−eye), and its inverse T(eye) · R_vᵀ exactly (so the camera's eye is the
    // given point, however far from the origin).
    let v = Transform::rigid(Mat3::from_mat4(rv), eye);
    if !v.matrix().is_finite() || !v.inverse_matrix().is_finite() {
        return Err(Error::invalid("camera.eye", format!("{eye}: the view matrix is not finite in f32")));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_and_non_finite_points_are_errors_not_panics() {
        for eye in [Vec3::splat(3e38), Vec3::new(0.0, 0.0, 2e19), Vec3::new(f32::NAN, 0.0, 1.0), Vec3::INFINITY] {
            let e = look_at(eye, Vec3::ZERO, Vec3::Y).unwrap_err().to_string();
            assert!(e.contains("camera.eye"), "{eye}: {e}");
        }
        let e = look_at(Vec3::Z, Vec3::splat(-1e30), Vec3::Y).unwrap_err().to_string();
        assert!(e.contains("camera.look_at") && e.contains("largest supported"), "{e}");
        assert!(look_at(Vec3::new(0.0, 0.0, 1e17), Vec3::ZERO, Vec3::Y).is_ok());
    }

    #[test]
    fn matches_the_notes_closed_form() {
        let eye = Vec3::new(3.0, 1.0, 2.0);
        let target = Vec3::new(-1.0, 0.0, 0.5);
        let v = look_at(eye, target, Vec3::Y).unwrap().matrix();
        let l = (target - eye).normalize();
        let r = l.cross(Vec3::Y).normalize();
        let u = r.cross(l);
        let row = |i: usize| v.row(i);
        assert!(row(0).abs_diff_eq(r.extend(-r.dot(eye)), 1e-5));
        assert!(row(1).abs_diff_eq(u.extend(-u.dot(eye)), 1e-5));
        assert!(row(2).abs_diff_eq((-l).extend(l.dot(eye)), 1e-5));
        assert!(row(3).abs_diff_eq(Vec4::W, 0.0));
        // The eye maps to the origin; the target to the −z axis.
        assert!(v.transform_point3(eye).length() < 1e-5);
        let t = v.transform_point3(target);
        assert!(t.x.abs() < 1e-5 && t.y.abs() < 1e-5 && t.z < 0.0);
    }

    #[test]
    fn rotation_is_orthonormal() {
        let rv = view_rotation(Vec3::new(1.0, -2.0, 0.3), Vec3::new(0.1, 1.0, 0.0)).unwrap();
        assert!((rv * rv.transpose()).abs_diff_eq(Mat4::IDENTITY, 1e-5));
        assert!((rv.determinant() - 1.0).abs() < 1e-5);
    }

    #[test]
    fn degenerate_cameras_are_errors() {
        assert!(look_at(Vec3::ONE, Vec3::ONE, Vec3::Y).is_err());
        assert!(look_at(Vec3::ZERO, Vec3::Y * 3.0, Vec3::Y).is_err());
        assert!(look_at(Vec3::ZERO, Vec3::Z, Vec3::ZERO).is_err());
    }
}
