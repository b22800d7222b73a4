//! The scene file's TOML schema: one serde struct per table kind, exactly as the user writes
//! it (`docs/scene-format.md` documents every field).
//!
//! Every struct denies unknown fields, so a typo is an error naming the field and its line.
//! Array entries (`[[camera]]`, `[[object]]`, ...) are wrapped in [`At`] so semantic
//! errors found later can name the line where the entry starts. `At` takes its span from
//! toml's span-reporting deserializer when the scene comes from text, and has none when it
//! comes from any other serde source (a table built in code, a Python dict): the same
//! schema and builders validate both, and errors then name the field without a line. Tables that may be written
//! with dotted keys (`render.width = 64`, `intrinsics.fx = 500`) are *not* spanned: toml only
//! records spans for header and inline tables.
//!
//! Light and shape parameters are flat optional fields checked per `type` / `shape` by the
//! builders rather than a serde internally-tagged enum: serde buffers an internally-tagged
//! enum's table before choosing the variant, and toml then loses every span inside it, so
//! an error would point at the first `[[light]]` instead of the offending line.

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::Deserialize;
use std::ops::Range;

/// A table of the file and, when it was read from text, where it is (byte offsets).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct At<T> {
    span: Option<Range<usize>>,
    value: T,
}

impl<T> At<T> {
    /// The byte range of the table in the text (empty when it did not come from text: the
    /// builders' errors then have no line).
    pub fn span(&self) -> Range<usize> {
        self.span.clone().unwrap_or(0..0)
    }

    /// The table.
    pub fn get_ref(&self) -> &T {
        &self.value
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for At<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde_spanned::__unstable::{END_FIELD, NAME, START_FIELD, VALUE_FIELD};
        struct V<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = At<T>;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a table")
            }
            fn visit_map<A: de::MapAccess<'de>>(self, mut map: A) -> Result<At<T>, A::Error> {
                let Some(first) = map.next_key::<String>()? else {
                    let empty =
                        de::value::MapDeserializer::<std::iter::Empty<((), ())>, A::Error>::new(std::iter::empty());
                    return T::deserialize(empty).map(|value| At { span: None, value });
                };
                if first != START_FIELD {
                    // A plain table (no spans): `first` is its first key.
                    let rest = Prepend { first: Some(first), map };
                    return T::deserialize(de::value::MapAccessDeserializer::new(rest))
                        .map(|value| At { span: None, value });
                }
                // toml's spanned form: start, end, value.
                let start: usize = map.next_value()?;
                let end = match map.next_key::<String>()? {
                    Some(k) if k == END_FIELD => map.next_value::<usize>()?,
                    _ => return Err(de::Error::custom("malformed span")),
                };
                match map.next_key::<String>()? {
                    Some(k) if k == VALUE_FIELD => Ok(At { span: Some(start..end), value: map.next_value()? }),
                    _ => Err(de::Error::custom("malformed span")),
                }
            }
        }
        d.deserialize_struct(NAME, &[START_FIELD, END_FIELD, VALUE_FIELD], V(std::marker::PhantomData))
    }
}

/// A map with its first key already read.
struct Prepend<A> {
    first: Option<String>,
    map: A,
}

impl<'de, A: de::MapAccess<'de>> de::MapAccess<'de> for Prepend<A> {
    type Error = A::Error;
    fn next_key_seed<K: de::DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, A::Error> {
        match self.first.take() {
            Some(k) => seed.deserialize(de::IntoDeserializer::<A::Error>::into_deserializer(k)).map(Some),
            None => self.map.next_key_seed(seed),
        }
    }
    fn next_value_seed<V: de::DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, A::Error> {
        self.map.next_value_seed(seed)
    }
}

/// Three numbers, `[x, y, z]` (integers allowed).
pub(super) type V3 = [f32; 3];

/// A 4×4 matrix written as four rows.
pub(super) type Rows4 = [[f32; 4]; 4];

/// A colour or scale: `[r, g, b]` or one number used for all three.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Triple(pub V3);

