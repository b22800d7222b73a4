//! Sampling: where every random number of a render comes from, and how uniform numbers
//! become the distributions the renderers integrate over.
//!
//! Every random choice is a pure function of (seed, pixel, sample index, dimension), so an
//! image is bit-identical whatever the thread count or tile order, and tiles rendered apart
//! (other processes, other machines) agree.
//!
//! - [`rng`]: a counter-based PCG32 generator keyed by such a tuple.
//! - [`pattern`]: antialiasing sample positions within a pixel (rotated grid, stratified,
//!   regular grid, Sobol, random).
//! - [`filter`]: pixel reconstruction filters (box, tent, Gaussian, Mitchell–Netravali),
//!   applied by filter importance sampling: the pattern's points warped to the filter's
//!   distribution, each sample weighted by f/pdf.
//! - [`sobol`]: per-dimension sample generators behind the [`Sampler`] enum: Owen-scrambled,
//!   per-pixel-shuffled Sobol points (low discrepancy), independent random numbers, and
//!   jittered strata; [`SamplerKind`] names them.
//! - [`warp`]: maps from [0, 1)² to the disk, sphere, hemisphere, cosine hemisphere,
//!   spherical cap, triangle and the Phong and Blinn–Phong lobes, each with its density and
//!   inverse, and the orthonormal [`warp::Frame`] that carries their local directions to world
//!   space. `tests/warps.rs` checks each density by a chi-square test.

pub mod filter;
pub mod pattern;
pub mod rng;
pub mod sobol;
pub mod warp;

pub use filter::{Filter, FilterKind, FilterSample, FilterSettings};
pub use pattern::{sample_offsets, SamplePattern};
pub use rng::Rng;
pub use sobol::Sampler;

/// The most samples per pixel (`spp`) of the ray tracer; the rasterizer's MSAA takes at most
/// 64 (`raster::MAX_MSAA_SPP`).
pub const MAX_SPP: u32 = 65536;

/// How each pixel is sampled (keys `spp`, `sample_pattern`, `sampler`, `filter`,
/// `filter_radius`, `seed`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SamplingSettings {
    /// Samples per pixel, 1 ..= [`MAX_SPP`].
    pub spp: u32,
    /// Where the samples lie.
    pub pattern: SamplePattern,
    /// Which generator draws the integrators' (and the lens's) sample values.
    pub sampler: SamplerKind,
    /// The pixel reconstruction filter.
    pub filter: FilterSettings,
    /// Ray tracer: stop adding samples once this many seconds are predicted to pass (0: no
    /// limit; `spp` is then the most samples). Needs an open-ended pattern and sampler.
    pub time_limit: f32,
    /// Seed of every random choice.
    pub seed: u64,
}

impl Default for SamplingSettings {
    fn default() -> Self {
        Self {
            spp: 1,
            pattern: SamplePattern::RotatedGrid,
            sampler: SamplerKind::Sobol,
            filter: FilterSettings::default(),
            time_limit: 0.0,
            seed: 0,
        }
    }
}

impl SamplingSettings {
    /// The generator of the settings' sampler for their `spp`.
    pub fn sampler(&self) -> Sampler {
        self.sampler.sampler(self.spp)
    }
}

crate::names::named_enum! {
    /// Which generator draws the Monte Carlo sample values (setting `sampler`; see
    /// [`Sampler`]).
    #[derive(Default)]
    pub enum SamplerKind: "sampler" {
        /// Owen-scrambled Sobol points with a per-pixel shuffle ([`Sampler::Sobol`]).
        #[default]
        Sobol = "sobol",
        /// Independent uniform random numbers ([`Sampler::Random`]).
        Random = "random",
        /// Jittered strata, one per sample of the pixel ([`Sampler::Stratified`]).
        Stratified = "stratified",
    }
}

impl SamplerKind {
    /// The generator of this kind for `spp` samples per pixel (the number of strata of
    /// [`Sampler::Stratified`]; clamped to at least 1).
    pub fn sampler(self, spp: u32) -> Sampler {
        match self {
            SamplerKind::Sobol => Sampler::Sobol,
            SamplerKind::Random => Sampler::Random,
            SamplerKind::Stratified => Sampler::Stratified { spp: spp.max(1) },
        }
    }
}

/// The sample dimensions of one camera sample, fixed across the renderers and integrators so
/// that no two uses of a pixel's random numbers share a dimension: dimensions
/// `dimension::PIXEL..dimension::INTEGRATOR` belong to the camera, and each integrator draws
/// its own from [`dimension::INTEGRATOR`] up.
pub mod dimension {
    /// The sample position in the pixel (two dimensions), for patterns drawn from a
    /// [`super::Sampler`] and for filter importance sampling.
    pub const PIXEL: u32 = 0;
    /// The point on the lens (two dimensions).
    pub const LENS: u32 = 2;
    /// The time in the shutter interval (one dimension).
    pub const TIME: u32 = 4;
    /// The first dimension an integrator may use.
    pub const INTEGRATOR: u32 = 5;
}
