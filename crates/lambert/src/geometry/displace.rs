//! Displacement mapping's geometry (notes: "Displacement Mapping"): tessellate a mesh finely
//! enough, then move each vertex along its normal by the height map.
//!
//! Tessellation splits edges at their midpoints, shared between the triangles on both sides
//! (an edge is known by its two vertex indices), so the mesh stays watertight wherever it was:
//! - uniform: `levels` rounds, each splitting every edge (a triangle becomes 4ᵏ);
//! - edge-length-driven: rounds splitting only the edges longer than `max_edge`, until none
//!   is. A triangle with one, two or three split edges becomes two, three or four triangles
//!   (red-green refinement), so neighbours of a refined triangle meet it without cracks.
//!
//! New vertices interpolate their edge's positions, normals (renormalized), texture
//! coordinates and colours. After displacement the normals are recomputed from the moved
//! surface, so it is lit as the shape it has become (unlike bump mapping, which only bends
//! normals).

use super::Mesh;
use crate::math::{Vec2, Vec3};
use std::collections::HashMap;

/// The most rounds of edge-length-driven refinement.
const MAX_ROUNDS: u32 = 24;

/// `mesh` tessellated by `levels` uniform rounds, then refined until no edge is longer than
/// `max_edge` (object space), or `Err` with the triangle count when it would pass `budget`.
pub fn tessellate(mesh: &Mesh, levels: u32, max_edge: Option<f32>, budget: usize) -> Result<Mesh, usize> {
    let mut m = mesh.clone();
    for _ in 0..levels {
        let next = m.indices.len().saturating_mul(4);
        if next > budget {
            return Err(next);
        }
        m = split(&m, |_, _| true);
    }
    if let Some(max) = max_edge {
        // Refuse before any work when uniform subdivision to the edge length would pass the
        // budget (red-green refinement makes at most as many triangles).
        let estimate = m.indices.iter().fold(0usize, |n, t| {
            let longest = (0..3)
                .map(|k| (m.positions[t[k] as usize] - m.positions[t[(k + 1) % 3] as usize]).length())
                .fold(0.0f32, f32::max);
            let rounds = (longest / max).log2().ceil().clamp(0.0, 31.0) as u32;
            n.saturating_add(4usize.saturating_pow(rounds))
        });
        if estimate > budget {
            return Err(estimate);
        }
        let max2 = max * max;
        for _ in 0..MAX_ROUNDS {
            let p = m.positions.clone();
            let long = |a: u32, b: u32| (p[a as usize] - p[b as usize]).length_squared() > max2;
            let any = m.indices.iter().any(|t| (0..3).any(|k| long(t[k], t[(k + 1) % 3])));
            if !any {
                break;
            }
            let next = split(&m, long);
            if next.indices.len() > budget {
                return Err(next.indices.len());
            }
            m = next;
        }
    }
    Ok(m)
}

/// One round: every edge for which `chosen(a, b)` holds is split at its midpoint, and each
/// triangle is cut by its split edges.
fn split(m: &Mesh, chosen: impl Fn(u32, u32) -> bool) -> Mesh {
    // (Tangents are recomputed after displacement, which moves every normal.)
    let mut out = Mesh { tangents: None, ..m.clone() };
    let mut mids: HashMap<(u32, u32), u32> = HashMap::new();
    let mut mid = |out: &mut Mesh, a: u32, b: u32| -> u32 {
        let key = (a.min(b), a.max(b));
        *mids.entry(key).or_insert_with(|| {
            let (i, j) = (key.0 as usize, key.1 as usize);
            out.positions.push((out.positions[i] + out.positions[j]) * 0.5);
            if let Some(n) = &mut out.normals {
                let v = (n[i] + n[j]).normalize_or(n[i]);
                n.push(v);
            }
            for uv in [&mut out.uvs, &mut out.uvs1].into_iter().flatten() {
                let v: Vec2 = (uv[i] + uv[j]) * 0.5;
                uv.push(v);
            }
            if let Some(c) = &mut out.colors {
                let v: Vec3 = (c[i] + c[j]) * 0.5;
                c.push(v);
            }
            (out.positions.len() - 1) as u32
        })
    };
    let mut indices = Vec::with_capacity(m.indices.len() * 2);
    for &[a, b, c] in &m.indices {
        let (sab, sbc, sca) = (chosen(a, b), chosen(b, c), chosen(c, a));
        match (sab, sbc, sca) {
            (false, false, false) => indices.push([a, b, c]),
            (true, true, true) => {
                let (ab, bc, ca) = (mid(&mut out, a, b), mid(&mut out, b, c), mid(&mut out, c, a));
                indices.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
            }
            _ => {
                // Rotate so the split edges come first: (a b) split, then maybe (b c).
                let (a, b, c, s2) = match (sab, sbc, sca) {
                    (true, false, false) => (a, b, c, false),
                    (false, true, false) => (b, c, a, false),
                    (false, false, true) => (c, a, b, false),
                    (true, true, false) => (a, b, c, true),
                    (false, true, true) => (b, c, a, true),
                    _ => (c, a, b, true),
                };
                let ab = mid(&mut out, a, b);
                if s2 {
                    let bc = mid(&mut out, b, c);
                    indices.extend([[ab, b, bc], [a, ab, bc], [a, bc, c]]);
                } else {
                    indices.extend([[a, ab, c], [ab, b, c]]);
                }
            }
        }
    }
    out.indices = indices;
    out
}

