//! Edge equations (notes: "Edge Equation for interpolation").
//!
//! For an edge from (x₀, y₀) to (x₁, y₁):
//! A = y₀ − y₁, B = x₁ − x₀, C = −[A(x₀ + x₁) + B(y₀ + y₁)] / 2,
//! and E(x, y) = A x + B y + C is zero on the edge's line, positive on one side and negative
//! on the other. (E = (v₁ − v₀) × (p − v₀), the 2D cross product, so C = −(A x₀ + B y₀)
//! exactly; the notes' symmetric form is kept and is exact in integers.) A point is inside a
//! triangle when it is on the inner side of its three edges.
//!
//! Vertices are snapped to a fixed-point grid of [`SUBPIXEL_BITS`] fractional bits before the
//! edge equations are formed, so A, B, C are exact integers and two triangles sharing an edge
//! evaluate exactly opposite edge functions at every sample: no gaps, no double coverage
//! once ties are broken by the top-left rule ([`EdgeFunction::is_top_left`]).

/// Fractional bits of the fixed-point window coordinates (as OpenGL implementations
/// commonly use, llvmpipe included): a vertex lands on a 1/256-pixel grid.
pub const SUBPIXEL_BITS: u32 = 8;
/// One pixel in fixed point.
pub const FIXED_ONE: i32 = 1 << SUBPIXEL_BITS;

/// Snaps a window coordinate (pixels) to fixed point, rounding to nearest.
#[inline]
pub fn snap(v: f32) -> i32 {
    (v * FIXED_ONE as f32).round() as i32
}

/// The edge equation E(x, y) = A x + B y + C of one directed edge, in fixed point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EdgeFunction {
    /// A = y₀ − y₁.
    pub a: i64,
    /// B = x₁ − x₀.
    pub b: i64,
    /// C = −[A(x₀ + x₁) + B(y₀ + y₁)] / 2.
    pub c: i64,
}

impl EdgeFunction {
    /// The edge from `p0` to `p1` (fixed-point window coordinates).
    #[inline]
    pub fn new(p0: [i32; 2], p1: [i32; 2]) -> Self {
        let (x0, y0, x1, y1) = (p0[0] as i64, p0[1] as i64, p1[0] as i64, p1[1] as i64);
        let a = y0 - y1;
        let b = x1 - x0;
        // A(x0 + x1) + B(y0 + y1) = 2(A x1 + B y1): the division is exact.
        let c = -(a * (x0 + x1) + b * (y0 + y1)) / 2;
        Self { a, b, c }
    }

    /// E(x, y).
    #[inline]
    pub fn eval(&self, x: i64, y: i64) -> i64 {
        self.a * x + self.b * y + self.c
    }

    /// Whether the edge is a top or a left edge of a triangle whose interior is E > 0, in
    /// window coordinates with y pointing down: a top edge is horizontal with the interior
    /// below it (A = 0, B > 0); a left edge has the interior to its right (A > 0).
    /// Samples exactly on an edge belong to the triangle only for top and left edges.
    #[inline]
    pub fn is_top_left(&self) -> bool {
        self.a > 0 || (self.a == 0 && self.b > 0)
    }

    /// The tie-breaking bias: E + bias ≥ 0 is the inside test (0 for top-left edges, −1
    /// otherwise, turning ≥ into > for integers).
    #[inline]
    pub fn bias(&self) -> i64 {
        if self.is_top_left() {
            0
        } else {
            -1
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn notes_coefficients_vanish_on_the_edge() {
        let e = EdgeFunction::new([3, 7], [-20, 11]);
        assert_eq!(e.a, 7 - 11);
        assert_eq!(e.b, -20 - 3);
        assert_eq!(e.eval(3, 7), 0);
        assert_eq!(e.eval(-20, 11), 0);
        // Further along the line too; the two sides have opposite signs.
        assert_eq!(e.eval(3 - 23 * 2, 7 + 4 * 2), 0);
        assert!(e.eval(0, 0) * e.eval(0, 20) < 0);
    }

    #[test]
    fn opposite_edges_are_negated() {
        let e = EdgeFunction::new([1, 2], [30, -4]);
        let f = EdgeFunction::new([30, -4], [1, 2]);
        for (x, y) in [(0, 0), (5, 9), (-100, 33)] {
            assert_eq!(e.eval(x, y), -f.eval(x, y));
        }
        // Exactly one of the two directions is top-left.
        assert_ne!(e.is_top_left(), f.is_top_left());
        let h = EdgeFunction::new([0, 0], [10, 0]);
        let h2 = EdgeFunction::new([10, 0], [0, 0]);
        assert_ne!(h.is_top_left(), h2.is_top_left());
    }

    #[test]
    fn snapping_rounds_to_the_grid() {
        assert_eq!(snap(1.0), 256);
        assert_eq!(snap(0.5 / 256.0 + 2.0), 513);
        assert_eq!(snap(-0.001), 0);
    }
}
