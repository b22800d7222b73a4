//! The ray tracer's frame loop, shared by every integrator: tiles, samples, primary rays,
//! seeding, progress and film accumulation. An [`Integrator`] only says what radiance a
//! primary ray brings back; everything else about a frame is here, once.
//!
//! Primary rays: the image is cut into 4×4-pixel tiles, and each sample index of a tile's
//! pixels goes through the scene as one frustum packet ([`TraceScene::intersect_packet`]),
//! which finds the hits ray-by-ray queries would (tiles whose rays straddle a direction
//! sign, and non-BVH accelerators, are traced ray by ray). When the `traversal_cost` output
//! is asked for, every primary ray is traced alone, so the heat map shows each ray's own
//! cost; the `--stats` node counts then count per ray, otherwise per packet.
//!
//! Outputs follow the rasterizer's definitions: colour, normals and albedo are averages over
//! a pixel's samples; depth (the window depth of the hit through the camera's projection),
//! z_eye, distance and the ids come from the sample nearest the pixel centre. The extra
//! `traversal_cost` AOV sums node visits and primitive tests of the pixel's primary rays.
//! For analytic shapes `primitive_id` is the shape's face (the box's 0..6, else 0), not a
//! triangle of the tessellation the rasterizer draws.
//! `overdraw` is 1 where a primary ray hit (a ray tracer paints each sample once) and
//! `depth_precision` is +∞ (there is no depth buffer).
//!
//! Bands of four rows are rendered in parallel; every pixel is a pure function of the scene,
//! the settings and (for integrators that sample) the seed, pixel and sample index, so the
//! image is bit-identical for any thread count.

use super::accel::packet::{Spans, SIZE as PACKET, TILE};
use super::camera::CameraRays;
use super::hit::{Hit, RayDifferential};
use super::integrator::{Integrator, SampleContext};
use super::pixels::{AovSum, ColorSum};
use super::scene::{TraceScene, TraceStats};
use crate::film::{Aov, AovPlanes, Film, PixelSample};
use crate::frame::Frame;
use crate::geometry::Ray;
use crate::math::{Mat4, Vec2, Vec3};
use crate::sampling::pattern::open_offsets;
use crate::sampling::sobol::SobolKeys;
use crate::sampling::{sample_offsets, Filter, Sampler};
use crate::scene::Scene;
use crate::shading::{TexPoint, Texturing};
use crate::stats::{RenderStats, Stat};
use crate::texture::Footprint;
use rayon::prelude::*;
use std::borrow::Cow;
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};

