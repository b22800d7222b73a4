//! Eight-lane values for batched shading: [`F8`] (eight `f32`), [`M8`] (eight lane flags),
//! [`V2x8`] and [`V3x8`] (eight [`Vec2`]s or [`Vec3`]s, stored as planes of [`F8`],
//! "structure of arrays").
//!
//! Every operation is a loop over the eight lanes that LLVM turns into one 256-bit
//! instruction (the build targets x86-64-v3; see `.cargo/config.toml`), the way llvmpipe's
//! fragment shaders run eight fragments at once. The lanes compute exactly what the scalar
//! [`Vec3`] code computes, in the same order of operations (glam's `dot` is
//! `x·x' + y·y' + z·z'`, its `normalize_or` multiplies by `1/length`), so a batched result is
//! bit-identical to the scalar one: the batch is a speed-up, never a different image.

use super::{Vec2, Vec3};
use std::ops::{Add, Div, Mul, Neg, Not, Sub};

/// Lanes per batch.
pub const LANES: usize = 8;

/// Eight `f32` lanes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub struct F8(pub [f32; LANES]);

/// Eight lane flags (a comparison's result, or which lanes of a batch are in use): all
/// bits set in a lane that is on, none in one that is off, as the SIMD compare instructions
/// make them, so that selecting is three bitwise operations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[repr(C, align(32))]
pub struct M8(pub [u32; LANES]);

/// A lane flag from a bool.
#[inline(always)]
fn flag(b: bool) -> u32 {
    if b {
        u32::MAX
    } else {
        0
    }
}

/// A lane per comparison of the lanes of `a` and `b`.
#[inline(always)]
fn compare(a: F8, b: F8, f: impl Fn(f32, f32) -> bool) -> M8 {
    let mut m = M8::NONE;
    for i in 0..LANES {
        m.0[i] = flag(f(a.0[i], b.0[i]));
    }
    m
}

impl F8 {
    /// Zero in every lane.
    pub const ZERO: Self = Self([0.0; LANES]);

    /// `v` in every lane.
    #[inline(always)]
    pub fn splat(v: f32) -> Self {
        Self([v; LANES])
    }

    /// Each lane's f(lane value).
    #[inline(always)]
    pub fn map(mut self, f: impl Fn(f32) -> f32) -> Self {
        for v in &mut self.0 {
            *v = f(*v);
        }
        self
    }

    /// Each lane's f(a, b).
    #[inline(always)]
    pub fn zip(mut self, o: Self, f: impl Fn(f32, f32) -> f32) -> Self {
        for i in 0..LANES {
            self.0[i] = f(self.0[i], o.0[i]);
        }
        self
    }

    /// √x per lane.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        self.map(f32::sqrt)
    }

    /// ⌊x⌋ per lane.
    #[inline(always)]
    pub fn floor(self) -> Self {
        self.map(f32::floor)
    }

    /// Lane `i`.
    #[inline(always)]
    pub fn get(self, i: usize) -> f32 {
        self.0[i]
    }

    /// Per-lane a < b.
    #[inline(always)]
    pub fn lt(self, o: Self) -> M8 {
        compare(self, o, |a, b| a < b)
    }

    /// Per-lane a ≤ b.
    #[inline(always)]
    pub fn le(self, o: Self) -> M8 {
        compare(self, o, |a, b| a <= b)
    }

    /// Per-lane a > b.
    #[inline(always)]
    pub fn gt(self, o: Self) -> M8 {
        compare(self, o, |a, b| a > b)
    }

    /// Per-lane a ≥ b.
    #[inline(always)]
    pub fn ge(self, o: Self) -> M8 {
        compare(self, o, |a, b| a >= b)
    }

    /// Per-lane a ≠ b (true for NaN, as `!=`).
    #[inline(always)]
    pub fn ne(self, o: Self) -> M8 {
        compare(self, o, |a, b| a != b)
    }

    /// Per-lane: finite (|x| < ∞, false for NaN).
    #[inline(always)]
    pub fn is_finite(self) -> M8 {
        compare(self, Self::splat(f32::INFINITY), |a, inf| a.abs() < inf)
    }
}

impl M8 {
    /// No lane.
    pub const NONE: Self = Self([0; LANES]);
    /// Every lane.
    pub const ALL: Self = Self([u32::MAX; LANES]);

    /// The first `n` lanes.
    #[inline(always)]
    pub fn first(n: usize) -> Self {
        let mut m = Self::NONE;
        for i in 0..LANES {
            m.0[i] = flag(i < n);
        }
        m
    }

    /// Whether lane `i` is set.
    #[inline(always)]
    pub fn get(self, i: usize) -> bool {
        self.0[i] != 0
    }

