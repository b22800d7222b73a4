//! Vertex attributes at a fragment with their screen-space derivatives (the pixel's
//! footprint, for MIP level selection and environment lookups), one fragment at a time and
//! eight at a time.
//!
//! With qᵢ = λᵢ/wᵢ (λ the screen-space barycentrics, 1/wᵢ the vertices' interpolation
//! weights) and Q = Σqᵢ, an attribute is a = Σqᵢaᵢ/Q (perspective-correct), so
//! ∂a/∂x = Σ(∂qᵢ/∂x)(aᵢ − a)/Q, where ∂qᵢ/∂x = (1/wᵢ)∂λᵢ/∂x and the λ gradients are the
//! edge-equation coefficients divided by twice the triangle's area. The eight-lane version
//! computes the same operations in the same order, so its lanes are bit-identical.

use super::shade::Fragment;
use crate::math::lanes::{V2x8, V3x8, F8, M8};
use crate::math::{Vec2, Vec3};

/// What [`interpolate`] interpolates: texture coordinates and positions.
pub(super) trait Attribute:
    Copy + std::ops::Add<Output = Self> + std::ops::Sub<Output = Self> + std::ops::Mul<f32, Output = Self>
{
    const ZERO: Self;
    fn finite(self) -> bool;
}

impl Attribute for Vec2 {
    const ZERO: Self = Vec2::ZERO;
    fn finite(self) -> bool {
        self.is_finite()
    }
}

impl Attribute for Vec3 {
    const ZERO: Self = Vec3::ZERO;
    fn finite(self) -> bool {
        self.is_finite()
    }
}

/// ∂λᵢ/∂x and ∂λᵢ/∂y of the three vertices of a rasterized triangle (window x, y of each
/// vertex), or `None` for one of zero area.
#[inline]
pub(super) fn lambda_gradients(screen: &[Vec3; 3]) -> Option<[Vec2; 3]> {
    let [p0, p1, p2] = *screen;
    let area = (p1.x - p0.x) * (p2.y - p0.y) - (p1.y - p0.y) * (p2.x - p0.x);
    if area == 0.0 {
        return None;
    }
    // Vertices 1 and 2; vertex 0's are minus their sum.
    let dl1 = Vec2::new(p2.y - p0.y, -(p2.x - p0.x)) / area;
    let dl2 = Vec2::new(-(p1.y - p0.y), p1.x - p0.x) / area;
    Some([-dl1 - dl2, dl1, dl2])
}

/// A vertex attribute (`orig`, at the original triangle's vertices) at the fragment, and its
/// derivatives with respect to window x and y, from the rasterized triangle's planes (see
/// the module docs); zero derivatives for a degenerate triangle, zero for non-finite values.
#[inline]
pub(super) fn interpolate<T: Attribute>(f: &Fragment, orig: [T; 3]) -> (T, T, T) {
    let at = |b: Vec3| orig[0] * b.x + orig[1] * b.y + orig[2] * b.z;
    // The attribute at each vertex of the rasterized triangle.
    let a = match f.corners {
        Some(c) => c.map(at),
        None => orig,
    };
    let [p0, p1, p2] = f.screen;
    let q = f.lambda * Vec3::new(p0.z, p1.z, p2.z);
    let sum = q.x + q.y + q.z;
    let v = (a[0] * q.x + a[1] * q.y + a[2] * q.z) * (1.0 / sum);
    let dl = lambda_gradients(&f.screen);
    let Some(dl) = dl.filter(|_| sum != 0.0 && v.finite()) else {
        return (if v.finite() { v } else { T::ZERO }, T::ZERO, T::ZERO);
    };
    let (mut dx, mut dy) = (T::ZERO, T::ZERO);
    for k in 0..3 {
        let w = f.screen[k].z / sum;
        let d = a[k] - v;
        dx = dx + d * (dl[k].x * w);
        dy = dy + d * (dl[k].y * w);
    }
    if dx.finite() && dy.finite() {
        (v, dx, dy)
    } else {
        (v, T::ZERO, T::ZERO)
    }
}

/// What [`interpolate8`] interpolates: eight lanes of an [`Attribute`].
pub(super) trait Attribute8:
    Copy + std::ops::Add<Output = Self> + std::ops::Sub<Output = Self> + std::ops::Mul<F8, Output = Self>
{
    const ZERO: Self;
    fn finite(self) -> M8;
    fn select(m: M8, a: Self, b: Self) -> Self;
}

impl Attribute8 for V2x8 {
    const ZERO: Self = V2x8::ZERO;
    fn finite(self) -> M8 {
        self.is_finite()
    }
    fn select(m: M8, a: Self, b: Self) -> Self {
        V2x8::select(m, a, b)
    }
}

impl Attribute8 for V3x8 {
    const ZERO: Self = V3x8::ZERO;
    fn finite(self) -> M8 {
        self.is_finite()
    }
    fn select(m: M8, a: Self, b: Self) -> Self {
        m.select3(a, b)
    }
}

/// The triangle data [`interpolate8`] reads, per lane.
pub(super) struct Planes8<'a> {
    /// Screen-space barycentrics.
    pub lambda: &'a V3x8,
    /// The rasterized triangle's vertices' interpolation weights 1/w.
    pub inv_w: &'a V3x8,
    /// ∂λᵢ/∂x and ∂λᵢ/∂y per vertex ([`lambda_gradients`]).
    pub dl: &'a [V2x8; 3],
    /// Lanes whose triangle has zero area (no gradients).
    pub flat: M8,
}

/// [`interpolate`] for eight fragments of unclipped triangles (each lane's vertex values
/// `a`), bit for bit.
#[inline(always)]
pub(super) fn interpolate8<T: Attribute8>(p: &Planes8, a: &[T; 3]) -> (T, T, T) {
    let q = p.lambda.mul3(*p.inv_w);
    let sum = q.x + q.y + q.z;
    let v = (a[0] * q.x + a[1] * q.y + a[2] * q.z) * (F8::splat(1.0) / sum);
    let finite = v.finite();
    let z = [p.inv_w.x, p.inv_w.y, p.inv_w.z];
    let (mut dx, mut dy) = (T::ZERO, T::ZERO);
    for k in 0..3 {
        let w = z[k] / sum;
        let d = a[k] - v;
        dx = dx + d * (p.dl[k].x * w);
        dy = dy + d * (p.dl[k].y * w);
    }
    let ok = finite.and(!p.flat).and(sum.ne(F8::ZERO)).and(dx.finite()).and(dy.finite());
    (T::select(finite, v, T::ZERO), T::select(ok, dx, T::ZERO), T::select(ok, dy, T::ZERO))
}
