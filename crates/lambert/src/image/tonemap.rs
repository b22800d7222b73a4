//! From linear radiance to display values: exposure, a tone-mapping operator, sRGB encoding.
//!
//! 1. exposure: c · 2^exposure (stops);
//! 2. tone map per channel: clamp (min(c, 1)), Reinhard (c / (1 + c)), or the ACES filmic
//!    curve as fitted by Narkowicz (2015): (c(2.51c + 0.03)) / (c(2.43c + 0.59) + 0.14);
//! 3. sRGB transfer function (IEC 61966-2-1) and rounding to 8 bits.

use crate::math::Vec3;
use crate::names::named_enum;

named_enum! {
    /// A tone-mapping operator.
    #[derive(Default)]
    pub enum ToneMap: "tone map" {
        /// Clip to [0, 1].
        #[default]
        Clamp = "clamp",
        /// c / (1 + c).
        Reinhard = "reinhard",
        /// Narkowicz's fit of the ACES reference rendering transform.
        Aces = "aces",
    }
}

impl ToneMap {
    /// Applies the operator to one linear channel value (≥ 0), giving [0, 1].
    #[inline]
    pub fn apply(&self, c: f32) -> f32 {
        let c = if c.is_nan() { 0.0 } else { c.max(0.0) };
        match self {
            ToneMap::Clamp => c.min(1.0),
            ToneMap::Reinhard => c / (1.0 + c),
            ToneMap::Aces => ((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14)).clamp(0.0, 1.0),
        }
    }
}

/// The sRGB transfer function (linear [0, 1] → encoded [0, 1]).
#[inline]
pub fn srgb_encode(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The inverse of [`srgb_encode`].
#[inline]
pub fn srgb_decode(c: f32) -> f32 {
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Exposure, tone map and sRGB encoding of one linear colour to 8-bit values.
#[inline]
pub fn to_srgb8(c: Vec3, exposure: f32, tonemap: ToneMap) -> [u8; 3] {
    let scale = exposure.exp2();
    let q = |v: f32| (srgb_encode(tonemap.apply(v * scale)) * 255.0 + 0.5) as u8;
    [q(c.x), q(c.y), q(c.z)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trips_and_hits_known_values() {
        for i in 0..=100 {
            let c = i as f32 / 100.0;
            assert!((srgb_decode(srgb_encode(c)) - c).abs() < 1e-5);
        }
        assert_eq!(to_srgb8(Vec3::new(0.0, 1.0, 0.214_041_14), 0.0, ToneMap::Clamp), [0, 255, 128]);
    }

    #[test]
    fn operators_are_monotone_and_bounded() {
        for op in [ToneMap::Clamp, ToneMap::Reinhard, ToneMap::Aces] {
            let mut prev = -1.0;
            for i in 0..1000 {
                let v = op.apply(i as f32 * 0.05);
                assert!((0.0..=1.0).contains(&v) && v >= prev, "{op:?}");
                prev = v;
            }
            assert_eq!(op.apply(f32::NAN), 0.0);
        }
        assert!((ToneMap::Reinhard.apply(1.0) - 0.5).abs() < 1e-6);
        // Exposure of +1 stop doubles the linear value.
        assert_eq!(to_srgb8(Vec3::splat(0.25), 1.0, ToneMap::Clamp), to_srgb8(Vec3::splat(0.5), 0.0, ToneMap::Clamp));
    }
}
