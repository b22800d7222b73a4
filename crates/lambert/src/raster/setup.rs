//! What the stages share: the window-space vertex ([`ScreenVertex`]) the vertex stage
//! produces and the triangle and tile stages consume, the per-object scan-conversion
//! settings ([`DrawRaster`]), the range of sample offsets within a pixel ([`SampleSpan`]),
//! the clipped-triangle flag of triangle references ([`CLIPPED_FLAG`]), and the triangle
//! setup both the binner and the scan converter run: the signed window area
//! ([`signed_area2`]), the facing ([`is_front`]) and the covered pixel rectangle
//! ([`pixel_bounds`]).
//!
//! It depends only on [`super::edge`] (the fixed-point grid), so the stages above it
//! ([`super::vertex`], [`super::bin`], [`super::tile`], [`super::shade`]) form no cycle.

use super::edge::{FIXED_ONE, SUBPIXEL_BITS};

/// Flag in a triangle reference: the reference is to
/// [`Item::clipped`](super::bin::Item::clipped).
pub const CLIPPED_FLAG: u32 = 1 << 30;

/// A vertex after the viewport transform: fixed-point window x, y (and their unsnapped
/// values), window depth, 1/w.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ScreenVertex {
    /// x, fixed point (see [`super::edge::SUBPIXEL_BITS`]).
    pub x: i32,
    /// y, fixed point, pointing down.
    pub y: i32,
    /// x in pixels before snapping (for the depth plane).
    pub fx: f32,
    /// y in pixels before snapping.
    pub fy: f32,
    /// Window depth z_w = (z_ndc + 1)/2 (with reversed-z: z_r = 1 − z_w, see
    /// [`super::zbuffer`]).
    pub z: f32,
    /// 1/w, for perspective-correct interpolation.
    pub inv_w: f32,
}

/// What the scan converter needs of a triangle's object.
#[derive(Clone, Copy, Debug)]
pub struct DrawRaster {
    /// Whether counter-clockwise (in NDC) triangles are front faces.
    pub front_ccw: bool,
    /// Polygon offset (factor, units): the render setting plus the material's.
    pub depth_bias: [f32; 2],
}

impl DrawRaster {
    /// An unbiased object with the usual winding.
    #[cfg(test)]
    pub const PLAIN: Self = Self { front_ccw: true, depth_bias: [0.0, 0.0] };
}

/// Signed doubled area in fixed point, (v₁ − v₀) × (v₂ − v₀), window coordinates (y down):
/// negative for triangles counter-clockwise in NDC.
#[inline]
pub fn signed_area2(v: &[ScreenVertex; 3]) -> i64 {
    let (x0, y0) = (v[0].x as i64, v[0].y as i64);
    (v[1].x as i64 - x0) * (v[2].y as i64 - y0) - (v[1].y as i64 - y0) * (v[2].x as i64 - x0)
}

/// Whether a triangle of window area `area2` is front-facing for a draw.
#[inline]
pub fn is_front(area2: i64, front_ccw: bool) -> bool {
    (area2 < 0) == front_ccw
}

/// The range of sample offsets (fixed point, within a pixel) that the render uses: the
/// exact offset when every pixel has one sample at the same place, else the whole pixel.
#[derive(Clone, Copy, Debug)]
pub struct SampleSpan {
    /// Smallest x and y offset.
    pub lo: [i32; 2],
    /// Largest x and y offset.
    pub hi: [i32; 2],
}

impl SampleSpan {
    /// Any offset in the pixel.
    pub const WHOLE_PIXEL: Self = Self { lo: [0, 0], hi: [FIXED_ONE - 1, FIXED_ONE - 1] };
}

/// The pixel rectangle [x0, x1] × [y0, y1] (inclusive) whose samples may fall inside the
/// triangle's bounding box, clamped to `[0, width) × [0, height)`; `None` if it holds no
/// sample — which, with one sample per pixel, rejects most sub-pixel triangles here, before
/// they are ever binned.
#[inline]
pub fn pixel_bounds(v: &[ScreenVertex; 3], span: SampleSpan, width: u32, height: u32) -> Option<[i32; 4]> {
    let min_x = v[0].x.min(v[1].x).min(v[2].x);
    let max_x = v[0].x.max(v[1].x).max(v[2].x);
    let min_y = v[0].y.min(v[1].y).min(v[2].y);
    let max_y = v[0].y.max(v[1].y).max(v[2].y);
    // Sample (px·256 + o) ≥ min  ⇔  px ≥ ⌈(min − o)/256⌉, and (px·256 + o) ≤ max ⇔ px ≤ ⌊(max − o)/256⌋.
    let x0 = ((min_x - span.hi[0] + FIXED_ONE - 1) >> SUBPIXEL_BITS).max(0);
    let y0 = ((min_y - span.hi[1] + FIXED_ONE - 1) >> SUBPIXEL_BITS).max(0);
    let x1 = ((max_x - span.lo[0]) >> SUBPIXEL_BITS).min(width as i32 - 1);
    let y1 = ((max_y - span.lo[1]) >> SUBPIXEL_BITS).min(height as i32 - 1);
    (x0 <= x1 && y0 <= y1).then_some([x0, y0, x1, y1])
}
