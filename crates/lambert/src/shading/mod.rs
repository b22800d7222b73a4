//! Shading: the ONE implementation of the notes' illumination model, called by every
//! renderer (the rasterizer per face, vertex or fragment; the ray tracer per hit).
//!
//! - [`illumination`]: I_total = I_ambient + I_diffuse + I_specular over all lights, with
//!   Phong or Blinn specular.
//! - [`ShadingMode`]: where the rasterizer evaluates it (flat, Gouraud, Phong).

pub mod illumination;
pub mod optics;

pub use illumination::{illuminate, NoOcclusion, Occluder, SurfaceMaterial, SurfacePoint};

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

/// How surfaces are lit, for both renderers (keys `shading`, `specular`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ShadingSettings {
    /// Default shading mode (materials may override it).
    pub mode: ShadingMode,
    /// Specular model.
    pub specular: SpecularModel,
}
