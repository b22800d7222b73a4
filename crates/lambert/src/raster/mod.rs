//! The rasterizer (work in progress in this commit).
use crate::{film::Film, render::Progress, scene::Scene, settings::RenderSettings, Result};
/// Renders with the z-buffer pipeline.
pub fn render(_scene: &Scene, _settings: &RenderSettings, _progress: &dyn Progress) -> Result<Film> {
    Err(crate::Error::invalid("renderer", "the rasterizer is being written"))
}