impl<'de> Deserialize<'de> for Triple {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Triple;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a number or an array of 3 numbers")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Triple, E> {
                Ok(Triple([v as f32; 3]))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Triple, E> {
                Ok(Triple([v as f32; 3]))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Triple, E> {
                Ok(Triple([v as f32; 3]))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Triple, A::Error> {
                let mut out = [0.0; 3];
                for (i, slot) in out.iter_mut().enumerate() {
                    *slot = seq.next_element::<f32>()?.ok_or_else(|| de::Error::invalid_length(i, &self))?;
                }
                if seq.next_element::<de::IgnoredAny>()?.is_some() {
                    return Err(de::Error::invalid_length(4, &self));
                }
                Ok(Triple(out))
            }
        }
        d.deserialize_any(V)
    }
}

/// The whole file.
#[derive(Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(super) struct SceneDoc {
    /// Linear RGB where nothing is hit.
    pub background: Option<Triple>,
    /// `[render]`: each key goes through `RenderSettings::set`.
    pub render: toml::Table,
    /// `[[camera]]`.
    pub camera: Vec<At<CameraDef>>,
    /// `[[material]]`.
    pub material: Vec<At<MaterialDef>>,
    /// `[[light]]`.
    pub light: Vec<At<LightDef>>,
    /// `[[object]]`.
    pub object: Vec<At<ObjectDef>>,
    /// `[environment]`.
    pub environment: Option<At<EnvironmentDef>>,
}

/// `[environment]`: an equirectangular `map` or six cube `faces`.
#[derive(Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(super) struct EnvironmentDef {
    pub map: Option<TextureDef>,
    pub faces: Option<Vec<TextureDef>>,
    pub intensity: Option<f32>,
    pub rotation: Option<f32>,
}

/// `projection = ...`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum ProjectionKind {
    /// Symmetric, `fov_deg`.
    Perspective,
    /// Off-centre, `left right bottom top`.
    Frustum,
    /// Parallel, `half_height`.
    Orthographic,
    /// Latitude–longitude, 360° × 180°.
    Spherical,
    /// A cylindrical panorama, `hfov_deg`.
    Cylindrical,
}

/// `pose_convention = ...`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum PoseConventionDef {
    /// x right, y down, z forward.
    OpenCv,
    /// x right, y up, looking down −z.
    OpenGl,
}

/// `intrinsics = { fx, fy, cx, cy, width, height }`.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct IntrinsicsDef {
    pub fx: f32,
    pub fy: f32,
    pub cx: f32,
    pub cy: f32,
    pub width: u32,
    pub height: u32,
}

/// `[[camera]]`.
#[derive(Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(super) struct CameraDef {
    pub name: Option<String>,
    pub eye: Option<V3>,
    pub look_at: Option<V3>,
    pub up: Option<V3>,
    pub pose: Option<Rows4>,
    pub pose_convention: Option<PoseConventionDef>,
    pub projection: Option<ProjectionKind>,
    pub fov_deg: Option<f32>,
    pub hfov_deg: Option<f32>,
    pub left: Option<f32>,
    pub right: Option<f32>,
    pub bottom: Option<f32>,
    pub top: Option<f32>,
    pub half_height: Option<f32>,
    pub intrinsics: Option<IntrinsicsDef>,
    pub near: Option<f32>,
    pub far: Option<f32>,
    pub aperture_radius: Option<f32>,
    pub f_number: Option<f32>,
    pub focal_length: Option<f32>,
    pub focal_distance: Option<f32>,
    pub shutter_open: Option<f32>,
    pub shutter_close: Option<f32>,
    pub motion: Option<Vec<CameraKeyDef>>,
}

/// A key of a camera's `motion`: its pose at `time`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CameraKeyDef {
    pub time: f32,
    pub eye: V3,
    pub look_at: V3,
    #[serde(default)]
    pub up: Option<V3>,
}

/// A key of an object's `motion`: its transform (relative to its parent) at `time`.
#[derive(Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(super) struct ObjectKeyDef {
    pub time: Option<f32>,
    pub translate: Option<V3>,
    pub rotate: Option<[f32; 4]>,
    pub rotate_euler_deg: Option<V3>,
    pub scale: Option<Triple>,
    pub matrix: Option<Rows4>,
}

/// `texture_wrap = ...`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum WrapDef {
    Repeat,
    Clamp,
    Mirror,
}

