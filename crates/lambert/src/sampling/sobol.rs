//! Sample generators for Monte Carlo integration: Owen-scrambled Sobol points (the
//! low-discrepancy default), independent random numbers, and jittered strata, behind one
//! [`Sampler`] enum.
//!
//! Every value is a pure function `sample(seed, pixel, index, dimension) -> f32` in [0, 1):
//! no generator state is carried from one call to the next, so a pixel's samples are the
//! same whatever thread renders it, in whatever order, and whether its tile is rendered here
//! or on another machine.
//!
//! # Sobol with hash-based Owen scrambling (Burley 2020)
//!
//! The Sobol point of index i in dimension j is x = ⊕ₖ iₖ vⱼ,ₖ (XOR of the direction numbers
//! vⱼ,ₖ for the set bits iₖ of i). Dimension 0 is the van der Corput sequence; dimensions
//! 1 to 7 use the direction numbers of S. Joe and F. Y. Kuo, "Constructing Sobol sequences
//! with better two-dimensional projections" (2008), file `new-joe-kuo-6.21201`, whose
//! (s, a, mᵢ) are typed in below and expanded by their recurrence at compile time.
//! Dimensions 0 and 1 together are a (0, 2)-sequence: every aligned block of 2ᵐ points has
//! exactly one point in each elementary interval of area 2⁻ᵐ (a (0, m, 2)-net).
//!
//! Owen scrambling randomizes the points while keeping that property: it permutes the
//! binary digits of x in a nested way (digit k is flipped by a random function of the
//! digits above it). Following B. Burley, "Practical Hash-based Owen Scrambling" (JCGT 2020),
//! it is computed by reversing the bits, applying a hash in which each bit depends only on
//! itself and the bits below it (XOR with a multiple by an even constant, add, multiply by an
//! odd constant), and reversing back. The hash is N. Vegdahl's improvement (2021) of the
//! Laine–Karras permutation Burley uses, with better avalanche between seeds.
//!
//! Per-pixel shuffle and padding (also Burley 2020): only four Sobol dimensions are used;
//! dimension d of a pixel reads component d mod 4 of the point whose index is the sample
//! index Owen-scrambled with a seed from (seed, pixel, ⌊d/4⌋). The shuffle sends the first
//! 2ᵐ sample indices to an aligned block of 2ᵐ Sobol indices, which is itself a net, so each
//! pixel's first 2ᵐ samples stay well stratified, while different pixels and different
//! 4-dimensional groups get decorrelated points (high Sobol dimensions, whose projections are
//! poor, are never used). Each dimension's values are then Owen-scrambled with a seed from
//! (seed, pixel, d). Pairs (4g, 4g+1) are the best-stratified pairs: hand those to 2D warps.
//!
//! # Why an enum
//!
//! The set of generators is closed and small, each is a few lines of arithmetic, and
//! integrators call them per sample; an enum keeps the call a `match` (no virtual call, no
//! generic parameter spreading through the integrators), and the stratified variant carries
//! its one parameter (the sample count) inside it.

use super::rng::{mix64, Rng};
use crate::math::Vec2;

/// The number of Sobol dimensions with direction numbers here (0 to 7).
pub const SOBOL_DIMENSIONS: u32 = 8;

/// How many Sobol dimensions form one padded group of [`Sampler::Sobol`] (see the module
/// docs): dimension d reads Sobol dimension d mod 4 with an index shuffle per group ⌊d/4⌋.
pub const PADDING_DIMENSIONS: u32 = 4;

/// Joe–Kuo's (s, a, m₁..mₛ) for Sobol dimensions 1 to 7 (their d = 2 to 8): s is the degree of
/// the primitive polynomial, a its inner coefficients (most significant first), mᵢ the
/// initial odd direction integers.
const JOE_KUO: [(usize, u32, [u32; 5]); 7] = [
    (1, 0, [1, 0, 0, 0, 0]),
    (2, 1, [1, 3, 0, 0, 0]),
    (3, 1, [1, 3, 1, 0, 0]),
    (3, 2, [1, 1, 1, 0, 0]),
    (4, 1, [1, 1, 3, 3, 0]),
    (4, 4, [1, 3, 5, 13, 0]),
    (5, 2, [1, 1, 5, 5, 17]),
];

