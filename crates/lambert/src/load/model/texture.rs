//! Decoding texture images (PNG, JPEG, Radiance HDR) into [`Texture`]s: linear float RGBA.
//!
//! Colour textures (diffuse/base colour, specular colour, emission) are stored sRGB-encoded in
//! 8- and 16-bit files, and are decoded to linear with the sRGB transfer function
//! c_lin = c/12.92 for c ≤ 0.04045, else ((c + 0.055)/1.055)^2.4. Data textures (normal maps,
//! bump/height maps) and float images stay as stored. Alpha is always linear.

use crate::image::tonemap::srgb_decode;
use crate::image::Image;
use crate::math::Vec4;
use crate::scene::{Texture, WrapMode};
use crate::{Error, Result};
use std::path::Path;

/// How the stored values of an integer image relate to linear values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum ColorSpace {
    /// sRGB-encoded colour (decoded to linear on load).
    Srgb,
    /// Linear data (normal maps, heights, roughness).
    Linear,
}

/// The 256 linear values of the 8-bit sRGB codes (or the identity ramp for linear data).
fn lut8(space: ColorSpace) -> [f32; 256] {
    let mut lut = [0.0; 256];
    for (i, v) in lut.iter_mut().enumerate() {
        let c = i as f32 / 255.0;
        *v = match space {
            ColorSpace::Srgb => srgb_decode(c),
            ColorSpace::Linear => c,
        };
    }
    lut
}

/// Texels from interleaved 8-bit channels (1 = grey, 2 = grey + alpha, 3 = RGB, 4 = RGBA).
pub(crate) fn texels_from_u8(data: &[u8], channels: usize, space: ColorSpace) -> Vec<Vec4> {
    let lut = lut8(space);
    let a = |v: u8| v as f32 / 255.0;
    match channels {
        1 => data.iter().map(|&g| Vec4::new(lut[g as usize], lut[g as usize], lut[g as usize], 1.0)).collect(),
        2 => data
            .chunks_exact(2)
            .map(|p| {
                let g = lut[p[0] as usize];
                Vec4::new(g, g, g, a(p[1]))
            })
            .collect(),
        3 => data
            .chunks_exact(3)
            .map(|p| Vec4::new(lut[p[0] as usize], lut[p[1] as usize], lut[p[2] as usize], 1.0))
            .collect(),
        _ => data
            .chunks_exact(4)
            .map(|p| Vec4::new(lut[p[0] as usize], lut[p[1] as usize], lut[p[2] as usize], a(p[3])))
            .collect(),
    }
}

/// Texels from interleaved 16-bit channels (see [`texels_from_u8`]).
pub(crate) fn texels_from_u16(data: &[u16], channels: usize, space: ColorSpace) -> Vec<Vec4> {
    let c = |v: u16| {
        let x = v as f32 / 65535.0;
        match space {
            ColorSpace::Srgb => srgb_decode(x),
            ColorSpace::Linear => x,
        }
    };
    let a = |v: u16| v as f32 / 65535.0;
    match channels {
        1 => data.iter().map(|&g| Vec4::new(c(g), c(g), c(g), 1.0)).collect(),
        2 => data.chunks_exact(2).map(|p| Vec4::new(c(p[0]), c(p[0]), c(p[0]), a(p[1]))).collect(),
        3 => data.chunks_exact(3).map(|p| Vec4::new(c(p[0]), c(p[1]), c(p[2]), 1.0)).collect(),
        _ => data.chunks_exact(4).map(|p| Vec4::new(c(p[0]), c(p[1]), c(p[2]), a(p[3]))).collect(),
    }
}

