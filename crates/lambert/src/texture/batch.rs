//! Eight filtered lookups at once, for the rasterizer's batches of eight fragments
//! (`crate::raster`'s fragment stage, as llvmpipe samples textures for eight fragments per
//! instruction stream).
//!
//! The level selection (λ from the footprint), the texel coordinates, the bilinear weights
//! and the blends run on eight lanes; the texel reads themselves are one lane at a time
//! (each lane's four taps from its own level, decoded through the same tables as
//! [`Texels::fetch_n`]). Every lane computes the operations of the scalar filters of
//! [`super::filter`] in their order, so a lane's value is bit-identical to
//! [`Source::sample`]'s (tested below on every filter): batching never changes an image.
//! The summed-area and anisotropic filters run lane by lane through the scalar code.

use super::filter::{lod_of_squared, nearest, Footprint, Source, TextureFilter};
use super::mip::MipChain;
use super::texels::Texels;
use super::wrap::{sane, wrap_pair, WrapMode};
use crate::math::lanes::{V2x8, F8, LANES, M8};
use crate::math::{Affine2, Vec4};

/// The footprints of eight lanes ([`Footprint`] per lane).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Footprint8 {
    /// (∂u/∂x, ∂v/∂x) per lane.
    pub duvdx: V2x8,
    /// (∂u/∂y, ∂v/∂y) per lane.
    pub duvdy: V2x8,
}

/// Eight RGBA values, one plane per channel.
pub type Rgba8 = [F8; 4];

impl Footprint8 {
    /// Lane `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> Footprint {
        Footprint { duvdx: self.duvdx.get(i), duvdy: self.duvdy.get(i) }
    }

    /// Sets lane `i`.
    #[inline(always)]
    pub fn set(&mut self, i: usize, f: Footprint) {
        self.duvdx.set(i, f.duvdx);
        self.duvdy.set(i, f.duvdy);
    }

    /// Per lane: `a` where set in `m`, else `b`.
    #[inline(always)]
    pub fn select(m: M8, a: Self, b: Self) -> Self {
        Self { duvdx: V2x8::select(m, a.duvdx, b.duvdx), duvdy: V2x8::select(m, a.duvdy, b.duvdy) }
    }

    /// [`Footprint::lod`] per lane, for a texture of `w × h` texels.
    #[inline(always)]
    fn lod(&self, w: u32, h: u32) -> F8 {
        let (w, h) = (w as f32, h as f32);
        let len2 = |d: &V2x8| {
            let (x, y) = (d.x * w, d.y * h);
            x * x + y * y
        };
        len2(&self.duvdx).zip(len2(&self.duvdy), f32::max).map(lod_of_squared)
    }
}

/// (u, v) and footprints of eight lanes after a texture transform `t` (glam's
/// `transform_point2` and `Mat2 * Vec2`, lane by lane).
#[inline(always)]
pub fn transformed(t: &Affine2, uv: &V2x8, fp: &Footprint8) -> (V2x8, Footprint8) {
    let m = t.matrix2;
    let lin = |v: &V2x8| V2x8 { x: v.x * m.x_axis.x + v.y * m.y_axis.x, y: v.x * m.x_axis.y + v.y * m.y_axis.y };
    let p = lin(uv);
    let p = V2x8 { x: p.x + t.translation.x, y: p.y + t.translation.y };
    (p, Footprint8 { duvdx: lin(&fp.duvdx), duvdy: lin(&fp.duvdy) })
}

/// [`super::filter::bilinear`] in each lane's texels `t[k]` at its (u, v).
#[inline]
fn bilinear8(t: &[&Texels; LANES], wrap: (WrapMode, WrapMode), uv: &V2x8) -> Rgba8 {
    let w = F8(std::array::from_fn(|k| t[k].width() as f32));
    let h = F8(std::array::from_fn(|k| t[k].height() as f32));
    let x = (uv.x * w - 0.5).map(sane);
    let y = ((F8::splat(1.0) - uv.y) * h - 0.5).map(sane);
    let (x0, y0) = (x.floor(), y.floor());
    let (alpha, beta) = (x - x0, y - y0);
    // taps[tap][channel], lane by lane.
    let mut taps = [[F8::ZERO; 4]; 4];
    for (k, t) in t.iter().enumerate() {
        let (xa, xb) = wrap_pair(wrap.0, x0.0[k] as i64, t.width());
        let (ya, yb) = wrap_pair(wrap.1, y0.0[k] as i64, t.height());
        let c = t.fetch_n([(xa, ya), (xb, ya), (xa, yb), (xb, yb)]);
        for (tap, c) in taps.iter_mut().zip(c) {
            for (ch, v) in c.to_array().into_iter().enumerate() {
                tap[ch].0[k] = v;
            }
        }
    }
    let (ia, ib) = (F8::splat(1.0) - alpha, F8::splat(1.0) - beta);
    std::array::from_fn(|ch| {
        let [c0, c1, c2, c3] = [taps[0][ch], taps[1][ch], taps[2][ch], taps[3][ch]];
        (c0 * ia + c1 * alpha) * ib + (c2 * ia + c3 * alpha) * beta
    })
}

