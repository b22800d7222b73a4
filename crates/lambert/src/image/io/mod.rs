//! Image files: reading PNG, JPEG, Radiance HDR and OpenEXR images, and writing plain
//! 8-bit PNG and float EXR images. Every write goes to a temporary file first and is renamed
//! into place (`stage`), so an error never leaves a partial file. Films (colour plus AOVs)
//! are written by [`crate::output`], on top of this module.
//!
//! [`read_image`] reads PNG and JPEG (8 or 16 bit, decoded from sRGB to linear), Radiance
//! `.hdr` and OpenEXR (linear as stored; EXR colour from the unprefixed `R`, `G`, `B` channels,
//! or `Y` for greyscale). [`read_image_encoded`] returns the stored values without decoding
//! sRGB. [`crate::output::read_exr_layers`] returns every layer of an EXR file, for checking AOVs.

pub(crate) mod exr;
pub(crate) mod png;
pub(crate) mod stage;

use crate::image::tonemap::srgb_decode;
use crate::image::{check_size, Image};
use crate::math::Vec3;
use crate::{Error, Result};
use std::path::Path;

/// How the values of an image read from a file are encoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// Linear values (EXR, Radiance HDR).
    Linear,
    /// sRGB-encoded display values in [0, 1] (PNG, JPEG: stored integer / maximum).
    Srgb,
}

/// Writes an 8-bit RGB PNG (values stored as given; no transfer function applied).
///
/// # Errors
/// Zero or absurd size, I/O or encoding errors naming the file. No partial file is left.
pub fn write_png_rgb8(path: &Path, image: &Image<[u8; 3]>) -> Result<()> {
    check_size(image.width(), image.height())?;
    let mut staged = stage::Staged::default();
    staged.stage(path, |tmp| png::encode_png(tmp, path, image))?;
    staged.commit().map(|_| ())
}

/// Writes a linear 32-bit float RGB OpenEXR file (channels `R`, `G`, `B`).
///
/// # Errors
/// Zero or absurd size, I/O or encoding errors naming the file. No partial file is left.
pub fn write_exr_rgb(path: &Path, image: &Image<Vec3>) -> Result<()> {
    check_size(image.width(), image.height())?;
    let channels = exr::rgb_channels(image, "");
    let mut staged = stage::Staged::default();
    staged.stage(path, |tmp| {
        exr::encode_exr(tmp, path, image.width(), image.height(), channels, ::exr::prelude::LayerAttributes::default())
    })?;
    staged.commit().map(|_| ())
}

/// Reads an image as linear RGB: PNG and JPEG are decoded from sRGB, Radiance HDR and
/// OpenEXR are linear as stored (alpha is dropped; greyscale is replicated to RGB).
///
/// # Errors
/// Missing or unreadable file, unknown format, zero or absurd size, or (EXR) no colour
/// channels; every message names the file.
pub fn read_image(path: &Path) -> Result<Image<Vec3>> {
    let (image, encoding) = read_image_encoded(path)?;
    Ok(match encoding {
        Encoding::Linear => image,
        Encoding::Srgb => image.map(|c| Vec3::new(srgb_decode(c.x), srgb_decode(c.y), srgb_decode(c.z))),
    })
}

