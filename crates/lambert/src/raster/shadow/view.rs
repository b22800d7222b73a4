//! Where a shadow map looks from, and how it maps light space to its texels: an
//! orthographic view for a directional light, fitted to what the camera can see of the
//! scene; a perspective view along a spot light's axis; six 90° views for a point light.

use crate::geometry::Aabb;
use crate::math::Vec3;

/// The widest spot cone (half-angle) one perspective map covers; wider cones get a cube.
pub const MAX_SPOT_HALF_ANGLE: f32 = 75.0 * std::f32::consts::PI / 180.0;

/// How a view projects light space (x right, y up, z the depth along the light) to its map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Texel (x − x0)·sx, (y − y0)·sy; depth z.
    Ortho {
        /// Light-space corner of the map.
        x0: f32,
        /// Light-space corner of the map.
        y0: f32,
        /// Texels per light-space unit.
        sx: f32,
        /// Texels per light-space unit.
        sy: f32,
    },
    /// Texel (½ + ½·f·x/z)·size, likewise y; depth z (≥ `near`).
    Perspective {
        /// 1 / tan(half the field of view).
        f: f32,
        /// The nearest depth a caster is kept at (triangles are clipped there).
        near: f32,
    },
}

/// One shadow map's view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Light space's origin, world space.
    pub origin: Vec3,
    /// Light space's axes, world space: right, up, and the direction the light travels.
    pub axes: [Vec3; 3],
    /// World to map.
    pub projection: Projection,
    /// Texels per side.
    pub size: u32,
}

impl View {
    /// `p` (world) in light space.
    #[inline]
    pub fn in_light_space(&self, p: Vec3) -> Vec3 {
        let d = p - self.origin;
        Vec3::new(d.dot(self.axes[0]), d.dot(self.axes[1]), d.dot(self.axes[2]))
    }

    /// The map position (texel units, texel centres at i + ½) and depth of a light-space
    /// point, or `None` in front of a perspective view's near plane.
    #[inline]
    pub fn on_map(&self, l: Vec3) -> Option<(f32, f32, f32)> {
        match self.projection {
            Projection::Ortho { x0, y0, sx, sy } => Some(((l.x - x0) * sx, (l.y - y0) * sy, l.z)),
            Projection::Perspective { f, near } => {
                if l.z < near {
                    return None;
                }
                let k = 0.5 * f / l.z * self.size as f32;
                let h = 0.5 * self.size as f32;
                Some((h + k * l.x, h + k * l.y, l.z))
            }
        }
    }

    /// The world size of one texel at depth `z` (the larger side, for the bias).
    #[inline]
    pub fn texel_world(&self, z: f32) -> f32 {
        match self.projection {
            Projection::Ortho { sx, sy, .. } => 1.0 / sx.min(sy),
            Projection::Perspective { f, .. } => 2.0 * z / (f * self.size as f32),
        }
    }
}

/// Right and up axes completing the unit direction `w`.
pub fn axes(w: Vec3) -> [Vec3; 3] {
    let up = if w.y.abs() < 0.9 { Vec3::Y } else { Vec3::X };
    let right = up.cross(w).normalize();
    [right, w.cross(right), w]
}

/// A directional light's view: orthographic along `direction`, over the part of the scene
/// (`bounds`) that the camera's view volume (`frustum`, its eight corners) can see, widened
/// by `margin` texels so that filters near the edge read inside the map. Every caster of
/// the scene lies within its depth range, wherever it is.
pub fn directional(direction: Vec3, bounds: &Aabb, frustum: &[Vec3; 8], size: u32, margin: u32) -> View {
    let origin = bounds.center();
    let axes = axes(direction);
    let mut view = View { origin, axes, projection: Projection::Ortho { x0: 0.0, y0: 0.0, sx: 1.0, sy: 1.0 }, size };
    let rect = |points: &mut dyn Iterator<Item = Vec3>| {
        points.fold([f32::INFINITY, f32::INFINITY, f32::NEG_INFINITY, f32::NEG_INFINITY], |r, p| {
            let l = view.in_light_space(p);
            [r[0].min(l.x), r[1].min(l.y), r[2].max(l.x), r[3].max(l.y)]
        })
    };
    let scene = rect(&mut corners(bounds).into_iter());
    let seen = rect(&mut frustum.iter().copied());
    let mut r = [scene[0].max(seen[0]), scene[1].max(seen[1]), scene[2].min(seen[2]), scene[3].min(seen[3])];
    if !(r[0] < r[2] && r[1] < r[3]) {
        // The camera sees none of the scene: any map will do.
        r = scene;
    }
    let floor = 1e-6 * bounds.extent().length().max(f32::MIN_POSITIVE);
    let usable = size.saturating_sub(2 * margin).max(1) as f32;
    let (wx, wy) = ((r[2] - r[0]).max(floor), (r[3] - r[1]).max(floor));
    let (sx, sy) = (usable / wx, usable / wy);
    let m = margin as f32;
    view.projection = Projection::Ortho { x0: r[0] - m / sx, y0: r[1] - m / sy, sx, sy };
    view
}

