//! Whitted ray tracing (notes: "Ray Tracing"): for every sample a primary ray from the eye
//! ([`crate::trace::camera`]); at its nearest hit the SAME illumination as the rasterizer
//! ([`crate::shading::illuminate`]) with shadow rays as the [`Occluder`], plus, recursively
//! up to `max_depth` bounces:
//!
//! - mirror reflection r̂ = l̂ − 2(n̂·l̂)n̂ weighted by the material's `reflectivity`;
//! - refraction t = n v + (n c₁ − c₂) n ([`crate::shading::optics::refract`]) weighted by
//!   `transparency`, with the material's `ior`; under total internal reflection the
//!   transmitted weight goes to the reflection.
//!
//! I = I_local + k_r I_reflected + k_t I_transmitted. With `fresnel = true` (the default,
//! beyond the notes) a transparent surface splits k_t by the exact dielectric Fresnel
//! reflectance F: k_r + k_t F reflected, k_t (1 − F) transmitted.
//!
//! Media: every ray carries a small stack of the media it is inside (object, ior). A ray
//! entering an object's front side goes from the stack's top index (1 for air) to the
//! material's `ior` and pushes it; leaving (hitting a back side) goes from the object's
//! entry to the index below it and pops it, so glass in glass and water in glass work.
//! The camera is assumed to be in air.
//!
//! Shadows (the notes' test): a light is blocked when a hit exists with 0 < t < the
//! distance from the (offset) origin to the light; shadow rays start at the hit point moved
//! off the surface by [`crate::trace::hit::ORIGIN_OFFSET_REL`] along the geometric normal,
//! to the viewer's side, so a light behind the surface (seen through a single-sided back
//! face, or past a thin wall) is blocked by the surface itself. Transparent objects cast
//! full shadows (as in Whitted's paper).
//!
//! Shading modes: the ray tracer evaluates illumination at every hit. `shading = "phong"`
//! interpolates the vertex normals (barycentrically, as the rasterizer); `"flat"` uses the
//! face's geometric normal at the hit; `"gouraud"` falls back to per-hit shading with the
//! interpolated normal (there is no vertex colour to interpolate along a ray). Double-sided
//! materials flip the normals of back faces, as in the rasterizer. The ray tracer ignores
//! `cull_backfaces` (rays see both sides).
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
//! Primary rays: the image is cut into 4×4-pixel tiles, and each sample index of a tile's
//! pixels goes through the scene as one frustum packet ([`TraceScene::intersect_packet`]),
//! which finds the hits ray-by-ray queries would (tiles whose rays straddle a direction
//! sign, and non-BVH accelerators, are traced ray by ray). When the `traversal_cost` output
//! is asked for, every primary ray is traced alone, so the heat map shows each ray's own
//! cost; the `--stats` node counts then count per ray, otherwise per packet. Shadow,
//! reflection and refraction rays are traced one by one.
//!
//! Bands of four rows are rendered in parallel; every pixel is a pure function of the scene
//! and settings, so the image is bit-identical for any thread count.

use crate::film::{Film, PixelSample};
use crate::geometry::Ray;
use crate::math::{Mat4, Vec3};
use crate::render::Progress;
use crate::sampling::sample_offsets;
use crate::scene::{Light, Material, Scene};
use crate::settings::{Aov, RenderSettings, SamplePattern};
use crate::shading::optics::{fresnel_dielectric, reflect, refract};
use crate::shading::{illuminate, Occluder, ShadingMode, SpecularModel, SurfaceMaterial, SurfacePoint};
use crate::trace::accel::packet::{Spans, SIZE as PACKET, TILE};
use crate::trace::camera::CameraRays;
use crate::trace::hit::Hit;
use crate::trace::scene::{TraceScene, TraceStats};
use crate::Result;
use rayon::prelude::*;
use std::borrow::Cow;
use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};

/// The deepest nesting of media a ray tracks.
pub const MAX_MEDIA: usize = 8;

/// The media a ray is inside: a stack of (object, index of refraction).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Media {
    objects: [u32; MAX_MEDIA],
    iors: [f32; MAX_MEDIA],
    len: usize,
}

impl Media {
    /// The index of refraction the ray travels in (1 outside everything).
    pub fn current(&self) -> f32 {
        if self.len == 0 {
            1.0
        } else {
            self.iors[self.len - 1]
        }
    }

    /// The stack after entering `object` of index `ior` (the oldest entry is dropped when
    /// full).
    pub fn entered(mut self, object: u32, ior: f32) -> Self {
        if self.len == MAX_MEDIA {
            self.objects.copy_within(1.., 0);
            self.iors.copy_within(1.., 0);
            self.len -= 1;
        }
        self.objects[self.len] = object;
        self.iors[self.len] = ior;
        self.len += 1;
        self
    }

