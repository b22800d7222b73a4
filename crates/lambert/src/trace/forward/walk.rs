//! One light path: a ray leaves a light ([`crate::lighting::emission`]), and every surface it
//! meets is joined to the eye ([`CameraRays::connect`]) and splatted onto the film; then the
//! BSDF sends it on.
//!
//! A light path carries the flux-like throughput β: a vertex x reached with β, whose BSDF
//! sends f(ω_eye, ω_l) of the light arriving from ω_l towards the eye, adds
//! β f |n̂_g·ω_eye| W(x) V(x) to the pixel it lands on, W the camera's importance
//! ([`crate::trace::camera::EyeConnection::importance`]) and V the visibility of the eye. The
//! point of a light itself is joined too (its emitted radiance in place of β f). Each such
//! term is an estimate of the pixel's measurement ∫ W L dA, so a pixel is the sum over all
//! paths divided by their number. Scattering multiplies β by the BSDF sample's weight; with
//! shading normals the adjoint BSDF is used (Veach 1997, §5.3): light carried from ω_l to ω
//! is weighted by |n̂_s·ω_l| |n̂_g·ω| / (|n̂_g·ω_l| |n̂_s·ω|), and a connection by
//! |n̂_s·ω_l| / |n̂_g·ω_l|, so the light tracer and the path tracer estimate the same image
//! where shading and geometric normals differ. The BSDF is the path tracer's
//! ([`crate::shading::bsdf`]), symmetric in its two directions for its smooth lobes.
//!
//! What forward tracing cannot see: a vertex whose BSDF is a delta (a mirror, glass) cannot
//! be joined to the eye, so mirrors and glass seen by the camera show no light here (the
//! light they pass on to smooth surfaces does show: caustics); emissive surfaces that are not
//! area lights start no paths.
//!
//! Depth: the path is joined to the eye at up to `max_depth` + 1 surfaces, so light reaches
//! the eye over as many bounces as in the path tracer. Russian roulette after
//! [`RR_DEPTH`] bounces acts on the throughput relative to the light's.

use super::{Counts, Splat, Splatter};
use crate::geometry::Ray;
use crate::lighting::emission::{Emission, Start};
use crate::lighting::environment::EnvironmentLight;
use crate::lighting::Lights;
use crate::math::{Vec2, Vec3};
use crate::scene::AlphaMode;
use crate::shading::{ShadingSettings, Texturing};
use crate::trace::alpha;
use crate::trace::camera::{CameraRays, EyeConnection};
use crate::trace::hit::{Hit, RayDifferential};
use crate::trace::integrator::path::RR_DEPTH;
use crate::trace::integrator::surface::{bsdf_at, material_at};
use crate::trace::integrator::whitted::Media;
use crate::trace::integrator::SampleContext;
use crate::trace::scene::{TraceScene, TraceStats};
use crate::trace::TraceSettings;
use std::f32::consts::PI;

/// The first sample dimension of a light path (the integrators' first group of four).
const FIRST_DIMENSION: u32 = crate::sampling::dimension::INTEGRATOR.next_multiple_of(4);

// The start's dimensions, in the sampler's padded groups of four: position (2), light choice,
// time; direction (2); lens point of the light's own connection (2).
const EMIT_POSITION: u32 = 0;
const EMIT_CHOICE: u32 = 2;
const TIME: u32 = 3;
const EMIT_DIRECTION: u32 = 4;
const EMIT_LENS: u32 = 8;
const START_DIMENSIONS: u32 = 12;

/// Sample dimensions each bounce draws: BSDF direction (2), lobe choice, roulette; lens
/// point (2), alpha.
pub const DIMENSIONS_PER_BOUNCE: u32 = 8;
const BSDF_DIR: u32 = 0;
const LOBE: u32 = 2;
const ROULETTE: u32 = 3;
const LENS: u32 = 4;
const ALPHA: u32 = 6;

// The start and every bounce are whole groups of four (drawn a group at a time).
const _: () = assert!(FIRST_DIMENSION.is_multiple_of(crate::sampling::sobol::PADDING_DIMENSIONS));
const _: () = assert!(START_DIMENSIONS.is_multiple_of(crate::sampling::sobol::PADDING_DIMENSIONS));
const _: () = assert!(DIMENSIONS_PER_BOUNCE.is_multiple_of(crate::sampling::sobol::PADDING_DIMENSIONS));

