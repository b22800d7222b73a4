//! Forward ray tracing (notes: "Forward Ray Tracing: compute all rays from light source —
//! wastes a ton of computation as not many make it to eyepoint"), as light tracing: paths
//! start at the lights ([`walk`]), and instead of waiting for the few that would enter the
//! eye by chance, every vertex is joined to the eye and splatted onto the film, so the
//! estimate converges to the path tracer's image (the backward tracer's) where both can see.
//! The render counts what the notes argue from: the fraction of light paths that reach the
//! eye at all (`light paths seen`), and the chance that a path traced forward without
//! connections would enter a lens of the camera's aperture (`light paths entering the lens`,
//! the expected number of lens hits per path: 0 for a pinhole).
//!
//! The frame: `spp` × width × height light paths for the whole image (so a crop is the
//! window of the whole image's render), path j of sample index s drawing its random numbers
//! as the camera sample s of pixel (j mod width, j div width) would. Sample indices are
//! traced in order, each one's paths in parallel chunks, and the chunks' splats are added to
//! the film in chunk order, so the image is bit-identical for any thread count; with a
//! `time_limit`, sample indices are traced in doubling passes as the backward renderers do
//! ([`crate::trace::render`]). A pixel is the sum of its splats over the number of paths.
//! Splats follow the `filter` setting: the pixel containing the point for the pixel box,
//! else every pixel within the filter's radius, weighted by the filter normalised to
//! integrate to 1.
//!
//! What the camera sees directly of the background (the background colour, or the
//! environment map) and the outputs other than colour come from camera rays, through the same
//! frame loop as the other integrators: a light path cannot reach a direction at infinity.

mod walk;

pub use walk::LightTracer;

use super::camera::CameraRays;
use super::integrator::{Integrator, SampleContext};
use super::scene::{TraceScene, TraceStats};
use crate::camera::Projection;
use crate::film::Film;
use crate::frame::Frame;
use crate::geometry::Ray;
use crate::math::Vec3;
use crate::progress::Progress;
use crate::sampling::Filter;
use crate::scene::Scene;
use crate::stats::Stat;
use rayon::prelude::*;

/// Light paths per parallel work item.
const CHUNK: usize = 1024;

/// Chunks traced before their splats are added to the film.
const BATCH: usize = 256;

/// One contribution to one pixel (an index of the window, row-major).
#[derive(Clone, Copy, Debug)]
pub(super) struct Splat {
    pixel: u32,
    color: Vec3,
}

/// What the light paths did, summed.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Counts {
    /// Paths traced.
    pub paths: u64,
    /// Paths with at least one vertex joined to the eye.
    pub seen: u64,
    /// Surface vertices.
    pub vertices: u64,
    /// Vertices joined to the eye.
    pub connections: u64,
    /// Expected lens hits of the paths traced forward without connections.
    pub lens_hits: f64,
}

impl std::ops::AddAssign for Counts {
    fn add_assign(&mut self, o: Self) {
        self.paths += o.paths;
        self.seen += o.seen;
        self.vertices += o.vertices;
        self.connections += o.connections;
        self.lens_hits += o.lens_hits;
    }
}

/// Turns a point of the window into weighted pixel contributions.
pub(super) struct Splatter {
    /// The filter, or `None` for the pixel box.
    filter: Option<Filter>,
    /// 1 / ∫ f.
    norm: f32,
    /// The window: columns, rows.
    window: (std::ops::Range<u32>, std::ops::Range<u32>),
    /// The image width when its left and right edges meet (a spherical camera, or a
    /// cylindrical one of 360°): a filter's pixels beyond one edge are those at the other, as
    /// the camera samples drawn there by the other renderers land.
    wrap: Option<i64>,
}