/// Expands the direction numbers vⱼ,ₖ (as 32-bit binary fractions) by Joe and Kuo's
/// recurrence vₖ = vₖ₋ₛ ⊕ (vₖ₋ₛ ≫ s) ⊕ a₁vₖ₋₁ ⊕ … ⊕ aₛ₋₁vₖ₋ₛ₊₁.
const fn direction_numbers() -> [[u32; 32]; SOBOL_DIMENSIONS as usize] {
    let mut v = [[0u32; 32]; SOBOL_DIMENSIONS as usize];
    // Dimension 0: van der Corput, vₖ = 2⁻⁽ᵏ⁺¹⁾.
    let mut k = 0;
    while k < 32 {
        v[0][k] = 1 << (31 - k);
        k += 1;
    }
    let mut d = 1;
    while d < SOBOL_DIMENSIONS as usize {
        let (s, a, m) = JOE_KUO[d - 1];
        let mut k = 0;
        while k < s {
            v[d][k] = m[k] << (31 - k);
            k += 1;
        }
        while k < 32 {
            let mut x = v[d][k - s] ^ (v[d][k - s] >> s);
            let mut i = 1;
            while i < s {
                if (a >> (s - 1 - i)) & 1 == 1 {
                    x ^= v[d][k - i];
                }
                i += 1;
            }
            v[d][k] = x;
            k += 1;
        }
        d += 1;
    }
    v
}

/// The direction numbers of Sobol dimensions 0 to 7.
static DIRECTIONS: [[u32; 32]; SOBOL_DIMENSIONS as usize] = direction_numbers();

/// The unscrambled Sobol point of `index` in `dimension` (< [`SOBOL_DIMENSIONS`]), as a
/// 32-bit binary fraction (x / 2³² ∈ [0, 1)).
///
/// # Panics
/// If `dimension` ≥ [`SOBOL_DIMENSIONS`].
#[inline]
pub fn sobol(index: u32, dimension: u32) -> u32 {
    let v = &DIRECTIONS[dimension as usize];
    let mut x = 0;
    let mut i = index;
    while i != 0 {
        let k = i.trailing_zeros();
        x ^= v[k as usize];
        i &= i - 1;
    }
    x
}

/// A nested uniform (Owen) scramble of the binary fraction `x` keyed by `seed`: digit k
/// (from the most significant) is flipped by a hash of `seed` and the digits above it, so
/// points in one elementary interval stay in one elementary interval of the same shape.
#[inline]
pub fn owen_scramble(x: u32, seed: u32) -> u32 {
    reversed_scramble(x.reverse_bits(), seed).reverse_bits()
}

/// [`owen_scramble`] between its two bit reversals: reversed, digit k is bit k and the
/// "digits above" are the bits below, and each step changes bit k by a function of the lower
/// bits only (Burley 2020, section 3).
#[inline(always)]
fn reversed_scramble(mut x: u32, seed: u32) -> u32 {
    x ^= x.wrapping_mul(0x3d20_adea);
    x = x.wrapping_add(seed);
    x = x.wrapping_mul((seed >> 16) | 1);
    x ^= x.wrapping_mul(0x0552_6c56);
    x ^= x.wrapping_mul(0x53a2_2864);
    x
}

/// The padded group's four Sobol dimensions by nibble, bit-reversed on both sides, for the
/// sampler's hot path: entry `[n][v][d]` is the XOR, over the set bits b of the nibble v, of
/// the direction number vᵈ,₃₁₋₍₄ₙ₊ᵦ₎ reversed. For a scrambled index j = rev(i) (what the
/// index shuffle computes before its last reversal), XOR-ing the entries of j's eight
/// nibbles gives rev(sobol(i, d)) for all four d at once (the point is linear over GF(2) in
/// the index bits): eight lookups instead of one per set bit and dimension, and the point
/// arrives reversed, as the dimension's scramble wants it (2 KiB).
static REVERSED_NIBBLES: [[[u32; 4]; 16]; 8] = reversed_nibbles();

