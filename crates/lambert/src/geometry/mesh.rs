//! Indexed triangle meshes: the one geometry representation both renderers consume.

use super::Aabb;
use crate::math::{Vec2, Vec3};
use crate::{Error, Result};

/// A triangle mesh with optional per-vertex attributes. All attribute arrays, when present,
/// have one entry per position. Triangles are counter-clockwise when seen from the front.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Mesh {
    /// A name (from the file), for messages and `info`.
    pub name: String,
    /// Vertex positions, object space.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals, object space; computed by [`Mesh::compute_normals`] if absent.
    pub normals: Option<Vec<Vec3>>,
    /// Texture coordinates, (0, 0) at the bottom-left of the image (OBJ's convention; the
    /// glTF loader flips v).
    pub uvs: Option<Vec<Vec2>>,
    /// A second set of texture coordinates (glTF `TEXCOORD_1`, v flipped as the first), for
    /// the texture slots whose [`crate::scene::TextureSlot::uv_set`] is 1.
    pub uvs1: Option<Vec<Vec2>>,
    /// Linear RGB vertex colours, multiplied into the material's diffuse colour.
    pub colors: Option<Vec<Vec3>>,
    /// Tangents of the normal map's frame, object space: xyz along ∂p/∂u (unit, orthogonal
    /// to the normal), w = ±1 the handedness, the bitangent being w (n × t) (glTF's
    /// `TANGENT`). When a normal-mapped mesh has none, the prepared scene computes them by
    /// MikkTSpace (`scene/tangents.rs`).
    pub tangents: Option<Vec<crate::math::Vec4>>,
    /// Triangles as indices into the vertex arrays.
    pub indices: Vec<[u32; 3]>,
}

/// ∂p/∂u and ∂p/∂v of a triangle whose edges are e1 = p₁ − p₀, e2 = p₂ − p₀ and whose
/// texture-coordinate edges are d1 = uv₁ − uv₀, d2 = uv₂ − uv₀: the solution of
/// e1 = ∂p/∂u d1.u + ∂p/∂v d1.v, e2 likewise (the tangent frame of bump and normal
/// mapping, and the ray differentials' parameterisation); the edges themselves when the
/// texture coordinates are degenerate.
#[inline]
pub fn uv_tangents(e1: Vec3, e2: Vec3, d1: Vec2, d2: Vec2) -> (Vec3, Vec3) {
    let det = d1.x * d2.y - d1.y * d2.x;
    if det.abs() > 1e-20 {
        let (du, dv) = ((e1 * d2.y - e2 * d1.y) / det, (e2 * d1.x - e1 * d2.x) / det);
        if du.is_finite() && dv.is_finite() {
            return (du, dv);
        }
    }
    (e1, e2)
}

impl Mesh {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    /// The bounding box of the referenced vertices.
    pub fn bounds(&self) -> Aabb {
        Aabb::from_points(&self.positions)
    }

