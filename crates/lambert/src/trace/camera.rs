//! Primary rays through the camera model of [`crate::camera`] (the rasterizer's).
//!
//! A window position (x, y) (pixels, (0, 0) the top-left corner, y down) has NDC
//! x_ndc = 2x/W − 1, y_ndc = 1 − 2y/H (the inverse of the viewport map). On the near plane
//! z_eye = −n the projection's bounds [l, r] × [b, t] map linearly to NDC, so the eye-space
//! point is x_e = ((r − l) x_ndc + r + l)/2, y_e = ((t − b) y_ndc + t + b)/2. Perspective
//! rays leave the eye through (x_e, y_e, −n); orthographic rays leave (x_e, y_e, 0) along
//! −z. Either way the ray through a pixel centre passes exactly through the point the
//! rasterizer projects to that centre. The ray's t range covers the view volume between the
//! near and far planes (the rasterizer clips there too).
//!
//! Ray differentials ([`CameraRays::differential`]): the exact derivatives of a primary
//! ray's origin and unit direction with respect to the window position, which
//! [`crate::trace::hit::Hit::differentials`] turns into texture footprints. x_e changes by
//! (r − l)/W per pixel and y_e by −(t − b)/H; a perspective ray's direction D = M·(x_e, y_e,
//! −n) changes by M·(∂x_e/∂x, 0, 0), and its unit direction d̂ = D/‖D‖ by
//! (∂D − d̂(d̂·∂D))/‖D‖; an orthographic ray's origin moves by as much and its direction stays.

use crate::camera::Camera;
use crate::geometry::Ray;
use crate::math::{Mat4, Vec3};
use crate::trace::hit::RayDifferential;

/// Generates primary rays for an image.
#[derive(Clone, Copy, Debug)]
pub struct CameraRays {
    world_from_camera: Mat4,
    bounds: [f32; 4],
    near: f32,
    far: f32,
    perspective: bool,
    width: f32,
    height: f32,
    lens: Option<crate::camera::ThinLens>,
}

impl CameraRays {
    /// For `camera` and an image of `width` × `height` pixels.
    pub fn new(camera: &Camera, width: u32, height: u32) -> Self {
        let aspect = width as f32 / height as f32;
        let (near, far) = camera.projection.near_far();
        Self {
            world_from_camera: camera.world_from_camera.matrix(),
            bounds: camera.projection.bounds(aspect),
            near,
            far,
            perspective: camera.projection.is_perspective(),
            width: width as f32,
            height: height as f32,
            lens: camera.lens.filter(|_| camera.projection.is_perspective()),
        }
    }

    /// Whether rays leave a lens rather than one point ([`CameraRays::lens_ray`]).
    pub fn has_lens(&self) -> bool {
        self.lens.is_some()
    }

    /// The ray through window position (x, y) leaving the lens at `disk` (a point of the
    /// unit disk, scaled by the aperture radius), towards where the pinhole ray meets the
    /// focal plane ([`crate::camera::lens`]); its range spans the near to the far plane as
    /// [`CameraRays::ray`]'s does. Without a lens, the pinhole ray.
    #[inline]
    pub fn lens_ray(&self, x: f32, y: f32, disk: crate::math::Vec2) -> (Ray, f32, f32) {
        let Some(lens) = self.lens else { return self.ray(x, y) };
        let [l, r, b, t] = self.bounds;
        let xe = ((r - l) * (2.0 * x / self.width - 1.0) + r + l) * 0.5;
        let ye = ((t - b) * (1.0 - 2.0 * y / self.height) + t + b) * 0.5;
        // The pinhole ray's point on the focal plane z = −F, and the lens point on z = 0.
        let focus = Vec3::new(xe, ye, -self.near) * (lens.focal_distance / self.near);
        let at = Vec3::new(disk.x * lens.aperture_radius, disk.y * lens.aperture_radius, 0.0);
        let d = focus - at;
        let dw = self.world_from_camera.transform_vector3(d);
        let len = dw.length();
        // d.z < 0: the parameter of the plane z = −n along d is n/(−d.z), times ‖M d‖ for a
        // unit direction.
        let per_depth = len / -d.z;
        let origin = self.world_from_camera.transform_point3(at);
        (Ray::new(origin, dw / len), self.near * per_depth, self.far * per_depth)
    }