const fn reversed_nibbles() -> [[[u32; 4]; 16]; 8] {
    let v = direction_numbers();
    let mut t = [[[0u32; 4]; 16]; 8];
    let mut n = 0;
    while n < 8 {
        let mut nibble = 0;
        while nibble < 16 {
            let mut d = 0;
            while d < PADDING_DIMENSIONS as usize {
                let mut x = 0u32;
                let mut b = 0;
                while b < 4 {
                    if nibble & (1 << b) != 0 {
                        x ^= v[d][31 - (4 * n + b)].reverse_bits();
                    }
                    b += 1;
                }
                t[n][nibble][d] = x;
                d += 1;
            }
            nibble += 1;
        }
        n += 1;
    }
    t
}

/// rev(sobol(rev(j), d)) for the padded group's dimensions d = 0 to 3.
#[inline(always)]
fn reversed_sobol4(j: u32) -> [u32; 4] {
    let mut x = [0u32; 4];
    for (n, table) in REVERSED_NIBBLES.iter().enumerate() {
        let e = &table[((j >> (4 * n)) & 15) as usize];
        for (x, e) in x.iter_mut().zip(e) {
            *x ^= e;
        }
    }
    x
}

/// A binary fraction as a float in [0, 1): its top 24 bits, exactly representable.
#[inline]
pub fn to_unit(x: u32) -> f32 {
    (x >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// A 32-bit seed from a key (SplitMix64 chained over the words, as [`Rng::new`] does).
#[inline]
fn hash(key: &[u64]) -> u64 {
    let mut h = 0x6A09_E667_F3BC_C908;
    for &k in key {
        h = mix64(h ^ k);
    }
    h
}

/// Domain-separation tags, so the streams of different generators and purposes never share
/// a key (arbitrary distinct constants).
const TAG_SHUFFLE: u64 = 0x5348_5546;
const TAG_SCRAMBLE: u64 = 0x5343_524D;
const TAG_RANDOM: u64 = 0x5241_4E44;
const TAG_STRATA: u64 = 0x5354_5241;
const TAG_JITTER: u64 = 0x4A49_5454;

/// The pixel as one 64-bit word.
#[inline]
fn pixel_word(pixel: [u32; 2]) -> u64 {
    (u64::from(pixel[1]) << 32) | u64::from(pixel[0])
}

/// Sample `index` of `pixel` in `dimension` from the Owen-scrambled, per-pixel-shuffled,
/// 4D-padded Sobol sequence (the module docs describe the construction).
#[inline]
pub fn sobol_sample(seed: u64, pixel: [u32; 2], index: u32, dimension: u32) -> f32 {
    let p = pixel_word(pixel);
    let group = dimension / PADDING_DIMENSIONS;
    let shuffled = owen_scramble(index, hash(&[TAG_SHUFFLE, seed, p, u64::from(group)]) as u32);
    let x = sobol(shuffled, dimension % PADDING_DIMENSIONS);
    to_unit(owen_scramble(x, hash(&[TAG_SCRAMBLE, seed, p, u64::from(dimension)]) as u32))
}

/// The per-pixel part of [`sobol_sample`]'s hashing, computed once for the many dimensions
/// and samples a pixel draws: [`SobolKeys::sample`] equals [`sobol_sample`] bit for bit at a
/// quarter of the hashing, and [`SobolKeys::group`] shares the index shuffle and the Sobol
/// point among a padded group's four dimensions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SobolKeys {
    shuffle: u64,
    scramble: u64,
}

/// One sample's values in a padded group of four dimensions ([`SobolKeys::group`]), drawn
/// together: one index shuffle and one table walk for the four, and their four scrambles
/// independent of each other, so they overlap in the pipeline instead of queueing up as
/// four dependent chains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SobolGroup {
    /// The group's first dimension (a multiple of [`PADDING_DIMENSIONS`]).
    first: u32,
    /// The values of dimensions `first .. first + 4`.
    values: [f32; 4],
}

impl SobolGroup {
    /// The group's first dimension.
    #[inline]
    pub fn first(&self) -> u32 {
        self.first
    }

