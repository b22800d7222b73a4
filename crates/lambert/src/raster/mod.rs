//! The z-buffer rasterizer.
//!
//! The pipeline, one module per stage:
//! 1. [`vertex`]: object → world → camera → clip space (V and P of [`crate::camera`]), the
//!    perspective divide and the viewport, snapping to a fixed-point grid; Gouraud lighting.
//! 2. [`clip`] and [`bin`]: primitive assembly, trivial reject, homogeneous clipping against
//!    the six frustum planes, back-face culling, flat lighting, binning into 64×64 tiles.
//! 3. [`tile`]: scan conversion with the notes' edge equations and the top-left fill rule,
//!    depth by the plane equation z = A_z x + B_z y + C_z, the z-buffer test ([`zbuffer`]).
//! 4. [`shade`]: perspective-correct interpolation and Phong-mode lighting for each visible
//!    sample, then the average of each pixel's samples (supersampling antialiasing).
//!
//! What the stages share (screen vertices, per-draw raster state, sample spans) is in
//! [`setup`], below them all, so the stages depend on each other in pipeline order only.
//! [`prepare`] makes what a scene needs once for every frame (tessellated shapes, normals),
//! and [`order`] the painter's and BSP drawing orders; [`passes`] the two passes over a
//! tile's triangles (opaque and masked, then blended).
//!
//! Tiles are rendered in parallel (rayon); every tile sees its triangles in submission
//! order, so the image is bit-identical for any thread count.
//!
//! Culling: back faces are dropped when the `cull_backfaces` setting is on (as OpenGL's
//! `GL_CULL_FACE`). A material's `double_sided` decides only how back faces are lit: with the
//! flipped normal (double-sided) or with the normal as interpolated (single-sided).
//!
//! Antialiasing outputs: colour, normals and albedo are averages over the pixel's samples
//! (background samples count as the background colour, or zero for normals and albedo);
//! depth, z_eye, distance and the ids are never averaged: they are the values of the
//! pixel's sample nearest to its centre. The samples are MSAA points inside the pixel and
//! are resolved with the box over the pixel whatever the `filter` setting: a wider filter
//! would need samples of the neighbouring pixels, which the tiles do not keep, so a render
//! with another filter logs one note saying so (the ray tracer filters, by filter
//! importance sampling). `spp` is at most [`MAX_MSAA_SPP`] (each sample is stored).

mod bin;
mod clip;
pub(crate) mod edge;
mod fragments;
mod interpolate;
mod order;
mod passes;
mod prepare;
mod setup;
mod shade;
pub mod shadow;
mod tile;
mod vertex;
pub(crate) mod visibility;
pub(crate) mod zbuffer;

use crate::film::{split_rows, Aov, AovPlanes, AovRows, Film};
use crate::frame::Frame;
use crate::math::Vec3;
use crate::sampling::sample_offsets;
use crate::shading::ShadingMode;
use crate::stats::{Laps, RenderStats, Stat};
use crate::Result;
use bin::{TileGrid, TILE};
use edge::FIXED_ONE;
pub(crate) use order::{painter_report, SceneBsp};
pub(crate) use prepare::RasterScene;
use rayon::prelude::*;
use setup::SampleSpan;
use shade::{Sample, ShadeContext};
use std::sync::atomic::{AtomicU64, Ordering};
use tile::{SampleBuffer, TileRaster};
use vertex::{Draw, VertexContext, Viewer, WindowMap};
use visibility::Visibility;
use zbuffer::DepthSettings;

/// The rasterizer's most samples per pixel (`spp`): MSAA keeps every sample of a tile, and
/// renders them in one pass (no progressive rendering).
pub const MAX_MSAA_SPP: u32 = 64;

