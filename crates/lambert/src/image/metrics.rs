//! Image comparison: mean squared error, RMSE, PSNR, maximum difference and difference images.
//!
//! Over the N pixels of two images a, b of the same size, with the 3N channel values:
//!
//! - MSE = (1 / 3N) Σ (a_c − b_c)² over every channel c of every pixel;
//! - RMSE = √MSE;
//! - PSNR = 10 log₁₀(peak² / MSE) dB with **peak = 1.0**, and +∞ when MSE = 0;
//! - max_abs = max |a_c − b_c|;
//! - differing pixels: pixels where any channel differs at all.
//!
//! The metrics are computed on the values they are given. The convention of this crate:
//! linear images (EXR, HDR, renders) are compared as **linear** values, where peak 1.0 is
//! diffuse white; 8-bit images (PNG, JPEG) compared with each other are compared as their
//! **sRGB-encoded display values** in [0, 1] (stored value / 255, see
//! [`crate::image::io::read_image_encoded`]), so one 8-bit step is 1/255 and the PSNR is the
//! usual 8-bit PSNR. Mixed pairs are compared in linear. The `lambert diff` command follows this.
//!
//! Non-finite values are not hidden: a NaN in either image (against a number) makes MSE,
//! RMSE and PSNR NaN, which `lambert diff` treats as exceeding any tolerance.

use crate::image::Image;
use crate::math::Vec3;
use crate::{Error, Result};

/// The result of [`compare`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    /// Mean squared error over every channel of every pixel.
    pub mse: f64,
    /// √MSE.
    pub rmse: f64,
    /// 10 log₁₀(1 / MSE) dB (peak 1.0); +∞ for identical images.
    pub psnr: f64,
    /// The largest absolute channel difference.
    pub max_abs: f64,
    /// How many pixels differ in at least one channel.
    pub differing_pixels: u64,
}

/// The peak value of the PSNR: 1.0, white in linear or display values.
pub const PSNR_PEAK: f64 = 1.0;

/// Compares two RGB images of the same size.
///
/// # Errors
/// [`Error::InvalidParameter`] (`image size`) when the sizes differ.
pub fn compare(a: &Image<Vec3>, b: &Image<Vec3>) -> Result<Metrics> {
    check_same_size(a, b)?;
    let mut sum_sq = 0.0f64;
    let mut max_abs = 0.0f64;
    let mut any_nan = false;
    let mut differing_pixels = 0u64;
    for (pa, pb) in a.pixels().iter().zip(b.pixels()) {
        let mut differs = false;
        for c in 0..3 {
            let (x, y) = (pa[c], pb[c]);
            // Bit-identical values (including two equal infinities) do not differ.
            if x == y || (x.is_nan() && y.is_nan()) {
                continue;
            }
            differs = true;
            let d = (x as f64 - y as f64).abs();
            if d.is_nan() {
                any_nan = true;
            } else {
                max_abs = max_abs.max(d);
            }
            sum_sq += d * d;
        }
        differing_pixels += differs as u64;
    }
    let count = 3.0 * a.pixels().len() as f64;
    let mse = if any_nan { f64::NAN } else { sum_sq / count };
    let psnr = if mse == 0.0 { f64::INFINITY } else { 10.0 * (PSNR_PEAK * PSNR_PEAK / mse).log10() };
    Ok(Metrics { mse, rmse: mse.sqrt(), psnr, max_abs, differing_pixels })
}

/// |a − b| × `scale` per channel (NaN differences become +∞ so they stand out).
///
/// # Errors
/// When the sizes differ.
pub fn difference_image(a: &Image<Vec3>, b: &Image<Vec3>, scale: f32) -> Result<Image<Vec3>> {
    check_same_size(a, b)?;
    let pixels = a
        .pixels()
        .iter()
        .zip(b.pixels())
        .map(|(pa, pb)| {
            let d = Vec3::from_array(std::array::from_fn(|c| {
                let (x, y) = (pa[c], pb[c]);
                if x == y || (x.is_nan() && y.is_nan()) {
                    0.0
                } else {
                    let d = (x - y).abs();
                    if d.is_nan() {
                        f32::INFINITY
                    } else {
                        d
                    }
                }
            }));
            d * scale
        })
        .collect();
    Image::from_vec(a.width(), a.height(), pixels)
}