    /// The index of `object` if the ray is inside it, and the stack after leaving it.
    pub fn left(mut self, object: u32) -> (Option<f32>, Self) {
        match (0..self.len).rev().find(|&k| self.objects[k] == object) {
            Some(k) => {
                let ior = self.iors[k];
                self.objects.copy_within(k + 1..self.len, k);
                self.iors.copy_within(k + 1..self.len, k);
                self.len -= 1;
                (Some(ior), self)
            }
            None => (None, self),
        }
    }
}

/// The Whitted integrator over a built [`TraceScene`].
pub struct Whitted<'a> {
    /// The geometry.
    pub scene: &'a TraceScene<'a>,
    /// The materials.
    pub materials: &'a [Material],
    /// The lights.
    pub lights: &'a [Light],
    /// Colour where nothing is hit.
    pub background: Vec3,
    /// Specular model.
    pub specular: SpecularModel,
    /// Default shading mode.
    pub shading: ShadingMode,
    /// Most bounces.
    pub max_depth: u32,
    /// Fresnel weighting.
    pub fresnel: bool,
}

/// Shadow rays as the shading module's [`Occluder`].
struct ShadowRays<'a, 'b> {
    scene: &'a TraceScene<'b>,
    hit: &'a Hit,
    /// Unit vector towards the viewer (the side of the surface the shading is for).
    to_viewer: Vec3,
    stats: &'a Cell<TraceStats>,
}

impl Occluder for ShadowRays<'_, '_> {
    fn visibility(&self, _light: usize, position: Vec3, to_light: Vec3, light_distance: f32) -> f32 {
        // Off the surface on the viewer's side: a light on the other side is then blocked
        // by the surface itself (no leaking through thin walls).
        let origin = self.hit.offset_origin(self.to_viewer);
        let (dir, tmax) = if light_distance.is_finite() {
            let d = position + to_light * light_distance - origin;
            let len = d.length();
            if len <= 0.0 {
                return 1.0;
            }
            (d / len, len)
        } else {
            (to_light, f32::INFINITY)
        };
        let mut stats = self.stats.get();
        let blocked = self.scene.occluded(&Ray::new(origin, dir), 0.0, tmax, &mut stats);
        self.stats.set(stats);
        if blocked {
            0.0
        } else {
            1.0
        }
    }
}

impl Whitted<'_> {
    /// The shading normal at a hit seen along `dir`, as the rasterizer uses it (flat: the
    /// face normal; double-sided back faces flipped), and the material.
    fn normal(&self, hit: &Hit, dir: Vec3) -> (Vec3, &Material) {
        let material = &self.materials[hit.material as usize];
        let mode = material.shading.unwrap_or(self.shading);
        let n = match mode {
            ShadingMode::Flat => hit.geometric_normal,
            ShadingMode::Gouraud | ShadingMode::Phong => hit.shading_normal,
        };
        let flip = hit.is_back_face(dir) && material.double_sided;
        (if flip { -n } else { n }, material)
    }

    /// The radiance arriving along `ray` (nearest hit in (tmin, tmax)) at bounce `depth`.
    pub fn trace(&self, ray: &Ray, tmin: f32, tmax: f32, depth: u32, media: Media, stats: &mut TraceStats) -> Vec3 {
        match self.scene.intersect(ray, tmin, tmax, stats) {
            Some(hit) => self.shade(&hit, ray, depth, media, stats),
            None => self.background,
        }
    }

    /// The radiance leaving `hit` towards the origin of `ray`.
    pub fn shade(&self, hit: &Hit, ray: &Ray, depth: u32, media: Media, stats: &mut TraceStats) -> Vec3 {
        let (n, material) = self.normal(hit, ray.dir);
        let sm = SurfaceMaterial::new(material, hit.vertex_color);
        let sp = SurfacePoint { position: hit.point, normal: n, to_eye: -ray.dir };
        let cell = Cell::new(*stats);
        let mut color = illuminate(
            &sp,
            &sm,
            self.lights,
            self.specular,
            &ShadowRays { scene: self.scene, hit, to_viewer: -ray.dir, stats: &cell },
        );
        *stats = cell.get();
        let (kr, kt) = (material.reflectivity, material.transparency);
        if depth >= self.max_depth || (kr <= 0.0 && kt <= 0.0) {
            return color;
        }
        // The normal facing the incoming ray (the shading normal, unless it disagrees with
        // the geometric side).
        let back = hit.is_back_face(ray.dir);
        let ng = if back { -hit.geometric_normal } else { hit.geometric_normal };
        let ns = if hit.shading_normal.dot(ray.dir) < 0.0 { hit.shading_normal } else { -hit.shading_normal };
        let nf = if ns.dot(ng) > 0.0 { ns } else { ng };
        let mut reflect_weight = kr;
        if kt > 0.0 {
            let (n1, n2, inside) = if back {
                let (entry, rest) = media.left(hit.object);
                (entry.unwrap_or(material.ior), rest.current(), rest)
            } else {
                (media.current(), material.ior, media.entered(hit.object, material.ior))
            };
            match refract(ray.dir, nf, n1, n2) {
                Some(t_dir) => {
                    let t_dir = t_dir.normalize_or(ray.dir);
                    let f = if self.fresnel { fresnel_dielectric(-ray.dir.dot(nf), n1, n2) } else { 0.0 };
                    reflect_weight += kt * f;
                    let trans_weight = kt * (1.0 - f);
                    if trans_weight > 0.0 {
                        let r = Ray::new(hit.offset_origin(t_dir), t_dir);
                        color += trans_weight * self.trace(&r, 0.0, f32::INFINITY, depth + 1, inside, stats);
                    }
                }
                None => reflect_weight += kt, // total internal reflection
            }
        }
        if reflect_weight > 0.0 {
            let r_dir = reflect(ray.dir, nf).normalize_or(-ray.dir);
            let r = Ray::new(hit.offset_origin(r_dir), r_dir);
            color += reflect_weight * self.trace(&r, 0.0, f32::INFINITY, depth + 1, media, stats);
        }
        color
    }
}

