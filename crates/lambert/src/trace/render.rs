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
use super::scene::{TraceScene, TraceStats};
use crate::film::{Aov, AovPlanes, Film, PixelSample};
use crate::frame::Frame;
use crate::geometry::Ray;
use crate::math::{Mat4, Vec3};
use crate::sampling::{sample_offsets, SamplePattern};
use crate::scene::Scene;
use crate::shading::{TexPoint, Texturing};
use crate::stats::{RenderStats, Stat};
use crate::texture::Footprint;
use rayon::prelude::*;
use std::borrow::Cow;
use std::sync::atomic::{AtomicU64, Ordering};

/// Renders one frame of `scene` through `integrator`; the statistics of the frame go to the
/// film (those of the acceleration build are the caller's).
pub(crate) fn render<I: Integrator>(scene: &TraceScene, frame: &Frame, integrator: &I) -> Film {
    let clock = std::time::Instant::now();
    let (camera, film_settings, sampling) = (frame.camera, frame.film, frame.sampling);
    let rays = CameraRays::new(camera, film_settings.width, film_settings.height);
    let view = View {
        clip_from_world: camera.clip_from_world(film_settings.aspect()),
        camera_from_world: camera.camera_from_world().matrix(),
    };
    let (width, height) = (film_settings.width as usize, film_settings.height as usize);
    // The window rendered (the crop, or the whole image), through the whole image's 4×4
    // tiles that it touches: a crop's packets are the whole image's, so are its hits.
    let region = film_settings.region();
    let (rx, ry) = (region.x as usize..region.x1() as usize, region.y as usize..region.y1() as usize);
    let out_width = rx.len();
    let spp = sampling.spp;
    let shared = sampling.pattern == SamplePattern::RotatedGrid || spp == 1;
    let shared_offsets = snapped(sample_offsets(sampling.pattern, spp, sampling.seed, 0, 0));
    let want_aovs = !film_settings.aovs.is_empty();
    let alpha = super::alpha::any(scene.scene());
    let done = AtomicU64::new(0);

    // Primary rays go through the scene as frustum packets of 4×4-pixel tiles (one sample
    // index at a time), unless the traversal-cost output asks for each ray's own cost.
    // (A lens's rays, and a moving camera's, leave different points: they are traced one
    // by one.)
    let packets = !film_settings.aovs.contains(&Aov::TraversalCost) && !rays.has_lens() && !rays.moves();
    let offsets_of = |x: usize, y: usize| -> Cow<[[f32; 2]]> {
        if shared {
            Cow::Borrowed(&shared_offsets)
        } else {
            Cow::Owned(snapped(sample_offsets(sampling.pattern, spp, sampling.seed, x as u32, y as u32)))
        }
    };
    let bands: Vec<(Vec<Vec3>, Vec<PixelSample>, TraceStats)> = (ry.start / TILE..ry.end.div_ceil(TILE))
        .into_par_iter()
        .map(|band| {
            let (y0, y1) = (band * TILE, ((band + 1) * TILE).min(height));
            // The band's rows in the window.
            let (wy0, wy1) = (y0.max(ry.start), y1.min(ry.end));
            let mut band_stats = TraceStats::default();
            let mut colors = vec![Vec3::ZERO; (wy1 - wy0) * out_width];
            let mut samples = vec![PixelSample::background(Vec3::ZERO); if want_aovs { colors.len() } else { 0 }];
            for x0 in (rx.start / TILE * TILE..rx.end).step_by(TILE) {
                if frame.progress.cancelled() {
                    continue; // The render returns Error::Cancelled (render.rs).
                }
                let pixels: Vec<(usize, usize)> =
                    (y0..y1).flat_map(|y| (x0..(x0 + TILE).min(width)).map(move |x| (x, y))).collect();
                let offsets: Vec<Cow<[[f32; 2]]>> = pixels.iter().map(|&(x, y)| offsets_of(x, y)).collect();
                let mut acc = vec![PixelSum::default(); pixels.len()];
                let central: Vec<usize> = offsets.iter().map(|o| nearest_centre(o)).collect();
                let most = offsets.iter().map(|o| o.len()).max().unwrap_or(0);
                for s in 0..most {
                    // This sample's rays of the tile's pixels.
                    let mut idx = [0usize; PACKET];
                    let mut spans = Spans::uniform(0.0, 0.0);
                    let mut tile_rays = [Ray::new(Vec3::ZERO, Vec3::Z); PACKET];
                    let mut positions = [[0.0f32; 2]; PACKET];
                    let mut n = 0;
                    for (p, (&(x, y), o)) in pixels.iter().zip(&offsets).enumerate() {
                        if let Some(o) = o.get(s) {
                            let at = [x as f32 + o[0], y as f32 + o[1]];
                            let (ray, tmin, tmax) = rays.sample(sampling.seed, [x as u32, y as u32], s as u32, at);
                            (tile_rays[n], spans.tmin[n], spans.tmax[n], idx[n]) = (ray, tmin, tmax, p);
                            positions[n] = at;
                            n += 1;
                        }
                    }
                    let order: [usize; PACKET] = std::array::from_fn(|i| i);
                    let mut hits = [None; PACKET];
                    let traced = packets
                        && scene.intersect_packet(&tile_rays[..n], &order[..n], &spans, &mut hits, &mut band_stats);
                    for k in 0..n {
                        let (p, ray) = (idx[k], &tile_rays[k]);
                        let (hit, cost) = if traced {
                            (hits[k].take(), 0.0)
                        } else {
                            let mut primary = TraceStats::default();
                            let hit = scene.intersect(ray, spans.tmin[k], spans.tmax[k], &mut primary);
                            band_stats += primary;
                            (hit, primary.cost() as f32)
                        };
                        let (x, y) = pixels[p];
                        let [px, py] = positions[k];
                        let differential = rays.differential(px, py);
                        let hit = if alpha {
                            let (texturing, tmax) = (&frame.texturing, spans.tmax[k]);
                            super::alpha::visible(
                                scene,
                                texturing,
                                ray,
                                &differential,
                                (hit, tmax),
                                false,
                                &mut band_stats,
                            )
                        } else {
                            hit
                        };
                        let mut ctx = SampleContext {
                            pixel: [x as u32, y as u32],
                            sample: s as u32,
                            seed: sampling.seed,
                            stats: &mut band_stats,
                            differential,
                        };
                        let primary = Primary { ray, hit, cost, tmax: spans.tmax[k] };
                        let smp = primary_sample(integrator, scene, frame, &view, primary, &mut ctx);
                        acc[p].add(smp, s == central[p]);
                    }
                }
                for ((&(x, y), a), o) in pixels.iter().zip(acc).zip(&offsets) {
                    if !rx.contains(&x) || !ry.contains(&y) {
                        continue; // Traced for its packet only.
                    }
                    let at = (y - wy0) * out_width + (x - rx.start);
                    let (color, sample) = a.resolve(o.len());
                    colors[at] = color;
                    if want_aovs {
                        samples[at] = sample;
                    }
                }
            }
            let rows = (wy1 - wy0) as u64;
            let d = done.fetch_add(rows, Ordering::Relaxed) + rows;
            frame.progress.advance(d, ry.len() as u64);
            (colors, samples, band_stats)
        })
        .collect();

    let mut total = TraceStats::default();
    let mut color = Vec::with_capacity(out_width * ry.len());
    let mut aovs = AovPlanes::new(&film_settings.aovs, region.width, region.height);
    if want_aovs {
        let band_rows: Vec<usize> = bands.iter().map(|(c, _, _)| c.len() / out_width).collect();
        for (rows, (_, samples, _)) in aovs.bands(&band_rows).iter_mut().zip(&bands) {
            for (i, s) in samples.iter().enumerate() {
                rows.set(i, s);
            }
        }
    }
    for (c, _, st) in bands {
        color.extend(c);
        total += st;
    }
    let mut stats = RenderStats::default();
    stats.set(Stat::TraceShadeMs, clock.elapsed().as_secs_f64() * 1e3);
    stats.set(Stat::NodesVisited, total.traversal.nodes_visited as f64);
    stats.set(Stat::PrimitiveTests, total.traversal.prims_tested as f64);
    stats.set(Stat::ObjectTests, total.object_tests as f64);
    stats.set(Stat::VolumeTests, total.volume_tests as f64);
    stats.set(Stat::VolumeRejects, total.volume_rejects as f64);
    let mut film = Film::new(film_settings, color, aovs);
    film.stats = stats;
    film
}