/// The light-tracing integrator over a built [`TraceScene`].
pub struct LightTracer<'a> {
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
    /// Where paths start.
    pub emission: Emission,
    /// Whether any material uses its coverage.
    pub alpha: bool,
}

impl<'a> LightTracer<'a> {
    /// The light tracer for `scene` (builds the light structures).
    pub fn new(
        scene: &'a TraceScene,
        shading: ShadingSettings,
        settings: TraceSettings,
        texturing: Texturing<'a>,
    ) -> Self {
        let s = scene.scene();
        let lights = Lights::new(s);
        let environment = crate::trace::integrator::environment_light(s, &texturing);
        let emission = Emission::new(s, &lights, environment.as_ref());
        Self { scene, shading, settings, texturing, lights, environment, emission, alpha: alpha::any(s) }
    }

    /// Traces the light path of `ctx` (its pixel and sample index name the path), adding its
    /// splats to `out` and its counts to `counts`.
    pub(super) fn path(
        &self,
        camera: &CameraRays,
        splatter: &Splatter,
        ctx: &mut SampleContext,
        out: &mut Vec<Splat>,
        counts: &mut Counts,
    ) {
        let mut stats = *ctx.stats;
        self.walk(camera, splatter, ctx, out, counts, &mut stats);
        *ctx.stats = stats;
    }

