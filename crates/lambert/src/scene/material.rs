//! Materials: the notes' empirical model (ambient, diffuse, specular colours and a
//! shininess exponent), plus the fields later pipelines use.

use crate::math::Vec3;
use crate::names::named_enum;

named_enum! {
    /// Where illumination is evaluated on a polygon (notes: "Shading Methods").
    #[derive(Default)]
    pub enum ShadingMode: "shading mode" {
        /// Once per polygon, at its centroid, with the face normal.
        Flat = "flat",
        /// Once per vertex with the vertex normal; colours interpolated across the polygon.
        Gouraud = "gouraud",
        /// Normals interpolated across the polygon; illumination at every pixel.
        #[default]
        Phong = "phong",
    }
}

named_enum! {
    /// How a surface's coverage α (its `opacity` times the alpha of its opacity or diffuse
    /// texture) acts: glTF's `alphaMode`.
    #[derive(Default)]
    pub enum AlphaMode: "alpha mode" {
        /// α is ignored: the surface covers everything it is drawn over.
        #[default]
        Opaque = "opaque",
        /// Alpha testing: the surface is there where α ≥ `alpha_cutoff` and absent elsewhere
        /// (cut-out leaves, fences), for the camera and for shadows alike.
        Mask = "mask",
        /// Alpha blending: the surface covers a fraction α of what is behind it
        /// (I = α I_surface + (1 − α) I_behind, "over"); see `docs/scene-format.md` for how
        /// each renderer orders it.
        Blend = "blend",
    }
}

/// Index of a texture in [`crate::scene::Scene::textures`].
pub type TextureId = u32;

/// A texture slot: which texture, and the affine map applied to the surface's (u, v) before
/// the lookup (KHR_texture_transform, MTL `-o`/`-s`): uv' = A·uv + b.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TextureSlot {
    /// The texture.
    pub texture: TextureId,
    /// The texture-coordinate transform (identity by default).
    pub transform: crate::math::Affine2,
    /// How strongly the texture acts, for the slots where that has a meaning: the bump
    /// map's height scale (MTL `-bm`), the normal map's scale (glTF `normalTexture.scale`),
    /// the occlusion's strength. 1 by default; colour slots ignore it.
    pub strength: f32,
    /// Which of the mesh's texture-coordinate sets the slot reads: 0 (`uvs`) or 1 (`uvs1`,
    /// glTF `TEXCOORD_1`; the first set on meshes without a second).
    pub uv_set: u8,
}

impl TextureSlot {
    /// The slot of `texture` with untransformed coordinates and strength 1.
    pub fn new(texture: TextureId) -> Self {
        Self { texture, transform: crate::math::Affine2::IDENTITY, strength: 1.0, uv_set: 0 }
    }
}

/// The textures a material may reference. Loaders fill these; the texturing pipeline
/// samples them.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TextureSlots {
    /// Multiplies the diffuse (and ambient) colour.
    pub diffuse: Option<TextureSlot>,
    /// Multiplies the specular colour.
    pub specular: Option<TextureSlot>,
    /// Tangent-space normal map.
    pub normal: Option<TextureSlot>,
    /// Height map for bump mapping.
    pub bump: Option<TextureSlot>,
    /// Multiplies the emission.
    pub emission: Option<TextureSlot>,
    /// Ambient occlusion (glTF `occlusionTexture`, linear, red channel): multiplies the
    /// ambient term only, by 1 + strength · (occlusion − 1).
    pub occlusion: Option<TextureSlot>,
    /// glTF metallic-roughness (linear; roughness in green, metalness in blue), converted
    /// per texel with the material's [`Material::metallic_roughness`] factors.
    pub metallic_roughness: Option<TextureSlot>,
    /// Height map for displacement mapping (linear, red channel): the slot's strength is the
    /// object-space distance of one unit of height; see [`Material::displacement`].
    pub displacement: Option<TextureSlot>,
    /// Coverage (MTL `map_d`, linear): the texture's alpha channel when it has one, else its
    /// first channel (a grey mask). Without it, the diffuse texture's alpha is the coverage.
    pub opacity: Option<TextureSlot>,
}

/// How a displaced material's geometry is tessellated and moved (with the height map of
/// [`TextureSlots::displacement`]; see `geometry/displace.rs`).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Displacement {
    /// The height that does not move a vertex.
    pub midlevel: f32,
    /// Uniform tessellation rounds (each triangle becomes 4ᵏ).
    pub levels: u32,
    /// Then refine until no edge is longer than this (object space).
    pub max_edge: Option<f32>,
}

/// The glTF metallic-roughness parameters a material's empirical terms come from (see
/// [`crate::shading::textured::empirical_from_metallic_roughness`]), kept so that a
/// metallic-roughness texture can be converted per texel.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MetallicRoughness {
    /// `baseColorFactor` (linear RGB, alpha dropped).
    pub base_color: Vec3,
    /// `metallicFactor` in [0, 1].
    pub metallic: f32,
    /// `roughnessFactor` in [0, 1].
    pub roughness: f32,
}

