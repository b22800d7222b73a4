//! Summed-area tables (notes: "Perform anisotropic filtering … 2D array same size as
//! texture: each entry stores sum of all texel colors above and to the left"): the average
//! over any axis-aligned rectangle of texels in four lookups,
//! (T(x₁, y₁) − T(x₀, y₁) − T(x₁, y₀) + T(x₀, y₀)) / ((x₁ − x₀)(y₁ − y₀)).
//!
//! Precision: the sums are integers. Each texel's linear value is stored in fixed point
//! (8-bit linear textures by their codes, so exactly; sRGB textures with 20 fractional bits of
//! their decoded value; float textures with as many bits as the table's range leaves), and
//! the table adds them in `u64` with wrapping arithmetic. A rectangle's sum is a difference
//! of table entries, which modular arithmetic gives exactly as long as the true sum fits,
//! so a 4096² texture loses nothing however far from the origin the rectangle lies (a float
//! table would lose the low bits of small rectangles there).
//!
//! Wrap modes are exact too: the sum over [0, x) of the infinitely wrapped texture is a
//! short combination of table entries ([`prefix_terms`]): for repeat, q·T(W) + T(r) with
//! x = qW + r; for mirrored repeat the mirrored period adds 2T(W) − T(2W − r); for clamp
//! the edge texel repeats. Rectangles of any size, anywhere, average what the wrapped
//! texture holds there.

use super::texels::{TexelData, Texels};
use super::wrap::WrapMode;
use crate::math::Vec4;

/// A summed-area table of one texture.
#[derive(Clone, Debug)]
pub struct SummedAreaTable {
    width: u32,
    height: u32,
    /// Channels stored (1 for grey, 4 otherwise).
    channels: usize,
    /// The fixed-point scale: stored value = round(linear × scale).
    scale: f64,
    /// (width + 1) × (height + 1) entries of `channels` sums; row 0 and column 0 are 0.
    sums: Vec<u64>,
}

/// Terms (coefficient, table index) whose combination Σ c·T(i) is the sum over indices
/// [0, x) of the wrapped texture along one axis of `n` texels (negative x counts backwards,
/// negatively, so differences of two prefixes are interval sums).
pub fn prefix_terms(mode: WrapMode, x: i64, n: u32) -> [(i64, u32); 2] {
    let n64 = n as i64;
    match mode {
        WrapMode::Repeat => {
            let (q, r) = (x.div_euclid(n64), x.rem_euclid(n64));
            [(q, n), (1, r as u32)]
        }
        WrapMode::Mirror => {
            let (q, r) = (x.div_euclid(2 * n64), x.rem_euclid(2 * n64));
            if r <= n64 {
                [(2 * q, n), (1, r as u32)]
            } else {
                [(2 * q + 2, n), (-1, (2 * n64 - r) as u32)]
            }
        }
        WrapMode::Clamp => {
            if x < 0 {
                // Texel 0 repeated −x times, counted negatively: x·T(1).
                [(x, 1), (0, 0)]
            } else if x <= n64 {
                [(1, x as u32), (0, 0)]
            } else {
                // All of it, plus the last texel (T(n) − T(n − 1)) x − n more times.
                let extra = x - n64;
                [(1 + extra, n), (-extra, n - 1)]
            }
        }
    }
}

