//! Analytic shapes. The ray tracer intersects them exactly; the rasterizer draws their
//! tessellation ([`Shape::tessellate`]).

use super::{Aabb, Mesh};
use crate::math::{Vec2, Vec3};
use crate::{Error, Result};
use std::f32::consts::{PI, TAU};

/// A shape in its object space (instances place it in the world).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Shape {
    /// A sphere.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius (> 0).
        radius: f32,
    },
    /// The plane n·x + m = 0 through `point` with unit normal `normal` (m = −n·point).
    /// Infinite for the ray tracer; the rasterizer draws a square of side `size` centred
    /// on `point`.
    Plane {
        /// A point on the plane.
        point: Vec3,
        /// The normal (unit after validation).
        normal: Vec3,
        /// Side of the square the rasterizer draws.
        size: f32,
    },
    /// An axis-aligned box.
    Cuboid {
        /// Minimum corner.
        min: Vec3,
        /// Maximum corner.
        max: Vec3,
    },
    /// A disk.
    Disk {
        /// Centre.
        center: Vec3,
        /// Unit normal (front side).
        normal: Vec3,
        /// Radius (> 0).
        radius: f32,
    },
    /// A parallelogram `corner + s·edge_u + t·edge_v`, s, t ∈ [0, 1]; its front faces
    /// edge_u × edge_v.
    Quad {
        /// One corner.
        corner: Vec3,
        /// First edge.
        edge_u: Vec3,
        /// Second edge.
        edge_v: Vec3,
    },
}

/// Segments around a full circle when tessellating spheres and disks.
pub const TESSELLATION_SEGMENTS: u32 = 64;

impl Shape {
    /// The shape's name as written in scene files.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Sphere { .. } => "sphere",
            Shape::Plane { .. } => "plane",
            Shape::Cuboid { .. } => "box",
            Shape::Disk { .. } => "disk",
            Shape::Quad { .. } => "quad",
        }
    }

    /// Checks the parameters (positive radii, non-zero normals and edges, finite values).
    ///
    /// # Errors
    /// Names the shape and the parameter.
    pub fn validate(&self) -> Result<()> {
        let err =
            |what: &str| Err(Error::invalid(format!("{}.{what}", self.kind()), "must be finite and non-degenerate"));
        match *self {
            Shape::Sphere { center, radius } => {
                if !center.is_finite() {
                    return err("center");
                }
                if !(radius > 0.0 && radius.is_finite()) {
                    return err("radius");
                }
            }
            Shape::Plane { point, normal, size } => {
                if !point.is_finite() {
                    return err("point");
                }
                if !normal.is_finite() || normal.length_squared() < 1e-12 {
                    return err("normal");
                }
                if !(size > 0.0 && size.is_finite()) {
                    return err("size");
                }
            }
            Shape::Cuboid { min, max } => {
                if !min.is_finite() || !max.is_finite() || min.cmpge(max).any() {
                    return err("min/max");
                }
            }
            Shape::Disk { center, normal, radius } => {
                if !center.is_finite() {
                    return err("center");
                }
                if !normal.is_finite() || normal.length_squared() < 1e-12 {
                    return err("normal");
                }
                if !(radius > 0.0 && radius.is_finite()) {
                    return err("radius");
                }
            }
            Shape::Quad { corner, edge_u, edge_v } => {
                if !corner.is_finite() || !edge_u.is_finite() || !edge_v.is_finite() {
                    return err("corner/edges");
                }
                if edge_u.cross(edge_v).length_squared() < 1e-20 {
                    return err("edge_u/edge_v");
                }
            }
        }
        Ok(())
    }

    /// Object-space bounds (for the plane: of the square the rasterizer draws).
    pub fn bounds(&self) -> Aabb {
        match *self {
            Shape::Sphere { center, radius } => Aabb { min: center - radius, max: center + radius },
            Shape::Cuboid { min, max } => Aabb { min, max },
            _ => self.tessellate().bounds(),
        }
    }

    /// A triangle mesh approximating the shape, with normals and uvs.
    pub fn tessellate(&self) -> Mesh {
        match *self {
            Shape::Sphere { center, radius } => {
                sphere_mesh(center, radius, TESSELLATION_SEGMENTS, TESSELLATION_SEGMENTS / 2)
            }
            Shape::Plane { point, normal, size } => {
                let n = normal.normalize();
                let (t, b) = n.any_orthonormal_pair();
                let h = size * 0.5;
                quad_mesh(point - t * h - b * h, t * size, b * size)
            }
            Shape::Quad { corner, edge_u, edge_v } => quad_mesh(corner, edge_u, edge_v),
            Shape::Disk { center, normal, radius } => {
                disk_mesh(center, normal.normalize(), radius, TESSELLATION_SEGMENTS)
            }
            Shape::Cuboid { min, max } => box_mesh(min, max),
        }
    }
}

