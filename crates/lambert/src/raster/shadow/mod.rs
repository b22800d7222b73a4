//! Shadow maps (notes: "Shadow Maps"): a depth render of the scene from each light; at
//! shading time a point goes to the light's map and is lit where it is no farther than the
//! depth stored there.
//!
//! - Directional lights: one orthographic map along the light, fitted to the part of the
//!   scene's box that the camera's view volume can see (so its texels are spent on what is
//!   on screen); every caster of the scene lies within its depth range.
//! - Spot lights: one perspective map along the axis, covering the cone (cones wider than
//!   [`view::MAX_SPOT_HALF_ANGLE`] take a point light's cube).
//! - Point lights: a cube of six 90° maps, each half the map size (six faces of 1024² for
//!   `shadow_map_size = 2048` hold 1.5× the texels of one 2048² map).
//!
//! Bias, in world units: texel × (`shadow_bias` + `shadow_slope_bias` × reach × tan θ),
//! where texel is the map's texel size at the point, θ the angle between the surface and
//! the light (tan θ capped at tan 88°), and reach how far from the point the filter reads
//! texels (½ texel for one nearest comparison, n texels for `shadow_pcf = n`): a surface
//! tilted by θ changes depth by texel · tan θ across one texel, which is the "shadow acne"
//! the bias removes.
//!
//! Percentage-closer filtering (`shadow_pcf = n ≥ 1`): the fraction of lit comparisons,
//! each bilinearly weighted between four texels (one tap for n = 1, as a GPU's hardware
//! PCF), over a (2n − 1)² grid of taps one texel apart; 0 makes one nearest-texel
//! comparison, the hard-edged map of the notes.
//!
//! The maps plug into [`Occluder`], the trait the ray tracer's shadow rays implement: the
//! illumination code does not know which answers it.
//!
//! Spot and point lights' maps do not depend on the camera: they are kept in a
//! [`MapCache`] (the prepared scene's) and reused by every later frame of the same light and
//! map settings; directional maps, fitted to each view, are kept for the last few views
//! (the tiles of one image rendered apart share one).

mod depth;
pub mod view;

use crate::geometry::Aabb;
use crate::math::Vec3;
use crate::scene::Light;
use crate::shading::{NoOcclusion, Occluder, SpecularModel, SurfaceMaterial, SurfacePoint};
pub use depth::Caster;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use view::View;

/// Shadow-map settings (keys `shadow_maps`, `shadow_map_size`, `shadow_bias`,
/// `shadow_slope_bias`, `shadow_pcf`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowSettings {
    /// Render shadow maps and shade with them (OpenGL has no shadows unless a program
    /// renders them, so the rasterizer's default is off).
    pub enabled: bool,
    /// Texels per side of a directional or spot light's map (a point light's cube faces
    /// are half this).
    pub size: u32,
    /// Constant bias, in texels.
    pub bias: f32,
    /// Slope-scaled bias, in texels per unit of tan θ and texel of filter reach.
    pub slope_bias: f32,
    /// Percentage-closer filtering: 0 for one nearest-texel comparison, n ≥ 1 for (2n − 1)²
    /// bilinear taps.
    pub pcf: u32,
}

/// The steepest slope the bias allows for (tan 88°): a surface lit more obliquely is lit by
/// less than 3.5 % of the light's strength, and a larger bias would detach shadows from
/// their casters.
const MAX_SLOPE: f32 = 28.6;

/// The largest `shadow_map_size`.
pub const MAX_SIZE: u32 = 16384;
/// The largest `shadow_pcf`.
pub const MAX_PCF: u32 = 8;

impl Default for ShadowSettings {
    fn default() -> Self {
        Self { enabled: false, size: 2048, bias: 1.0, slope_bias: 1.5, pcf: 1 }
    }
}

/// One map: its view and depths.
struct Map {
    view: View,
    depth: Vec<f32>,
}

/// A light's maps: one, or six for a cube.
enum LightMaps {
    One(Map),
    Cube(Box<[Map; 6]>),
}

/// The shadow maps of a frame's lights (none for ambient lights).
pub struct ShadowMaps {
    lights: Vec<Option<Arc<LightMaps>>>,
    settings: ShadowSettings,
    /// Lights whose maps came from the cache.
    reused: usize,
}

/// The most maps a [`MapCache`] keeps (it is emptied when full: a sweep over map settings
/// should not keep every variant's texels).
const CACHE_ENTRIES: usize = 16;

/// The most view-dependent maps (directional lights', fitted to a view) a [`MapCache`]
/// keeps: those of the last few views, so the tiles of one image rendered apart (the
/// `crop` setting) and renders repeating a view share one map.
const VIEW_ENTRIES: usize = 4;

