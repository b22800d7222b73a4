//! Sampling: a seeded, counter-based random number generator and sample patterns.
//!
//! Every random choice is a pure function of (seed, pixel, sample index), so an image is
//! bit-identical whatever the thread count or tile order.

pub mod pattern;
pub mod rng;

pub use pattern::{sample_offsets, SamplePattern};
pub use rng::Rng;

/// The most samples per pixel (`spp`).
pub const MAX_SPP: u32 = 64;

/// How each pixel is sampled (keys `spp`, `sample_pattern`, `seed`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SamplingSettings {
    /// Samples per pixel, 1 ..= [`MAX_SPP`].
    pub spp: u32,
    /// Where the samples lie.
    pub pattern: SamplePattern,
    /// Seed of every random choice.
    pub seed: u64,
}

impl Default for SamplingSettings {
    fn default() -> Self {
        Self { spp: 1, pattern: SamplePattern::RotatedGrid, seed: 0 }
    }
}