/// The rasterizer's settings (keys `cull_backfaces`, the z-buffer's, `visibility` and the
/// visibility methods', `bsp_max_growth`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RasterSettings {
    /// Drop back-facing triangles (as OpenGL's `GL_CULL_FACE`).
    pub cull_backfaces: bool,
    /// The z-buffer: format, polygon offset, reversed-z.
    pub depth: DepthSettings,
    /// The hidden-surface method.
    pub visibility: Visibility,
    /// BSP visibility: the most fragments the tree may hold per usable input triangle
    /// (default [`visibility::bsp::DEFAULT_MAX_GROWTH`]); a scene whose tree would grow
    /// past it is an error naming this setting (key `bsp_max_growth`), never gigabytes of
    /// splits.
    pub bsp_max_growth: u32,
    /// Interpolate attributes perspective-correctly (the notes' "map values in screen space
    /// to values in eye space"); `false` interpolates them linearly in screen space, the
    /// affine texture mapping whose distortion the notes describe (key
    /// `perspective_correct`).
    pub perspective_correct: bool,
    /// Shade Phong fragments eight at a time (in SIMD lanes, `raster/fragments.rs`); `false` shades
    /// them one at a time, to the same bits (key `fragment_batch`).
    pub fragment_batch: bool,
    /// Shadow maps (keys `shadow_maps`, `shadow_map_size`, `shadow_bias`,
    /// `shadow_slope_bias`, `shadow_pcf`).
    pub shadows: shadow::ShadowSettings,
}

impl Default for RasterSettings {
    fn default() -> Self {
        Self {
            perspective_correct: true,
            fragment_batch: true,
            shadows: shadow::ShadowSettings::default(),
            cull_backfaces: false,
            depth: DepthSettings::default(),
            visibility: Visibility::default(),
            bsp_max_growth: visibility::bsp::DEFAULT_MAX_GROWTH,
        }
    }
}

/// Checks that the rasterizer can draw through `camera`: a panoramic projection
/// (spherical, cylindrical) maps straight lines to curves, so no clip-space matrix and no
/// edge equation draws it.
///
/// # Errors
/// [`crate::Error::InvalidParameter`] (`camera.projection`) naming the projection and what
/// renders it instead.
pub(crate) fn check_camera(camera: &crate::camera::Camera) -> Result<()> {
    if camera.projection.is_panoramic() {
        return Err(crate::Error::invalid(
            "camera.projection",
            format!(
                "the rasterizer cannot render projection \"{}\" (a panorama has no projection matrix); \
                 render it with the ray tracer (renderer = \"raytrace\" or \"path\"), or capture a cube map of six \
                 perspective views (`lambert panorama capture --format cube`)",
                camera.projection.name()
            ),
        ));
    }
    Ok(())
}

