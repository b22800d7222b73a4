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
//!
//! Panoramic cameras ([`crate::camera::panoramic`]): the ray through window position (x, y)
//! leaves the eye along the panorama's direction at (u, v) = (x/W, y/H), its range the near
//! to the far distance along the ray; its differentials are the mapping's derivatives over
//! W and H. [`CameraRays::connect`] inverts the mapping, and the importance there is
//! W·H / (dω/du dv · d²): one pixel's share of the window over the solid angle the pixel
//! subtends, per unit area at distance d.

use crate::camera::{Camera, Panorama, Shutter};
use crate::geometry::Ray;
use crate::math::{Mat4, Motion, Vec2, Vec3};
use crate::sampling::Sampler;
use crate::trace::hit::RayDifferential;

/// Generates primary rays for an image.
#[derive(Clone, Debug)]
pub struct CameraRays {
    world_from_camera: Mat4,
    camera_from_world: Mat4,
    bounds: [f32; 4],
    near: f32,
    far: f32,
    perspective: bool,
    /// The mapping of a panoramic camera (then `bounds` and `perspective` are unused).
    panorama: Option<Panorama>,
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
            camera_from_world: camera.world_from_camera_at(camera.shutter.open).inverse_matrix(),
            bounds: camera.projection.bounds(aspect),
            near,
            far,
            perspective: camera.projection.is_perspective(),
            panorama: Panorama::new(&camera.projection, aspect),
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

    /// Whether the camera is panoramic (its rays fan over more than a frustum: no packets).
    pub fn is_panoramic(&self) -> bool {
        self.panorama.is_some()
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
        if let Some(p) = self.panorama {
            let d = world_from_camera.transform_vector3(p.direction(x / self.width, y / self.height));
            let len = d.length();
            let origin = world_from_camera.transform_point3(Vec3::ZERO);
            return (Ray::new(origin, d / len), self.near * len, self.far * len);
        }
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
        if let Some(p) = self.panorama {
            let (du, dv) = p.derivatives(x / self.width, y / self.height);
            let m = &self.world_from_camera;
            let (dddx, dddy) = (m.transform_vector3(du / self.width), m.transform_vector3(dv / self.height));
            return RayDifferential { dodx: Vec3::ZERO, dddx, dody: Vec3::ZERO, dddy };
        }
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

/// A point of the scene joined to the eye (light tracing: [`CameraRays::connect`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EyeConnection {
    /// The window position whose camera ray reaches the point (pixels, y down).
    pub raster: [f32; 2],
    /// Unit direction from the point to the eye (the lens point).
    pub to_eye: Vec3,
    /// Distance from the point to the eye.
    pub distance: f32,
    /// How far from the point towards the eye the view volume reaches (to the near plane):
    /// the part of the segment that must be clear for the eye to see the point.
    pub span: f32,
    /// The camera's importance per unit area at the point, without the point's own cosine:
    /// a surface point x of outgoing radiance L towards the eye adds
    /// L |n̂·ω_eye| × `importance` to the mean over one pixel of the window positions that see
    /// it (n²/(a_pix cos³θ d²) for a perspective camera, 1/a_pix for an orthographic one;
    /// a_pix a pixel's area on the near plane, n its distance, θ the angle of the ray from the
    /// axis).
    pub importance: f32,
    /// The solid angle the lens subtends at the point (π ρ² cos θ / d² for aperture radius
    /// ρ, 0 for a pinhole): the chance that a direction drawn with density p there enters the
    /// lens is p × this, as forward ray tracing without connections would have to find it.
    pub lens_solid_angle: f32,
}

impl CameraRays {
    /// The connection of world point `point` to the eye at time `time`, through the lens at
    /// `lens_u` (uniform numbers, for a camera with a lens): where its ray lands on the window
    /// and the camera's importance there; `None` when no camera ray between the near and far
    /// planes of the window, grown by `margin` pixels on every side (a reconstruction filter's
    /// reach beyond the border pixels), reaches it.
    ///
    /// A thin lens's ray from lens point L through the point meets the focal plane at q, and
    /// the window position is the pinhole projection of q (the inverse of
    /// [`CameraRays::lens_ray`]). With p the near-plane point of a pixel, dp = n² dω / cos³θ
    /// for the rays of one lens point, pinhole or not, so the importance has the same form
    /// (pbrt-v4's `PerspectiveCamera::We` over `PdfWi`). A panoramic camera's window
    /// position is its mapping's inverse, and its importance W·H / (dω/du dv · d²) (the
    /// module docs).
    pub fn connect(&self, point: Vec3, time: f32, lens_u: Vec2, margin: f32) -> Option<EyeConnection> {
        let (m, pc) = match &self.motion {
            Some(motion) => {
                let pose = motion.at(time);
                (pose.matrix(), pose.inverse_matrix().transform_point3(point))
            }
            None => (self.world_from_camera, self.camera_from_world.transform_point3(point)),
        };
        if let Some(p) = self.panorama {
            return self.connect_panorama(p, &m, point, pc, margin);
        }
        if !(-pc.z >= self.near && -pc.z <= self.far) {
            return None;
        }
        let [l, r, b, t] = self.bounds;
        let a_pix = (r - l) * (t - b) / (self.width * self.height);
        let (xe, ye, eye, depth, importance, lens_solid_angle) = if self.perspective {
            let (lens_point, focal) = match self.lens {
                Some(lens) => {
                    let d = crate::sampling::warp::disk(lens_u) * lens.aperture_radius;
                    (Vec3::new(d.x, d.y, 0.0), lens.focal_distance)
                }
                None => (Vec3::ZERO, self.near),
            };
            let dc = pc - lens_point;
            // The ray from the lens point through the point meets the focal plane z = −F at q.
            let q = lens_point + dc * (focal / -dc.z);
            let (xe, ye) = (q.x * self.near / focal, q.y * self.near / focal);
            let cos = -dc.z / dc.length();
            let eye = m.transform_point3(lens_point);
            let d2 = (eye - point).length_squared();
            let importance = self.near * self.near / (a_pix * cos * cos * cos * d2);
            let lens = self.lens.map_or(0.0, |lens| std::f32::consts::PI * lens.aperture_radius.powi(2) * cos / d2);
            (xe, ye, eye, -dc.z, importance, lens)
        } else {
            (pc.x, pc.y, m.transform_point3(Vec3::new(pc.x, pc.y, 0.0)), -pc.z, 1.0 / a_pix, 0.0)
        };
        let x = ((2.0 * xe - r - l) / (r - l) + 1.0) * 0.5 * self.width;
        let y = (1.0 - (2.0 * ye - t - b) / (t - b)) * 0.5 * self.height;
        if !(x >= -margin && x < self.width + margin && y >= -margin && y < self.height + margin) {
            return None;
        }
        let to = eye - point;
        let distance = to.length();
        if !(distance > 0.0 && importance.is_finite()) {
            return None;
        }
        // The near plane is at depth n of the point's depth along the segment.
        let span = distance * (1.0 - self.near / depth);
        Some(EyeConnection { raster: [x, y], to_eye: to / distance, distance, span, importance, lens_solid_angle })
    }

