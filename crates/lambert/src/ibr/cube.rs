//! Cube maps: six 90° square views about a point, in OpenGL's cube-map layout, the one the
//! environment maps read ([`crate::texture::environment::cube_uv`]), so a captured cube is
//! also an environment map.
//!
//! Faces in order +x, −x, +y, −y, +z, −z (panorama space). Face f holds the directions
//! whose largest coordinate is along its axis; its texel (column, row) of S × S lies at
//! (s, t) = ((column + ½)/S, (row + ½)/S) with OpenGL's per-face s_c = 2s − 1, t_c = 2t − 1:
//!
//! ```text
//! face  direction        face  direction
//! +x    ( 1, −t_c, −s_c)  −x    (−1, −t_c,  s_c)
//! +y    ( s_c, 1,  t_c)   −y    ( s_c, −1, −t_c)
//! +z    ( s_c, −t_c, 1)   −z    (−s_c, −t_c, −1)
//! ```
//!
//! Seen from the centre, each face is the view of a camera looking along the face's axis
//! with its up vector −(t direction) (+y for the four side faces, −z for +y, +z for −y),
//! mirrored left to right (OpenGL's cube maps are left-handed): [`face_camera`] gives that
//! camera and [`CubeMap::from_views`] mirrors its renders into place.
//!
//! A lookup is bilinear across face edges: the four texel centres around the direction's
//! position on its face, where one falls off the face, are continued onto the neighbouring
//! face through their direction (the texel of the extended face plane), so the filter has no
//! seam at the cube's edges.

use super::unrolled::Unrolled;
use crate::camera::Panorama;
use crate::image::Image;
use crate::math::{Mat3, Vec3};
use crate::texture::environment::cube_uv;
use crate::{Error, Result};

/// Six square faces (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct CubeMap {
    faces: [Image<Vec3>; 6],
}

/// The axes of the six faces, in order.
pub const FACE_AXES: [Vec3; 6] = [Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z];

/// Panorama from face-camera space (a rotation) of the camera whose view, mirrored left to
/// right, is face `face` (0–5).
pub fn face_camera(face: usize) -> Mat3 {
    let forward = FACE_AXES[face];
    let up = match face {
        2 => Vec3::NEG_Z,
        3 => Vec3::Z,
        _ => Vec3::Y,
    };
    let right = forward.cross(up);
    // Camera space: x right, y up, looking down −z.
    Mat3::from_cols(right, up, -forward)
}

/// The direction of position (s_c, t_c) ∈ [−1, 1]² (extended beyond for neighbours) on
/// face `face` (the table of the module docs).
pub fn face_direction(face: usize, sc: f32, tc: f32) -> Vec3 {
    match face {
        0 => Vec3::new(1.0, -tc, -sc),
        1 => Vec3::new(-1.0, -tc, sc),
        2 => Vec3::new(sc, 1.0, tc),
        3 => Vec3::new(sc, -1.0, -tc),
        4 => Vec3::new(sc, -tc, 1.0),
        _ => Vec3::new(-sc, -tc, -1.0),
    }
}

impl CubeMap {
    /// A cube from its six faces in OpenGL's layout.
    ///
    /// # Errors
    /// Faces that are not square, empty, or not all the same size.
    pub fn new(faces: [Image<Vec3>; 6]) -> Result<Self> {
        let s = faces[0].width();
        if s == 0 || faces.iter().any(|f| f.width() != s || f.height() != s) {
            return Err(Error::invalid("cube map", "needs six non-empty square faces of one size"));
        }
        Ok(Self { faces })
    }

    /// A cube from the renders of the six [`face_camera`]s (each mirrored into place).
    ///
    /// # Errors
    /// As [`CubeMap::new`].
    pub fn from_views(views: [Image<Vec3>; 6]) -> Result<Self> {
        Self::new(views.map(|v| {
            let (w, h) = (v.width(), v.height());
            let mut out = v.clone();
            for y in 0..h {
                for x in 0..w {
                    *out.get_mut(x, y) = *v.get(w - 1 - x, y);
                }
            }
            out
        }))
    }

    /// A cube from a 6S × S strip of its faces side by side (+x, −x, +y, −y, +z, −z).
    ///
    /// # Errors
    /// When the strip is not six squares wide.
    pub fn from_strip(strip: &Image<Vec3>) -> Result<Self> {
        let s = strip.height();
        if s == 0 || strip.width() != 6 * s {
            return Err(Error::invalid(
                "cube map",
                format!("a cube strip is 6 faces side by side (6S × S), not {}×{}", strip.width(), s),
            ));
        }
        let face = |f: u32| {
            let mut out = Image::new(s, s, Vec3::ZERO);
            for y in 0..s {
                for x in 0..s {
                    *out.get_mut(x, y) = *strip.get(f * s + x, y);
                }
            }
            out
        };
        Self::new([face(0), face(1), face(2), face(3), face(4), face(5)])
    }

