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
//! Tiles are rendered in parallel (rayon); every tile sees its triangles in submission
//! order, so the image is bit-identical for any thread count.
//!
//! Culling: back faces are dropped when the `cull_backfaces` setting is on, and always for
//! single-sided materials (`double_sided = false`, as glTF means it).
//!
//! Antialiasing outputs: colour, normals and albedo are averages over the pixel's samples
//! (background samples count as the background colour, or zero for normals and albedo);
//! depth, z_eye, distance and the ids are never averaged: they are the values of the
//! pixel's sample nearest to its centre.

pub mod bin;
pub mod clip;
pub mod edge;
pub mod shade;
pub mod tile;
pub mod vertex;
pub mod zbuffer;

use crate::camera::Viewport;
use crate::film::{AovImage, Film};
use crate::geometry::Mesh;
use crate::image::Image;
use crate::math::Vec3;
use crate::render::Progress;
use crate::sampling::sample_offsets;
use crate::scene::{Geometry, Scene};
use crate::settings::{Aov, RenderSettings, SamplePattern};
use crate::shading::ShadingMode;
use crate::{Error, Result};
use bin::{TileGrid, CLIPPED_FLAG, TILE};
use edge::FIXED_ONE;
use rayon::prelude::*;
use shade::{Sample, ShadeContext};
use std::sync::atomic::{AtomicU64, Ordering};
use tile::{SampleBuffer, TileRaster};
use vertex::{Draw, VertexContext, Viewer, WindowMap};

/// The pixels of one finished tile.
struct TileOut {
    x0: u32,
    y0: u32,
    w: u32,
    h: u32,
    color: Vec<Vec3>,
    /// Per-pixel AOV values, when AOVs were asked for.
    samples: Option<Vec<Sample>>,
}

