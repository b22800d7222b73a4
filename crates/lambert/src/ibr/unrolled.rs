//! A panorama stored as one image under a panoramic mapping ([`crate::camera::panoramic`]):
//! equirectangular (the whole sphere, longitude 0 at the centre column, +90° latitude at the
//! top row) or cylindrical (a horizontal field of view Θ ≤ 360°, square pixels on the unit
//! cylinder).
//!
//! Lookups are bilinear in pixel coordinates: the window position (x, y) = (u W, v H) of
//! the direction, the four texel centres around (x − ½, y − ½). Columns wrap (texture
//! [`WrapMode::Repeat`]) when the image goes all the way round, so the longitude seam has no
//! edge; rows clamp, so at the poles a lookup blends the top (bottom) row's texels, which
//! all lie within half a row of the pole. A partial cylinder has nothing beyond its field of
//! view or above and below its rows: lookups there are `None`.

use crate::camera::{Panorama, Projection};
use crate::image::Image;
use crate::math::Vec3;
use crate::texture::wrap::{wrap, WrapMode};
use crate::{Error, Result};
use rayon::prelude::*;

/// A full panorama's horizontal field of view must be within this of 2π (radians) for its
/// columns to wrap: f32 degrees to radians of 360 is exact to about 1e-6.
const FULL_TURN_TOLERANCE: f32 = 1e-4;

/// An equirectangular or cylindrical panorama image.
#[derive(Clone, Debug, PartialEq)]
pub struct Unrolled {
    /// Linear RGB, row 0 at the top.
    pub image: Image<Vec3>,
    /// How its pixels map to panorama-space directions.
    pub mapping: Panorama,
}

impl Unrolled {
    /// An equirectangular panorama (any size; 2:1 gives square pixels at the equator).
    ///
    /// # Errors
    /// An empty image.
    pub fn equirect(image: Image<Vec3>) -> Result<Self> {
        check_size(&image)?;
        Ok(Self { image, mapping: Panorama::Spherical })
    }

    /// A cylindrical panorama of horizontal field of view `hfov_deg` (its vertical extent
    /// follows from the image's aspect ratio).
    ///
    /// # Errors
    /// An empty image, or `hfov_deg` outside (0, 360].
    pub fn cylinder(image: Image<Vec3>, hfov_deg: f32) -> Result<Self> {
        check_size(&image)?;
        let projection = Projection::Cylindrical { hfov_deg, near: 1.0, far: 2.0 };
        projection.validate().map_err(|_| Error::invalid("hfov_deg", format!("{hfov_deg} is not in (0, 360]")))?;
        let aspect = image.width() as f32 / image.height() as f32;
        let mapping = Panorama::new(&projection, aspect).expect("a cylindrical projection is panoramic");
        Ok(Self { image, mapping })
    }

    /// A `width` × `height` panorama under `mapping` whose pixel centres take `f` of their
    /// direction (black where `f` is `None`), rows in parallel.
    pub fn from_fn(width: u32, height: u32, mapping: Panorama, f: impl Fn(Vec3) -> Option<Vec3> + Sync) -> Self {
        let mut image = Image::new(width, height, Vec3::ZERO);
        image.pixels_mut().par_chunks_mut(width as usize).enumerate().for_each(|(y, row)| {
            for (x, px) in row.iter_mut().enumerate() {
                let u = (x as f32 + 0.5) / width as f32;
                let v = (y as f32 + 0.5) / height as f32;
                *px = f(mapping.direction(u, v)).unwrap_or(Vec3::ZERO);
            }
        });
        Self { image, mapping }
    }

    /// Whether the image goes all the way round (its columns wrap).
    pub fn wraps(&self) -> bool {
        match self.mapping {
            Panorama::Spherical => true,
            Panorama::Cylindrical { hfov, .. } => hfov >= std::f32::consts::TAU - FULL_TURN_TOLERANCE,
        }
    }

    /// The unit panorama-space direction of window position (x, y) (pixels, y down).
    pub fn direction(&self, x: f32, y: f32) -> Vec3 {
        self.mapping.direction(x / self.image.width() as f32, y / self.image.height() as f32)
    }

