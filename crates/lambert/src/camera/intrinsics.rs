//! Pinhole intrinsics: cameras from and to a 3×3 K matrix and a pose.
//!
//! K = [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] in pixels, for an image `width × height`, with
//! the OpenCV pixel convention: pixel (0, 0) is the top-left pixel and its *centre* is at
//! (0, 0), so the image spans [−½, width − ½] × [−½, height − ½]. A point (x, y, z) in OpenCV
//! camera space (x right, y down, z forward) projects to (fx x/z + cx, fy y/z + cy).
//!
//! Lambert's cameras look down −z with y up (see [`crate::camera`]); the frustum at near
//! distance n is then
//! left = −(cx + ½) n/fx, right = (width − ½ − cx) n/fx,
//! top = (cy + ½) n/fy, bottom = −(height − ½ − cy) n/fy,
//! and the OpenGL pose is the OpenCV pose times diag(1, −1, −1).
//! Skew is not supported (`K[0][1]` must be 0).

use super::{Camera, Projection};
use crate::math::{Mat3, Mat4, Vec4};
use crate::{Error, Result};

/// Which axes a world-from-camera pose uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PoseConvention {
    /// x right, y down, z forward (OpenCV, COLMAP).
    OpenCv,
    /// x right, y up, z backward: the camera looks down −z (OpenGL, Blender, Lambert).
    OpenGl,
}

/// Pinhole intrinsics in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Intrinsics {
    /// Focal length in pixels along x.
    pub fx: f32,
    /// Focal length in pixels along y.
    pub fy: f32,
    /// Principal point x, pixels.
    pub cx: f32,
    /// Principal point y, pixels (from the top).
    pub cy: f32,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
}

fn cv_from_gl() -> Mat4 {
    Mat4::from_diagonal(Vec4::new(1.0, -1.0, -1.0, 1.0))
}

impl Intrinsics {
    /// Intrinsics from a K matrix given row by row.
    ///
    /// # Errors
    /// When K has skew, a non-unit last row, or non-positive focal lengths.
    pub fn from_k(k: [[f32; 3]; 3], width: u32, height: u32) -> Result<Self> {
        if k[0][1] != 0.0 || k[1][0] != 0.0 || k[2] != [0.0, 0.0, 1.0] {
            return Err(Error::invalid("K", "expected [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (no skew)"));
        }
        let i = Self { fx: k[0][0], fy: k[1][1], cx: k[0][2], cy: k[1][2], width, height };
        if !(i.fx > 0.0 && i.fy > 0.0 && i.fx.is_finite() && i.fy.is_finite() && i.cx.is_finite() && i.cy.is_finite()) {
            return Err(Error::invalid("K", "focal lengths must be positive and all entries finite"));
        }
        if width == 0 || height == 0 {
            return Err(Error::invalid("K", "image size must be non-zero"));
        }
        Ok(i)
    }

    /// K, row by row.
    pub fn k(&self) -> [[f32; 3]; 3] {
        [[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]]
    }

    /// A camera with these intrinsics, a world-from-camera pose in `convention`, and
    /// near/far planes.
    ///
    /// # Errors
    /// When the pose is singular or near/far are invalid.
    pub fn camera(&self, world_from_camera: Mat4, convention: PoseConvention, near: f32, far: f32) -> Result<Camera> {
        let pose_gl = match convention {
            PoseConvention::OpenGl => world_from_camera,
            PoseConvention::OpenCv => world_from_camera * cv_from_gl(),
        };
        let (w, h) = (self.width as f32, self.height as f32);
        let projection = Projection::Frustum {
            left: -(self.cx + 0.5) * near / self.fx,
            right: (w - 0.5 - self.cx) * near / self.fx,
            top: (self.cy + 0.5) * near / self.fy,
            bottom: -(h - 0.5 - self.cy) * near / self.fy,
            near,
            far,
        };
        projection.validate()?;
        Camera::from_pose(pose_gl, projection)
    }

    /// The intrinsics and pose (in `convention`) of a perspective camera rendered at
    /// `width × height`.
    ///
    /// # Errors
    /// For an orthographic camera, which has no pinhole intrinsics.
    pub fn from_camera(camera: &Camera, width: u32, height: u32, convention: PoseConvention) -> Result<(Self, Mat4)> {
        if !camera.projection.is_perspective() {
            return Err(Error::invalid("camera", "an orthographic camera has no pinhole intrinsics"));
        }
        let (w, h) = (width as f32, height as f32);
        let [l, r, b, t] = camera.projection.bounds(w / h);
        let (n, _) = camera.projection.near_far();
        let fx = w * n / (r - l);
        let fy = h * n / (t - b);
        let intr = Self { fx, fy, cx: -l * fx / n - 0.5, cy: t * fy / n - 0.5, width, height };
        let pose_gl = camera.world_from_camera.matrix();
        let pose = match convention {
            PoseConvention::OpenGl => pose_gl,
            PoseConvention::OpenCv => pose_gl * cv_from_gl(),
        };
        Ok((intr, pose))
    }

    /// Projects a point in OpenCV camera space to pixel coordinates, K (x/z, y/z, 1).
    pub fn project_cv(&self, p: glam::Vec3) -> glam::Vec2 {
        let k = Mat3::from_cols_array_2d(&self.k()).transpose();
        let q = k * (p / p.z);
        q.truncate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Viewport;
    use crate::math::{Vec2, Vec3};

    fn intr() -> Intrinsics {
        Intrinsics::from_k([[500.0, 0.0, 310.0], [0.0, 480.0, 250.0], [0.0, 0.0, 1.0]], 640, 480).unwrap()
    }

    fn pose() -> Mat4 {
        Mat4::from_rotation_translation(
            glam::Quat::from_euler(glam::EulerRot::YXZ, 0.3, -0.2, 0.1),
            Vec3::new(1.0, 2.0, -3.0),
        )
    }

    #[test]
    fn round_trip_in_both_conventions() {
        for conv in [PoseConvention::OpenCv, PoseConvention::OpenGl] {
            let cam = intr().camera(pose(), conv, 0.1, 100.0).unwrap();
            let (back, p) = Intrinsics::from_camera(&cam, 640, 480, conv).unwrap();
            for (a, b) in [(back.fx, 500.0), (back.fy, 480.0), (back.cx, 310.0), (back.cy, 250.0)] {
                assert!((a - b).abs() < 1e-2, "{a} vs {b}");
            }
            assert!(p.abs_diff_eq(pose(), 1e-5));
        }
    }

    #[test]
    fn projection_agrees_with_opencv_pixels() {
        let i = intr();
        let cam = i.camera(Mat4::IDENTITY, PoseConvention::OpenCv, 0.1, 100.0).unwrap();
        let vp = Viewport::new(640, 480);
        let m = cam.clip_from_world(vp.aspect());
        // A point in OpenCV camera space (identity pose: world = camera).
        let p_cv = Vec3::new(0.4, -0.3, 2.5);
        let px = i.project_cv(p_cv);
        let c = m * p_cv.extend(1.0);
        let win = vp.window_from_ndc(c.truncate() / c.w);
        // Lambert's window coordinates put pixel centres at +½.
        assert!((Vec2::new(win.x - 0.5, win.y - 0.5) - px).length() < 1e-2, "{win} vs {px}");
    }

    #[test]
    fn skew_is_refused() {
        assert!(Intrinsics::from_k([[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], 2, 2).is_err());
    }
}