/// Renders `scene` with the z-buffer pipeline.
///
/// # Errors
/// When the settings' camera index does not exist.
pub fn render(scene: &Scene, settings: &RenderSettings, progress: &dyn Progress) -> Result<Film> {
    let camera = scene.cameras.get(settings.camera).ok_or_else(|| {
        Error::invalid("camera", format!("camera {} does not exist (the scene has {})", settings.camera, scene.cameras.len()))
    })?;
    let mut stats = Vec::new();
    let mut clock = std::time::Instant::now();
    let mut lap = |name: &str, stats: &mut Vec<(String, f64)>| {
        stats.push((format!("{name} ms"), clock.elapsed().as_secs_f64() * 1e3));
        clock = std::time::Instant::now();
    };
    let vp = Viewport::new(settings.width, settings.height);
    let window = WindowMap::new(vp);
    let clip_from_world = camera.clip_from_world(vp.aspect());
    let viewer = Viewer { eye: camera.eye(), forward: camera.forward(), perspective: camera.projection.is_perspective() };
    let vctx = VertexContext { clip_from_world, window, viewer, lights: &scene.lights, specular: settings.specular };

    // Meshes the rasterizer makes itself: tessellated shapes, and meshes lacking normals.
    let arena: Vec<Option<Mesh>> = scene
        .objects
        .iter()
        .map(|o| match &o.geometry {
            Geometry::Shape(s) => Some(s.tessellate()),
            Geometry::Mesh(id) => {
                let m = &scene.meshes[*id as usize];
                m.normals.is_none().then(|| {
                    let mut m = m.clone();
                    m.compute_normals();
                    m
                })
            }
        })
        .collect();

    let draws: Vec<Draw> = scene
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let mesh = match (&arena[i], &o.geometry) {
                (Some(m), _) => m,
                (None, Geometry::Mesh(id)) => &scene.meshes[*id as usize],
                (None, Geometry::Shape(_)) => unreachable!("shapes are always tessellated into the arena"),
            };
            let material = &scene.materials[o.material as usize];
            let mode = material.shading.unwrap_or(settings.shading);
            let verts = vertex::process(&vctx, mesh, &o.world_from_object);
            let gouraud = (mode == ShadingMode::Gouraud).then(|| vertex::gouraud_colors(&vctx, mesh, material, &verts));
            Draw {
                object: i as u32,
                mesh,
                material,
                material_id: o.material,
                mode,
                front_ccw: !o.world_from_object.swaps_handedness(),
                cull_back: settings.cull_backfaces || !material.double_sided,
                verts,
                gouraud,
            }
        })
        .collect();

    lap("vertex", &mut stats);
    let grid = TileGrid::new(settings.width, settings.height);
    let tctx = bin::TriangleContext { window, grid, lights: &scene.lights, viewer, specular: settings.specular };
    let items = bin::bin_all(&tctx, &draws);
    lap("triangle setup and binning", &mut stats);
    stats.push(("triangles submitted".into(), draws.iter().map(|d| d.mesh.indices.len()).sum::<usize>() as f64));
    stats.push(("triangle-tile pairs binned".into(), items.iter().map(|i| i.refs.len()).sum::<usize>() as f64));
    stats.push(("triangles made by clipping".into(), items.iter().map(|i| i.clipped.len()).sum::<usize>() as f64));

    let sctx = ShadeContext {
        draws: &draws,
        items: &items,
        lights: &scene.lights,
        viewer,
        specular: settings.specular,
        camera_from_world: camera.camera_from_world().matrix(),
        background: scene.background,
        format: settings.depth_format,
        want_aovs: !settings.aovs.is_empty(),
    };

    let spp = settings.spp;
    let shared = settings.sample_pattern == SamplePattern::RotatedGrid || spp == 1;
    let to_fixed = |o: [f32; 2]| [(o[0] * FIXED_ONE as f32) as i32, (o[1] * FIXED_ONE as f32) as i32];
    let shared_offsets: Vec<[i32; 2]> =
        sample_offsets(settings.sample_pattern, spp, settings.seed, 0, 0).into_iter().map(to_fixed).collect();
    let done = AtomicU64::new(0);
    let total = grid.count() as u64;

    let tiles: Vec<TileOut> = (0..grid.count())
        .into_par_iter()
        .map_init(|| SampleBuffer::new(0, 0, 1, settings.depth_format), |buf, t| {
            let (tx, ty) = (t as u32 % grid.cols, t as u32 / grid.cols);
            let (x0, y0) = (tx * TILE, ty * TILE);
            let (w, h) = (TILE.min(settings.width - x0), TILE.min(settings.height - y0));
            let offsets: Vec<[i32; 2]> = if shared {
                shared_offsets.clone()
            } else {
                (0..h)
                    .flat_map(|y| (0..w).map(move |x| (x, y)))
                    .flat_map(|(x, y)| sample_offsets(settings.sample_pattern, spp, settings.seed, x0 + x, y0 + y))
                    .map(to_fixed)
                    .collect()
            };
            let raster = TileRaster {
                x0: x0 as i32,
                y0: y0 as i32,
                offsets: &offsets,
                shared_pattern: shared,
                format: settings.depth_format,
                bias_factor: settings.depth_bias_factor,
                bias_units: settings.depth_bias_units,
            };
            buf.reset(w, h, spp, settings.depth_format);
            for (ii, item) in items.iter().enumerate() {
                let draw = &draws[item.draw as usize];
                let refs = &item.refs[item.tile_start[t] as usize..item.tile_start[t + 1] as usize];
                for &r in refs {
                    let v = if r & CLIPPED_FLAG != 0 {
                        item.clipped[(r & !CLIPPED_FLAG) as usize].v
                    } else {
                        draw.mesh.indices[(item.first_tri + r) as usize].map(|k| draw.verts[k as usize].screen)
                    };
                    raster.triangle(buf, v, draw.front_ccw, ii as u32, r);
                }
            }
            let (color, samples) = resolve(&sctx, buf, &offsets, shared);
            let d = done.fetch_add(1, Ordering::Relaxed) + 1;
            progress.advance(d, total);
            TileOut { x0, y0, w, h, color, samples }
        })
        .collect();

    lap("raster and shade", &mut stats);
    let mut film = assemble(settings, &tiles, scene.background);
    lap("film", &mut stats);
    film.stats = stats;
    Ok(film)
}

