//! Images: a generic pixel buffer, file input/output, tone mapping and comparison metrics.
//!
//! - [`Image`]: `width × height` pixels of any type, row 0 at the top.
//! - [`io`]: PNG (sRGB 8-bit) and OpenEXR (linear float, layers, integer id channels)
//!   writers, written to a temporary file and renamed so no half-written file is left;
//!   readers for PNG, JPEG, Radiance HDR and EXR.
//! - [`tonemap`]: exposure and clamp / Reinhard / ACES-fitted operators, sRGB encoding.
//! - [`metrics`]: MSE, RMSE, PSNR and difference images.
//! - `heatmap` (inside the crate): false-colour maps of scalar diagnostics, written next to
//!   PNG outputs by [`crate::output`].

pub(crate) mod heatmap;
pub mod io;
pub mod metrics;
pub mod tonemap;

use crate::{Error, Result};

/// How a film becomes display values in 8-bit outputs (keys `exposure`, `tonemap`); linear
/// outputs (EXR) ignore them.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OutputSettings {
    /// Exposure in stops: colour × 2^exposure before tone mapping.
    pub exposure: f32,
    /// Tone map for 8-bit output.
    pub tonemap: tonemap::ToneMap,
}

/// The largest width or height Lambert renders or loads (2^15): above this an image of
/// float RGB would need more than 12 GiB, far past any sane use on a CPU.
pub const MAX_DIMENSION: u32 = 32768;

/// A 2D array of pixels, row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "ImageParts<T>", bound(deserialize = "T: serde::Deserialize<'de>"))]
pub struct Image<T> {
    width: u32,
    height: u32,
    data: Vec<T>,
}

/// An [`Image`] as serialized, checked by [`Image::from_vec`] when deserialized.
#[derive(serde::Deserialize)]
struct ImageParts<T> {
    width: u32,
    height: u32,
    data: Vec<T>,
}

impl<T> TryFrom<ImageParts<T>> for Image<T> {
    type Error = Error;

    fn try_from(p: ImageParts<T>) -> Result<Self> {
        Image::from_vec(p.width, p.height, p.data)
    }
}

/// The most pixels an image may have by default (2^26, e.g. 8192 × 8192); the limit in force
/// is [`crate::limits::IMAGE_PIXELS`], which `LAMBERT_MAX_IMAGE_PIXELS` overrides.
pub const MAX_PIXELS: u64 = crate::limits::IMAGE_PIXELS.default;

/// Checks an image size: non-zero, at most [`MAX_DIMENSION`] on each side and at most
/// [`crate::limits::IMAGE_PIXELS`] in all.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `width` or `height`.
pub fn check_size(width: u32, height: u32) -> Result<()> {
    for (name, v) in [("width", width), ("height", height)] {
        if v == 0 {
            return Err(Error::invalid(name, "must be at least 1 pixel"));
        }
        if v > MAX_DIMENSION {
            return Err(Error::invalid(name, format!("{v} exceeds the limit of {MAX_DIMENSION} pixels")));
        }
    }
    let pixels = width as u64 * height as u64;
    let limit = crate::limits::IMAGE_PIXELS;
    if pixels > limit.get() {
        return Err(Error::invalid(
            "width × height",
            format!("{width}×{height} = {pixels} pixels exceeds the limit of {} ({})", limit.get(), limit.hint()),
        ));
    }
    Ok(())
}

impl<T: Clone> Image<T> {
    /// An image filled with `value`.
    pub fn new(width: u32, height: u32, value: T) -> Self {
        Self { width, height, data: vec![value; width as usize * height as usize] }
    }

    /// Copies `part` into this image with its top-left corner at (x, y).
    ///
    /// # Errors
    /// When `part` reaches past this image's right or bottom edge.
    pub fn paste(&mut self, part: &Image<T>, x: u32, y: u32) -> Result<()> {
        if u64::from(x) + u64::from(part.width) > u64::from(self.width)
            || u64::from(y) + u64::from(part.height) > u64::from(self.height)
        {
            return Err(Error::invalid(
                "image",
                format!(
                    "a {}×{} part at ({x}, {y}) reaches past the {}×{} image",
                    part.width, part.height, self.width, self.height
                ),
            ));
        }
        let (w, x) = (part.width as usize, x as usize);
        for (row, src) in part.data.chunks_exact(w.max(1)).enumerate() {
            let at = (y as usize + row) * self.width as usize + x;
            self.data[at..at + w].clone_from_slice(src);
        }
        Ok(())
    }
}

impl<T> Image<T> {
    /// An image from row-major pixels.
    ///
    /// # Errors
    /// When `data.len() != width × height`.
    pub fn from_vec(width: u32, height: u32, data: Vec<T>) -> Result<Self> {
        if data.len() != width as usize * height as usize {
            return Err(Error::invalid("image", format!("{} pixels for {width}×{height}", data.len())));
        }
        Ok(Self { width, height, data })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The pixels, row-major.
    pub fn pixels(&self) -> &[T] {
        &self.data
    }

    /// The pixels, row-major, mutable.
    pub fn pixels_mut(&mut self) -> &mut [T] {
        &mut self.data
    }

    /// The pixel at (x, y).
    ///
    /// # Panics
    /// When (x, y) is outside the image.
    pub fn get(&self, x: u32, y: u32) -> &T {
        assert!(x < self.width && y < self.height);
        &self.data[y as usize * self.width as usize + x as usize]
    }

    /// The pixel at (x, y), mutable.
    ///
    /// # Panics
    /// When (x, y) is outside the image.
    pub fn get_mut(&mut self, x: u32, y: u32) -> &mut T {
        assert!(x < self.width && y < self.height);
        &mut self.data[y as usize * self.width as usize + x as usize]
    }

    /// A new image with `f` applied to every pixel.
    pub fn map<U>(&self, f: impl Fn(&T) -> U) -> Image<U> {
        Image { width: self.width, height: self.height, data: self.data.iter().map(f).collect() }
    }

    /// Consumes the image, returning its pixels.
    pub fn into_vec(self) -> Vec<T> {
        self.data
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_are_checked() {
        assert!(check_size(0, 10).unwrap_err().to_string().contains("width"));
        assert!(check_size(10, MAX_DIMENSION + 1).unwrap_err().to_string().contains("height"));
        assert!(check_size(1, 1).is_ok());
        assert!(check_size(MAX_DIMENSION, MAX_DIMENSION).unwrap_err().to_string().contains("width × height"));
        assert!(check_size(8192, 8192).is_ok());
        assert!(Image::from_vec(2, 2, vec![0u8; 3]).is_err());
    }

    #[test]
    fn indexing_is_row_major_top_down() {
        let mut im = Image::new(3, 2, 0u32);
        *im.get_mut(2, 1) = 7;
        assert_eq!(im.pixels()[5], 7);
        assert_eq!(*im.map(|v| v * 2).get(2, 1), 14);
    }
}
