//! Path tracing (beyond the notes, which stop at "no diffuse reflection from other
//! objects"): the rendering equation estimated by random walks from the eye, with the
//! energy-conserving form of the notes' material ([`crate::shading::bsdf`]).
//!
//! At every vertex of a path:
//! - emission of the surface hit (front side), weighted by multiple importance sampling
//!   (the power heuristic, Veach) against the light sampling that could have found it;
//! - next-event estimation: every delta light (directional, point, spot: π × the
//!   empirical intensity, see [`crate::scene::Light`]), one point of one area light (chosen
//!   by power, then on the emitter: [`crate::lighting::Lights`]) and one direction of the
//!   environment (importance-sampled by luminance: [`crate::lighting::environment`]), each
//!   with a shadow ray and the MIS weight against BSDF sampling;
//! - a new direction drawn from the BSDF; after [`RR_DEPTH`] bounces, Russian roulette ends
//!   the path with probability 1 − min(1, max throughput) and divides the survivors by the
//!   rest, so the estimate stays unbiased.
//!
//! `max_depth` counts bounces as the Whitted tracer does: 0 is direct lighting only, k lets
//! light reach the eye after k bounces beyond the first surface (Mitsuba's `max_depth` is
//! k + 2, pbrt's `maxdepth` k + 1). Ambient lights are the empirical model's stand-in for the
//! interreflection a path tracer computes: they are ignored. The background colour is seen
//! by camera rays (and through mirrors and glass) but lights nothing; the environment map
//! lights the scene.
//!
//! Random numbers: bounce b of a sample uses [`DIMENSIONS_PER_BOUNCE`] of the sampler's
//! dimensions from the first multiple of 4 at or above
//! [`crate::sampling::dimension::INTEGRATOR`] plus [`DIMENSIONS_PER_BOUNCE`] · b, so a
//! pixel is a pure function of the seed, the pixel and the sample index. Dielectrics track the
//! media a path is in as the Whitted tracer does ([`super::whitted::Media`]).

use super::surface::{bsdf_at, material_at};
use super::whitted::Media;
use super::{Integrator, SampleContext};
use crate::geometry::Ray;
use crate::lighting::environment::EnvironmentLight;
use crate::lighting::Lights;
use crate::math::{Vec2, Vec3};
use crate::sampling::sobol::PADDING_DIMENSIONS;
use crate::scene::{AlphaMode, Light, Scene};
use crate::shading::bsdf::Bsdf;
use crate::shading::{illumination::incident, ShadingSettings, Texturing};
use crate::trace::alpha;
use crate::trace::hit::{Hit, RayDifferential};
use crate::trace::scene::{TraceScene, TraceStats};
use crate::trace::TraceSettings;

/// Bounces before Russian roulette may end a path.
pub const RR_DEPTH: u32 = 3;

/// Sample dimensions each bounce draws, in three groups of four (the Sobol sampler's padded
/// groups, whose first two dimensions are jointly stratified): BSDF direction (2), lobe
/// choice, roulette; light point (2), light choice, alpha; environment direction (2).
pub const DIMENSIONS_PER_BOUNCE: u32 = 12;

/// The first dimension of bounce 0: the integrator's first group of four.
const FIRST_DIMENSION: u32 = crate::sampling::dimension::INTEGRATOR.next_multiple_of(4);

// Offsets within a bounce's dimensions.
const BSDF_DIR: u32 = 0;
const LOBE: u32 = 2;
const ROULETTE: u32 = 3;
const LIGHT_POINT: u32 = 4;
const LIGHT_CHOICE: u32 = 6;
const ALPHA: u32 = 7;
const ENV_DIR: u32 = 8;

// A bounce's dimensions are whole groups of four (drawn a group at a time by `GroupedDims`).
const _: () = assert!(FIRST_DIMENSION.is_multiple_of(PADDING_DIMENSIONS));
const _: () = assert!(DIMENSIONS_PER_BOUNCE == 3 * PADDING_DIMENSIONS);

/// The path-tracing integrator over a built [`TraceScene`].
pub struct Path<'a> {
    /// The geometry (and through it the scene's materials and lights).
    pub scene: &'a TraceScene,
    /// The specular model (Blinn or Phong lobes).
    pub shading: ShadingSettings,
    /// Most bounces.
    pub settings: TraceSettings,
    /// The scene's textures and the filter.
    pub texturing: Texturing<'a>,
    /// The area lights' emitters.
    pub lights: Lights,
    /// The environment as a light, when the scene has an environment map.
    pub environment: Option<EnvironmentLight>,
    /// Whether any material uses its coverage.
    pub alpha: bool,
}

impl<'a> Path<'a> {
    /// The path tracer for `scene` (builds the light structures).
    pub fn new(
        scene: &'a TraceScene,
        shading: ShadingSettings,
        settings: TraceSettings,
        texturing: Texturing<'a>,
    ) -> Self {
        let s = scene.scene();
        let environment = super::environment_light(s, &texturing);
        Self { scene, shading, settings, texturing, lights: Lights::new(s), environment, alpha: alpha::any(s) }
    }
}

