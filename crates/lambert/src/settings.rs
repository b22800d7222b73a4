//! Render settings: the per-concern settings of every algorithm, composed in one place
//! above the renderers, and ONE table of flat keys through which users set them.
//!
//! Each concern's settings live with its algorithm ([`FilmSettings`] with the film,
//! [`SamplingSettings`] with the sampling module, [`ShadingSettings`] with shading,
//! [`RasterSettings`] with the rasterizer, [`TraceSettings`] with the ray tracer,
//! [`OutputSettings`] with the image writers); [`RenderSettings`] composes them.
//!
//! Users name settings by flat keys (`width`, `spp`, `visibility`, `painter_key`, ...): the
//! scene file's `[render]` table, the CLI's `--set key=value` and dedicated flags, and (later)
//! Python keyword arguments all go through [`RenderSettings::set`], which looks the key up in
//! [`KEYS`]. That table is the one place where a key, its valid values, its default and its
//! meaning are written; unknown keys get a "did you mean".
//!
//! `set` checks each value's type and range; [`RenderSettings::validate`] checks what only
//! the whole can tell (the pixel count, `reversed_z` with `depth_format`).

use crate::film::{Aov, FilmSettings};
use crate::image::tonemap::ToneMap;
use crate::image::OutputSettings;
use crate::names::{did_you_mean, named_enum, UnknownName};
use crate::raster::visibility::bsp::{PartitionChoice, MAX_CANDIDATES};
use crate::raster::visibility::painter::PainterKey;
use crate::raster::visibility::{BspSettings, PainterSettings, Visibility, VisibilityKind};
use crate::raster::zbuffer::DepthFormat;
use crate::raster::RasterSettings;
use crate::sampling::{SamplePattern, SamplingSettings, MAX_SPP};
use crate::shading::{ShadingMode, ShadingSettings, SpecularModel};
use crate::trace::accel::AccelKind;
use crate::trace::bounds::BoundingVolumeKind;
use crate::trace::{TraceSettings, MAX_DEPTH};
use crate::{Error, Result};

named_enum! {
    /// Which renderer draws the image (setting `renderer`).
    #[derive(Default)]
    pub enum Renderer: "renderer" {
        /// The z-buffer rasterizer (with the painter's algorithm and BSP trees as options).
        #[default]
        Raster = "raster",
        /// The Whitted ray tracer.
        Raytrace = "raytrace",
    }
}

/// Every setting of a render, composed per concern. Set fields directly, or by key with
/// [`RenderSettings::set`] (the keys are listed in [`KEYS`] and `docs/scene-format.md`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderSettings {
    /// Which pipeline renders.
    pub renderer: Renderer,
    /// Index of the scene camera.
    pub camera: usize,
    /// Worker threads (0 = one per core).
    pub threads: usize,
    /// Image size and extra outputs.
    pub film: FilmSettings,
    /// Samples per pixel, their pattern, the seed.
    pub sampling: SamplingSettings,
    /// Default shading mode and specular model.
    pub shading: ShadingSettings,
    /// The rasterizer's settings (culling, z-buffer, visibility method).
    pub raster: RasterSettings,
    /// The ray tracer's settings.
    pub trace: TraceSettings,
    /// Exposure and tone map of 8-bit outputs.
    pub output: OutputSettings,
    /// The settings of the visibility methods not in use, kept so that `painter_key` (or
    /// `bsp_partition`, ...) may be set before or after `visibility`, in any order, and
    /// survive a switch to another method and back. The method in use carries its own
    /// settings in [`RasterSettings::visibility`].
    pub inactive: InactiveMethods,
}

/// The settings of the hidden-surface methods that are not in use.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InactiveMethods {
    /// The painter's algorithm's, used when `visibility` becomes `"painter"`.
    pub painter: PainterSettings,
    /// The BSP tree's, used when `visibility` becomes `"bsp"`.
    pub bsp: BspSettings,
}

/// A setting's value as users write it: TOML's scalar types and lists.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// `true` / `false`.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// A floating-point number.
    Float(f64),
    /// A string (the names of choices).
    Str(String),
    /// A list (of AOV names).
    List(Vec<Value>),
}

