//! Texture filtering (notes: "Magnification", "Minification", "MIP Mapping", "Finding MIP
//! Level", and the summed-area table's "anisotropic filtering").
//!
//! Coordinates: (u, v) ∈ [0, 1]² spans the image with (0, 0) at its bottom-left (OBJ's
//! convention); in texel units s = u·W, t = (1 − v)·H, texel (i, j) covering [i, i + 1) ×
//! [j, j + 1) with row 0 at the top. The pixel's footprint in texture space is given by the
//! screen-space derivatives of (u, v), [`Footprint`]; both renderers compute them (the
//! rasterizer from its plane equations, the ray tracer from ray differentials).
//!
//! - Nearest: the texel containing (s, t).
//! - Bilinear (the notes' formula): with x = s − ½, x₀ = ⌊x⌋, α = x − x₀ (β likewise in t),
//!   c = ((1 − α)c₀ + αc₁)(1 − β) + ((1 − α)c₂ + αc₃)β over the four nearest texels.
//! - MIP level: m = max(‖∂(s,t)/∂x‖, ‖∂(s,t)/∂y‖) in level-0 texels, λ = log₂ m. `mip`
//!   takes level ⌊λ⌋ as the notes do (bilinear in it), `trilinear` blends the bilinear
//!   lookups of levels ⌊λ⌋ and ⌊λ⌋ + 1 by the fraction of λ; λ ≤ 0 is magnification
//!   (level 0).
//! - `sat`: the average over the footprint's bounding rectangle in level-0 texels, rounded
//!   to whole texels and at least one wide, from the summed-area table; footprints under a
//!   texel magnify bilinearly.
//! - `anisotropic` (beyond the notes, what GL's anisotropic filtering does): N =
//!   min(⌈P_max/P_min⌉, [`MAX_ANISOTROPY`]) trilinear probes spaced along the footprint's
//!   major axis, at the level of P_max/N, averaged.

use super::mip::MipChain;
use super::sat::SummedAreaTable;
use super::texels::Texels;
use super::wrap::{sane, wrap, wrap_pair, WrapMode};
use crate::math::{Vec2, Vec4};
use crate::names::named_enum;

named_enum! {
    /// How textures are filtered (key `texture_filter`).
    #[derive(Default)]
    pub enum TextureFilter: "texture filter" {
        /// Each texture's own sampler setting from its file (glTF samplers), else trilinear.
        #[default]
        Auto = "auto",
        /// The nearest texel of level 0.
        Nearest = "nearest",
        /// Bilinear interpolation of level 0 (no MIP map).
        Bilinear = "bilinear",
        /// The notes' MIP level ⌊log₂ m⌋, bilinear within it.
        Mip = "mip",
        /// Bilinear in the two nearest MIP levels, blended.
        Trilinear = "trilinear",
        /// Box average over the footprint's bounding rectangle (summed-area table).
        Sat = "sat",
        /// Trilinear probes along the footprint's major axis (up to 16).
        Anisotropic = "anisotropic",
    }
}

impl TextureFilter {
    /// Whether this filter reads the MIP pyramid.
    pub fn needs_mips(self) -> bool {
        matches!(self, TextureFilter::Mip | TextureFilter::Trilinear | TextureFilter::Anisotropic)
    }
}

/// The most probes of the anisotropic filter (GL implementations commonly allow 16).
pub const MAX_ANISOTROPY: u32 = 16;

/// A pixel's footprint in texture space: the screen-space derivatives of (u, v) (one pixel
/// step in x, and in y, window y pointing down).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Footprint {
    /// (∂u/∂x, ∂v/∂x).
    pub duvdx: Vec2,
    /// (∂u/∂y, ∂v/∂y).
    pub duvdy: Vec2,
}

impl Footprint {
    /// The footprint after the linear map `m` (a texture transform's linear part).
    pub fn transformed(self, m: crate::math::Mat2) -> Self {
        Self { duvdx: m * self.duvdx, duvdy: m * self.duvdy }
    }

    /// The notes' λ = log₂ m for a texture of `w × h` texels (−∞ for a zero footprint), as
    /// ½ log₂ m² (no square roots) with a polynomial log₂ (error below 10⁻⁷; exact for
    /// powers of two).
    pub fn lod(self, w: u32, h: u32) -> f32 {
        let scale = Vec2::new(w as f32, h as f32);
        lod_of_squared((self.duvdx * scale).length_squared().max((self.duvdy * scale).length_squared()))
    }
}

/// λ = ½ log₂ m² for the squared footprint length m² in texels ([`Footprint::lod`]).
#[inline(always)]
pub(super) fn lod_of_squared(m2: f32) -> f32 {
    if !m2.is_finite() {
        0.0
    } else if m2.is_normal() {
        0.5 * crate::math::approx::log2_approx(m2)
    } else {
        0.5 * m2.log2()
    }
}