/// Shades every sample of a tile and averages each pixel's samples: the pixel colours, and
/// the per-pixel AOV values when AOVs are wanted.
fn resolve(ctx: &ShadeContext, buf: &SampleBuffer, offsets: &[[i32; 2]], shared: bool) -> (Vec<Vec3>, Option<Vec<Sample>>) {
    let spp = buf.spp as usize;
    let n = (buf.width * buf.height) as usize;
    let mut color = Vec::with_capacity(n);
    if !ctx.want_aovs {
        let inv = 1.0 / spp as f32;
        for pix in 0..n {
            if spp == 1 {
                color.push(ctx.shade_color(buf, pix));
            } else {
                let sum = (0..spp).fold(Vec3::ZERO, |acc, s| acc + ctx.shade_color(buf, pix * spp + s));
                color.push(sum * inv);
            }
        }
        return (color, None);
    }
    let nearest_centre = |offs: &[[i32; 2]]| {
        let d = |o: &[i32; 2]| {
            let (dx, dy) = ((o[0] - FIXED_ONE / 2) as i64, (o[1] - FIXED_ONE / 2) as i64);
            dx * dx + dy * dy
        };
        (0..offs.len()).min_by_key(|&s| d(&offs[s])).unwrap_or(0)
    };
    let shared_rep = nearest_centre(&offsets[..spp.min(offsets.len())]);
    let mut out = Vec::with_capacity(n);
    for pix in 0..n {
        let rep = if shared { shared_rep } else { nearest_centre(&offsets[pix * spp..pix * spp + spp]) };
        let mut acc = Sample::background(Vec3::ZERO);
        let (mut c, mut nw, mut nc, mut albedo) = (Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, Vec3::ZERO);
        for s in 0..spp {
            let smp = ctx.shade(buf, pix * spp + s);
            c += smp.color;
            nw += smp.n_world;
            nc += smp.n_camera;
            albedo += smp.albedo;
            if s == rep {
                acc = smp;
            }
        }
        let inv = 1.0 / spp as f32;
        acc.color = c * inv;
        acc.n_world = nw * inv;
        acc.n_camera = nc * inv;
        acc.albedo = albedo * inv;
        color.push(acc.color);
        out.push(acc);
    }
    (color, Some(out))
}

/// Copies the tiles into the film's images.
fn assemble(settings: &RenderSettings, tiles: &[TileOut], background: Vec3) -> Film {
    let (w, h) = (settings.width, settings.height);
    let mut color = Image::new(w, h, background);
    let mut samples: Option<Image<Sample>> =
        (!settings.aovs.is_empty()).then(|| Image::new(w, h, Sample::background(background)));
    for t in tiles {
        for y in 0..t.h {
            let row = ((t.y0 + y) * w + t.x0) as usize;
            let src = (y * t.w) as usize..((y + 1) * t.w) as usize;
            color.pixels_mut()[row..row + t.w as usize].copy_from_slice(&t.color[src.clone()]);
            if let (Some(im), Some(s)) = (&mut samples, &t.samples) {
                im.pixels_mut()[row..row + t.w as usize].copy_from_slice(&s[src]);
            }
        }
    }
    let aovs = match &samples {
        None => Vec::new(),
        Some(im) => settings
            .aovs
            .iter()
            .map(|&a| {
                let img = match a {
                    Aov::Depth => AovImage::Scalar(im.map(|s| s.depth)),
                    Aov::ZEye => AovImage::Scalar(im.map(|s| s.z_eye)),
                    Aov::Distance => AovImage::Scalar(im.map(|s| s.distance)),
                    Aov::NormalWorld => AovImage::Vector(im.map(|s| s.n_world)),
                    Aov::NormalCamera => AovImage::Vector(im.map(|s| s.n_camera)),
                    Aov::Albedo => AovImage::Vector(im.map(|s| s.albedo)),
                    Aov::ObjectId => AovImage::Id(im.map(|s| s.object)),
                    Aov::MaterialId => AovImage::Id(im.map(|s| s.material)),
                    Aov::PrimitiveId => AovImage::Id(im.map(|s| s.primitive)),
                };
                (a, img)
            })
            .collect(),
    };
    Film { color, aovs, stats: Vec::new() }
}