/// Renders one frame of `scene` through `integrator`; the statistics of the frame go to the
/// film (those of the acceleration build are the caller's).
///
/// Without a time limit every band of four rows takes all its samples at once and is
/// resolved (no per-pixel state outlives the band). With `time_limit`, the frame is
/// rendered in passes of sample indices 0, 1, 2..4, 4..8, … (doubling, so the counts reached
/// are powers of two, where Sobol points are best stratified) over the whole window, with
/// every pixel's sums kept between passes; before each pass after the first, the pass's time
/// is predicted as its sample count times the mean time per sample so far, and the render
/// stops when that would overrun the budget (or when `spp` is reached). Every pixel then has
/// the same count n, and the image is the render with `spp` = n, bit for bit.
pub(crate) fn render<I: Integrator>(scene: &TraceScene, frame: &Frame, integrator: &I) -> Film {
    let clock = std::time::Instant::now();
    let (camera, film_settings, sampling) = (frame.camera, frame.film, frame.sampling);
    let rays = CameraRays::new(camera, film_settings.width, film_settings.height);
    let (width, height) = (film_settings.width as usize, film_settings.height as usize);
    // The window rendered (the crop, or the whole image), through the whole image's 4×4
    // tiles that it touches: a crop's packets are the whole image's, so are its hits.
    let region = film_settings.region();
    let (rx, ry) = (region.x as usize..region.x1() as usize, region.y as usize..region.y1() as usize);
    let spp = sampling.spp;
    let filter = Filter::new(&sampling.filter);
    let mut tracer = Tracer {
        scene,
        frame,
        integrator,
        view: View {
            clip_from_world: camera.clip_from_world(film_settings.aspect()),
            camera_from_world: camera.camera_from_world().matrix(),
            panoramic: camera.projection.is_panoramic().then(|| camera.projection.near_far()),
        },
        // Primary rays go through the scene as frustum packets of 4×4-pixel tiles (one
        // sample index at a time), unless the traversal-cost output asks for each ray's own
        // cost. (A lens's rays leave different points, and a panorama's fan over more than a
        // frustum: they are traced one by one.)
        packets: !film_settings.aovs.contains(&Aov::TraversalCost)
            && !rays.has_lens()
            && !rays.moves()
            && !rays.is_panoramic(),
        rays,
        size: (width, height),
        window: (rx.clone(), ry.clone()),
        want_aovs: !film_settings.aovs.is_empty(),
        alpha: super::alpha::any(scene.scene()),
        sampler: sampling.sampler(),
        pixel_box: sampling.filter.is_pixel_box(),
        filter,
        shared: Vec::new(),
        done: AtomicU64::new(0),
        total: u64::from(spp) * rx.len() as u64 * ry.len() as u64,
    };
    if sampling.pattern.is_shared(spp) {
        tracer.shared = tracer.positions(sample_offsets(sampling.pattern, spp, sampling.seed, 0, 0));
    }
    let tracer = &tracer;
    let bands = ry.start / TILE..ry.end.div_ceil(TILE);
    let (resolved, reached): (Vec<Resolved>, u32) = if sampling.time_limit > 0.0 {
        let budget = f64::from(sampling.time_limit);
        let mut state: Vec<Band> = bands.map(|b| tracer.band(b)).collect();
        let mut reached = 0;
        while reached < spp && !frame.progress.cancelled() {
            let n = reached.max(1).min(spp - reached);
            let elapsed = clock.elapsed().as_secs_f64();
            if reached > 0 && elapsed + elapsed / f64::from(reached) * f64::from(n) > budget {
                break; // This pass is predicted to overrun the time limit.
            }
            state.par_iter_mut().for_each(|b| tracer.trace(b, reached..reached + n));
            reached += n;
        }
        (state.into_par_iter().map(|b| tracer.resolve(b)).collect(), reached)
    } else {
        let resolved = bands
            .into_par_iter()
            .map(|b| {
                let mut band = tracer.band(b);
                tracer.trace(&mut band, 0..spp);
                tracer.resolve(band)
            })
            .collect();
        (resolved, spp)
    };

    let mut total = TraceStats::default();
    let mut color = Vec::with_capacity(rx.len() * ry.len());
    let mut aovs = AovPlanes::new(&film_settings.aovs, region.width, region.height);
    if tracer.want_aovs {
        let band_rows: Vec<usize> = resolved.iter().map(|r| r.colors.len() / rx.len()).collect();
        for (rows, r) in aovs.bands(&band_rows).iter_mut().zip(&resolved) {
            for (i, s) in r.samples.iter().enumerate() {
                rows.set(i, s);
            }
        }
    }
    for r in resolved {
        color.extend(r.colors);
        total += r.stats;
    }
    let mut stats = RenderStats::default();
    stats.set(Stat::TraceShadeMs, clock.elapsed().as_secs_f64() * 1e3);
    stats.set(Stat::SamplesPerPixel, f64::from(reached));
    stats.set(Stat::NodesVisited, total.traversal.nodes_visited as f64);
    stats.set(Stat::PrimitiveTests, total.traversal.prims_tested as f64);
    stats.set(Stat::ObjectTests, total.object_tests as f64);
    stats.set(Stat::VolumeTests, total.volume_tests as f64);
    stats.set(Stat::VolumeRejects, total.volume_rejects as f64);
    let mut film = Film::new(film_settings, color, aovs);
    film.stats = stats;
    film
}

