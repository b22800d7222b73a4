//! Texture-coordinate generation (notes: "Mapping objects to texture"), chosen per material:
//! (u, v) from the object-space point instead of the mesh's own coordinates.
//!
//! - [`MappingKind::Uv`]: the mesh's per-vertex (s, t) (decals), or the shape's parameterisation.
//! - Planar: drop one axis and scale, (u, v) = (x/W, y/H) when z is dropped (the axes that
//!   remain keep their order: dropping x gives (y, z), dropping y gives (x, z)).
//! - Cylindrical: cylinder coordinates (r, θ, h) about the axis, (u, v) = (θ/2π, h/H).
//! - Spherical: longitude and latitude about the axis, (u, v) = (θ/2π, ½ + asin(h/r)/π).
//! - Cube: the face of the cube the point's direction from the origin leaves by (the largest
//!   coordinate), and the face's own square coordinates, in a 3 × 2 atlas of faces: +x, −x,
//!   +y on the top row, −y, +z, −z on the bottom one (each face seen from outside, its v up,
//!   towards +y for the side faces and towards −z for the top and bottom ones).
//!
//! θ is measured around the axis from the next axis (z for y, x for z, y for x) towards the
//! one after, so u rises counter-clockwise seen from the axis' positive end.
//!
//! Both renderers evaluate the mapping at every sample (pixel or hit), from the interpolated
//! object-space point, and take the footprint through the mapping's Jacobian: ∂(u, v)/∂x =
//! J·∂p/∂x. Nothing is interpolated across the cylinder's and sphere's seam (θ = 0 = 2π), so
//! no triangle smears the whole texture across itself there; the lookup's footprint is the
//! local one on both sides. The sphere's poles are singular (θ is undefined on the axis and
//! ∂θ/∂p grows as 1/r): u is 0 on the axis, and the footprint near a pole is clamped by the
//! MIP pyramid's coarsest level, so the poles blur instead of sparkling.

use super::batch::Footprint8;
use super::filter::Footprint;
use crate::math::approx::atan2_approx;
use crate::math::lanes::{V2x8, V3x8, F8, LANES};
use crate::math::{Vec2, Vec3};
use crate::names::named_enum;

named_enum! {
    /// How a material's texture coordinates are made (scene file `mapping`).
    #[derive(Default)]
    pub enum MappingKind: "texture mapping" {
        /// The mesh's own texture coordinates.
        #[default]
        Uv = "uv",
        /// Drop the axis, scale the other two.
        Planar = "planar",
        /// Angle around the axis, height along it.
        Cylindrical = "cylindrical",
        /// Longitude and latitude around the axis.
        Spherical = "spherical",
        /// The cube face the point lies towards, in a 3 × 2 atlas.
        Cube = "cube",
    }
}

named_enum! {
    /// An object-space axis.
    #[derive(Default)]
    pub enum Axis: "axis" {
        /// x.
        X = "x",
        /// y.
        #[default]
        Y = "y",
        /// z.
        Z = "z",
    }
}

/// A material's texture-coordinate generation.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Mapping {
    /// Which mapping.
    pub kind: MappingKind,
    /// The axis planar mapping drops, and cylinders and spheres turn around.
    pub axis: Axis,
    /// (W, H): object-space size of one copy of the texture (planar: both; cylindrical: H,
    /// the height). Default (1, 1).
    pub size: Vec2,
}

impl Mapping {
    /// The mesh's own coordinates.
    pub const UV: Mapping = Mapping { kind: MappingKind::Uv, axis: Axis::Y, size: Vec2::ONE };

    /// Whether coordinates are generated (anything but [`MappingKind::Uv`]).
    pub fn generates(&self) -> bool {
        self.kind != MappingKind::Uv
    }

    /// (a, b, h): the point's coordinates across the axis (a, b) and along it (h), so that
    /// (a, b, h) is right-handed.
    #[inline]
    fn frame(&self, p: Vec3) -> Vec3 {
        match self.axis {
            Axis::X => Vec3::new(p.y, p.z, p.x),
            Axis::Y => Vec3::new(p.z, p.x, p.y),
            Axis::Z => Vec3::new(p.x, p.y, p.z),
        }
    }