impl SummedAreaTable {
    /// The table of `texels`.
    pub fn build(texels: &Texels) -> Self {
        let (w, h) = (texels.width(), texels.height());
        let grey = matches!(texels.data(), TexelData::L8(_));
        let channels = if grey { 1 } else { 4 };
        let scale = match texels.data() {
            TexelData::Rgb32F(_) | TexelData::Rgba32F(_) => {
                let max =
                    texels.to_linear().iter().map(|t| t.max_element()).filter(|v| v.is_finite()).fold(1.0f32, f32::max);
                // Leave the sum of every texel (×2 for safety) within 2⁶³.
                let room = (2f64.powi(62)) / (max as f64 * w as f64 * h as f64);
                2f64.powi(room.log2().floor().clamp(-30.0, 40.0) as i32)
            }
            _ if texels.is_srgb() => (1u64 << 20) as f64,
            _ => 255.0,
        };
        let stride = (w as usize + 1) * channels;
        let mut sums = vec![0u64; stride * (h as usize + 1)];
        let fixed = |v: f32| if v.is_finite() && v > 0.0 { (v as f64 * scale).round() as u64 } else { 0 };
        for y in 0..h as usize {
            let mut row = [0u64; 4];
            for x in 0..w as usize {
                let t = texels.fetch(x as u32, y as u32);
                for (c, r) in row.iter_mut().enumerate().take(channels) {
                    *r = r.wrapping_add(fixed(t[c]));
                    let above = sums[y * stride + (x + 1) * channels + c];
                    sums[(y + 1) * stride + (x + 1) * channels + c] = above.wrapping_add(*r);
                }
            }
        }
        Self { width: w, height: h, channels, scale, sums }
    }

    #[inline]
    fn at(&self, x: u32, y: u32, c: usize) -> u64 {
        self.sums[(y as usize * (self.width as usize + 1) + x as usize) * self.channels + c]
    }

    /// The sum over [0, x) × [0, y) of the texture wrapped by `wrap` = (u, v), modulo 2⁶⁴.
    fn prefix(&self, x: i64, y: i64, wrap: (WrapMode, WrapMode), c: usize) -> u64 {
        let mut s = 0u64;
        for (cx, ix) in prefix_terms(wrap.0, x, self.width) {
            for (cy, iy) in prefix_terms(wrap.1, y, self.height) {
                if cx != 0 && cy != 0 {
                    s = s.wrapping_add((cx.wrapping_mul(cy) as u64).wrapping_mul(self.at(ix, iy, c)));
                }
            }
        }
        s
    }

    /// The average linear value over the texel rectangle [x0, x1) × [y0, y1) (x0 < x1,
    /// y0 < y1; row 0 at the top) of the wrapped texture.
    pub fn average(&self, x0: i64, y0: i64, x1: i64, y1: i64, wrap: (WrapMode, WrapMode)) -> Vec4 {
        debug_assert!(x0 < x1 && y0 < y1);
        let area = ((x1 - x0) as f64) * ((y1 - y0) as f64);
        let mut out = [0.0f32; 4];
        let (w, h) = (self.width as i64, self.height as i64);
        if x0 >= 0 && y0 >= 0 && x1 <= w && y1 <= h {
            // Inside the texture (the common case): the notes' four lookups, every channel of
            // a corner at once. (The wrapped prefixes give the same integers here.)
            let corner = |x: i64, y: i64| (y as usize * (self.width as usize + 1) + x as usize) * self.channels;
            let (a, b, c, d) = (corner(x1, y1), corner(x0, y1), corner(x1, y0), corner(x0, y0));
            let inv = 1.0 / (self.scale * area);
            for (k, o) in out.iter_mut().enumerate().take(self.channels) {
                let s = self.sums[a + k]
                    .wrapping_sub(self.sums[b + k])
                    .wrapping_sub(self.sums[c + k])
                    .wrapping_add(self.sums[d + k]);
                *o = (s as f64 * inv) as f32;
            }
        } else {
            for (c, o) in out.iter_mut().enumerate().take(self.channels) {
                let s = self
                    .prefix(x1, y1, wrap, c)
                    .wrapping_sub(self.prefix(x0, y1, wrap, c))
                    .wrapping_sub(self.prefix(x1, y0, wrap, c))
                    .wrapping_add(self.prefix(x0, y0, wrap, c));
                *o = (s as f64 / self.scale / area) as f32;
            }
        }
        if self.channels == 1 {
            Vec4::new(out[0], out[0], out[0], 1.0)
        } else {
            Vec4::from_array(out)
        }
    }

