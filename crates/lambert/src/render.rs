//! The entry point: render a scene with the settings' renderer.

use crate::film::Film;
use crate::scene::Scene;
use crate::settings::{RenderSettings, Renderer};
use crate::Result;

/// Reports progress of a long render, from any worker thread.
pub trait Progress: Sync {
    /// `done` of `total` work units are finished.
    fn advance(&self, done: u64, total: u64);
}

/// Reports nothing.
pub struct Silent;

impl Progress for Silent {
    fn advance(&self, _: u64, _: u64) {}
}

/// Renders `scene` with `settings`.
///
/// # Errors
/// Invalid settings or scene (see [`RenderSettings::validate`], [`Scene::validate`]), or a
/// missing camera.
pub fn render(scene: &Scene, settings: &RenderSettings) -> Result<Film> {
    render_with_progress(scene, settings, &Silent)
}

/// [`render`], reporting progress.
///
/// # Errors
/// As [`render`].
pub fn render_with_progress(scene: &Scene, settings: &RenderSettings, progress: &dyn Progress) -> Result<Film> {
    settings.validate()?;
    scene.validate()?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(settings.threads)
        .build()
        .map_err(|e| crate::Error::invalid("threads", e.to_string()))?;
    pool.install(|| match settings.renderer {
        Renderer::Raster => crate::raster::render(scene, settings, progress),
        Renderer::Raytrace => crate::trace::render(scene, settings, progress),
    })
}
