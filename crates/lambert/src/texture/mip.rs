//! MIP maps (notes: "MIP Mapping"): a pyramid of images pre-filtered and resampled at
//! binary fractions of the original's sampling rate, level 0 being the texture itself.
//!
//! Level k + 1 is max(1, ⌊w_k/2⌋) × max(1, ⌊h_k/2⌋) (OpenGL's sizes, so non-power-of-two
//! textures work). Each of its texels is the area-weighted box average of the level-k
//! texels it covers: with r = w_k / w_{k+1} (2, or between 2 and 3 for odd sizes), texel x
//! averages the source interval [x r, (x + 1) r), partial texels weighted by their overlap.
//! The filter is separable (rows, then columns) and runs on linear values; 8-bit levels are
//! re-encoded to 8 bits (sRGB where the texture is). A power-of-two pyramid stores 1/3 more
//! texels than level 0 (1/4 + 1/16 + … → 1/3), as the notes say; a test checks it.

use super::texels::Texels;
use crate::math::Vec4;
use std::sync::Arc;

/// The levels of a texture, finest first.
#[derive(Clone, Debug)]
pub struct MipChain {
    levels: Vec<Arc<Texels>>,
}

/// The box weights of destination texel `x` over a source of `src` texels resampled to
/// `dst`: (first source texel, weights), weights summing to 1.
fn box_weights(x: u32, src: u32, dst: u32) -> (u32, Vec<f32>) {
    let r = src as f64 / dst as f64;
    let (a, b) = (x as f64 * r, (x + 1) as f64 * r);
    let first = a.floor() as u32;
    let last = (b.ceil() as u32).min(src);
    let w = (first..last).map(|i| (((i + 1) as f64).min(b) - (i as f64).max(a)) / r).map(|w| w as f32).collect();
    (first, w)
}

/// One level down from `src` (linear texels of `w × h`): its size and linear texels.
fn reduce(src: &[Vec4], w: u32, h: u32) -> (u32, u32, Vec<Vec4>) {
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let cols: Vec<(u32, Vec<f32>)> = (0..nw).map(|x| box_weights(x, w, nw)).collect();
    let mut rows_done = vec![Vec4::ZERO; nw as usize * h as usize];
    for y in 0..h as usize {
        let row = &src[y * w as usize..(y + 1) * w as usize];
        for (x, (first, ws)) in cols.iter().enumerate() {
            rows_done[y * nw as usize + x] =
                ws.iter().enumerate().map(|(k, &wt)| row[*first as usize + k] * wt).fold(Vec4::ZERO, |a, b| a + b);
        }
    }
    let mut out = vec![Vec4::ZERO; nw as usize * nh as usize];
    for y in 0..nh {
        let (first, ws) = box_weights(y, h, nh);
        for x in 0..nw as usize {
            out[y as usize * nw as usize + x] = ws
                .iter()
                .enumerate()
                .map(|(k, &wt)| rows_done[(first as usize + k) * nw as usize + x] * wt)
                .fold(Vec4::ZERO, |a, b| a + b);
        }
    }
    (nw, nh, out)
}

impl MipChain {
    /// The full pyramid of `base`, down to 1 × 1.
    pub fn build(base: Arc<Texels>) -> Self {
        let mut levels = vec![base.clone()];
        let (mut w, mut h) = (base.width(), base.height());
        let mut linear = base.to_linear();
        while w > 1 || h > 1 {
            let (nw, nh, next) = reduce(&linear, w, h);
            levels.push(Arc::new(base.encoded_like(nw, nh, &next)));
            // Continue from the stored (re-encoded) level, as a GPU's generated chain does,
            // so each level is exactly the box filter of the one above it as stored.
            linear = levels.last().map(|l| l.to_linear()).unwrap_or(next);
            (w, h) = (nw, nh);
        }
        Self { levels }
    }

    /// The levels, level 0 (the texture itself) first.
    pub fn levels(&self) -> &[Arc<Texels>] {
        &self.levels
    }

    /// Bytes of texel storage of the levels below level 0 (level 0 is the texture's own).
    pub fn extra_bytes(&self) -> usize {
        self.levels[1..].iter().map(|l| l.memory_bytes()).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::super::texels::TexelData;
    use super::*;

    #[test]
    fn pyramids_halve_down_to_one_texel_with_a_third_more_storage() {
        let t = Arc::new(Texels::new(256, 256, false, TexelData::L8(vec![7; 65536])).unwrap());
        let m = MipChain::build(t.clone());
        assert_eq!(m.levels().len(), 9);
        assert!(Arc::ptr_eq(&m.levels()[0], &t), "level 0 is the texture itself");
        let texels: usize = m.levels().iter().map(|l| (l.width() * l.height()) as usize).sum();
        // 1 + 1/4 + … + 1/4⁸ = 4/3 − 1/(3·4⁸).
        assert_eq!(texels, 65536 + 21845);
        assert!((m.extra_bytes() as f64 / t.memory_bytes() as f64 - 1.0 / 3.0).abs() < 1e-4);
        assert!(m.levels().iter().all(|l| l.fetch(0, 0).x == 7.0 / 255.0), "a constant stays constant");
    }

    #[test]
    fn odd_sizes_average_by_area() {
        // 5 × 1 → 2 × 1: each output texel covers 2.5 source texels.
        let src: Vec<Vec4> = [0.0, 1.0, 2.0, 3.0, 4.0].iter().map(|&v| Vec4::splat(v)).collect();
        let t = Arc::new(Texels::from_linear(5, 1, &src).unwrap());
        let m = MipChain::build(t);
        let l1 = &m.levels()[1];
        assert_eq!((l1.width(), l1.height()), (2, 1));
        assert!((l1.fetch(0, 0).x - (0.0 + 1.0 + 0.5 * 2.0) / 2.5).abs() < 1e-6);
        assert!((l1.fetch(1, 0).x - (0.5 * 2.0 + 3.0 + 4.0) / 2.5).abs() < 1e-6);
        // The mean is kept at every level (box filters preserve it).
        for l in m.levels() {
            let mean: f32 = l.to_linear().iter().map(|v| v.x).sum::<f32>() / l.width() as f32;
            assert!((mean - 2.0).abs() < 1e-5, "{mean}");
        }
        let sizes: Vec<(u32, u32)> =
            MipChain::build(Arc::new(Texels::from_linear(3, 7, &vec![Vec4::ONE; 21]).unwrap()))
                .levels()
                .iter()
                .map(|l| (l.width(), l.height()))
                .collect();
        assert_eq!(sizes, [(3, 7), (1, 3), (1, 1)]);
    }
}