/// Renders one frame of a prepared scene; `bsp` is the scene's tree, required when the
/// visibility method is BSP (built once by the prepared scene and reused for every view:
/// notes, "BSP Tree works best for moving viewpoints: just change traversal order of tree").
///
/// # Errors
/// When BSP visibility is asked for without a tree, or the camera's near and far planes are
/// too far apart for the z-buffer ([`zbuffer::check_planes`]), or the camera is panoramic
/// ([`check_camera`]).
pub(crate) fn render(
    prepared: &RasterScene,
    frame: &Frame,
    settings: &RasterSettings,
    bsp: Option<&SceneBsp>,
    recycled: Vec<Vec3>,
) -> Result<Film> {
    check_camera(frame.camera)?;
    let scene = prepared.scene();
    // Motion blur is the ray tracer's: the rasterizer draws one instant, the shutter's
    // opening (the camera and every moving object posed then).
    let instant = frame.camera.shutter.open;
    let posed;
    let camera = match &frame.camera.motion {
        Some(_) => {
            posed = crate::camera::Camera {
                world_from_camera: frame.camera.world_from_camera_at(instant),
                motion: None,
                ..frame.camera.clone()
            };
            &posed
        }
        None => frame.camera,
    };
    let (film_settings, sampling, progress) = (frame.film, frame.sampling, frame.progress);
    let depth = &settings.depth;
    let mut stats = RenderStats::default();
    let mut laps = Laps::start();
    let vp = crate::camera::Viewport::new(film_settings.width, film_settings.height);
    let (near, far) = camera.projection.near_far();
    zbuffer::check_planes(near, far, camera.projection.is_perspective(), depth, scene_depth(scene, camera))?;
    let window = if depth.reversed_z {
        WindowMap::new(vp).with_reversed_z(near, far, camera.projection.is_perspective())
    } else {
        WindowMap::new(vp)
    };
    // P · V in f64 (V as the viewing transform computed it: R·T(−eye)).
    let clip_from_world =
        camera.clip_from_camera(vp.aspect()).as_dmat4() * camera.world_from_camera.inverse_matrix().as_dmat4();
    let viewer =
        Viewer { eye: camera.eye(), forward: camera.forward(), perspective: camera.projection.is_perspective() };
    let shadows = settings.shadows.enabled.then(|| {
        let maps =
            shadow_maps(prepared, clip_from_world.inverse(), (near, far), &settings.shadows, camera, &frame.texturing);
        stats.set(Stat::ShadowMapTexels, maps.texels() as f64);
        stats.set(Stat::ShadowMapsReused, maps.reused() as f64);
        laps.lap(&mut stats, Stat::ShadowMapMs);
        maps
    });
    let shadows = shadows.as_ref();
    let vctx = VertexContext {
        clip_from_world,
        window,
        viewer,
        lights: prepared.lights(),
        specular: frame.shading.specular,
        shadows,
    };

    let draws: Vec<Draw> = scene
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let mesh = prepared.mesh(i);
            let material = &scene.materials[o.material as usize];
            let mode = material.shading.unwrap_or(frame.shading.mode);
            let world_from_object = o.world_from_object_at(instant);
            let out = vertex::process(&vctx, mesh, &world_from_object);
            let gouraud =
                (mode == ShadingMode::Gouraud).then(|| vertex::gouraud_colors(&vctx, mesh, material, &out.attr));
            Draw {
                object: i as u32,
                mesh,
                material,
                material_id: o.material,
                mode,
                front_ccw: !world_from_object.swaps_handedness(),
                cull_back: settings.cull_backfaces,
                raster: tile::DrawRaster {
                    front_ccw: !world_from_object.swaps_handedness(),
                    depth_bias: [
                        depth.bias_factor + material.depth_bias_factor,
                        depth.bias_units + material.depth_bias_units,
                    ],
                },
                clip_from_object: out.clip_from_object,
                screen: out.screen,
                outcode: out.outcode,
                attr: out.attr,
                gouraud,
                tangents: material.textures.normal.and_then(|_| vertex::world_tangents(mesh, &world_from_object)),
            }
        })
        .collect();

    laps.lap(&mut stats, Stat::VertexMs);
    let spp = sampling.spp;
    let shared = sampling.pattern.is_shared(spp);
    let to_fixed = |o: [f32; 2]| [(o[0] * FIXED_ONE as f32) as i32, (o[1] * FIXED_ONE as f32) as i32];
    let shared_offsets: Vec<[i32; 2]> =
        sample_offsets(sampling.pattern, spp, sampling.seed, 0, 0).into_iter().map(to_fixed).collect();
    let span = if shared {
        let lo = shared_offsets.iter().fold([i32::MAX; 2], |a, o| [a[0].min(o[0]), a[1].min(o[1])]);
        let hi = shared_offsets.iter().fold([i32::MIN; 2], |a, o| [a[0].max(o[0]), a[1].max(o[1])]);
        SampleSpan { lo, hi }
    } else {
        SampleSpan::WHOLE_PIXEL
    };
    let grid = TileGrid::new(film_settings.width, film_settings.height);
    let tctx = bin::TriangleContext {
        window,
        grid,
        lights: prepared.lights(),
        viewer,
        specular: frame.shading.specular,
        span,
        shadows,
    };
    let mut log = Vec::new();
    if scene.lights.iter().any(|l| matches!(l, crate::scene::Light::Area { .. })) {
        log.push(
            "area lights: the rasterizer lights with a spot or point light at each area light's centre (hard \
             shadows); soft shadows need the ray tracer (--renderer raytrace or path)"
                .to_string(),
        );
    }
    if camera.lens.is_some() {
        log.push(
            "depth of field: the rasterizer draws through the pinhole; the camera's lens (aperture_radius, \
             f_number) needs the ray tracer (--renderer raytrace)"
                .to_string(),
        );
    }
    if !sampling.filter.is_pixel_box() {
        log.push(format!(
            "filter: the rasterizer resolves its MSAA samples with the box over the pixel; the {} filter \
             (radius {}) needs the ray tracer (--renderer raytrace)",
            sampling.filter.kind.name(),
            sampling.filter.radius()
        ));
    }
    let moving = frame.camera.motion.is_some() || scene.objects.iter().any(|o| o.motion.is_some());
    if frame.camera.shutter.is_open() && moving {
        log.push(format!(
            "motion blur: the rasterizer draws one instant, the shutter's opening (t = {instant}); the blur \
             needs the ray tracer (--renderer raytrace){}",
            if matches!(settings.visibility, visibility::Visibility::Bsp(_)) {
                "; the BSP tree holds moving objects at their first key"
            } else {
                ""
            }
        ));
    }
    let sequence =
        order::sequence(prepared, &settings.visibility, camera, vp.aspect(), &draws, bsp, &mut stats, &mut log)?;
    laps.lap(&mut stats, Stat::DrawingOrderMs);
    let items = bin::bin_all(&tctx, &draws, sequence.as_deref());
    laps.lap(&mut stats, Stat::BinningMs);
    stats.set(Stat::TrianglesSubmitted, draws.iter().map(|d| d.mesh.indices.len()).sum::<usize>() as f64);
    stats.set(Stat::TileBins, items.iter().map(|i| i.refs.len()).sum::<usize>() as f64);
    stats.set(Stat::TrianglesClipped, items.iter().map(|i| i.clipped.len()).sum::<usize>() as f64);

    let sctx = ShadeContext {
        draws: &draws,
        items: &items,
        lights: prepared.lights(),
        viewer,
        specular: frame.shading.specular,
        camera_from_world: camera.camera_from_world().matrix(),
        background: scene.background,
        format: depth.format,
        reversed: depth.reversed_z,
        near_far_perspective: (near, far, camera.projection.is_perspective()),
        texturing: frame.texturing,
        perspective_correct: settings.perspective_correct,
        shadows,
        environment: scene.environment.map(|env| shade::EnvView {
            env,
            world_from_clip: clip_from_world.inverse().as_mat4(),
            size: (film_settings.width as f32, film_settings.height as f32),
        }),
        needs: shade::AovNeeds::of(&film_settings.aovs),
    };

    let count_writes = film_settings.aovs.contains(&Aov::Overdraw);
    let blend_items = passes::blend_order(&draws, &items, viewer);
    let done = AtomicU64::new(0);
    // The tiles of the window rendered (the crop, or the whole image): the whole image's
    // tiles that it touches, so a crop is rendered as the same tiles as the whole image.
    let region = film_settings.region();
    let (cols, rows) = (region.x / TILE..region.x1().div_ceil(TILE), region.y / TILE..region.y1().div_ceil(TILE));
    let total = (cols.len() * rows.len()) as u64;

    // The film (the window) is split into bands, one per row of tiles, which are disjoint
    // slices of it; each band's tiles are rendered in turn by one worker and resolved
    // straight into it.
    let (width, height) = (region.width as usize, region.height as usize);
    // The colour buffer, in an earlier frame's memory when the caller gave it back
    // (`render_into`): no new pages for the system to zero. Every pixel is written when its
    // tile resolves, so a buffer of the right size is not cleared first.
    let mut color = recycled;
    if color.len() != width * height {
        color.clear();
        color.resize(width * height, scene.background);
    }
    let mut aovs = AovPlanes::new(&film_settings.aovs, region.width, region.height);
    // The film rows of each band: tile row ty covers image rows ty·TILE .. (ty + 1)·TILE.
    let band_rows: Vec<usize> = rows
        .clone()
        .map(|ty| ((ty + 1) * TILE).min(region.y1()) as usize - (ty * TILE).max(region.y) as usize)
        .collect();
    let color_bands = split_rows(&mut color, width, &band_rows);
    let aov_bands: Vec<Option<AovRows>> = if aovs.is_empty() {
        band_rows.iter().map(|_| None).collect()
    } else {
        aovs.bands(&band_rows).into_iter().map(Some).collect()
    };
    color_bands.into_par_iter().zip(aov_bands).zip(rows).for_each_init(
        || (SampleBuffer::new(0, 0, 1, depth.format), Vec::new()),
        |(buf, colors), ((color_band, mut aov_band), ty)| {
            for tx in cols.clone() {
                if progress.cancelled() {
                    continue; // The render returns Error::Cancelled (render.rs).
                }
                let t = ty as usize * grid.cols as usize + tx as usize;
                let (x0, y0) = (tx * TILE, ty * TILE);
                let (w, h) = (TILE.min(film_settings.width - x0), TILE.min(film_settings.height - y0));
                let offsets: Vec<[i32; 2]> = if shared {
                    shared_offsets.clone()
                } else {
                    (0..h)
                        .flat_map(|y| (0..w).map(move |x| (x, y)))
                        .flat_map(|(x, y)| sample_offsets(sampling.pattern, spp, sampling.seed, x0 + x, y0 + y))
                        .map(to_fixed)
                        .collect()
                };
                let raster = TileRaster {
                    x0: x0 as i32,
                    y0: y0 as i32,
                    offsets: &offsets,
                    shared_pattern: shared,
                    span,
                    format: depth.format,
                    reversed: depth.reversed_z,
                    depth_test: settings.visibility.depth_test(),
                    count_writes,
                };
                buf.reset(w, h, spp, depth.format, depth.reversed_z, count_writes);
                buf.origin = (x0, y0);
                passes::draw_tile(&raster, buf, &draws, &items, t, &sctx);
                fragments::shade_colors(&sctx, buf, colors, settings.fragment_batch);
                passes::blend_tile(&raster, buf, (&draws, &items, &blend_items), t, &sctx, colors);
                let out = Resolved {
                    color: color_band,
                    aovs: aov_band.as_mut(),
                    stride: width,
                    dx: x0 as isize - region.x as isize,
                    dy: y0 as isize - y0.max(region.y) as isize,
                };
                resolve(&sctx, buf, &offsets, shared, out, colors);
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                progress.advance(d, total);
            }
        },
    );

    laps.lap(&mut stats, Stat::RasterShadeMs);
    let mut film = Film::new(film_settings, color, aovs);
    laps.lap(&mut stats, Stat::FilmMs);
    film.stats = stats;
    film.log = log;
    Ok(film)
}