/// How one texture wraps, and the texel sources its filters read.
pub struct Source<'a> {
    /// Level 0.
    pub base: &'a Texels,
    /// Wrap modes along u and v.
    pub wrap: (WrapMode, WrapMode),
    /// The pyramid, when built.
    pub mips: Option<&'a MipChain>,
    /// The summed-area table, when built.
    pub sat: Option<&'a SummedAreaTable>,
}

/// The texel containing (u, v) in `t`.
#[inline]
pub fn nearest(t: &Texels, wrap_uv: (WrapMode, WrapMode), uv: Vec2) -> Vec4 {
    let s = sane(uv.x * t.width() as f32).floor() as i64;
    let r = sane((1.0 - uv.y) * t.height() as f32).floor() as i64;
    t.fetch(wrap(wrap_uv.0, s, t.width()), wrap(wrap_uv.1, r, t.height()))
}

/// The bilinear interpolation (the notes' α, β formula) at (u, v) in `t`.
#[inline]
pub fn bilinear(t: &Texels, wrap_uv: (WrapMode, WrapMode), uv: Vec2) -> Vec4 {
    let (w, h) = (t.width(), t.height());
    let x = sane(uv.x * w as f32 - 0.5);
    let y = sane((1.0 - uv.y) * h as f32 - 0.5);
    let (x0, y0) = (x.floor(), y.floor());
    let (alpha, beta) = (x - x0, y - y0);
    let (x0, y0) = (x0 as i64, y0 as i64);
    let (xa, xb) = wrap_pair(wrap_uv.0, x0, w);
    let (ya, yb) = wrap_pair(wrap_uv.1, y0, h);
    let [c0, c1, c2, c3] = t.fetch_n([(xa, ya), (xb, ya), (xa, yb), (xb, yb)]);
    (c0 * (1.0 - alpha) + c1 * alpha) * (1.0 - beta) + (c2 * (1.0 - alpha) + c3 * alpha) * beta
}

/// Bilinear in the two levels around λ, blended (λ clamped to the pyramid).
#[inline]
fn trilinear(mips: &MipChain, wrap_uv: (WrapMode, WrapMode), uv: Vec2, lambda: f32) -> Vec4 {
    let levels = mips.levels();
    let top = (levels.len() - 1) as f32;
    let l = if lambda.is_nan() { 0.0 } else { lambda.clamp(0.0, top) };
    let l0 = l.floor();
    let f = l - l0;
    let a = bilinear(&levels[l0 as usize], wrap_uv, uv);
    if f == 0.0 {
        return a;
    }
    a * (1.0 - f) + bilinear(&levels[l0 as usize + 1], wrap_uv, uv) * f
}

impl Source<'_> {
    /// The filtered value at `uv` for footprint `fp` with `filter` (not `Auto`). A filter
    /// whose structure is not built falls back to bilinear.
    pub fn sample(&self, uv: Vec2, fp: Footprint, filter: TextureFilter) -> Vec4 {
        let base = self.base;
        match (filter, self.mips, self.sat) {
            (TextureFilter::Nearest, _, _) => nearest(base, self.wrap, uv),
            (TextureFilter::Mip, Some(m), _) => {
                let lambda = fp.lod(base.width(), base.height());
                let top = m.levels().len() - 1;
                let level = if lambda > 0.0 { (lambda.floor() as usize).min(top) } else { 0 };
                bilinear(&m.levels()[level], self.wrap, uv)
            }
            (TextureFilter::Trilinear, Some(m), _) => trilinear(m, self.wrap, uv, fp.lod(base.width(), base.height())),
            (TextureFilter::Anisotropic, Some(m), _) => self.anisotropic(m, uv, fp),
            (TextureFilter::Sat, _, Some(sat)) => self.box_average(sat, uv, fp),
            _ => bilinear(base, self.wrap, uv),
        }
    }

    fn anisotropic(&self, m: &MipChain, uv: Vec2, fp: Footprint) -> Vec4 {
        let scale = Vec2::new(self.base.width() as f32, self.base.height() as f32);
        let (lx, ly) = ((fp.duvdx * scale).length(), (fp.duvdy * scale).length());
        let (major, p_max, p_min) = if lx >= ly { (fp.duvdx, lx, ly) } else { (fp.duvdy, ly, lx) };
        if !(p_max.is_finite() && p_max > 0.0) {
            return trilinear(m, self.wrap, uv, 0.0);
        }
        let ratio = if p_min > 0.0 { (p_max / p_min).ceil() } else { MAX_ANISOTROPY as f32 };
        let n = ratio.clamp(1.0, MAX_ANISOTROPY as f32) as u32;
        let lambda = (p_max / n as f32).log2();
        let mut sum = Vec4::ZERO;
        for i in 0..n {
            let k = (i as f32 + 0.5) / n as f32 - 0.5;
            sum += trilinear(m, self.wrap, uv + major * k, lambda);
        }
        sum / n as f32
    }

    fn box_average(&self, sat: &SummedAreaTable, uv: Vec2, fp: Footprint) -> Vec4 {
        let (w, h) = (self.base.width() as f32, self.base.height() as f32);
        let hx = 0.5 * (fp.duvdx.x * w).abs().max((fp.duvdy.x * w).abs());
        let hy = 0.5 * (fp.duvdx.y * h).abs().max((fp.duvdy.y * h).abs());
        if !(hx > 0.5 || hy > 0.5) || !hx.is_finite() || !hy.is_finite() {
            return bilinear(self.base, self.wrap, uv);
        }
        let (s, t) = (sane(uv.x * w), sane((1.0 - uv.y) * h));
        let span = |c: f32, half: f32| {
            let a = (c - half).round() as i64;
            let b = ((c + half).round() as i64).max(a + 1);
            (a, b)
        };
        let ((x0, x1), (y0, y1)) = (span(s, hx), span(t, hy));
        sat.average(x0, y0, x1, y1, self.wrap)
    }
}

