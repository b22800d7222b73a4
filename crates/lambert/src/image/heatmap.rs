//! False-colour heat maps of scalar diagnostics (overdraw, depth precision, traversal cost),
//! so a learner can see where the work or the error goes.
//!
//! Values are normalized to [0, 1] between the image's smallest and largest finite value
//! (on a log₁₀ scale when asked: depth precision spans orders of magnitude), then mapped through
//! a piecewise-linear approximation of the perceptually uniform "inferno" colour map (black →
//! purple → orange → pale yellow). Non-finite values (the background of depth precision) are
//! black.

use super::Image;

/// Control points of the colour map at t = 0, 0.25, 0.5, 0.75, 1 (sRGB 8-bit).
const INFERNO: [[f32; 3]; 5] =
    [[0.0, 0.0, 4.0], [87.0, 16.0, 110.0], [188.0, 55.0, 84.0], [249.0, 142.0, 9.0], [252.0, 255.0, 164.0]];

/// The colour of t ∈ [0, 1].
pub fn inferno(t: f32) -> [u8; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) } * 4.0;
    let i = (t.floor() as usize).min(3);
    let f = t - i as f32;
    let (a, b) = (INFERNO[i], INFERNO[i + 1]);
    [0, 1, 2].map(|k| (a[k] + (b[k] - a[k]) * f).round() as u8)
}

/// The heat map of `values`; `log` maps log₁₀ of the (positive) values.
pub fn heat_map(values: &Image<f32>, log: bool) -> Image<[u8; 3]> {
    let key = |v: f32| {
        if log {
            if v > 0.0 {
                v.log10()
            } else {
                f32::NAN
            }
        } else {
            v
        }
    };
    let (lo, hi) = values
        .pixels()
        .iter()
        .map(|&v| key(v))
        .filter(|v| v.is_finite())
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let span = if hi > lo { hi - lo } else { 1.0 };
    values.map(|&v| {
        let k = key(v);
        if k.is_finite() {
            inferno((k - lo) / span)
        } else {
            [0, 0, 0]
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_of_the_map_and_normalization() {
        assert_eq!(inferno(0.0), [0, 0, 4]);
        assert_eq!(inferno(1.0), [252, 255, 164]);
        let im = Image::from_vec(3, 1, vec![1.0, 2.0, f32::INFINITY]).unwrap();
        let h = heat_map(&im, false);
        assert_eq!(*h.get(0, 0), inferno(0.0));
        assert_eq!(*h.get(1, 0), inferno(1.0));
        assert_eq!(*h.get(2, 0), [0, 0, 0]);
        let lg = heat_map(&Image::from_vec(3, 1, vec![0.001, 0.01, 0.1]).unwrap(), true);
        assert_eq!(*lg.get(1, 0), inferno(0.5));
    }
}