    /// [`sobol_sample`] of the group's sample in `dimension`, one of the group's four
    /// (`first() .. first() + 4`).
    #[inline]
    pub fn sample(&self, dimension: u32) -> f32 {
        debug_assert_eq!(dimension - dimension % PADDING_DIMENSIONS, self.first, "a dimension of another group");
        self.values[(dimension % PADDING_DIMENSIONS) as usize]
    }
}

impl SobolKeys {
    /// The keys of `pixel` under `seed`.
    #[inline]
    pub fn new(seed: u64, pixel: [u32; 2]) -> Self {
        let p = pixel_word(pixel);
        Self { shuffle: hash(&[TAG_SHUFFLE, seed, p]), scramble: hash(&[TAG_SCRAMBLE, seed, p]) }
    }

    /// [`sobol_sample`] of this pixel for sample `index` in `dimension`.
    #[inline]
    pub fn sample(&self, index: u32, dimension: u32) -> f32 {
        let x = self.reversed_point(index, dimension / PADDING_DIMENSIONS)[(dimension % PADDING_DIMENSIONS) as usize];
        self.scrambled(x, dimension)
    }

    /// Padded group `group` (dimensions 4·group to 4·group + 3) of this pixel's sample
    /// `index`: [`SobolGroup::sample`] of each of its dimensions equals [`sobol_sample`].
    #[inline]
    pub fn group(&self, index: u32, group: u32) -> SobolGroup {
        let x = self.reversed_point(index, group);
        let first = group * PADDING_DIMENSIONS;
        SobolGroup { first, values: std::array::from_fn(|lane| self.scrambled(x[lane], first + lane as u32)) }
    }

    /// The Sobol point of sample `index`'s shuffled index in the four dimensions of padded
    /// group `group`, bit-reversed.
    #[inline(always)]
    fn reversed_point(&self, index: u32, group: u32) -> [u32; 4] {
        // hash(&[a, b, c, d]) = mix64(hash(&[a, b, c]) ^ d). The shuffle's last reversal and
        // the scramble's first cancel: the nibble table reads the reversed shuffled index.
        let j = reversed_scramble(index.reverse_bits(), mix64(self.shuffle ^ u64::from(group)) as u32);
        reversed_sobol4(j)
    }

    /// The value in `dimension` of the bit-reversed Sobol point coordinate `x`: its
    /// dimension's scramble, as a float.
    #[inline(always)]
    fn scrambled(&self, x: u32, dimension: u32) -> f32 {
        let seed = mix64(self.scramble ^ u64::from(dimension)) as u32;
        to_unit(reversed_scramble(x, seed).reverse_bits())
    }
}

/// Sample `index` of `pixel` in `dimension`: an independent uniform number from PCG32 keyed
/// by all four (see [`Rng::new`]).
#[inline]
pub fn random_sample(seed: u64, pixel: [u32; 2], index: u32, dimension: u32) -> f32 {
    Rng::new(&[TAG_RANDOM, seed, pixel_word(pixel), u64::from(index), u64::from(dimension)]).next_f32()
}

/// The near-square grid rows × cols = n with rows ≤ cols (as the stratified pixel pattern).
fn grid(n: u32) -> (u32, u32) {
    let mut rows = (n as f32).sqrt().floor().max(1.0) as u32;
    while !n.is_multiple_of(rows) {
        rows -= 1;
    }
    (rows, n / rows)
}

/// The element at position `i` of a pseudo-random permutation of 0..`n` keyed by `key`
/// (A. Kensler, "Correlated Multi-Jittered Sampling", 2013: a hash that is a bijection on
/// the next power of two, cycle-walked until it lands below `n`).
fn permute(mut i: u32, n: u32, key: u32) -> u32 {
    let mut w = n - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    loop {
        i ^= key;
        i = i.wrapping_mul(0xe170_893d);
        i ^= key >> 16;
        i ^= (i & w) >> 4;
        i ^= key >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= key >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | key >> 27);
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i < n {
            break;
        }
    }
    (i.wrapping_add(key)) % n
}

