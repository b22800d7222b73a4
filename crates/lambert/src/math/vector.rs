//! The vector equations of the notes ("Vector Equations"), where glam does not name them.
//!
//! | notes | here |
//! | --- | --- |
//! | direction angle θ = arccos(x_a / ‖a‖) (the notes print `cos`: a typo) | [`direction_angle`] |
//! | angle from the dot product θ = arccos(a·b / (‖a‖‖b‖)) | [`angle_between`] |
//! | scalar projection ‖a→b‖ = ‖a‖ cos θ = a·b / ‖b‖ (the first line of the notes divides by ‖a‖: a typo) | [`scalar_projection`] |
//! | vector projection of a onto b | [`vector_projection`] |
//! | ‖a × b‖ = ‖a‖‖b‖ sin θ, and a × b with k = x_a y_b − y_a x_b (typo fixed) | [`cross`] (= glam's `Vec3::cross`) |
//! | v̂ = v / √(v_x² + v_y² + v_z²) | [`normalize`] |
//! | n = (v₁ − v₀) × (v₂ − v₀) | [`triangle_normal`] |
//!
//! Degenerate inputs (a zero vector) give `None` rather than NaN.

use glam::Vec3;

/// Below this squared length a vector is treated as zero: it has no direction.
/// (1e-30 is far below any geometry Lambert handles but well above f32's subnormals.)
pub const ZERO_LENGTH_SQUARED: f32 = 1e-30;

/// The angle (radians) between `a` and the x axis: θ = arccos(x_a / ‖a‖).
pub fn direction_angle(a: Vec3) -> Option<f32> {
    let len = a.length();
    (len * len > ZERO_LENGTH_SQUARED).then(|| (a.x / len).clamp(-1.0, 1.0).acos())
}

/// The angle (radians, in [0, π]) between `a` and `b`: θ = arccos(a·b / (‖a‖‖b‖)).
pub fn angle_between(a: Vec3, b: Vec3) -> Option<f32> {
    let denom = (a.length_squared() * b.length_squared()).sqrt();
    (denom > ZERO_LENGTH_SQUARED).then(|| (a.dot(b) / denom).clamp(-1.0, 1.0).acos())
}

/// The signed length of the projection of `a` onto the direction of `b`: a·b / ‖b‖.
pub fn scalar_projection(a: Vec3, b: Vec3) -> Option<f32> {
    let len = b.length();
    (len * len > ZERO_LENGTH_SQUARED).then(|| a.dot(b) / len)
}

/// The projection of `a` onto `b`: (a·b / ‖b‖²) b.
pub fn vector_projection(a: Vec3, b: Vec3) -> Option<Vec3> {
    let len2 = b.length_squared();
    (len2 > ZERO_LENGTH_SQUARED).then(|| b * (a.dot(b) / len2))
}

/// The cross product a × b = (y_a z_b − z_a y_b, z_a x_b − x_a z_b, x_a y_b − y_a x_b).
pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    Vec3::new(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x)
}

/// v̂ = v / ‖v‖, or `None` for a zero vector.
pub fn normalize(v: Vec3) -> Option<Vec3> {
    let len2 = v.length_squared();
    (len2 > ZERO_LENGTH_SQUARED).then(|| v / len2.sqrt())
}

/// The (unnormalized) normal of triangle v₀v₁v₂: (v₁ − v₀) × (v₂ − v₀). Its length is twice
/// the triangle's area; it points towards a viewer who sees v₀, v₁, v₂ counter-clockwise.
pub fn triangle_normal(v0: Vec3, v1: Vec3, v2: Vec3) -> Vec3 {
    cross(v1 - v0, v2 - v0)
}

/// The unit normal of a triangle, or `None` for a zero-area triangle.
pub fn triangle_unit_normal(v0: Vec3, v1: Vec3, v2: Vec3) -> Option<Vec3> {
    normalize(triangle_normal(v0, v1, v2))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn v3() -> impl Strategy<Value = Vec3> {
        (-100.0f32..100.0, -100.0f32..100.0, -100.0f32..100.0).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    #[test]
    fn direction_angle_of_axes() {
        assert!((direction_angle(Vec3::X).unwrap()).abs() < 1e-6);
        assert!((direction_angle(Vec3::Y).unwrap() - std::f32::consts::FRAC_PI_2).abs() < 1e-6);
        assert!((direction_angle(-Vec3::X).unwrap() - std::f32::consts::PI).abs() < 1e-6);
        assert_eq!(direction_angle(Vec3::ZERO), None);
    }

    #[test]
    fn projection_divides_by_the_target_length() {
        // a = (3, 4, 0) onto b = (10, 0, 0): the shadow of a on the x axis has length 3.
        let a = Vec3::new(3.0, 4.0, 0.0);
        let b = Vec3::new(10.0, 0.0, 0.0);
        assert!((scalar_projection(a, b).unwrap() - 3.0).abs() < 1e-6);
        assert!((vector_projection(a, b).unwrap() - Vec3::new(3.0, 0.0, 0.0)).length() < 1e-6);
    }

    #[test]
    fn triangle_normal_is_ccw_and_twice_the_area() {
        let n = triangle_normal(Vec3::ZERO, Vec3::X, Vec3::Y);
        assert_eq!(n, Vec3::Z);
        assert!(triangle_unit_normal(Vec3::ZERO, Vec3::X, Vec3::X * 2.0).is_none());
    }

    proptest! {
        #[test]
        fn cross_matches_glam_and_is_orthogonal(a in v3(), b in v3()) {
            let c = cross(a, b);
            prop_assert!((c - a.cross(b)).length() <= 1e-3 * (1.0 + c.length()));
            let scale = a.length() * b.length() * (a.length() + b.length()) + 1.0;
            prop_assert!(c.dot(a).abs() <= 1e-4 * scale);
            prop_assert!(c.dot(b).abs() <= 1e-4 * scale);
        }

        #[test]
        fn cross_length_is_sine_law(a in v3(), b in v3()) {
            prop_assume!(a.length() > 1e-2 && b.length() > 1e-2);
            let theta = angle_between(a, b).unwrap();
            let expected = a.length() * b.length() * theta.sin();
            let got = cross(a, b).length();
            prop_assert!((got - expected).abs() <= 2e-3 * a.length() * b.length() + 1e-3);
        }

        #[test]
        fn dot_is_cosine_law(a in v3(), b in v3()) {
            prop_assume!(a.length() > 1e-2 && b.length() > 1e-2);
            let theta = angle_between(a, b).unwrap();
            let expected = a.length() * b.length() * theta.cos();
            prop_assert!((a.dot(b) - expected).abs() <= 2e-3 * a.length() * b.length());
        }

        #[test]
        fn normalize_gives_unit_length(v in v3()) {
            prop_assume!(v.length() > 1e-3);
            prop_assert!((normalize(v).unwrap().length() - 1.0).abs() < 1e-5);
        }
    }
}
