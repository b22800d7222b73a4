//! Light sources (notes: "Illumination"): ambient, directional, point and spot, and area
//! lights (notes: "Distributed ray tracing", soft shadows).
//!
//! Every delta light has a linear RGB `color` and a scalar `intensity`; its contribution is
//! color × intensity (× attenuation for point and spot lights). Directions follow the
//! naming rule of the crate: a directional light's `direction` is the way its light
//! *travels*; shading uses `to_light` = −direction.
//!
//! Units: the empirical model's I_diffuse = surface_d · L · (n̂·l̂) takes L as what a white
//! surface facing the light reflects, so a directional light of intensity E delivers
//! irradiance π E (and a point light of intensity I has radiant intensity π I). The path
//! tracer uses the same convention, so a diffuse surface lit by delta lights looks the same
//! in every renderer. An area light is an object whose material emits: its
//! [`crate::scene::Material::emission`] is the radiance leaving the front of its surface.

use crate::math::Vec3;

/// Distance attenuation 1 / (constant + linear·d + quadratic·d²) (OpenGL's model).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Attenuation {
    /// Constant term.
    pub constant: f32,
    /// Linear term.
    pub linear: f32,
    /// Quadratic term.
    pub quadratic: f32,
}

impl Attenuation {
    /// No attenuation.
    pub const NONE: Self = Self { constant: 1.0, linear: 0.0, quadratic: 0.0 };
    /// The physical inverse-square law.
    pub const INVERSE_SQUARE: Self = Self { constant: 0.0, linear: 0.0, quadratic: 1.0 };

    /// The factor at distance `d` (1 / max(denominator, tiny) so d → 0 stays finite).
    pub fn factor(&self, d: f32) -> f32 {
        1.0 / (self.constant + d * (self.linear + d * self.quadratic)).max(1e-8)
    }
}

/// A light source.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Light {
    /// Ambient light: I_ambient = surface_a × light_a, independent of position.
    Ambient {
        /// Colour.
        color: Vec3,
        /// Intensity.
        intensity: f32,
    },
    /// A light at infinity whose rays share one direction.
    Directional {
        /// The unit direction the light travels.
        direction: Vec3,
        /// Colour.
        color: Vec3,
        /// Intensity (irradiance on a surface facing the light).
        intensity: f32,
    },
    /// A light at a point, radiating in all directions.
    Point {
        /// Position, world space.
        position: Vec3,
        /// Colour.
        color: Vec3,
        /// Intensity.
        intensity: f32,
        /// Distance attenuation.
        attenuation: Attenuation,
        /// Beyond this distance the light contributes nothing (glTF's `range`); ∞ if unset.
        range: f32,
    },
    /// A point light restricted to a cone, with a smooth falloff between the inner and outer
    /// cone angles.
    Spot {
        /// Position, world space.
        position: Vec3,
        /// The unit direction of the cone's axis (the way the light travels).
        direction: Vec3,
        /// Half-angle (radians) inside which the light is at full strength.
        inner_angle: f32,
        /// Half-angle (radians) outside which the light is zero.
        outer_angle: f32,
        /// Colour.
        color: Vec3,
        /// Intensity.
        intensity: f32,
        /// Distance attenuation.
        attenuation: Attenuation,
        /// Cut-off distance; ∞ if unset.
        range: f32,
    },
    /// An area light: object `object` of the scene, whose material's `emission` is the
    /// radiance leaving the front side of its surface (the side its geometric normal faces;
    /// both sides of a sphere's outside). Spheres, disks, quads, boxes and triangle meshes can
    /// be lights; the ray tracers sample points on them for soft shadows, and the rasterizer
    /// lights with a point light at the object's centre.
    Area {
        /// Index of the emitting object in [`crate::scene::Scene::objects`].
        object: u32,
    },
}

impl Light {
    /// The light's kind as written in scene files.
    pub fn kind(&self) -> &'static str {
        match self {
            Light::Ambient { .. } => "ambient",
            Light::Directional { .. } => "directional",
            Light::Point { .. } => "point",
            Light::Spot { .. } => "spot",
            Light::Area { .. } => "area",
        }
    }
}
