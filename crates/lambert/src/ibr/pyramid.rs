//! Gaussian and Laplacian pyramids (Burt and Adelson), for multi-band blending.
//!
//! G₀ is the image; G_{k+1} = REDUCE(G_k): the separable binomial blur
//! [1 4 6 4 1]/16, then every second texel, ⌈w/2⌉ × ⌈h/2⌉. The Laplacian level
//! L_k = G_k − EXPAND(G_{k+1}) for k < n − 1, the last level is G_{n−1}, where EXPAND is the
//! bilinear interpolation of the coarser level at the finer level's texel centres. Since
//! [`collapse`] adds back the same EXPAND, G₀ = L₀ + EXPAND(L₁ + EXPAND(…)) exactly (to
//! rounding), whatever the filters. Columns wrap for a panorama that goes all the way
//! round; rows clamp.

use super::unrolled::bilinear;
use crate::image::Image;
use crate::math::Vec3;
use crate::texture::wrap::{wrap, WrapMode};

/// The binomial kernel of REDUCE.
const BINOMIAL: [f32; 5] = [1.0 / 16.0, 4.0 / 16.0, 6.0 / 16.0, 4.0 / 16.0, 1.0 / 16.0];

/// How many levels an image of `width` × `height` can have, at most `wanted`, keeping the
/// coarsest at least 2 texels on its shorter side.
pub fn levels_for(width: u32, height: u32, wanted: u32) -> u32 {
    let mut n = 1;
    let mut s = width.min(height);
    while n < wanted && s >= 4 {
        s = s.div_ceil(2);
        n += 1;
    }
    n
}

/// REDUCE: blur, then every second texel.
pub fn reduce(im: &Image<Vec3>, wrap_x: WrapMode) -> Image<Vec3> {
    let (w, h) = (im.width(), im.height());
    let (cw, ch) = (w.div_ceil(2), h.div_ceil(2));
    // Horizontal pass at the kept columns, then vertical at the kept rows.
    let mut rows = Image::new(cw, h, Vec3::ZERO);
    for y in 0..h {
        for x in 0..cw {
            let mut s = Vec3::ZERO;
            for (k, b) in BINOMIAL.iter().enumerate() {
                s += *im.get(wrap(wrap_x, 2 * x as i64 + k as i64 - 2, w), y) * *b;
            }
            *rows.get_mut(x, y) = s;
        }
    }
    let mut out = Image::new(cw, ch, Vec3::ZERO);
    for y in 0..ch {
        for x in 0..cw {
            let mut s = Vec3::ZERO;
            for (k, b) in BINOMIAL.iter().enumerate() {
                s += *rows.get(x, wrap(WrapMode::Clamp, 2 * y as i64 + k as i64 - 2, h)) * *b;
            }
            *out.get_mut(x, y) = s;
        }
    }
    out
}

/// EXPAND: `coarse` bilinearly interpolated at the centres of a `width` × `height` image.
pub fn expand(coarse: &Image<Vec3>, width: u32, height: u32, wrap_x: WrapMode) -> Image<Vec3> {
    let (sx, sy) = (coarse.width() as f32 / width as f32, coarse.height() as f32 / height as f32);
    let mut out = Image::new(width, height, Vec3::ZERO);
    for y in 0..height {
        for x in 0..width {
            *out.get_mut(x, y) = bilinear(coarse, (x as f32 + 0.5) * sx, (y as f32 + 0.5) * sy, wrap_x);
        }
    }
    out
}

/// The Gaussian pyramid G₀ … G_{levels−1}.
pub fn gaussian(im: &Image<Vec3>, levels: u32, wrap_x: WrapMode) -> Vec<Image<Vec3>> {
    let mut out = vec![im.clone()];
    for _ in 1..levels {
        let next = reduce(out.last().expect("at least G0"), wrap_x);
        out.push(next);
    }
    out
}

/// The Laplacian pyramid L₀ … L_{levels−1} (the last level the coarsest Gaussian).
pub fn laplacian(im: &Image<Vec3>, levels: u32, wrap_x: WrapMode) -> Vec<Image<Vec3>> {
    let g = gaussian(im, levels, wrap_x);
    let mut out = Vec::with_capacity(g.len());
    for k in 0..g.len() {
        if k + 1 == g.len() {
            out.push(g[k].clone());
        } else {
            let up = expand(&g[k + 1], g[k].width(), g[k].height(), wrap_x);
            let mut l = g[k].clone();
            l.pixels_mut().iter_mut().zip(up.pixels()).for_each(|(a, b)| *a -= *b);
            out.push(l);
        }
    }
    out
}

/// The image whose Laplacian pyramid is `pyramid`.
pub fn collapse(pyramid: &[Image<Vec3>], wrap_x: WrapMode) -> Image<Vec3> {
    let mut acc = pyramid.last().expect("a pyramid has a level").clone();
    for level in pyramid.iter().rev().skip(1) {
        let mut up = expand(&acc, level.width(), level.height(), wrap_x);
        up.pixels_mut().iter_mut().zip(level.pixels()).for_each(|(a, b)| *a += *b);
        acc = up;
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn collapse_inverts_laplacian() {
        let mut im = Image::new(37, 20, Vec3::ZERO);
        for y in 0..20 {
            for x in 0..37 {
                *im.get_mut(x, y) = Vec3::new((x * 7 % 11) as f32, (y * 3 % 5) as f32, ((x + y) % 2) as f32);
            }
        }
        for wrap_x in [WrapMode::Repeat, WrapMode::Clamp] {
            let levels = levels_for(37, 20, 6);
            assert_eq!(levels, 4, "20 → 10 → 5 → 3");
            let back = collapse(&laplacian(&im, levels, wrap_x), wrap_x);
            for (a, b) in back.pixels().iter().zip(im.pixels()) {
                assert!((*a - *b).abs().max_element() < 1e-4);
            }
        }
    }

    #[test]
    fn reduce_keeps_a_constant_and_the_mean() {
        let im = Image::new(16, 8, Vec3::splat(0.25));
        let r = reduce(&im, WrapMode::Repeat);
        assert_eq!((r.width(), r.height()), (8, 4));
        assert!(r.pixels().iter().all(|p| (*p - Vec3::splat(0.25)).abs().max_element() < 1e-6));
    }
}