    /// The texture coordinates of object-space point `p`, and the footprint for the point's
    /// screen-space derivatives `dpdx`, `dpdy` (object space).
    pub fn at(&self, p: Vec3, dpdx: Vec3, dpdy: Vec3) -> (Vec2, Footprint) {
        let size = Vec2::new(
            if self.size.x != 0.0 { self.size.x } else { 1.0 },
            if self.size.y != 0.0 { self.size.y } else { 1.0 },
        );
        let (q, dqx, dqy) = (self.frame(p), self.frame(dpdx), self.frame(dpdy));
        let tau = std::f32::consts::TAU;
        // (uv, the Jacobian's rows ∂u/∂q and ∂v/∂q) in the axis frame.
        let (uv, ju, jv) = match self.kind {
            MappingKind::Uv => return (Vec2::ZERO, Footprint::default()),
            MappingKind::Planar => {
                // Dropping the axis h keeps (a, b) — in the order of the two remaining axes.
                let (a, b, ja, jb) = match self.axis {
                    Axis::X => (q.x, q.y, Vec3::X, Vec3::Y), // (y, z)
                    Axis::Y => (q.y, q.x, Vec3::Y, Vec3::X), // (x, z)
                    Axis::Z => (q.x, q.y, Vec3::X, Vec3::Y), // (x, y)
                };
                (Vec2::new(a / size.x, b / size.y), ja / size.x, jb / size.y)
            }
            MappingKind::Cylindrical | MappingKind::Spherical => {
                let r2 = q.x * q.x + q.y * q.y;
                let theta = atan2_approx(q.y, q.x);
                let u = (if theta < 0.0 { theta + tau } else { theta }) / tau;
                // ∂θ/∂a = −b/r², ∂θ/∂b = a/r².
                let ju = if r2 > 0.0 { Vec3::new(-q.y / r2, q.x / r2, 0.0) / tau } else { Vec3::ZERO };
                if self.kind == MappingKind::Cylindrical {
                    (Vec2::new(u, q.z / size.y), ju, Vec3::Z / size.y)
                } else {
                    let len2 = r2 + q.z * q.z;
                    // asin(h/|q|), as the angle of (r, h) (0 at the centre).
                    let r = r2.sqrt();
                    let lat = atan2_approx(q.z, r);
                    // ∂lat/∂q = (−h a, −h b, r²)/(r · |q|²).
                    let jv = if r > 0.0 && len2 > 0.0 {
                        Vec3::new(-q.z * q.x, -q.z * q.y, r2) / (r * len2 * std::f32::consts::PI)
                    } else {
                        Vec3::ZERO
                    };
                    (Vec2::new(u, 0.5 + lat / std::f32::consts::PI), ju, jv)
                }
            }
            MappingKind::Cube => return cube(p, dpdx, dpdy),
        };
        let fp = Footprint { duvdx: Vec2::new(ju.dot(dqx), jv.dot(dqx)), duvdy: Vec2::new(ju.dot(dqy), jv.dot(dqy)) };
        (uv, if fp.duvdx.is_finite() && fp.duvdy.is_finite() { fp } else { Footprint::default() })
    }

