//! Texel storage in the precision the file had: 8-bit channels stay 8-bit (sRGB colour
//! decoded through a 256-entry table at lookup), float images (Radiance HDR, EXR) stay
//! float. A 4096² RGBA8 texture is 64 MiB here, not the 256 MiB of four f32 per texel.
//!
//! 8-bit colour textures (diffuse/base colour, specular, emission) hold sRGB codes; data
//! textures (heights, normals, roughness) hold linear codes. Alpha is always linear.
//! 16-bit integer images are converted to linear float on load (they are rare, and a
//! 65536-entry table per lookup would cost more than the memory it saves).

use crate::image::tonemap::{srgb_decode, srgb_encode};
use crate::math::Vec4;
use std::sync::OnceLock;

/// The texels of one image (or one MIP level), row 0 at the top.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum TexelData {
    /// One 8-bit grey channel (heights, masks, grey photos).
    L8(Vec<u8>),
    /// 8-bit grey and alpha.
    La8(Vec<[u8; 2]>),
    /// 8-bit RGB.
    Rgb8(Vec<[u8; 3]>),
    /// 8-bit RGBA.
    Rgba8(Vec<[u8; 4]>),
    /// Linear float RGB (HDR images).
    Rgb32F(Vec<[f32; 3]>),
    /// Linear float RGBA.
    Rgba32F(Vec<[f32; 4]>),
}

/// A texture image: its size, texels and how 8-bit colour codes decode.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "TexelParts")]
pub struct Texels {
    width: u32,
    height: u32,
    /// Whether the 8-bit colour channels hold sRGB codes (decoded at lookup).
    srgb: bool,
    data: TexelData,
}

/// [`Texels`] as serialized, checked by [`Texels::new`] when deserialized.
#[derive(serde::Deserialize)]
struct TexelParts {
    width: u32,
    height: u32,
    srgb: bool,
    data: TexelData,
}

impl TryFrom<TexelParts> for Texels {
    type Error = crate::Error;

    fn try_from(p: TexelParts) -> crate::Result<Self> {
        Texels::new(p.width, p.height, p.srgb, p.data)
    }
}

/// The linear values of the 256 sRGB codes.
fn srgb_table() -> &'static [f32; 256] {
    static TABLE: OnceLock<[f32; 256]> = OnceLock::new();
    TABLE.get_or_init(|| std::array::from_fn(|i| srgb_decode(i as f32 / 255.0)))
}

/// The linear values of the 256 linear codes (c/255).
fn unorm_table() -> &'static [f32; 256] {
    static TABLE: OnceLock<[f32; 256]> = OnceLock::new();
    TABLE.get_or_init(|| std::array::from_fn(|i| i as f32 / 255.0))
}

impl TexelData {
    fn len(&self) -> usize {
        match self {
            TexelData::L8(v) => v.len(),
            TexelData::La8(v) => v.len(),
            TexelData::Rgb8(v) => v.len(),
            TexelData::Rgba8(v) => v.len(),
            TexelData::Rgb32F(v) => v.len(),
            TexelData::Rgba32F(v) => v.len(),
        }
    }

    /// Whether the storage has an alpha channel.
    pub fn has_alpha(&self) -> bool {
        matches!(self, TexelData::La8(_) | TexelData::Rgba8(_) | TexelData::Rgba32F(_))
    }

    /// Bytes per texel of this storage.
    pub fn bytes_per_texel(&self) -> usize {
        match self {
            TexelData::L8(_) => 1,
            TexelData::La8(_) => 2,
            TexelData::Rgb8(_) => 3,
            TexelData::Rgba8(_) => 4,
            TexelData::Rgb32F(_) => 12,
            TexelData::Rgba32F(_) => 16,
        }
    }

    /// The storage's name, for `info` and messages.
    pub fn format_name(&self) -> &'static str {
        match self {
            TexelData::L8(_) => "L8",
            TexelData::La8(_) => "LA8",
            TexelData::Rgb8(_) => "RGB8",
            TexelData::Rgba8(_) => "RGBA8",
            TexelData::Rgb32F(_) => "RGB32F",
            TexelData::Rgba32F(_) => "RGBA32F",
        }
    }
}

impl Texels {
    /// Texels of `width × height` (`data` must hold that many).
    ///
    /// # Errors
    /// When the sizes disagree or the image is empty.
    pub fn new(width: u32, height: u32, srgb: bool, data: TexelData) -> crate::Result<Self> {
        if width == 0 || height == 0 || data.len() != width as usize * height as usize {
            return Err(crate::Error::invalid(
                "texture",
                format!("{} texels for an image of {width}×{height}", data.len()),
            ));
        }
        Ok(Self { width, height, srgb, data })
    }

    /// Linear float RGBA texels (procedural textures, tests).
    ///
    /// # Errors
    /// As [`Texels::new`].
    pub fn from_linear(width: u32, height: u32, texels: &[Vec4]) -> crate::Result<Self> {
        Self::new(width, height, false, TexelData::Rgba32F(texels.iter().map(|t| t.to_array()).collect()))
    }

    /// Width in texels.
    #[inline]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in texels.
    #[inline]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Whether 8-bit colour channels are sRGB codes.
    pub fn is_srgb(&self) -> bool {
        self.srgb
    }

    /// The stored texels.
    pub fn data(&self) -> &TexelData {
        &self.data
    }

    /// Bytes of texel storage.
    pub fn memory_bytes(&self) -> usize {
        self.data.len() * self.data.bytes_per_texel()
    }

