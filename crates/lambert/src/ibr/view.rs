//! Viewing a panorama: any view direction and field of view from the capture point,
//! re-projected (the notes' image-based rendering: no geometry, a cost per output pixel of
//! one filtered lookup, whatever the scene).
//!
//! The pixel centre (x + ½, y + ½) of a W × H perspective view of vertical field of view
//! α looks along d_view = (x_e, y_e, −1) with x_e = (2(x + ½)/W − 1) tan(α/2) W/H and
//! y_e = (1 − 2(y + ½)/H) tan(α/2), the pinhole rays of the ray tracer's camera; the
//! view's rotation turns it into panorama space, d = R d_view, where the panorama is looked
//! up bilinearly ([`super::Source::sample`]: longitude seam wrapped, poles clamped, cube
//! edges continued).
//!
//! [`Orientation`] gives R from yaw, pitch and roll: R = R_y(−yaw) R_x(pitch) R_z(−roll),
//! so yaw turns the view to the right (towards longitude +yaw), pitch up (towards latitude
//! +pitch) and roll turns the view's up vector towards its right.

use super::Source;
use crate::camera::viewing;
use crate::image::Image;
use crate::math::{Mat3, Vec3};
use crate::{Error, Result};
use rayon::prelude::*;

/// A view direction in panorama space, degrees.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Orientation {
    /// Turn to the right (longitude), degrees.
    pub yaw_deg: f32,
    /// Turn up (latitude), degrees.
    pub pitch_deg: f32,
    /// Turn about the view axis (up towards right), degrees.
    pub roll_deg: f32,
}

impl Orientation {
    /// Yaw and pitch, no roll.
    pub fn new(yaw_deg: f32, pitch_deg: f32) -> Self {
        Self { yaw_deg, pitch_deg, roll_deg: 0.0 }
    }

    /// Panorama from view space: R = R_y(−yaw) R_x(pitch) R_z(−roll).
    pub fn pano_from_view(&self) -> Mat3 {
        Mat3::from_rotation_y(-self.yaw_deg.to_radians())
            * Mat3::from_rotation_x(self.pitch_deg.to_radians())
            * Mat3::from_rotation_z(-self.roll_deg.to_radians())
    }

    /// `count` views evenly spread round the horizon at `pitch_deg`, the first at yaw 0.
    pub fn ring(count: u32, pitch_deg: f32) -> Vec<Orientation> {
        (0..count).map(|i| Orientation::new(360.0 * i as f32 / count.max(1) as f32, pitch_deg)).collect()
    }
}

/// Panorama from view space for a view looking along panorama-space `direction` with up
/// vector `up` (a look-at from the capture point).
///
/// # Errors
/// A zero direction, or `up` parallel to it.
pub fn looking_at(direction: Vec3, up: Vec3) -> Result<Mat3> {
    let view_from_pano = viewing::look_at(Vec3::ZERO, direction, up)?;
    Ok(Mat3::from_mat4(view_from_pano.inverse_matrix()))
}

/// The W × H perspective view of vertical field of view `vfov_deg` through rotation
/// `pano_from_view`, re-projected from `source` (black where it has no pixels).
///
/// # Errors
/// A field of view outside (0°, 180°), a zero or oversized image.
pub fn reproject(source: &Source, pano_from_view: Mat3, vfov_deg: f32, width: u32, height: u32) -> Result<Image<Vec3>> {
    crate::image::check_size(width, height)?;
    if !(vfov_deg > 0.0 && vfov_deg < 180.0) {
        return Err(Error::invalid("fov", format!("{vfov_deg}° is not in (0, 180)")));
    }
    let top = (0.5 * vfov_deg.to_radians()).tan();
    let right = top * width as f32 / height as f32;
    let mut image = Image::new(width, height, Vec3::ZERO);
    image.pixels_mut().par_chunks_mut(width as usize).enumerate().for_each(|(y, row)| {
        let ye = top * (1.0 - 2.0 * (y as f32 + 0.5) / height as f32);
        for (x, px) in row.iter_mut().enumerate() {
            let xe = right * (2.0 * (x as f32 + 0.5) / width as f32 - 1.0);
            *px = source.sample(pano_from_view * Vec3::new(xe, ye, -1.0)).unwrap_or(Vec3::ZERO);
        }
    });
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yaw_turns_right_and_pitch_up() {
        let d = |o: Orientation| o.pano_from_view() * -Vec3::Z;
        assert!(d(Orientation::new(90.0, 0.0)).abs_diff_eq(Vec3::X, 1e-6));
        assert!(d(Orientation::new(0.0, 90.0)).abs_diff_eq(Vec3::Y, 1e-6));
        let rolled = Orientation { roll_deg: 90.0, ..Default::default() }.pano_from_view() * Vec3::Y;
        assert!(rolled.abs_diff_eq(Vec3::X, 1e-6), "up turns towards the right");
        let m = looking_at(Vec3::new(1.0, 0.0, 0.0), Vec3::Y).unwrap();
        assert!(m.abs_diff_eq(Orientation::new(90.0, 0.0).pano_from_view(), 1e-6));
        assert!(looking_at(Vec3::Y, Vec3::Y).is_err());
    }
}