    /// [`Mapping::at`] of eight points at once (the rasterizer's fragment batches): the same
    /// operations lane by lane, so the same bits; cube mapping lane by lane.
    pub fn at8(&self, p: &V3x8, dpdx: &V3x8, dpdy: &V3x8) -> (V2x8, Footprint8) {
        if matches!(self.kind, MappingKind::Uv | MappingKind::Cube) {
            let (mut uv, mut fp) = (V2x8::ZERO, Footprint8::default());
            for k in 0..LANES {
                let (a, f) = self.at(p.get(k), dpdx.get(k), dpdy.get(k));
                uv.set(k, a);
                fp.set(k, f);
            }
            return (uv, fp);
        }
        let size = Vec2::new(
            if self.size.x != 0.0 { self.size.x } else { 1.0 },
            if self.size.y != 0.0 { self.size.y } else { 1.0 },
        );
        let frame = |v: &V3x8| match self.axis {
            Axis::X => V3x8 { x: v.y, y: v.z, z: v.x },
            Axis::Y => V3x8 { x: v.z, y: v.x, z: v.y },
            Axis::Z => *v,
        };
        let (q, dqx, dqy) = (frame(p), frame(dpdx), frame(dpdy));
        let (tau, pi, zero) = (std::f32::consts::TAU, std::f32::consts::PI, F8::ZERO);
        let (uv, ju, jv) = if self.kind == MappingKind::Planar {
            let (a, b, ja, jb) = match self.axis {
                Axis::X | Axis::Z => (q.x, q.y, Vec3::X, Vec3::Y),
                Axis::Y => (q.y, q.x, Vec3::Y, Vec3::X),
            };
            (V2x8 { x: a / size.x, y: b / size.y }, V3x8::splat(ja / size.x), V3x8::splat(jb / size.y))
        } else {
            let r2 = q.x * q.x + q.y * q.y;
            let theta = q.y.zip(q.x, atan2_approx);
            let u = theta.lt(zero).select(theta + tau, theta) / tau;
            let ju = V3x8 { x: (-q.y / r2) / tau, y: (q.x / r2) / tau, z: F8::splat(0.0 / tau) };
            let ju = r2.gt(zero).select3(ju, V3x8::ZERO);
            if self.kind == MappingKind::Cylindrical {
                (V2x8 { x: u, y: q.z / size.y }, ju, V3x8::splat(Vec3::Z / size.y))
            } else {
                let len2 = r2 + q.z * q.z;
                let r = r2.sqrt();
                let lat = q.z.zip(r, atan2_approx);
                let den = r * len2 * pi;
                let jv = V3x8 { x: -q.z * q.x / den, y: -q.z * q.y / den, z: r2 / den };
                let jv = r.gt(zero).and(len2.gt(zero)).select3(jv, V3x8::ZERO);
                (V2x8 { x: u, y: lat / pi + 0.5 }, ju, jv)
            }
        };
        let fp = Footprint8 {
            duvdx: V2x8 { x: ju.dot(dqx), y: jv.dot(dqx) },
            duvdy: V2x8 { x: ju.dot(dqy), y: jv.dot(dqy) },
        };
        let ok = fp.duvdx.is_finite().and(fp.duvdy.is_finite());
        (uv, Footprint8::select(ok, fp, Footprint8::default()))
    }
}

