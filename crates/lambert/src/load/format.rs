//! What a load returns, and the file formats it reads.

use crate::scene::Scene;
use crate::{Error, Result};
use std::path::{Path, PathBuf};

/// A loaded scene plus the render settings its file asked for.
#[derive(Clone, Debug, Default)]
pub struct Loaded {
    /// The scene.
    pub scene: Scene,
    /// The settings of the scene file's `[render]` table (the defaults for a bare model), to
    /// which callers apply their own with [`crate::settings::RenderSettings::set`].
    pub settings: crate::settings::RenderSettings,
    /// Every file read, for `info` (and so that no output overwrites one).
    pub sources: Vec<PathBuf>,
    /// What was wrong in the files but recovered from (a value out of range, clamped), each
    /// naming the file and line or element; the CLI prints them as warnings.
    pub warnings: Vec<String>,
}

/// The file formats `load` reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// A Lambert scene file (`.toml`).
    SceneFile,
    /// Wavefront OBJ (`.obj`).
    Obj,
    /// glTF 2.0, JSON (`.gltf`) or binary (`.glb`).
    Gltf,
    /// Stanford PLY (`.ply`).
    Ply,
    /// Gzip-compressed Stanford PLY (`.ply.gz`).
    PlyGz,
}

impl Format {
    /// The format of a file, from its extension (case-insensitive).
    ///
    /// # Errors
    /// [`Error::UnsupportedFormat`] naming the file for any other extension.
    pub fn from_path(path: &Path) -> Result<Self> {
        let name = path.file_name().map(|n| n.to_string_lossy().to_lowercase()).unwrap_or_default();
        let ext = |e: &str| name.ends_with(e) && name.len() > e.len();
        Ok(if ext(".ply.gz") {
            Format::PlyGz
        } else if ext(".toml") {
            Format::SceneFile
        } else if ext(".obj") {
            Format::Obj
        } else if ext(".gltf") || ext(".glb") {
            Format::Gltf
        } else if ext(".ply") {
            Format::Ply
        } else {
            return Err(Error::UnsupportedFormat {
                path: path.into(),
                reason: "unknown extension (expected .toml, .obj, .gltf, .glb, .ply or .ply.gz)".into(),
            });
        })
    }
}
