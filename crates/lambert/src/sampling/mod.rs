//! Sampling: a seeded, counter-based random number generator and sample patterns.
//!
//! Every random choice is a pure function of (seed, pixel, sample index), so an image is
//! bit-identical whatever the thread count or tile order.

pub mod pattern;
pub mod rng;

pub use pattern::sample_offsets;
pub use rng::Rng;
