//! Decoding texture images (PNG, JPEG, Radiance HDR) into [`Texture`]s, in their own
//! precision ([`Texels`]).
//!
//! Colour textures (diffuse/base colour, specular colour, emission) are stored sRGB-encoded in
//! 8- and 16-bit files; their values are linear through the sRGB transfer function
//! c_lin = c/12.92 for c ≤ 0.04045, else ((c + 0.055)/1.055)^2.4 (8-bit codes at lookup,
//! 16-bit ones on load). Data textures (normal maps, bump/height maps) and float images stay
//! as stored. Alpha is always linear.

use crate::image::tonemap::srgb_decode;
use crate::scene::{Texture, WrapMode};
use crate::texture::{TexelData, Texels};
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

/// Linear float texels from interleaved 16-bit channels (1 = grey, 2 = grey + alpha, 3 =
/// RGB, 4 = RGBA), decoded from sRGB when `space` says so.
fn linear_from_u16(data: &[u16], channels: usize, space: ColorSpace) -> Vec<[f32; 4]> {
    let c = |v: u16| {
        let x = v as f32 / 65535.0;
        match space {
            ColorSpace::Srgb => srgb_decode(x),
            ColorSpace::Linear => x,
        }
    };
    let a = |v: u16| v as f32 / 65535.0;
    match channels {
        1 => data.iter().map(|&g| [c(g), c(g), c(g), 1.0]).collect(),
        2 => data.chunks_exact(2).map(|p| [c(p[0]), c(p[0]), c(p[0]), a(p[1])]).collect(),
        3 => data.chunks_exact(3).map(|p| [c(p[0]), c(p[1]), c(p[2]), 1.0]).collect(),
        _ => data.chunks_exact(4).map(|p| [c(p[0]), c(p[1]), c(p[2]), a(p[3])]).collect(),
    }
}

/// Decodes a texture image (PNG, JPEG or Radiance HDR, told by its content). The header's
/// size is checked against the image limits ([`crate::image::check_size`]: 32768 a side, 2²⁶
/// texels) before any pixel is decoded, and the decoder may allocate at most what such an
/// image needs, so a small file claiming a huge image costs nothing.
///
/// # Errors
/// [`Error::Image`] naming `path` when the data is not an image, its size is out of range,
/// or it is truncated or corrupt.
pub(crate) fn decode(path: &Path, bytes: &[u8]) -> Result<image::DynamicImage> {
    let fail = |message: String| Error::Image { path: path.into(), message };
    let reader = || {
        image::ImageReader::new(std::io::Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| fail(format!("cannot read texture: {e}")))
    };
    check_png_palette(bytes).map_err(|m| fail(format!("cannot decode texture: {m}")))?;
    check_jpeg_sampling(bytes).map_err(|m| fail(format!("cannot decode texture: {m}")))?;
    let (w, h) = reader()?.into_dimensions().map_err(|e| fail(format!("cannot decode texture: {e}")))?;
    crate::image::check_size(w, h).map_err(|e| fail(format!("texture of {w}×{h} texels: {e}")))?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(w);
    limits.max_image_height = Some(h);
    // Four channels of 32-bit float per texel, plus the decoder's working rows.
    limits.max_alloc = Some(w as u64 * h as u64 * 16 + (64 << 20));
    let mut r = reader()?;
    r.limits(limits);
    r.decode().map_err(|e| fail(format!("cannot decode texture: {e}")))
}

/// Refuses a PNG whose palette (PLTE chunk) is not 1 to 256 RGB entries, as libpng does:
/// the png crate (0.18.1) indexes past the end of a palette whose length is not a multiple
/// of three and panics (found by fuzzing). Other data, and PNGs whose chunks end early, are
/// left to the decoder.
fn check_png_palette(bytes: &[u8]) -> std::result::Result<(), String> {
    const SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";
    let Some(mut rest) = bytes.strip_prefix(SIGNATURE) else { return Ok(()) };
    while rest.len() >= 8 {
        let len = u32::from_be_bytes([rest[0], rest[1], rest[2], rest[3]]) as usize;
        let kind = &rest[4..8];
        if kind == b"PLTE" && (len == 0 || !len.is_multiple_of(3) || len > 3 * 256) {
            return Err(format!("PNG palette of {len} bytes (it must hold 1 to 256 RGB entries of 3 bytes)"));
        }
        if kind == b"IDAT" || kind == b"IEND" {
            // The palette comes before the image data.
            return Ok(());
        }
        // Length, type, data and CRC.
        let Some(next) = rest.get(len.saturating_add(12)..) else { return Ok(()) };
        rest = next;
    }
    Ok(())
}

