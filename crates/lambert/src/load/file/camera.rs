//! `[[camera]]` tables. A camera is *placed* either by `eye`, `look_at`, `up` (the notes'
//! viewing transformation, [`crate::camera::viewing`]) or by a world-from-camera `pose`
//! matrix in OpenCV or OpenGL axes, and *projects* either with a `projection`
//! (perspective, frustum, orthographic, and the panoramas spherical and cylindrical, which
//! only the ray tracers render: [`crate::camera::panoramic`]) or with pinhole `intrinsics` (a K matrix, see
//! [`crate::camera::intrinsics`]), through a pinhole or a thin lens (`aperture_radius` or
//! `f_number`, `focal_distance`: the ray tracer's depth of field, [`crate::camera::lens`]).
//!
//! Motion blur: `shutter_open`, `shutter_close` (default 0, 0: no blur) and the camera's own
//! `motion = [{ time = 0, eye = [...], look_at = [...], up = [...] }, ...]` (the pose at each
//! key time; `up` defaults to the camera's). With `motion`, `eye` and `look_at` may be left
//! out (the first key's are used); `pose` cannot be combined with it.

use super::schema::At;
use super::schema::{CameraDef, CameraKeyDef, PoseConventionDef, ProjectionKind};
use super::{finite3, Builder};
use crate::camera::{Camera, Intrinsics, PoseConvention, Projection, Shutter, ThinLens};
use crate::math::{Keyframe, Mat3, Mat4, Motion, Vec3, Vec4};
use crate::Result;

/// Default vertical field of view, degrees.
pub(super) const DEFAULT_FOV_DEG: f32 = 45.0;
/// Default near plane distance.
pub(super) const DEFAULT_NEAR: f32 = 0.1;
/// Default far plane distance.
pub(super) const DEFAULT_FAR: f32 = 1000.0;
/// Default horizontal field of view of a cylindrical panorama, degrees (all the way round).
pub(super) const DEFAULT_HFOV_DEG: f32 = 360.0;
/// Default orthographic half height.
pub(super) const DEFAULT_HALF_HEIGHT: f32 = 1.0;
/// How far a pose's 3×3 part may be from a rotation (|RᵀR − I| per entry): loose enough for
/// poses printed with 4–5 digits, tight enough to catch a scale.
const POSE_ROTATION_TOLERANCE: f32 = 1e-3;

