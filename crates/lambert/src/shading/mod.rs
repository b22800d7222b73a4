//! Shading: the ONE implementation of the notes' illumination model, called by every
//! renderer (the rasterizer per face, vertex or fragment; the ray tracer per hit).
//!
//! - [`illumination`]: I_total = I_ambient + I_diffuse + I_specular over all lights, with
//!   Phong or Blinn specular.
//! - [`scene_textures`]: the scene's textures with their filters' structures, and the
//!   lookups at a texture position.
//! - [`textured`]: a material's textures applied at a surface point.
//! - [`ShadingMode`]: where the rasterizer evaluates it (flat, Gouraud, Phong; chosen per
//!   material, so it is defined with the material model).

pub mod batch;
pub mod bsdf;
pub mod illumination;
pub mod optics;
pub mod scene_textures;
pub mod textured;

/// The shading method is chosen per material (the scene model's), with a default in
/// [`ShadingSettings`]; the rasterizer's stages evaluate it.
pub use crate::scene::material::ShadingMode;
pub use illumination::{illuminate, NoOcclusion, Occluder, SurfaceMaterial, SurfacePoint};
pub use textured::{SceneTextures, TexPoint, TexPoint8, Texturing};

use crate::names::named_enum;

named_enum! {
    /// The specular term (notes: "Empirical model of specular").
    #[derive(Default)]
    pub enum SpecularModel: "specular model" {
        /// (v̂·r̂)^n with r̂ = 2(n̂·l̂)n̂ − l̂.
        Phong = "phong",
        /// (n̂·Ĥ)^n with Ĥ = (l̂ + v̂)/‖l̂ + v̂‖.
        #[default]
        Blinn = "blinn",
    }
}

/// How surfaces are lit and textured, for both renderers (keys `shading`, `specular`,
/// `texture_filter`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ShadingSettings {
    /// Default shading mode (materials may override it).
    pub mode: ShadingMode,
    /// Specular model.
    pub specular: SpecularModel,
    /// Texture filter.
    pub texture_filter: crate::texture::TextureFilter,
}