/// Refuses a JPEG whose first component (luma) is sampled more coarsely than another, in
/// either direction: valid in the standard but written by no encoder, and zune-jpeg
/// (0.5.15, the image crate's decoder) sizes its upsampling rows by the first component and
/// panics on such a file (found by fuzzing: a progressive 8 × 8 image of sampling factors
/// 1×1, 1×1, 2×2). Other data, and JPEGs whose headers end early, are left to the decoder.
fn check_jpeg_sampling(bytes: &[u8]) -> std::result::Result<(), String> {
    let Some(mut rest) = bytes.strip_prefix(&[0xFF, 0xD8]) else { return Ok(()) };
    loop {
        // Skip to the next marker: decoders skip bytes between segments that are not one
        // (found by fuzzing: two garbage bytes before a frame header), then its fill bytes.
        let Some(ff) = rest.iter().position(|&b| b == 0xFF) else { return Ok(()) };
        rest = &rest[ff..];
        let Some(at) = rest.iter().position(|&b| b != 0xFF) else { return Ok(()) };
        let marker = rest[at];
        rest = &rest[at + 1..];
        if matches!(marker, 0x01 | 0xD0..=0xD7) {
            continue; // no length
        }
        let [hi, lo, ..] = *rest else { return Ok(()) };
        let len = u16::from_be_bytes([hi, lo]) as usize;
        let Some(segment) = rest.get(2..len.max(2)) else { return Ok(()) };
        // SOF0–SOF15 but DHT (C4), JPG (C8) and DAC (CC).
        if (0xC0..=0xCF).contains(&marker) && !matches!(marker, 0xC4 | 0xC8 | 0xCC) {
            // Precision, height, width, component count, then (id, H << 4 | V, table) each.
            let Some(&n) = segment.get(5) else { return Ok(()) };
            let factors: Vec<(u8, u8)> =
                (0..n as usize).filter_map(|k| segment.get(6 + 3 * k + 1).map(|&hv| (hv >> 4, hv & 15))).collect();
            let Some(&(h0, v0)) = factors.first() else { return Ok(()) };
            if let Some((k, &(h, v))) = factors.iter().enumerate().find(|(_, &(h, v))| h > h0 || v > v0) {
                return Err(format!(
                    "JPEG component {k} is sampled {h}×{v}, more finely than the first component's {h0}×{v0} \
                     (not supported: re-save the image with a common chroma subsampling)"
                ));
            }
            return Ok(());
        }
        if marker == 0xDA || marker == 0xD9 {
            return Ok(()); // image data (or the end) before any frame header
        }
        rest = &rest[len.max(2)..];
    }
}

/// The texels of a decoded image in the precision it has: 8-bit images keep their codes
/// (sRGB colour decoded at lookup when `space` is [`ColorSpace::Srgb`]), float images
/// (Radiance HDR) stay float, 16-bit images become linear float. `path` names it in errors.
///
/// # Errors
/// [`Error::Image`] when the image is larger than the image limits.
pub(crate) fn texels(path: &Path, img: &image::DynamicImage, space: ColorSpace) -> Result<Texels> {
    use image::DynamicImage as D;
    let (w, h) = (img.width(), img.height());
    crate::image::check_size(w, h).map_err(|e| Error::Image { path: path.into(), message: e.to_string() })?;
    let srgb = space == ColorSpace::Srgb;
    let pairs = |raw: &[u8], n: usize| raw.chunks_exact(n).map(|p| std::array::from_fn(|i| p[i])).collect();
    let data = match img {
        D::ImageLuma8(b) => TexelData::L8(b.as_raw().clone()),
        D::ImageLumaA8(b) => TexelData::La8(pairs(b.as_raw(), 2)),
        D::ImageRgb8(b) => TexelData::Rgb8(b.as_raw().chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect()),
        D::ImageRgba8(b) => TexelData::Rgba8(b.as_raw().chunks_exact(4).map(|p| [p[0], p[1], p[2], p[3]]).collect()),
        D::ImageLuma16(b) => TexelData::Rgba32F(linear_from_u16(b.as_raw(), 1, space)),
        D::ImageLumaA16(b) => TexelData::Rgba32F(linear_from_u16(b.as_raw(), 2, space)),
        D::ImageRgb16(b) => TexelData::Rgba32F(linear_from_u16(b.as_raw(), 3, space)),
        D::ImageRgba16(b) => TexelData::Rgba32F(linear_from_u16(b.as_raw(), 4, space)),
        // Float images (Radiance HDR) hold linear values already.
        D::ImageRgb32F(b) => TexelData::Rgb32F(b.as_raw().chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect()),
        other => TexelData::Rgba32F(other.to_rgba32f().pixels().map(|p| p.0).collect()),
    };
    // 16-bit and float storage is linear already; only 8-bit codes are decoded at lookup.
    let srgb = srgb && matches!(data, TexelData::L8(_) | TexelData::La8(_) | TexelData::Rgb8(_) | TexelData::Rgba8(_));
    Texels::new(w, h, srgb, data).map_err(|e| Error::Image { path: path.into(), message: e.to_string() })
}

