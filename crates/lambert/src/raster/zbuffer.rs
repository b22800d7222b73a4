//! The z-buffer (notes: "Pixel-Level Visibility: Z-buffering").
//!
//! ```text
//! initialize zbuf to the maximal value
//! for each sample (i, j) covered by a primitive:
//!     if znew(i, j) < zbuf(i, j):  zbuf(i, j) = znew(i, j); write the sample
//! ```
//!
//! Depth is the window depth z_w = (z_ndc + 1)/2 ∈ [0, 1] of the notes' non-linear mapping
//! z' = (z(f+n) − 2fn)/(z(f−n)), interpolated linearly in screen space
//! (z = A_z x + B_z y + C_z). Two storage formats:
//! - [`DepthFormat::Float32`]: the f32 value itself. Stored as its bit pattern, which orders
//!   non-negative floats exactly like the floats, so both formats share one integer test.
//! - [`DepthFormat::Fixed24`]: round(z_w · (2²⁴ − 1)), the "typically 24 bits" of the notes.
//!
//! The buffer is cleared to the largest representable depth (1.0, i.e. the far plane); with
//! the strict less-than test a fragment exactly on the far plane is not drawn (as in OpenGL).
//!
//! Polygon offset (depth bias, the notes' remedy for z-fighting) adds
//! `factor · max(|∂z/∂x|, |∂z/∂y|) + units · r` to every depth of a triangle, where r is the
//! smallest resolvable difference: 2⁻²⁴ for fixed24, and 2^(e − 23) for float32 with e the
//! exponent of the triangle's largest depth (OpenGL's definitions).

crate::names::named_enum! {
    /// How the z-buffer stores depth (notes: "Typically 24 bits"; setting `depth_format`).
    #[derive(Default)]
    pub enum DepthFormat: "depth format" {
        /// 32-bit float window depth.
        #[default]
        Float32 = "float32",
        /// 24-bit unsigned fixed point, z_w · (2²⁴ − 1) rounded to nearest.
        Fixed24 = "fixed24",
    }
}

/// The z-buffer's settings (keys `depth_format`, `depth_bias_factor`, `depth_bias_units`,
/// `reversed_z`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DepthSettings {
    /// Storage format.
    pub format: DepthFormat,
    /// Polygon offset: multiple of the triangle's maximum depth slope.
    pub bias_factor: f32,
    /// Polygon offset: multiple of the smallest resolvable depth difference.
    pub bias_units: f32,
    /// Reversed-z: the buffer stores 1 − z_w (computed from 1/w, so far depths keep float
    /// precision) and nearer means larger. Only with [`DepthFormat::Float32`].
    pub reversed_z: bool,
}

/// The smallest step of the stored depth just below 1, in both formats: float32's spacing
/// in [½, 1) is 2⁻²⁴, fixed24's step 1/(2²⁴ − 1).
pub const STEP_BELOW_ONE: f32 = 1.0 / 16_777_216.0;

/// The fraction of the frustum just before the far plane where depths may collapse onto the
/// far plane without complaint: every z-buffer loses a sliver there (OpenGL too); 1 % of the
/// far distance is far more than the defaults (near 0.1, far 1000) lose (0.06 %).
pub const FAR_SLACK: f32 = 0.01;