/// Sample `index` of `pixel` in `dimension` from jittered strata of `spp` samples: the
/// dimensions pair up as (2g, 2g+1) and each pair's first `spp` samples put one jittered
/// point in each cell of a near-square rows × cols = `spp` grid, visited in an order
/// shuffled per (seed, pixel, pair); each further round of `spp` indices is a fresh
/// stratified set. With `spp` = 1 this is [`random_sample`]'s distribution.
///
/// # Panics
/// If `spp` is 0.
#[inline]
pub fn stratified_sample(seed: u64, pixel: [u32; 2], index: u32, dimension: u32, spp: u32) -> f32 {
    assert!(spp > 0, "stratified sampling needs at least one sample per pixel");
    let p = pixel_word(pixel);
    let pair = dimension / 2;
    let (round, within) = (index / spp, index % spp);
    let key = hash(&[TAG_STRATA, seed, p, u64::from(pair), u64::from(round)]) as u32;
    let cell = permute(within, spp, key);
    let (rows, cols) = grid(spp);
    // Even dimension: the column (x); odd dimension: the row (y).
    let (stratum, strata) = if dimension.is_multiple_of(2) { (cell % cols, cols) } else { (cell / cols, rows) };
    let jitter = Rng::new(&[TAG_JITTER, seed, p, u64::from(index), u64::from(dimension)]).next_f32();
    // (stratum + jitter)/strata can round up to 1.0 for large strata counts; keep it below.
    ((stratum as f32 + jitter) / strata as f32).min(1.0 - f32::EPSILON / 2.0)
}

/// A generator of sample values, each a pure function of (seed, pixel, sample index,
/// dimension).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampler {
    /// Owen-scrambled Sobol points with a per-pixel shuffle ([`sobol_sample`]): the
    /// lowest-error choice for smooth integrands and the default for path tracing.
    Sobol,
    /// Independent uniform numbers ([`random_sample`]): the reference distribution.
    Random,
    /// Jittered strata of `spp` samples per dimension pair ([`stratified_sample`]).
    Stratified {
        /// The number of strata (samples per pixel), at least 1.
        spp: u32,
    },
}

impl Sampler {
    /// The value of sample `index` of `pixel` in `dimension`, in [0, 1).
    #[inline]
    pub fn sample(&self, seed: u64, pixel: [u32; 2], index: u32, dimension: u32) -> f32 {
        match *self {
            Sampler::Sobol => sobol_sample(seed, pixel, index, dimension),
            Sampler::Random => random_sample(seed, pixel, index, dimension),
            Sampler::Stratified { spp } => stratified_sample(seed, pixel, index, dimension, spp),
        }
    }

