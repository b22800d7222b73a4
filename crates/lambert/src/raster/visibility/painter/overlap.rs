//! The pairwise tests of the overlap detector: whether two screen triangles overlap in a
//! region of positive area (separating axes, then the centroid of the overlap polygon), and
//! which must be drawn first: Newell's depth-extent and plane tests, triangle–triangle
//! interpenetration, else the exact order along the viewing ray through the overlap.

use crate::math::{Vec2, Vec3};

/// How the screen triangles of [`detect_overlaps_for`](super::detect_overlaps_for) were projected.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Viewer {
    /// A perspective camera at the eye-space origin looking down −z: screen positions are
    /// an affine map of (x/d, y/d).
    #[default]
    Perspective,
    /// An orthographic camera looking down −z (the viewer at infinity towards +z): screen
    /// positions are an affine map of (x, y).
    Orthographic,
}

/// Per-triangle data of the detector.
pub(super) struct Prepared {
    pub(super) lo: Vec2,
    pub(super) hi: Vec2,
    pub(super) dmin: f32,
    pub(super) dmax: f32,
    pub(super) normal: Vec3,
    pub(super) offset: f32,
}

/// The result of comparing one pair.
pub(super) enum PairOrder {
    /// No overlap, or nothing to order (coplanar).
    None,
    /// The first must be drawn before the second.
    Before(u32, u32),
    /// Newell's tests fail but the exact test orders them.
    Undecided(u32, u32),
    /// They intersect.
    Interpenetrating,
}

/// What comparing a pair needs.
pub(super) struct Pair<'a> {
    pub(super) eye: &'a [[Vec3; 3]],
    pub(super) screen: &'a [[Vec2; 3]],
    pub(super) prepared: &'a [Option<Prepared>],
    pub(super) seps: f32,
    pub(super) deps: f32,
    pub(super) viewer: Viewer,
}

/// Where a triangle lies relative to a plane, seen from the eye.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    On,
    Near,
    Far,
    Straddles,
}

impl Pair<'_> {
    fn prep(&self, i: u32) -> &Prepared {
        self.prepared[i as usize].as_ref().unwrap_or_else(|| unreachable!("only prepared triangles are paired"))
    }

    /// Side of triangle `t` relative to the plane of triangle `plane`; `None` when the plane
    /// passes through the eye (seen edge-on).
    fn side(&self, t: u32, plane: u32) -> Option<Side> {
        let q = self.prep(plane);
        // The viewer's side: the sign of the plane at the origin, or of n·(+z) at infinity.
        let eye_sign = match self.viewer {
            Viewer::Perspective if q.offset.abs() > self.deps => q.offset.signum(),
            Viewer::Orthographic if q.normal.z.abs() > 1e-6 => q.normal.z.signum(),
            _ => return None,
        };
        let (mut near, mut far) = (false, false);
        for p in &self.eye[t as usize] {
            let s = (q.normal.dot(*p) + q.offset) * eye_sign;
            near |= s > self.deps;
            far |= s < -self.deps;
        }
        Some(match (near, far) {
            (false, false) => Side::On,
            (true, false) => Side::Near,
            (false, true) => Side::Far,
            (true, true) => Side::Straddles,
        })
    }

    pub(super) fn order(&self, i: u32, j: u32) -> PairOrder {
        let (si, sj) = (&self.screen[i as usize], &self.screen[j as usize]);
        let Some(overlap) = screen_overlap(si, sj, self.seps) else { return PairOrder::None };
        let (pi, pj) = (self.prep(i), self.prep(j));
        // Test 1: depth extents.
        if pi.dmax <= pj.dmin + self.deps && pi.dmin < pj.dmax {
            return PairOrder::Before(j, i);
        }
        if pj.dmax <= pi.dmin + self.deps && pj.dmin < pi.dmax {
            return PairOrder::Before(i, j);
        }
        // Test 2: planes.
        let (i_vs_j, j_vs_i) = (self.side(i, j), self.side(j, i));
        if i_vs_j == Some(Side::On) || j_vs_i == Some(Side::On) {
            // Coplanar (or a vertex-less touch of planes): z-fighting, not an ordering problem.
            if i_vs_j == Some(Side::On) && j_vs_i == Some(Side::On) {
                return PairOrder::None;
            }
        }
        let i_first = i_vs_j == Some(Side::Far) || j_vs_i == Some(Side::Near);
        let j_first = j_vs_i == Some(Side::Far) || i_vs_j == Some(Side::Near);
        match (i_first, j_first) {
            (true, false) => return PairOrder::Before(i, j),
            (false, true) => return PairOrder::Before(j, i),
            _ => {}
        }
        // Test 3: interpenetration, else the exact order along the ray through the overlap.
        if self.interpenetrate(i, j) {
            return PairOrder::Interpenetrating;
        }
        match self.nearer_at(i, j, overlap) {
            Some(true) => PairOrder::Undecided(j, i),
            Some(false) => PairOrder::Undecided(i, j),
            None => PairOrder::None,
        }
    }

    /// Whether triangles `i` and `j` intersect (more than touching).
    fn interpenetrate(&self, i: u32, j: u32) -> bool {
        let (pi, pj) = (self.prep(i), self.prep(j));
        let dir = pi.normal.cross(pj.normal);
        if dir.length() < 1e-6 {
            return false;
        }
        let dir = dir.normalize();
        let interval = |t: u32, plane: &Prepared| -> Option<(f32, f32)> {
            let v = &self.eye[t as usize];
            let d = v.map(|p| plane.normal.dot(p) + plane.offset);
            if !(d.iter().any(|&x| x > self.deps) && d.iter().any(|&x| x < -self.deps)) {
                return None;
            }
            let (mut lo, mut hi) = (f32::MAX, f32::MIN);
            let mut add = |p: Vec3| {
                let s = dir.dot(p);
                (lo, hi) = (lo.min(s), hi.max(s));
            };
            for a in 0..3 {
                let b = (a + 1) % 3;
                if d[a].abs() <= self.deps {
                    add(v[a]);
                }
                if (d[a] > self.deps && d[b] < -self.deps) || (d[a] < -self.deps && d[b] > self.deps) {
                    add(v[a] + (v[b] - v[a]) * (d[a] / (d[a] - d[b])));
                }
            }
            Some((lo, hi))
        };
        let (Some(a), Some(b)) = (interval(i, pj), interval(j, pi)) else { return false };
        a.1.min(b.1) - a.0.max(b.0) > self.deps
    }

    /// Whether triangle `i` is nearer than `j` along the ray through the screen point `at`
    /// (inside both screen triangles); `None` if the ray misses a plane.
    fn nearer_at(&self, i: u32, j: u32, at: Vec2) -> Option<bool> {
        let b = barycentric(&self.screen[i as usize], at)?;
        let e = &self.eye[i as usize];
        let q = self.prep(j);
        match self.viewer {
            Viewer::Perspective => {
                // Perspective-correct: eye-space weights are the screen weights over depth.
                let w = Vec3::new(b.x / -e[0].z, b.y / -e[1].z, b.z / -e[2].z);
                let x = (e[0] * w.x + e[1] * w.y + e[2] * w.z) / (w.x + w.y + w.z);
                let denom = q.normal.dot(x);
                if denom.abs() < f32::MIN_POSITIVE {
                    return None;
                }
                // The ray t·x meets j's plane at t; i is at t = 1.
                Some(-q.offset / denom > 1.0)
            }
            Viewer::Orthographic => {
                let x = e[0] * b.x + e[1] * b.y + e[2] * b.z;
                if q.normal.z.abs() < 1e-6 {
                    return None;
                }
                // j's plane on the line through x parallel to z; the viewer is towards +z.
                let zj = -(q.normal.x * x.x + q.normal.y * x.y + q.offset) / q.normal.z;
                Some(x.z > zj)
            }
        }
    }
}