/// The shadow maps of a frame: the scene's triangles as the rasterizer draws them, seen from
/// each light, for a camera whose view volume is the clip cube through `world_from_clip`
/// (brought in to the scene's farthest point, so a directional light's map covers only
/// what can be on screen).
fn shadow_maps(
    prepared: &RasterScene,
    world_from_clip: glam::DMat4,
    (near, far): (f32, f32),
    settings: &shadow::ShadowSettings,
    camera: &crate::camera::Camera,
    texturing: &crate::shading::Texturing,
) -> shadow::ShadowMaps {
    let scene = prepared.scene();
    // The alpha tests of masked (and blended) materials' objects.
    let tests: Vec<Option<CutoutTest>> = (0..scene.objects.len())
        .map(|i| {
            let material = &scene.materials[scene.objects[i].material as usize];
            material.uses_alpha().then(|| cutout(prepared.mesh(i), material, texturing))
        })
        .collect();
    let casters: Vec<shadow::Caster> = (0..scene.objects.len())
        .filter(|&i| !prepared.emits(i))
        .map(|i| {
            let mesh = prepared.mesh(i);
            shadow::Caster {
                positions: &mesh.positions,
                indices: &mesh.indices,
                world_from_object: scene.objects[i].world_from_object_at(camera.shutter.open).matrix(),
                cutout: tests[i].as_deref(),
            }
        })
        .collect();
    let (_, deepest) = scene_depth(scene, camera);
    let t = if far > near { f64::from(((deepest - near) / (far - near)).clamp(0.0, 1.0)) } else { 1.0 };
    let frustum: [Vec3; 8] = std::array::from_fn(|k| {
        let (x, y) = (if k & 1 == 0 { -1.0 } else { 1.0 }, if k & 2 == 0 { -1.0 } else { 1.0 });
        let n = world_from_clip.project_point3(glam::DVec3::new(x, y, -1.0));
        let f = world_from_clip.project_point3(glam::DVec3::new(x, y, 1.0));
        (if k & 4 == 0 { n } else { n + (f - n) * t }).as_vec3()
    });
    // The alpha tests read textures through the frame's filter: cached maps depend on it.
    let casters_key = if tests.iter().any(Option::is_some) { format!("{:?}", texturing.filter) } else { String::new() };
    let cache = (prepared.shadow_cache(), casters_key.as_str());
    shadow::ShadowMaps::build(prepared.lights(), &casters, &scene.bounds(), &frustum, settings, cache)
}

