//! # Lambert
//!
//! A CPU rendering engine implementing the classical computer-graphics course: viewing and
//! projection, z-buffer rasterization with edge equations, the painter's algorithm and BSP
//! trees, the empirical illumination model with flat, Gouraud and Phong shading, and Whitted
//! ray tracing over the same scenes ([`notes`] maps each heading of the course notes to the
//! code that implements it).
//!
//! Data flows one way: files → [`load`] → one [`Scene`] → [`Prepared`] (what the renderers
//! build once and reuse) → [`render`] → a [`Film`] of linear float pixels plus AOVs →
//! [`output::write_film`].
//!
//! ```
//! # fn main() -> lambert::Result<()> {
//! # let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
//! # let scene_path = dir.join("scenes/shading_phong.toml");
//! # let out = std::env::temp_dir().join(format!("lambert-doctest-{}.png", std::process::id()));
//! let lambert::Loaded { scene, mut settings, .. } = lambert::load(&scene_path)?;
//! settings.set("width", 160)?;
//! settings.set("height", 120)?;
//! let scene = lambert::Prepared::new(scene)?;
//! let film = lambert::render(&scene, &settings)?;
//! lambert::output::write_film(&out, &film, &settings.output)?;
//! // The second render of the prepared scene reuses what the first one built.
//! settings.set("renderer", "raytrace")?;
//! let traced = lambert::render(&scene, &settings)?;
//! assert_eq!((traced.width(), traced.height()), (160, 120));
//! # std::fs::remove_file(&out).ok();
//! # Ok(())
//! # }
//! ```
//!
//! The public modules are the areas a user calls into directly: [`camera`] (the viewing and
//! projection transforms), [`math`] (the notes' vector equations), [`shading`] (the
//! illumination model and optics), [`image`] (image files, tone mapping, metrics),
//! [`output`] (films written as PNG or EXR with their AOVs), [`raycast`] (ray queries against
//! meshes and scenes) and [`visibility`] (BSP trees and the painter's algorithm as building
//! blocks). Everything else is reached through the types re-exported here.

pub mod camera;
mod error;
mod film;
mod frame;
mod geometry;
pub mod ibr;
pub mod image;
pub mod lighting;
pub mod limits;
mod load;
pub mod math;
mod names;
pub mod notes;
pub mod output;
mod prepared;
mod progress;
mod raster;
mod render;
pub mod sampling;
mod scene;
mod settings;
pub mod shading;
mod stats;
pub mod texture;
mod trace;

pub use camera::{Camera, Intrinsics, PoseConvention, Projection, Shutter, ThinLens};
pub use error::{Error, FileLoc, Result};
pub use film::{Aov, AovImage, Crop, Film, FilmSettings, HeatScale, PixelSample, NO_ID};
pub use geometry::{Aabb, Mesh, Ray, Shape};
pub use image::{Image, OutputSettings};
pub use load::auto::{complete as complete_scene, frame_bounds, DEFAULT_ASPECT};
pub use load::model::{load_model, load_model_file, load_model_file_with, load_model_with_sources, ModelFile};
pub use load::{load, load_with, Format, LoadOptions, Loaded};
pub use math::{Keyframe, Mat3, Mat4, Motion, Quat, Transform, Vec2, Vec3, Vec4};
pub use names::UnknownName;
pub use prepared::Prepared;
pub use progress::{Progress, Silent};
pub use raster::visibility::{PainterSettings, Visibility, VisibilityKind};
pub use raster::zbuffer::{DepthFormat, DepthSettings};
pub use raster::RasterSettings;
pub use render::{render, render_into, render_view, render_with_progress, spawn_on_pool};
pub use sampling::{FilterKind, FilterSettings, Rng, SamplePattern, SamplerKind, SamplingSettings, MAX_SPP};
pub use scene::{
    AlphaMode, Attenuation, Displacement, Environment, EnvironmentMap, Geometry, Light, Material, MaterialId, MeshId,
    MetallicRoughness, Object, Scene, Texture, TextureId, TextureSlot, TextureSlots, WrapMode,
};
pub use settings::{InactiveMethods, Key, RenderSettings, Renderer, Value, Values, KEYS};
pub use shading::{ShadingMode, ShadingSettings, SpecularModel};
pub use stats::{RenderStats, Stat};
pub use trace::accel::AccelKind;
pub use trace::bounds::BoundingVolumeKind;
pub use trace::{TraceSettings, MAX_DEPTH};