/// The power heuristic (β = 2) for a strategy of density `a` against one of density `b`.
#[inline]
fn power_heuristic(a: f32, b: f32) -> f32 {
    let (a2, b2) = (a * a, b * b);
    if a2 + b2 > 0.0 && a2.is_finite() {
        a2 / (a2 + b2)
    } else if a.is_infinite() {
        1.0
    } else {
        0.0
    }
}

/// The random numbers of one sample, by bounce ([`super::GroupedDims`]: a bounce's three
/// groups of four are drawn once each).
struct Dims<'c, 'a> {
    grouped: super::GroupedDims<'c, 'a>,
}

impl<'c, 'a> Dims<'c, 'a> {
    fn new(ctx: &'c SampleContext<'a>) -> Self {
        Self { grouped: super::GroupedDims::new(ctx) }
    }

    #[inline]
    fn get(&self, bounce: u32, k: u32) -> f32 {
        self.grouped.get(FIRST_DIMENSION + DIMENSIONS_PER_BOUNCE * bounce + k)
    }

    #[inline]
    fn get2(&self, bounce: u32, k: u32) -> Vec2 {
        Vec2::new(self.get(bounce, k), self.get(bounce, k + 1))
    }
}

impl Integrator for Path<'_> {
    fn scene(&self) -> &Scene {
        self.scene.scene()
    }

    fn background(&self, ray: &Ray, rd: &RayDifferential) -> Vec3 {
        super::background(self.scene.scene(), &self.texturing, ray, rd)
    }

    fn radiance(&self, ray: &Ray, hit: &Hit, ctx: &mut SampleContext) -> Vec3 {
        let mut stats = *ctx.stats;
        let l = self.walk(ray, *hit, ctx, &mut stats);
        *ctx.stats = stats;
        if l.is_finite() {
            l
        } else {
            Vec3::ZERO // (A NaN from a degenerate configuration must not poison the pixel.)
        }
    }
}

/// What the previous vertex of a path says about the next hit's emission.
#[derive(Clone, Copy)]
struct Previous {
    /// Where the ray left from.
    point: Vec3,
    /// The BSDF density of the direction taken (per solid angle).
    pdf: f32,
    /// Whether it was a delta lobe (or the camera): emission then counts in full.
    delta: bool,
}

