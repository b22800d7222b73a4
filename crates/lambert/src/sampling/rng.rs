//! A small counter-based generator: SplitMix64 to derive a stream from a key, then PCG32
//! (O'Neill 2014, XSH-RR output) for the numbers.

/// Mixes a 64-bit value (SplitMix64's finalizer): a bijection with good avalanche.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A PCG32 generator.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
    inc: u64,
}

impl Rng {
    /// A generator for a key (e.g. seed, pixel x, pixel y, purpose).
    pub fn new(key: &[u64]) -> Self {
        let mut h = 0x2545_F491_4F6C_DD1D;
        for &k in key {
            h = mix64(h ^ k);
        }
        let mut r = Rng { state: 0, inc: (mix64(h ^ 0xDA3E_39CB_94B9_5BDB) << 1) | 1 };
        r.next_u32();
        r.state = r.state.wrapping_add(h);
        r.next_u32();
        r
    }

    /// The next 32 random bits.
    #[inline]
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(self.inc);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }

    /// A uniform float in [0, 1).
    #[inline]
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_key_same_stream_other_key_other_stream() {
        let a: Vec<u32> = (0..8).scan(Rng::new(&[1, 2, 3]), |r, _| Some(r.next_u32())).collect();
        let b: Vec<u32> = (0..8).scan(Rng::new(&[1, 2, 3]), |r, _| Some(r.next_u32())).collect();
        let c: Vec<u32> = (0..8).scan(Rng::new(&[1, 2, 4]), |r, _| Some(r.next_u32())).collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn uniform_mean_and_range() {
        let mut r = Rng::new(&[42]);
        let n = 100_000;
        let mut sum = 0.0f64;
        for _ in 0..n {
            let v = r.next_f32();
            assert!((0.0..1.0).contains(&v));
            sum += v as f64;
        }
        // Standard error of the mean is 1/sqrt(12 n) ≈ 0.0009; allow 5 sigma.
        assert!((sum / n as f64 - 0.5).abs() < 0.0046);
    }
}
