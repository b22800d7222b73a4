//! Stitching (notes: "Panoramas created by stitching together multiple images"): N
//! overlapping perspective images from a camera rotating about its centre, with known
//! rotations R_i (panorama from image camera space), warped into one equirectangular or
//! cylindrical panorama and blended.
//!
//! Warping is inverse: each panorama pixel's direction d goes into image i's camera space,
//! d_i = R_iᵀ d, and, in front of it (d_i.z < 0), to its window position
//! x = (1 + d_x/(−d_z)/(tan(α/2) a)) W/2, y = (1 − d_y/(−d_z)/tan(α/2)) H/2 (α the vertical
//! field of view, a = W/H), where the image is looked up bilinearly.
//!
//! - **Feathering**: the weighted mean Σ w_i c_i / Σ w_i with the weight
//!   w_i = (min(x, W − x)/(W/2)) (min(y, H − y)/(H/2)), 1 at the image's centre and falling
//!   linearly to 0 at each of its borders, so an image fades out before its edge and no seam
//!   is a step.
//! - **Multi-band** (Burt and Adelson): each warped image (filled, where it has no pixels,
//!   with the feathered panorama, so nothing dark leaks in) is split into a Laplacian
//!   pyramid ([`super::pyramid`]); image i's mask is 1 where its feather weight is the
//!   largest; level k blends the images' level k with their masks' Gaussian level k,
//!   normalized; the blend collapses to the panorama. Coarse bands blend over wide regions
//!   (no visible exposure steps), fine bands over narrow ones (no ghosted detail).
//!
//! Pixels that no image covers are black, and [`Stitched::coverage`] says how many there are.

use super::pyramid;
use super::unrolled::{bilinear, Unrolled};
use crate::camera::Panorama;
use crate::image::Image;
use crate::math::{Mat3, Vec3};
use crate::texture::wrap::WrapMode;
use crate::{Error, Result};

/// One input of a stitch: a perspective image and its rotation.
#[derive(Clone, Debug, PartialEq)]
pub struct StitchInput {
    /// Linear RGB, row 0 at the top.
    pub image: Image<Vec3>,
    /// Panorama from the image camera's space (a rotation).
    pub pano_from_camera: Mat3,
    /// tan(α/2) of the vertical field of view α.
    tan_half: f32,
}

impl StitchInput {
    /// An image of vertical field of view `vfov_deg`, its camera turned by `pano_from_camera`.
    ///
    /// # Errors
    /// An empty image, a field of view outside (0°, 180°), a matrix that is not a rotation.
    pub fn new(image: Image<Vec3>, vfov_deg: f32, pano_from_camera: Mat3) -> Result<Self> {
        if image.width() == 0 || image.height() == 0 {
            return Err(Error::invalid("stitch image", "is empty"));
        }
        if !(vfov_deg > 0.0 && vfov_deg < 180.0) {
            return Err(Error::invalid("fov_deg", format!("{vfov_deg} is not in (0, 180)")));
        }
        let rtr = pano_from_camera.transpose() * pano_from_camera;
        if !rtr.abs_diff_eq(Mat3::IDENTITY, 1e-4) || pano_from_camera.determinant() < 0.0 {
            return Err(Error::invalid("rotation", "is not a rotation"));
        }
        Ok(Self { image, pano_from_camera, tan_half: (0.5 * vfov_deg.to_radians()).tan() })
    }

    /// The window position (pixels) of panorama-space direction `d` and its feather weight,
    /// `None` outside the image.
    pub fn window(&self, d: Vec3) -> Option<([f32; 2], f32)> {
        let dc = self.pano_from_camera.transpose() * d;
        if dc.z.is_nan() || dc.z >= 0.0 {
            return None;
        }
        let (w, h) = (self.image.width() as f32, self.image.height() as f32);
        let (xn, yn) = (dc.x / -dc.z / (self.tan_half * w / h), dc.y / -dc.z / self.tan_half);
        let (x, y) = ((1.0 + xn) * 0.5 * w, (1.0 - yn) * 0.5 * h);
        let (wx, wy) = (x.min(w - x) / (0.5 * w), y.min(h - y) / (0.5 * h));
        (wx > 0.0 && wy > 0.0).then_some(([x, y], wx * wy))
    }
}