/// Cube mapping: the face of the largest coordinate of `p`, its square coordinates in
/// [0, 1]², placed in the 3 × 2 atlas.
fn cube(p: Vec3, dpdx: Vec3, dpdy: Vec3) -> (Vec2, Footprint) {
    let a = p.abs();
    // (face index, major coordinate's magnitude, face-right axis, face-up axis, major axis).
    let (face, right, up, major) = if a.x >= a.y && a.x >= a.z {
        if p.x >= 0.0 {
            (0, -Vec3::Z, Vec3::Y, Vec3::X)
        } else {
            (1, Vec3::Z, Vec3::Y, -Vec3::X)
        }
    } else if a.y >= a.z {
        if p.y >= 0.0 {
            (2, Vec3::X, -Vec3::Z, Vec3::Y)
        } else {
            (3, Vec3::X, Vec3::Z, -Vec3::Y)
        }
    } else if p.z >= 0.0 {
        (4, Vec3::X, Vec3::Y, Vec3::Z)
    } else {
        (5, -Vec3::X, Vec3::Y, -Vec3::Z)
    };
    let m = p.dot(major);
    if m.is_nan() || m <= 0.0 {
        return (Vec2::ZERO, Footprint::default());
    }
    // Face coordinates s = (right·p/m + 1)/2, t = (up·p/m + 1)/2, and their derivatives
    // ∂s = (right·∂p − (right·p)(major·∂p)/m)/(2m).
    let (sr, su) = (right.dot(p) / m, up.dot(p) / m);
    let d = |dp: Vec3| {
        let dm = major.dot(dp);
        Vec2::new((right.dot(dp) - sr * dm) / (2.0 * m), (up.dot(dp) - su * dm) / (2.0 * m))
    };
    let st = Vec2::new((sr + 1.0) * 0.5, (su + 1.0) * 0.5).clamp(Vec2::ZERO, Vec2::ONE);
    let cell = Vec2::new((face % 3) as f32, 1.0 - (face / 3) as f32);
    let scale = Vec2::new(1.0 / 3.0, 0.5);
    let fp = Footprint { duvdx: d(dpdx) * scale, duvdy: d(dpdy) * scale };
    ((cell + st) * scale, if fp.duvdx.is_finite() && fp.duvdy.is_finite() { fp } else { Footprint::default() })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mapping(kind: MappingKind, axis: Axis) -> Mapping {
        Mapping { kind, axis, size: Vec2::ONE }
    }

    /// The Jacobian's footprint against central differences of the mapping itself.
    fn check_footprint(m: &Mapping, p: Vec3, d: Vec3) {
        let (_, fp) = m.at(p, d, Vec3::ZERO);
        let h = 1e-3;
        let (a, _) = m.at(p + d * h, Vec3::ZERO, Vec3::ZERO);
        let (b, _) = m.at(p - d * h, Vec3::ZERO, Vec3::ZERO);
        let fd = (a - b) / (2.0 * h);
        assert!((fd - fp.duvdx).length() < 1e-2 * (1.0 + fd.length()), "{m:?} at {p}: {fd} vs {}", fp.duvdx);
    }

    #[test]
    fn the_notes_formulas() {
        // Planar, z dropped: (x/W, y/H).
        let m = Mapping { kind: MappingKind::Planar, axis: Axis::Z, size: Vec2::new(2.0, 4.0) };
        assert_eq!(m.at(Vec3::new(1.0, 2.0, 9.0), Vec3::X, Vec3::Y).0, Vec2::new(0.5, 0.5));
        assert_eq!(m.at(Vec3::ZERO, Vec3::X, Vec3::Y).1.duvdx, Vec2::new(0.5, 0.0));
        // Cylindrical about y: θ from z towards x; h/H.
        let c = mapping(MappingKind::Cylindrical, Axis::Y);
        let (uv, _) = c.at(Vec3::new(1.0, 0.25, 0.0), Vec3::ZERO, Vec3::ZERO);
        assert!((uv - Vec2::new(0.25, 0.25)).length() < 1e-6, "{uv}");
        // Spherical: the equator is v = ½, the poles 0 and 1.
        let s = mapping(MappingKind::Spherical, Axis::Y);
        assert!((s.at(Vec3::new(0.0, 0.0, 2.0), Vec3::ZERO, Vec3::ZERO).0 - Vec2::new(0.0, 0.5)).length() < 1e-6);
        assert!((s.at(Vec3::new(0.0, 3.0, 0.0), Vec3::ZERO, Vec3::ZERO).0.y - 1.0).abs() < 1e-6);
        assert!(s.at(Vec3::ZERO, Vec3::X, Vec3::Y).0.is_finite(), "the centre is not NaN");
        // Cube: +z's face is the middle of the bottom row; its centre is the cell's centre.
        let k = mapping(MappingKind::Cube, Axis::Y);
        assert!((k.at(Vec3::new(0.0, 0.0, 1.0), Vec3::ZERO, Vec3::ZERO).0 - Vec2::new(0.5, 0.25)).length() < 1e-6);
        assert!(
            (k.at(Vec3::new(2.0, 0.0, 0.0), Vec3::ZERO, Vec3::ZERO).0 - Vec2::new(1.0 / 6.0, 0.75)).length() < 1e-6
        );
    }

    #[test]
    fn footprints_are_the_mappings_derivatives() {
        let p = Vec3::new(0.3, -0.4, 0.7);
        for axis in Axis::ALL {
            for kind in [MappingKind::Planar, MappingKind::Cylindrical, MappingKind::Spherical] {
                for d in [Vec3::X, Vec3::Y, Vec3::Z, Vec3::new(0.2, -0.5, 0.1)] {
                    check_footprint(&mapping(kind, axis), p, d);
                }
            }
        }
        for p in [Vec3::new(1.0, 0.2, -0.3), Vec3::new(-0.1, 0.9, 0.3), Vec3::new(0.2, 0.1, -1.0)] {
            for d in [Vec3::X, Vec3::Y, Vec3::Z] {
                check_footprint(&mapping(MappingKind::Cube, Axis::Y), p, d);
            }
        }
    }

    #[test]
    fn the_seam_is_a_jump_in_u_not_a_smear() {
        // Either side of θ = 0 (the +z half-plane for the y axis): u near 0 and near 1, with a
        // small footprint on both sides.
        let c = mapping(MappingKind::Cylindrical, Axis::Y);
        let (a, fa) = c.at(Vec3::new(1e-3, 0.0, 1.0), Vec3::X * 0.01, Vec3::ZERO);
        let (b, fb) = c.at(Vec3::new(-1e-3, 0.0, 1.0), Vec3::X * 0.01, Vec3::ZERO);
        assert!(a.x < 0.01 && b.x > 0.99, "{a} {b}");
        assert!(fa.duvdx.length() < 0.01 && (fa.duvdx - fb.duvdx).length() < 1e-6);
    }
}