impl Builder<'_> {
    /// Adds every `[[camera]]`, in file order (the render setting `camera` indexes them).
    pub(super) fn cameras(&mut self, defs: &[At<CameraDef>]) -> Result<()> {
        for (i, def) in defs.iter().enumerate() {
            let span = def.span();
            let c = def.get_ref();
            let ctx = self.ctx;
            let label = match &c.name {
                Some(n) => format!("camera '{n}'"),
                None => format!("camera[{i}]"),
            };
            let err = |key: Option<&str>, msg: String| ctx.error(&span, key, &label, msg);
            let forbid = |keys: &[(&str, bool)], why: &str| -> Result<()> {
                match keys.iter().find(|(_, present)| *present) {
                    Some((k, _)) => Err(err(Some(k), format!("`{k}` cannot be used {why}"))),
                    None => Ok(()),
                }
            };
            let near = c.near.unwrap_or(DEFAULT_NEAR);
            let far = c.far.unwrap_or(DEFAULT_FAR);

            // Projection: `intrinsics` or `projection` + its parameters.
            let frustum_keys = [
                ("left", c.left.is_some()),
                ("right", c.right.is_some()),
                ("bottom", c.bottom.is_some()),
                ("top", c.top.is_some()),
            ];
            let projection = if let Some(k) = c.intrinsics {
                forbid(&[("projection", c.projection.is_some())], "with `intrinsics`")?;
                forbid(
                    &[("fov_deg", c.fov_deg.is_some()), ("half_height", c.half_height.is_some())],
                    "with `intrinsics`",
                )?;
                forbid(&frustum_keys, "with `intrinsics`")?;
                forbid(&[("hfov_deg", c.hfov_deg.is_some())], "with `intrinsics`")?;
                let intr =
                    Intrinsics::from_k([[k.fx, 0.0, k.cx], [0.0, k.fy, k.cy], [0.0, 0.0, 1.0]], k.width, k.height)
                        .map_err(|e| err(Some("intrinsics"), e.to_string()))?;
                intr.camera(Mat4::IDENTITY, PoseConvention::OpenGl, near, far)
                    .map_err(|e| err(Some("intrinsics"), e.to_string()))?
                    .projection
            } else {
                let kind = c.projection.unwrap_or(ProjectionKind::Perspective);
                if kind != ProjectionKind::Cylindrical {
                    forbid(&[("hfov_deg", c.hfov_deg.is_some())], "without projection \"cylindrical\"")?;
                }
                match kind {
                    ProjectionKind::Perspective => {
                        forbid(&frustum_keys, "with projection \"perspective\"")?;
                        forbid(&[("half_height", c.half_height.is_some())], "with projection \"perspective\"")?;
                        Projection::Perspective { vfov_deg: c.fov_deg.unwrap_or(DEFAULT_FOV_DEG), near, far }
                    }
                    ProjectionKind::Frustum => {
                        forbid(
                            &[("fov_deg", c.fov_deg.is_some()), ("half_height", c.half_height.is_some())],
                            "with projection \"frustum\"",
                        )?;
                        let need = |k: &str, v: Option<f32>| {
                            v.ok_or_else(|| err(Some("projection"), format!("projection \"frustum\" needs `{k}`")))
                        };
                        Projection::Frustum {
                            left: need("left", c.left)?,
                            right: need("right", c.right)?,
                            bottom: need("bottom", c.bottom)?,
                            top: need("top", c.top)?,
                            near,
                            far,
                        }
                    }
                    ProjectionKind::Orthographic => {
                        forbid(&frustum_keys, "with projection \"orthographic\"")?;
                        forbid(&[("fov_deg", c.fov_deg.is_some())], "with projection \"orthographic\"")?;
                        Projection::Orthographic {
                            half_height: c.half_height.unwrap_or(DEFAULT_HALF_HEIGHT),
                            near,
                            far,
                        }
                    }
                    ProjectionKind::Spherical | ProjectionKind::Cylindrical => {
                        let why = if kind == ProjectionKind::Spherical {
                            "with projection \"spherical\""
                        } else {
                            "with projection \"cylindrical\" (its vertical extent follows from the aspect ratio)"
                        };
                        forbid(&frustum_keys, why)?;
                        forbid(&[("fov_deg", c.fov_deg.is_some()), ("half_height", c.half_height.is_some())], why)?;
                        if kind == ProjectionKind::Spherical {
                            Projection::Spherical { near, far }
                        } else {
                            Projection::Cylindrical { hfov_deg: c.hfov_deg.unwrap_or(DEFAULT_HFOV_DEG), near, far }
                        }
                    }
                }
            };
            projection.validate().map_err(|e| {
                // The projection names its parameter as `camera.<key>`.
                let msg = e.to_string();
                let key = ["hfov_deg", "fov_deg", "near", "far", "half_height", "left", "right", "bottom", "top"]
                    .into_iter()
                    .find(|k| msg.contains(&format!("camera.{k}")));
                err(key.or(Some("projection")), msg)
            })?;

            // Placement: `pose` (+ `pose_convention`) or `eye` / `look_at` / `up`.
            let mut camera = if let Some(rows) = c.pose {
                forbid(
                    &[("eye", c.eye.is_some()), ("look_at", c.look_at.is_some()), ("up", c.up.is_some())],
                    "with `pose`",
                )?;
                let convention = c.pose_convention.ok_or_else(|| {
                    err(Some("pose"), "`pose` needs `pose_convention = \"opencv\"` or `\"opengl\"`".into())
                })?;
                let pose = Mat4::from_cols_array_2d(&rows).transpose();
                check_rigid(pose).map_err(|m| err(Some("pose"), m))?;
                let pose_gl = match convention {
                    PoseConventionDef::OpenGl => pose,
                    PoseConventionDef::OpenCv => pose * Mat4::from_diagonal(Vec4::new(1.0, -1.0, -1.0, 1.0)),
                };
                Camera::from_pose(pose_gl, projection).map_err(|e| err(Some("pose"), e.to_string()))?
            } else {
                forbid(&[("pose_convention", c.pose_convention.is_some())], "without `pose`")?;
                let first = c.motion.as_ref().and_then(|m| m.first());
                let eye = c.eye.or(first.map(|k| k.eye));
                let target = c.look_at.or(first.map(|k| k.look_at));
                let eye = eye.ok_or_else(|| err(None, "needs `eye` and `look_at` (or `pose`)".into()))?;
                let target = target.ok_or_else(|| err(None, "needs `look_at` (or `pose`)".into()))?;
                let eye = finite3(ctx, &span, "eye", &label, eye)?;
                let target = finite3(ctx, &span, "look_at", &label, target)?;
                let up = finite3(ctx, &span, "up", &label, c.up.unwrap_or([0.0, 1.0, 0.0]))?;
                Camera::look_at(eye, target, up, projection).map_err(|e| {
                    // The key the error is about: the one look_at names, else `look_at` for a
                    // missing view direction and `up` for a parallel up vector.
                    let named = match &e {
                        crate::Error::InvalidParameter { name, .. } => name.strip_prefix("camera."),
                        _ => None,
                    };
                    let key = match named {
                        Some("eye") => "eye",
                        Some("look_at") => "look_at",
                        _ if eye == target => "look_at",
                        _ => "up",
                    };
                    err(Some(key), e.to_string())
                })?
            };
            if c.motion.is_some() {
                forbid(&[("pose", c.pose.is_some())], "with `motion` (give `eye`, `look_at` in each key)")?;
            }
            camera.lens = lens(c, &camera, &err)?;
            camera.shutter = Shutter { open: c.shutter_open.unwrap_or(0.0), close: c.shutter_close.unwrap_or(0.0) };
            camera.shutter.validate().map_err(|e| {
                let key = if e.to_string().contains("shutter_open") { "shutter_open" } else { "shutter_close" };
                err(Some(key), e.to_string())
            })?;
            if let Some(keys) = &c.motion {
                let up = c.up.unwrap_or([0.0, 1.0, 0.0]);
                let m = camera_motion(keys, up).map_err(|(i, key, msg)| {
                    let key_label = format!("{label}.motion[{i}]");
                    ctx.error(&span, Some(key), &key_label, msg)
                })?;
                let m = Motion::new(&format!("{label}.motion"), m).map_err(|e| err(Some("motion"), e.to_string()))?;
                camera.world_from_camera = m.at(f32::NEG_INFINITY);
                camera.motion = Some(m);
            }
            camera.name = c.name.clone().unwrap_or_else(|| format!("camera{i}"));
            self.scene.cameras.push(camera);
        }
        Ok(())
    }
}

