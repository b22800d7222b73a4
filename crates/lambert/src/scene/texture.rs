//! Textures as the scene keeps them: decoded images in linear float RGBA, with the wrap
//! mode the file asked for. Filtering and mapping live in the texturing pipeline.

use crate::image::Image;
use crate::math::Vec4;
use std::sync::Arc;

/// How texture coordinates outside [0, 1] are treated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum WrapMode {
    /// Repeat the texture (fractional part).
    #[default]
    Repeat,
    /// Clamp to the edge texels.
    Clamp,
    /// Repeat, mirroring every other copy.
    Mirror,
}

/// A texture image.
#[derive(Clone, Debug)]
pub struct Texture {
    /// A name (usually the file it came from).
    pub name: String,
    /// Texels, linear RGBA (sRGB colour textures are decoded to linear on load), shared by
    /// every texture decoded from one file and by every copy of the scene.
    pub image: Arc<Image<Vec4>>,
    /// Wrap mode along u.
    pub wrap_u: WrapMode,
    /// Wrap mode along v.
    pub wrap_v: WrapMode,
}