    fn walk(
        &self,
        camera: &CameraRays,
        splatter: &Splatter,
        ctx: &SampleContext,
        out: &mut Vec<Splat>,
        counts: &mut Counts,
        stats: &mut TraceStats,
    ) {
        let scene = self.scene.scene();
        let dims = crate::trace::integrator::GroupedDims::new(ctx);
        let start = |k: u32| dims.get(FIRST_DIMENSION + k);
        let start2 = |k: u32| Vec2::new(start(k), start(k + 1));
        let at =
            |bounce: u32, k: u32| dims.get(FIRST_DIMENSION + START_DIMENSIONS + DIMENSIONS_PER_BOUNCE * bounce + k);
        let at2 = |bounce: u32, k: u32| Vec2::new(at(bounce, k), at(bounce, k + 1));
        counts.paths += 1;
        let time = camera.time_at(start(TIME));
        let env_radiance = |d: Vec3| {
            scene
                .environment
                .as_ref()
                .map_or(Vec3::ZERO, |env| self.texturing.environment(env, d, Vec3::ZERO, Vec3::ZERO))
        };
        let environment = self.environment.as_ref().map(|l| (l, &env_radiance as &dyn Fn(Vec3) -> Vec3));
        let sample = self.emission.sample(
            scene,
            &self.lights,
            environment,
            start(EMIT_CHOICE),
            start2(EMIT_POSITION),
            start2(EMIT_DIRECTION),
        );
        let Some(emitted) = sample else { return };
        let mut seen = false;
        let mut origin = emitted.ray.origin;
        // The light's own point, seen by the eye.
        if let Start::Surface { point, normal, radiance, pdf_area } = emitted.start {
            origin = point
                + normal
                    * (crate::trace::hit::ORIGIN_OFFSET_REL * point.abs().max_element().max(self.emission.scale()));
            if let Some(c) = camera.connect(point, time, start2(EMIT_LENS), splatter.margin()) {
                let cos = normal.dot(c.to_eye);
                if cos > 0.0 {
                    let vis = self.eye_visible(origin, point, &c, time, stats);
                    if vis > 0.0 {
                        splatter.add(c.raster, radiance * (cos * c.importance * vis / pdf_area), out);
                        counts.connections += 1;
                        counts.lens_hits += f64::from(cos / PI * c.lens_solid_angle * vis);
                        seen = true;
                    }
                }
            }
        }
        let mut ray = Ray::with_time(origin, emitted.ray.dir, time);
        let none = RayDifferential::default();
        let mut beta = emitted.weight;
        let mut relative = Vec3::ONE;
        let mut first = true;
        let mut media = Media::EMPTY;
        let mut bounce = 0u32;
        let mut passes = 0u32;
        let mut hit = self.visible(&ray, self.scene.intersect(&ray, 0.0, f32::INFINITY, stats), stats);
        while let Some(h) = hit {
            let material = &scene.materials[h.material as usize];
            if material.alpha_mode == AlphaMode::Blend && passes < alpha::MAX_LAYERS {
                let a = alpha::alpha_at(scene, &self.texturing, &h, &ray, &none).clamp(0.0, 1.0);
                if at(bounce, ALPHA) >= a {
                    passes += 1;
                    hit = alpha::beyond(self.scene, &ray, &h, f32::INFINITY, stats);
                    hit = self.visible(&ray, hit, stats);
                    continue;
                }
            }
            if first {
                // A point or spot light's throughput depends on the distance it has come.
                beta = emitted.delta_weight(scene, h.point);
                first = false;
            }
            if beta == Vec3::ZERO || !beta.is_finite() {
                break;
            }
            counts.vertices += 1;
            // The BSDF, with normals facing the side the light came from.
            let wo = -ray.dir;
            let surface = material_at(scene, &self.texturing, &h, &ray, &none);
            let here = bsdf_at(scene, &self.texturing, &self.shading, &h, &ray, &surface, &media);
            let (bsdf, n, ng) = (here.bsdf, here.n, here.ng);
            let arriving = n.dot(wo).abs() / ng.dot(wo).abs();
            if bsdf.has_smooth() {
                if let Some(c) = camera.connect(h.point, time, at2(bounce, LENS), splatter.margin()) {
                    let f = bsdf.eval(c.to_eye, wo);
                    if f != Vec3::ZERO && arriving.is_finite() {
                        let vis = self.eye_visible(h.offset_origin(c.to_eye), h.point, &c, time, stats);
                        if vis > 0.0 {
                            let w = arriving * ng.dot(c.to_eye).abs() * c.importance * vis;
                            splatter.add(c.raster, beta * f * w, out);
                            counts.connections += 1;
                            counts.lens_hits += f64::from(bsdf.pdf(wo, c.to_eye) * c.lens_solid_angle * vis);
                            seen = true;
                        }
                    }
                }
            }
            if bounce >= self.settings.max_depth {
                break;
            }
            let Some(s) = bsdf.sample(wo, at(bounce, LOBE), at2(bounce, BSDF_DIR)) else { break };
            // The adjoint BSDF's shading-normal factor.
            let adjoint = arriving * ng.dot(s.wi).abs() / n.dot(s.wi).abs();
            if !adjoint.is_finite() {
                break;
            }
            let w = s.weight * adjoint;
            beta *= w;
            relative *= w;
            if s.transmitted {
                media = here.through(&media, &h, material.ior);
            }
            if bounce >= RR_DEPTH {
                let q = relative.max_element().min(1.0);
                if at(bounce, ROULETTE) >= q {
                    break;
                }
                beta /= q;
                relative /= q;
            }
            if beta == Vec3::ZERO || !beta.is_finite() {
                break;
            }
            bounce += 1;
            ray = Ray::with_time(h.offset_origin(s.wi), s.wi, time);
            hit = self.visible(&ray, self.scene.intersect(&ray, 0.0, f32::INFINITY, stats), stats);
        }
        if seen {
            counts.seen += 1;
        }
    }

    /// The nearest hit that is present (past masked-out surfaces).
    #[inline]
    fn visible(&self, ray: &Ray, hit: Option<Hit>, stats: &mut TraceStats) -> Option<Hit> {
        if self.alpha {
            let none = RayDifferential::default();
            alpha::visible(self.scene, &self.texturing, ray, &none, (hit, f32::INFINITY), false, stats)
        } else {
            hit
        }
    }

    /// The fraction of light leaving `point` (from `origin`, just off its surface) that
    /// reaches the eye of connection `c`: the segment up to the near plane must be clear (what
    /// is nearer the eye is clipped away for camera rays too).
    #[inline]
    fn eye_visible(&self, origin: Vec3, point: Vec3, c: &EyeConnection, time: f32, stats: &mut TraceStats) -> f32 {
        let tmax = c.span - (origin - point).length();
        if tmax <= 0.0 {
            return 1.0;
        }
        let ray = Ray::with_time(origin, c.to_eye, time);
        alpha::clear(self.scene, &self.texturing, self.alpha, &ray, tmax, stats)
    }
}
