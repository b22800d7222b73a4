//! The ray tracer (notes: "Ray Tracing"): backward ray tracing from the eye through the
//! same camera model as the rasterizer, the same shading module, and its own visibility.
//!
//! - [`intersect`]: ray–shape intersection routines, one per file;
//! - [`bounds`]: bounding volumes (sphere, AABB, OBB, k-DOP) with their ray tests;
//! - [`accel`]: list, uniform grid and BVH, and the watertight triangle test;
//! - [`hit`]: the hit record;
//! - [`scene`]: the trace-side scene (instancing, per-object bounding volumes);
//! - [`camera`]: primary rays through the camera model;
//! - [`integrator`]: the Whitted integrator (shadow rays, reflection, refraction).

pub mod accel;
pub mod bounds;
pub mod camera;
pub mod hit;
pub mod integrator;
pub mod intersect;
pub mod scene;

pub use hit::{Differentials, Hit};
pub use integrator::whitted::render;
pub use scene::{TraceScene, TraceStats};