/// Barycentric coordinates of `p` in the 2D triangle `t`.
fn barycentric(t: &[Vec2; 3], p: Vec2) -> Option<Vec3> {
    let area = (t[1] - t[0]).perp_dot(t[2] - t[0]);
    if area == 0.0 {
        return None;
    }
    let b1 = (p - t[0]).perp_dot(t[2] - t[0]) / area;
    let b2 = (t[1] - t[0]).perp_dot(p - t[0]) / area;
    Some(Vec3::new(1.0 - b1 - b2, b1, b2))
}

/// The centroid of the overlap of two screen triangles, if it has a width above `eps`.
fn screen_overlap(a: &[Vec2; 3], b: &[Vec2; 3], eps: f32) -> Option<Vec2> {
    // Separating axes: the six edge normals.
    for t in [a, b] {
        for k in 0..3 {
            let e = t[(k + 1) % 3] - t[k];
            let len = e.length();
            if len == 0.0 {
                continue;
            }
            let axis = e.perp() / len;
            let proj = |u: &[Vec2; 3]| {
                let s = u.map(|p| axis.dot(p));
                (s[0].min(s[1]).min(s[2]), s[0].max(s[1]).max(s[2]))
            };
            let (pa, pb) = (proj(a), proj(b));
            if pa.1.min(pb.1) - pa.0.max(pb.0) <= eps {
                return None;
            }
        }
    }
    // Clip a by b (Sutherland–Hodgman in 2D, against b's edges as inside half-planes).
    let orient = (b[1] - b[0]).perp_dot(b[2] - b[0]).signum();
    let mut poly: Vec<Vec2> = a.to_vec();
    for k in 0..3 {
        let (p0, p1) = (b[k], b[(k + 1) % 3]);
        let inside = |p: Vec2| (p1 - p0).perp_dot(p - p0) * orient;
        let mut out = Vec::with_capacity(poly.len() + 1);
        for m in 0..poly.len() {
            let (u, v) = (poly[m], poly[(m + 1) % poly.len()]);
            let (du, dv) = (inside(u), inside(v));
            if du >= 0.0 {
                out.push(u);
            }
            if (du >= 0.0) != (dv >= 0.0) {
                out.push(u + (v - u) * (du / (du - dv)));
            }
        }
        poly = out;
        if poly.is_empty() {
            return None;
        }
    }
    Some(poly.iter().copied().sum::<Vec2>() / poly.len() as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn screen_overlap_ignores_shared_edges() {
        let a = [Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0)];
        let b = [Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0)];
        assert!(screen_overlap(&a, &b, 1e-6).is_none());
        let c = [Vec2::new(0.2, 0.2), Vec2::new(2.0, 0.2), Vec2::new(0.2, 2.0)];
        let at = screen_overlap(&a, &c, 1e-6).unwrap();
        assert!(barycentric(&a, at).unwrap().min_element() > 0.0);
        assert!(barycentric(&c, at).unwrap().min_element() > 0.0);
    }
}