/// The keys of a camera's `motion` (world from camera at each key time); on error the key's
/// index, the field and the message.
fn camera_motion(keys: &[CameraKeyDef], up: [f32; 3]) -> std::result::Result<Vec<Keyframe>, (usize, &str, String)> {
    let mut out = Vec::with_capacity(keys.len());
    for (i, k) in keys.iter().enumerate() {
        let finite = |key: &'static str, v: [f32; 3]| {
            let v = Vec3::from(v);
            if v.is_finite() {
                Ok(v)
            } else {
                Err((i, key, format!("{v} is not finite")))
            }
        };
        let eye = finite("eye", k.eye)?;
        let target = finite("look_at", k.look_at)?;
        let up = finite("up", k.up.unwrap_or(up))?;
        let camera_from_world = crate::camera::viewing::look_at(eye, target, up)
            .map_err(|e| (i, if eye == target { "look_at" } else { "up" }, e.to_string()))?;
        out.push(Keyframe::from_matrix(k.time, camera_from_world.inverse_matrix()));
    }
    Ok(out)
}

/// Full-frame 35 mm film's height, in metres: the sensor `f_number` assumes when the camera
/// gives no `focal_length` (the focal length is then the one that gives its field of view).
const SENSOR_HEIGHT_M: f32 = 0.024;