/// A texture of a material: a file, or a procedural pattern
/// (`{ pattern = "checker", size = 256, cells = 8, colors = [[0.9, 0.9, 0.9], [0.1, 0.1, 0.1]] }`).
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum TextureDef {
    File(String),
    Procedural(ProceduralDef),
}

/// A procedural texture.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ProceduralDef {
    pub pattern: crate::texture::Pattern,
    pub size: Option<u32>,
    pub cells: Option<u32>,
    pub colors: Option<[Triple; 2]>,
}

/// `[[material]]`.
#[derive(Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(super) struct MaterialDef {
    pub name: Option<String>,
    pub ambient: Option<Triple>,
    pub diffuse: Option<Triple>,
    pub specular: Option<Triple>,
    pub shininess: Option<f32>,
    pub emission: Option<Triple>,
    pub reflectivity: Option<f32>,
    pub transparency: Option<f32>,
    pub ior: Option<f32>,
    pub glossiness: Option<f32>,
    pub shading: Option<crate::shading::ShadingMode>,
    pub double_sided: Option<bool>,
    pub depth_bias_factor: Option<f32>,
    pub depth_bias_units: Option<f32>,
    pub diffuse_texture: Option<TextureDef>,
    pub specular_texture: Option<TextureDef>,
    pub normal_texture: Option<TextureDef>,
    pub bump_texture: Option<TextureDef>,
    pub displacement_texture: Option<TextureDef>,
    pub displacement_scale: Option<f32>,
    pub displacement_midlevel: Option<f32>,
    pub displacement_levels: Option<u32>,
    pub displacement_max_edge: Option<f32>,
    pub emission_texture: Option<TextureDef>,
    pub alpha_mode: Option<crate::scene::AlphaMode>,
    pub opacity: Option<f32>,
    pub alpha_cutoff: Option<f32>,
    pub opacity_texture: Option<TextureDef>,
    pub texture_wrap: Option<WrapDef>,
    pub texture_scale: Option<[f32; 2]>,
    pub texture_offset: Option<[f32; 2]>,
    pub texture_rotation: Option<f32>,
    pub texture_filter: Option<crate::texture::TextureFilter>,
    pub mapping: Option<crate::texture::MappingKind>,
    pub mapping_axis: Option<crate::texture::Axis>,
    pub mapping_size: Option<[f32; 2]>,
}

/// `type = ...` of a light.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum LightKind {
    Ambient,
    Directional,
    Point,
    Spot,
    Area,
}

/// `[[light]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LightDef {
    #[serde(rename = "type")]
    pub kind: LightKind,
    #[serde(default)]
    pub color: Option<Triple>,
    #[serde(default)]
    pub intensity: Option<f32>,
    #[serde(default)]
    pub direction: Option<V3>,
    #[serde(default)]
    pub position: Option<V3>,
    #[serde(default)]
    pub attenuation: Option<V3>,
    #[serde(default)]
    pub range: Option<f32>,
    #[serde(default)]
    pub inner_angle_deg: Option<f32>,
    #[serde(default)]
    pub outer_angle_deg: Option<f32>,
    #[serde(default)]
    pub object: Option<String>,
}

/// `shape = ...`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum ShapeKind {
    Sphere,
    Plane,
    #[serde(rename = "box")]
    Cuboid,
    Disk,
    Quad,
}

/// `[[object]]` and its `children`.
#[derive(Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(super) struct ObjectDef {
    pub name: Option<String>,
    pub material: Option<String>,
    // Transform.
    pub translate: Option<V3>,
    pub rotate: Option<[f32; 4]>,
    pub rotate_euler_deg: Option<V3>,
    pub scale: Option<Triple>,
    pub matrix: Option<Rows4>,
    pub motion: Option<Vec<ObjectKeyDef>>,
    // Geometry: exactly one of these three.
    pub shape: Option<ShapeKind>,
    pub mesh: Option<String>,
    pub children: Option<Vec<At<ObjectDef>>>,
    // Shape parameters.
    pub center: Option<V3>,
    pub radius: Option<f32>,
    pub point: Option<V3>,
    pub normal: Option<V3>,
    pub size: Option<f32>,
    pub min: Option<V3>,
    pub max: Option<V3>,
    pub corner: Option<V3>,
    pub edge_u: Option<V3>,
    pub edge_v: Option<V3>,
}
