//! An affine or projective transform stored with its inverse.
//!
//! Points transform by M, vectors by M's upper 3×3, and normals by the inverse transpose
//! (so they stay perpendicular to transformed tangents). Names follow `dst_from_src`:
//! `camera_from_world * world_from_object` is `camera_from_object`.

use glam::{Mat3, Mat4, Quat, Vec3, Vec4};

/// A 4×4 transform and its inverse.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Transform {
    m: Mat4,
    inv: Mat4,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Self = Self { m: Mat4::IDENTITY, inv: Mat4::IDENTITY };

    /// A rigid motion R·T(−p) (a rotation after moving `p` to the origin: a viewing
    /// transform), with its inverse T(p)·Rᵀ formed exactly rather than by inverting the
    /// matrix: far from the origin a numeric inverse would put `p` back only to within a few
    /// of its ulps (0.01 at 10⁵). `rotation` must be orthonormal.
    pub fn rigid(rotation: Mat3, p: Vec3) -> Self {
        let r = Mat4::from_mat3(rotation);
        Self { m: r * Mat4::from_translation(-p), inv: Mat4::from_translation(p) * r.transpose() }
    }

    /// A transform from a matrix; `None` if the matrix is singular or not finite.
    pub fn from_matrix(m: Mat4) -> Option<Self> {
        let det = m.determinant();
        if !det.is_finite() || det.abs() < 1e-20 || !m.is_finite() {
            return None;
        }
        Some(Self { m, inv: m.inverse() })
    }

    /// A translation by `t`.
    pub fn translate(t: Vec3) -> Self {
        Self { m: Mat4::from_translation(t), inv: Mat4::from_translation(-t) }
    }

    /// A (non-zero) scale; `None` if any factor is zero or not finite.
    pub fn scale(s: Vec3) -> Option<Self> {
        Self::from_matrix(Mat4::from_scale(s))
    }

    /// A rotation by a unit quaternion.
    pub fn rotate(q: Quat) -> Self {
        let q = q.normalize();
        Self { m: Mat4::from_quat(q), inv: Mat4::from_quat(q.conjugate()) }
    }

    /// A rotation by `angle` radians about `axis`; `None` for a zero axis.
    pub fn rotate_axis(axis: Vec3, angle: f32) -> Option<Self> {
        let axis = crate::math::vector::normalize(axis)?;
        Some(Self::rotate(Quat::from_axis_angle(axis, angle)))
    }

    /// Translation × rotation × scale, as glTF and the scene file compose them.
    pub fn from_trs(t: Vec3, r: Quat, s: Vec3) -> Option<Self> {
        Self::from_matrix(Mat4::from_scale_rotation_translation(s, r.normalize(), t))
    }

    /// Translation × rotation × scale with its inverse S⁻¹·R⁻¹·T⁻¹ formed from the parts
    /// (no matrix inversion: motion blur builds one per ray). `r` must be a unit quaternion
    /// and no factor of `s` zero.
    pub fn from_trs_parts(t: Vec3, r: Quat, s: Vec3) -> Self {
        let m = Mat4::from_scale_rotation_translation(s, r, t);
        let inv = Mat4::from_scale(s.recip()) * Mat4::from_quat(r.conjugate()) * Mat4::from_translation(-t);
        Self { m, inv }
    }

    /// The matrix.
    pub fn matrix(&self) -> Mat4 {
        self.m
    }

    /// The inverse matrix.
    pub fn inverse_matrix(&self) -> Mat4 {
        self.inv
    }

    /// The inverse transform.
    pub fn inverse(&self) -> Self {
        Self { m: self.inv, inv: self.m }
    }

    /// Transforms a point (w = 1), dividing by w if the matrix is projective.
    pub fn point(&self, p: Vec3) -> Vec3 {
        let h = self.m * p.extend(1.0);
        if h.w == 1.0 {
            h.truncate()
        } else {
            h.truncate() / h.w
        }
    }

    /// Transforms a point to homogeneous coordinates (no divide).
    pub fn point_h(&self, p: Vec3) -> Vec4 {
        self.m * p.extend(1.0)
    }

    /// Transforms a direction (w = 0).
    pub fn vector(&self, v: Vec3) -> Vec3 {
        self.m.transform_vector3(v)
    }

    /// Transforms a surface normal by the inverse transpose (not normalized).
    pub fn normal(&self, n: Vec3) -> Vec3 {
        self.normal_matrix() * n
    }

    /// The inverse transpose of the upper 3×3, which transforms normals.
    pub fn normal_matrix(&self) -> Mat3 {
        Mat3::from_mat4(self.inv).transpose()
    }

    /// True when the transform mirrors (negative determinant), which flips triangle winding.
    pub fn swaps_handedness(&self) -> bool {
        Mat3::from_mat4(self.m).determinant() < 0.0
    }
}

impl std::ops::Mul for Transform {
    type Output = Transform;
    fn mul(self, rhs: Transform) -> Transform {
        Transform { m: self.m * rhs.m, inv: rhs.inv * self.inv }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transform_times_inverse_is_identity() {
        let t = Transform::translate(Vec3::new(1.0, 2.0, 3.0))
            * Transform::rotate_axis(Vec3::new(1.0, 1.0, 0.0), 0.7).unwrap()
            * Transform::scale(Vec3::new(2.0, 0.5, 3.0)).unwrap();
        let id = (t * t.inverse()).matrix();
        assert!(id.abs_diff_eq(Mat4::IDENTITY, 1e-5), "{id}");
        let p = Vec3::new(0.3, -4.0, 9.0);
        assert!((t.inverse().point(t.point(p)) - p).length() < 1e-4);
    }

    #[test]
    fn normals_stay_perpendicular_under_nonuniform_scale() {
        let t = Transform::scale(Vec3::new(4.0, 1.0, 1.0)).unwrap();
        // The plane x + y = 0 has normal (1, 1, 0) and tangent (1, -1, 0).
        let n = t.normal(Vec3::new(1.0, 1.0, 0.0));
        let tangent = t.vector(Vec3::new(1.0, -1.0, 0.0));
        assert!(n.dot(tangent).abs() < 1e-6);
    }

    #[test]
    fn singular_matrices_are_refused() {
        assert!(Transform::scale(Vec3::new(1.0, 0.0, 1.0)).is_none());
        assert!(Transform::from_matrix(Mat4::from_cols_array(&[f32::NAN; 16])).is_none());
    }

    #[test]
    fn mirror_swaps_handedness() {
        assert!(Transform::scale(Vec3::new(-1.0, 1.0, 1.0)).unwrap().swaps_handedness());
        assert!(!Transform::translate(Vec3::ONE).swaps_handedness());
    }
}
