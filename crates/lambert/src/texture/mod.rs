//! Texturing (notes: "Texture"): texel storage, wrap modes, filters, MIP maps, summed-area
//! tables and texture-coordinate generation, written once below both renderers. This module
//! knows nothing of scenes: the scene model keeps [`Texels`] in its textures, and
//! [`crate::shading::textured`] applies a material's textures at a surface point for the
//! rasterizer and the ray tracer alike.
//!
//! - [`texels`]: storage in the file's precision (8-bit with a decode table, or float).
//! - [`wrap`]: repeat, clamp-to-edge, mirrored repeat.
//! - [`filter`]: nearest, bilinear, MIP level selection, trilinear, summed-area box,
//!   anisotropic; the pixel [`Footprint`].
//! - [`batch`]: the same filters for eight lookups at once (the rasterizer's batches).
//! - [`mip`]: the pyramid. [`sat`]: the summed-area table.
//! - [`environment`]: directions to equirectangular and cube-map coordinates.
//! - [`mapping`]: texture-coordinate generation (planar, cylindrical, spherical, cube).
//! - [`procedural`]: checkerboard, grid and UV test pattern.

pub mod batch;
pub mod environment;
pub mod filter;
pub mod mapping;
pub mod mip;
pub mod procedural;
pub mod sat;
pub mod texels;
pub mod wrap;

pub use filter::{Footprint, TextureFilter};
pub use mapping::{Axis, Mapping, MappingKind};
pub use procedural::{Pattern, Procedural};
pub use texels::{TexelData, Texels};
pub use wrap::WrapMode;
