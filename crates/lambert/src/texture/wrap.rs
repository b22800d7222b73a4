//! Wrap modes (notes: "Wrapping: behavior of texture coordinates outside of range \[0,1\] is
//! determined by texture wrap options"): which texel an index outside the image stands
//! for. Applied to integer texel indices, so bilinear taps and filter footprints that
//! straddle an edge wrap texel by texel.

/// How texture coordinates outside [0, 1] are treated, per axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum WrapMode {
    /// Repeat the texture (fractional part).
    #[default]
    Repeat,
    /// Clamp to the edge texels.
    Clamp,
    /// Repeat, mirroring every other copy.
    Mirror,
}

/// The texel index in `0..n` that index `i` (any integer) stands for under `mode`.
#[inline]
pub fn wrap(mode: WrapMode, i: i64, n: u32) -> u32 {
    let n = n as i64;
    let k = match mode {
        // A power-of-two size wraps with a mask (two's complement makes it Euclid's modulo
        // for negative i too), sparing the division.
        WrapMode::Repeat if n & (n - 1) == 0 => i & (n - 1),
        WrapMode::Repeat => i.rem_euclid(n),
        WrapMode::Clamp => i.clamp(0, n - 1),
        WrapMode::Mirror => {
            let k = i.rem_euclid(2 * n);
            if k < n {
                k
            } else {
                2 * n - 1 - k
            }
        }
    };
    k as u32
}

/// The wrapped texel indices of `i` and `i + 1` along an axis of `n` texels (the two texels
/// a bilinear lookup blends): one wrap, the neighbour from it where the mode allows.
#[inline]
pub fn wrap_pair(mode: WrapMode, i: i64, n: u32) -> (u32, u32) {
    let a = wrap(mode, i, n);
    let b = match mode {
        WrapMode::Repeat => {
            if a + 1 == n {
                0
            } else {
                a + 1
            }
        }
        _ => wrap(mode, i + 1, n),
    };
    (a, b)
}

/// A continuous texel coordinate as an integer-safe float: non-finite values become 0 and
/// huge ones are reduced to ±2⁴⁰, so `floor` and the cast to i64 never overflow (a
/// coordinate that large has long lost its fractional part anyway).
#[inline]
pub fn sane(x: f32) -> f32 {
    if x.is_finite() {
        x.clamp(-1.0e12, 1.0e12)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_pair_equals_two_wraps_and_masks_equal_the_modulo() {
        for mode in [WrapMode::Repeat, WrapMode::Clamp, WrapMode::Mirror] {
            for n in [1u32, 2, 3, 7, 8, 64, 100] {
                for i in -300i64..300 {
                    assert_eq!(wrap_pair(mode, i, n), (wrap(mode, i, n), wrap(mode, i + 1, n)), "{mode:?} {n} {i}");
                }
            }
        }
        for i in [-(1i64 << 40), -5, 0, 5, 1 << 40] {
            assert_eq!(wrap(WrapMode::Repeat, i, 256), i.rem_euclid(256) as u32);
        }
    }

    #[test]
    fn indices_wrap_as_each_mode_says() {
        let r: Vec<u32> = (-5..9).map(|i| wrap(WrapMode::Repeat, i, 4)).collect();
        assert_eq!(r, [3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0]);
        let c: Vec<u32> = (-2..6).map(|i| wrap(WrapMode::Clamp, i, 4)).collect();
        assert_eq!(c, [0, 0, 0, 1, 2, 3, 3, 3]);
        let m: Vec<u32> = (-4..12).map(|i| wrap(WrapMode::Mirror, i, 4)).collect();
        assert_eq!(m, [3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0, 1, 2, 3]);
        assert_eq!(wrap(WrapMode::Repeat, i64::MIN / 4, 3), (i64::MIN / 4).rem_euclid(3) as u32);
        assert_eq!(sane(f32::NAN), 0.0);
    }
}