impl Splatter {
    fn new(frame: &Frame) -> Self {
        let region = frame.film.region();
        let window = (region.x..region.x1(), region.y..region.y1());
        let wrap = match frame.camera.projection {
            Projection::Spherical { .. } => Some(i64::from(frame.film.width)),
            Projection::Cylindrical { hfov_deg, .. } if hfov_deg >= 360.0 => Some(i64::from(frame.film.width)),
            _ => None,
        };
        if frame.sampling.filter.is_pixel_box() {
            return Self { filter: None, norm: 1.0, window, wrap };
        }
        let filter = Filter::new(&frame.sampling.filter);
        // ∫ f by the midpoint rule over its square (f is smooth, or a box).
        let (r, n) = (filter.radius(), 512);
        let h = 2.0 * r / n as f32;
        let sum: f64 = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| f64::from(filter.eval(-r + (i as f32 + 0.5) * h, -r + (j as f32 + 0.5) * h)))
            .sum();
        let integral = (sum * f64::from(h * h)) as f32;
        let norm = if integral > 0.0 { 1.0 / integral } else { 0.0 };
        Self { filter: Some(filter), norm, window, wrap }
    }

    /// How far beyond the image a point still weighs on its pixels: the filter's radius
    /// less the half pixel to the border pixels' centres.
    #[inline]
    pub(super) fn margin(&self) -> f32 {
        self.filter.as_ref().map_or(0.0, |f| (f.radius() - 0.5).max(0.0))
    }

    /// Adds `color` landing at window position `raster` to the pixels it weighs on.
    #[inline]
    pub(super) fn add(&self, raster: [f32; 2], color: Vec3, out: &mut Vec<Splat>) {
        if !color.is_finite() || color == Vec3::ZERO {
            return;
        }
        let (wx, wy) = &self.window;
        let wrap = self.wrap;
        let mut push = |x: i64, y: i64, c: Vec3| {
            let x = wrap.map_or(x, |w| x.rem_euclid(w.max(1)));
            if x >= i64::from(wx.start) && x < i64::from(wx.end) && y >= i64::from(wy.start) && y < i64::from(wy.end) {
                let i = (y - i64::from(wy.start)) * i64::from(wx.len() as u32) + (x - i64::from(wx.start));
                out.push(Splat { pixel: i as u32, color: c });
            }
        };
        let Some(filter) = &self.filter else {
            push(raster[0].floor() as i64, raster[1].floor() as i64, color);
            return;
        };
        let r = filter.radius();
        let [x, y] = raster;
        for py in (y - 0.5 - r).ceil() as i64..=(y - 0.5 + r).floor() as i64 {
            for px in (x - 0.5 - r).ceil() as i64..=(x - 0.5 + r).floor() as i64 {
                let w = filter.eval(px as f32 + 0.5 - x, py as f32 + 0.5 - y) * self.norm;
                if w != 0.0 {
                    push(px, py, color * w);
                }
            }
        }
    }
}

/// What the eye sees of the background, for the camera-ray pass: every surface is black.
struct Background<'a> {
    scene: &'a TraceScene,
    texturing: crate::shading::Texturing<'a>,
}

impl Integrator for Background<'_> {
    fn scene(&self) -> &Scene {
        self.scene.scene()
    }

    fn radiance(&self, _: &Ray, _: &super::hit::Hit, _: &mut SampleContext) -> Vec3 {
        Vec3::ZERO
    }

    fn background(&self, ray: &Ray, rd: &super::hit::RayDifferential) -> Vec3 {
        super::integrator::background(self.scene.scene(), &self.texturing, ray, rd)
    }
}

/// Progress that goes nowhere but passes a stop on (for the camera-ray pass, after the light
/// paths have reported the render's progress).
struct Quiet<'a>(&'a dyn Progress);

impl Progress for Quiet<'_> {
    fn advance(&self, _: u64, _: u64) {}

    fn cancelled(&self) -> bool {
        self.0.cancelled()
    }
}

/// A note for scenes whose infinite planes directional lights or the environment light: their
/// rays start on a disk around the scene's bounds (a plane counts with its drawn square), so
/// beyond it the plane stays dark here, unlike in the backward tracers.
fn unbounded_note(scene: &Scene) -> Option<String> {
    let infinite = scene.environment.is_some()
        || scene.lights.iter().any(|l| matches!(l, crate::scene::Light::Directional { .. }));
    let plane = scene
        .objects
        .iter()
        .find(|o| matches!(o.geometry, crate::scene::Geometry::Shape(crate::geometry::Shape::Plane { .. })))?;
    infinite.then(|| {
        format!(
            "light tracing: directional lights and the environment reach the scene's bounds only; the infinite plane '{}' is lit by them within its size ({} units) and dark beyond it",
            plane.name,
            match plane.geometry {
                crate::scene::Geometry::Shape(crate::geometry::Shape::Plane { size, .. }) => size,
                _ => 0.0,
            }
        )
    })
}