    /// The window position (pixels) of panorama-space direction `d`, `None` outside the
    /// image.
    pub fn window(&self, d: Vec3) -> Option<[f32; 2]> {
        let [u, v] = self.mapping.window(d)?;
        let inside = self.wraps() || (0.0..=1.0).contains(&u);
        (inside && (0.0..=1.0).contains(&v)).then(|| [u * self.image.width() as f32, v * self.image.height() as f32])
    }

    /// The bilinearly filtered colour along panorama-space direction `d` (see the module
    /// docs), `None` outside a partial cylinder.
    pub fn sample(&self, d: Vec3) -> Option<Vec3> {
        let [x, y] = self.window(d)?;
        let wrap_x = if self.wraps() { WrapMode::Repeat } else { WrapMode::Clamp };
        Some(bilinear(&self.image, x, y, wrap_x))
    }
}

/// Bilinear interpolation of `image` at window position (x, y) (pixels, texel centres at
/// half-integers): columns under `wrap_x`, rows clamped.
pub fn bilinear(image: &Image<Vec3>, x: f32, y: f32, wrap_x: WrapMode) -> Vec3 {
    let (fx, fy) = (x - 0.5, y - 0.5);
    let (x0, y0) = (fx.floor(), fy.floor());
    let (tx, ty) = (fx - x0, fy - y0);
    let (x0, y0) = (x0 as i64, y0 as i64);
    let (w, h) = (image.width(), image.height());
    let (xa, xb) = (wrap(wrap_x, x0, w), wrap(wrap_x, x0 + 1, w));
    let (ya, yb) = (wrap(WrapMode::Clamp, y0, h), wrap(WrapMode::Clamp, y0 + 1, h));
    let top = image.get(xa, ya).lerp(*image.get(xb, ya), tx);
    let bottom = image.get(xa, yb).lerp(*image.get(xb, yb), tx);
    top.lerp(bottom, ty)
}

fn check_size(image: &Image<Vec3>) -> Result<()> {
    if image.width() == 0 || image.height() == 0 {
        return Err(Error::invalid("panorama", "the image is empty"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An equirectangular image whose pixels hold their own direction.
    fn directions(w: u32, h: u32) -> Unrolled {
        Unrolled::from_fn(w, h, Panorama::Spherical, Some)
    }

    #[test]
    fn pixel_centres_round_trip() {
        let p = directions(64, 32);
        for (x, y) in [(0.5f32, 0.5f32), (63.5, 31.5), (20.5, 10.5), (32.0, 16.0)] {
            let [x2, y2] = p.window(p.direction(x, y)).unwrap();
            assert!((x - x2).abs() < 1e-3 && (y - y2).abs() < 1e-3, "{x},{y}: {x2},{y2}");
        }
        let c = Unrolled::cylinder(Image::new(60, 20, Vec3::ZERO), 120.0).unwrap();
        assert!(c.window(Vec3::Z).is_none(), "behind a 120° cylinder");
        assert!(c.window(Vec3::Y).is_none(), "straight up");
        assert!(c.window(c.direction(59.5, 0.5)).is_some());
    }

    #[test]
    fn lookups_reproduce_smooth_images_across_the_seam_and_at_the_poles() {
        let p = directions(256, 128);
        // Straight behind (the seam), near the poles, and ordinary directions: the stored
        // directions interpolate to within the chord error of a pixel.
        for d in [Vec3::Z, Vec3::new(0.01, 0.2, 1.0), Vec3::new(0.3, 0.99, 0.1), Vec3::new(-0.5, -0.3, -0.7)] {
            let d = d.normalize();
            let s = p.sample(d).unwrap();
            assert!((s - d).length() < 0.03, "{d}: {s}");
        }
        // At the pole the lookup blends the top row: nearly straight up.
        assert!(p.sample(Vec3::Y).unwrap().y > 0.99);
    }

    #[test]
    fn a_bad_field_of_view_is_an_error() {
        assert!(Unrolled::cylinder(Image::new(4, 2, Vec3::ZERO), 400.0).is_err());
        assert!(Unrolled::equirect(Image::new(0, 0, Vec3::ZERO)).is_err());
    }
}
