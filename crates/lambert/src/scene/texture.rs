//! Textures as the scene keeps them: texels in the precision of their file, with the wrap
//! modes and filter the file asked for. Filtering and mapping live in [`crate::texture`].

pub use crate::texture::WrapMode;
use crate::texture::{Texels, TextureFilter};
use std::sync::Arc;

/// A texture image.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Texture {
    /// A name (usually the file it came from).
    pub name: String,
    /// Texels (8-bit colour textures hold sRGB codes, decoded at lookup), shared by every
    /// texture decoded from one file and by every copy of the scene.
    pub texels: Arc<Texels>,
    /// Wrap mode along u.
    pub wrap_u: WrapMode,
    /// Wrap mode along v.
    pub wrap_v: WrapMode,
    /// The filter the file asks for (a glTF sampler), used when the render setting
    /// `texture_filter` is `auto`; never [`TextureFilter::Auto`].
    pub filter: Option<TextureFilter>,
}
