//! The scene file's TOML schema: one serde struct per table kind, exactly as the user writes
//! it (`docs/scene-format.md` documents every field).
//!
//! Every struct denies unknown fields, so a typo is an error naming the field and its line.
//! Array entries (`[[camera]]`, `[[object]]`, ...) are wrapped in [`Spanned`] so semantic
//! errors found later can name the line where the entry starts. Tables that may be written
//! with dotted keys (`render.width = 64`, `intrinsics.fx = 500`) are *not* spanned: toml only
//! records spans for header and inline tables.
//!
//! Light and shape parameters are flat optional fields checked per `type` / `shape` by the
//! builders rather than a serde internally-tagged enum: serde buffers an internally-tagged
//! enum's table before choosing the variant, and toml then loses every span inside it, so
//! an error would point at the first `[[light]]` instead of the offending line.

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::Deserialize;
use toml::Spanned;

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
    /// `[render]`, passed through to `RenderSettings::from_table`.
    pub render: toml::Table,
    /// `[[camera]]`.
    pub camera: Vec<Spanned<CameraDef>>,
    /// `[[material]]`.
    pub material: Vec<Spanned<MaterialDef>>,
    /// `[[light]]`.
    pub light: Vec<Spanned<LightDef>>,
    /// `[[object]]`.
    pub object: Vec<Spanned<ObjectDef>>,
}

/// Checks the `[render]` table's keys and types early, with spans (ranges are checked after
/// the command line's overrides).
#[derive(Debug, Deserialize)]
pub(super) struct RenderCheck {
    #[serde(default)]
    #[allow(dead_code, reason = "deserialized only to report errors with their line")]
    pub render: Option<crate::RenderSettings>,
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
    pub left: Option<f32>,
    pub right: Option<f32>,
    pub bottom: Option<f32>,
    pub top: Option<f32>,
    pub half_height: Option<f32>,
    pub intrinsics: Option<IntrinsicsDef>,
    pub near: Option<f32>,
    pub far: Option<f32>,
}

/// `texture_wrap = ...`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum WrapDef {
    Repeat,
    Clamp,
    Mirror,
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
    pub diffuse_texture: Option<String>,
    pub specular_texture: Option<String>,
    pub normal_texture: Option<String>,
    pub bump_texture: Option<String>,
    pub emission_texture: Option<String>,
    pub texture_wrap: Option<WrapDef>,
}

/// `type = ...` of a light.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum LightKind {
    Ambient,
    Directional,
    Point,
    Spot,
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
    // Geometry: exactly one of these three.
    pub shape: Option<ShapeKind>,
    pub mesh: Option<String>,
    pub children: Option<Vec<Spanned<ObjectDef>>>,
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