/// What every band's work reads: the scene, the frame, the camera rays, the window, the
/// sample positions shared by every pixel (for patterns that are) and the progress count.
struct Tracer<'a, I> {
    scene: &'a TraceScene,
    frame: &'a Frame<'a>,
    integrator: &'a I,
    view: View,
    packets: bool,
    rays: CameraRays,
    /// The whole image's size.
    size: (usize, usize),
    /// The columns and rows rendered.
    window: (Range<usize>, Range<usize>),
    want_aovs: bool,
    alpha: bool,
    sampler: Sampler,
    filter: Filter,
    /// Whether the filter is the box over the pixel (the pattern's points, unit weights).
    pixel_box: bool,
    /// Every pixel's sample positions, when the pattern is shared (else empty).
    shared: Vec<Position>,
    /// Samples × pixels of the window traced so far, and in all.
    done: AtomicU64,
    total: u64,
}

/// One sample's position in its pixel (from the pixel's top-left corner, snapped to
/// [`SAMPLE_GRID`]), its filter weight, and its squared distance from the pixel centre in
/// sample-grid units (which sample's depth and ids the pixel reports).
#[derive(Clone, Copy)]
struct Position {
    at: [f32; 2],
    weight: f32,
    centre_distance: i64,
}

/// A band of four rows of the tiles the window touches, and its pixels' sums.
struct Band {
    rows: Range<usize>,
    columns: Range<usize>,
    color: Vec<ColorSum>,
    aov: Vec<AovSum>,
    stats: TraceStats,
}

/// A band's pixels of the window: colours, AOV records (when asked for) and its counters.
struct Resolved {
    colors: Vec<Vec3>,
    samples: Vec<PixelSample>,
    stats: TraceStats,
}

