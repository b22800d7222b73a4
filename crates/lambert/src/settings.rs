//! Render settings: every knob of a render, with one name each.
//!
//! The same names are used by the scene file's `[render]` table, the CLI's `--set key=value`
//! (and its dedicated flags) and, later, the Python API. [`RenderSettings::from_table`] reads
//! them from a TOML table, so unknown keys and wrong types are errors naming the key.

use crate::image::tonemap::ToneMap;
use crate::shading::{ShadingMode, SpecularModel};
use crate::{Error, Result};
use serde::Deserialize;

/// Which renderer draws the image.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Renderer {
    /// The z-buffer rasterizer.
    #[default]
    Raster,
    /// The Whitted ray tracer ([`crate::trace`]).
    Raytrace,
}

/// How the z-buffer stores depth (notes: "Typically 24 bits").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DepthFormat {
    /// 32-bit float window depth.
    #[default]
    Float32,
    /// 24-bit unsigned fixed point, z_w · (2²⁴ − 1) rounded to nearest.
    Fixed24,
}

/// How hidden surfaces are removed (notes: "Visibility").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Visibility {
    /// Per-sample depth test against the z-buffer.
    #[default]
    ZBuffer,
    /// Painter's algorithm: primitives sorted by depth, drawn farthest first, no depth test.
    Painter,
    /// A BSP tree traversed back to front for the viewpoint, no depth test.
    Bsp,
}

/// Where each pixel's antialiasing samples lie.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SamplePattern {
    /// A fixed rotated grid (n × n grid rotated by atan(1/2)), the same in every pixel.
    #[default]
    RotatedGrid,
    /// One jittered sample in each cell of a near-square grid, seeded per pixel.
    Stratified,
}

/// An output besides colour (an arbitrary output variable).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Aov {
    /// The z-buffer value: window depth z_w = (z_ndc + 1)/2 ∈ [0, 1]; background 1.
    Depth,
    /// Eye-space z (negative in front of the camera); background −∞.
    ZEye,
    /// Euclidean distance from the eye (the ray tracer's hit distance t for unit rays);
    /// background +∞.
    Distance,
    /// Unit shading normal, world space; background (0, 0, 0).
    NormalWorld,
    /// Unit shading normal, camera space; background (0, 0, 0).
    NormalCamera,
    /// Diffuse reflectance after textures and vertex colours; background (0, 0, 0).
    Albedo,
    /// Index of the object in the scene; background u32::MAX.
    ObjectId,
    /// Index of the material; background u32::MAX.
    MaterialId,
    /// Index of the triangle within its object; background u32::MAX.
    PrimitiveId,
    /// How many times the pixel was painted (fragment writes averaged over its samples): the
    /// wasted work of the painter's algorithm; background 0.
    Overdraw,
    /// The eye-space size of one depth-buffer step at the pixel's depth (for the depth format
    /// in use): small near the near plane, large far away; background +∞.
    DepthPrecision,
    /// Ray tracer: accelerator node (or grid cell) visits plus primitive tests of the
    /// pixel's primary rays, summed over its samples (a heat map of traversal cost); 0 for
    /// the rasterizer.
    TraversalCost,
}

impl Aov {
    /// Every AOV, in output order.
    pub const ALL: [Aov; 12] = [
        Aov::Depth,
        Aov::ZEye,
        Aov::Distance,
        Aov::NormalWorld,
        Aov::NormalCamera,
        Aov::Albedo,
        Aov::ObjectId,
        Aov::MaterialId,
        Aov::PrimitiveId,
        Aov::Overdraw,
        Aov::DepthPrecision,
        Aov::TraversalCost,
    ];

    /// The name used in settings, file names and EXR layers.
    pub fn name(&self) -> &'static str {
        match self {
            Aov::Depth => "depth",
            Aov::ZEye => "z_eye",
            Aov::Distance => "distance",
            Aov::NormalWorld => "normal_world",
            Aov::NormalCamera => "normal_camera",
            Aov::Albedo => "albedo",
            Aov::ObjectId => "object_id",
            Aov::MaterialId => "material_id",
            Aov::PrimitiveId => "primitive_id",
            Aov::Overdraw => "overdraw",
            Aov::DepthPrecision => "depth_precision",
            Aov::TraversalCost => "traversal_cost",
        }
    }
}

impl std::str::FromStr for Aov {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Aov::ALL.into_iter().find(|a| a.name() == s).ok_or_else(|| {
            let names: Vec<_> = Aov::ALL.iter().map(|a| a.name()).collect();
            Error::invalid("aov", format!("unknown AOV '{s}' (expected one of {})", names.join(", ")))
        })
    }
}