fn quad_mesh(corner: Vec3, eu: Vec3, ev: Vec3) -> Mesh {
    let n = eu.cross(ev).normalize();
    Mesh {
        uvs1: None,
        tangents: None,
        name: "quad".into(),
        positions: vec![corner, corner + eu, corner + eu + ev, corner + ev],
        normals: Some(vec![n; 4]),
        uvs: Some(vec![Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0)]),
        colors: None,
        indices: vec![[0, 1, 2], [0, 2, 3]],
    }
}

fn box_mesh(min: Vec3, max: Vec3) -> Mesh {
    let e = max - min;
    let faces = [
        (Vec3::new(max.x, min.y, max.z), Vec3::new(0.0, 0.0, -e.z), Vec3::new(0.0, e.y, 0.0)), // +x
        (min, Vec3::new(0.0, 0.0, e.z), Vec3::new(0.0, e.y, 0.0)),                             // -x
        (Vec3::new(min.x, max.y, max.z), Vec3::new(e.x, 0.0, 0.0), Vec3::new(0.0, 0.0, -e.z)), // +y
        (min, Vec3::new(e.x, 0.0, 0.0), Vec3::new(0.0, 0.0, e.z)),                             // -y
        (Vec3::new(min.x, min.y, max.z), Vec3::new(e.x, 0.0, 0.0), Vec3::new(0.0, e.y, 0.0)),  // +z
        (Vec3::new(max.x, min.y, min.z), Vec3::new(-e.x, 0.0, 0.0), Vec3::new(0.0, e.y, 0.0)), // -z
    ];
    let mut m = Mesh { name: "box".into(), normals: Some(vec![]), uvs: Some(vec![]), ..Default::default() };
    for (c, u, v) in faces {
        let q = quad_mesh(c, u, v);
        let base = m.positions.len() as u32;
        m.positions.extend(q.positions);
        m.normals.as_mut().unwrap().extend(q.normals.unwrap());
        m.uvs.as_mut().unwrap().extend(q.uvs.unwrap());
        m.indices.extend(q.indices.iter().map(|t| t.map(|i| i + base)));
    }
    m
}

fn disk_mesh(center: Vec3, n: Vec3, radius: f32, segments: u32) -> Mesh {
    let (t, b) = n.any_orthonormal_pair();
    let mut m = Mesh { name: "disk".into(), ..Default::default() };
    m.positions.push(center);
    let mut uvs = vec![Vec2::splat(0.5)];
    for i in 0..segments {
        let phi = TAU * i as f32 / segments as f32;
        let (s, c) = phi.sin_cos();
        m.positions.push(center + (t * c + b * s) * radius);
        uvs.push(Vec2::new(0.5 + 0.5 * c, 0.5 + 0.5 * s));
        m.indices.push([0, 1 + i, 1 + (i + 1) % segments]);
    }
    m.normals = Some(vec![n; m.positions.len()]);
    m.uvs = Some(uvs);
    m
}

