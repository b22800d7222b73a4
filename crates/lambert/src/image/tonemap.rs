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

/// The 8-bit code of a display value v ∈ [0, 1]: sRGB-encoded, scaled to 255 and rounded
/// (the definition; [`encode8`] computes it without the power function).
#[inline]
fn quantize(v: f32) -> u8 {
    (srgb_encode(v) * 255.0 + 0.5) as u8
}

/// Buckets of display values by their float bits: 2¹⁶ consecutive floats each, so a bucket is
/// 1/128 of an octave; the sRGB code steps up at most once inside one.
const BUCKET_SHIFT: u32 = 16;

/// Per bucket of [0, 1): the code at its first float, and the value inside it where the code
/// steps up by one (+∞ when it does not), found once from [`quantize`] itself.
struct Steps {
    base: Vec<u8>,
    step: Vec<f32>,
}

fn steps() -> &'static Steps {
    static STEPS: std::sync::OnceLock<Steps> = std::sync::OnceLock::new();
    STEPS.get_or_init(|| {
        let buckets = (1.0f32.to_bits() >> BUCKET_SHIFT) as usize;
        let mut base = Vec::with_capacity(buckets);
        let mut step = Vec::with_capacity(buckets);
        for b in 0..buckets as u32 {
            let (first, last) = (b << BUCKET_SHIFT, ((b + 1) << BUCKET_SHIFT) - 1);
            let code = quantize(f32::from_bits(first));
            base.push(code);
            // Non-negative floats order as their bits: the first one of a higher code.
            if quantize(f32::from_bits(last)) == code {
                step.push(f32::INFINITY);
                continue;
            }
            let (mut lo, mut hi) = (first, last);
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if quantize(f32::from_bits(mid)) > code {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            step.push(f32::from_bits(lo));
        }
        Steps { base, step }
    })
}

/// The 8-bit code of a display value: ⌊srgb_encode(v) · 255 + ½⌋, without the power
/// function: the code of its bucket of float bits, plus one past the bucket's step. The same
/// codes as that formula for every float (checked over every f32 in [0, 1] by a test): NaN
/// and values ≤ 0 give 0, values ≥ 1 give 255.
#[inline]
pub fn encode8(v: f32) -> u8 {
    if v.is_nan() || v <= 0.0 {
        return 0;
    }
    if v >= 1.0 {
        return 255;
    }
    let t = steps();
    let b = (v.to_bits() >> BUCKET_SHIFT) as usize;
    t.base[b] + u8::from(v >= t.step[b])
}

/// Exposure, tone map and sRGB encoding of one linear colour to 8-bit values.
#[inline]
pub fn to_srgb8(c: Vec3, exposure: f32, tonemap: ToneMap) -> [u8; 3] {
    let scale = exposure.exp2();
    let q = |v: f32| encode8(tonemap.apply(v * scale));
    [q(c.x), q(c.y), q(c.z)]
}

/// [`to_srgb8`] of every pixel, in parallel.
pub fn to_srgb8_all(pixels: &[Vec3], exposure: f32, tonemap: ToneMap) -> Vec<[u8; 3]> {
    use rayon::prelude::*;
    pixels.par_iter().with_min_len(4096).map(|&c| to_srgb8(c, exposure, tonemap)).collect()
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
    fn the_step_search_gives_the_codes_of_every_float_in_0_1() {
        use rayon::prelude::*;
        // Every f32 in [0, 1] (1.07·10⁹ of them), and values past both ends.
        let end = 1.0f32.to_bits();
        let bad = (0..=end / 65536).into_par_iter().find_map_any(|chunk| {
            let lo = chunk * 65536;
            (lo..=(lo + 65535).min(end)).map(f32::from_bits).find(|&v| encode8(v) != quantize(v))
        });
        assert_eq!(bad, None);
        for v in [-0.0, -1.0, 1.0 + f32::EPSILON, 2.0, f32::INFINITY, f32::NAN] {
            assert_eq!(encode8(v), quantize(v), "{v}");
        }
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
