//! The one table of flat settings keys: each key's name, values, meaning, and where it goes
//! in [`RenderSettings`].

use super::value::{Value, Values};
use super::RenderSettings;
use crate::film::{Aov, Crop};
use crate::image::tonemap::ToneMap;
use crate::names::did_you_mean;
use crate::raster::shadow::{MAX_PCF, MAX_SIZE as MAX_SHADOW_SIZE};
use crate::raster::visibility::bsp::{PartitionChoice, MAX_CANDIDATES, MAX_GROWTH};
use crate::raster::visibility::painter::PainterKey;
use crate::raster::visibility::VisibilityKind;
use crate::raster::zbuffer::DepthFormat;
use crate::sampling::filter::MAX_RADIUS as MAX_FILTER_RADIUS;
use crate::sampling::{FilterKind, SamplePattern, SamplerKind, MAX_SPP};
use crate::settings::Renderer;
use crate::shading::{ShadingMode, SpecularModel};
use crate::texture::TextureFilter;
use crate::trace::accel::AccelKind;
use crate::trace::bounds::BoundingVolumeKind;
use crate::trace::MAX_DEPTH;
use crate::{Error, Result};

type Setter = fn(&mut RenderSettings, &Value) -> std::result::Result<(), String>;
type Getter = fn(&RenderSettings) -> Value;

/// One flat settings key: its name, values and meaning, and where it goes in
/// [`RenderSettings`].
pub struct Key {
    /// The key, as users write it.
    pub name: &'static str,
    /// The values it takes.
    pub values: Values,
    /// What it does.
    pub help: &'static str,
    pub(super) set: Setter,
    pub(super) get: Getter,
}

impl std::fmt::Debug for Key {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Key").field("name", &self.name).field("values", &self.values).finish()
    }
}

impl Key {
    /// The key's default value.
    pub fn default_value(&self) -> Value {
        (self.get)(&RenderSettings::default())
    }
}

const fn int(min: i64, max: i64) -> Values {
    Values::Int { min, max }
}

fn non_negative(v: f32) -> std::result::Result<f32, String> {
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("{v} is negative"))
    }
}

fn to_u32(v: i64) -> u32 {
    u32::try_from(v).unwrap_or(u32::MAX)
}