/// Checks that the z-buffer can draw a scene whose geometry lies between eye depths
/// `scene_depth` = (nearest, farthest) (d = −z_eye) through a camera with planes `near`,
/// `far`.
///
/// Without reversed-z a perspective camera stores z_w with 1 − z_w = n(f − d)/(d(f − n)),
/// which is below one depth step ([`STEP_BELOW_ONE`]) for every d beyond
/// d* = f / (1 + 2⁻²⁴ (f − n)/n): such points store 1.0, the cleared far-plane value, and
/// the strict depth test drops them. With near = 10⁻⁷ and far = 100, d* ≈ 1.65 and a scene
/// 5 units away renders black, while the ray tracer draws it. The check fails when scene
/// geometry lies beyond d* and before the last [`FAR_SLACK`] of the frustum. Reversed-z
/// (z_r ≈ n/d, a float far from 1) and orthographic cameras (z_w linear in d) have no such
/// limit, nor does a far plane as large as 3·10³⁸ with an ordinary near plane
/// (d* ≈ 2²⁴·n).
///
/// # Errors
/// Names `camera.near` (raising it is the remedy; lowering far barely moves d*), with the
/// distance beyond which the scene vanishes, the near plane that would draw it, and
/// reversed-z.
pub fn check_planes(
    near: f32,
    far: f32,
    perspective: bool,
    settings: &DepthSettings,
    scene_depth: (f32, f32),
) -> crate::Result<()> {
    if !perspective || settings.reversed_z {
        return Ok(());
    }
    // In f64, so that (f − n)/n cannot overflow.
    let (n, f, step) = (near as f64, far as f64, STEP_BELOW_ONE as f64);
    let (lo, hi) = ((scene_depth.0 as f64).max(n), (scene_depth.1 as f64).min(f * (1.0 - FAR_SLACK as f64)));
    // d* = f / (1 + 2⁻²⁴ (f − n)/n).
    let vanish = f / (1.0 + step * ((f - n) / n));
    if !(hi > lo && hi > vanish) {
        return Ok(());
    }
    // The near plane whose d* is `hi`: n = f / (1 + 2²⁴ (f/hi − 1)).
    let needed = f / (1.0 + (f / hi - 1.0) / step);
    Err(crate::Error::invalid(
        "camera.near",
        format!(
            "near {near} with far {far} leaves the z-buffer no depth step beyond {vanish:.4e} from the camera, \
             where the scene reaches {hi:.4e}: it would be dropped as if on the far plane (1 - z_w below 2^-24); \
             use near >= {needed:.4e} or reversed_z = true (depth_format = \"float32\")"
        ),
    ))
}

/// The largest 24-bit depth.
pub const FIXED24_MAX: u32 = (1 << 24) - 1;

/// Reversed-z (a beyond-the-notes option, float32 only): the buffer holds
/// z_r = 1 − z_w = n(f − d)/(d(f − n)), computed directly from 1/w rather than as 1 − z_w, so the
/// float's dense exponents near 0 serve the far range instead of being wasted near 1; nearer is
/// larger, so the stored key is the bitwise complement of z_r's bits (the less-than test then
/// still means "nearer"). See [`depth_key_reversed`].
///
/// The cleared value of the buffer: the far plane, in `format`.
#[inline]
pub fn clear_key(format: DepthFormat) -> u32 {
    match format {
        DepthFormat::Float32 => 1.0f32.to_bits(),
        DepthFormat::Fixed24 => FIXED24_MAX,
    }
}

/// The stored key of a window depth (clamped to [0, 1]).
#[inline]
pub fn depth_key(format: DepthFormat, z: f32) -> u32 {
    let z = z.clamp(0.0, 1.0);
    match format {
        // +0.0 for any z ≤ 0 (clamp turns −0.0 into... −0.0; `+ 0.0` makes it +0.0).
        DepthFormat::Float32 => (z + 0.0).to_bits(),
        DepthFormat::Fixed24 => (z * FIXED24_MAX as f32).round() as u32,
    }
}

/// The key of a reversed depth z_r ∈ [0, 1] (1 = near plane): `!bits(z_r)`, so that a
/// larger z_r (nearer) gives a smaller key. The cleared value, z_r = 0 at the far plane, is
/// `u32::MAX`.
#[inline]
pub fn depth_key_reversed(z_r: f32) -> u32 {
    !((z_r.clamp(0.0, 1.0) + 0.0).to_bits())
}

/// The reversed depth a key stands for.
#[inline]
pub fn key_depth_reversed(key: u32) -> f32 {
    f32::from_bits(!key)
}

/// The window depth a key stands for.
#[inline]
pub fn key_depth(format: DepthFormat, key: u32) -> f32 {
    match format {
        DepthFormat::Float32 => f32::from_bits(key),
        DepthFormat::Fixed24 => key as f32 / FIXED24_MAX as f32,
    }
}

/// The smallest resolvable depth difference r at depth up to `max_z`.
pub fn resolvable_step(format: DepthFormat, max_z: f32) -> f32 {
    match format {
        DepthFormat::Fixed24 => 1.0 / FIXED24_MAX as f32,
        DepthFormat::Float32 => {
            let z = max_z.abs().max(f32::MIN_POSITIVE);
            let e = ((z.to_bits() >> 23) & 0xFF) as i32 - 127;
            (2.0f32).powi(e - 23)
        }
    }
}