/// How overlapping images are blended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Blend {
    /// Feathering: weights falling to 0 at each image's border.
    Feather,
    /// Multi-band blending with this many pyramid levels (at most; fewer for small
    /// panoramas).
    MultiBand {
        /// Pyramid levels.
        levels: u32,
    },
}

/// A stitched panorama.
#[derive(Clone, Debug, PartialEq)]
pub struct Stitched {
    /// The panorama.
    pub panorama: Unrolled,
    /// The fraction of its pixels that some image covers.
    pub coverage: f32,
}

/// Warps `inputs` into a `width` × `height` panorama under `mapping` and blends them.
///
/// # Errors
/// No inputs; a zero or oversized panorama.
pub fn stitch(inputs: &[StitchInput], mapping: Panorama, width: u32, height: u32, blend: Blend) -> Result<Stitched> {
    crate::image::check_size(width, height)?;
    if inputs.is_empty() {
        return Err(Error::invalid("stitch", "needs at least one image"));
    }
    // Feathering, and each image's best-weight mask for multi-band.
    let feather = Unrolled::from_fn(width, height, mapping, |d| {
        let (mut sum, mut total) = (Vec3::ZERO, 0.0);
        for input in inputs {
            if let Some(([x, y], w)) = input.window(d) {
                sum += bilinear(&input.image, x, y, WrapMode::Clamp) * w;
                total += w;
            }
        }
        (total > 0.0).then(|| sum / total)
    });
    let covered: Vec<bool> = (0..width * height)
        .map(|i| {
            let d = feather.direction((i % width) as f32 + 0.5, (i / width) as f32 + 0.5);
            inputs.iter().any(|input| input.window(d).is_some())
        })
        .collect();
    let coverage = covered.iter().filter(|&&c| c).count() as f32 / covered.len() as f32;
    let panorama = match blend {
        Blend::Feather => feather,
        Blend::MultiBand { levels } => {
            let mut out = multi_band(inputs, &feather, levels);
            for (p, &c) in out.image.pixels_mut().iter_mut().zip(&covered) {
                if !c {
                    *p = Vec3::ZERO;
                }
            }
            out
        }
    };
    Ok(Stitched { panorama, coverage })
}