/// Renders `scene` with the Whitted ray tracer.
///
/// # Errors
/// When the settings' camera index does not exist.
pub fn render(scene: &Scene, settings: &RenderSettings, progress: &dyn Progress) -> Result<Film> {
    let camera = scene.camera(settings.camera)?;
    let mut stats = Vec::new();
    let clock = std::time::Instant::now();
    let ts = TraceScene::build(scene, settings.accel, settings.bounding_volume);
    stats.push(("acceleration build ms".to_string(), clock.elapsed().as_secs_f64() * 1e3));
    stats.push(("acceleration bytes".to_string(), ts.memory_bytes() as f64));
    let clock = std::time::Instant::now();

    let integrator = Whitted {
        scene: &ts,
        materials: &scene.materials,
        lights: &scene.lights,
        background: scene.background,
        specular: settings.specular,
        shading: settings.shading,
        max_depth: settings.max_depth,
        fresnel: settings.fresnel,
    };
    let rays = CameraRays::new(camera, settings.width, settings.height);
    let aspect = settings.width as f32 / settings.height as f32;
    let clip_from_world = camera.clip_from_world(aspect);
    let camera_from_world = camera.camera_from_world().matrix();
    let (width, height) = (settings.width as usize, settings.height as usize);
    let spp = settings.spp;
    let shared = settings.sample_pattern == SamplePattern::RotatedGrid || spp == 1;
    let shared_offsets = snapped(sample_offsets(settings.sample_pattern, spp, settings.seed, 0, 0));
    let want_aovs = !settings.aovs.is_empty();
    let done = AtomicU64::new(0);

    // Primary rays go through the scene as frustum packets of 4×4-pixel tiles (one sample
    // index at a time), unless the traversal-cost output asks for each ray's own cost.
    let packets = !settings.aovs.contains(&Aov::TraversalCost);
    let offsets_of = |x: usize, y: usize| -> Cow<[[f32; 2]]> {
        if shared {
            Cow::Borrowed(&shared_offsets)
        } else {
            Cow::Owned(snapped(sample_offsets(settings.sample_pattern, spp, settings.seed, x as u32, y as u32)))
        }
    };
    let bands: Vec<(Vec<Vec3>, Vec<PixelSample>, TraceStats)> = (0..height.div_ceil(TILE))
        .into_par_iter()
        .map(|band| {
            let (y0, y1) = (band * TILE, ((band + 1) * TILE).min(height));
            let mut band_stats = TraceStats::default();
            let mut colors = vec![Vec3::ZERO; (y1 - y0) * width];
            let mut samples = vec![PixelSample::background(Vec3::ZERO); if want_aovs { colors.len() } else { 0 }];
            for x0 in (0..width).step_by(TILE) {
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
                    let mut n = 0;
                    for (p, (&(x, y), o)) in pixels.iter().zip(&offsets).enumerate() {
                        if let Some(o) = o.get(s) {
                            let (ray, tmin, tmax) = rays.ray(x as f32 + o[0], y as f32 + o[1]);
                            (tile_rays[n], spans.tmin[n], spans.tmax[n], idx[n]) = (ray, tmin, tmax, p);
                            n += 1;
                        }
                    }
                    let order: [usize; PACKET] = std::array::from_fn(|i| i);
                    let mut hits = [None; PACKET];
                    let traced = packets
                        && ts.intersect_packet(&tile_rays[..n], &order[..n], &spans, &mut hits, &mut band_stats);
                    for k in 0..n {
                        let (p, ray) = (idx[k], &tile_rays[k]);
                        let (hit, cost) = if traced {
                            (hits[k].take(), 0.0)
                        } else {
                            let mut primary = TraceStats::default();
                            let hit = ts.intersect(ray, spans.tmin[k], spans.tmax[k], &mut primary);
                            band_stats += primary;
                            (hit, primary.cost() as f32)
                        };
                        let smp = primary_sample(
                            &integrator,
                            &clip_from_world,
                            &camera_from_world,
                            ray,
                            hit,
                            cost,
                            &mut band_stats,
                        );
                        acc[p].add(smp, s == central[p]);
                    }
                }
                for ((&(x, y), a), o) in pixels.iter().zip(acc).zip(&offsets) {
                    let at = (y - y0) * width + x;
                    let (color, sample) = a.resolve(o.len());
                    colors[at] = color;
                    if want_aovs {
                        samples[at] = sample;
                    }
                }
            }
            let d = done.fetch_add((y1 - y0) as u64, Ordering::Relaxed) + (y1 - y0) as u64;
            progress.advance(d, height as u64);
            (colors, samples, band_stats)
        })
        .collect();
    let rows = bands;

    let mut total = TraceStats::default();
    let mut color = Vec::with_capacity(width * height);
    let mut samples = Vec::with_capacity(if want_aovs { width * height } else { 0 });
    for (c, s, st) in rows {
        color.extend(c);
        samples.extend(s);
        total += st;
    }
    stats.push(("trace and shade ms".to_string(), clock.elapsed().as_secs_f64() * 1e3));
    stats.push(("accelerator nodes visited".to_string(), total.traversal.nodes_visited as f64));
    stats.push(("primitive tests".to_string(), total.traversal.prims_tested as f64));
    stats.push(("object tests".to_string(), total.object_tests as f64));
    stats.push((format!("bounding-volume tests ({})", settings.bounding_volume.name()), total.volume_tests as f64));
    stats.push(("object tests saved by bounding volumes".to_string(), total.volume_rejects as f64));

    let mut film = Film::from_samples(settings, color, samples);
    film.stats = stats;
    Ok(film)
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