/// A shadow caster's alpha test (see [`cutout`]).
type CutoutTest<'a> = Box<dyn Fn(u32, Vec3) -> bool + Sync + 'a>;

/// The coverage a shadow map sees of `material` on `mesh`: whether triangle `tri` is there at
/// barycentrics `b`, by the alpha test of a masked material, or α ≥ 1/2 for a blended one
/// (a map holds one depth per texel, so it cannot let part of the light through, as the ray
/// tracer's shadow rays do); the texture's finest level (a light has no pixel footprint).
fn cutout<'a>(
    mesh: &'a crate::geometry::Mesh,
    material: &'a crate::scene::Material,
    texturing: &'a crate::shading::Texturing<'a>,
) -> CutoutTest<'a> {
    Box::new(move |tri, b| {
        let Some(idx) = mesh.indices.get(tri as usize) else { return true };
        let idx = idx.map(|k| k as usize);
        let at = crate::shading::Texturing::reads(material).then(|| {
            let uv = if material.mapping.generates() {
                let p = mesh.positions[idx[0]] * b.x + mesh.positions[idx[1]] * b.y + mesh.positions[idx[2]] * b.z;
                material.mapping.at(p, Vec3::ZERO, Vec3::ZERO).0
            } else {
                match mesh.uvs.as_deref() {
                    Some(uvs) => uvs[idx[0]] * b.x + uvs[idx[1]] * b.y + uvs[idx[2]] * b.z,
                    None => crate::math::Vec2::new(b.y, b.z),
                }
            };
            let mut at = crate::shading::TexPoint::new(uv, Default::default());
            if let (Some(uvs1), false) = (mesh.uvs1.as_deref(), material.mapping.generates()) {
                at.uv1 = uvs1[idx[0]] * b.x + uvs1[idx[1]] * b.y + uvs1[idx[2]] * b.z;
            }
            at
        });
        crate::shading::Texturing::present(material, texturing.alpha(material, at.as_ref()), Some(0.5))
    })
}

