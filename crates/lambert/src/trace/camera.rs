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
//!
//! Motion blur ([`CameraRays::sample`]): each camera sample travels at the time
//! t = lerp(open, close, u) of the camera's [`crate::camera::Shutter`], u the sample's
//! Owen-scrambled Sobol value in [`crate::sampling::dimension::TIME`] (a pure function of
//! the seed, the pixel and the sample index); a moving camera's rays leave from its pose at
//! t ([`Camera::world_from_camera_at`]). Differentials use the pose at the shutter's opening.

use crate::camera::{Camera, Shutter};
use crate::geometry::Ray;
use crate::math::{Mat4, Motion, Vec2, Vec3};
use crate::sampling::Sampler;
use crate::trace::hit::RayDifferential;

/// Generates primary rays for an image.
#[derive(Clone, Debug)]
pub struct CameraRays {
    world_from_camera: Mat4,
    bounds: [f32; 4],
    near: f32,
    far: f32,
    perspective: bool,
    width: f32,
    height: f32,
    lens: Option<crate::camera::ThinLens>,
    shutter: Shutter,
    /// The camera's keyframes, when it moves while the shutter is open.
    motion: Option<Motion>,
}

impl CameraRays {
    /// For `camera` and an image of `width` × `height` pixels.
    pub fn new(camera: &Camera, width: u32, height: u32) -> Self {
        let aspect = width as f32 / height as f32;
        let (near, far) = camera.projection.near_far();
        Self {
            world_from_camera: camera.world_from_camera_at(camera.shutter.open).matrix(),
            bounds: camera.projection.bounds(aspect),
            near,
            far,
            perspective: camera.projection.is_perspective(),
            width: width as f32,
            height: height as f32,
            lens: camera.lens.filter(|_| camera.projection.is_perspective()),
            shutter: camera.shutter,
            motion: camera.motion.clone().filter(|_| camera.moves()),
        }
    }

    /// Whether the camera moves while the shutter is open: its rays then leave from
    /// different points (no frustum packets).
    pub fn moves(&self) -> bool {
        self.motion.is_some()
    }

    /// The time of camera sample `index` of `pixel`: lerp(open, close, u), u the sample's
    /// Sobol value in dimension [`crate::sampling::dimension::TIME`]; the opening time for
    /// an instantaneous shutter.
    #[inline]
    pub fn time(&self, sampler: Sampler, seed: u64, pixel: [u32; 2], index: u32) -> f32 {
        if !self.shutter.is_open() {
            return self.shutter.open;
        }
        self.shutter.time(sampler.sample(seed, pixel, index, crate::sampling::dimension::TIME))
    }

    /// Camera sample `index` of `pixel` at window position `at`: the ray at the sample's
    /// time ([`CameraRays::time`]), from the camera's pose then, through the lens point of
    /// the sample when the camera has a lens, and its parameter range (near to far plane).
    #[inline]
    pub fn sample(&self, sampler: Sampler, seed: u64, pixel: [u32; 2], index: u32, at: [f32; 2]) -> (Ray, f32, f32) {
        let time = self.time(sampler, seed, pixel, index);
        let moved;
        let m = match &self.motion {
            Some(motion) => {
                moved = motion.at(time).matrix();
                &moved
            }
            None => &self.world_from_camera,
        };
        let (ray, tmin, tmax) = match self.lens {
            Some(_) => self.through_lens(m, at[0], at[1], lens_sample(sampler, seed, pixel, index)),
            None => self.pinhole(m, at[0], at[1]),
        };
        (Ray::with_time(ray.origin, ray.dir, time), tmin, tmax)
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
    pub fn lens_ray(&self, x: f32, y: f32, disk: Vec2) -> (Ray, f32, f32) {
        self.through_lens(&self.world_from_camera, x, y, disk)
    }

    /// [`CameraRays::lens_ray`] from the pose `world_from_camera`.
    #[inline]
    fn through_lens(&self, world_from_camera: &Mat4, x: f32, y: f32, disk: Vec2) -> (Ray, f32, f32) {
        let Some(lens) = self.lens else { return self.pinhole(world_from_camera, x, y) };
        let [l, r, b, t] = self.bounds;
        let xe = ((r - l) * (2.0 * x / self.width - 1.0) + r + l) * 0.5;
        let ye = ((t - b) * (1.0 - 2.0 * y / self.height) + t + b) * 0.5;
        // The pinhole ray's point on the focal plane z = −F, and the lens point on z = 0.
        let focus = Vec3::new(xe, ye, -self.near) * (lens.focal_distance / self.near);
        let at = Vec3::new(disk.x * lens.aperture_radius, disk.y * lens.aperture_radius, 0.0);
        let d = focus - at;
        let dw = world_from_camera.transform_vector3(d);
        let len = dw.length();
        // d.z < 0: the parameter of the plane z = −n along d is n/(−d.z), times ‖M d‖ for a
        // unit direction.
        let per_depth = len / -d.z;
        let origin = world_from_camera.transform_point3(at);
        (Ray::new(origin, dw / len), self.near * per_depth, self.far * per_depth)
    }

    /// The unit-direction ray through window position (x, y) and its parameter range
    /// (tmin, tmax) between the near and far planes.
    #[inline]
    pub fn ray(&self, x: f32, y: f32) -> (Ray, f32, f32) {
        self.pinhole(&self.world_from_camera, x, y)
    }

    /// [`CameraRays::ray`] from the pose `world_from_camera`.
    #[inline]
    fn pinhole(&self, world_from_camera: &Mat4, x: f32, y: f32) -> (Ray, f32, f32) {
        let [l, r, b, t] = self.bounds;
        let x_ndc = 2.0 * x / self.width - 1.0;
        let y_ndc = 1.0 - 2.0 * y / self.height;
        let xe = ((r - l) * x_ndc + r + l) * 0.5;
        let ye = ((t - b) * y_ndc + t + b) * 0.5;
        if self.perspective {
            let d = world_from_camera.transform_vector3(Vec3::new(xe, ye, -self.near));
            let len = d.length();
            let origin = world_from_camera.transform_point3(Vec3::ZERO);
            (Ray::new(origin, d / len), len, len * self.far / self.near)
        } else {
            let d = world_from_camera.transform_vector3(-Vec3::Z);
            let len = d.length();
            let origin = world_from_camera.transform_point3(Vec3::new(xe, ye, 0.0));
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

/// The lens point (on the unit disk) of sample `s` of pixel (x, y): the sampler's values in
/// dimensions [`crate::sampling::dimension::LENS`] (a pure function of the seed, the pixel
/// and the sample index; with the default Sobol sampler well stratified over a pixel's
/// samples: the notes' jittered lens point), mapped to the disk by the concentric map.
#[inline]
fn lens_sample(sampler: Sampler, seed: u64, pixel: [u32; 2], s: u32) -> Vec2 {
    crate::sampling::warp::disk(sampler.sample_2d(seed, pixel, s, crate::sampling::dimension::LENS))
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
