//! Homogeneous clipping of triangles against the six frustum planes (Sutherland–Hodgman).
//!
//! In clip space the view volume is −w ≤ x, y, z ≤ w. Each plane is a linear function
//! d(v) = w ± x (or ± y, ± z) that is ≥ 0 inside. Sutherland–Hodgman walks the polygon's
//! edges once per plane, keeping inside vertices and inserting the intersection
//! v = a + t (b − a), t = d(a) / (d(a) − d(b)), where an edge crosses the plane. Clipping
//! before the perspective divide handles points behind the eye (w ≤ 0) correctly.
//!
//! Every vertex carries its barycentric coordinates with respect to the original triangle,
//! so the rasterizer interpolates the original vertex attributes at clipped vertices.
//! The intersection of an edge is computed from its endpoints in a canonical order, so two
//! triangles sharing a clipped edge get bit-identical new vertices (no cracks).

use crate::math::{Vec3, Vec4};

/// Bit i of an outcode is set when the vertex is outside plane i.
pub type Outcode = u8;

/// The six planes: d(v) ≥ 0 inside.
const PLANES: [Vec4; 6] = [
    Vec4::new(1.0, 0.0, 0.0, 1.0),  // left:   w + x
    Vec4::new(-1.0, 0.0, 0.0, 1.0), // right:  w − x
    Vec4::new(0.0, 1.0, 0.0, 1.0),  // bottom: w + y
    Vec4::new(0.0, -1.0, 0.0, 1.0), // top:    w − y
    Vec4::new(0.0, 0.0, 1.0, 1.0),  // near:   w + z
    Vec4::new(0.0, 0.0, -1.0, 1.0), // far:    w − z
];

/// The outcode of a clip-space point.
#[inline]
pub fn outcode(c: Vec4) -> Outcode {
    let mut code = 0;
    if c.x < -c.w {
        code |= 1;
    }
    if c.x > c.w {
        code |= 2;
    }
    if c.y < -c.w {
        code |= 4;
    }
    if c.y > c.w {
        code |= 8;
    }
    if c.z < -c.w {
        code |= 16;
    }
    if c.z > c.w {
        code |= 32;
    }
    // NaN coordinates fail every comparison above; treat them as outside everything.
    if c.is_nan() {
        code = 63;
    }
    code
}

/// A polygon vertex during clipping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipVertex {
    /// Clip-space position.
    pub pos: Vec4,
    /// Barycentric coordinates in the original triangle.
    pub bary: Vec3,
}

/// The most vertices a triangle can have after clipping by six planes (3 + 6).
pub const MAX_CLIPPED: usize = 9;

/// A small fixed-capacity polygon.
#[derive(Clone, Copy, Debug)]
pub struct Polygon {
    verts: [ClipVertex; MAX_CLIPPED],
    len: usize,
}

impl Polygon {
    fn new() -> Self {
        Self { verts: [ClipVertex { pos: Vec4::ZERO, bary: Vec3::ZERO }; MAX_CLIPPED], len: 0 }
    }

    fn push(&mut self, v: ClipVertex) {
        // A convex polygon gains at most one vertex per plane, so this never overflows.
        debug_assert!(self.len < MAX_CLIPPED);
        if self.len < MAX_CLIPPED {
            self.verts[self.len] = v;
            self.len += 1;
        }
    }

    /// The vertices.
    pub fn vertices(&self) -> &[ClipVertex] {
        &self.verts[..self.len]
    }
}

#[inline]
fn lerp_canonical(a: &ClipVertex, b: &ClipVertex, plane: Vec4) -> ClipVertex {
    // Order the endpoints canonically (by their clip coordinates) so both triangles sharing
    // this edge compute the same point.
    let (p, q) = if a.pos.to_array() <= b.pos.to_array() { (a, b) } else { (b, a) };
    let dp = plane.dot(p.pos);
    let dq = plane.dot(q.pos);
    let t = dp / (dp - dq);
    ClipVertex { pos: p.pos + (q.pos - p.pos) * t, bary: p.bary + (q.bary - p.bary) * t }
}