impl Value {
    /// A value from its text as written after `key=` on the command line: a TOML literal
    /// (`4`, `true`, `"phong"`, `["depth"]`, `-1.5`) or, if it does not parse as one, the text
    /// itself as a string (`phong`).
    pub fn parse(text: &str) -> Value {
        let text = text.trim();
        toml::from_str::<toml::Table>(&format!("v = {text}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .and_then(|v| Value::from_toml(&v).ok())
            .unwrap_or_else(|| Value::Str(text.to_string()))
    }

    /// A value from TOML (tables and dates are not setting values).
    pub(crate) fn from_toml(v: &toml::Value) -> std::result::Result<Value, String> {
        Ok(match v {
            toml::Value::Boolean(b) => Value::Bool(*b),
            toml::Value::Integer(i) => Value::Int(*i),
            toml::Value::Float(f) => Value::Float(*f),
            toml::Value::String(s) => Value::Str(s.clone()),
            toml::Value::Array(a) => {
                Value::List(a.iter().map(Value::from_toml).collect::<std::result::Result<_, _>>()?)
            }
            toml::Value::Table(_) => return Err("a table is not a setting value".into()),
            toml::Value::Datetime(_) => return Err("a date is not a setting value".into()),
        })
    }

    fn type_name(&self) -> &'static str {
        match self {
            Value::Bool(_) => "a boolean",
            Value::Int(_) => "an integer",
            Value::Float(_) => "a number",
            Value::Str(_) => "a string",
            Value::List(_) => "a list",
        }
    }

    fn expected(&self, what: &str) -> String {
        format!("expected {what}, found {} ({self})", self.type_name())
    }

    fn bool(&self) -> std::result::Result<bool, String> {
        match self {
            Value::Bool(b) => Ok(*b),
            _ => Err(self.expected("true or false")),
        }
    }

    fn int(&self, min: i64, max: i64) -> std::result::Result<i64, String> {
        match self {
            Value::Int(i) if (min..=max).contains(i) => Ok(*i),
            Value::Int(i) => Err(format!("{i} is not in {min}..={max}")),
            _ => Err(self.expected("an integer")),
        }
    }

    fn float(&self) -> std::result::Result<f32, String> {
        let v = match self {
            Value::Float(f) => *f as f32,
            Value::Int(i) => *i as f32,
            _ => return Err(self.expected("a number")),
        };
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("{v} is not finite"))
        }
    }

    fn str(&self) -> std::result::Result<&str, String> {
        match self {
            Value::Str(s) => Ok(s),
            _ => Err(self.expected("a string")),
        }
    }

    fn name<T: std::str::FromStr<Err = UnknownName>>(&self) -> std::result::Result<T, String> {
        self.str()?.parse().map_err(|e: UnknownName| e.to_string())
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Bool(b) => write!(f, "{b}"),
            Value::Int(i) => write!(f, "{i}"),
            Value::Float(x) => write!(f, "{x:?}"),
            Value::Str(s) => write!(f, "\"{s}\""),
            Value::List(l) => {
                let items: Vec<String> = l.iter().map(|v| v.to_string()).collect();
                write!(f, "[{}]", items.join(", "))
            }
        }
    }
}

macro_rules! value_from {
    ($($t:ty => $variant:ident as $as:ty),* $(,)?) => {
        $(impl From<$t> for Value {
            fn from(v: $t) -> Self {
                Value::$variant(v as $as)
            }
        })*
    };
}
value_from!(bool => Bool as bool, i32 => Int as i64, i64 => Int as i64, u32 => Int as i64, f32 => Float as f64, f64 => Float as f64);

impl From<usize> for Value {
    fn from(v: usize) -> Self {
        Value::Int(i64::try_from(v).unwrap_or(i64::MAX))
    }
}

impl From<u64> for Value {
    fn from(v: u64) -> Self {
        Value::Int(i64::try_from(v).unwrap_or(i64::MAX))
    }
}

impl From<&str> for Value {
    fn from(v: &str) -> Self {
        Value::Str(v.to_string())
    }
}

impl From<String> for Value {
    fn from(v: String) -> Self {
        Value::Str(v)
    }
}

impl<T: Into<Value>> From<Vec<T>> for Value {
    fn from(v: Vec<T>) -> Self {
        Value::List(v.into_iter().map(Into::into).collect())
    }
}

/// What values a key takes (for help texts and the docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Values {
    /// One of these names.
    Names(&'static [&'static str]),
    /// A list of these names.
    List(&'static [&'static str]),
    /// An integer in `min..=max`.
    Int {
        /// The smallest value.
        min: i64,
        /// The largest value.
        max: i64,
    },
    /// A finite number.
    Float,
    /// `true` or `false`.
    Bool,
}

