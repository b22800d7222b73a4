//! The depth render of a shadow map: every triangle of the scene, seen from the light,
//! keeping at each texel the nearest depth (the notes' z-buffer, with no colour).
//!
//! Depth is stored linearly (light-space z). An orthographic view interpolates z, which is
//! affine on the map; a perspective one interpolates 1/z, which is (z itself is not) and
//! inverts it per texel, after clipping triangles at the near plane. Edges are inclusive:
//! a texel centre on an edge shared by two triangles is written by both, which a
//! minimum-depth buffer does not mind (and no crack can open between them). The result does
//! not depend on the order of the triangles (the minimum is exact), so bands of texel rows
//! are rendered in parallel, each with the triangles binned to it.
//!
//! A caster may have a cut-out test (masked materials, [`Caster::cutout`]): its triangles
//! are drawn only at the texels where the test passes at the texel centre's point of the
//! original triangle (perspective-correct for perspective views), so leaves and fences cast
//! the shadows of their alpha, as the ray tracer's shadow rays see them.

use super::view::{Projection, View};
use crate::math::{Mat4, Vec3};
use rayon::prelude::*;

/// Texel rows per band of parallel work.
const BAND: u32 = 16;

/// A triangle on the map: texel-space x, y and the interpolated depth attribute (z, or 1/z
/// for perspective views) of its corners, and its cut-out record (an index into the
/// render's [`Cut`]s, or [`NO_CUT`]).
#[derive(Clone, Copy, Debug)]
struct MapTriangle {
    x: [f32; 3],
    y: [f32; 3],
    a: [f32; 3],
    cut: u32,
}

/// [`MapTriangle::cut`] of a triangle without a cut-out test.
const NO_CUT: u32 = u32::MAX;

/// Where a map triangle of a caster with a cut-out test comes from: the caster, the
/// triangle, and the barycentrics of the map triangle's corners in it (a part of it after
/// near-plane clipping).
#[derive(Clone, Copy, Debug)]
struct Cut {
    caster: u32,
    tri: u32,
    corners: [Vec3; 3],
}

/// The cut-out test of a caster: whether triangle `tri` is there at barycentrics `b`.
pub type Cutout<'a> = &'a (dyn Fn(u32, Vec3) -> bool + Sync);

/// One object's triangles: its object-space positions and indices, and world from object.
pub struct Caster<'a> {
    /// Object-space positions.
    pub positions: &'a [Vec3],
    /// Triangles.
    pub indices: &'a [[u32; 3]],
    /// World from object.
    pub world_from_object: Mat4,
    /// The alpha test of a masked material (`None`: every texel a triangle covers).
    pub cutout: Option<Cutout<'a>>,
}