/// The eye depths d = −z_eye (nearest, farthest) of the corners of the scene's bounding box,
/// for [`zbuffer::check_planes`]; (0, 0) for an empty scene.
fn scene_depth(scene: &crate::scene::Scene, camera: &crate::camera::Camera) -> (f32, f32) {
    let b = scene.bounds();
    if b.is_empty() {
        return (0.0, 0.0);
    }
    let v = camera.camera_from_world().matrix();
    (0..8).fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), k| {
        let c = Vec3::new(
            if k & 1 == 0 { b.min.x } else { b.max.x },
            if k & 2 == 0 { b.min.y } else { b.max.y },
            if k & 4 == 0 { b.min.z } else { b.max.z },
        );
        let d = -v.transform_point3(c).z;
        (lo.min(d), hi.max(d))
    })
}

/// Where a tile's resolved pixels go: its band of the film. The tile's pixel (x, y) is the
/// band's pixel (x + dx, y + dy); those outside the band (a crop's edge) are not resolved.
struct Resolved<'a, 'b> {
    color: &'a mut [Vec3],
    aovs: Option<&'a mut AovRows<'b>>,
    stride: usize,
    dx: isize,
    dy: isize,
}

impl Resolved<'_, '_> {
    /// The tile's columns and rows that land in the band, of a `tw × th` tile.
    fn window(&self, tw: usize, th: usize) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
        let band_rows = (self.color.len() / self.stride.max(1)) as isize;
        let span = |d: isize, n: usize, len: isize| (-d).max(0) as usize..((len - d).max(0) as usize).min(n);
        (span(self.dx, tw, self.stride as isize), span(self.dy, th, band_rows))
    }

    /// The index in the band of the tile's pixel (x, y), which lies in [`Resolved::window`].
    fn at(&self, x: usize, y: usize) -> usize {
        (y as isize + self.dy) as usize * self.stride + (x as isize + self.dx) as usize
    }
}