/// Renders one frame of `scene` by light tracing with `tracer`.
pub(crate) fn render(scene: &TraceScene, frame: &Frame, tracer: &LightTracer) -> Film {
    let clock = std::time::Instant::now();
    let (film_settings, sampling) = (frame.film, frame.sampling);
    let camera = CameraRays::new(frame.camera, film_settings.width, film_settings.height);
    let splatter = Splatter::new(frame);
    let width = film_settings.width;
    let ids = film_settings.width as usize * film_settings.height as usize;
    let region = film_settings.region();
    let mut sums = vec![[0f64; 3]; region.width as usize * region.height as usize];
    let mut counts = Counts::default();
    let mut stats = TraceStats::default();
    let total = u64::from(sampling.spp) * ids as u64;
    let sampler = sampling.sampler();
    // The paths of sample index s, added to the sums.
    let chunks = ids.div_ceil(CHUNK);
    let mut trace_sample = |s: u32| {
        // Batches of chunks bound the splats held at once; the order they are added in is the
        // chunks' whatever the batches are.
        for batch in (0..chunks).step_by(BATCH) {
            let parts: Vec<(Vec<Splat>, Counts, TraceStats)> = (batch..(batch + BATCH).min(chunks))
                .into_par_iter()
                .map(|c| {
                    let (mut out, mut counts, mut stats) = (Vec::new(), Counts::default(), TraceStats::default());
                    if frame.progress.cancelled() {
                        return (out, counts, stats); // The render returns Error::Cancelled.
                    }
                    for j in c * CHUNK..((c + 1) * CHUNK).min(ids) {
                        let pixel = [(j % width as usize) as u32, (j / width as usize) as u32];
                        let mut ctx = SampleContext {
                            pixel,
                            sample: s,
                            seed: sampling.seed,
                            sampler,
                            keys: crate::sampling::sobol::SobolKeys::new(sampling.seed, pixel),
                            stats: &mut stats,
                            differential: super::hit::RayDifferential::default(),
                        };
                        tracer.path(&camera, &splatter, &mut ctx, &mut out, &mut counts);
                    }
                    (out, counts, stats)
                })
                .collect();
            for (splats, c, t) in parts {
                for sp in splats {
                    let sum = &mut sums[sp.pixel as usize];
                    sum[0] += f64::from(sp.color.x);
                    sum[1] += f64::from(sp.color.y);
                    sum[2] += f64::from(sp.color.z);
                }
                counts += c;
                stats += t;
            }
        }
        let done = u64::from(s + 1) * ids as u64;
        frame.progress.advance(done, total);
    };
    let mut reached = 0;
    if sampling.time_limit > 0.0 {
        let budget = f64::from(sampling.time_limit);
        while reached < sampling.spp && !frame.progress.cancelled() {
            let n = reached.max(1).min(sampling.spp - reached);
            let elapsed = clock.elapsed().as_secs_f64();
            if reached > 0 && elapsed + elapsed / f64::from(reached) * f64::from(n) > budget {
                break; // This pass is predicted to overrun the time limit.
            }
            (reached..reached + n).for_each(&mut trace_sample);
            reached += n;
        }
    } else {
        (0..sampling.spp).for_each(&mut trace_sample);
        reached = sampling.spp;
    }
    let paths = (f64::from(reached) * ids as f64).max(1.0);
    let light: Vec<Vec3> =
        sums.iter().map(|s| Vec3::new((s[0] / paths) as f32, (s[1] / paths) as f32, (s[2] / paths) as f32)).collect();

    // The background and the other outputs, from camera rays at the sample count reached.
    let s = scene.scene();
    let sees_background = s.environment.is_some() || s.background != Vec3::ZERO;
    let mut film = if sees_background || !film_settings.aovs.is_empty() {
        let camera_sampling = crate::sampling::SamplingSettings { spp: reached.max(1), time_limit: 0.0, ..*sampling };
        let quiet = Quiet(frame.progress);
        let camera_frame = Frame { sampling: &camera_sampling, progress: &quiet, ..*frame };
        let background = Background { scene, texturing: frame.texturing };
        let mut film = super::render::render(scene, &camera_frame, &background);
        for (c, l) in film.color.pixels_mut().iter_mut().zip(&light) {
            *c += *l;
        }
        film
    } else {
        let aovs = crate::film::AovPlanes::new(&[], region.width, region.height);
        Film::new(film_settings, light, aovs)
    };
    if let Some(note) = unbounded_note(s) {
        film.log.push(note);
    }
    film.stats.set(Stat::TraceShadeMs, clock.elapsed().as_secs_f64() * 1e3);
    film.stats.set(Stat::SamplesPerPixel, f64::from(reached));
    film.stats.set(Stat::LightPaths, counts.paths as f64);
    film.stats.set(Stat::LightPathsSeen, counts.seen as f64 / (counts.paths.max(1) as f64));
    film.stats.set(Stat::LightPathVertices, counts.vertices as f64);
    film.stats.set(Stat::EyeConnections, counts.connections as f64);
    film.stats.set(Stat::LensHits, counts.lens_hits / (counts.paths.max(1) as f64));
    // The camera rays' counts (when there was a camera pass) plus the light paths'.
    let t = &stats;
    for (stat, v) in [
        (Stat::NodesVisited, t.traversal.nodes_visited),
        (Stat::PrimitiveTests, t.traversal.prims_tested),
        (Stat::ObjectTests, t.object_tests),
    ] {
        let before = film.stats.get(stat).unwrap_or(0.0);
        film.stats.set(stat, before + v as f64);
    }
    film
}
