//! # Lambert
//!
//! A CPU rendering engine implementing the classical computer-graphics course: viewing and
//! projection, z-buffer rasterization with edge equations, the empirical illumination model
//! with flat, Gouraud and Phong shading, and (in later modules) ray tracing and texturing.
//!
//! Data flows one way: files → loaders ([`scene::load`]) → one [`Scene`] → a renderer
//! ([`render`]) → a [`Film`] of linear float pixels plus AOVs → writers ([`image::io`]).
//!
//! ```no_run
//! let loaded = lambert::scene::load::load_path("scenes/showcase.toml".as_ref()).unwrap();
//! let settings = lambert::RenderSettings::from_table(&loaded.settings).unwrap();
//! let film = lambert::render(&loaded.scene, &settings).unwrap();
//! lambert::image::io::write_film("showcase.png".as_ref(), &film, &settings).unwrap();
//! ```

pub mod camera;
pub mod error;
pub mod film;
pub mod geometry;
pub mod image;
pub mod math;
pub mod raster;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod settings;
pub mod shading;
pub mod testing;
pub mod trace;

pub use camera::Camera;
pub use error::{Error, FileLoc, Result};
pub use film::{AovImage, Film};
pub use render::{render, render_with_progress};
pub use scene::Scene;
pub use settings::{Aov, RenderSettings};