/// A UV sphere: `segments` around the axis (+y up), `rings` from pole to pole; u = φ/2π,
/// v = 1 − θ/π (v = 1 at the north pole).
fn sphere_mesh(center: Vec3, radius: f32, segments: u32, rings: u32) -> Mesh {
    let mut m = Mesh { name: "sphere".into(), ..Default::default() };
    let (mut normals, mut uvs) = (vec![], vec![]);
    for r in 0..=rings {
        let theta = PI * r as f32 / rings as f32;
        let (st, ct) = theta.sin_cos();
        for s in 0..=segments {
            let phi = TAU * s as f32 / segments as f32;
            let (sp, cp) = phi.sin_cos();
            let n = Vec3::new(st * cp, ct, -st * sp);
            m.positions.push(center + n * radius);
            normals.push(n);
            uvs.push(Vec2::new(s as f32 / segments as f32, 1.0 - r as f32 / rings as f32));
        }
    }
    let row = segments + 1;
    for r in 0..rings {
        for s in 0..segments {
            let (a, b, c, d) = (r * row + s, r * row + s + 1, (r + 1) * row + s, (r + 1) * row + s + 1);
            if r != 0 {
                m.indices.push([a, c, b]);
            }
            if r != rings - 1 {
                m.indices.push([b, c, d]);
            }
        }
    }
    m.normals = Some(normals);
    m.uvs = Some(uvs);
    m
}

impl Shape {
    /// The shape moved by `by` (its position parameters shifted; directions and sizes kept).
    pub(crate) fn translated(self, by: Vec3) -> Shape {
        match self {
            Shape::Sphere { center, radius } => Shape::Sphere { center: center + by, radius },
            Shape::Plane { point, normal, size } => Shape::Plane { point: point + by, normal, size },
            Shape::Cuboid { min, max } => Shape::Cuboid { min: min + by, max: max + by },
            Shape::Disk { center, normal, radius } => Shape::Disk { center: center + by, normal, radius },
            Shape::Quad { corner, edge_u, edge_v } => Shape::Quad { corner: corner + by, edge_u, edge_v },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outward(shape: Shape, inside: Vec3) {
        let m = shape.tessellate();
        m.validate().unwrap();
        for t in &m.indices {
            let [a, b, c] = t.map(|i| m.positions[i as usize]);
            let n = (b - a).cross(c - a);
            if n.length() < 1e-9 {
                continue;
            }
            assert!(n.dot((a + b + c) / 3.0 - inside) > 0.0, "{} has an inward triangle", shape.kind());
        }
    }

    #[test]
    fn closed_shapes_wind_outward() {
        outward(Shape::Sphere { center: Vec3::ONE, radius: 2.0 }, Vec3::ONE);
        outward(Shape::Cuboid { min: Vec3::ZERO, max: Vec3::new(1.0, 2.0, 3.0) }, Vec3::new(0.5, 1.0, 1.5));
    }

    #[test]
    fn flat_shapes_face_their_normal() {
        for s in [
            Shape::Disk { center: Vec3::ZERO, normal: Vec3::Y, radius: 1.0 },
            Shape::Plane { point: Vec3::ZERO, normal: Vec3::Y, size: 4.0 },
            Shape::Quad { corner: Vec3::ZERO, edge_u: Vec3::Z, edge_v: Vec3::X },
        ] {
            outward(s, -Vec3::Y);
        }
    }

    #[test]
    fn sphere_tessellation_area_approaches_4_pi_r2() {
        let m = Shape::Sphere { center: Vec3::ZERO, radius: 1.0 }.tessellate();
        let area: f32 = m
            .indices
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| m.positions[i as usize]);
                0.5 * (b - a).cross(c - a).length()
            })
            .sum();
        assert!((area - 4.0 * PI).abs() / (4.0 * PI) < 0.01, "{area}");
    }

    #[test]
    fn invalid_shapes_are_refused() {
        assert!(Shape::Sphere { center: Vec3::ZERO, radius: -1.0 }.validate().is_err());
        assert!(Shape::Quad { corner: Vec3::ZERO, edge_u: Vec3::X, edge_v: Vec3::X }.validate().is_err());
    }
}
