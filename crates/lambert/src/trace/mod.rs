//! The ray tracer (notes: "Ray Tracing"): backward ray tracing from the eye through the
//! same camera model as the rasterizer, the same shading module, and its own visibility.
//!
//! - [`intersect`]: ray–shape intersection routines, one per file;
//! - [`bounds`]: bounding volumes (sphere, AABB, OBB, k-DOP) with their ray tests;
//! - [`accel`]: list, uniform grid and BVH, and the watertight triangle test;
//! - [`hit`]: the hit record;
//! - [`scene`]: the trace-side scene (instancing, per-object bounding volumes), and `flat`:
//!   its still, non-instanced meshes in one world-space structure;
//! - [`camera`]: primary rays through the camera model;
//! - [`render`]: the frame loop every integrator shares (tiles, samples, primary packets);
//! - [`integrator`]: the integrators: Whitted (shadow rays, reflection, refraction) and the
//!   path tracer;
//! - [`forward`]: forward ray tracing (light tracing), paths from the lights splatted onto
//!   the film.

pub(crate) mod accel;
pub(crate) mod alpha;
pub mod bounds;
pub(crate) mod camera;
mod flat;
pub(crate) mod forward;
pub(crate) mod hit;
pub(crate) mod integrator;
pub mod intersect;
mod pixels;
pub(crate) mod render;
pub(crate) mod scene;

pub use hit::{Differentials, Hit};
pub use scene::{TraceScene, TraceStats};

/// The largest `max_depth` (bounce count) of the ray tracer.
pub const MAX_DEPTH: u32 = 64;

/// The ray tracer's settings (keys `accel`, `bounding_volume`, `max_depth`, `fresnel`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TraceSettings {
    /// The acceleration structure.
    pub accel: accel::AccelKind,
    /// The per-object bounding volume tested before the object.
    pub bounding_volume: bounds::BoundingVolumeKind,
    /// The most reflection/refraction bounces, 0 ..= [`MAX_DEPTH`].
    pub max_depth: u32,
    /// Fresnel weighting of reflection and refraction of transparent materials.
    pub fresnel: bool,
}

impl Default for TraceSettings {
    fn default() -> Self {
        Self {
            accel: accel::AccelKind::Bvh,
            bounding_volume: bounds::BoundingVolumeKind::None,
            max_depth: 5,
            fresnel: true,
        }
    }
}