    /// Dimensions `dimension` and `dimension + 1` as a point of [0, 1)², for a 2D warp.
    /// Start at a multiple of 4 for [`Sampler::Sobol`] and of 2 for
    /// [`Sampler::Stratified`] to get their jointly stratified pairs.
    #[inline]
    pub fn sample_2d(&self, seed: u64, pixel: [u32; 2], index: u32, dimension: u32) -> Vec2 {
        Vec2::new(self.sample(seed, pixel, index, dimension), self.sample(seed, pixel, index, dimension + 1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keyed_sobol_equals_sobol_sample() {
        for (seed, pixel) in [(0u64, [0u32, 0u32]), (7, [13, 900]), (u64::MAX, [4095, 1])] {
            let keys = SobolKeys::new(seed, pixel);
            for index in [0u32, 1, 2, 63, 1000, 65535, u32::MAX] {
                for dimension in 0..40 {
                    let want = sobol_sample(seed, pixel, index, dimension);
                    assert_eq!(keys.sample(index, dimension).to_bits(), want.to_bits());
                    // The grouped draw, read in any order of the group's dimensions.
                    let group = keys.group(index, dimension / PADDING_DIMENSIONS);
                    assert_eq!(group.first(), dimension / 4 * 4);
                    assert_eq!(group.sample(dimension).to_bits(), want.to_bits());
                }
            }
        }
        // Many indices and pixels, every lane of the first groups.
        let mut rng = Rng::new(&[5]);
        for _ in 0..20_000 {
            let (seed, pixel, index) =
                (u64::from(rng.next_u32()), [rng.next_u32() % 4096, rng.next_u32() % 4096], rng.next_u32());
            let keys = SobolKeys::new(seed, pixel);
            let g = rng.next_u32() % 16;
            let group = keys.group(index, g);
            for dimension in (4 * g..4 * g + 4).rev() {
                assert_eq!(group.sample(dimension).to_bits(), sobol_sample(seed, pixel, index, dimension).to_bits());
            }
        }
    }

    #[test]
    fn the_reversed_nibble_table_is_the_sobol_point() {
        let mut rng = Rng::new(&[11]);
        for i in (0..4096).chain((0..20_000).map(|_| rng.next_u32())).chain([u32::MAX, 1 << 31]) {
            let x = reversed_sobol4(i.reverse_bits());
            for (d, x) in x.iter().enumerate() {
                assert_eq!(x.reverse_bits(), sobol(i, d as u32), "index {i}, dimension {d}");
            }
        }
    }

    /// Whether `points` (binary fractions, 2^m of them) have exactly one point in every
    /// elementary interval 2^-a × 2^-b with a + b = m, i.e. form a (0, m, 2)-net.
    fn is_net(points: &[(u32, u32)], m: u32) -> bool {
        assert_eq!(points.len(), 1 << m);
        (0..=m).all(|a| {
            let b = m - a;
            let mut seen = vec![false; 1 << m];
            points.iter().all(|&(x, y)| {
                let cx = if a == 0 { 0 } else { x >> (32 - a) };
                let cy = if b == 0 { 0 } else { y >> (32 - b) };
                let cell = ((cy << a) | cx) as usize;
                !std::mem::replace(&mut seen[cell], true)
            })
        })
    }

    #[test]
    fn first_points_match_the_sequence() {
        // Dimension 0 is the van der Corput sequence; dimension 1 (x + 1, m₁ = 1) starts
        // 0, 1/2, 3/4, 1/4, 5/8, 1/8, 3/8, 7/8 in index (not Gray-code) order.
        let vdc: Vec<f32> = (0..8).map(|i| to_unit(sobol(i, 0))).collect();
        assert_eq!(vdc, [0.0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875]);
        let d1: Vec<f32> = (0..8).map(|i| to_unit(sobol(i, 1))).collect();
        assert_eq!(d1, [0.0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875]);
        // Every dimension's first 2^k points are a (0, k, 1)-net: a permutation of i/2^k.
        for d in 0..SOBOL_DIMENSIONS {
            let mut v: Vec<u32> = (0..256).map(|i| sobol(i, d) >> 24).collect();
            v.sort_unstable();
            assert_eq!(v, (0..256).collect::<Vec<u32>>(), "dimension {d}");
        }
    }

    #[test]
    fn unscrambled_dimensions_0_1_are_nets() {
        for m in [1, 2, 4, 6, 8, 10, 12] {
            let pts: Vec<(u32, u32)> = (0..1u32 << m).map(|i| (sobol(i, 0), sobol(i, 1))).collect();
            assert!(is_net(&pts, m), "first 2^{m} points");
            // Any aligned block of 2^m points of a (0, 2)-sequence is a net too.
            let block = 5u32 << m;
            let pts: Vec<(u32, u32)> = (block..block + (1 << m)).map(|i| (sobol(i, 0), sobol(i, 1))).collect();
            assert!(is_net(&pts, m), "block of 2^{m} points");
        }
    }

    #[test]
    fn owen_scrambled_points_are_nets() {
        for seed in [0u32, 1, 0xDEAD_BEEF, 12345] {
            for m in [2, 5, 8, 11] {
                let pts: Vec<(u32, u32)> = (0..1u32 << m)
                    .map(|i| (owen_scramble(sobol(i, 0), seed), owen_scramble(sobol(i, 1), seed ^ 0x9E37)))
                    .collect();
                assert!(is_net(&pts, m), "seed {seed}, 2^{m} points");
            }
        }
        // The scramble is not the identity.
        assert_ne!(owen_scramble(sobol(3, 0), 7), sobol(3, 0));
    }

    #[test]
    fn the_sampler_points_of_a_pixel_are_nets() {
        // With the per-pixel index shuffle and the per-dimension scramble, the first 2^m
        // samples of a pixel in dimensions (0, 1) (and (4, 5): the next padded group) are
        // still a net at the f32's 24 bits.
        for (seed, pixel) in [(0u64, [0u32, 0u32]), (9, [17, 3]), (u64::MAX, [1919, 1079])] {
            for m in [2, 4, 8, 10] {
                for d in [0, 4] {
                    let pts: Vec<(u32, u32)> = (0..1u32 << m)
                        .map(|i| {
                            let x = sobol_sample(seed, pixel, i, d);
                            let y = sobol_sample(seed, pixel, i, d + 1);
                            (((x * 16_777_216.0) as u32) << 8, ((y * 16_777_216.0) as u32) << 8)
                        })
                        .collect();
                    assert!(is_net(&pts, m), "seed {seed}, pixel {pixel:?}, dims {d},{}, 2^{m}", d + 1);
                }
            }
        }
    }

    #[test]
    fn samplers_are_pure_and_differ_between_keys() {
        for s in [Sampler::Sobol, Sampler::Random, Sampler::Stratified { spp: 16 }] {
            let draw = |seed: u64, pixel: [u32; 2]| -> Vec<f32> {
                (0..16).flat_map(|i| (0..6).map(move |d| (i, d))).map(|(i, d)| s.sample(seed, pixel, i, d)).collect()
            };
            let a = draw(1, [3, 4]);
            assert_eq!(a, draw(1, [3, 4]), "{s:?} is deterministic");
            assert_ne!(a, draw(2, [3, 4]), "{s:?} differs between seeds");
            assert_ne!(a, draw(1, [4, 3]), "{s:?} differs between pixels");
            assert_ne!(a, draw(1, [3, 5]), "{s:?} differs between pixels");
            // Reading the samples in another order (as another thread or tile would) gives
            // the same values.
            let mut b = Vec::new();
            for i in (0..16).rev() {
                for d in (0..6).rev() {
                    b.push(((i, d), s.sample(1, [3, 4], i, d)));
                }
            }
            b.sort_by_key(|&(k, _)| k);
            assert_eq!(a, b.into_iter().map(|(_, v)| v).collect::<Vec<_>>());
        }
    }

    #[test]
    fn values_lie_in_the_unit_interval() {
        for s in [Sampler::Sobol, Sampler::Random, Sampler::Stratified { spp: 7 }, Sampler::Stratified { spp: 1 }] {
            for i in 0..512 {
                for d in 0..9 {
                    let v = s.sample(42, [i % 5, 2], i, d);
                    assert!((0.0..1.0).contains(&v), "{s:?} gave {v}");
                }
            }
        }
        assert!(to_unit(u32::MAX) < 1.0);
    }

    #[test]
    fn stratified_puts_one_sample_per_cell_of_each_pair() {
        for spp in [1, 4, 6, 16, 12] {
            let (rows, cols) = grid(spp);
            for pair in [0, 2, 4] {
                let mut cells: Vec<(u32, u32)> = (0..spp)
                    .map(|i| {
                        let x = stratified_sample(5, [1, 2], i, pair, spp);
                        let y = stratified_sample(5, [1, 2], i, pair + 1, spp);
                        ((x * cols as f32) as u32, (y * rows as f32) as u32)
                    })
                    .collect();
                cells.sort_unstable();
                let all: Vec<(u32, u32)> = (0..cols).flat_map(|c| (0..rows).map(move |r| (c, r))).collect();
                assert_eq!(cells, all, "spp {spp}, dimensions {pair},{}", pair + 1);
            }
        }
    }

    #[test]
    fn permute_is_a_permutation() {
        for n in [1, 2, 3, 7, 16, 100] {
            for key in [0, 1, 0xABCD_EF01] {
                let mut v: Vec<u32> = (0..n).map(|i| permute(i, n, key)).collect();
                v.sort_unstable();
                assert_eq!(v, (0..n).collect::<Vec<_>>());
            }
        }
    }
}