    /// Bytes of table storage.
    pub fn memory_bytes(&self) -> usize {
        self.sums.len() * 8
    }
}

#[cfg(test)]
mod tests {
    use super::super::wrap::wrap;
    use super::*;
    use proptest::prelude::*;

    /// The brute-force average of the wrapped texture over a rectangle, in f64.
    fn brute(t: &Texels, x0: i64, y0: i64, x1: i64, y1: i64, m: (WrapMode, WrapMode)) -> [f64; 4] {
        let mut s = [0.0f64; 4];
        for y in y0..y1 {
            for x in x0..x1 {
                let v = t.fetch(wrap(m.0, x, t.width()), wrap(m.1, y, t.height()));
                for c in 0..4 {
                    s[c] += v[c] as f64;
                }
            }
        }
        s.map(|v| v / ((x1 - x0) * (y1 - y0)) as f64)
    }

    fn modes() -> impl Strategy<Value = WrapMode> {
        prop_oneof![Just(WrapMode::Repeat), Just(WrapMode::Clamp), Just(WrapMode::Mirror)]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        #[test]
        fn averages_equal_brute_force_on_any_rectangle(
            w in 1u32..9, h in 1u32..9, seed in any::<u64>(), srgb in any::<bool>(),
            x0 in -20i64..20, y0 in -20i64..20, dx in 1i64..30, dy in 1i64..30,
            mu in modes(), mv in modes(),
        ) {
            let mut r = crate::sampling::rng::Rng::new(&[seed, 1]);
            let data: Vec<[u8; 4]> = (0..w * h).map(|_| std::array::from_fn(|_| (r.next_u32() >> 24) as u8)).collect();
            let t = Texels::new(w, h, srgb, TexelData::Rgba8(data)).unwrap();
            let sat = SummedAreaTable::build(&t);
            let got = sat.average(x0, y0, x0 + dx, y0 + dy, (mu, mv));
            let want = brute(&t, x0, y0, x0 + dx, y0 + dy, (mu, mv));
            for c in 0..4 {
                // 8-bit linear codes are exact; sRGB values carry 20 fractional bits.
                prop_assert!((got[c] as f64 - want[c]).abs() < 2e-6, "channel {c}: {} vs {}", got[c], want[c]);
            }
        }
    }

    #[test]
    fn a_4096_texture_loses_nothing_far_from_the_origin() {
        // Grey 8-bit noise; rectangles near the bottom-right corner, where the table's
        // entries are ~4·10⁹ and a float table would have lost every texel's contribution.
        let n = 4096u32;
        let mut r = crate::sampling::rng::Rng::new(&[9, 3]);
        let data: Vec<u8> = (0..n * n).map(|_| (r.next_u32() >> 24) as u8).collect();
        let t = Texels::new(n, n, false, TexelData::L8(data)).unwrap();
        let sat = SummedAreaTable::build(&t);
        let m = (WrapMode::Repeat, WrapMode::Repeat);
        for k in 0..64 {
            let (x0, y0) = (4000 + (r.next_u32() % 90) as i64, 4000 + (r.next_u32() % 90) as i64);
            let (dx, dy) = (1 + (r.next_u32() % 6) as i64, 1 + (r.next_u32() % 6) as i64);
            let got = sat.average(x0, y0, x0 + dx, y0 + dy, m).x as f64;
            let want = brute(&t, x0, y0, x0 + dx, y0 + dy, m)[0];
            assert!((got - want).abs() < 1e-7, "rectangle {k}: {got} vs {want}");
        }
        // The whole texture, and the single texel at the far corner.
        let all = brute(&t, 0, 0, n as i64, n as i64, m)[0];
        assert!((sat.average(0, 0, n as i64, n as i64, m).x as f64 - all).abs() < 1e-7);
        let last = t.fetch(n - 1, n - 1).x;
        assert_eq!(sat.average(n as i64 - 1, n as i64 - 1, n as i64, n as i64, m).x, last);
    }
}