/// The primary sample of `ray` given its nearest hit (and the traversal cost of finding it).
fn primary_sample(
    w: &Whitted,
    clip_from_world: &Mat4,
    camera_from_world: &Mat4,
    ray: &Ray,
    hit: Option<Hit>,
    cost: f32,
    stats: &mut TraceStats,
) -> PixelSample {
    let Some(hit) = hit else {
        return PixelSample { traversal_cost: cost, ..PixelSample::background(w.background) };
    };
    let color = w.shade(&hit, ray, 0, Media::default(), stats);
    let (n, material) = w.normal(&hit, ray.dir);
    let clip = *clip_from_world * hit.point.extend(1.0);
    let p_eye = camera_from_world.transform_point3(hit.point);
    PixelSample {
        color,
        depth: (clip.z / clip.w + 1.0) * 0.5,
        z_eye: p_eye.z,
        distance: p_eye.length(),
        n_world: n,
        n_camera: camera_from_world.transform_vector3(n).normalize_or(Vec3::ZERO),
        albedo: material.diffuse * hit.vertex_color,
        object: hit.object,
        material: hit.material,
        primitive: hit.primitive,
        overdraw: 1.0,
        depth_precision: f32::INFINITY,
        traversal_cost: cost,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn media_stack_nests() {
        let m = Media::default();
        assert_eq!(m.current(), 1.0);
        let glass = m.entered(3, 1.5);
        let water = glass.entered(7, 1.33);
        assert_eq!(water.current(), 1.33);
        let (ior, back_in_glass) = water.left(7);
        assert_eq!((ior, back_in_glass.current()), (Some(1.5).map(|_| 1.33), 1.5));
        let (ior, out) = back_in_glass.left(3);
        assert_eq!((ior, out.current()), (Some(1.5), 1.0));
        assert_eq!(out.left(9).0, None, "leaving what was never entered");
        // Overlapping (not nested) objects leave in any order.
        let (_, only_water) = water.left(3);
        assert_eq!(only_water.current(), 1.33);
    }
}
