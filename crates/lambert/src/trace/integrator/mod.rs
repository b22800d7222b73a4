//! Integrators: how the ray tracer turns hits into colour.
//!
//! - [`whitted`]: Whitted-style recursive ray tracing (shadow rays, mirror reflection,
//!   refraction with Fresnel weights).

pub mod whitted;