fn check_same_size(a: &Image<Vec3>, b: &Image<Vec3>) -> Result<()> {
    if (a.width(), a.height()) != (b.width(), b.height()) {
        return Err(Error::invalid(
            "image size",
            format!("{}×{} and {}×{} differ", a.width(), a.height(), b.width(), b.height()),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp(w: u32, h: u32) -> Image<Vec3> {
        Image::from_vec(w, h, (0..w * h).map(|i| Vec3::new(i as f32 / 10.0, 0.5, 0.25)).collect()).unwrap()
    }

    #[test]
    fn identical_images_have_zero_error_and_infinite_psnr() {
        let a = ramp(4, 3);
        let m = compare(&a, &a.clone()).unwrap();
        assert_eq!(m.mse, 0.0);
        assert_eq!(m.rmse, 0.0);
        assert_eq!(m.psnr, f64::INFINITY);
        assert_eq!(m.max_abs, 0.0);
        assert_eq!(m.differing_pixels, 0);
        assert!(difference_image(&a, &a, 10.0).unwrap().pixels().iter().all(|d| *d == Vec3::ZERO));
    }

    #[test]
    fn a_known_offset_gives_the_known_mse_and_psnr() {
        let a = ramp(4, 3);
        // Offset one channel of every pixel by 0.1 (not exact in binary, hence the tolerances).
        let b = a.map(|c| *c + Vec3::new(0.0, 0.1, 0.0));
        let m = compare(&a, &b).unwrap();
        // One of three channels differs by 0.1: MSE = 0.01 / 3.
        assert!((m.mse - 0.01 / 3.0).abs() < 1e-8, "{m:?}");
        assert!((m.rmse - (0.01f64 / 3.0).sqrt()).abs() < 1e-7);
        // PSNR = 10 log10(3 / 0.01) = 24.771 dB.
        assert!((m.psnr - 24.771_212_547).abs() < 1e-4, "{}", m.psnr);
        assert!((m.max_abs - 0.1).abs() < 1e-6);
        assert_eq!(m.differing_pixels, 12);
        // Every channel off by 0.5 in one of four pixels: MSE = 0.25 / 4, PSNR = 12.04 dB.
        let a = Image::new(2, 2, Vec3::ZERO);
        let mut b = a.clone();
        *b.get_mut(1, 1) = Vec3::splat(0.5);
        let m = compare(&a, &b).unwrap();
        assert!((m.mse - 0.0625).abs() < 1e-12);
        assert!((m.psnr - 10.0 * 16f64.log10()).abs() < 1e-9);
        assert_eq!(m.differing_pixels, 1);
        let d = difference_image(&a, &b, 2.0).unwrap();
        assert_eq!(*d.get(1, 1), Vec3::ONE);
        assert_eq!(*d.get(0, 0), Vec3::ZERO);
    }

    #[test]
    fn sizes_must_match_and_nans_are_not_hidden() {
        let e = compare(&ramp(4, 3), &ramp(3, 4)).unwrap_err().to_string();
        assert!(e.contains("4×3") && e.contains("3×4"), "{e}");
        assert!(difference_image(&ramp(4, 3), &ramp(4, 2), 1.0).is_err());
        let a = Image::new(1, 1, Vec3::ZERO);
        let b = Image::new(1, 1, Vec3::new(f32::NAN, 0.0, 0.0));
        let m = compare(&a, &b).unwrap();
        assert!(m.rmse.is_nan() && m.psnr.is_nan());
        assert_eq!(m.differing_pixels, 1);
        assert_eq!(difference_image(&a, &b, 1.0).unwrap().get(0, 0).x, f32::INFINITY);
        // NaN against NaN is no difference.
        assert_eq!(compare(&b, &b).unwrap().mse, 0.0);
    }
}