impl<I: Integrator> Tracer<'_, I> {
    /// Band `band` (rows 4·band ..), every sum zero.
    fn band(&self, band: usize) -> Band {
        let (width, height) = self.size;
        let rows = band * TILE..((band + 1) * TILE).min(height);
        let columns = self.window.0.start / TILE * TILE..self.window.0.end.next_multiple_of(TILE).min(width);
        let n = rows.len() * columns.len();
        let aov = if self.want_aovs { vec![AovSum::default(); n] } else { Vec::new() };
        Band { rows, columns, color: vec![ColorSum::default(); n], aov, stats: TraceStats::default() }
    }

    /// The positions of pattern points `offsets` (in [0, 1)²): the points themselves for the
    /// pixel box, else warped through the filter (centred on the pixel), with the weights.
    fn positions(&self, offsets: Vec<[f32; 2]>) -> Vec<Position> {
        let half = (SAMPLE_GRID * 0.5) as i64;
        let position = |at: [f32; 2], weight: f32| {
            let at = at.map(|v| (v * SAMPLE_GRID).floor() / SAMPLE_GRID);
            let (dx, dy) = ((at[0] * SAMPLE_GRID) as i64 - half, (at[1] * SAMPLE_GRID) as i64 - half);
            Position { at, weight, centre_distance: dx * dx + dy * dy }
        };
        offsets
            .into_iter()
            .map(|u| {
                if self.pixel_box {
                    position(u, 1.0)
                } else {
                    let f = self.filter.sample(u);
                    position([0.5 + f.offset[0], 0.5 + f.offset[1]], f.weight)
                }
            })
            .collect()
    }

    /// The positions of samples `samples` of pixel (x, y).
    fn pixel_positions(&self, x: usize, y: usize, samples: Range<u32>) -> Cow<'_, [Position]> {
        if !self.shared.is_empty() {
            return Cow::Borrowed(&self.shared[samples.start as usize..samples.end as usize]);
        }
        let s = self.frame.sampling;
        let (x, y) = (x as u32, y as u32);
        let offsets = open_offsets(s.pattern, s.seed, x, y, samples.clone()).unwrap_or_else(|| {
            let mut all = sample_offsets(s.pattern, s.spp, s.seed, x, y);
            all.truncate(samples.end as usize);
            all.drain(..samples.start as usize);
            all
        });
        Cow::Owned(self.positions(offsets))
    }

    /// Adds samples `samples` of every pixel of `band` to its sums.
    fn trace(&self, band: &mut Band, samples: Range<u32>) {
        let (scene, frame, rays) = (self.scene, self.frame, &self.rays);
        let (rx, ry) = &self.window;
        let band_width = band.columns.len();
        let in_window = band.rows.clone().filter(|y| ry.contains(y)).count() as u64;
        for x0 in band.columns.clone().step_by(TILE) {
            if frame.progress.cancelled() {
                continue; // The render returns Error::Cancelled (render.rs).
            }
            let pixels: Vec<(usize, usize)> =
                band.rows.clone().flat_map(|y| (x0..(x0 + TILE).min(band.columns.end)).map(move |x| (x, y))).collect();
            let positions: Vec<Cow<[Position]>> =
                pixels.iter().map(|&(x, y)| self.pixel_positions(x, y, samples.clone())).collect();
            // The pixels' Sobol keys (they do not depend on the sample index).
            let seed = frame.sampling.seed;
            let keys: Vec<SobolKeys> =
                pixels.iter().map(|&(x, y)| SobolKeys::new(seed, [x as u32, y as u32])).collect();
            for (k, s) in samples.clone().enumerate() {
                // This sample's rays of the tile's pixels.
                let mut spans = Spans::uniform(0.0, 0.0);
                let mut tile_rays = [Ray::new(Vec3::ZERO, Vec3::Z); PACKET];
                let n = pixels.len();
                for (p, &(x, y)) in pixels.iter().enumerate() {
                    let [ox, oy] = positions[p][k].at;
                    let at = [x as f32 + ox, y as f32 + oy];
                    let (ray, tmin, tmax) =
                        rays.sample(self.sampler, self.frame.sampling.seed, [x as u32, y as u32], s, at);
                    (tile_rays[p], spans.tmin[p], spans.tmax[p]) = (ray, tmin, tmax);
                }
                let order: [usize; PACKET] = std::array::from_fn(|i| i);
                let mut hits = [None; PACKET];
                let traced = self.packets
                    && scene.intersect_packet(&tile_rays[..n], &order[..n], &spans, &mut hits, &mut band.stats);
                for (p, &(x, y)) in pixels.iter().enumerate() {
                    let ray = &tile_rays[p];
                    let (hit, cost) = if traced {
                        (hits[p].take(), 0.0)
                    } else {
                        let mut primary = TraceStats::default();
                        let hit = scene.intersect(ray, spans.tmin[p], spans.tmax[p], &mut primary);
                        band.stats += primary;
                        (hit, primary.cost() as f32)
                    };
                    let pos = positions[p][k];
                    let differential = rays.differential(x as f32 + pos.at[0], y as f32 + pos.at[1]);
                    let hit = if self.alpha {
                        let (texturing, tmax) = (&frame.texturing, spans.tmax[p]);
                        let h = (hit, tmax);
                        super::alpha::visible(scene, texturing, ray, &differential, h, false, &mut band.stats)
                    } else {
                        hit
                    };
                    let mut ctx = SampleContext {
                        pixel: [x as u32, y as u32],
                        sample: s,
                        seed: frame.sampling.seed,
                        sampler: self.sampler,
                        keys: keys[p],
                        stats: &mut band.stats,
                        differential,
                    };
                    let primary = Primary { ray, hit, cost, tmax: spans.tmax[p] };
                    let smp = primary_sample(self.integrator, scene, frame, &self.view, primary, &mut ctx);
                    let i = (y - band.rows.start) * band_width + (x - band.columns.start);
                    band.color[i].add(smp.color, pos.weight);
                    if self.want_aovs {
                        band.aov[i].add(&smp, pos.weight, pos.centre_distance);
                    }
                }
            }
            let columns = (x0..x0 + TILE).filter(|x| rx.contains(x)).count() as u64;
            let d = columns * in_window * samples.len() as u64;
            let done = self.done.fetch_add(d, Ordering::Relaxed) + d;
            frame.progress.advance(done, self.total);
        }
    }

    /// The window's pixels of `band`, resolved.
    fn resolve(&self, band: Band) -> Resolved {
        let (rx, ry) = &self.window;
        let band_width = band.columns.len();
        let mut colors = Vec::with_capacity(rx.len() * TILE);
        let mut samples = Vec::new();
        for y in band.rows.clone().filter(|y| ry.contains(y)) {
            for x in rx.clone() {
                let i = (y - band.rows.start) * band_width + (x - band.columns.start);
                let color = band.color[i].resolve();
                colors.push(color);
                if self.want_aovs {
                    samples.push(band.aov[i].resolve(color));
                }
            }
        }
        Resolved { colors, samples, stats: band.stats }
    }
}

