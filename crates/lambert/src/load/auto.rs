//! Automatic framing and lighting for bare model files, which usually bring neither.
//!
//! [`frame_bounds`] fits the bounding sphere of a box (centre c, radius r = |max − min| / 2)
//! into a 40° (vertical) perspective view: with the smaller half field of view
//! θ = min(20°, atan(aspect · tan 20°)), a sphere of radius r' is tangent to the view cone
//! from the distance d = r' / sin θ. The camera looks at c from the front-right-above
//! (direction [`VIEW_DIRECTION`] from c; +y up) with r' = [`FRAME_MARGIN`] · r, and
//! near = d − r', far = d + r', so everything in the sphere is between the planes.
//!
//! [`complete`] adds that camera (for the default 4:3 image) to a scene without cameras, and a
//! three-light rig to a scene without lights: a warm key light from the upper-left-front, a
//! dimmer cool fill from the opposite (right, lower) side and a weak ambient term.
//!
//! Degenerate input never panics: an empty box (no objects) is framed as the unit sphere at
//! the origin; a box of (nearly) zero size, such as a single point, as a sphere of radius 1
//! around its centre; non-finite boxes as the unit sphere at the origin.

use crate::camera::{Camera, Projection};
use crate::geometry::Aabb;
use crate::math::{Transform, Vec3};
use crate::scene::{Light, Scene};

/// Vertical field of view of the automatic camera, degrees.
pub const FOV_DEG: f32 = 40.0;
/// The aspect ratio [`complete`] frames for: the default 640 × 480 image.
pub const DEFAULT_ASPECT: f32 = 4.0 / 3.0;
/// The bounding sphere is enlarged by this factor so the model does not touch the image
/// border (and box corners lying on the sphere stay strictly inside the view).
pub const FRAME_MARGIN: f32 = 1.1;
/// Where the camera sits, seen from the centre: right (+x), above (+y), in front (+z).
pub const VIEW_DIRECTION: Vec3 = Vec3::new(0.5, 0.4, 1.0);
/// Below this radius, relative to the distance from the origin (and absolutely), a box
/// is treated as a single point: f32 positions are only about 1e-7 relative apart.
const DEGENERATE_RADIUS: f32 = 1e-6;

/// The (centre, radius) [`frame_bounds`] uses for a box; see the module docs for fallbacks.
pub fn bounding_sphere(bounds: Aabb) -> (Vec3, f32) {
    if bounds.is_empty() || !bounds.min.is_finite() || !bounds.max.is_finite() {
        return (Vec3::ZERO, 1.0);
    }
    let center = bounds.center();
    let radius = bounds.extent().length() * 0.5;
    // (Written so that a NaN radius also falls back.)
    if radius.partial_cmp(&(DEGENERATE_RADIUS * center.length().max(1.0))) != Some(std::cmp::Ordering::Greater) {
        return (center, 1.0);
    }
    (center, radius)
}

/// A perspective camera (`FOV_DEG` vertical) that sees the whole of `bounds` in an image of
/// the given aspect (width / height; non-positive or non-finite values mean
/// [`DEFAULT_ASPECT`]). See the module docs for the construction and the fallbacks.
pub fn frame_bounds(bounds: Aabb, aspect: f32) -> Camera {
    let aspect = if aspect.is_finite() && aspect > 0.0 { aspect } else { DEFAULT_ASPECT };
    let (center, radius) = bounding_sphere(bounds);
    let half_v = (FOV_DEG * 0.5).to_radians();
    let half_h = (aspect * half_v.tan()).atan();
    let r = radius * FRAME_MARGIN;
    let distance = r / half_v.min(half_h).sin();
    let eye = center + VIEW_DIRECTION.normalize() * distance;
    let projection = Projection::Perspective { vfov_deg: FOV_DEG, near: distance - r, far: distance + r };
    let mut camera = Camera::look_at(eye, center, Vec3::Y, projection).unwrap_or_else(|_| {
        // Unreachable in practice (the view direction is fixed and not parallel to +y); keep a
        // camera looking down −z from the same distance.
        Camera {
            name: String::new(),
            world_from_camera: Transform::translate(center + Vec3::Z * distance),
            projection,
            lens: None,
            shutter: crate::camera::Shutter::CLOSED,
            motion: None,
        }
    });
    camera.name = "auto".into();
    camera
}