#[cfg(test)]
mod tests {
    use super::super::texels::TexelData;
    use super::*;
    use std::sync::Arc;

    const REPEAT: (WrapMode, WrapMode) = (WrapMode::Repeat, WrapMode::Repeat);

    fn gradient(w: u32, h: u32) -> Texels {
        let v: Vec<Vec4> = (0..h).flat_map(|y| (0..w).map(move |x| Vec4::new(x as f32, y as f32, 0.0, 1.0))).collect();
        Texels::from_linear(w, h, &v).unwrap()
    }

    #[test]
    fn nearest_and_bilinear_follow_the_notes() {
        let t = gradient(4, 4);
        // Texel (1, 2) covers u ∈ [0.25, 0.5), t ∈ [2, 3) i.e. v ∈ (0.25, 0.5].
        assert_eq!(nearest(&t, REPEAT, Vec2::new(0.3, 0.3)).truncate().truncate(), Vec2::new(1.0, 2.0));
        // At a texel centre bilinear is that texel; halfway between two it is their mean.
        let centre = Vec2::new(1.5 / 4.0, 1.0 - 2.5 / 4.0);
        assert!((bilinear(&t, REPEAT, centre) - t.fetch(1, 2)).length() < 1e-6);
        let between = Vec2::new(2.0 / 4.0, 1.0 - 2.5 / 4.0);
        assert!((bilinear(&t, REPEAT, between).x - 1.5).abs() < 1e-6);
        // α = 0.25: c = 0.75 c₀ + 0.25 c₁.
        let quarter = Vec2::new(1.75 / 4.0, 1.0 - 1.5 / 4.0);
        assert!((bilinear(&t, REPEAT, quarter).x - 1.25).abs() < 1e-6);
        // Repeat wraps the taps across the edge: between texel 3 and texel 0.
        assert!((bilinear(&t, REPEAT, Vec2::new(1.0, 1.0 - 0.5 / 4.0)).x - 1.5).abs() < 1e-6);
        let clamp = (WrapMode::Clamp, WrapMode::Clamp);
        assert!((bilinear(&t, clamp, Vec2::new(1.0, 1.0 - 0.5 / 4.0)).x - 3.0).abs() < 1e-6);
        // Non-finite coordinates read a texel, not garbage.
        assert!(bilinear(&t, REPEAT, Vec2::new(f32::NAN, f32::INFINITY)).is_finite());
    }

    #[test]
    fn a_constant_texture_filters_to_the_constant_under_every_filter() {
        let c = [51u8, 102, 153, 204];
        let t = Arc::new(Texels::new(37, 20, true, TexelData::Rgba8(vec![c; 740])).unwrap());
        let want = t.fetch(0, 0);
        let (mips, sat) = (MipChain::build(t.clone()), SummedAreaTable::build(&t));
        let src = Source { base: &t, wrap: REPEAT, mips: Some(&mips), sat: Some(&sat) };
        for filter in TextureFilter::ALL.iter().copied().filter(|f| *f != TextureFilter::Auto) {
            for (uv, d) in [(0.3, 0.001), (0.9, 0.05), (-3.2, 0.4), (0.5, 3.0), (0.1, 0.0)] {
                let fp = Footprint { duvdx: Vec2::new(d, d * 0.2), duvdy: Vec2::new(-d * 0.1, d * 3.0) };
                let got = src.sample(Vec2::new(uv, uv * 0.7), fp, filter);
                // 8-bit re-encoding of the MIP levels may move a value by half a code.
                assert!((got - want).abs().max_element() < 3e-3, "{filter}: {got} vs {want}");
            }
        }
    }

    #[test]
    fn lod_is_log2_of_the_longer_derivative_in_texels() {
        let fp = Footprint { duvdx: Vec2::new(4.0 / 256.0, 0.0), duvdy: Vec2::new(0.0, 1.0 / 256.0) };
        assert!((fp.lod(256, 256) - 2.0).abs() < 1e-6);
        assert_eq!(Footprint::default().lod(64, 64), f32::NEG_INFINITY);
    }
}
