//! Rays: p(t) = o + t d (notes: "General formula: p = o + td"), each at one instant of
//! the shutter (distributed ray tracing's motion blur: a ray sees every moving object and
//! the camera where they are at its `time`; secondary rays keep their primary ray's time).

use crate::math::Vec3;

/// A ray. `dir` is unit length for every ray the renderers make (the notes' sphere formula
/// assumes it), but the acceleration structures accept any non-zero direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Origin o.
    pub origin: Vec3,
    /// Direction d.
    pub dir: Vec3,
    /// The instant the ray travels at (the shutter's units, [`crate::camera::Shutter`]);
    /// moving objects are intersected where they are at this time.
    pub time: f32,
}

impl Ray {
    /// A ray from `origin` along `dir` at time 0.
    pub fn new(origin: Vec3, dir: Vec3) -> Self {
        Self { origin, dir, time: 0.0 }
    }

    /// A ray from `origin` along `dir` at `time`.
    pub fn with_time(origin: Vec3, dir: Vec3, time: f32) -> Self {
        Self { origin, dir, time }
    }

    /// The point o + t d.
    #[inline]
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.dir * t
    }
}