/// The automatic light rig: key, fill and ambient.
pub fn default_lights() -> Vec<Light> {
    vec![
        // Key: from the upper-left-front, travelling right, down and back.
        Light::Directional {
            direction: Vec3::new(1.0, -1.2, -1.0).normalize(),
            color: Vec3::new(1.0, 0.95, 0.85),
            intensity: 0.9,
        },
        // Fill: from the right, lower, travelling left.
        Light::Directional {
            direction: Vec3::new(-1.0, 0.3, -0.6).normalize(),
            color: Vec3::new(0.8, 0.88, 1.0),
            intensity: 0.3,
        },
        Light::Ambient { color: Vec3::ONE, intensity: 0.12 },
    ]
}

/// Adds a framing camera (for [`DEFAULT_ASPECT`]) when the scene has no camera, and
/// `default_lights` when it has no light. Objects always have materials already (the
/// loaders add a default one).
pub fn complete(scene: &mut Scene) {
    if scene.cameras.is_empty() {
        scene.cameras.push(frame_bounds(scene.bounds(), DEFAULT_ASPECT));
    }
    if scene.lights.is_empty() {
        scene.lights = default_lights();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn corners(b: Aabb) -> Vec<Vec3> {
        (0..8)
            .map(|i| {
                Vec3::new(
                    if i & 1 == 0 { b.min.x } else { b.max.x },
                    if i & 2 == 0 { b.min.y } else { b.max.y },
                    if i & 4 == 0 { b.min.z } else { b.max.z },
                )
            })
            .collect()
    }

    fn sees(cam: &Camera, b: Aabb, aspect: f32) -> bool {
        let m = cam.clip_from_world(aspect);
        corners(b).into_iter().all(|p| {
            let c = m * p.extend(1.0);
            c.w > 0.0 && (c.truncate() / c.w).abs().max_element() < 1.0
        })
    }

    #[test]
    fn framed_boxes_are_inside_the_view_for_any_aspect() {
        let boxes = [
            Aabb { min: Vec3::new(-1.0, 0.0, -1.0), max: Vec3::new(1.0, 2.0, 1.0) },
            Aabb { min: Vec3::new(0.0, 0.0, 0.0), max: Vec3::new(556.0, 548.8, 559.2) },
            Aabb { min: Vec3::new(10.0, -3.0, 5.0), max: Vec3::new(10.03, -2.98, 5.01) },
            Aabb { min: Vec3::new(-5.0, 0.0, 0.0), max: Vec3::new(5.0, 0.0, 0.0) },
        ];
        for b in boxes {
            for aspect in [0.5, 1.0, DEFAULT_ASPECT, 16.0 / 9.0, 3.0] {
                let cam = frame_bounds(b, aspect);
                cam.projection.validate().unwrap();
                assert!(sees(&cam, b, aspect), "{b:?} at aspect {aspect}");
            }
        }
    }

    #[test]
    fn the_sphere_touches_the_limiting_side() {
        // Without the margin the sphere is tangent to the view: the centre's distance is r'/sin θ.
        let b = Aabb { min: Vec3::splat(-1.0), max: Vec3::splat(1.0) };
        let cam = frame_bounds(b, 1.0);
        let d = cam.eye().length();
        let r = 3f32.sqrt() * FRAME_MARGIN;
        assert!((d - r / 20f32.to_radians().sin()).abs() < 1e-4, "{d}");
        assert!(cam.forward().dot(-cam.eye().normalize()) > 0.9999);
        let eye = cam.eye();
        assert!(eye.x > 0.0 && eye.y > 0.0 && eye.z > 0.0, "front-right-above: {eye}");
    }

    #[test]
    fn degenerate_bounds_fall_back() {
        let cam = frame_bounds(Aabb::EMPTY, DEFAULT_ASPECT);
        cam.projection.validate().unwrap();
        assert!(sees(&cam, Aabb { min: Vec3::splat(-0.5), max: Vec3::splat(0.5) }, DEFAULT_ASPECT));
        let p = Vec3::new(3.0, 4.0, 5.0);
        let cam = frame_bounds(Aabb::from_points(&[p]), f32::NAN);
        cam.projection.validate().unwrap();
        assert!(sees(&cam, Aabb::from_points(&[p]), DEFAULT_ASPECT));
        let inf = Aabb { min: Vec3::splat(f32::NEG_INFINITY), max: Vec3::ONE };
        frame_bounds(inf, 1.0).projection.validate().unwrap();
    }

    #[test]
    fn complete_adds_only_what_is_missing() {
        let mut s = Scene::default();
        complete(&mut s);
        assert_eq!(s.cameras.len(), 1);
        let kinds: Vec<_> = s.lights.iter().map(Light::kind).collect();
        assert_eq!(kinds, ["directional", "directional", "ambient"]);
        s.lights.truncate(1);
        complete(&mut s);
        assert_eq!((s.cameras.len(), s.lights.len()), (1, 1));
    }
}