/// A texture from a decoded image; `path` names it in errors and becomes its name.
pub(crate) fn texture_from_image(path: &Path, img: image::DynamicImage, space: ColorSpace) -> Result<Texture> {
    use image::DynamicImage as D;
    let (w, h) = (img.width(), img.height());
    crate::image::check_size(w, h).map_err(|e| Error::Image { path: path.into(), message: e.to_string() })?;
    let texels = match img {
        D::ImageLuma8(b) => texels_from_u8(b.as_raw(), 1, space),
        D::ImageLumaA8(b) => texels_from_u8(b.as_raw(), 2, space),
        D::ImageRgb8(b) => texels_from_u8(b.as_raw(), 3, space),
        D::ImageRgba8(b) => texels_from_u8(b.as_raw(), 4, space),
        D::ImageLuma16(b) => texels_from_u16(b.as_raw(), 1, space),
        D::ImageLumaA16(b) => texels_from_u16(b.as_raw(), 2, space),
        D::ImageRgb16(b) => texels_from_u16(b.as_raw(), 3, space),
        D::ImageRgba16(b) => texels_from_u16(b.as_raw(), 4, space),
        // Float images (Radiance HDR) hold linear values already.
        other => other.to_rgba32f().pixels().map(|p| Vec4::from_array(p.0)).collect(),
    };
    Ok(Texture {
        name: path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
        image: Image::from_vec(w, h, texels)?,
        wrap_u: WrapMode::Repeat,
        wrap_v: WrapMode::Repeat,
    })
}

/// Reads and decodes a texture image file.
///
/// # Errors
/// [`Error::Io`] when the file cannot be read, [`Error::Image`] when it cannot be decoded.
pub(crate) fn load_texture_file(path: &Path, space: ColorSpace) -> Result<Texture> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    texture_from_image(path, decode_image(path, &bytes)?, space)
}

/// Decodes the bytes of an image file (format by content), refusing before decoding an
/// image whose header declares more pixels than [`crate::image::check_size`] allows: a few
/// hundred bytes of JPEG can declare 3848 × 32264 pixels, seconds of decoding and gigabytes.
///
/// # Errors
/// [`Error::Image`] naming `path`.
pub(crate) fn decode_image(path: &Path, bytes: &[u8]) -> Result<image::DynamicImage> {
    let bad =
        |e: &dyn std::fmt::Display| Error::Image { path: path.into(), message: format!("cannot decode texture: {e}") };
    let reader = || image::ImageReader::new(std::io::Cursor::new(bytes)).with_guessed_format().map_err(|e| bad(&e));
    let (w, h) = reader()?.into_dimensions().map_err(|e| bad(&e))?;
    crate::image::check_size(w, h).map_err(|e| bad(&e))?;
    reader()?.decode().map_err(|e| bad(&e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_codes_decode_to_linear_and_data_stays() {
        let t = texels_from_u8(&[0, 128, 255, 255], 4, ColorSpace::Srgb);
        assert_eq!(t[0].x, 0.0);
        assert!((t[0].y - 0.2158605).abs() < 1e-5, "{}", t[0].y);
        assert_eq!(t[0].z, 1.0);
        let t = texels_from_u8(&[128, 64], 2, ColorSpace::Linear);
        assert!((t[0].x - 128.0 / 255.0).abs() < 1e-6 && (t[0].w - 64.0 / 255.0).abs() < 1e-6);
    }

    #[test]
    fn undecodable_files_name_the_file() {
        let dir = std::env::temp_dir().join(format!("lambert-tex-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("garbage.png");
        std::fs::write(&p, b"not a png").unwrap();
        let e = load_texture_file(&p, ColorSpace::Srgb).unwrap_err().to_string();
        assert!(e.contains("garbage.png"), "{e}");
        let e = load_texture_file(&dir.join("absent.png"), ColorSpace::Srgb).unwrap_err().to_string();
        assert!(e.contains("absent.png"), "{e}");
    }

    #[test]
    fn images_declaring_too_many_pixels_are_refused_before_decoding() {
        // Found by fuzzing (issue 9): 576 bytes of progressive JPEG declaring 3848 × 32264
        // pixels took seconds to decode before the size was checked.
        let jpeg = std::fs::read(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/regressions/texture/jpeg_declaring_124m_pixels"),
        )
        .unwrap();
        let clock = std::time::Instant::now();
        let e = decode_image(Path::new("huge.jpg"), &jpeg).unwrap_err().to_string();
        assert!(e.contains("huge.jpg") && e.contains("3848") && e.contains("exceeds"), "{e}");
        assert!(clock.elapsed().as_secs_f64() < 0.5, "refused from the header, not after decoding");
    }
}