    /// Sets lane `i` to `on`.
    #[inline(always)]
    pub fn set(&mut self, i: usize, on: bool) {
        self.0[i] = flag(on);
    }

    /// Per lane: both.
    #[inline(always)]
    pub fn and(mut self, o: Self) -> Self {
        for i in 0..LANES {
            self.0[i] &= o.0[i];
        }
        self
    }

    /// Per lane: either.
    #[inline(always)]
    pub fn or(mut self, o: Self) -> Self {
        for i in 0..LANES {
            self.0[i] |= o.0[i];
        }
        self
    }

    /// Whether any lane is set.
    #[inline(always)]
    pub fn any(self) -> bool {
        self.0.iter().fold(0, |a, &b| a | b) != 0
    }

    /// Per lane: `a` where set, else `b`.
    #[inline(always)]
    pub fn select(self, a: F8, b: F8) -> F8 {
        let mut o = F8::ZERO;
        for i in 0..LANES {
            o.0[i] = f32::from_bits((a.0[i].to_bits() & self.0[i]) | (b.0[i].to_bits() & !self.0[i]));
        }
        o
    }

    /// Per lane: `a` where set, else `b`.
    #[inline(always)]
    pub fn select3(self, a: V3x8, b: V3x8) -> V3x8 {
        V3x8 { x: self.select(a.x, b.x), y: self.select(a.y, b.y), z: self.select(a.z, b.z) }
    }
}

impl Not for M8 {
    type Output = M8;
    /// Per lane: not set.
    #[inline(always)]
    fn not(mut self) -> M8 {
        for v in &mut self.0 {
            *v = !*v;
        }
        self
    }
}

macro_rules! lane_ops {
    ($($tr:ident $f:ident $op:tt),*) => {$(
        impl $tr for F8 {
            type Output = F8;
            #[inline(always)]
            fn $f(self, o: F8) -> F8 {
                self.zip(o, |a, b| a $op b)
            }
        }
        impl $tr<f32> for F8 {
            type Output = F8;
            #[inline(always)]
            fn $f(self, o: f32) -> F8 {
                self.map(|a| a $op o)
            }
        }
    )*};
}
lane_ops!(Add add +, Sub sub -, Mul mul *, Div div /);

impl Neg for F8 {
    type Output = F8;
    #[inline(always)]
    fn neg(self) -> F8 {
        self.map(|v| -v)
    }
}

/// Eight 2-vectors as two planes of lanes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct V2x8 {
    /// The x components.
    pub x: F8,
    /// The y components.
    pub y: F8,
}

impl V2x8 {
    /// Zero in every lane.
    pub const ZERO: Self = Self { x: F8::ZERO, y: F8::ZERO };

    /// Lane `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> Vec2 {
        Vec2::new(self.x.0[i], self.y.0[i])
    }

    /// Sets lane `i`.
    #[inline(always)]
    pub fn set(&mut self, i: usize, v: Vec2) {
        (self.x.0[i], self.y.0[i]) = (v.x, v.y);
    }

    /// Per lane: both components finite.
    #[inline(always)]
    pub fn is_finite(self) -> M8 {
        self.x.is_finite().and(self.y.is_finite())
    }

    /// Per lane: `a` where set in `m`, else `b`.
    #[inline(always)]
    pub fn select(m: M8, a: Self, b: Self) -> Self {
        Self { x: m.select(a.x, b.x), y: m.select(a.y, b.y) }
    }
}

impl Add for V2x8 {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self { x: self.x + o.x, y: self.y + o.y }
    }
}

impl Sub for V2x8 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self { x: self.x - o.x, y: self.y - o.y }
    }
}

impl Mul<F8> for V2x8 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: F8) -> Self {
        Self { x: self.x * s, y: self.y * s }
    }
}

/// Eight 3-vectors as three planes of lanes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct V3x8 {
    /// The x components.
    pub x: F8,
    /// The y components.
    pub y: F8,
    /// The z components.
    pub z: F8,
}

impl V3x8 {
    /// Zero in every lane.
    pub const ZERO: Self = Self { x: F8::ZERO, y: F8::ZERO, z: F8::ZERO };

    /// `v` in every lane.
    #[inline(always)]
    pub fn splat(v: Vec3) -> Self {
        Self { x: F8::splat(v.x), y: F8::splat(v.y), z: F8::splat(v.z) }
    }