impl std::fmt::Display for Values {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let quoted = |names: &[&str]| names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(" | ");
        match self {
            Values::Names(n) => f.write_str(&quoted(n)),
            Values::List(n) => write!(f, "list of {}", quoted(n)),
            Values::Int { min, max } => write!(f, "integer {min}..={max}"),
            Values::Float => f.write_str("number"),
            Values::Bool => f.write_str("true | false"),
        }
    }
}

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
    set: Setter,
    get: Getter,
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
        name: "spp",
        values: int(1, MAX_SPP as i64),
        help: "antialiasing samples per pixel",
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

impl RenderSettings {
    /// Sets the setting `key` to `value` (the one path of the scene file, `--set`, the CLI's
    /// flags and the Python keyword arguments).
    ///
    /// ```
    /// let mut s = lambert::RenderSettings::default();
    /// s.set("width", 320).unwrap();
    /// s.set("visibility", "painter").unwrap();
    /// s.set("aovs", vec!["depth", "object_id"]).unwrap();
    /// assert_eq!(s.film.width, 320);
    /// assert!(s.set("widht", 320).unwrap_err().to_string().contains("did you mean 'width'"));
    /// ```
    ///
    /// # Errors
    /// An unknown key, a value of the wrong type, a name that is not one of the key's
    /// choices, or a number out of the key's range; the error names the key.
    pub fn set(&mut self, key: &str, value: impl Into<Value>) -> Result<()> {
        let k = self::key(key)?;
        (k.set)(self, &value.into()).map_err(|reason| Error::invalid(key, reason))
    }

