//! Shading: the ONE implementation of the notes' illumination model, called by every
//! renderer (the rasterizer per face, vertex or fragment; the ray tracer per hit).
//!
//! - [`illumination`]: I_total = I_ambient + I_diffuse + I_specular over all lights, with
//!   Phong or Blinn specular.
//! - [`ShadingMode`]: where the rasterizer evaluates it (flat, Gouraud, Phong).

pub mod illumination;
pub mod optics;

pub use illumination::{illuminate, NoOcclusion, Occluder, SurfaceMaterial, SurfacePoint};

use serde::Deserialize;

/// Where illumination is evaluated on a polygon (notes: "Shading Methods").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShadingMode {
    /// Once per polygon, at its centroid, with the face normal.
    Flat,
    /// Once per vertex with the vertex normal; colours interpolated across the polygon.
    Gouraud,
    /// Normals interpolated across the polygon; illumination at every pixel.
    #[default]
    Phong,
}

/// The specular term (notes: "Empirical model of specular").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SpecularModel {
    /// (v̂·r̂)^n with r̂ = 2(n̂·l̂)n̂ − l̂.
    Phong,
    /// (n̂·Ĥ)^n with Ĥ = (l̂ + v̂)/‖l̂ + v̂‖.
    #[default]
    Blinn,
}

impl std::fmt::Display for ShadingMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ShadingMode::Flat => "flat",
            ShadingMode::Gouraud => "gouraud",
            ShadingMode::Phong => "phong",
        })
    }
}

impl std::fmt::Display for SpecularModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SpecularModel::Phong => "phong",
            SpecularModel::Blinn => "blinn",
        })
    }
}