/// The maps of one scene kept across frames, by the light and every setting and input their
/// texels depend on: view-independent ones (spot and point lights'), and directional ones of
/// the last few views.
#[derive(Default)]
pub struct MapCache {
    maps: Mutex<HashMap<String, Arc<LightMaps>>>,
    views: Mutex<std::collections::VecDeque<(String, Arc<LightMaps>)>>,
}

impl MapCache {
    /// The maps under `key`, rendered by `render` when absent; counts a reuse in `reused`.
    fn get_or_render(&self, key: String, reused: &mut usize, render: impl FnOnce() -> LightMaps) -> Arc<LightMaps> {
        if let Some(m) = self.maps.lock().unwrap_or_else(|e| e.into_inner()).get(&key) {
            *reused += 1;
            return Arc::clone(m);
        }
        let maps = Arc::new(render());
        let mut cache = self.maps.lock().unwrap_or_else(|e| e.into_inner());
        if cache.len() >= CACHE_ENTRIES {
            cache.clear();
        }
        cache.insert(key, Arc::clone(&maps));
        maps
    }

    /// As [`MapCache::get_or_render`], for the maps of one view (kept for the last
    /// [`VIEW_ENTRIES`] keys).
    fn get_or_render_view(
        &self,
        key: String,
        reused: &mut usize,
        render: impl FnOnce() -> LightMaps,
    ) -> Arc<LightMaps> {
        if let Some((_, m)) = self.views.lock().unwrap_or_else(|e| e.into_inner()).iter().find(|(k, _)| *k == key) {
            *reused += 1;
            return Arc::clone(m);
        }
        let maps = Arc::new(render());
        let mut views = self.views.lock().unwrap_or_else(|e| e.into_inner());
        if views.len() >= VIEW_ENTRIES {
            views.pop_front();
        }
        views.push_back((key, Arc::clone(&maps)));
        maps
    }
}

impl ShadowMaps {
    /// Renders the maps of every light of `lights` that casts shadows, from `casters` (the
    /// scene's triangles, whose box is `bounds`), for a camera whose view volume has the
    /// eight corners `frustum` (its far corners brought in to the scene). Spot and point
    /// lights' maps come from `cache` when it holds them for the same light, settings and
    /// `casters_key` (what else the casters' coverage depends on: the texture filter of
    /// their alpha tests), and go into it when not.
    pub fn build(
        lights: &[Light],
        casters: &[Caster],
        bounds: &Aabb,
        frustum: &[Vec3; 8],
        settings: &ShadowSettings,
        (cache, casters_key): (&MapCache, &str),
    ) -> Self {
        let margin = settings.pcf + 1;
        let diag = bounds.extent().length();
        let render = |v: View| Map { depth: depth::render(&v, casters), view: v };
        let mut reused = 0;
        let lights = lights
            .iter()
            .enumerate()
            .map(|(i, light)| {
                if bounds.is_empty() {
                    return None;
                }
                // Casters are kept from a small fraction of the scene's size in front of a
                // light on (depth is stored linearly, so this costs no precision).
                let near = |p: Vec3| {
                    let d = (p.clamp(bounds.min, bounds.max) - p).length();
                    (1e-4 * diag).max(1e-3 * d).max(f32::MIN_POSITIVE)
                };
                let cube = |p: Vec3| {
                    let faces = view::cube(p, (settings.size / 2).max(1), near(p));
                    LightMaps::Cube(Box::new(faces.map(render)))
                };
                let key = || format!("{i} {light:?} {} {margin} {casters_key}", settings.size);
                match *light {
                    Light::Ambient { .. } | Light::Area { .. } => None,
                    Light::Directional { direction, .. } => {
                        // Fitted to the view: the view's frustum is part of the key.
                        let corners = frustum.map(|c| c.to_array().map(f32::to_bits));
                        Some(cache.get_or_render_view(format!("{} {corners:?}", key()), &mut reused, || {
                            LightMaps::One(render(view::directional(direction, bounds, frustum, settings.size, margin)))
                        }))
                    }
                    Light::Spot { position, direction, outer_angle, .. }
                        if outer_angle <= view::MAX_SPOT_HALF_ANGLE =>
                    {
                        Some(cache.get_or_render(key(), &mut reused, || {
                            LightMaps::One(render(view::perspective(
                                position,
                                direction,
                                outer_angle,
                                settings.size,
                                margin,
                                near(position),
                            )))
                        }))
                    }
                    Light::Spot { position, .. } | Light::Point { position, .. } => {
                        Some(cache.get_or_render(key(), &mut reused, || cube(position)))
                    }
                }
            })
            .collect();
        Self { lights, settings: *settings, reused }
    }