    /// The unit-direction ray through window position (x, y) and its parameter range
    /// (tmin, tmax) between the near and far planes.
    #[inline]
    pub fn ray(&self, x: f32, y: f32) -> (Ray, f32, f32) {
        let [l, r, b, t] = self.bounds;
        let x_ndc = 2.0 * x / self.width - 1.0;
        let y_ndc = 1.0 - 2.0 * y / self.height;
        let xe = ((r - l) * x_ndc + r + l) * 0.5;
        let ye = ((t - b) * y_ndc + t + b) * 0.5;
        if self.perspective {
            let d = self.world_from_camera.transform_vector3(Vec3::new(xe, ye, -self.near));
            let len = d.length();
            let origin = self.world_from_camera.transform_point3(Vec3::ZERO);
            (Ray::new(origin, d / len), len, len * self.far / self.near)
        } else {
            let d = self.world_from_camera.transform_vector3(-Vec3::Z);
            let len = d.length();
            let origin = self.world_from_camera.transform_point3(Vec3::new(xe, ye, 0.0));
            (Ray::new(origin, d / len), self.near * len, self.far * len)
        }
    }

    /// The derivatives of [`CameraRays::ray`]'s origin and unit direction at window position
    /// (x, y) with respect to x and y.
    #[inline]
    pub fn differential(&self, x: f32, y: f32) -> RayDifferential {
        let [l, r, b, t] = self.bounds;
        let dxe = self.world_from_camera.transform_vector3(Vec3::new((r - l) / self.width, 0.0, 0.0));
        let dye = self.world_from_camera.transform_vector3(Vec3::new(0.0, -(t - b) / self.height, 0.0));
        if self.perspective {
            let x_ndc = 2.0 * x / self.width - 1.0;
            let y_ndc = 1.0 - 2.0 * y / self.height;
            let xe = ((r - l) * x_ndc + r + l) * 0.5;
            let ye = ((t - b) * y_ndc + t + b) * 0.5;
            let d = self.world_from_camera.transform_vector3(Vec3::new(xe, ye, -self.near));
            let len = d.length();
            let unit = d / len;
            let normalized = |dd: Vec3| (dd - unit * unit.dot(dd)) / len;
            RayDifferential { dodx: Vec3::ZERO, dddx: normalized(dxe), dody: Vec3::ZERO, dddy: normalized(dye) }
        } else {
            RayDifferential { dodx: dxe, dddx: Vec3::ZERO, dody: dye, dddy: Vec3::ZERO }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::{Projection, Viewport};

    #[test]
    fn rays_pass_through_the_points_that_project_to_the_pixel() {
        for projection in [
            Projection::Perspective { vfov_deg: 50.0, near: 0.2, far: 30.0 },
            Projection::Frustum { left: -0.1, right: 0.3, bottom: -0.05, top: 0.2, near: 0.2, far: 30.0 },
            Projection::Orthographic { half_height: 2.0, near: 0.5, far: 30.0 },
        ] {
            let cam = Camera::look_at(Vec3::new(1.0, 2.0, 6.0), Vec3::ZERO, Vec3::Y, projection).unwrap();
            let (w, h) = (64, 48);
            let rays = CameraRays::new(&cam, w, h);
            let clip_from_world = cam.clip_from_world(Viewport::new(w, h).aspect());
            for (px, py) in [(0.5f32, 0.5f32), (31.5, 20.5), (63.5, 47.5), (10.25, 40.75)] {
                let (ray, tmin, tmax) = rays.ray(px, py);
                for t in [tmin, 0.5 * (tmin + tmax), tmax] {
                    let c = clip_from_world * ray.at(t).extend(1.0);
                    let (x, y) = ((c.x / c.w + 1.0) * 0.5 * w as f32, (1.0 - c.y / c.w) * 0.5 * h as f32);
                    assert!((x - px).abs() < 2e-3 && (y - py).abs() < 2e-3, "{projection:?} {px},{py}: {x},{y}");
                }
                let z_ndc = |t: f32| {
                    let c = clip_from_world * ray.at(t).extend(1.0);
                    c.z / c.w
                };
                assert!((z_ndc(tmin) + 1.0).abs() < 1e-3 && (z_ndc(tmax) - 1.0).abs() < 1e-3);
            }
        }
    }
}