    /// [`CameraRays::connect`] for a panoramic camera, `pc` the point in camera space.
    fn connect_panorama(&self, p: Panorama, m: &Mat4, point: Vec3, pc: Vec3, margin: f32) -> Option<EyeConnection> {
        let range = pc.length();
        if !(range >= self.near && range <= self.far) {
            return None;
        }
        let [u, v] = p.window(pc)?;
        let (x, y) = (u * self.width, v * self.height);
        if !(x >= -margin && x < self.width + margin && y >= -margin && y < self.height + margin) {
            return None;
        }
        let eye = m.transform_point3(Vec3::ZERO);
        let to = eye - point;
        let distance = to.length();
        let importance = self.width * self.height / (p.solid_angle_density(pc / range) * distance * distance);
        if !(distance > 0.0 && importance.is_finite()) {
            return None;
        }
        let span = distance * (1.0 - self.near / range);
        Some(EyeConnection { raster: [x, y], to_eye: to / distance, distance, span, importance, lens_solid_angle: 0.0 })
    }

    /// The camera's time for the uniform number `u`: lerp(open, close, u) of its shutter.
    #[inline]
    pub fn time_at(&self, u: f32) -> f32 {
        if self.shutter.is_open() {
            self.shutter.time(u)
        } else {
            self.shutter.open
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
    fn connections_invert_the_camera_rays() {
        let lens = crate::camera::ThinLens { aperture_radius: 0.05, focal_distance: 4.0 };
        for (projection, lens) in [
            (Projection::Perspective { vfov_deg: 50.0, near: 0.2, far: 30.0 }, None),
            (Projection::Perspective { vfov_deg: 40.0, near: 0.1, far: 30.0 }, Some(lens)),
            (Projection::Frustum { left: -0.1, right: 0.3, bottom: -0.05, top: 0.2, near: 0.2, far: 30.0 }, None),
            (Projection::Orthographic { half_height: 2.0, near: 0.5, far: 30.0 }, None),
        ] {
            let mut cam = Camera::look_at(Vec3::new(1.0, 2.0, 6.0), Vec3::ZERO, Vec3::Y, projection).unwrap();
            cam.lens = lens;
            let rays = CameraRays::new(&cam, 64, 48);
            for (px, py) in [(0.5f32, 0.5f32), (31.5, 20.5), (63.5, 47.5), (10.25, 40.75)] {
                let disk = crate::sampling::warp::disk(Vec2::new(0.3, 0.8));
                let (ray, tmin, tmax) = rays.lens_ray(px, py, disk);
                for t in [tmin * 1.01, 0.5 * (tmin + tmax), tmax * 0.99] {
                    let c = rays.connect(ray.at(t), 0.0, Vec2::new(0.3, 0.8), 0.0).expect("seen");
                    let [x, y] = c.raster;
                    assert!((x - px).abs() < 3e-3 && (y - py).abs() < 3e-3, "{projection:?}: {x},{y} vs {px},{py}");
                    assert!((c.to_eye + ray.dir).length() < 1e-3, "{:?} vs {:?}", c.to_eye, ray.dir);
                }
            }
            assert!(rays.connect(Vec3::new(1.0, 2.0, 7.0), 0.0, Vec2::splat(0.5), 0.0).is_none(), "behind the eye");
        }
    }

    #[test]
    fn connections_invert_the_panoramic_rays() {
        for projection in [
            Projection::Spherical { near: 0.2, far: 30.0 },
            Projection::Cylindrical { hfov_deg: 360.0, near: 0.2, far: 30.0 },
            Projection::Cylindrical { hfov_deg: 150.0, near: 0.2, far: 30.0 },
        ] {
            let cam = Camera::look_at(Vec3::new(1.0, 2.0, 6.0), Vec3::ZERO, Vec3::Y, projection).unwrap();
            let rays = CameraRays::new(&cam, 64, 32);
            for (px, py) in [(0.5f32, 0.5f32), (31.5, 20.5), (63.5, 31.5), (10.25, 2.75), (47.0, 16.0)] {
                let (ray, tmin, tmax) = rays.ray(px, py);
                assert!((tmin - 0.2).abs() < 1e-5 && (tmax - 30.0).abs() < 1e-3);
                for t in [tmin * 1.01, 0.5 * (tmin + tmax), tmax * 0.99] {
                    let c = rays.connect(ray.at(t), 0.0, Vec2::ZERO, 0.0).expect("seen");
                    let [x, y] = c.raster;
                    assert!((x - px).abs() < 3e-3 && (y - py).abs() < 3e-3, "{projection:?}: {x},{y} vs {px},{py}");
                    assert!((c.to_eye + ray.dir).length() < 1e-3);
                    assert!((c.span - (t - tmin)).abs() < 1e-3 * t, "{} vs {}", c.span, t - tmin);
                }
            }
            assert!(rays.connect(Vec3::new(1.0, 2.0, 6.1), 0.0, Vec2::ZERO, 0.0).is_none(), "nearer than near");
        }
    }

    #[test]
    fn spherical_importance_integrates_to_the_pixel_count() {
        // ∫ W cos dA over a sphere about the eye (cos = 1): every pixel's window mean is
        // 1, so the whole window sums to W·H. Points spread evenly (a Fibonacci lattice),
        // independent of the equirectangular mapping.
        let cam =
            Camera::look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y, Projection::Spherical { near: 0.1, far: 100.0 }).unwrap();
        let (w, h) = (40u32, 20u32);
        let rays = CameraRays::new(&cam, w, h);
        let (n, radius) = (200_000, 3.0f32);
        let cell = 4.0 * std::f64::consts::PI * f64::from(radius * radius) / n as f64;
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        let mut sum = 0.0f64;
        for i in 0..n {
            let z = 1.0 - (i as f64 + 0.5) * 2.0 / n as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = golden * i as f64;
            let p = Vec3::new((r * phi.cos()) as f32, z as f32, (r * phi.sin()) as f32) * radius;
            let c = rays.connect(p, 0.0, Vec2::ZERO, 0.0).expect("every direction is seen");
            sum += f64::from(c.importance) * cell;
        }
        assert!((sum / f64::from(w * h) - 1.0).abs() < 1e-3, "{}", sum / f64::from(w * h));
    }

    #[test]
    fn importance_integrates_to_one_over_the_window() {
        // ∫ W dA over a plane facing the camera, W = importance × cos: the mean over the
        // pixels of 1 per pixel, so the whole window sums to the pixel count.
        let cam = Camera::look_at(
            Vec3::ZERO,
            -Vec3::Z,
            Vec3::Y,
            Projection::Perspective { vfov_deg: 60.0, near: 0.1, far: 100.0 },
        )
        .unwrap();
        let (w, h) = (32u32, 24u32);
        let rays = CameraRays::new(&cam, w, h);
        // The plane z = −5, sampled over a square larger than the view.
        let (half, n) = (10.0f32, 800);
        let cell = (2.0 * half / n as f32).powi(2);
        let mut sum = 0.0f64;
        for i in 0..n {
            for j in 0..n {
                let p = Vec3::new(
                    -half + (i as f32 + 0.5) * 2.0 * half / n as f32,
                    -half + (j as f32 + 0.5) * 2.0 * half / n as f32,
                    -5.0,
                );
                if let Some(c) = rays.connect(p, 0.0, Vec2::ZERO, 0.0) {
                    sum += f64::from(c.importance * c.to_eye.z.abs() * cell);
                }
            }
        }
        let pixels = f64::from(w * h);
        assert!((sum / pixels - 1.0).abs() < 0.01, "{}", sum / pixels);
    }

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
