//! Loaders: files → ONE scene model (plus the render settings a scene file asks for).
//!
//! [`load`] picks the loader by extension (case-insensitive): `.toml` scene files
//! ([`file`]); `.obj` (+ `.mtl`), `.gltf` / `.glb`, `.ply` and gzip-compressed `.ply.gz` model
//! files ([`model`]), which are completed by [`auto::complete`] with a camera and lights when
//! they define none. [`model::load_model`] loads a model file exactly as it is.
//!
//! Every object gets a material: loaders add [`crate::scene::Material::default`] where the
//! file gives none. Every mesh is validated ([`crate::geometry::Mesh::validate`]) before it
//! is returned; zero-area triangles are kept.
//!
//! Layers: `format` (what a load returns) below `model` (model files) below `file` (scene
//! files, which place model files), with this dispatch on top.

pub(crate) mod access;
pub(crate) mod auto;
pub(crate) mod file;
mod format;
pub(crate) mod model;

pub use access::LoadOptions;
pub use format::{Format, Loaded};

use crate::Result;
use std::path::Path;

/// Loads a scene file, or a model file completed with an automatic camera and lights
/// ([`auto::complete`]).
///
/// # Errors
/// [`crate::Error::UnsupportedFormat`] for an unknown extension; otherwise the loader's errors, each
/// naming the file and the line or field.
pub fn load(path: &Path) -> Result<Loaded> {
    load_with(path, &LoadOptions::default())
}

/// [`load`] with options: the folders, besides the top-level file's own, whose files the
/// scene may name (see [`LoadOptions`]).
///
/// # Errors
/// As [`load`]; [`crate::Error::InvalidParameter`] `allow_path` when an allowed folder does
/// not exist.
pub fn load_with(path: &Path, options: &LoadOptions) -> Result<Loaded> {
    let format = Format::from_path(path)?;
    let mut files = access::Files::new(path, options)?;
    files.add_source(path);
    match format {
        Format::SceneFile => file::load(path, files),
        Format::Obj | Format::Gltf | Format::Ply | Format::PlyGz => {
            let mut scene = model::load_in(path, &mut files)?;
            // The automatic camera must sit within the camera's coordinate range.
            let b = scene.bounds();
            let reach = b.min.abs().max(b.max.abs()).max_element();
            if !b.is_empty() && reach * 4.0 > crate::camera::viewing::MAX_COORDINATE {
                return Err(crate::Error::parse(
                    crate::FileLoc::file(path),
                    format!(
                        "the model reaches coordinate {reach:e}: too large to frame with a camera (whose \
                         coordinates must stay within {:e}); scale the model down",
                        crate::camera::viewing::MAX_COORDINATE
                    ),
                ));
            }
            // Emissive surfaces (OBJ `Ke`, glTF emission) light the scene as area lights.
            scene.add_emissive_lights();
            auto::complete(&mut scene);
            let settings = crate::settings::RenderSettings::default();
            Ok(Loaded { scene, settings, sources: files.sources, warnings: files.warnings })
        }
    }
}
