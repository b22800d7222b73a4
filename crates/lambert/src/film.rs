//! The film: what a render produces. Linear float colour plus the requested AOVs.

use crate::image::Image;
use crate::math::Vec3;
use crate::settings::Aov;

/// The pixels of one AOV.
#[derive(Clone, Debug, PartialEq)]
pub enum AovImage {
    /// One float per pixel (depth, z_eye, distance).
    Scalar(Image<f32>),
    /// Three floats per pixel (normals, albedo).
    Vector(Image<Vec3>),
    /// One unsigned integer per pixel, never filtered (ids).
    Id(Image<u32>),
}

/// The id AOVs' value where no object was hit.
pub const NO_ID: u32 = u32::MAX;

/// A rendered image with its AOVs.
#[derive(Clone, Debug)]
pub struct Film {
    /// Linear RGB radiance.
    pub color: Image<Vec3>,
    /// The requested AOVs, in the order asked for.
    pub aovs: Vec<(Aov, AovImage)>,
    /// What the renderer measured and counted (stage times in ms, triangle counts, ...), in
    /// pipeline order, for `--stats` and for learners.
    pub stats: Vec<(String, f64)>,
    /// Messages for the user about this render (e.g. a painter's-algorithm view that cannot
    /// be ordered), which the CLI prints.
    pub log: Vec<String>,
}

impl Film {
    /// The AOV `aov`, if it was rendered.
    pub fn aov(&self, aov: Aov) -> Option<&AovImage> {
        self.aovs.iter().find(|(a, _)| *a == aov).map(|(_, im)| im)
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.color.width()
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.color.height()
    }
}