    /// The linear RGBA value of texel (x, y) (x < width, y < height; row 0 at the top).
    #[inline]
    pub fn fetch(&self, x: u32, y: u32) -> Vec4 {
        let [c] = self.fetch_n([(x, y)]);
        c
    }

    /// The linear RGBA values of `N` texels (x, y), with one look at the storage format
    /// for all of them (a bilinear lookup reads four).
    #[inline]
    pub fn fetch_n<const N: usize>(&self, at: [(u32, u32); N]) -> [Vec4; N] {
        let w = self.width as usize;
        let i = at.map(|(x, y)| {
            debug_assert!(x < self.width && y < self.height);
            y as usize * w + x as usize
        });
        let c = if self.srgb { srgb_table() } else { unorm_table() };
        let a = unorm_table();
        match &self.data {
            TexelData::L8(v) => i.map(|i| {
                let g = c[v[i] as usize];
                Vec4::new(g, g, g, 1.0)
            }),
            TexelData::La8(v) => i.map(|i| {
                let [g, al] = v[i];
                let g = c[g as usize];
                Vec4::new(g, g, g, a[al as usize])
            }),
            TexelData::Rgb8(v) => i.map(|i| {
                let [r, g, b] = v[i];
                Vec4::new(c[r as usize], c[g as usize], c[b as usize], 1.0)
            }),
            TexelData::Rgba8(v) => i.map(|i| {
                let [r, g, b, al] = v[i];
                Vec4::new(c[r as usize], c[g as usize], c[b as usize], a[al as usize])
            }),
            TexelData::Rgb32F(v) => i.map(|i| {
                let [r, g, b] = v[i];
                Vec4::new(r, g, b, 1.0)
            }),
            TexelData::Rgba32F(v) => i.map(|i| Vec4::from_array(v[i])),
        }
    }

    /// For 8-bit RGBA storage: the texels and the table their colour codes decode through
    /// (sRGB or linear; alpha is always linear, [`Texels::unorm_table`]), for lookups that
    /// decode straight into their own layout ([`super::batch`]).
    #[inline(always)]
    pub fn rgba8(&self) -> Option<(&[[u8; 4]], &'static [f32; 256])> {
        match &self.data {
            TexelData::Rgba8(v) => Some((v, if self.srgb { srgb_table() } else { unorm_table() })),
            _ => None,
        }
    }

    /// The linear values of the 256 linear 8-bit codes (c/255).
    #[inline(always)]
    pub fn unorm_table() -> &'static [f32; 256] {
        unorm_table()
    }

    /// Every texel, linear RGBA, row-major.
    pub fn to_linear(&self) -> Vec<Vec4> {
        (0..self.height).flat_map(|y| (0..self.width).map(move |x| (x, y))).map(|(x, y)| self.fetch(x, y)).collect()
    }

    /// Texels of another size in this one's storage format, from linear values (a MIP
    /// level of this image): 8-bit channels are re-encoded (sRGB or linear) with rounding.
    pub fn encoded_like(&self, width: u32, height: u32, linear: &[Vec4]) -> Self {
        let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
        let qc = |v: f32| if self.srgb { q(srgb_encode(v.clamp(0.0, 1.0))) } else { q(v) };
        let data = match &self.data {
            TexelData::L8(_) => TexelData::L8(linear.iter().map(|t| qc(t.x)).collect()),
            TexelData::La8(_) => TexelData::La8(linear.iter().map(|t| [qc(t.x), q(t.w)]).collect()),
            TexelData::Rgb8(_) => TexelData::Rgb8(linear.iter().map(|t| [qc(t.x), qc(t.y), qc(t.z)]).collect()),
            TexelData::Rgba8(_) => {
                TexelData::Rgba8(linear.iter().map(|t| [qc(t.x), qc(t.y), qc(t.z), q(t.w)]).collect())
            }
            TexelData::Rgb32F(_) => TexelData::Rgb32F(linear.iter().map(|t| [t.x, t.y, t.z]).collect()),
            TexelData::Rgba32F(_) => TexelData::Rgba32F(linear.iter().map(|t| t.to_array()).collect()),
        };
        Self { width, height, srgb: self.srgb, data }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eight_bit_codes_decode_through_the_tables() {
        let t = Texels::new(2, 1, true, TexelData::Rgba8(vec![[0, 128, 255, 255], [255, 255, 255, 64]])).unwrap();
        let c = t.fetch(0, 0);
        assert_eq!(c.x, 0.0);
        assert!((c.y - 0.2158605).abs() < 1e-5, "{}", c.y);
        assert_eq!((c.z, c.w), (1.0, 1.0));
        assert!((t.fetch(1, 0).w - 64.0 / 255.0).abs() < 1e-7, "alpha is linear");
        let lin = Texels::new(1, 1, false, TexelData::L8(vec![128])).unwrap();
        assert!((lin.fetch(0, 0).x - 128.0 / 255.0).abs() < 1e-7);
        assert_eq!(t.memory_bytes(), 8);
        assert!(Texels::new(2, 2, false, TexelData::L8(vec![0; 3])).is_err());
    }

    #[test]
    fn re_encoding_round_trips_every_code() {
        for srgb in [false, true] {
            let codes: Vec<u8> = (0..=255).collect();
            let t = Texels::new(256, 1, srgb, TexelData::L8(codes.clone())).unwrap();
            let back = t.encoded_like(256, 1, &t.to_linear());
            assert_eq!(back.data(), &TexelData::L8(codes), "srgb {srgb}");
        }
    }
}