/// Moves every vertex of `mesh` along its unit normal by `scale × (height − midlevel)`, with
/// `height(position, uv)` read at the vertex, then recomputes the normals.
pub fn displace(mesh: &mut Mesh, height: impl Fn(Vec3, Vec2) -> f32, scale: f32, midlevel: f32) {
    if mesh.normals.is_none() {
        mesh.compute_normals();
    }
    let normals = mesh.normals.clone().unwrap_or_default();
    for (i, p) in mesh.positions.iter_mut().enumerate() {
        let uv = mesh.uvs.as_ref().map_or(Vec2::ZERO, |uv| uv[i]);
        let h = height(*p, uv);
        let n = normals.get(i).copied().unwrap_or(Vec3::ZERO);
        let moved = *p + n * (scale * (h - midlevel));
        if moved.is_finite() {
            *p = moved;
        }
    }
    mesh.normals = None;
    mesh.compute_normals();
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetrahedron() -> Mesh {
        Mesh {
            uvs1: None,
            tangents: None,
            name: "tet".into(),
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
            normals: None,
            uvs: None,
            colors: None,
            indices: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        }
    }

    /// Every edge of a closed mesh is shared by exactly two triangles, in opposite
    /// directions.
    fn watertight(m: &Mesh) -> bool {
        let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
        for t in &m.indices {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                *edges.entry((a.min(b), a.max(b))).or_default() += if a < b { 1 } else { -1 };
            }
        }
        edges.values().all(|&v| v == 0)
    }

    #[test]
    fn uniform_levels_make_four_to_the_k_triangles_and_stay_closed() {
        for k in 0..4 {
            let m = tessellate(&tetrahedron(), k, None, usize::MAX).unwrap();
            assert_eq!(m.indices.len(), 4 * 4usize.pow(k));
            assert!(watertight(&m), "level {k}");
            // V − E + F = 2 for a closed genus-0 surface.
            let e = m.indices.len() * 3 / 2;
            assert_eq!(m.positions.len() + m.indices.len() - e, 2);
        }
    }

    #[test]
    fn edge_length_refinement_bounds_every_edge_without_cracks() {
        // A long thin triangle pair (a 10 × 1 quad) refined to edges of at most 0.3.
        let mut quad = tetrahedron();
        quad.positions = vec![Vec3::ZERO, Vec3::new(10.0, 0.0, 0.0), Vec3::new(10.0, 1.0, 0.0), Vec3::Y];
        quad.indices = vec![[0, 1, 2], [0, 2, 3]];
        let m = tessellate(&quad, 0, Some(0.3), usize::MAX).unwrap();
        for t in &m.indices {
            for k in 0..3 {
                let e = m.positions[t[k] as usize] - m.positions[t[(k + 1) % 3] as usize];
                assert!(e.length() <= 0.3 + 1e-5, "{}", e.length());
            }
        }
        // The area is kept, and the refined closed mesh stays closed.
        let area: f32 = m
            .indices
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| m.positions[i as usize]);
                (b - a).cross(c - a).length() / 2.0
            })
            .sum();
        assert!((area - 10.0).abs() < 1e-3, "{area}");
        let closed = tessellate(&tetrahedron(), 0, Some(0.2), usize::MAX).unwrap();
        assert!(watertight(&closed) && closed.indices.len() > 4);
    }

    #[test]
    fn budgets_are_enforced() {
        assert_eq!(tessellate(&tetrahedron(), 3, None, 100).unwrap_err(), 256);
        assert!(tessellate(&tetrahedron(), 0, Some(1e-4), 10_000).is_err());
    }

    #[test]
    fn vertices_move_along_their_normals_by_the_height() {
        let mut quad = tetrahedron();
        quad.positions = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 0.0, -1.0), Vec3::new(0.0, 0.0, -1.0)];
        quad.indices = vec![[0, 1, 2], [0, 2, 3]];
        let mut m = tessellate(&quad, 3, None, usize::MAX).unwrap();
        m.compute_normals();
        let h = |p: Vec3, _: Vec2| (p.x * 3.0).sin() * 0.5 + 0.5;
        let before = m.positions.clone();
        displace(&mut m, h, 0.2, 0.5);
        for (p, q) in before.iter().zip(&m.positions) {
            assert!((q.y - 0.2 * (h(*p, Vec2::ZERO) - 0.5)).abs() < 1e-6);
            assert_eq!((q.x, q.z), (p.x, p.z));
        }
        assert!(m.normals.as_ref().unwrap().iter().any(|n| n.x.abs() > 0.05), "normals follow the new surface");
    }
}