/// Every setting of a render. Field names are the keys of the `[render]` table.
///
/// | key | type | default | meaning |
/// | --- | --- | --- | --- |
/// | `renderer` | `"raster"` \| `"raytrace"` | raster | which pipeline |
/// | `width`, `height` | int | 640, 480 | image size in pixels (1 ..= 32768 each, ≤ 2^26 pixels in all) |
/// | `spp` | int | 1 | antialiasing samples per pixel (1 ..= 64) |
/// | `sample_pattern` | `"rotated-grid"` \| `"stratified"` | rotated-grid | sample positions |
/// | `seed` | int | 0 | seed of every random choice |
/// | `threads` | int | 0 | worker threads, 0 = one per core |
/// | `camera` | int | 0 | index of the scene camera to use |
/// | `shading` | `"flat"` \| `"gouraud"` \| `"phong"` | phong | default shading mode |
/// | `specular` | `"phong"` \| `"blinn"` | blinn | specular model |
/// | `cull_backfaces` | bool | false | drop triangles facing away |
/// | `depth_format` | `"float32"` \| `"fixed24"` | float32 | z-buffer storage |
/// | `depth_bias_factor` | float | 0 | polygon offset: × max depth slope |
/// | `depth_bias_units` | float | 0 | polygon offset: × smallest depth step |
/// | `reversed_z` | bool | false | store 1 − z_w, computed directly from 1/w (float32 only) |
/// | `visibility` | `"zbuffer"` \| `"painter"` \| `"bsp"` | zbuffer | hidden-surface method |
/// | `painter_key` | `"min"` \| `"max"` \| `"centroid"` | min | painter's sort key (eye depth of a triangle) |
/// | `painter_check` | bool | true | painter: detect cyclic overlap / interpenetration, report in the log |
/// | `bsp_partition` | `"least-crossing"` \| `"first-polygon"` | least-crossing | BSP plane choice |
/// | `bsp_candidates` | int | 8 | random candidate planes per BSP node |
/// | `exposure` | float | 0 | stops: colour × 2^exposure before tone mapping |
/// | `tonemap` | `"clamp"` \| `"reinhard"` \| `"aces"` | clamp | display transform for PNG |
/// | `aovs` | list of names | [] | extra outputs (see [`Aov`]) |
/// | `accel` | `"bvh"` \| `"grid"` \| `"list"` | bvh | ray tracer: acceleration structure |
/// | `max_depth` | int | 5 | ray tracer: most reflection/refraction bounces (0 ..= 64) |
/// | `fresnel` | bool | true | ray tracer: Fresnel-weight reflection and refraction of transparent materials |
/// | `bounding_volume` | `"none"` \| `"sphere"` \| `"aabb"` \| `"obb"` \| `"kdop"` | none | ray tracer: per-object volume tested first |
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RenderSettings {
    /// Which pipeline renders.
    pub renderer: Renderer,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Where the samples lie.
    pub sample_pattern: SamplePattern,
    /// Seed of every random choice.
    pub seed: u64,
    /// Worker threads (0 = one per core).
    pub threads: usize,
    /// Index of the scene camera.
    pub camera: usize,
    /// Default shading mode (materials may override it).
    pub shading: ShadingMode,
    /// Specular model.
    pub specular: SpecularModel,
    /// Drop back-facing triangles.
    pub cull_backfaces: bool,
    /// Z-buffer storage.
    pub depth_format: DepthFormat,
    /// Polygon offset: multiple of the triangle's maximum depth slope.
    pub depth_bias_factor: f32,
    /// Polygon offset: multiple of the smallest resolvable depth difference.
    pub depth_bias_units: f32,
    /// Reversed-z: the buffer stores 1 − z_w (computed from 1/w, so far depths keep float
    /// precision) and nearer means larger. Only with `depth_format = "float32"`.
    pub reversed_z: bool,
    /// Hidden-surface method.
    pub visibility: Visibility,
    /// The painter's sort key (min, max or centroid depth of a triangle).
    pub painter_key: crate::raster::visibility::painter::PainterKey,
    /// With the painter's algorithm, look for cyclic overlap and interpenetration in the view
    /// and report them in the render log (costs about as much as the render on large meshes).
    pub painter_check: bool,
    /// How the BSP tree chooses its partition planes.
    pub bsp_partition: crate::raster::visibility::bsp::PartitionChoice,
    /// Candidate planes per BSP node (least-crossing).
    pub bsp_candidates: u32,
    /// Exposure in stops.
    pub exposure: f32,
    /// Tone map for 8-bit output.
    pub tonemap: ToneMap,
    /// Extra outputs.
    pub aovs: Vec<Aov>,
    /// Ray tracer: the acceleration structure.
    pub accel: crate::trace::accel::AccelKind,
    /// Ray tracer: the most reflection/refraction bounces.
    pub max_depth: u32,
    /// Ray tracer: Fresnel weighting of transparent materials.
    pub fresnel: bool,
    /// Ray tracer: the per-object bounding volume.
    pub bounding_volume: crate::trace::bounds::BoundingVolumeKind,
}

/// The most samples per pixel the rasterizer takes.
pub const MAX_SPP: u32 = 64;