/// A texture named after its file, repeating in u and v.
pub(crate) fn texture(path: &Path, texels: std::sync::Arc<Texels>) -> Texture {
    Texture {
        name: path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
        texels,
        wrap_u: WrapMode::Repeat,
        wrap_v: WrapMode::Repeat,
        filter: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 × 1 palette PNG whose PLTE chunk is `palette`.
    fn palette_png(palette: &[u8]) -> Vec<u8> {
        use std::io::Write;
        let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
        let mut chunk = |kind: &[u8], data: &[u8]| {
            out.extend((data.len() as u32).to_be_bytes());
            let mut crc = flate2::Crc::new();
            crc.update(kind);
            crc.update(data);
            out.extend(kind);
            out.extend(data);
            out.extend(crc.sum().to_be_bytes());
        };
        // 2 × 1, 8-bit indexed colour.
        chunk(b"IHDR", &[0, 0, 0, 2, 0, 0, 0, 1, 8, 3, 0, 0, 0]);
        chunk(b"PLTE", palette);
        let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
        z.write_all(&[0, 0, 1]).unwrap();
        chunk(b"IDAT", &z.finish().unwrap());
        chunk(b"IEND", &[]);
        out
    }

    #[test]
    fn palettes_that_are_not_whole_rgb_entries_are_refused_before_decoding() {
        let good = palette_png(&[255, 0, 0, 0, 0, 255]);
        let img = decode(Path::new("ok.png"), &good).unwrap();
        assert_eq!(img.to_rgb8().as_raw(), &[255, 0, 0, 0, 0, 255]);
        // The fuzzer's file: 49 bytes of palette (16 entries and one byte).
        let bad =
            include_bytes!("../../../../../fuzz/regressions/texture/png_palette_of_49_bytes_panics_in_the_png_crate");
        let e = decode(Path::new("bad.png"), bad).unwrap_err().to_string();
        assert!(e.contains("bad.png") && e.contains("palette of 49 bytes"), "{e}");
        for len in [0, 4, 771] {
            let mut png = good.clone();
            // Rewrite the PLTE chunk's length field (after the signature and IHDR).
            let at = 8 + 25;
            assert_eq!(&png[at + 4..at + 8], b"PLTE");
            png[at..at + 4].copy_from_slice(&(len as u32).to_be_bytes());
            let e = decode(Path::new("p.png"), &png).unwrap_err().to_string();
            assert!(e.contains(&format!("palette of {len} bytes")), "{e}");
        }
    }

    #[test]
    fn jpegs_whose_chroma_is_sampled_finer_than_their_luma_are_refused_before_decoding() {
        // The fuzzer's file: a progressive 8 × 8 JPEG of sampling factors 1×1, 1×1, 2×2.
        let bad = include_bytes!(
            "../../../../../fuzz/regressions/texture/jpeg_chroma_sampled_finer_than_luma_panics_in_zune_jpeg"
        );
        let e = decode(Path::new("bad.jpg"), bad).unwrap_err().to_string();
        assert!(e.contains("bad.jpg") && e.contains("component 2 is sampled 2×2"), "{e}");
        // Ordinary JPEGs (the encoder's subsampling, luma first) still decode.
        let img = image::RgbImage::from_fn(16, 16, |x, y| image::Rgb([(x * 16) as u8, (y * 16) as u8, 128]));
        let mut jpeg = Vec::new();
        image::codecs::jpeg::JpegEncoder::new(&mut jpeg).encode_image(&img).unwrap();
        assert_eq!(decode(Path::new("ok.jpg"), &jpeg).unwrap().width(), 16);
        // Garbage between segments does not hide the frame header (the fuzzer's second file).
        let bad =
            include_bytes!("../../../../../fuzz/regressions/texture/jpeg_finer_chroma_after_garbage_between_segments");
        let e = decode(Path::new("bad2.jpg"), bad).unwrap_err().to_string();
        assert!(e.contains("component 2 is sampled 2×2"), "{e}");
        // Truncated headers are the decoder's to report.
        assert!(check_jpeg_sampling(&jpeg[..40]).is_ok());
    }

    #[test]
    fn eight_bit_images_keep_their_codes_and_sixteen_bit_ones_become_linear_float() {
        let img = image::DynamicImage::ImageRgba8(image::RgbaImage::from_raw(1, 1, vec![0, 128, 255, 255]).unwrap());
        let t = texels(Path::new("a.png"), &img, ColorSpace::Srgb).unwrap();
        assert_eq!(t.data(), &TexelData::Rgba8(vec![[0, 128, 255, 255]]));
        assert!((t.fetch(0, 0).y - 0.2158605).abs() < 1e-5);
        assert_eq!(t.memory_bytes(), 4);
        let grey = image::DynamicImage::ImageLumaA8(image::GrayAlphaImage::from_raw(1, 1, vec![128, 64]).unwrap());
        let t = texels(Path::new("b.png"), &grey, ColorSpace::Linear).unwrap();
        assert!((t.fetch(0, 0).x - 128.0 / 255.0).abs() < 1e-6 && (t.fetch(0, 0).w - 64.0 / 255.0).abs() < 1e-6);
        let wide = image::DynamicImage::ImageLuma16(image::ImageBuffer::from_raw(1, 1, vec![65535u16]).unwrap());
        let t = texels(Path::new("c.png"), &wide, ColorSpace::Srgb).unwrap();
        assert!(!t.is_srgb() && t.fetch(0, 0).x == 1.0);
    }

    #[test]
    fn undecodable_and_oversized_images_name_the_file() {
        let p = Path::new("garbage.png");
        let e = decode(p, b"not a png").unwrap_err().to_string();
        assert!(e.contains("garbage.png"), "{e}");
        // A 57-byte PNG claiming 40000 × 40000 texels (25 GB of float RGBA) is refused from
        // its header, before anything is allocated.
        let e = decode(Path::new("huge.png"), &png_header(40_000, 40_000)).unwrap_err().to_string();
        assert!(e.contains("huge.png") && e.contains("40000×40000") && e.contains("exceeds"), "{e}");
        let e = decode(Path::new("wide.png"), &png_header(1 << 20, 1)).unwrap_err().to_string();
        assert!(e.contains("exceeds the limit"), "{e}");
        // A header within the limits whose data is missing is a decode error, not a panic.
        let e = decode(Path::new("cut.png"), &png_header(64, 64)).unwrap_err().to_string();
        assert!(e.contains("cut.png"), "{e}");
    }

    /// A PNG signature, an IHDR chunk (8-bit RGBA), an IDAT chunk holding only a zlib header,
    /// and IEND: the header of an image whose pixels are missing.
    fn png_header(w: u32, h: u32) -> Vec<u8> {
        fn crc32(data: &[u8]) -> u32 {
            let mut c = !0u32;
            for &b in data {
                c ^= b as u32;
                for _ in 0..8 {
                    c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
                }
            }
            !c
        }
        let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
        for (kind, body) in [
            (&b"IHDR"[..], [&w.to_be_bytes()[..], &h.to_be_bytes(), &[8, 6, 0, 0, 0]].concat()),
            (b"IDAT", vec![0x78, 0x9c]),
            (b"IEND", vec![]),
        ] {
            out.extend((body.len() as u32).to_be_bytes());
            let chunk = [kind, &body].concat();
            out.extend(&chunk);
            out.extend(crc32(&chunk).to_be_bytes());
        }
        out
    }

    #[test]
    fn images_declaring_too_many_pixels_are_refused_before_decoding() {
        // Found by fuzzing (issue 9): 576 bytes of progressive JPEG declaring 3848 × 32264
        // pixels took seconds to decode before the size was checked.
        let jpeg = std::fs::read(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/regressions/texture/jpeg_declaring_124m_pixels"),
        )
        .unwrap();
        let e = decode(Path::new("huge.jpg"), &jpeg).unwrap_err().to_string();
        assert!(e.contains("huge.jpg") && e.contains("3848") && e.contains("exceeds"), "{e}");
    }
}
