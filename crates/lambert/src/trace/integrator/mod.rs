//! Integrators: how the ray tracer turns the primary rays' hits into colour. Each is one
//! implementation of [`Integrator`] in its own file; the frame loop around them (tiles,
//! samples, packets, film) is [`crate::trace::render`], written once.
//!
//! - [`whitted`]: Whitted-style recursive ray tracing (shadow rays, mirror reflection,
//!   refraction with Fresnel weights).
//! - [`path`]: path tracing with next-event estimation, multiple importance sampling and
//!   Russian roulette.
//! - [`surface`]: the material and BSDF at a hit, for the path tracer and the light tracer.

pub mod path;
pub(crate) mod surface;
pub mod whitted;

use super::hit::Hit;
use super::scene::TraceStats;
use crate::geometry::Ray;
use crate::math::Vec3;
use crate::scene::Scene;

/// Where one primary sample is in the frame, for integrators that draw random numbers
/// (each a pure function of seed, pixel, sample index and dimension, so images do not depend
/// on the thread count or on how the image is split), and the counters it adds to.
#[allow(
    dead_code,
    reason = "read by sampling integrators (distributed and path tracing); Whitted draws no random numbers"
)]
pub struct SampleContext<'a> {
    /// The pixel.
    pub pixel: [u32; 2],
    /// The sample's index within the pixel.
    pub sample: u32,
    /// The render's seed.
    pub seed: u64,
    /// The generator of the sample values (setting `sampler`); draw them with
    /// `sample_1d` / `sample_2d` (in `trace/render.rs`).
    pub sampler: crate::sampling::Sampler,
    /// The pixel's Sobol keys (the per-pixel hashing of [`crate::sampling::Sampler::Sobol`],
    /// done once per sample).
    pub keys: crate::sampling::sobol::SobolKeys,
    /// Traversal counters of this thread.
    pub stats: &'a mut TraceStats,
    /// How the primary ray changes with the pixel position (for texture footprints).
    pub differential: super::hit::RayDifferential,
}

/// A light-transport algorithm of the ray tracer.
pub trait Integrator: Sync {
    /// The scene being rendered (materials, lights).
    fn scene(&self) -> &Scene;

    /// The radiance arriving at the eye along the primary ray `ray`, whose nearest hit is
    /// `hit`.
    fn radiance(&self, ray: &Ray, hit: &Hit, ctx: &mut SampleContext) -> Vec3;

    /// The radiance of a ray that leaves the scene, whose change per pixel is `rd`: the
    /// environment map's (filtered over the ray's footprint), else the background colour.
    fn background(&self, ray: &Ray, rd: &super::hit::RayDifferential) -> Vec3;
}

/// What a ray that leaves `scene` sees, whose change per pixel is `rd`: the environment map
/// (filtered over the ray's footprint), else the background colour.
#[inline]
pub(crate) fn background(
    scene: &Scene,
    texturing: &crate::shading::Texturing,
    ray: &Ray,
    rd: &super::hit::RayDifferential,
) -> Vec3 {
    match &scene.environment {
        Some(env) => texturing.environment(env, ray.dir, rd.dddx, rd.dddy),
        None => scene.background,
    }
}

/// The environment of `scene` as a light to sample (importance by luminance, through the
/// lookup the renderers shade with), when it has an environment map.
pub(crate) fn environment_light(
    scene: &Scene,
    texturing: &crate::shading::Texturing,
) -> Option<crate::lighting::environment::EnvironmentLight> {
    let env = scene.environment.as_ref()?;
    Some(crate::lighting::environment::EnvironmentLight::new(|d| texturing.environment(env, d, Vec3::ZERO, Vec3::ZERO)))
}

/// A sample's random numbers drawn by group: with the Sobol sampler each padded group of four
/// dimensions is drawn once ([`SampleContext::sobol_group`], one index shuffle for the four)
/// and kept while the walk reads its dimensions; the last three groups are kept (group g in
/// slot g mod 3, so any three consecutive groups stay). Every value is
/// [`SampleContext::sample_1d`]'s.
pub(crate) struct GroupedDims<'c, 'a> {
    ctx: &'c SampleContext<'a>,
    groups: [std::cell::Cell<Option<crate::sampling::sobol::SobolGroup>>; 3],
}

impl<'c, 'a> GroupedDims<'c, 'a> {
    pub(crate) fn new(ctx: &'c SampleContext<'a>) -> Self {
        Self { ctx, groups: Default::default() }
    }

    /// The sample's value in dimension `d`.
    #[inline]
    pub(crate) fn get(&self, d: u32) -> f32 {
        use crate::sampling::sobol::PADDING_DIMENSIONS;
        let first = d - d % PADDING_DIMENSIONS;
        let slot = &self.groups[(d / PADDING_DIMENSIONS % 3) as usize];
        if let Some(g) = slot.get().filter(|g| g.first() == first) {
            return g.sample(d);
        }
        match self.ctx.sobol_group(first) {
            Some(g) => {
                slot.set(Some(g));
                g.sample(d)
            }
            None => self.ctx.sample_1d(d),
        }
    }
}