    /// Checks the invariants the renderers rely on: finite positions, indices in range,
    /// attribute arrays of the right length, finite normals/uvs/colours.
    ///
    /// Zero-area triangles are allowed (the rasterizer covers no pixel with them).
    ///
    /// # Errors
    /// [`Error::DegenerateGeometry`] naming the mesh and the first offending element.
    pub fn validate(&self) -> Result<()> {
        let bad = |what: String| Err(Error::DegenerateGeometry { what: format!("mesh '{}': {what}", self.name) });
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return bad(format!("vertex {i} has a non-finite position {}", self.positions[i]));
        }
        let n = self.positions.len();
        for (name, len) in [
            ("normals", self.normals.as_ref().map(Vec::len)),
            ("uvs", self.uvs.as_ref().map(Vec::len)),
            ("second uvs", self.uvs1.as_ref().map(Vec::len)),
            ("colors", self.colors.as_ref().map(Vec::len)),
            ("tangents", self.tangents.as_ref().map(Vec::len)),
        ] {
            if let Some(len) = len {
                if len != n {
                    return bad(format!("{len} {name} for {n} positions"));
                }
            }
        }
        if let Some(i) = self.normals.as_ref().and_then(|v| v.iter().position(|x| !x.is_finite())) {
            return bad(format!("vertex {i} has a non-finite normal"));
        }
        for set in [&self.uvs, &self.uvs1] {
            if let Some(i) = set.as_ref().and_then(|v| v.iter().position(|x| !x.is_finite())) {
                return bad(format!("vertex {i} has a non-finite uv"));
            }
        }
        if let Some(i) = self.colors.as_ref().and_then(|v| v.iter().position(|x| !x.is_finite())) {
            return bad(format!("vertex {i} has a non-finite color"));
        }
        if let Some(i) = self.tangents.as_ref().and_then(|v| v.iter().position(|x| !x.is_finite())) {
            return bad(format!("vertex {i} has a non-finite tangent"));
        }
        if let Some((t, tri)) = self.indices.iter().enumerate().find(|(_, t)| t.iter().any(|&i| i as usize >= n)) {
            return bad(format!("triangle {t} has index {tri:?} out of range (vertex count {n})"));
        }
        Ok(())
    }

    /// Computes area-weighted vertex normals (the sum of the unnormalized face normals
    /// (v₁ − v₀) × (v₂ − v₀) around each vertex, normalized). Vertices of only zero-area
    /// triangles get +z.
    ///
    /// Triangles with an index out of range are skipped (validation reports them). Meshes
    /// whose coordinates are so large that the products overflow f32 (beyond about 10¹⁸)
    /// are measured in units of their largest coordinate, which gives the same directions.
    pub fn compute_normals(&mut self) {
        let n = self.positions.len();
        let largest = self.positions.iter().fold(0.0f32, |m, p| m.max(p.abs().max_element()));
        let unit = if largest > 1e18 && largest.is_finite() { 1.0 / largest } else { 1.0 };
        let mut acc = vec![Vec3::ZERO; n];
        for t in self.indices.iter().filter(|t| t.iter().all(|&i| (i as usize) < n)) {
            let [a, b, c] = t.map(|i| self.positions[i as usize] * unit);
            let n = crate::math::vector::triangle_normal(a, b, c);
            for &i in t {
                acc[i as usize] += n;
            }
        }
        for n in &mut acc {
            *n = crate::math::vector::normalize(*n).unwrap_or(Vec3::Z);
        }
        self.normals = Some(acc);
    }

    /// Normalizes normals in place, replacing zero ones with the computed vertex normal.
    pub fn normalize_normals(&mut self) {
        let Some(normals) = &self.normals else { return };
        if normals.iter().all(|n| (n.length_squared() - 1.0).abs() < 1e-4) {
            return;
        }
        let mut fallback = self.clone();
        fallback.compute_normals();
        let computed = fallback.normals.unwrap_or_default();
        if let Some(normals) = &mut self.normals {
            for (n, c) in normals.iter_mut().zip(computed) {
                *n = crate::math::vector::normalize(*n).unwrap_or(c);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> Mesh {
        Mesh {
            name: "quad".into(),
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
            indices: vec![[0, 1, 2], [0, 2, 3]],
            ..Default::default()
        }
    }

    #[test]
    fn normals_of_a_ccw_quad_face_z() {
        let mut m = quad();
        m.compute_normals();
        assert!(m.normals.unwrap().iter().all(|n| (*n - Vec3::Z).length() < 1e-6));
    }

    #[test]
    fn validation_catches_bad_meshes() {
        let mut m = quad();
        assert!(m.validate().is_ok());
        m.indices.push([0, 1, 7]);
        assert!(m.validate().unwrap_err().to_string().contains("out of range"));
        let mut m = quad();
        m.positions[2].x = f32::NAN;
        assert!(m.validate().unwrap_err().to_string().contains("vertex 2"));
        let mut m = quad();
        m.uvs = Some(vec![Vec2::ZERO]);
        assert!(m.validate().is_err());
    }

    #[test]
    fn normals_of_hostile_meshes_are_computed_without_panics() {
        // An index past the vertex count (validation reports it later).
        let mut m = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            indices: vec![[0, 1, 2], [0, 1, 7]],
            ..Default::default()
        };
        m.compute_normals();
        assert_eq!(m.normals.as_ref().unwrap()[0], Vec3::Z);
        assert!(m.validate().unwrap_err().to_string().contains("triangle 1"));
        // Coordinates whose products overflow f32.
        for big in [1e30f32, 3e38] {
            let mut m = Mesh {
                positions: vec![Vec3::new(big, 0.0, 0.0), Vec3::new(0.0, big, 0.0), Vec3::new(0.0, 0.0, big)],
                indices: vec![[0, 1, 2]],
                ..Default::default()
            };
            m.compute_normals();
            let n = m.normals.as_ref().unwrap()[0];
            assert!((n - Vec3::ONE.normalize()).length() < 1e-5, "{big}: {n}");
            m.validate().unwrap();
        }
    }
}
