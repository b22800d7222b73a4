//! Cameras: the notes' viewing transformation and projection.
//!
//! # Convention
//! Lambert uses ONE convention everywhere (the notes mix two, see `../shared/seed/README.md`):
//! **right-handed world and eye space, the camera looks down −z, +y is up, +x is right;
//! OpenGL clip space** (x, y, z ∈ [−w, w]) **with w = −z_eye**, so a point in front of the camera
//! has w > 0 and, inside the frustum, lands in NDC [−1, 1]³ (near plane at z_ndc = −1, far at +1).
//! Window coordinates put pixel (0, 0) at the top-left corner of the image, pixel centres at
//! half-integers, and window depth z_w = (z_ndc + 1) / 2 ∈ [0, 1] (OpenGL's default depth range).
//!
//! - [`viewing`]: look-at R_v and V = R_v T(−eye).
//! - [`projection`]: perspective (field of view or general frustum) and orthographic matrices,
//!   and the panoramic projections (spherical, cylindrical) of [`panoramic`].
//! - [`viewport`]: NDC to window coordinates.
//! - [`intrinsics`]: pinhole K-matrix cameras (OpenCV or OpenGL poses), both ways.
//! - [`lens`]: the thin lens of depth of field (the ray tracer's; the rasterizer draws
//!   through the pinhole).
//! - [`shutter`]: the shutter interval of motion blur (the ray tracer's; the rasterizer
//!   draws the shutter's opening), and the camera's own keyframed motion
//!   ([`Camera::motion`]).

pub mod intrinsics;
pub mod lens;
pub mod panoramic;
pub mod projection;
pub mod shutter;
pub mod viewing;
pub mod viewport;

pub use intrinsics::{Intrinsics, PoseConvention};
pub use lens::ThinLens;
pub use panoramic::Panorama;
pub use projection::Projection;
pub use shutter::Shutter;
pub use viewport::Viewport;

use crate::math::{Mat4, Motion, Transform, Vec3};
use crate::{Error, Result};

/// A camera: where it is (a rigid pose) and how it projects.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Camera {
    /// A name, for `info` and for choosing among the scene's cameras.
    pub name: String,
    /// World from camera (eye) space. The camera sits at its origin looking down −z.
    pub world_from_camera: Transform,
    /// The projection.
    pub projection: Projection,
    /// A thin lens for depth of field (the ray tracer's), `None` for a pinhole; needs a
    /// perspective projection.
    #[serde(default)]
    pub lens: Option<ThinLens>,
    /// The shutter interval of motion blur (the ray tracer's); closed at 0 by default.
    #[serde(default)]
    pub shutter: Shutter,
    /// Keyframes of the camera's pose (world from camera, rigid: unit scale) over time, `None`
    /// for a still camera. With keys, the pose at time t is `motion.at(t)`
    /// ([`Camera::world_from_camera_at`], what both renderers use) and loaders set
    /// [`Camera::world_from_camera`] to the first key's pose.
    #[serde(default)]
    pub motion: Option<Motion>,
}

impl Camera {
    /// A look-at camera (eye point, look-at point, up vector) with a projection.
    ///
    /// # Errors
    /// When eye == look-at, or `up` is parallel to the view direction (see [`viewing::look_at`]).
    pub fn look_at(eye: Vec3, target: Vec3, up: Vec3, projection: Projection) -> Result<Self> {
        let camera_from_world = viewing::look_at(eye, target, up)?;
        Ok(Self {
            name: String::new(),
            world_from_camera: camera_from_world.inverse(),
            projection,
            lens: None,
            shutter: Shutter::CLOSED,
            motion: None,
        })
    }

    /// A camera from a world-from-camera pose (OpenGL axes: looking down −z).
    ///
    /// # Errors
    /// When the pose is singular or not finite.
    pub fn from_pose(world_from_camera: Mat4, projection: Projection) -> Result<Self> {
        let t = Transform::from_matrix(world_from_camera)
            .ok_or_else(|| Error::invalid("camera pose", "matrix is singular or not finite"))?;
        Ok(Self {
            name: String::new(),
            world_from_camera: t,
            projection,
            lens: None,
            shutter: Shutter::CLOSED,
            motion: None,
        })
    }

    /// Checks the projection and the lens (a lens needs a perspective projection).
    ///
    /// # Errors
    /// Names the camera's key.
    pub fn validate(&self) -> Result<()> {
        self.projection.validate()?;
        self.shutter.validate()?;
        if let Some(m) = &self.motion {
            m.validate("camera.motion")?;
        }
        if let Some(lens) = &self.lens {
            lens.validate()?;
            if !self.projection.is_perspective() {
                return Err(Error::invalid("camera.aperture_radius", "a lens needs a perspective projection"));
            }
        }
        Ok(())
    }

    /// World from camera space at `time`: the keyframed pose, or the fixed one.
    pub fn world_from_camera_at(&self, time: f32) -> Transform {
        match &self.motion {
            Some(m) => m.at(time),
            None => self.world_from_camera,
        }
    }

    /// Whether the camera moves during its shutter interval (keys that differ, shutter open).
    pub fn moves(&self) -> bool {
        self.shutter.is_open() && self.motion.as_ref().is_some_and(Motion::moves)
    }

    /// Eye (camera) space from world space: the viewing matrix V.
    pub fn camera_from_world(&self) -> Transform {
        self.world_from_camera.inverse()
    }

    /// The eye point in world space.
    pub fn eye(&self) -> Vec3 {
        self.world_from_camera.point(Vec3::ZERO)
    }

    /// The unit view direction in world space.
    pub fn forward(&self) -> Vec3 {
        self.world_from_camera.vector(-Vec3::Z).normalize()
    }

    /// Clip space from eye space for an image of `width / height` = `aspect`.
    pub fn clip_from_camera(&self, aspect: f32) -> Mat4 {
        self.projection.matrix(aspect)
    }

    /// Clip space from world space: P V.
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_camera(aspect) * self.camera_from_world().matrix()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_in_front_gets_positive_w_and_lands_in_ndc() {
        let cam = Camera::look_at(
            Vec3::new(1.0, 2.0, 5.0),
            Vec3::new(0.0, 0.5, 0.0),
            Vec3::Y,
            Projection::Perspective { vfov_deg: 50.0, near: 0.1, far: 100.0 },
        )
        .unwrap();
        let m = cam.clip_from_world(16.0 / 9.0);
        // The look-at point, and points around it, are in front of the camera.
        for p in [Vec3::new(0.0, 0.5, 0.0), Vec3::new(0.3, 0.2, -1.0), Vec3::new(-0.5, 1.0, 0.5)] {
            let c = m * p.extend(1.0);
            assert!(c.w > 0.0);
            let ndc = c.truncate() / c.w;
            assert!(ndc.abs().max_element() <= 1.0, "{p} -> {ndc}");
        }
        // The look-at point is at the centre of the image.
        let c = m * Vec3::new(0.0, 0.5, 0.0).extend(1.0);
        assert!((c.x / c.w).abs() < 1e-5 && (c.y / c.w).abs() < 1e-5);
        // A point behind the eye gets w < 0.
        let behind = m * Vec3::new(2.0, 3.5, 10.0).extend(1.0);
        assert!(behind.w < 0.0);
    }
}