/// The largest `max_depth` (bounce count) of the ray tracer.
pub const MAX_DEPTH: u32 = 64;

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            renderer: Renderer::Raster,
            width: 640,
            height: 480,
            spp: 1,
            sample_pattern: SamplePattern::RotatedGrid,
            seed: 0,
            threads: 0,
            camera: 0,
            shading: ShadingMode::Phong,
            specular: SpecularModel::Blinn,
            cull_backfaces: false,
            depth_format: DepthFormat::Float32,
            depth_bias_factor: 0.0,
            depth_bias_units: 0.0,
            reversed_z: false,
            visibility: Visibility::ZBuffer,
            painter_key: Default::default(),
            painter_check: true,
            bsp_partition: Default::default(),
            bsp_candidates: 8,
            exposure: 0.0,
            tonemap: ToneMap::Clamp,
            aovs: Vec::new(),
            accel: crate::trace::accel::AccelKind::Bvh,
            max_depth: 5,
            fresnel: true,
            bounding_volume: crate::trace::bounds::BoundingVolumeKind::None,
        }
    }
}

impl RenderSettings {
    /// Settings from a TOML table (the scene file's `[render]`, with CLI overrides applied).
    ///
    /// # Errors
    /// Unknown keys, wrong types and invalid values, naming the key.
    pub fn from_table(table: &toml::Table) -> Result<Self> {
        let s: RenderSettings = toml::Value::Table(table.clone())
            .try_into()
            .map_err(|e: toml::de::Error| Error::invalid("render settings", e.message().to_string()))?;
        s.validate()?;
        Ok(s)
    }

    /// Checks ranges: image size, spp, finite biases and exposure.
    ///
    /// # Errors
    /// Names the setting.
    pub fn validate(&self) -> Result<()> {
        crate::image::check_size(self.width, self.height)?;
        if self.reversed_z && self.depth_format != DepthFormat::Float32 {
            return Err(Error::invalid("reversed_z", "needs depth_format = \"float32\" (fixed point gains nothing)"));
        }
        if self.max_depth > MAX_DEPTH {
            return Err(Error::invalid("max_depth", format!("{} is not in 0..={MAX_DEPTH}", self.max_depth)));
        }
        if self.spp == 0 || self.spp > MAX_SPP {
            return Err(Error::invalid("spp", format!("{} is not in 1..={MAX_SPP}", self.spp)));
        }
        for (name, v) in [
            ("depth_bias_factor", self.depth_bias_factor),
            ("depth_bias_units", self.depth_bias_units),
            ("exposure", self.exposure),
        ] {
            if !v.is_finite() {
                return Err(Error::invalid(name, format!("{v} is not finite")));
            }
        }
        Ok(())
    }
}

/// Sets `key = value` in a settings table, where `value` is TOML (`4`, `true`, `"phong"`,
/// `["depth"]`) or, if it does not parse as TOML, a bare string (`phong`). Dotted keys are not
/// allowed: every setting is top-level.
///
/// # Errors
/// When the assignment has no `=` or an empty key.
pub fn apply_override(table: &mut toml::Table, assignment: &str) -> Result<()> {
    let (key, value) = assignment
        .split_once('=')
        .ok_or_else(|| Error::invalid("--set", format!("'{assignment}' is not key=value")))?;
    let key = key.trim();
    if key.is_empty() {
        return Err(Error::invalid("--set", format!("'{assignment}' has an empty key")));
    }
    let value = value.trim();
    let parsed = toml::from_str::<toml::Table>(&format!("v = {value}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(value.to_string()));
    table.insert(key.to_string(), parsed);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_parse_toml_or_fall_back_to_strings() {
        let mut t = toml::Table::new();
        for a in
            ["width=64", "shading=gouraud", "cull_backfaces=true", "aovs=[\"depth\", \"object_id\"]", "exposure = -1.5"]
        {
            apply_override(&mut t, a).unwrap();
        }
        let s = RenderSettings::from_table(&t).unwrap();
        assert_eq!(s.width, 64);
        assert_eq!(s.shading, ShadingMode::Gouraud);
        assert!(s.cull_backfaces);
        assert_eq!(s.aovs, vec![Aov::Depth, Aov::ObjectId]);
        assert_eq!(s.exposure, -1.5);
    }

    #[test]
    fn unknown_keys_and_bad_values_name_the_key() {
        let mut t = toml::Table::new();
        apply_override(&mut t, "widht=64").unwrap();
        assert!(RenderSettings::from_table(&t).unwrap_err().to_string().contains("widht"));
        let mut t = toml::Table::new();
        apply_override(&mut t, "shading=toon").unwrap();
        assert!(RenderSettings::from_table(&t).unwrap_err().to_string().contains("toon"));
        let mut t = toml::Table::new();
        apply_override(&mut t, "width=0").unwrap();
        assert!(RenderSettings::from_table(&t).unwrap_err().to_string().contains("width"));
        assert!(apply_override(&mut t, "novalue").is_err());
    }
}
