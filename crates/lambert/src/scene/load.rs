//! Loading scenes and models from files.
//!
//! [`load_path`] picks the loader by extension: `.toml` scene files ([`crate::scene::file`]),
//! `.obj` (+ `.mtl`), `.gltf` / `.glb`, `.ply` (and `.ply.gz`).

use super::Scene;
use std::path::PathBuf;

/// A loaded scene plus the render settings its file asked for.
#[derive(Clone, Debug, Default)]
pub struct Loaded {
    /// The scene.
    pub scene: Scene,
    /// The scene file's `[render]` table (empty for a bare model), to which the CLI applies
    /// its overrides before [`crate::RenderSettings::from_table`].
    pub settings: toml::Table,
    /// Every file read, for `info`.
    pub sources: Vec<PathBuf>,
}