/// A surface material.
///
/// | field | default | meaning |
/// | --- | --- | --- |
/// | `ambient` | diffuse | surface_a, multiplied by the ambient light |
/// | `diffuse` | (0.8, 0.8, 0.8) | surface_d |
/// | `specular` | (0, 0, 0) | surface_s |
/// | `shininess` | 32 | n_shiny, the specular exponent |
/// | `emission` | 0 | added to the result unlit |
/// | `reflectivity` | 0 | mirror weight (ray tracer) |
/// | `transparency` | 0 | transmitted weight (ray tracer) |
/// | `transmission` | (1, 1, 1) | filter colour of transmitted light (MTL `Tf`) |
/// | `ior` | 1.5 | index of refraction |
/// | `glossiness` | 0 | blur of reflections (distributed ray tracing) |
/// | `alpha_mode` | opaque | what the coverage α does: nothing, alpha test, alpha blending |
/// | `opacity` | 1 | coverage factor (glTF `baseColorFactor` alpha, MTL `d` on non-glass models) |
/// | `alpha_cutoff` | 0.5 | the alpha test's threshold (`mask`) |
/// | `metallic_roughness` | none | the glTF parameters the empirical terms came from (glTF materials only) |
/// | `mapping` | uv | texture coordinates: the mesh's, or generated (planar, cylindrical, spherical, cube) |
/// | `shading` | the render setting | flat, gouraud or phong for this material |
/// | `double_sided` | true | shade back faces with the flipped normal |
/// | `depth_bias_factor`, `depth_bias_units` | 0 | polygon offset of this material, added to the render setting's (negative pulls towards the viewer: decals) |
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Material {
    /// A name, for messages and `info`.
    pub name: String,
    /// Ambient reflectance (linear RGB).
    pub ambient: Vec3,
    /// Diffuse reflectance (linear RGB).
    pub diffuse: Vec3,
    /// Specular reflectance (linear RGB).
    pub specular: Vec3,
    /// Specular exponent n_shiny.
    pub shininess: f32,
    /// Emitted radiance (linear RGB).
    pub emission: Vec3,
    /// Mirror reflection weight in [0, 1].
    pub reflectivity: f32,
    /// Transmission weight in [0, 1].
    pub transparency: f32,
    /// The filter colour that multiplies light transmitted through the surface (MTL `Tf`),
    /// in [0, 1] per channel; white passes everything.
    pub transmission: Vec3,
    /// Index of refraction.
    pub ior: f32,
    /// Glossiness of reflections in [0, 1] (0 = perfect mirror).
    pub glossiness: f32,
    /// Texture slots.
    pub textures: TextureSlots,
    /// What the coverage α = `opacity` × the opacity (or diffuse) texture's alpha does.
    pub alpha_mode: AlphaMode,
    /// Coverage factor in [0, 1].
    pub opacity: f32,
    /// The alpha test's threshold in [0, 1] ([`AlphaMode::Mask`]).
    pub alpha_cutoff: f32,
    /// Tessellation and midlevel of displacement mapping (used when the material has a
    /// displacement texture).
    pub displacement: Displacement,
    /// The glTF metallic-roughness factors this material was converted from; with a
    /// metallic-roughness texture, the renderers convert factors × texel at every point
    /// instead of using `ambient`, `diffuse`, `specular` and `shininess`. `None` (the
    /// default) for every other material.
    pub metallic_roughness: Option<MetallicRoughness>,
    /// How the textures' coordinates are made: the mesh's own, or generated from the
    /// object-space point (planar, cylindrical, spherical, cube).
    pub mapping: crate::texture::Mapping,
    /// A per-material shading mode that overrides the render setting.
    pub shading: Option<ShadingMode>,
    /// Whether back faces are shaded with the flipped normal (else with the normal as it is,
    /// which faces away: they are lit as seen). Culling is the render setting
    /// `cull_backfaces`.
    pub double_sided: bool,
    /// Polygon offset factor of this material (× max depth slope), added to the render's.
    pub depth_bias_factor: f32,
    /// Polygon offset units of this material (× smallest depth step), added to the render's.
    pub depth_bias_units: f32,
}

impl Default for Material {
    fn default() -> Self {
        Self::diffuse("default", Vec3::splat(0.8))
    }
}

impl Material {
    /// A matte material of the given diffuse colour (ambient = diffuse).
    pub fn diffuse(name: &str, color: Vec3) -> Self {
        Self {
            name: name.into(),
            ambient: color,
            diffuse: color,
            specular: Vec3::ZERO,
            shininess: 32.0,
            emission: Vec3::ZERO,
            reflectivity: 0.0,
            transparency: 0.0,
            transmission: Vec3::ONE,
            ior: 1.5,
            glossiness: 0.0,
            textures: TextureSlots::default(),
            alpha_mode: AlphaMode::Opaque,
            opacity: 1.0,
            alpha_cutoff: 0.5,
            displacement: Displacement::default(),
            metallic_roughness: None,
            mapping: crate::texture::Mapping::UV,
            shading: None,
            double_sided: true,
            depth_bias_factor: 0.0,
            depth_bias_units: 0.0,
        }
    }

    /// Whether α changes what is seen (the alpha mode is not opaque).
    #[inline]
    pub fn uses_alpha(&self) -> bool {
        self.alpha_mode != AlphaMode::Opaque
    }

    /// A plastic-like material: diffuse colour plus a white highlight.
    pub fn plastic(name: &str, color: Vec3, specular: f32, shininess: f32) -> Self {
        Self { specular: Vec3::splat(specular), shininess, ..Self::diffuse(name, color) }
    }
}