/// The trilinear filter (`filter::trilinear`) per lane at λ `lambda`.
#[inline]
fn trilinear8(mips: &MipChain, wrap: (WrapMode, WrapMode), uv: &V2x8, lambda: F8) -> Rgba8 {
    let levels = mips.levels();
    let last = levels.len() - 1;
    let top = last as f32;
    let l = lambda.map(|l| if l.is_nan() { 0.0 } else { l.clamp(0.0, top) });
    let l0 = l.floor();
    let f = l - l0;
    let a = bilinear8(&std::array::from_fn(|k| &*levels[l0.0[k] as usize]), wrap, uv);
    let blend = f.ne(F8::ZERO);
    if !blend.any() {
        return a;
    }
    let b = bilinear8(&std::array::from_fn(|k| &*levels[(l0.0[k] as usize + 1).min(last)]), wrap, uv);
    let keep = F8::splat(1.0) - f;
    std::array::from_fn(|ch| blend.select(a[ch] * keep + b[ch] * f, a[ch]))
}

/// Per lane, a value of each lane from a scalar function of it.
#[inline(always)]
fn lane_by_lane(f: impl Fn(usize) -> Vec4) -> Rgba8 {
    let mut out = [F8::ZERO; 4];
    for k in 0..LANES {
        for (ch, v) in f(k).to_array().into_iter().enumerate() {
            out[ch].0[k] = v;
        }
    }
    out
}

impl Source<'_> {
    /// [`Source::sample`] for eight lanes at once, bit for bit.
    pub fn sample8(&self, uv: &V2x8, fp: &Footprint8, filter: TextureFilter) -> Rgba8 {
        let base = self.base;
        let bases = [base; LANES];
        match (filter, self.mips, self.sat) {
            (TextureFilter::Nearest, _, _) => lane_by_lane(|k| nearest(base, self.wrap, uv.get(k))),
            (TextureFilter::Mip, Some(m), _) => {
                let lambda = fp.lod(base.width(), base.height());
                let top = m.levels().len() - 1;
                let t = std::array::from_fn(|k| {
                    let l = lambda.0[k];
                    &*m.levels()[if l > 0.0 { (l.floor() as usize).min(top) } else { 0 }]
                });
                bilinear8(&t, self.wrap, uv)
            }
            (TextureFilter::Trilinear, Some(m), _) => trilinear8(m, self.wrap, uv, fp.lod(base.width(), base.height())),
            (TextureFilter::Anisotropic, Some(_), _) | (TextureFilter::Sat, _, Some(_)) => {
                lane_by_lane(|k| self.sample(uv.get(k), fp.get(k), filter))
            }
            _ => bilinear8(&bases, self.wrap, uv),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::sat::SummedAreaTable;
    use super::super::texels::TexelData;
    use super::*;
    use crate::math::Vec2;
    use std::sync::Arc;

    #[test]
    fn eight_lanes_filter_to_the_scalar_filters_bits() {
        // A 61 × 32 sRGB texture (non-power-of-two and power-of-two axes), every filter and
        // wrap mode, footprints from magnification to beyond the coarsest level.
        let codes: Vec<[u8; 4]> =
            (0..61 * 32).map(|i| [(i * 7) as u8, (i * 13) as u8, (i / 7) as u8, (i * 3) as u8]).collect();
        let t = Arc::new(Texels::new(61, 32, true, TexelData::Rgba8(codes)).unwrap());
        let (mips, sat) = (MipChain::build(t.clone()), SummedAreaTable::build(&t));
        let modes = [WrapMode::Repeat, WrapMode::Clamp, WrapMode::Mirror];
        let mut seed = 12345u32;
        let mut rnd = move || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 8) as f32 / (1 << 24) as f32
        };
        for filter in TextureFilter::ALL.iter().copied().filter(|f| *f != TextureFilter::Auto) {
            for (i, wrap) in modes.iter().flat_map(|a| modes.iter().map(move |b| (*a, *b))).enumerate() {
                let src = Source { base: &t, wrap, mips: Some(&mips), sat: Some(&sat) };
                for round in 0..20 {
                    let (mut uv, mut fp) = (V2x8::ZERO, Footprint8::default());
                    for k in 0..LANES {
                        let scale = 10f32.powf(-3.0 + 3.5 * rnd());
                        uv.set(k, Vec2::new(rnd() * 3.0 - 1.0, rnd() * 3.0 - 1.0));
                        let d = Footprint {
                            duvdx: Vec2::new(rnd() - 0.5, rnd() - 0.5) * scale,
                            duvdy: Vec2::new(rnd() - 0.5, rnd() - 0.5) * scale,
                        };
                        fp.set(k, if (round + k + i) % 9 == 0 { Footprint::default() } else { d });
                    }
                    let got = src.sample8(&uv, &fp, filter);
                    for k in 0..LANES {
                        let want = src.sample(uv.get(k), fp.get(k), filter).to_array();
                        let lane = [got[0].0[k], got[1].0[k], got[2].0[k], got[3].0[k]];
                        assert_eq!(lane.map(f32::to_bits), want.map(f32::to_bits), "{filter} {wrap:?} lane {k}");
                    }
                }
            }
        }
        // A texture transform maps lanes as glam maps one point.
        let tr = Affine2::from_scale_angle_translation(Vec2::new(2.0, 0.5), 0.3, Vec2::new(0.25, -1.0));
        let (mut uv, mut fp) = (V2x8::ZERO, Footprint8::default());
        for k in 0..LANES {
            uv.set(k, Vec2::new(rnd(), rnd()));
            fp.set(k, Footprint { duvdx: Vec2::new(rnd(), rnd()), duvdy: Vec2::new(rnd(), rnd()) });
        }
        let (tuv, tfp) = transformed(&tr, &uv, &fp);
        for k in 0..LANES {
            assert_eq!(tuv.get(k), tr.transform_point2(uv.get(k)));
            assert_eq!(tfp.get(k), fp.get(k).transformed(tr.matrix2));
        }
    }
}
