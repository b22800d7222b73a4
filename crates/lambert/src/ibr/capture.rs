//! Capture: the input images of image-based rendering, rendered from a scene with any
//! renderer ([`crate::render_view`]) about the eye of a camera, in that camera's frame (the
//! panorama space: longitude 0 along its view direction).
//!
//! - [`capture_cube`]: six 90° perspective views ([`super::cube::face_camera`]), either
//!   renderer.
//! - [`capture_panorama`]: an equirectangular or cylindrical image, rendered directly through
//!   the ray tracers' panoramic camera ([`crate::Projection::Spherical`],
//!   [`crate::Projection::Cylindrical`]), or, with the rasterizer (which cannot draw a
//!   panorama), assembled from a cube capture whose faces have the panorama's resolution at
//!   the equator: S = ⌈W (π/2) / Θ⌉ for a horizontal extent Θ (⌈W/4⌉ for a full turn).
//! - [`capture_views`]: overlapping perspective views of a camera rotating about its centre
//!   with known rotations, the input of [`super::stitch()`].

use super::cube::{face_camera, CubeMap};
use super::stitch::StitchInput;
use super::unrolled::Unrolled;
use super::view::Orientation;
use crate::camera::{Camera, Panorama, Projection};
use crate::math::{Mat3, Mat4};
use crate::prepared::Prepared;
use crate::progress::Silent;
use crate::settings::{RenderSettings, Renderer};
use crate::{Error, Result};

/// The near distance of captures from a camera whose own is not positive (orthographic).
const FALLBACK_NEAR: f32 = 0.01;

/// The face size of a cube with the angular resolution of a `width`-pixel panorama under
/// `mapping` at its equator (see the module docs), at most the largest image side.
fn cube_size(mapping: Panorama, width: u32) -> u32 {
    let turn = match mapping {
        Panorama::Spherical => std::f32::consts::TAU,
        Panorama::Cylindrical { hfov, .. } => hfov,
    };
    let s = (width as f32 * std::f32::consts::FRAC_PI_2 / turn).ceil();
    (s as u32).clamp(1, crate::image::MAX_DIMENSION)
}

/// `camera`'s eye and frame turned by `pano_from_view`, projecting with `projection`.
fn turned(camera: &Camera, pano_from_view: Mat3, projection: Projection) -> Result<Camera> {
    let pose = camera.world_from_camera.matrix() * Mat4::from_mat3(pano_from_view);
    let mut c = Camera::from_pose(pose, projection)?;
    c.name = format!("{} (panorama capture)", camera.name);
    Ok(c)
}

/// `camera`'s (near, far), with a positive near.
fn near_far(camera: &Camera) -> (f32, f32) {
    let (near, far) = camera.projection.near_far();
    (if near > 0.0 { near } else { FALLBACK_NEAR.min(0.5 * far) }, far)
}

/// `settings` for a colour-only render of `width` × `height` (no crop, no AOVs).
fn sized(settings: &RenderSettings, width: u32, height: u32) -> Result<RenderSettings> {
    crate::image::check_size(width, height)?;
    let mut s = settings.clone();
    (s.film.width, s.film.height, s.film.crop) = (width, height, None);
    s.film.aovs.clear();
    Ok(s)
}

/// Renders `scene` through `camera` with `settings`, the colour only.
fn shoot(scene: &Prepared, settings: &RenderSettings, camera: &Camera) -> Result<crate::Image<crate::Vec3>> {
    Ok(crate::render::render_view(scene, settings, camera, &Silent)?.color)
}

/// The six faces of `size` × `size` about `camera`'s eye, with the settings' renderer.
///
/// # Errors
/// A zero or oversized `size`; the render's errors.
pub fn capture_cube(scene: &Prepared, settings: &RenderSettings, camera: &Camera, size: u32) -> Result<CubeMap> {
    let settings = sized(settings, size, size)?;
    let (near, far) = near_far(camera);
    let projection = Projection::Perspective { vfov_deg: 90.0, near, far };
    let mut views = Vec::with_capacity(6);
    for face in 0..6 {
        views.push(shoot(scene, &settings, &turned(camera, face_camera(face), projection)?)?);
    }
    let views: [_; 6] = views.try_into().expect("six faces");
    CubeMap::from_views(views)
}

/// A `width` × `height` panorama about `camera`'s eye under `projection`
/// ([`Projection::Spherical`] or [`Projection::Cylindrical`]; its near and far are
/// replaced by the camera's): rendered directly by the ray tracers, through a cube with
/// the rasterizer (see the module docs).
///
/// # Errors
/// A projection that is not panoramic, a bad size; the render's errors.
pub fn capture_panorama(
    scene: &Prepared,
    settings: &RenderSettings,
    camera: &Camera,
    projection: Projection,
    width: u32,
    height: u32,
) -> Result<Unrolled> {
    let (near, far) = near_far(camera);
    let projection = projection.with_near_far(near, far);
    projection.validate()?;
    let Some(mapping) = Panorama::new(&projection, width as f32 / height.max(1) as f32) else {
        return Err(Error::invalid("projection", format!("\"{}\" is not a panoramic projection", projection.name())));
    };
    let settings = sized(settings, width, height)?;
    if settings.renderer == Renderer::Raster {
        let cube = capture_cube(scene, &settings, camera, cube_size(mapping, width))?;
        return Ok(Unrolled::from_fn(width, height, mapping, |d| Some(cube.sample(d))));
    }
    let image = shoot(scene, &settings, &turned(camera, Mat3::IDENTITY, projection)?)?;
    Ok(Unrolled { image, mapping })
}

/// Perspective views of `width` × `height`, vertical field of view `vfov_deg`, one per
/// orientation, about `camera`'s eye: what a camera rotating about its centre photographs,
/// with the rotations known.
///
/// # Errors
/// A bad size or field of view; the render's errors.
pub fn capture_views(
    scene: &Prepared,
    settings: &RenderSettings,
    camera: &Camera,
    orientations: &[Orientation],
    vfov_deg: f32,
    width: u32,
    height: u32,
) -> Result<Vec<StitchInput>> {
    let settings = sized(settings, width, height)?;
    let (near, far) = near_far(camera);
    let projection = Projection::Perspective { vfov_deg, near, far };
    projection.validate()?;
    let mut out = Vec::with_capacity(orientations.len());
    for o in orientations {
        let pano_from_camera = o.pano_from_view();
        let image = shoot(scene, &settings, &turned(camera, pano_from_camera, projection)?)?;
        out.push(StitchInput::new(image, vfov_deg, pano_from_camera)?);
    }
    Ok(out)
}