    /// [`RenderSettings::set`] from `key=value` text as the command line's `--set` writes it
    /// (the value parsed by [`Value::parse`]).
    ///
    /// # Errors
    /// No `=`, an empty key, or as [`RenderSettings::set`].
    pub fn set_assignment(&mut self, assignment: &str) -> Result<()> {
        let (key, value) = assignment
            .split_once('=')
            .ok_or_else(|| Error::invalid("--set", format!("'{assignment}' is not key=value")))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(Error::invalid("--set", format!("'{assignment}' has an empty key")));
        }
        self.set(key, Value::parse(value))
    }

    /// `self` with `key` set to `value` (for building settings in one expression).
    ///
    /// # Errors
    /// As [`RenderSettings::set`].
    pub fn with(mut self, key: &str, value: impl Into<Value>) -> Result<Self> {
        self.set(key, value)?;
        Ok(self)
    }

    /// The current value of the setting `key`.
    ///
    /// # Errors
    /// An unknown key.
    pub fn get(&self, key: &str) -> Result<Value> {
        Ok((self::key(key)?.get)(self))
    }

    /// Checks what no single key can: the pixel count and `reversed_z` with `depth_format`
    /// (and, for settings whose fields were written directly, every range).
    ///
    /// # Errors
    /// Names the setting.
    pub fn validate(&self) -> Result<()> {
        crate::image::check_size(self.film.width, self.film.height)?;
        if self.raster.depth.reversed_z && self.raster.depth.format != DepthFormat::Float32 {
            return Err(Error::invalid("reversed_z", "needs depth_format = \"float32\" (fixed point gains nothing)"));
        }
        // Fields written directly skip `set`'s checks: run every key's value through it again.
        for k in KEYS {
            (k.set)(&mut self.clone(), &(k.get)(self)).map_err(|reason| Error::invalid(k.name, reason))?;
        }
        Ok(())
    }

    fn set_visibility(&mut self, kind: VisibilityKind) {
        match self.raster.visibility {
            Visibility::Painter(p) => self.inactive.painter = p,
            Visibility::Bsp(b) => self.inactive.bsp = b,
            Visibility::ZBuffer => {}
        }
        self.raster.visibility = match kind {
            VisibilityKind::ZBuffer => Visibility::ZBuffer,
            VisibilityKind::Painter => Visibility::Painter(self.inactive.painter),
            VisibilityKind::Bsp => Visibility::Bsp(self.inactive.bsp),
        };
    }

    fn painter(&self) -> PainterSettings {
        match self.raster.visibility {
            Visibility::Painter(p) => p,
            _ => self.inactive.painter,
        }
    }

    fn painter_mut(&mut self) -> &mut PainterSettings {
        match &mut self.raster.visibility {
            Visibility::Painter(p) => p,
            _ => &mut self.inactive.painter,
        }
    }

    fn bsp(&self) -> BspSettings {
        match self.raster.visibility {
            Visibility::Bsp(b) => b,
            _ => self.inactive.bsp,
        }
    }

    fn bsp_mut(&mut self) -> &mut BspSettings {
        match &mut self.raster.visibility {
            Visibility::Bsp(b) => b,
            _ => &mut self.inactive.bsp,
        }
    }

    /// A copy with another renderer (tests and comparisons).
    pub fn with_renderer(&self, renderer: Renderer) -> Self {
        Self { renderer, ..self.clone() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn assignments_parse_toml_or_fall_back_to_strings() {
        let mut s = RenderSettings::default();
        for a in
            ["width=64", "shading=gouraud", "cull_backfaces=true", "aovs=[\"depth\", \"object_id\"]", "exposure = -1.5"]
        {
            s.set_assignment(a).unwrap();
        }
        assert_eq!(s.film.width, 64);
        assert_eq!(s.shading.mode, ShadingMode::Gouraud);
        assert!(s.raster.cull_backfaces);
        assert_eq!(s.film.aovs, vec![Aov::Depth, Aov::ObjectId]);
        assert_eq!(s.output.exposure, -1.5);
        s.validate().unwrap();
    }

    #[test]
    fn unknown_keys_and_bad_values_name_the_key() {
        let mut s = RenderSettings::default();
        let e = s.set_assignment("widht=64").unwrap_err().to_string();
        assert!(e.contains("widht") && e.contains("did you mean 'width'"), "{e}");
        let e = s.set_assignment("shading=toon").unwrap_err().to_string();
        assert!(e.contains("toon") && e.contains("flat, gouraud, phong"), "{e}");
        let e = s.set_assignment("width=0").unwrap_err().to_string();
        assert!(e.contains("width") && e.contains("1..=32768"), "{e}");
        let e = s.set("spp", "many").unwrap_err().to_string();
        assert!(e.contains("spp") && e.contains("expected an integer"), "{e}");
        assert!(s.set_assignment("novalue").is_err());
        let e = s.set("xyzzy_plugh", 1).unwrap_err().to_string();
        assert!(e.contains("valid settings: renderer, width"), "{e}");
        assert_eq!(s, RenderSettings::default(), "failed sets change nothing");
    }

    #[test]
    fn every_key_round_trips_its_default() {
        for k in KEYS {
            let mut s = RenderSettings::default();
            s.set(k.name, k.default_value()).unwrap_or_else(|e| panic!("{}: {e}", k.name));
            assert_eq!(s, RenderSettings::default(), "{}", k.name);
            assert_eq!(s.get(k.name).unwrap(), k.default_value());
        }
        let names: std::collections::HashSet<_> = KEYS.iter().map(|k| k.name).collect();
        assert_eq!(names.len(), KEYS.len(), "no key twice");
    }

    #[test]
    fn method_settings_survive_any_order() {
        let a =
            RenderSettings::default().with("painter_key", "max").and_then(|s| s.with("visibility", "painter")).unwrap();
        let b =
            RenderSettings::default().with("visibility", "painter").and_then(|s| s.with("painter_key", "max")).unwrap();
        assert_eq!(a.raster.visibility, b.raster.visibility);
        assert_eq!(a.raster.visibility, Visibility::Painter(PainterSettings { key: PainterKey::Max, check: true }));
        // Switching away and back keeps them.
        let c = a.with("visibility", "bsp").and_then(|s| s.with("visibility", "painter")).unwrap();
        assert_eq!(c.raster.visibility, b.raster.visibility);
        let d = RenderSettings::default().with("seed", 7).and_then(|s| s.with("visibility", "bsp")).unwrap();
        assert!(matches!(d.raster.visibility, Visibility::Bsp(BspSettings { seed: 7, .. })));
    }

    #[test]
    fn validate_checks_combinations_and_direct_fields() {
        let mut s = RenderSettings::default();
        s.raster.depth.reversed_z = true;
        s.raster.depth.format = DepthFormat::Fixed24;
        assert!(s.validate().unwrap_err().to_string().contains("reversed_z"));
        let mut s = RenderSettings::default();
        s.sampling.spp = 1000;
        assert!(s.validate().unwrap_err().to_string().contains("spp"));
        let mut s = RenderSettings::default();
        s.output.exposure = f32::NAN;
        assert!(s.validate().unwrap_err().to_string().contains("exposure"));
    }
}