/// Reads an image as stored: PNG and JPEG as display values in [0, 1] (stored integer /
/// maximum, still sRGB-encoded), HDR and EXR as linear values. Also returns which it is.
///
/// # Errors
/// As [`read_image`].
pub fn read_image_encoded(path: &Path) -> Result<(Image<Vec3>, Encoding)> {
    let is_exr = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("exr"));
    if is_exr || exr::starts_with_exr_magic(path)? {
        return Ok((exr::read_exr_rgb(path)?, Encoding::Linear));
    }
    use ::image::ImageDecoder;
    let image_err = |e: ::image::ImageError| Error::Image { path: path.to_path_buf(), message: e.to_string() };
    let reader =
        ::image::ImageReader::open(path).and_then(|r| r.with_guessed_format()).map_err(|e| Error::io(path, e))?;
    let Some(format) = reader.format() else {
        return Err(Error::UnsupportedFormat {
            path: path.to_path_buf(),
            reason: "not a PNG, JPEG, Radiance HDR or OpenEXR image".into(),
        });
    };
    let encoding = match format {
        ::image::ImageFormat::Png | ::image::ImageFormat::Jpeg => Encoding::Srgb,
        ::image::ImageFormat::Hdr => Encoding::Linear,
        other => {
            return Err(Error::UnsupportedFormat {
                path: path.to_path_buf(),
                reason: format!("{other:?} images are not supported (PNG, JPEG, Radiance HDR, OpenEXR)"),
            })
        }
    };
    let decoder = reader.into_decoder().map_err(image_err)?;
    let (width, height) = decoder.dimensions();
    check_size(width, height).map_err(|e| Error::Image { path: path.to_path_buf(), message: e.to_string() })?;
    let decoded = ::image::DynamicImage::from_decoder(decoder).map_err(image_err)?.into_rgb32f();
    let pixels = decoded.pixels().map(|p| Vec3::from_array(p.0)).collect();
    Ok((Image::from_vec(width, height, pixels)?, encoding))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::image::io::stage::testing::{no_temp_files_in, temp_dir};
    use std::fs;

    #[test]
    fn plain_writers_and_readers_round_trip() {
        let dir = temp_dir("plain");
        let rgb8 = Image::from_vec(2, 1, vec![[0u8, 128, 255], [10, 20, 30]]).unwrap();
        write_png_rgb8(&dir.join("p.png"), &rgb8).unwrap();
        let (back, _) = read_image_encoded(&dir.join("p.png")).unwrap();
        assert_eq!(back.map(|c| [c.x, c.y, c.z].map(|v| (v * 255.0).round() as u8)), rgb8);
        // read_image decodes sRGB: 128 → 0.2158605.
        let linear = read_image(&dir.join("p.png")).unwrap();
        assert!((linear.get(0, 0).y - 0.215_860_5).abs() < 1e-5);

        let hdr = Image::from_vec(1, 2, vec![Vec3::new(100.0, -1.0, 0.0), Vec3::splat(0.5)]).unwrap();
        write_exr_rgb(&dir.join("h.exr"), &hdr).unwrap();
        assert_eq!(read_image(&dir.join("h.exr")).unwrap(), hdr);
        no_temp_files_in(&dir);
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn bad_inputs_are_errors_naming_the_file() {
        let dir = temp_dir("bad");
        let missing = dir.join("missing.png");
        assert!(read_image(&missing).unwrap_err().to_string().contains("missing.png"));
        fs::write(dir.join("junk.png"), b"not an image at all").unwrap();
        assert!(read_image(&dir.join("junk.png")).unwrap_err().to_string().contains("junk.png"));
        fs::write(dir.join("junk.exr"), b"v/1\x01 truncated").unwrap();
        assert!(read_image(&dir.join("junk.exr")).unwrap_err().to_string().contains("junk.exr"));
        assert!(write_png_rgb8(&dir.join("z.png"), &Image::new(0, 4, [0u8; 3])).is_err());
        assert!(!dir.join("z.png").exists());
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn jpeg_and_radiance_hdr_are_read() {
        let dir = temp_dir("formats");
        // A flat grey JPEG decodes to (about) the linear value of its sRGB level.
        let jpg = dir.join("grey.jpg");
        ::image::RgbImage::from_pixel(16, 8, ::image::Rgb([128, 128, 128])).save(&jpg).unwrap();
        let im = read_image(&jpg).unwrap();
        assert_eq!((im.width(), im.height()), (16, 8));
        assert!(im.pixels().iter().all(|c| (c.x - 0.2158).abs() < 0.01), "{:?}", im.get(0, 0));
        // Radiance HDR keeps values above 1 (RGBE: 8-bit mantissas under a shared exponent, so
        // about 1% of the largest channel).
        let hdr = dir.join("bright.hdr");
        let bright = ::image::Rgb32FImage::from_pixel(4, 2, ::image::Rgb([6.5, 3.0, 12.0]));
        ::image::DynamicImage::ImageRgb32F(bright).save(&hdr).unwrap();
        let (im, encoding) = read_image_encoded(&hdr).unwrap();
        assert_eq!(encoding, Encoding::Linear);
        let c = *im.get(3, 1);
        assert!((c - Vec3::new(6.5, 3.0, 12.0)).abs().max_element() < 0.1, "{c}");
        fs::remove_dir_all(dir).unwrap();
    }
}