/// Every settings key, in the order the docs list them.
pub const KEYS: &[Key] = &[
    Key {
        name: "renderer",
        values: Values::Names(Renderer::NAMES),
        help: "which pipeline renders",
        set: |s, v| {
            s.renderer = v.name()?;
            Ok(())
        },
        get: |s| s.renderer.name().into(),
    },
    Key {
        name: "width",
        values: int(1, crate::image::MAX_DIMENSION as i64),
        help: "image width in pixels (at most 2^26 pixels in all)",
        set: |s, v| {
            s.film.width = to_u32(v.int(1, crate::image::MAX_DIMENSION as i64)?);
            Ok(())
        },
        get: |s| s.film.width.into(),
    },
    Key {
        name: "height",
        values: int(1, crate::image::MAX_DIMENSION as i64),
        help: "image height in pixels",
        set: |s, v| {
            s.film.height = to_u32(v.int(1, crate::image::MAX_DIMENSION as i64)?);
            Ok(())
        },
        get: |s| s.film.height.into(),
    },
    Key {
        name: "crop",
        values: Values::Ints { len: 4, min: 0, max: crate::image::MAX_DIMENSION as i64 },
        help: "render only the window [x, y, width, height] of the image (pixels from the top left), bit for bit as it is in the whole image's render; [] for all of it",
        set: |s, v| {
            let max = crate::image::MAX_DIMENSION as i64;
            s.film.crop = match v.ints::<4>(0, max)? {
                None => None,
                Some([_, _, w, h]) if w == 0 || h == 0 => return Err(format!("an empty window ({v})")),
                Some([x, y, w, h]) => Some(Crop { x: to_u32(x), y: to_u32(y), width: to_u32(w), height: to_u32(h) }),
            };
            Ok(())
        },
        get: |s| match s.film.crop {
            None => Value::List(Vec::new()),
            Some(c) => vec![c.x, c.y, c.width, c.height].into(),
        },
    },
    Key {
        name: "spp",
        values: int(1, MAX_SPP as i64),
        help: "antialiasing samples per pixel (the ray tracer's most, with time_limit; the rasterizer takes at most 64)",
        set: |s, v| {
            s.sampling.spp = to_u32(v.int(1, MAX_SPP as i64)?);
            Ok(())
        },
        get: |s| s.sampling.spp.into(),
    },
    Key {
        name: "sample_pattern",
        values: Values::Names(SamplePattern::NAMES),
        help: "where a pixel's samples lie",
        set: |s, v| {
            s.sampling.pattern = v.name()?;
            Ok(())
        },
        get: |s| s.sampling.pattern.name().into(),
    },
    Key {
        name: "sampler",
        values: Values::Names(SamplerKind::NAMES),
        help: "generator of the integrators' and the lens's sample values: sobol (Owen-scrambled), random, stratified",
        set: |s, v| {
            s.sampling.sampler = v.name()?;
            Ok(())
        },
        get: |s| s.sampling.sampler.name().into(),
    },
    Key {
        name: "filter",
        values: Values::Names(FilterKind::NAMES),
        help: "pixel reconstruction filter (ray tracer; filter importance sampling): box, tent, gaussian (σ = 0.5), mitchell (B = C = 1/3)",
        set: |s, v| {
            s.sampling.filter.kind = v.name()?;
            Ok(())
        },
        get: |s| s.sampling.filter.kind.name().into(),
    },
    Key {
        name: "filter_radius",
        values: Values::Float,
        help: "the filter's radius in pixels (at most 8); 0 for the filter's default: box 0.5, tent 1, gaussian 1.5, mitchell 2",
        set: |s, v| {
            let r = non_negative(v.float()?)?;
            if r > MAX_FILTER_RADIUS {
                return Err(format!("{r} is more than {MAX_FILTER_RADIUS} pixels"));
            }
            s.sampling.filter.radius = r;
            Ok(())
        },
        get: |s| s.sampling.filter.radius.into(),
    },
    Key {
        name: "time_limit",
        values: Values::Float,
        help: "ray tracer: seconds to render for (progressive passes of 1, 1, 2, 4, ... samples; stops before a pass predicted to overrun, or at spp); 0 for no limit; needs sample_pattern sobol or random",
        set: |s, v| {
            let t = non_negative(v.float()?)?;
            if !t.is_finite() {
                return Err(format!("{t} is not a number of seconds"));
            }
            s.sampling.time_limit = t;
            Ok(())
        },
        get: |s| s.sampling.time_limit.into(),
    },
    Key {
        name: "seed",
        values: int(0, i64::MAX),
        help: "seed of every random choice (sample jitter, BSP candidate planes)",
        set: |s, v| {
            let seed = v.int(0, i64::MAX)? as u64;
            s.sampling.seed = seed;
            s.bsp_mut().seed = seed;
            s.inactive.bsp.seed = seed;
            Ok(())
        },
        get: |s| s.sampling.seed.into(),
    },
    Key {
        name: "threads",
        values: int(0, 1024),
        help: "worker threads, 0 = one per core",
        set: |s, v| {
            s.threads = v.int(0, 1024)? as usize;
            Ok(())
        },
        get: |s| s.threads.into(),
    },
    Key {
        name: "camera",
        values: int(0, u32::MAX as i64),
        help: "index of the scene camera to render through",
        set: |s, v| {
            s.camera = v.int(0, u32::MAX as i64)? as usize;
            Ok(())
        },
        get: |s| s.camera.into(),
    },
    Key {
        name: "shading",
        values: Values::Names(ShadingMode::NAMES),
        help: "default shading mode (materials may override it)",
        set: |s, v| {
            s.shading.mode = v.name()?;
            Ok(())
        },
        get: |s| s.shading.mode.name().into(),
    },
    Key {
        name: "specular",
        values: Values::Names(SpecularModel::NAMES),
        help: "specular model",
        set: |s, v| {
            s.shading.specular = v.name()?;
            Ok(())
        },
        get: |s| s.shading.specular.name().into(),
    },
    Key {
        name: "texture_filter",
        values: Values::Names(TextureFilter::NAMES),
        help: "texture filtering: auto (the file's sampler, else trilinear), nearest, bilinear, mip (the notes' level), trilinear, sat (summed-area table), anisotropic",
        set: |s, v| {
            s.shading.texture_filter = v.name()?;
            Ok(())
        },
        get: |s| s.shading.texture_filter.name().into(),
    },
    Key {
        name: "perspective_correct",
        values: Values::Bool,
        help: "rasterizer: perspective-correct interpolation of texture coordinates and attributes (false shows the affine distortion of the notes)",
        set: |s, v| {
            s.raster.perspective_correct = v.bool()?;
            Ok(())
        },
        get: |s| s.raster.perspective_correct.into(),
    },
    Key {
        name: "fragment_batch",
        values: Values::Bool,
        help: "rasterizer: shade Phong fragments eight at a time in SIMD lanes (false: one at a time, to measure the batch; the image is bit-identical)",
        set: |s, v| {
            s.raster.fragment_batch = v.bool()?;
            Ok(())
        },
        get: |s| s.raster.fragment_batch.into(),
    },
    Key {
        name: "shadow_maps",
        values: Values::Bool,
        help: "rasterizer: shadows from a depth map per light (the ray tracer always traces shadow rays)",
        set: |s, v| {
            s.raster.shadows.enabled = v.bool()?;
            Ok(())
        },
        get: |s| s.raster.shadows.enabled.into(),
    },
    Key {
        name: "shadow_map_size",
        values: int(16, MAX_SHADOW_SIZE as i64),
        help: "rasterizer: texels per side of a shadow map (a point light's cube faces are half this)",
        set: |s, v| {
            s.raster.shadows.size = to_u32(v.int(16, MAX_SHADOW_SIZE as i64)?);
            Ok(())
        },
        get: |s| s.raster.shadows.size.into(),
    },
    Key {
        name: "shadow_bias",
        values: Values::Float,
        help: "rasterizer: constant shadow-map bias, in texels (≥ 0)",
        set: |s, v| {
            s.raster.shadows.bias = non_negative(v.float()?)?;
            Ok(())
        },
        get: |s| s.raster.shadows.bias.into(),
    },
    Key {
        name: "shadow_slope_bias",
        values: Values::Float,
        help: "rasterizer: shadow-map bias in texels per unit of the surface's slope to the light and texel of filter reach (≥ 0)",
        set: |s, v| {
            s.raster.shadows.slope_bias = non_negative(v.float()?)?;
            Ok(())
        },
        get: |s| s.raster.shadows.slope_bias.into(),
    },
    Key {
        name: "shadow_pcf",
        values: int(0, MAX_PCF as i64),
        help: "rasterizer: percentage-closer filtering, 0 for one nearest-texel comparison, n for (2n − 1)² bilinear taps",
        set: |s, v| {
            s.raster.shadows.pcf = to_u32(v.int(0, MAX_PCF as i64)?);
            Ok(())
        },
        get: |s| s.raster.shadows.pcf.into(),
    },
    Key {
        name: "cull_backfaces",
        values: Values::Bool,
        help: "rasterizer: drop triangles facing away",
        set: |s, v| {
            s.raster.cull_backfaces = v.bool()?;
            Ok(())
        },
        get: |s| s.raster.cull_backfaces.into(),
    },
    Key {
        name: "depth_format",
        values: Values::Names(DepthFormat::NAMES),
        help: "rasterizer: z-buffer storage",
        set: |s, v| {
            s.raster.depth.format = v.name()?;
            Ok(())
        },
        get: |s| s.raster.depth.format.name().into(),
    },
    Key {
        name: "depth_bias_factor",
        values: Values::Float,
        help: "rasterizer: polygon offset, × the triangle's max depth slope",
        set: |s, v| {
            s.raster.depth.bias_factor = v.float()?;
            Ok(())
        },
        get: |s| s.raster.depth.bias_factor.into(),
    },
    Key {
        name: "depth_bias_units",
        values: Values::Float,
        help: "rasterizer: polygon offset, × the smallest depth step",
        set: |s, v| {
            s.raster.depth.bias_units = v.float()?;
            Ok(())
        },
        get: |s| s.raster.depth.bias_units.into(),
    },
    Key {
        name: "reversed_z",
        values: Values::Bool,
        help: "rasterizer: store 1 − z_w, computed directly from 1/w (float32 only)",
        set: |s, v| {
            s.raster.depth.reversed_z = v.bool()?;
            Ok(())
        },
        get: |s| s.raster.depth.reversed_z.into(),
    },
    Key {
        name: "visibility",
        values: Values::Names(VisibilityKind::NAMES),
        help: "rasterizer: hidden-surface method",
        set: |s, v| {
            s.set_visibility(v.name()?);
            Ok(())
        },
        get: |s| s.raster.visibility.kind().name().into(),
    },
    Key {
        name: "painter_key",
        values: Values::Names(PainterKey::NAMES),
        help: "painter's algorithm: sort key (eye depth of a triangle)",
        set: |s, v| {
            s.painter_mut().key = v.name()?;
            Ok(())
        },
        get: |s| s.painter().key.name().into(),
    },
    Key {
        name: "painter_check",
        values: Values::Bool,
        help: "painter's algorithm: detect cyclic overlap and interpenetration, report in the log",
        set: |s, v| {
            s.painter_mut().check = v.bool()?;
            Ok(())
        },
        get: |s| s.painter().check.into(),
    },
    Key {
        name: "bsp_partition",
        values: Values::Names(PartitionChoice::NAMES),
        help: "BSP tree: how partition planes are chosen",
        set: |s, v| {
            s.bsp_mut().choice = v.name()?;
            Ok(())
        },
        get: |s| s.bsp().choice.name().into(),
    },
    Key {
        name: "bsp_candidates",
        values: int(0, MAX_CANDIDATES as i64),
        help: "BSP tree: random candidate planes per node (least-crossing; 0 counts as 1)",
        set: |s, v| {
            s.bsp_mut().candidates = to_u32(v.int(0, MAX_CANDIDATES as i64)?);
            Ok(())
        },
        get: |s| s.bsp().candidates.into(),
    },
    Key {
        name: "bsp_max_growth",
        values: int(1, MAX_GROWTH as i64),
        help: "BSP tree: most fragments per triangle (splitting past it is an error naming this key)",
        set: |s, v| {
            s.raster.bsp_max_growth = to_u32(v.int(1, MAX_GROWTH as i64)?);
            Ok(())
        },
        get: |s| s.raster.bsp_max_growth.into(),
    },
    Key {
        name: "exposure",
        values: Values::Float,
        help: "stops: colour × 2^exposure before tone mapping",
        set: |s, v| {
            s.output.exposure = v.float()?;
            Ok(())
        },
        get: |s| s.output.exposure.into(),
    },
    Key {
        name: "tonemap",
        values: Values::Names(ToneMap::NAMES),
        help: "display transform for 8-bit outputs",
        set: |s, v| {
            s.output.tonemap = v.name()?;
            Ok(())
        },
        get: |s| s.output.tonemap.name().into(),
    },
    Key {
        name: "aovs",
        values: Values::List(Aov::NAMES),
        help: "extra outputs",
        set: |s, v| {
            let Value::List(items) = v else { return Err(v.expected("a list of AOV names")) };
            s.film.aovs = items.iter().map(|i| i.name()).collect::<std::result::Result<_, _>>()?;
            Ok(())
        },
        get: |s| Value::List(s.film.aovs.iter().map(|a| a.name().into()).collect()),
    },
    Key {
        name: "accel",
        values: Values::Names(AccelKind::NAMES),
        help: "ray tracer: acceleration structure",
        set: |s, v| {
            s.trace.accel = v.name()?;
            Ok(())
        },
        get: |s| s.trace.accel.name().into(),
    },
    Key {
        name: "max_depth",
        values: int(0, MAX_DEPTH as i64),
        help: "ray tracer: most reflection/refraction bounces",
        set: |s, v| {
            s.trace.max_depth = to_u32(v.int(0, MAX_DEPTH as i64)?);
            Ok(())
        },
        get: |s| s.trace.max_depth.into(),
    },
    Key {
        name: "fresnel",
        values: Values::Bool,
        help: "ray tracer: Fresnel-weight reflection and refraction of transparent materials",
        set: |s, v| {
            s.trace.fresnel = v.bool()?;
            Ok(())
        },
        get: |s| s.trace.fresnel.into(),
    },
    Key {
        name: "bounding_volume",
        values: Values::Names(BoundingVolumeKind::NAMES),
        help: "ray tracer: per-object volume tested first",
        set: |s, v| {
            s.trace.bounding_volume = v.name()?;
            Ok(())
        },
        get: |s| s.trace.bounding_volume.name().into(),
    },
];
/// The key named `name`.
///
/// # Errors
/// An unknown key, with the nearest valid one when it looks like a typo.
pub fn key(name: &str) -> Result<&'static Key> {
    KEYS.iter().find(|k| k.name == name).ok_or_else(|| {
        let hint = did_you_mean(name, KEYS.iter().map(|k| k.name));
        let hint = if hint.is_empty() {
            format!(" (valid settings: {})", KEYS.iter().map(|k| k.name).collect::<Vec<_>>().join(", "))
        } else {
            hint
        };
        Error::invalid(name, format!("unknown setting '{name}'{hint}"))
    })
}
