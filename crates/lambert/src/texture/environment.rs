//! Environment maps (notes: "Environmental Mapping"): the colour arriving from a direction,
//! looked up in an equirectangular (latitude/longitude) image or in six cube faces.
//!
//! - Equirectangular, y up: u = ½ + atan2(d.x, −d.z)/2π (so −z, the default view direction,
//!   is the image's centre column and u grows towards +x), v = ½ + asin(d.y)/π (the top row
//!   is straight up).
//! - Cube faces in OpenGL's convention (+x, −x, +y, −y, +z, −z, each seen from the centre):
//!   the face of the largest coordinate m, and (s, t) = ((s_c/|m| + 1)/2, (t_c/|m| + 1)/2)
//!   with OpenGL's s_c, t_c per face (t pointing down the image), so u = s and v = 1 − t.
//!
//! The footprint of a lookup is the direction's change per pixel (`dddx`, `dddy`) through
//! the mapping, by central differences (u's jump at the equirectangular seam is unwrapped),
//! so a curved mirror or a wide-angle background picks the coarser MIP levels it needs
//! instead of sparkling.

use super::filter::Footprint;
use crate::math::{Vec2, Vec3};

/// Where a direction looks in an environment map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvLookup {
    /// The cube face (0–5: +x, −x, +y, −y, +z, −z), or 0 for an equirectangular map.
    pub face: usize,
    /// The texture coordinates in that image.
    pub uv: Vec2,
    /// The footprint there.
    pub footprint: Footprint,
}

/// The equirectangular coordinates of unit direction `d`.
#[inline]
pub fn equirect_uv(d: Vec3) -> Vec2 {
    let d = d.normalize_or(-Vec3::Z);
    let u = 0.5 + d.x.atan2(-d.z) / std::f32::consts::TAU;
    let v = 0.5 + d.y.clamp(-1.0, 1.0).asin() / std::f32::consts::PI;
    Vec2::new(u, v)
}

/// The cube face of direction `d` and its coordinates there.
#[inline]
pub fn cube_uv(d: Vec3) -> (usize, Vec2) {
    let a = d.abs();
    // (face, major magnitude, s_c, t_c) — OpenGL's table.
    let (face, m, sc, tc) = if a.x >= a.y && a.x >= a.z {
        if d.x >= 0.0 {
            (0, a.x, -d.z, -d.y)
        } else {
            (1, a.x, d.z, -d.y)
        }
    } else if a.y >= a.z {
        if d.y >= 0.0 {
            (2, a.y, d.x, d.z)
        } else {
            (3, a.y, d.x, -d.z)
        }
    } else if d.z >= 0.0 {
        (4, a.z, d.x, -d.y)
    } else {
        (5, a.z, -d.x, -d.y)
    };
    if m.is_nan() || m <= 0.0 {
        return (5, Vec2::splat(0.5));
    }
    let (s, t) = ((sc / m + 1.0) * 0.5, (tc / m + 1.0) * 0.5);
    (face, Vec2::new(s, 1.0 - t))
}

/// The lookup of direction `d` with per-pixel changes `dddx`, `dddy`, in an equirectangular
/// map (`cube = false`) or a cube.
pub fn lookup(d: Vec3, dddx: Vec3, dddy: Vec3, cube: bool) -> EnvLookup {
    let at = |d: Vec3| if cube { cube_uv(d) } else { (0, equirect_uv(d)) };
    let (face, uv) = at(d);
    let derivative = |dd: Vec3| {
        let len = dd.length();
        if !(len > 0.0 && len.is_finite()) {
            return Vec2::ZERO;
        }
        let h = 1e-3 / len.max(1e-3);
        let ((fa, a), (fb, b)) = (at(d + dd * h), at(d - dd * h));
        if fa != face || fb != face {
            return Vec2::ZERO;
        }
        let mut diff = a - b;
        if !cube {
            diff.x -= diff.x.round(); // across the seam, u jumps by 1
        }
        diff / (2.0 * h)
    };
    let footprint = Footprint { duvdx: derivative(dddx), duvdy: derivative(dddy) };
    EnvLookup { face, uv, footprint }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equirectangular_directions() {
        assert!((equirect_uv(-Vec3::Z) - Vec2::new(0.5, 0.5)).length() < 1e-6);
        assert!((equirect_uv(Vec3::X) - Vec2::new(0.75, 0.5)).length() < 1e-6);
        assert!((equirect_uv(Vec3::Y).y - 1.0).abs() < 1e-6);
        assert!((equirect_uv(-Vec3::Y).y).abs() < 1e-6);
        // Across the seam (+z), the footprint stays small.
        let l = lookup(Vec3::new(1e-4, 0.0, 1.0), Vec3::X * 0.01, Vec3::Y * 0.01, false);
        assert!(l.footprint.duvdx.length() < 0.01, "{:?}", l.footprint);
        assert!((l.footprint.duvdx.x.abs() - 0.01 / std::f32::consts::TAU).abs() < 1e-4);
    }

    #[test]
    fn cube_faces_follow_opengl() {
        assert_eq!(cube_uv(Vec3::X).0, 0);
        assert_eq!(cube_uv(-Vec3::Z), (5, Vec2::splat(0.5)));
        // On +z, +x is to the right (s grows) and +y up (v grows).
        let (f, a) = cube_uv(Vec3::new(0.5, 0.25, 1.0));
        assert_eq!(f, 4);
        assert!((a - Vec2::new(0.75, 0.625)).length() < 1e-6, "{a}");
        // On +y (looking up), +x is to the right and +z towards the bottom (t grows).
        let (f, b) = cube_uv(Vec3::new(0.5, 1.0, 0.5));
        assert_eq!(f, 2);
        assert!((b - Vec2::new(0.75, 0.25)).length() < 1e-6, "{b}");
    }
}