/// A perspective view from `position` along the unit `direction`, covering the half-angle
/// `half_angle` (plus `margin` texels), with casters kept from `near` on.
pub fn perspective(position: Vec3, direction: Vec3, half_angle: f32, size: u32, margin: u32, near: f32) -> View {
    let usable = size.saturating_sub(2 * margin).max(1) as f32;
    // tan of the widened half-angle: the map's half-width in texels is size/2 for
    // usable/2 texels of the cone.
    let t = half_angle.tan() * size as f32 / usable;
    View { origin: position, axes: axes(direction), projection: Projection::Perspective { f: 1.0 / t, near }, size }
}

/// The six 90° views of a point light, in the order +x, −x, +y, −y, +z, −z (the face that a
/// direction's largest component names, [`cube_face`]).
pub fn cube(position: Vec3, size: u32, near: f32) -> [View; 6] {
    let dirs = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
    dirs.map(|d| View { origin: position, axes: axes(d), projection: Projection::Perspective { f: 1.0, near }, size })
}

/// The cube face ([`cube`]'s order) that direction `d` leaves through.
#[inline]
pub fn cube_face(d: Vec3) -> usize {
    let a = d.abs();
    if a.x >= a.y && a.x >= a.z {
        usize::from(d.x < 0.0)
    } else if a.y >= a.z {
        2 + usize::from(d.y < 0.0)
    } else {
        4 + usize::from(d.z < 0.0)
    }
}

/// The eight corners of a box.
pub fn corners(b: &Aabb) -> [Vec3; 8] {
    std::array::from_fn(|k| {
        Vec3::new(
            if k & 1 == 0 { b.min.x } else { b.max.x },
            if k & 2 == 0 { b.min.y } else { b.max.y },
            if k & 4 == 0 { b.min.z } else { b.max.z },
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_are_orthonormal_for_any_direction() {
        for w in [Vec3::X, Vec3::Y, -Vec3::Y, Vec3::new(1.0, -2.0, 0.5).normalize()] {
            let [u, v, n] = axes(w);
            for (a, b) in [(u, v), (v, n), (u, n)] {
                assert!(a.dot(b).abs() < 1e-6);
            }
            assert!((u.length() - 1.0).abs() < 1e-6 && (v.length() - 1.0).abs() < 1e-6 && n == w);
        }
    }

    #[test]
    fn an_orthographic_fit_keeps_the_seen_part_and_its_margin() {
        let bounds = Aabb { min: Vec3::splat(-10.0), max: Vec3::splat(10.0) };
        // A frustum that sees x, z ∈ [−1, 1] only, looked at from straight above.
        let seen = Aabb { min: Vec3::new(-1.0, -10.0, -1.0), max: Vec3::new(1.0, 10.0, 1.0) };
        let v = directional(-Vec3::Y, &bounds, &corners(&seen), 100, 5);
        for p in corners(&seen) {
            let (x, y, _) = v.on_map(v.in_light_space(p)).unwrap();
            assert!((4.99..=95.01).contains(&x) && (4.99..=95.01).contains(&y), "{x} {y}");
        }
        let (x, _, _) = v.on_map(v.in_light_space(Vec3::new(-1.0, 0.0, -1.0))).unwrap();
        assert!((x - 5.0).abs() < 1e-3 || (x - 95.0).abs() < 1e-3, "{x}");
        // Depth: every caster of the scene lies in front of the map.
        let (_, _, top) = v.on_map(v.in_light_space(Vec3::new(0.0, 10.0, 0.0))).unwrap();
        let (_, _, bottom) = v.on_map(v.in_light_space(Vec3::new(0.0, -10.0, 0.0))).unwrap();
        assert!(top < bottom);
    }

    #[test]
    fn cube_faces_see_their_own_directions_inside_the_map() {
        let faces = cube(Vec3::ONE, 64, 1e-3);
        for d in [Vec3::new(1.0, 0.9, -0.9), Vec3::new(0.1, -1.0, 0.3), Vec3::new(-0.5, 0.5, -1.0)] {
            let f = cube_face(d);
            let (x, y, z) = faces[f].on_map(faces[f].in_light_space(Vec3::ONE + d)).unwrap();
            assert!((0.0..=64.0).contains(&x) && (0.0..=64.0).contains(&y), "{f}: {x} {y}");
            assert!((z - d.abs().max_element()).abs() < 1e-6, "depth is the major axis");
        }
    }

    #[test]
    fn perspective_maps_put_the_cone_inside_the_margin() {
        let v = perspective(Vec3::ZERO, -Vec3::Z, 0.5, 128, 4, 1e-3);
        let edge = Vec3::new(0.5f32.tan(), 0.0, -1.0);
        let (x, y, z) = v.on_map(v.in_light_space(edge)).unwrap();
        assert!((x - 124.0).abs() < 1e-3 || (x - 4.0).abs() < 1e-3, "{x}");
        assert!((y - 64.0).abs() < 1e-3 && (z - 1.0).abs() < 1e-6);
        assert!(v.on_map(v.in_light_space(Vec3::new(0.0, 0.0, 1.0))).is_none(), "behind the light");
    }
}