impl SampleContext<'_> {
    /// The sampler's value of this sample in `dimension` (at least
    /// [`crate::sampling::dimension::INTEGRATOR`] for an integrator's own numbers), in [0, 1).
    #[inline]
    pub fn sample_1d(&self, dimension: u32) -> f32 {
        match self.sampler {
            Sampler::Sobol => self.keys.sample(self.sample, dimension),
            other => other.sample(self.seed, self.pixel, self.sample, dimension),
        }
    }

    /// With the Sobol sampler, this sample's padded group of four dimensions from `first` (a
    /// multiple of 4): one index shuffle for the group, and
    /// [`crate::sampling::sobol::SobolGroup::sample`] of each of its dimensions equals
    /// [`SampleContext::sample_1d`]. `None` for the other samplers (draw their dimensions one
    /// by one).
    #[inline]
    pub fn sobol_group(&self, first: u32) -> Option<crate::sampling::sobol::SobolGroup> {
        use crate::sampling::sobol::PADDING_DIMENSIONS;
        debug_assert!(first.is_multiple_of(PADDING_DIMENSIONS), "groups start at multiples of 4");
        match self.sampler {
            Sampler::Sobol => Some(self.keys.group(self.sample, first / PADDING_DIMENSIONS)),
            _ => None,
        }
    }

    /// The sampler's values of this sample in `dimension` and `dimension + 1`, a point of
    /// [0, 1)² for a 2-D warp (see [`Sampler::sample_2d`] for the best-stratified pairs).
    #[allow(dead_code, reason = "for sampling integrators (distributed and path tracing)")]
    #[inline]
    pub fn sample_2d(&self, dimension: u32) -> Vec2 {
        Vec2::new(self.sample_1d(dimension), self.sample_1d(dimension + 1))
    }
}

/// Subdivisions of a pixel that sample positions snap to: the rasterizer's subpixel grid
/// (`raster::edge::SUBPIXEL_BITS` = 8 fractional bits, truncated), so both pipelines
/// sample exactly the same points.
pub const SAMPLE_GRID: f32 = 256.0;

/// The camera's matrices, for the depth outputs.
struct View {
    clip_from_world: Mat4,
    camera_from_world: Mat4,
    /// A panoramic camera's (near, far): its depth is the NDC depth of the distance along
    /// the ray (`camera::projection::ndc_depth`), as a perspective camera's on its axis.
    panoramic: Option<(f32, f32)>,
}

/// A primary ray, its nearest visible hit (past masked-out surfaces), the traversal cost of
/// finding it and the ray's far end.
struct Primary<'r> {
    ray: &'r Ray,
    hit: Option<Hit>,
    cost: f32,
    tmax: f32,
}