/// Loads a scene from the text of a scene file; `path` names it in messages, and relative
/// file references resolve against its folder, which confines them (see [`load_with`]).
///
/// # Errors
/// As [`load`], naming `path` with the line and field.
pub fn load_scene_str(text: &str, path: &std::path::Path) -> Result<Loaded> {
    load_scene_str_with(text, path, &LoadOptions::default())
}

/// [`load_scene_str`] with options: the folders besides `path`'s whose files the scene may
/// name.
///
/// # Errors
/// As [`load_scene_str`]; [`Error::InvalidParameter`] when an allowed folder does not exist.
pub fn load_scene_str_with(text: &str, path: &std::path::Path, options: &LoadOptions) -> Result<Loaded> {
    let mut files = load::access::Files::new(path, options)?;
    files.add_source(path);
    load::file::parse(text, path, files)
}

/// Loads a scene from any serde source with the scene file's structure — a table built in
/// code, a Python dict — through the same schema and checks as a scene file, with errors
/// naming the field. File references resolve against the folder `base`, which confines them
/// (see [`load_with`]).
///
/// ```
/// let table: toml::Table = toml::toml! {
///     [render]
///     width = 32
///     [[camera]]
///     eye = [0, 0, 4]
///     look_at = [0, 0, 0]
///     [[object]]
///     shape = "sphere"
///     radius = 1
/// };
/// let loaded = lambert::load_scene_from(toml::Value::Table(table), ".".as_ref()).unwrap();
/// assert_eq!(loaded.settings.film.width, 32);
/// assert_eq!(loaded.scene.objects.len(), 1);
/// ```
///
/// # Errors
/// As [`load`], naming the field.
pub fn load_scene_from<'de, D: serde::Deserializer<'de>>(source: D, base: &std::path::Path) -> Result<Loaded>
where
    D::Error: std::fmt::Display,
{
    load_scene_from_with(source, base, &LoadOptions::default())
}

/// [`load_scene_from`] with options: the folders besides `base` whose files the scene may
/// name.
///
/// # Errors
/// As [`load_scene_from`]; [`Error::InvalidParameter`] when an allowed folder does not exist.
pub fn load_scene_from_with<'de, D: serde::Deserializer<'de>>(
    source: D,
    base: &std::path::Path,
    options: &LoadOptions,
) -> Result<Loaded>
where
    D::Error: std::fmt::Display,
{
    let files = load::access::Files::new(&base.join("<scene>"), options)?;
    load::file::from_deserializer(source, base, files)
}

/// Ray queries, for users who cast rays themselves (and for benchmarks): triangle
/// acceleration structures (list, grid, BVH with frustum packets) and the ray tracer's
/// scene, with instancing and per-object bounding volumes.
pub mod raycast {
    pub use crate::trace::accel::packet::{Spans, SIZE as PACKET_SIZE, TILE as PACKET_TILE};
    pub use crate::trace::accel::{Accel, AccelKind, TraversalStats, TriangleAccel, TriangleHit};
    pub use crate::trace::bounds::{AabbVolume, BoundingSphere, BoundingVolume, BoundingVolumeKind, Kdop, Obb};
    pub use crate::trace::camera::{CameraRays, EyeConnection};
    pub use crate::trace::intersect;
    pub use crate::trace::{Differentials, Hit, TraceScene, TraceStats};
}

/// The visibility algorithms other than the z-buffer as building blocks (notes: "Painter's
/// Algorithm", "Binary Space Partitioning Trees"): 3D and 2D BSP trees, the painter's sort
/// keys and the detector of views it cannot draw.
pub mod visibility {
    pub use crate::raster::visibility::bsp::{
        polygon_area, BspSettings, BspStats, BspTree, Fragment, FragmentLimit, PartitionChoice, DEFAULT_MAX_GROWTH,
        MAX_CANDIDATES, MAX_GROWTH,
    };
    pub use crate::raster::visibility::bsp2d::{random_segments, read_segments, Bsp2dTree, Segment};
    pub use crate::raster::visibility::painter::{
        detect_overlaps, detect_overlaps_for, painter_order, OverlapReport, PainterKey, Viewer,
    };
    pub use crate::raster::visibility::{PainterSettings, Visibility, VisibilityKind};
}