    /// The faces side by side in one 6S × S image (the file layout).
    pub fn to_strip(&self) -> Image<Vec3> {
        let s = self.size();
        let mut strip = Image::new(6 * s, s, Vec3::ZERO);
        for (f, face) in self.faces.iter().enumerate() {
            strip.paste(face, f as u32 * s, 0).expect("a face fits its place in the strip");
        }
        strip
    }

    /// The faces' edge length S, pixels.
    pub fn size(&self) -> u32 {
        self.faces[0].width()
    }

    /// The faces, in order.
    pub fn faces(&self) -> &[Image<Vec3>; 6] {
        &self.faces
    }

    /// The texel at (column, row) of face `face`, continued onto the neighbouring face when
    /// outside this one (see the module docs).
    fn texel(&self, face: usize, column: i64, row: i64) -> Vec3 {
        let s = self.size() as i64;
        if (0..s).contains(&column) && (0..s).contains(&row) {
            return *self.faces[face].get(column as u32, row as u32);
        }
        let to_c = |i: i64| 2.0 * (i as f32 + 0.5) / s as f32 - 1.0;
        let (f, uv) = cube_uv(face_direction(face, to_c(column), to_c(row)));
        let at = |v: f32| ((v * s as f32) as i64).clamp(0, s - 1) as u32;
        *self.faces[f].get(at(uv.x), at(1.0 - uv.y))
    }

    /// The bilinearly filtered colour along panorama-space direction `d`.
    pub fn sample(&self, d: Vec3) -> Vec3 {
        let (face, uv) = cube_uv(d);
        let s = self.size() as f32;
        let (fx, fy) = (uv.x * s - 0.5, (1.0 - uv.y) * s - 0.5);
        let (x0, y0) = (fx.floor(), fy.floor());
        let (tx, ty) = (fx - x0, fy - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let top = self.texel(face, x0, y0).lerp(self.texel(face, x0 + 1, y0), tx);
        let bottom = self.texel(face, x0, y0 + 1).lerp(self.texel(face, x0 + 1, y0 + 1), tx);
        top.lerp(bottom, ty)
    }

    /// The equirectangular panorama of `width` × `height` assembled from the faces.
    pub fn to_equirect(&self, width: u32, height: u32) -> Unrolled {
        Unrolled::from_fn(width, height, Panorama::Spherical, |d| Some(self.sample(d)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cube whose texels hold their own direction, made from the face table.
    fn directions(s: u32) -> CubeMap {
        let face = |f: usize| {
            let mut im = Image::new(s, s, Vec3::ZERO);
            for y in 0..s {
                for x in 0..s {
                    let c = |i: u32| 2.0 * (i as f32 + 0.5) / s as f32 - 1.0;
                    *im.get_mut(x, y) = face_direction(f, c(x), c(y)).normalize();
                }
            }
            im
        };
        CubeMap::new([face(0), face(1), face(2), face(3), face(4), face(5)]).unwrap()
    }

    #[test]
    fn the_face_table_inverts_the_environment_lookup() {
        for f in 0..6 {
            for (sc, tc) in [(0.0, 0.0), (0.5, -0.25), (-0.9, 0.8)] {
                let (g, uv) = cube_uv(face_direction(f, sc, tc));
                assert_eq!(f, g);
                assert!((uv.x - (sc + 1.0) / 2.0).abs() < 1e-6 && (1.0 - uv.y - (tc + 1.0) / 2.0).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn face_cameras_see_their_face_mirrored() {
        for (f, axis) in FACE_AXES.iter().enumerate() {
            let m = face_camera(f);
            assert!((m.determinant() - 1.0).abs() < 1e-6, "a rotation");
            // The camera's view direction is the face's axis; its right is the face's −s.
            assert!((m * -Vec3::Z).abs_diff_eq(*axis, 1e-6));
            let right = m * Vec3::X;
            let ds = face_direction(f, 0.1, 0.0) - face_direction(f, 0.0, 0.0);
            assert!(right.dot(ds) < 0.0, "face {f}");
            let up = m * Vec3::Y;
            let dt = face_direction(f, 0.0, 0.1) - face_direction(f, 0.0, 0.0);
            assert!(up.dot(dt) < 0.0, "face {f}: t grows down the image");
        }
    }

    #[test]
    fn lookups_are_continuous_across_face_edges() {
        let cube = directions(16);
        // Directions on, near and across edges and corners interpolate smoothly.
        for d in [Vec3::new(1.0, 1.0, 0.3), Vec3::new(1.0, 0.999, -1.0), Vec3::new(-0.5, 1.0, 1.0), Vec3::ONE] {
            let d = d.normalize();
            let s = cube.sample(d);
            assert!((s.normalize() - d).length() < 0.06, "{d}: {s}");
        }
        let strip = cube.to_strip();
        assert_eq!(CubeMap::from_strip(&strip).unwrap(), cube);
        assert!(CubeMap::from_strip(&Image::new(10, 2, Vec3::ZERO)).is_err());
    }
}