/// The primary sample of a primary ray. Its outputs other than colour describe the nearest
/// surface that is not blended (the rasterizer's definition: blended surfaces are drawn
/// into the colour only).
fn primary_sample<I: Integrator>(
    integrator: &I,
    scene: &TraceScene,
    frame: &Frame,
    view: &View,
    Primary { ray, hit, cost, tmax }: Primary,
    ctx: &mut SampleContext,
) -> PixelSample {
    let background = |ctx: &SampleContext| PixelSample {
        traversal_cost: cost,
        ..PixelSample::background(integrator.background(ray, &ctx.differential))
    };
    let Some(hit) = hit else { return background(ctx) };
    let color = integrator.radiance(ray, &hit, ctx);
    if frame.film.aovs.is_empty() {
        // Only the colour is read: skip the outputs' normals, depths and lookups.
        return PixelSample { color, ..PixelSample::background(Vec3::ZERO) };
    }
    let blended = integrator.scene().materials[hit.material as usize].alpha_mode == crate::scene::AlphaMode::Blend;
    let hit = if blended && !frame.film.aovs.is_empty() {
        let opaque =
            super::alpha::visible(scene, &frame.texturing, ray, &ctx.differential, (Some(hit), tmax), true, ctx.stats);
        match opaque {
            Some(h) => h,
            None => return PixelSample { color, ..background(ctx) },
        }
    } else {
        hit
    };
    let material = &integrator.scene().materials[hit.material as usize];
    // The textured normal, albedo and MIP level are only AOVs: skip their lookups without.
    let at = (Texturing::reads(material) && !frame.film.aovs.is_empty())
        .then(|| tex_point(integrator.scene(), &hit, ray, &ctx.differential));
    let n = lit_normal(integrator.scene(), &frame.texturing, frame.shading.mode, &hit, ray, at.as_ref());
    let (albedo, mip_level) = if let Some(at) = at {
        let sm = frame.texturing.surface(material, hit.vertex_color, &at);
        (sm.diffuse, frame.texturing.lod(material, &at).map_or(f32::NEG_INFINITY, |l| l.max(0.0)))
    } else {
        (material.diffuse * hit.vertex_color, f32::NEG_INFINITY)
    };
    let clip = view.clip_from_world * hit.point.extend(1.0);
    let p_eye = view.camera_from_world.transform_point3(hit.point);
    let z_ndc = match view.panoramic {
        Some((near, far)) => crate::camera::projection::ndc_depth(p_eye.length(), near, far),
        None => clip.z / clip.w,
    };
    PixelSample {
        color,
        depth: (z_ndc + 1.0) * 0.5,
        z_eye: p_eye.z,
        distance: p_eye.length(),
        n_world: n,
        n_camera: view.camera_from_world.transform_vector3(n).normalize_or(Vec3::ZERO),
        albedo,
        object: hit.object,
        material: hit.material,
        primitive: hit.primitive,
        overdraw: 1.0,
        depth_precision: f32::INFINITY,
        traversal_cost: cost,
        mip_level,
        sample_count: 1.0,
        variance: Vec3::ZERO,
    }
}

/// The shading normal at `hit` seen along `ray`, as both renderers light it
/// ([`Hit::lit_normal`]), then perturbed by the material's bump and normal maps at `at` (the
/// hit's texture position, `None` when the material reads no texture).
#[inline]
pub(crate) fn lit_normal(
    scene: &Scene,
    texturing: &Texturing,
    mode: crate::shading::ShadingMode,
    hit: &Hit,
    ray: &Ray,
    at: Option<&TexPoint>,
) -> Vec3 {
    let material = &scene.materials[hit.material as usize];
    let n = hit.lit_normal(material, mode, ray.dir);
    match at {
        Some(at) if Texturing::perturbs(material) => {
            let flipped = hit.is_back_face(ray.dir) && material.double_sided;
            let t = hit.tangent;
            let tangent = (t != crate::math::Vec4::ZERO).then(|| if flipped { t.truncate().extend(-t.w) } else { t });
            texturing.normal(material, n, (hit.dpdu, hit.dpdv), tangent, at)
        }
        _ => n,
    }
}

/// A hit's texture position: the mesh's or shape's (u, v), or the material's generated
/// mapping of the object-space hit point, and its footprint from the ray differential `rd`
/// of `ray` ([`Hit::differentials`]).
#[inline]
pub(crate) fn tex_point(scene: &Scene, hit: &Hit, ray: &Ray, rd: &RayDifferential) -> TexPoint {
    let d = hit.differentials(ray, rd);
    let mapping = &scene.materials[hit.material as usize].mapping;
    if mapping.generates() {
        let t = &scene.objects[hit.object as usize].world_from_object_at(hit.time);
        let m = t.inverse_matrix();
        let (uv, footprint) =
            mapping.at(m.transform_point3(hit.point), m.transform_vector3(d.dpdx), m.transform_vector3(d.dpdy));
        return TexPoint::new(uv, footprint);
    }
    let j = hit.uv1_from_uv;
    TexPoint {
        uv: hit.uv,
        footprint: Footprint { duvdx: d.duvdx, duvdy: d.duvdy },
        uv1: hit.uv1,
        footprint1: Footprint { duvdx: j * d.duvdx, duvdy: j * d.duvdy },
    }
}
