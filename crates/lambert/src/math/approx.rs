//! Fast approximations of log₂, 2^x and atan2, for the specular power (x^n = 2^(n log₂ x)),
//! the MIP level (λ = log₂ m) and the cylindrical and spherical texture mappings (θ and the
//! latitude): polynomial, a few times faster than libm's, and simple enough to run in eight
//! lanes at once (branches are selects, so a lane loop over them vectorizes).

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

/// atan2(y, x) in [−π, π]: a = min(|x|, |y|)/max(|x|, |y|) ∈ [0, 1], atan a by Abramowitz and
/// Stegun's degree-17 odd polynomial 4.4.49 (error below 2·10⁻⁸ in exact arithmetic, a few
/// 10⁻⁸ in f32), then the octant: π/2 − · where |y| > |x|, π − · where x < 0, and y's sign.
/// atan2(±0, ±0) is 0 (or π for x = −0), as libm's; NaN inputs give a finite angle.
#[inline(always)]
pub fn atan2_approx(y: f32, x: f32) -> f32 {
    let (ax, ay) = (x.abs(), y.abs());
    let (lo, hi) = (ax.min(ay), ax.max(ay));
    let a = if hi > 0.0 { lo / hi } else { 0.0 };
    let s = a * a;
    let p = s
        * (-0.333_331_45
            + s * (0.199_935_5
                + s * (-0.142_089
                    + s * (0.106_562_64
                        + s * (-0.075_289_64 + s * (0.042_909_614 + s * (-0.016_165_737 + s * 0.002_866_225_7)))))));
    let t = a + a * p;
    let t = if ay > ax { std::f32::consts::FRAC_PI_2 - t } else { t };
    let t = if x.is_sign_negative() { std::f32::consts::PI - t } else { t };
    t.copysign(y)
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

    #[test]
    fn atan2_approximation_is_within_its_stated_error() {
        let mut worst = 0.0f64;
        for i in 0..400 {
            for j in 0..400 {
                let (y, x) = ((i as f32 - 200.0) * 0.0137, (j as f32 - 200.0) * 0.0119);
                let e = (atan2_approx(y, x) as f64 - (y as f64).atan2(x as f64)).abs();
                worst = worst.max(e);
            }
        }
        for k in 0..100_000 {
            let t = k as f32 * (std::f32::consts::TAU / 100_000.0);
            let (y, x) = (t.sin() * 3.0, t.cos() * 3.0);
            worst = worst.max((atan2_approx(y, x) as f64 - (y as f64).atan2(x as f64)).abs());
        }
        assert!(worst < 3e-7, "{worst}");
        assert_eq!(atan2_approx(0.0, 0.0), 0.0);
        assert_eq!(atan2_approx(0.0, -1.0), std::f32::consts::PI);
        assert_eq!(atan2_approx(-0.0, -1.0), -std::f32::consts::PI);
        assert_eq!(atan2_approx(1.0, 0.0), std::f32::consts::FRAC_PI_2);
        assert!(atan2_approx(f32::NAN, 1.0).is_finite());
    }
}
