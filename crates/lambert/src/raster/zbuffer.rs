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
    fn offset_uses_slope_and_units() {
        let o = polygon_offset(DepthFormat::Fixed24, 2.0, 3.0, 0.001, -0.004, 0.5);
        assert!((o - (0.008 + 3.0 / FIXED24_MAX as f32)).abs() < 1e-9);
        assert_eq!(resolvable_step(DepthFormat::Float32, 0.75), 2f32.powi(-24));
        assert_eq!(polygon_offset(DepthFormat::Float32, 0.0, 0.0, 1.0, 1.0, 1.0), 0.0);
    }
}