/// Averages each pixel's samples of a tile into the film: the colour (`colors`, the
/// samples' shaded colours with blended surfaces composited), and the per-pixel AOV values
/// when AOVs are wanted (always those of the samples' own opaque or masked surfaces).
fn resolve(
    ctx: &ShadeContext,
    buf: &SampleBuffer,
    offsets: &[[i32; 2]],
    shared: bool,
    mut out: Resolved,
    colors: &[Vec3],
) {
    let color_of = |i: usize| colors[i];
    let spp = buf.spp as usize;
    let (tw, th) = (buf.width as usize, buf.height as usize);
    let inv = 1.0 / spp as f32;
    let (xs, ys) = out.window(tw, th);
    let Some(aovs) = out.aovs.take() else {
        for y in ys {
            let start = out.at(xs.start, y);
            let row = &mut out.color[start..start + xs.len()];
            if spp == 1 {
                row.copy_from_slice(&colors[y * tw + xs.start..y * tw + xs.end]);
                continue;
            }
            for (x, c) in xs.clone().zip(row.iter_mut()) {
                let pix = y * tw + x;
                *c = (0..spp).fold(Vec3::ZERO, |acc, s| acc + color_of(pix * spp + s)) * inv;
            }
        }
        return;
    };
    let nearest_centre = |offs: &[[i32; 2]]| {
        let d = |o: &[i32; 2]| {
            let (dx, dy) = ((o[0] - FIXED_ONE / 2) as i64, (o[1] - FIXED_ONE / 2) as i64);
            dx * dx + dy * dy
        };
        (0..offs.len()).min_by_key(|&s| d(&offs[s])).unwrap_or(0)
    };
    let shared_rep = nearest_centre(&offsets[..spp.min(offsets.len())]);
    for y in ys {
        for x in xs.clone() {
            let pix = y * tw + x;
            let rep = if shared { shared_rep } else { nearest_centre(&offsets[pix * spp..pix * spp + spp]) };
            let o = out.at(x, y);
            if !ctx.needs.every_sample {
                // Only the central sample's outputs are asked for: shade it alone.
                let c = (0..spp).fold(Vec3::ZERO, |acc, s| acc + colors[pix * spp + s]);
                let acc = Sample {
                    color: c * inv,
                    sample_count: spp as f32,
                    ..ctx.shade(buf, pix * spp + rep, colors[pix * spp + rep])
                };
                out.color[o] = acc.color;
                aovs.set(o, &acc);
                continue;
            }
            let mut acc = Sample::background(Vec3::ZERO);
            let (mut c, mut nw, mut nc, mut albedo) = (Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, Vec3::ZERO);
            let mut overdraw = 0.0;
            for s in 0..spp {
                let smp = ctx.shade(buf, pix * spp + s, colors[pix * spp + s]);
                overdraw += smp.overdraw;
                c += smp.color;
                nw += smp.n_world;
                nc += smp.n_camera;
                albedo += smp.albedo;
                if s == rep {
                    acc = smp;
                }
            }
            acc.color = c * inv;
            acc.n_world = nw * inv;
            acc.n_camera = nc * inv;
            acc.albedo = albedo * inv;
            acc.overdraw = overdraw * inv;
            acc.sample_count = spp as f32;
            out.color[o] = acc.color;
            aovs.set(o, &acc);
        }
    }
}
