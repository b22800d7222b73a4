//! One frame to render: the camera and the settings every renderer reads (film, sampling,
//! shading) plus where to report progress. Defined below the renderers, so that they take
//! what they use and never the whole [`crate::RenderSettings`].

use crate::camera::Camera;
use crate::film::FilmSettings;
use crate::progress::Progress;
use crate::sampling::SamplingSettings;
use crate::shading::{ShadingSettings, Texturing};

/// What every renderer needs to know about the frame it renders.
#[derive(Clone, Copy)]
pub(crate) struct Frame<'a> {
    /// The camera.
    pub camera: &'a Camera,
    /// Image size and extra outputs.
    pub film: &'a FilmSettings,
    /// Samples per pixel, pattern and seed.
    pub sampling: &'a SamplingSettings,
    /// Default shading mode and specular model.
    pub shading: &'a ShadingSettings,
    /// The scene's textures and the filter setting.
    pub texturing: Texturing<'a>,
    /// Where progress goes.
    pub progress: &'a dyn Progress,
}