/// The polygon offset of a triangle: factor · max slope + units · r.
pub fn polygon_offset(format: DepthFormat, factor: f32, units: f32, dzdx: f32, dzdy: f32, max_z: f32) -> f32 {
    if factor == 0.0 && units == 0.0 {
        return 0.0;
    }
    factor * dzdx.abs().max(dzdy.abs()) + units * resolvable_step(format, max_z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_preserve_order_in_both_formats() {
        for f in [DepthFormat::Float32, DepthFormat::Fixed24] {
            let mut prev = None;
            for i in 0..=1000 {
                let z = i as f32 / 1000.0;
                let k = depth_key(f, z);
                if let Some(p) = prev {
                    assert!(k >= p);
                }
                prev = Some(k);
                assert!((key_depth(f, k) - z).abs() <= 1.0 / FIXED24_MAX as f32);
            }
            assert_eq!(depth_key(f, 1.0), clear_key(f));
            assert_eq!(depth_key(f, -0.5), depth_key(f, 0.0));
        }
        assert_eq!(depth_key(DepthFormat::Float32, -0.0), 0);
    }

    #[test]
    fn fixed24_merges_nearby_depths_float_does_not() {
        let (a, b) = (0.25f32, 0.25f32 + 2e-8);
        assert_eq!(depth_key(DepthFormat::Fixed24, a), depth_key(DepthFormat::Fixed24, b));
        assert!(depth_key(DepthFormat::Float32, a) < depth_key(DepthFormat::Float32, b));
    }

    #[test]
    fn reversed_keys_order_nearer_first() {
        assert_eq!(depth_key_reversed(0.0), u32::MAX);
        assert!(depth_key_reversed(0.9) < depth_key_reversed(0.1));
        assert_eq!(key_depth_reversed(depth_key_reversed(0.375)), 0.375);
        // Far away (z_r near 0) reversed floats still tell 1e-9 apart; z_w near 1 cannot.
        assert_ne!(depth_key_reversed(2e-9), depth_key_reversed(3e-9));
        assert_eq!(depth_key(DepthFormat::Float32, 1.0 - 2e-9), depth_key(DepthFormat::Float32, 1.0 - 3e-9));
    }

    #[test]
    fn planes_the_zbuffer_cannot_draw_name_the_field() {
        let d = DepthSettings::default();
        let scene = (4.0, 12.0);
        check_planes(0.1, 1000.0, true, &d, scene).unwrap();
        // A far plane near f32::MAX with an ordinary near plane draws the scene.
        check_planes(0.1, 3e38, true, &d, scene).unwrap();
        // The scene 4..12 away, with everything beyond 1.65 lost.
        let e = check_planes(1e-7, 100.0, true, &d, scene).unwrap_err().to_string();
        assert!(e.contains("camera.near") && e.contains("beyond 1.65") && e.contains("reversed_z"), "{e}");
        // The near plane it suggests works, and a scene nearer than d* is fine.
        let needed: f32 = e.split("near >= ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
        check_planes(needed * 1.01, 100.0, true, &d, scene).unwrap();
        check_planes(1e-7, 100.0, true, &d, (0.5, 1.5)).unwrap();
        // Only the last 1 % before the far plane may collapse.
        check_planes(0.01, 1000.0, true, &d, (1.0, 5000.0)).unwrap();
        assert!(check_planes(1e-3, 1000.0, true, &d, (1.0, 5000.0)).is_err());
        // Reversed-z and orthographic cameras have no such limit.
        check_planes(1e-7, 3e38, true, &DepthSettings { reversed_z: true, ..d }, scene).unwrap();
        check_planes(1e-7, 3e38, false, &d, scene).unwrap();
        // d* is where the stored depth reaches 1: a point at 0.9 d* stays below it.
        let (n, f) = (1e-7f32, 100.0f32);
        let vanish = f / (1.0 + STEP_BELOW_ONE * ((f - n) / n)); // no overflow for these planes
        let z = |dist: f32| (crate::camera::projection::ndc_depth(dist, n, f) + 1.0) * 0.5;
        assert!(depth_key(DepthFormat::Float32, z(0.9 * vanish)) < clear_key(DepthFormat::Float32));
        assert_eq!(depth_key(DepthFormat::Float32, z(1.2 * vanish)), clear_key(DepthFormat::Float32));
    }

    #[test]
    fn offset_uses_slope_and_units() {
        let o = polygon_offset(DepthFormat::Fixed24, 2.0, 3.0, 0.001, -0.004, 0.5);
        assert!((o - (0.008 + 3.0 / FIXED24_MAX as f32)).abs() < 1e-9);
        assert_eq!(resolvable_step(DepthFormat::Float32, 0.75), 2f32.powi(-24));
        assert_eq!(polygon_offset(DepthFormat::Float32, 0.0, 0.0, 1.0, 1.0, 1.0), 0.0);
    }
}
