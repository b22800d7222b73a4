//! Fast approximations of log₂ and 2^x, for the specular power (x^n = 2^(n log₂ x)) and the
//! MIP level (λ = log₂ m): polynomial, a few times faster than libm's, and simple enough to
//! run in eight lanes at once.

/// log₂ x for a positive normal float: exponent plus a degree-7 polynomial of the mantissa
/// m ∈ [√½, √2) in t = (m − 1)/(m + 1) (log₂ m = 2/ln2 · atanh t, |t| ≤ 0.172), error below
/// 10⁻⁷.
#[inline(always)]
pub fn log2_approx(x: f32) -> f32 {
    let bits = x.to_bits();
    let mut e = ((bits >> 23) & 0xFF) as i32 - 127;
    let mut m = f32::from_bits((bits & 0x007F_FFFF) | 0x3F80_0000);
    if m > std::f32::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    // 2/ln 2 · (t + t³/3 + t⁵/5 + t⁷/7)
    let p = t * (2.885_39 + t2 * (0.961_797_6 + t2 * (0.577_078 + t2 * 0.412_198_6)));
    e as f32 + p
}

/// 2^y for y ∈ [−126, 0]: the nearest integer into the exponent, a degree-5 Taylor
/// polynomial for the fraction f ∈ [−½, ½] (relative error below 4·10⁻⁶).
#[inline(always)]
pub fn exp2_approx(y: f32) -> f32 {
    let fi = y.round();
    let f = y - fi;
    let p = 1.0
        + f * (std::f32::consts::LN_2 + f * (0.240_226_5 + f * (0.055_504_1 + f * (0.009_618_1 + f * 0.001_333_6))));
    f32::from_bits(((fi as i32).wrapping_add(127).max(1) as u32) << 23) * p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log2_and_exp2_approximations_are_within_their_stated_errors() {
        for k in 0..200_000 {
            let x = f32::from_bits(0x0080_0000 + k * 10_617); // normal floats up to ~3·10³⁸
            assert!((log2_approx(x) - x.log2()).abs() <= 2e-7 * x.log2().abs().max(1.0), "{x}");
        }
        for e in -126..=127 {
            assert_eq!(log2_approx(2f32.powi(e)), e as f32);
        }
        for k in 0..=126_000 {
            let y = -(k as f32) / 1000.0;
            assert!((exp2_approx(y) / y.exp2() - 1.0).abs() < 4e-6, "{y}");
        }
    }
}
