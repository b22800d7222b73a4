//! Image-based rendering (notes: "Image-Based Rendering … Panoramas created by stitching
//! together multiple images"): new views made from images instead of geometry, at a cost
//! independent of the scene's complexity, with the notes' limits (a fixed look-from point,
//! static geometry and lighting).
//!
//! This module sits above the renderers: it calls [`crate::render_view`] to capture its
//! input images (with any renderer), and neither renderer imports it.
//!
//! - [`unrolled`]: a panorama stored as one image under a panoramic mapping
//!   ([`crate::camera::Panorama`]: equirectangular or cylindrical), looked up bilinearly
//!   with the longitude seam wrapped and the poles clamped.
//! - [`cube`]: six 90° faces in OpenGL's cube-map layout (the environment maps'), looked up
//!   bilinearly across face edges, and assembled into an equirectangular image.
//! - [`capture`]: renders a cube map, an equirectangular or cylindrical panorama (directly
//!   with the ray tracer's panoramic camera, or through a cube with the rasterizer) and the
//!   overlapping views of a rotating camera.
//! - [`mod@stitch`]: N perspective images with known rotations warped into one panorama and
//!   blended by feathering or multi-band ([`pyramid`]), and the manifest that names them.
//! - [`view`]: any view direction and field of view from the capture point, re-projected.
//!
//! Conventions: a panorama lives in its *panorama space*, the camera space of the camera it
//! was captured from (looking down −z, +y up); longitude 0 is that camera's view direction.
//! Orientations ([`view::Orientation`]) are yaw (to the right), pitch (up) and roll in that
//! space.

pub mod capture;
pub mod cube;
pub mod manifest;
pub mod pyramid;
pub mod stitch;
pub mod unrolled;
pub mod view;

pub use capture::{capture_cube, capture_panorama, capture_views};
pub use cube::CubeMap;
pub use stitch::{stitch, Blend, StitchInput, Stitched};
pub use unrolled::Unrolled;
pub use view::{looking_at, reproject, Orientation};

use crate::math::Vec3;
use crate::names::named_enum;

named_enum! {
    /// How a panorama is stored (`lambert panorama ... --format`).
    #[derive(Default)]
    pub enum PanoramaFormat: "panorama format" {
        /// Equirectangular (latitude–longitude), 2:1.
        #[default]
        Equirect = "equirect",
        /// Six 90° cube faces side by side (+x, −x, +y, −y, +z, −z), 6:1.
        Cube = "cube",
        /// A cylindrical panorama of a horizontal field of view up to 360°.
        Cylinder = "cylinder",
    }
}

/// A panorama to look up: an unrolled image or a cube map.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// An equirectangular or cylindrical image.
    Unrolled(Unrolled),
    /// Six cube faces.
    Cube(CubeMap),
}

impl Source {
    /// The bilinearly filtered colour seen along panorama-space direction `d`, `None` where
    /// the panorama has no pixels (beyond a partial cylinder).
    pub fn sample(&self, d: Vec3) -> Option<Vec3> {
        match self {
            Source::Unrolled(u) => u.sample(d),
            Source::Cube(c) => Some(c.sample(d)),
        }
    }
}