/// Multi-band blending of `inputs` over the panorama `feather` (see the module docs).
fn multi_band(inputs: &[StitchInput], feather: &Unrolled, levels: u32) -> Unrolled {
    let (width, height) = (feather.image.width(), feather.image.height());
    let wrap_x = if feather.wraps() { WrapMode::Repeat } else { WrapMode::Clamp };
    let levels = pyramid::levels_for(width, height, levels.max(1));
    // Each image's warped colours and its best-weight mask.
    let n = inputs.len();
    let mut warped: Vec<Image<Vec3>> = vec![feather.image.clone(); n];
    let mut masks: Vec<Image<Vec3>> = vec![Image::new(width, height, Vec3::ZERO); n];
    for y in 0..height {
        for x in 0..width {
            let d = feather.direction(x as f32 + 0.5, y as f32 + 0.5);
            let mut best: Option<(usize, f32)> = None;
            for (i, input) in inputs.iter().enumerate() {
                if let Some(([px, py], w)) = input.window(d) {
                    *warped[i].get_mut(x, y) = bilinear(&input.image, px, py, WrapMode::Clamp);
                    if best.is_none_or(|(_, b)| w > b) {
                        best = Some((i, w));
                    }
                }
            }
            if let Some((i, _)) = best {
                *masks[i].get_mut(x, y) = Vec3::ONE;
            }
        }
    }
    // Blend band by band; where no mask reaches, the feathered panorama's band.
    let bands: Vec<Vec<Image<Vec3>>> = warped.iter().map(|w| pyramid::laplacian(w, levels, wrap_x)).collect();
    let weights: Vec<Vec<Image<Vec3>>> = masks.iter().map(|m| pyramid::gaussian(m, levels, wrap_x)).collect();
    let fallback = pyramid::laplacian(&feather.image, levels, wrap_x);
    let mut blended = fallback.clone();
    for (k, level) in blended.iter_mut().enumerate() {
        for (p, out) in level.pixels_mut().iter_mut().enumerate() {
            let (mut sum, mut total) = (Vec3::ZERO, 0.0);
            for i in 0..n {
                let w = weights[i][k].pixels()[p].x;
                sum += bands[i][k].pixels()[p] * w;
                total += w;
            }
            if total > 0.0 {
                *out = sum / total;
            }
        }
    }
    Unrolled { image: pyramid::collapse(&blended, wrap_x), mapping: feather.mapping }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ibr::view::{reproject, Orientation};
    use crate::ibr::Source;

    /// A smooth colour of direction.
    fn sky(d: Vec3) -> Vec3 {
        Vec3::new(0.5 + 0.4 * d.x, 0.5 + 0.4 * d.y, 0.5 + 0.4 * d.z)
    }

    #[test]
    fn views_of_a_panorama_stitch_back_into_it() {
        let truth = Unrolled::from_fn(128, 64, Panorama::Spherical, |d| Some(sky(d)));
        let source = Source::Unrolled(truth.clone());
        let inputs: Vec<StitchInput> = Orientation::ring(6, 0.0)
            .iter()
            .map(|o| {
                let r = o.pano_from_view();
                StitchInput::new(reproject(&source, r, 90.0, 48, 48).unwrap(), 90.0, r).unwrap()
            })
            .collect();
        for blend in [Blend::Feather, Blend::MultiBand { levels: 4 }] {
            let s = stitch(&inputs, Panorama::Spherical, 128, 64, blend).unwrap();
            assert!(s.coverage > 0.4 && s.coverage < 0.6, "{}", s.coverage);
            // Away from the poles (latitude within ±30°), every pixel matches.
            for y in 22..42 {
                for x in 0..128 {
                    let (a, b) = (*s.panorama.image.get(x, y), *truth.image.get(x, y));
                    assert!((a - b).abs().max_element() < 0.01, "{blend:?} {x},{y}: {a} vs {b}");
                }
            }
        }
        assert!(stitch(&[], Panorama::Spherical, 8, 4, Blend::Feather).is_err());
    }

    #[test]
    fn views_stitch_into_a_cylinder() {
        let source = Source::Unrolled(Unrolled::from_fn(128, 64, Panorama::Spherical, |d| Some(sky(d))));
        let inputs: Vec<StitchInput> = Orientation::ring(5, 0.0)
            .iter()
            .map(|o| {
                let r = o.pano_from_view();
                StitchInput::new(reproject(&source, r, 90.0, 64, 48).unwrap(), 90.0, r).unwrap()
            })
            .collect();
        let cylinder = Unrolled::cylinder(Image::new(120, 30, Vec3::ZERO), 360.0).unwrap();
        let s = stitch(&inputs, cylinder.mapping, 120, 30, Blend::MultiBand { levels: 3 }).unwrap();
        // A 360° cylinder at 4:1 reaches ±38° at its top and bottom rows: all covered.
        assert_eq!(s.coverage, 1.0);
        for y in 0..30 {
            for x in 0..120 {
                let truth = sky(s.panorama.direction(x as f32 + 0.5, y as f32 + 0.5));
                let got = *s.panorama.image.get(x, y);
                assert!((got - truth).abs().max_element() < 0.02, "{x},{y}: {got} vs {truth}");
            }
        }
    }

    #[test]
    fn feather_weights_vanish_at_the_borders() {
        let input = StitchInput::new(Image::new(40, 20, Vec3::ONE), 60.0, Mat3::IDENTITY).unwrap();
        let ([x, y], w) = input.window(-Vec3::Z).unwrap();
        assert!((x - 20.0).abs() < 1e-4 && (y - 10.0).abs() < 1e-4 && (w - 1.0).abs() < 1e-6);
        let edge = Vec3::new(0.0, (30f32).to_radians().tan() * 0.999, -1.0);
        assert!(input.window(edge).unwrap().1 < 0.01);
        assert!(input.window(Vec3::Z).is_none(), "behind");
        assert!(StitchInput::new(Image::new(4, 4, Vec3::ONE), 60.0, Mat3::from_diagonal(Vec3::splat(2.0))).is_err());
    }
}
