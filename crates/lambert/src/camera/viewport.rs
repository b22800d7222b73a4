//! The viewport mapping: NDC to window coordinates.
//!
//! x_w = (x_ndc + 1) / 2 · width, y_w = (1 − y_ndc) / 2 · height (row 0 at the top),
//! z_w = (z_ndc + 1) / 2. Pixel (i, j) covers [i, i+1) × [j, j+1); its centre is (i + ½, j + ½).

use crate::math::Vec3;

/// The window an image is rendered into.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viewport {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl Viewport {
    /// A viewport of `width × height` pixels.
    pub fn new(width: u32, height: u32) -> Self {
        Self { width, height }
    }

    /// width / height.
    pub fn aspect(&self) -> f32 {
        self.width as f32 / self.height as f32
    }

    /// Window coordinates of an NDC point.
    pub fn window_from_ndc(&self, ndc: Vec3) -> Vec3 {
        Vec3::new(
            (ndc.x + 1.0) * 0.5 * self.width as f32,
            (1.0 - ndc.y) * 0.5 * self.height as f32,
            (ndc.z + 1.0) * 0.5,
        )
    }

    /// NDC of a window point (the inverse of [`Viewport::window_from_ndc`]).
    pub fn ndc_from_window(&self, w: Vec3) -> Vec3 {
        Vec3::new(w.x / self.width as f32 * 2.0 - 1.0, 1.0 - w.y / self.height as f32 * 2.0, w.z * 2.0 - 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_and_round_trip() {
        let vp = Viewport::new(200, 100);
        assert_eq!(vp.window_from_ndc(Vec3::new(-1.0, 1.0, -1.0)), Vec3::new(0.0, 0.0, 0.0));
        assert_eq!(vp.window_from_ndc(Vec3::new(1.0, -1.0, 1.0)), Vec3::new(200.0, 100.0, 1.0));
        let p = Vec3::new(0.25, -0.5, 0.125);
        assert!((vp.ndc_from_window(vp.window_from_ndc(p)) - p).length() < 1e-6);
    }
}