/// The camera's thin lens: `aperture_radius`, or `f_number` (with `focal_length`, else the
/// focal length of the field of view on a 24 mm sensor in a scene in metres), focused at
/// `focal_distance` (default: the distance along the view axis to `look_at`).
fn lens(
    c: &CameraDef,
    camera: &Camera,
    err: &dyn Fn(Option<&str>, String) -> crate::Error,
) -> Result<Option<ThinLens>> {
    let (radius, n) = (c.aperture_radius, c.f_number);
    if radius.is_none() && n.is_none() {
        for (key, present) in
            [("focal_distance", c.focal_distance.is_some()), ("focal_length", c.focal_length.is_some())]
        {
            if present {
                return Err(err(Some(key), format!("`{key}` needs `aperture_radius` or `f_number`")));
            }
        }
        return Ok(None);
    }
    if radius.is_some() && n.is_some() {
        return Err(err(Some("f_number"), "give `aperture_radius` or `f_number`, not both".into()));
    }
    let Projection::Perspective { vfov_deg, .. } = camera.projection else {
        let key = if radius.is_some() { "aperture_radius" } else { "f_number" };
        return Err(err(Some(key), "a lens needs projection \"perspective\"".into()));
    };
    let focal_distance = match (c.focal_distance, c.look_at) {
        (Some(f), _) => f,
        (None, Some(target)) => (camera.camera_from_world().point(Vec3::from(target))).z.abs(),
        (None, None) => return Err(err(Some("focal_distance"), "a lens needs `focal_distance` (or `look_at`)".into())),
    };
    let lens = match (radius, n) {
        (Some(r), _) => ThinLens { aperture_radius: r, focal_distance },
        (None, Some(n)) => {
            if !(n.is_finite() && n > 0.0) {
                return Err(err(Some("f_number"), format!("{n} must be finite and > 0")));
            }
            let length = c.focal_length.unwrap_or(0.5 * SENSOR_HEIGHT_M / (0.5 * vfov_deg.to_radians()).tan());
            ThinLens::from_f_number(length, n, focal_distance)
        }
        (None, None) => unreachable!("checked above"),
    };
    lens.validate().map_err(|e| {
        let msg = e.to_string();
        let key = if msg.contains("focal_distance") {
            "focal_distance"
        } else if radius.is_some() {
            "aperture_radius"
        } else {
            "focal_length"
        };
        err(Some(key), msg)
    })?;
    Ok(Some(lens))
}

/// Checks that a pose is a rotation plus a translation (no scale, shear, mirror or
/// projective row), as a camera pose must be.
fn check_rigid(pose: Mat4) -> std::result::Result<(), String> {
    if !pose.is_finite() {
        return Err("pose is not finite".into());
    }
    if !pose.row(3).abs_diff_eq(Vec4::W, 1e-6) {
        return Err(format!("pose's last row must be [0, 0, 0, 1], not {}", pose.row(3)));
    }
    let r = Mat3::from_mat4(pose);
    let rtr = r.transpose() * r;
    if !rtr.abs_diff_eq(Mat3::IDENTITY, POSE_ROTATION_TOLERANCE) || r.determinant() < 0.0 {
        return Err("pose's upper 3×3 must be a rotation (orthonormal, determinant +1)".into());
    }
    Ok(())
}
