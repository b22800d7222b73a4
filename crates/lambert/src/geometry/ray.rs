//! Rays: p(t) = o + t d (notes: "General formula: p = o + td").

use crate::math::Vec3;

/// A ray. `dir` is unit length for every ray the renderers make (the notes' sphere formula
/// assumes it), but the acceleration structures accept any non-zero direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Origin o.
    pub origin: Vec3,
    /// Direction d.
    pub dir: Vec3,
}

impl Ray {
    /// A ray from `origin` along `dir`.
    pub fn new(origin: Vec3, dir: Vec3) -> Self {
        Self { origin, dir }
    }

    /// The point o + t d.
    #[inline]
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.dir * t
    }
}