/// The depth map of `casters` seen through `view`: `size²` linear depths, row by row, +∞
/// where nothing was drawn.
pub fn render(view: &View, casters: &[Caster]) -> Vec<f32> {
    let size = view.size;
    let mut triangles = Vec::new();
    let mut cuts = Vec::new();
    for (ci, c) in casters.iter().enumerate() {
        let light: Vec<Vec3> =
            c.positions.par_iter().map(|&p| view.in_light_space(c.world_from_object.transform_point3(p))).collect();
        const PART: usize = 8192;
        let parts: Vec<(Vec<MapTriangle>, Vec<Cut>)> = c
            .indices
            .par_chunks(PART)
            .enumerate()
            .map(|(part, chunk)| {
                let (mut out, mut part_cuts) = (Vec::new(), Vec::new());
                let mut corners = Vec::new();
                for (k, t) in chunk.iter().enumerate() {
                    if let Some(l) = t.iter().map(|&k| light.get(k as usize).copied()).collect::<Option<Vec<_>>>() {
                        let first = out.len();
                        project(view, [l[0], l[1], l[2]], &mut out, c.cutout.is_some().then_some(&mut corners));
                        // The cut records (indices local to the part, made global below).
                        for (m, corners) in out[first..].iter_mut().zip(corners.drain(..)) {
                            m.cut = part_cuts.len() as u32;
                            part_cuts.push(Cut { caster: ci as u32, tri: (part * PART + k) as u32, corners });
                        }
                    }
                }
                (out, part_cuts)
            })
            .collect();
        for (mut out, part_cuts) in parts {
            let base = cuts.len() as u32;
            for m in &mut out {
                if m.cut != NO_CUT {
                    m.cut += base;
                }
            }
            triangles.extend(out);
            cuts.extend(part_cuts);
        }
    }
    // Bin each triangle to the bands of rows it spans (counting, then filling).
    let bands = size.div_ceil(BAND) as usize;
    let span = |t: &MapTriangle| {
        let (lo, hi) =
            (t.y.iter().copied().fold(f32::INFINITY, f32::min), t.y.iter().copied().fold(f32::NEG_INFINITY, f32::max));
        let first = ((lo - 0.5).ceil().max(0.0) as u32 / BAND) as usize;
        let last = (((hi - 0.5).floor().min(size as f32 - 1.0)).max(0.0) as u32 / BAND) as usize;
        (first, last.min(bands - 1))
    };
    let mut start = vec![0u32; bands + 1];
    for t in &triangles {
        let (a, b) = span(t);
        for s in &mut start[a + 1..=b + 1] {
            *s += 1;
        }
    }
    for i in 0..bands {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut binned = vec![0u32; start[bands] as usize];
    for (i, t) in triangles.iter().enumerate() {
        let (a, b) = span(t);
        for f in &mut fill[a..=b] {
            binned[*f as usize] = i as u32;
            *f += 1;
        }
    }
    let perspective = matches!(view.projection, Projection::Perspective { .. });
    let mut depth = vec![f32::INFINITY; size as usize * size as usize];
    depth.par_chunks_mut(BAND as usize * size as usize).enumerate().for_each(|(b, rows)| {
        let y0 = b as u32 * BAND;
        let y1 = (y0 + BAND).min(size);
        for &i in &binned[start[b] as usize..start[b + 1] as usize] {
            let t = &triangles[i as usize];
            match cuts.get(t.cut as usize) {
                None => draw(t, rows, (size, y0, y1), perspective, |_| true),
                Some(cut) => {
                    let Some(test) = casters[cut.caster as usize].cutout else { continue };
                    // The texel centre's barycentrics in the map triangle, perspective-corrected
                    // (the attribute a is 1/z), then in the original triangle.
                    let keep = |w: [f64; 3]| {
                        let q = if perspective {
                            [w[0] * t.a[0] as f64, w[1] * t.a[1] as f64, w[2] * t.a[2] as f64]
                        } else {
                            w
                        };
                        let sum = q[0] + q[1] + q[2];
                        if sum == 0.0 || !sum.is_finite() {
                            return false;
                        }
                        let b = cut.corners[0] * (q[0] / sum) as f32
                            + cut.corners[1] * (q[1] / sum) as f32
                            + cut.corners[2] * (q[2] / sum) as f32;
                        test(cut.tri, b)
                    };
                    draw(t, rows, (size, y0, y1), perspective, keep);
                }
            }
        }
    });
    depth
}

/// The parts of a light-space triangle on the map (clipped at a perspective view's near
/// plane), pushed to `out`; nothing for a triangle entirely off the map or non-finite. With
/// `corners`, each part's corners as barycentrics of the triangle are pushed there too.
fn project(view: &View, l: [Vec3; 3], out: &mut Vec<MapTriangle>, mut corners: Option<&mut Vec<[Vec3; 3]>>) {
    if !l.iter().all(|p| p.is_finite()) {
        return;
    }
    let mut push = |p: [Vec3; 3], b: [Vec3; 3]| {
        let m = p.map(|q| view.on_map(q).unwrap_or((f32::NAN, f32::NAN, f32::NAN)));
        let (x, y) = (m.map(|v| v.0), m.map(|v| v.1));
        let size = view.size as f32;
        let off = x.iter().all(|&v| v < 0.0)
            || y.iter().all(|&v| v < 0.0)
            || x.iter().all(|&v| v > size)
            || y.iter().all(|&v| v > size)
            || !(x.iter().chain(&y).all(|v| v.is_finite()));
        if off {
            return;
        }
        let a = match view.projection {
            Projection::Ortho { .. } => m.map(|v| v.2),
            Projection::Perspective { .. } => m.map(|v| 1.0 / v.2),
        };
        out.push(MapTriangle { x, y, a, cut: NO_CUT });
        if let Some(c) = corners.as_deref_mut() {
            c.push(b);
        }
    };
    const WHOLE: [Vec3; 3] = [Vec3::X, Vec3::Y, Vec3::Z];
    let Projection::Perspective { near, .. } = view.projection else {
        push(l, WHOLE);
        return;
    };
    let inside = l.map(|p| p.z >= near);
    match inside.iter().filter(|&&b| b).count() {
        3 => push(l, WHOLE),
        0 => {}
        _ => {
            // Sutherland–Hodgman against z = near: a triangle or a quad (with each corner's
            // barycentrics).
            let mut poly: Vec<(Vec3, Vec3)> = Vec::with_capacity(4);
            for i in 0..3 {
                let j = (i + 1) % 3;
                let (p, q) = (l[i], l[j]);
                if inside[i] {
                    poly.push((p, WHOLE[i]));
                }
                if inside[i] != inside[j] {
                    let t = (near - p.z) / (q.z - p.z);
                    let mut c = p + (q - p) * t;
                    c.z = near;
                    poly.push((c, WHOLE[i] + (WHOLE[j] - WHOLE[i]) * t));
                }
            }
            for k in 1..poly.len().saturating_sub(1) {
                let (a, b, c) = (poly[0], poly[k], poly[k + 1]);
                push([a.0, b.0, c.0], [a.1, b.1, c.1]);
            }
        }
    }
}

/// Writes the minimum depth of triangle `t` into rows `y0..y1` of the map (`rows` holds
/// exactly those rows), at the texels where `keep` holds for the texel centre's edge values
/// (proportional to its screen-space barycentrics), asked only where the depth is nearer.
#[inline]
fn draw(
    t: &MapTriangle,
    rows: &mut [f32],
    (size, y0, y1): (u32, u32, u32),
    perspective: bool,
    keep: impl Fn([f64; 3]) -> bool,
) {
    let [x0, x1, x2] = t.x.map(f64::from);
    let [v0, v1, v2] = t.y.map(f64::from);
    // The texel centres in the bounding box first: most triangles of a dense mesh cover
    // none, and need no edge or depth planes.
    let lo_x = (x0.min(x1).min(x2) - 0.5).ceil().max(0.0);
    let hi_x = (x0.max(x1).max(x2) - 0.5).floor().min(size as f64 - 1.0);
    let lo_y = (v0.min(v1).min(v2) - 0.5).ceil().max(y0 as f64);
    let hi_y = (v0.max(v1).max(v2) - 0.5).floor().min(y1 as f64 - 1.0);
    if !(lo_x <= hi_x && lo_y <= hi_y) {
        return;
    }
    let area = (x1 - x0) * (v2 - v0) - (x2 - x0) * (v1 - v0);
    if area == 0.0 || !area.is_finite() {
        return;
    }
    let s = area.signum();
    // Edge k is opposite corner k: E(x, y) = A x + B y + C, ≥ 0 inside (after the sign).
    let edge = |(ax, ay): (f64, f64), (bx, by): (f64, f64)| {
        let (a, b) = (-(by - ay) * s, (bx - ax) * s);
        (a, b, -(a * ax + b * ay))
    };
    let e = [edge((x1, v1), (x2, v2)), edge((x2, v2), (x0, v0)), edge((x0, v0), (x1, v1))];
    // The depth attribute's plane.
    let [a0, a1, a2] = t.a.map(f64::from);
    let ax = ((a1 - a0) * (v2 - v0) - (a2 - a0) * (v1 - v0)) / area;
    let ay = ((a2 - a0) * (x1 - x0) - (a1 - a0) * (x2 - x0)) / area;
    let (ix0, ix1) = (lo_x as usize, hi_x as usize);
    for y in lo_y as u32..=hi_y as u32 {
        let cy = y as f64 + 0.5;
        let cx = lo_x + 0.5;
        let mut w = e.map(|(a, b, c)| a * cx + b * cy + c);
        let mut d = a0 + ax * (cx - x0) + ay * (cy - v0);
        let row = &mut rows[(y - y0) as usize * size as usize..][..size as usize];
        for texel in &mut row[ix0..=ix1] {
            if w[0] >= 0.0 && w[1] >= 0.0 && w[2] >= 0.0 {
                let z = if perspective { (1.0 / d) as f32 } else { d as f32 };
                if z < *texel && keep(w) {
                    *texel = z;
                }
            }
            for (wk, (a, _, _)) in w.iter_mut().zip(&e) {
                *wk += a;
            }
            d += ax;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::view::{axes, perspective};
    use super::*;

    fn ortho_down(size: u32) -> View {
        // Looking down −z from above, the map covering x, y ∈ [−1, 1].
        View {
            origin: Vec3::ZERO,
            axes: axes(-Vec3::Z),
            projection: Projection::Ortho { x0: -1.0, y0: -1.0, sx: size as f32 / 2.0, sy: size as f32 / 2.0 },
            size,
        }
    }

    #[test]
    fn a_square_of_two_triangles_covers_its_texels_once_without_cracks() {
        let positions = [
            Vec3::new(-0.5, -0.5, 0.0),
            Vec3::new(0.5, -0.5, 0.0),
            Vec3::new(0.5, 0.5, 0.0),
            Vec3::new(-0.5, 0.5, 0.0),
        ];
        let indices = [[0, 1, 2], [0, 2, 3]];
        let view = ortho_down(64);
        let d = render(
            &view,
            &[Caster { positions: &positions, indices: &indices, world_from_object: Mat4::IDENTITY, cutout: None }],
        );
        let covered = d.iter().filter(|v| v.is_finite()).count();
        assert_eq!(covered, 32 * 32, "the square is half the map's side");
        // Light space z is the depth along −z: the plane z = 0 sits at depth 0.
        assert!(d.iter().filter(|v| v.is_finite()).all(|&v| v.abs() < 1e-6));
    }

    #[test]
    fn the_nearest_of_two_layers_is_kept_in_any_order() {
        let quad = |z: f32| {
            [Vec3::new(-2.0, -2.0, z), Vec3::new(2.0, -2.0, z), Vec3::new(2.0, 2.0, z), Vec3::new(-2.0, 2.0, z)]
        };
        let (low, high) = (quad(-1.0), quad(0.5));
        let indices = [[0, 1, 2], [0, 2, 3]];
        let view = ortho_down(16);
        for order in [[&low, &high], [&high, &low]] {
            let casters: Vec<Caster> = order
                .iter()
                .map(|p| Caster {
                    positions: &p[..],
                    indices: &indices,
                    world_from_object: Mat4::IDENTITY,
                    cutout: None,
                })
                .collect();
            let d = render(&view, &casters);
            assert!(d.iter().all(|&v| (v + 0.5).abs() < 1e-6), "depth along −z of the plane z = 0.5 is −0.5");
        }
    }

    #[test]
    fn perspective_depth_is_linear_and_triangles_through_the_near_plane_are_clipped() {
        // A plane at z = −2 facing a light at the origin that looks down −z: depth 2
        // everywhere, with a triangle reaching behind the light clipped, not dropped.
        let view = perspective(Vec3::ZERO, -Vec3::Z, 0.6, 32, 0, 0.01);
        let plane = [Vec3::new(-50.0, -50.0, -2.0), Vec3::new(50.0, -50.0, -2.0), Vec3::new(0.0, 50.0, -2.0)];
        let d = render(
            &view,
            &[Caster { positions: &plane, indices: &[[0, 1, 2]], world_from_object: Mat4::IDENTITY, cutout: None }],
        );
        let centre = d[16 * 32 + 16];
        assert!((centre - 2.0).abs() < 1e-4, "{centre}");
        let slanted = [Vec3::new(-1.0, -1.0, 1.0), Vec3::new(1.0, -1.0, 1.0), Vec3::new(0.0, 1.0, -3.0)];
        let d = render(
            &view,
            &[Caster { positions: &slanted, indices: &[[0, 1, 2]], world_from_object: Mat4::IDENTITY, cutout: None }],
        );
        assert!(d.iter().any(|v| v.is_finite()), "the part in front of the light is drawn");
        assert!(d.iter().filter(|v| v.is_finite()).all(|&v| (0.01 - 1e-6..=3.0 + 1e-4).contains(&v)));
    }
}