    /// Lane `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> Vec3 {
        Vec3::new(self.x.0[i], self.y.0[i], self.z.0[i])
    }

    /// Sets lane `i`.
    #[inline(always)]
    pub fn set(&mut self, i: usize, v: Vec3) {
        (self.x.0[i], self.y.0[i], self.z.0[i]) = (v.x, v.y, v.z);
    }

    /// Per-lane dot product, x·x' + y·y' + z·z' (glam's order).
    #[inline(always)]
    pub fn dot(self, o: Self) -> F8 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Per-lane dot product with one vector.
    #[inline(always)]
    pub fn dot1(self, o: Vec3) -> F8 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Per-lane length.
    #[inline(always)]
    pub fn length(self) -> F8 {
        self.dot(self).sqrt()
    }

    /// Per lane, glam's `normalize_or`: v · (1/‖v‖) where 1/‖v‖ is finite and positive, else
    /// `fallback`.
    #[inline(always)]
    pub fn normalize_or(self, fallback: Vec3) -> Self {
        let rcp = F8::splat(1.0) / self.length();
        let ok = rcp.is_finite().and(rcp.gt(F8::ZERO));
        ok.select3(self * rcp, Self::splat(fallback))
    }

    /// Per lane: every component finite (glam's `is_finite`).
    #[inline(always)]
    pub fn is_finite(self) -> M8 {
        self.x.is_finite().and(self.y.is_finite()).and(self.z.is_finite())
    }

    /// Per lane: any component non-zero (glam's `v != Vec3::ZERO`).
    #[inline(always)]
    pub fn nonzero(self) -> M8 {
        self.x.ne(F8::ZERO).or(self.y.ne(F8::ZERO)).or(self.z.ne(F8::ZERO))
    }

    /// Per-lane componentwise product.
    #[inline(always)]
    pub fn mul3(self, o: Self) -> Self {
        Self { x: self.x * o.x, y: self.y * o.y, z: self.z * o.z }
    }

    /// Per-lane componentwise product with one vector.
    #[inline(always)]
    pub fn mul1(self, o: Vec3) -> Self {
        Self { x: self.x * o.x, y: self.y * o.y, z: self.z * o.z }
    }
}

impl Add for V3x8 {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
}

impl Sub for V3x8 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
}

impl Mul<F8> for V3x8 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: F8) -> Self {
        Self { x: self.x * s, y: self.y * s, z: self.z * s }
    }
}

impl Mul<f32> for V3x8 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: f32) -> Self {
        Self { x: self.x * s, y: self.y * s, z: self.z * s }
    }
}

impl Neg for V3x8 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self { x: -self.x, y: -self.y, z: -self.z }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lanes(f: impl Fn(usize) -> Vec3) -> V3x8 {
        let mut v = V3x8::ZERO;
        for i in 0..LANES {
            v.set(i, f(i));
        }
        v
    }

    #[test]
    fn lanes_compute_what_glam_computes_bit_for_bit() {
        let a = lanes(|i| Vec3::new(0.3 * i as f32 - 1.1, 1.7 / (i as f32 + 1.0), (i as f32).sin()));
        let b = lanes(|i| Vec3::new((i as f32 * 0.7).cos(), -0.25 * i as f32, 2.0 + i as f32));
        let (d, n, l) = (a.dot(b), a.normalize_or(Vec3::Z), a.length());
        for i in 0..LANES {
            let (ai, bi) = (a.get(i), b.get(i));
            assert_eq!(d.0[i].to_bits(), ai.dot(bi).to_bits());
            assert_eq!(l.0[i].to_bits(), ai.length().to_bits());
            assert_eq!(n.get(i), ai.normalize_or(Vec3::Z));
            assert_eq!((a + b * d).get(i), ai + bi * ai.dot(bi));
        }
        // Zero and non-finite vectors take the fallback, as glam's.
        let z = lanes(|i| if i % 2 == 0 { Vec3::ZERO } else { Vec3::new(f32::NAN, 0.0, 1.0) });
        for i in 0..LANES {
            assert_eq!(z.normalize_or(Vec3::Y).get(i), z.get(i).normalize_or(Vec3::Y));
        }
    }

    #[test]
    fn masks_select_and_combine_per_lane() {
        let x = F8(std::array::from_fn(|i| i as f32));
        let m = x.lt(F8::splat(3.0));
        assert_eq!(m, M8::first(3));
        assert!(m.any() && !M8::NONE.any());
        assert_eq!(m.select(x, F8::splat(-1.0)).0, [0.0, 1.0, 2.0, -1.0, -1.0, -1.0, -1.0, -1.0]);
        assert_eq!(m.and(x.ge(F8::splat(1.0))), M8([0, u32::MAX, u32::MAX, 0, 0, 0, 0, 0]));
        assert!(m.get(2) && !m.get(3) && (!m).get(3));
        assert_eq!(V3x8::splat(Vec3::new(0.0, -0.0, 0.0)).nonzero(), M8::NONE);
        assert_eq!(V3x8::splat(Vec3::new(0.0, f32::NAN, 0.0)).nonzero(), M8::ALL);
    }
}