/// Subdivisions of a pixel that sample positions snap to: the rasterizer's subpixel grid
/// (`raster::edge::SUBPIXEL_BITS` = 8 fractional bits, truncated), so both pipelines
/// sample exactly the same points.
pub const SAMPLE_GRID: f32 = 256.0;

/// Sample offsets snapped to [`SAMPLE_GRID`].
fn snapped(offsets: Vec<[f32; 2]>) -> Vec<[f32; 2]> {
    offsets.into_iter().map(|o| o.map(|v| (v * SAMPLE_GRID).trunc() / SAMPLE_GRID)).collect()
}

/// The sample nearest the pixel centre (the one whose depth and ids the pixel reports),
/// the first of equally near ones, measured on the sample grid as the rasterizer does.
fn nearest_centre(offsets: &[[f32; 2]]) -> usize {
    let half = (SAMPLE_GRID * 0.5) as i64;
    let d = |o: &[f32; 2]| {
        let (dx, dy) = ((o[0] * SAMPLE_GRID) as i64 - half, (o[1] * SAMPLE_GRID) as i64 - half);
        dx * dx + dy * dy
    };
    (0..offsets.len()).min_by_key(|&s| d(&offsets[s])).unwrap_or(0)
}

/// The sums of one pixel's samples, and the sample nearest its centre (whose depth and ids
/// the pixel reports).
#[derive(Clone, Copy, Default)]
struct PixelSum {
    color: Vec3,
    n_world: Vec3,
    n_camera: Vec3,
    albedo: Vec3,
    cost: f32,
    rep: Option<PixelSample>,
}

impl PixelSum {
    fn add(&mut self, smp: PixelSample, nearest_centre: bool) {
        self.color += smp.color;
        self.n_world += smp.n_world;
        self.n_camera += smp.n_camera;
        self.albedo += smp.albedo;
        self.cost += smp.traversal_cost;
        if nearest_centre {
            self.rep = Some(smp);
        }
    }

    /// The pixel's colour (the mean of `count` samples) and its AOV record: the mean colour,
    /// normals and albedo, the summed traversal cost, the rest from the central sample.
    fn resolve(self, count: usize) -> (Vec3, PixelSample) {
        let inv = 1.0 / count.max(1) as f32;
        let mut s = self.rep.unwrap_or_else(|| PixelSample::background(Vec3::ZERO));
        s.color = self.color * inv;
        s.n_world = self.n_world * inv;
        s.n_camera = self.n_camera * inv;
        s.albedo = self.albedo * inv;
        s.traversal_cost = self.cost;
        (s.color, s)
    }
}

/// The camera's matrices, for the depth outputs.
struct View {
    clip_from_world: Mat4,
    camera_from_world: Mat4,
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
    PixelSample {
        color,
        depth: (clip.z / clip.w + 1.0) * 0.5,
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