/// Clips the triangle (clip-space positions `pos`, with `codes` their outcodes) against the
/// planes its vertices are outside of. Returns the clipped convex polygon (empty if nothing
/// is left).
pub fn clip_triangle(pos: [Vec4; 3], codes: [Outcode; 3]) -> Polygon {
    let mut poly = Polygon::new();
    for (i, p) in pos.into_iter().enumerate() {
        poly.push(ClipVertex { pos: p, bary: Vec3::AXES[i] });
    }
    let planes = codes[0] | codes[1] | codes[2];
    for (i, plane) in PLANES.iter().enumerate() {
        if planes & (1 << i) == 0 {
            continue;
        }
        let input = poly;
        poly = Polygon::new();
        let vs = input.vertices();
        for k in 0..vs.len() {
            let a = &vs[k];
            let b = &vs[(k + 1) % vs.len()];
            let da = plane.dot(a.pos);
            let db = plane.dot(b.pos);
            if da >= 0.0 {
                poly.push(*a);
            }
            if (da >= 0.0) != (db >= 0.0) {
                poly.push(lerp_canonical(a, b, *plane));
            }
        }
        if poly.len < 3 {
            poly.len = 0;
            return poly;
        }
    }
    poly
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inside(v: &ClipVertex) -> bool {
        let c = v.pos;
        let eps = 1e-5 * c.w.abs().max(1.0);
        c.x.abs() <= c.w + eps && c.y.abs() <= c.w + eps && c.z.abs() <= c.w + eps
    }

    #[test]
    fn inside_triangle_is_unchanged() {
        let pos = [Vec4::new(0.0, 0.0, 0.0, 1.0), Vec4::new(0.5, 0.0, 0.0, 1.0), Vec4::new(0.0, 0.5, 0.0, 1.0)];
        let p = clip_triangle(pos, pos.map(outcode));
        assert_eq!(p.vertices().len(), 3);
        assert_eq!(p.vertices()[1].pos, pos[1]);
    }

    #[test]
    fn triangle_crossing_the_near_plane_behind_the_eye() {
        // One vertex behind the eye (w < 0), two in front.
        let pos = [Vec4::new(0.0, 0.0, -2.0, -1.0), Vec4::new(0.2, 0.0, 0.5, 1.0), Vec4::new(0.0, 0.2, 0.5, 1.0)];
        let p = clip_triangle(pos, pos.map(outcode));
        assert_eq!(p.vertices().len(), 4);
        for v in p.vertices() {
            assert!(inside(v), "{v:?}");
            assert!(v.pos.w > 0.0);
            // Barycentrics reproduce the position.
            let rebuilt = pos[0] * v.bary.x + pos[1] * v.bary.y + pos[2] * v.bary.z;
            assert!((rebuilt - v.pos).length() < 1e-5);
            assert!((v.bary.x + v.bary.y + v.bary.z - 1.0).abs() < 1e-5);
        }
    }

    #[test]
    fn fully_outside_gives_nothing_and_big_triangle_gets_clipped_to_the_square() {
        let out = [Vec4::new(2.0, 0.0, 0.0, 1.0), Vec4::new(3.0, 0.0, 0.0, 1.0), Vec4::new(2.0, 1.0, 0.0, 1.0)];
        assert!(clip_triangle(out, out.map(outcode)).vertices().is_empty());
        let big = [Vec4::new(-10.0, -10.0, 0.0, 1.0), Vec4::new(10.0, -10.0, 0.0, 1.0), Vec4::new(0.0, 10.0, 0.0, 1.0)];
        let p = clip_triangle(big, big.map(outcode));
        assert!(p.vertices().iter().all(inside));
        // The clipped polygon covers the whole [-1,1]^2 square: area 4.
        let v: Vec<_> = p.vertices().iter().map(|v| v.pos.truncate().truncate() / v.pos.w).collect();
        let area: f32 = (0..v.len()).map(|i| v[i].perp_dot(v[(i + 1) % v.len()])).sum::<f32>() * 0.5;
        assert!((area - 4.0).abs() < 1e-4, "{area}");
    }

    #[test]
    fn shared_edges_clip_identically() {
        let a = Vec4::new(-3.0, 0.2, 0.0, 1.0);
        let b = Vec4::new(0.5, 0.1, 0.0, 1.0);
        let c = Vec4::new(0.0, 0.9, 0.0, 1.0);
        let d = Vec4::new(0.0, -0.9, 0.0, 1.0);
        let p1 = clip_triangle([a, b, c], [a, b, c].map(outcode));
        let p2 = clip_triangle([b, a, d], [b, a, d].map(outcode));
        let on_ab = |p: &Polygon| {
            p.vertices().iter().map(|v| v.pos).find(|q| (q.x + 1.0).abs() < 1e-6 && q.y > 0.0 && q.y < 0.5).unwrap()
        };
        assert_eq!(on_ab(&p1), on_ab(&p2));
    }
}