    /// How many lights' maps an earlier frame rendered.
    pub fn reused(&self) -> usize {
        self.reused
    }

    /// Texels of every map.
    pub fn texels(&self) -> usize {
        self.lights
            .iter()
            .flatten()
            .map(|l| match &**l {
                LightMaps::One(m) => m.depth.len(),
                LightMaps::Cube(f) => f.iter().map(|m| m.depth.len()).sum(),
            })
            .sum()
    }

    /// The occluder for a point whose geometric normal is `normal` (for the slope bias).
    #[inline]
    pub fn at(&self, normal: Vec3) -> MapOcclusion<'_> {
        MapOcclusion { maps: self, normal }
    }

    /// The fraction of light `light` that reaches `p` (geometric normal `n`, unit direction
    /// to the light `l`).
    fn visibility(&self, light: usize, p: Vec3, n: Vec3, l: Vec3) -> f32 {
        let Some(Some(maps)) = self.lights.get(light) else { return 1.0 };
        let map = match &**maps {
            LightMaps::One(m) => m,
            LightMaps::Cube(faces) => &faces[view::cube_face(p - faces[0].view.origin)],
        };
        let Some((x, y, z)) = map.view.on_map(map.view.in_light_space(p)) else { return 1.0 };
        let s = &self.settings;
        let cos = n.dot(l).abs().max(1e-6);
        let tan = ((1.0 - cos * cos).max(0.0).sqrt() / cos).min(MAX_SLOPE);
        let reach = if s.pcf == 0 { 0.5 } else { s.pcf as f32 };
        let z = z - map.view.texel_world(z) * (s.bias + s.slope_bias * reach * tan);
        map.lit_fraction(x, y, z, s.pcf)
    }
}

impl Map {
    /// The stored depth at texel (i, j), clamped to the map's edge.
    #[inline]
    fn at(&self, i: i64, j: i64) -> f32 {
        let n = self.view.size as i64;
        self.depth[(j.clamp(0, n - 1) * n + i.clamp(0, n - 1)) as usize]
    }

    /// The fraction of comparisons of depth `z` at map position (x, y) that find it lit.
    fn lit_fraction(&self, x: f32, y: f32, z: f32, pcf: u32) -> f32 {
        let size = self.view.size as f32;
        if !(x >= 0.0 && y >= 0.0 && x <= size && y <= size) {
            // Off the map: nothing was drawn there to cast a shadow.
            return 1.0;
        }
        let lit = |i: i64, j: i64| if z <= self.at(i, j) { 1.0 } else { 0.0 };
        if pcf == 0 {
            return lit(x as i64, y as i64);
        }
        let r = pcf as i64 - 1;
        let mut sum = 0.0;
        for dj in -r..=r {
            for di in -r..=r {
                // A bilinear tap: the four texels around (x + di, y + dj).
                let (u, v) = (x + di as f32 - 0.5, y + dj as f32 - 0.5);
                let (i, j) = (u.floor(), v.floor());
                let (fu, fv) = (u - i, v - j);
                let (i, j) = (i as i64, j as i64);
                let top = lit(i, j) * (1.0 - fu) + lit(i + 1, j) * fu;
                let bottom = lit(i, j + 1) * (1.0 - fu) + lit(i + 1, j + 1) * fu;
                sum += top * (1.0 - fv) + bottom * fv;
            }
        }
        sum / ((2 * r + 1) * (2 * r + 1)) as f32
    }
}

/// [`ShadowMaps`] answering for one point.
#[derive(Clone, Copy)]
pub struct MapOcclusion<'a> {
    maps: &'a ShadowMaps,
    normal: Vec3,
}

impl Occluder for MapOcclusion<'_> {
    #[inline]
    fn visibility(&self, light: usize, position: Vec3, to_light: Vec3, _: f32) -> f32 {
        self.maps.visibility(light, position, self.normal, to_light)
    }
}

/// The notes' illumination at `sp`, with the frame's shadow maps when it has them;
/// `geometric_normal` (the surface's, for the slope bias) is asked for only then.
#[inline]
pub fn illuminate(
    sp: &SurfacePoint,
    sm: &SurfaceMaterial,
    lights: &[Light],
    model: SpecularModel,
    shadows: Option<&ShadowMaps>,
    geometric_normal: impl FnOnce() -> Vec3,
) -> Vec3 {
    match shadows {
        Some(maps) => crate::shading::illuminate(sp, sm, lights, model, &maps.at(geometric_normal())),
        None => crate::shading::illuminate(sp, sm, lights, model, &NoOcclusion),
    }
}
