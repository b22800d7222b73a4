//! The thin lens of distributed ray tracing's depth of field (notes: "Depth of field"):
//! instead of one pinhole, rays leave every point of a disk of radius A (the aperture) about
//! the eye, and all the rays of one pixel meet again on the focal plane, at distance F in
//! front of the camera. A point on the focal plane is sharp; a point at eye depth d blurs to
//! a disk, the circle of confusion, of radius A·|d − F|/d measured on the focal plane.
//!
//! The ray of a window position through lens point ℓ (camera space, on the plane z = 0):
//! the pinhole ray's direction D = (x_e, y_e, −n) (see `trace/camera.rs`) meets the focal
//! plane at P = D·F/n; the lens ray leaves ℓ towards P. The lens points of a pixel's samples
//! come from the sampling module, seeded by (seed, pixel, sample index), so images are
//! bit-identical for any thread count and any tiling.

use crate::{Error, Result};

/// A thin lens (key `aperture_radius`, `focal_distance`, or `f_number` of a camera).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ThinLens {
    /// The aperture's radius A, in scene units (> 0).
    pub aperture_radius: f32,
    /// The focal distance F along the view axis, in scene units (> 0): the eye depth of the
    /// plane that is in focus.
    pub focal_distance: f32,
}

impl ThinLens {
    /// The lens of a camera with a lens of focal length `focal_length` stopped down to
    /// `f_number` N (aperture diameter = focal length / N), focused at `focal_distance`;
    /// all lengths in scene units.
    pub fn from_f_number(focal_length: f32, f_number: f32, focal_distance: f32) -> Self {
        Self { aperture_radius: focal_length / (2.0 * f_number), focal_distance }
    }

    /// The radius of the circle of confusion, on the focal plane, of a point at eye depth
    /// `depth` (> 0): A·|d − F|/d.
    pub fn blur_radius(&self, depth: f32) -> f32 {
        self.aperture_radius * (depth - self.focal_distance).abs() / depth
    }

    /// Checks that both lengths are finite and positive.
    ///
    /// # Errors
    /// Names `camera.aperture_radius` or `camera.focal_distance`.
    pub fn validate(&self) -> Result<()> {
        for (key, v) in [("aperture_radius", self.aperture_radius), ("focal_distance", self.focal_distance)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(format!("camera.{key}"), format!("{v} must be finite and > 0")));
            }
        }
        Ok(())
    }
}