impl Path<'_> {
    /// The radiance along a camera ray `ray` whose first hit is `hit`.
    fn walk(&self, ray: &Ray, hit: Hit, ctx: &SampleContext, stats: &mut TraceStats) -> Vec3 {
        let scene = self.scene.scene();
        let dims = Dims::new(ctx);
        let mut l = Vec3::ZERO;
        let mut beta = Vec3::ONE;
        let mut ray = *ray;
        let mut hit = Some(hit);
        let mut media = Media::EMPTY;
        let mut prev = Previous { point: ray.origin, pdf: 0.0, delta: true };
        let mut differential = ctx.differential;
        let max_depth = self.settings.max_depth;
        let mut bounce = 0u32;
        // Surfaces passed through (alpha), bounded so no scene loops forever.
        let mut passes = 0u32;
        loop {
            let Some(h) = hit else {
                l += beta * self.escaped(&ray, &differential, prev);
                break;
            };
            let material = &scene.materials[h.material as usize];
            // Blended surfaces: stochastic coverage (the path passes with probability 1 − α).
            if material.alpha_mode == AlphaMode::Blend && passes < 64 {
                let a = alpha::alpha_at(scene, &self.texturing, &h, &ray, &differential).clamp(0.0, 1.0);
                if dims.get(bounce, ALPHA) >= a {
                    passes += 1;
                    hit = alpha::beyond(self.scene, &ray, &h, f32::INFINITY, stats);
                    hit = self.visible(&ray, hit, &differential, stats);
                    continue;
                }
            }
            let wo = -ray.dir;
            let back = h.is_back_face(ray.dir);
            // Emission (front side only, as the lights are sampled).
            let surface = material_at(scene, &self.texturing, &h, &ray, &differential);
            let emission = surface.material.emission;
            if !back && emission != Vec3::ZERO {
                let weight = match (prev.delta, self.lights.emitter_of(h.object, h.primitive)) {
                    (false, Some(e)) => {
                        let light_pdf = self.lights.pdf(e, prev.point, h.point, h.geometric_normal);
                        power_heuristic(prev.pdf, light_pdf)
                    }
                    _ => 1.0,
                };
                l += beta * emission * weight;
            }
            // Past the last bounce only the emission found by the BSDF's direction counts (with
            // next-event estimation at the vertex before, the direct light of that vertex).
            if bounce > max_depth {
                break;
            }
            // The BSDF at the hit, with normals facing the incoming ray.
            let at = bsdf_at(scene, &self.texturing, &self.shading, &h, &ray, &surface, &media);
            let bsdf = at.bsdf;
            if bsdf.has_smooth() {
                l += beta * self.direct(&h, wo, &bsdf, &dims, bounce, stats);
            }
            let Some(s) = bsdf.sample(wo, dims.get(bounce, LOBE), dims.get2(bounce, BSDF_DIR)) else { break };
            beta *= s.weight;
            if s.transmitted {
                media = at.through(&media, &h, material.ior);
            }
            prev = Previous { point: h.point, pdf: s.pdf, delta: s.delta };
            if bounce >= RR_DEPTH {
                let q = beta.max_element().min(1.0);
                if dims.get(bounce, ROULETTE) >= q {
                    break;
                }
                beta /= q;
            }
            if beta == Vec3::ZERO || !beta.is_finite() {
                break;
            }
            bounce += 1;
            ray = Ray::with_time(h.offset_origin(s.wi), s.wi, h.time);
            differential = RayDifferential::default();
            let next = self.scene.intersect(&ray, 0.0, f32::INFINITY, stats);
            hit = self.visible(&ray, next, &differential, stats);
        }
        l
    }

    /// The nearest hit that is present (past masked-out surfaces).
    #[inline]
    fn visible(&self, ray: &Ray, hit: Option<Hit>, rd: &RayDifferential, stats: &mut TraceStats) -> Option<Hit> {
        if self.alpha {
            alpha::visible(self.scene, &self.texturing, ray, rd, (hit, f32::INFINITY), false, stats)
        } else {
            hit
        }
    }

    /// The radiance of a ray that leaves the scene: the environment (MIS-weighted after a
    /// smooth bounce), or the background colour for camera rays and through delta lobes.
    fn escaped(&self, ray: &Ray, rd: &RayDifferential, prev: Previous) -> Vec3 {
        let scene = self.scene.scene();
        match (&scene.environment, &self.environment) {
            (Some(env), Some(light)) => {
                let le = self.texturing.environment(env, ray.dir, rd.dddx, rd.dddy);
                if prev.delta {
                    le
                } else {
                    le * power_heuristic(prev.pdf, light.pdf(ray.dir))
                }
            }
            _ if prev.delta => scene.background,
            _ => Vec3::ZERO,
        }
    }

    /// Next-event estimation at `h`: the delta lights, one area-light point and one
    /// environment direction, each through a shadow ray.
    fn direct(&self, h: &Hit, wo: Vec3, bsdf: &Bsdf, dims: &Dims, bounce: u32, stats: &mut TraceStats) -> Vec3 {
        let scene = self.scene.scene();
        let n = bsdf.normal();
        let mut l = Vec3::ZERO;
        for light in &scene.lights {
            if matches!(light, Light::Ambient { .. } | Light::Area { .. }) {
                continue;
            }
            let Some((wi, dist, radiance)) = incident(light, h.point) else { continue };
            let f = bsdf.eval(wo, wi);
            if f == Vec3::ZERO {
                continue;
            }
            let vis = self.unoccluded(h, wi, dist, stats);
            l += f * n.dot(wi) * radiance * (std::f32::consts::PI * vis);
        }
        if !self.lights.is_empty() {
            if let Some(s) = self.lights.sample(h.point, dims.get(bounce, LIGHT_CHOICE), dims.get2(bounce, LIGHT_POINT))
            {
                let f = bsdf.eval(wo, s.to_light);
                if f != Vec3::ZERO && s.radiance != Vec3::ZERO && s.pdf > 0.0 {
                    let vis = self.unoccluded(h, s.to_light, s.distance * (1.0 - 1e-4), stats);
                    if vis > 0.0 {
                        let w = power_heuristic(s.pdf, bsdf.pdf(wo, s.to_light));
                        l += f * s.radiance * (n.dot(s.to_light) * w * vis / s.pdf);
                    }
                }
            }
        }
        if let (Some(env), Some(light)) = (&scene.environment, &self.environment) {
            if let Some((wi, pdf)) = light.sample(dims.get2(bounce, ENV_DIR)) {
                let f = bsdf.eval(wo, wi);
                if f != Vec3::ZERO && pdf > 0.0 {
                    let vis = self.unoccluded(h, wi, f32::INFINITY, stats);
                    if vis > 0.0 {
                        let le = self.texturing.environment(env, wi, Vec3::ZERO, Vec3::ZERO);
                        let w = power_heuristic(pdf, bsdf.pdf(wo, wi));
                        l += f * le * (n.dot(wi) * w * vis / pdf);
                    }
                }
            }
        }
        l
    }

    /// The fraction of light that travels from `h` along `wi` for `dist` unblocked.
    #[inline]
    fn unoccluded(&self, h: &Hit, wi: Vec3, dist: f32, stats: &mut TraceStats) -> f32 {
        let origin = h.offset_origin(wi);
        let (dir, tmax) = if dist.is_finite() {
            let d = h.point + wi * dist - origin;
            let len = d.length();
            if len <= 0.0 {
                return 1.0;
            }
            (d / len, len)
        } else {
            (wi, f32::INFINITY)
        };
        let ray = Ray::with_time(origin, dir, h.time);
        alpha::clear(self.scene, &self.texturing, self.alpha, &ray, tmax, stats)
    }
}
