//! Tangent frames for normal maps: MikkTSpace (Mikkelsen 2008), the frame glTF assumes when a
//! mesh has no `TANGENT` and the one Blender, Substance and xNormal bake normal maps in, so a
//! baked map shades as its author saw it. Computed by `bevy_mikktspace` (safe Rust, byte for
//! byte the reference implementation's results).
//!
//! Before either renderer sees the scene (after displacement), every mesh that an object
//! with a normal-mapped, uv-mapped material uses, and that has texture coordinates but no
//! tangents, gets them. MikkTSpace gives a tangent per triangle corner; a vertex whose
//! corners disagree (a uv seam, mirrored uvs) is split into one vertex per distinct tangent,
//! as a glTF exporter would. Corners MikkTSpace leaves without a tangent (degenerate
//! triangles with no neighbour to borrow from) get one orthogonal to the normal.

use super::{Geometry, Scene};
use crate::geometry::Mesh;
use crate::math::{Vec3, Vec4};
use std::collections::HashMap;

/// `scene` with tangents for its normal-mapped meshes, or `None` when none needs them.
pub fn with_tangents(scene: &Scene) -> Option<Scene> {
    let mut needs = vec![false; scene.meshes.len()];
    for o in &scene.objects {
        let m = &scene.materials[o.material as usize];
        if let (Geometry::Mesh(id), Some(_), false) = (&o.geometry, m.textures.normal, m.mapping.generates()) {
            let id = *id;
            let mesh = &scene.meshes[id as usize];
            needs[id as usize] = mesh.tangents.is_none() && mesh.uvs.is_some() && mesh.normals.is_some();
        }
    }
    if !needs.contains(&true) {
        return None;
    }
    let mut out = scene.clone();
    for (mesh, _) in out.meshes.iter_mut().zip(&needs).filter(|(_, &n)| n) {
        *mesh = mikktspace(mesh);
    }
    Some(out)
}

/// The mesh as MikkTSpace sees it, collecting one tangent per corner.
struct Corners<'a> {
    mesh: &'a Mesh,
    normals: &'a [Vec3],
    uvs: &'a [crate::math::Vec2],
    tangents: Vec<Option<[f32; 4]>>,
}

impl bevy_mikktspace::Geometry for Corners<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.indices.len()
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.mesh.indices[face][vert] as usize].to_array()
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.normals[self.mesh.indices[face][vert] as usize].to_array()
    }

    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.uvs[self.mesh.indices[face][vert] as usize].to_array()
    }

    fn set_tangent(&mut self, t: Option<bevy_mikktspace::TangentSpace>, face: usize, vert: usize) {
        self.tangents[face * 3 + vert] = t.map(|t| t.tangent_encoded());
    }
}

/// A unit vector orthogonal to `n` (for corners without a tangent).
fn any_tangent(n: Vec3) -> Vec4 {
    let axis = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    (axis - n * n.dot(axis)).normalize_or(Vec3::X).extend(1.0)
}

/// `mesh` with MikkTSpace tangents, its vertices split where their corners' tangents differ.
pub fn mikktspace(mesh: &Mesh) -> Mesh {
    let (Some(normals), Some(uvs)) = (mesh.normals.as_deref(), mesh.uvs.as_deref()) else { return mesh.clone() };
    let mut corners = Corners { mesh, normals, uvs, tangents: vec![None; mesh.indices.len() * 3] };
    // (The crate's error type has no value: generation cannot fail.)
    let _ = bevy_mikktspace::generate_tangents(&mut corners);
    let mut out = Mesh { tangents: None, indices: Vec::with_capacity(mesh.indices.len()), ..mesh.clone() };
    let mut tangents: Vec<Option<Vec4>> = vec![None; mesh.positions.len()];
    // Extra copies of a vertex, by (vertex, the tangent's bits).
    let mut copies: HashMap<(u32, [u32; 4]), u32> = HashMap::new();
    for (f, tri) in mesh.indices.iter().enumerate() {
        let mut new = *tri;
        for (k, &v) in tri.iter().enumerate() {
            let t = match corners.tangents[f * 3 + k] {
                Some(t) if t.iter().all(|c| c.is_finite()) => Vec4::from_array(t),
                _ => any_tangent(normals[v as usize]),
            };
            match tangents[v as usize] {
                None => tangents[v as usize] = Some(t),
                Some(same) if same == t => {}
                Some(_) => {
                    let key = (v, t.to_array().map(f32::to_bits));
                    new[k] = *copies.entry(key).or_insert_with(|| {
                        let i = out.positions.len() as u32;
                        copy_vertex(&mut out, v as usize);
                        tangents.push(Some(t));
                        i
                    });
                }
            }
        }
        out.indices.push(new);
    }
    out.tangents = Some(
        tangents
            .iter()
            .zip(&out.normals.clone().unwrap_or_default())
            .map(|(t, &n)| t.unwrap_or_else(|| any_tangent(n)))
            .collect(),
    );
    out
}

/// Appends a copy of vertex `v`'s attributes to `m`.
fn copy_vertex(m: &mut Mesh, v: usize) {
    m.positions.push(m.positions[v]);
    if let Some(a) = &mut m.normals {
        a.push(a[v]);
    }
    if let Some(a) = &mut m.uvs {
        a.push(a[v]);
    }
    if let Some(a) = &mut m.uvs1 {
        a.push(a[v]);
    }
    if let Some(a) = &mut m.colors {
        a.push(a[v]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec2;

    /// A unit quad in z = 0 facing +z whose u runs along `u_dir` (x̂ or −x̂: mirrored).
    fn quad(u_dir: f32) -> Mesh {
        let uv = |x: f32, y: f32| Vec2::new(if u_dir > 0.0 { x } else { 1.0 - x }, y);
        Mesh {
            uvs1: None,
            name: "q".into(),
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
            normals: Some(vec![Vec3::Z; 4]),
            uvs: Some(vec![uv(0.0, 0.0), uv(1.0, 0.0), uv(1.0, 1.0), uv(0.0, 1.0)]),
            colors: None,
            tangents: None,
            indices: vec![[0, 1, 2], [0, 2, 3]],
        }
    }

    #[test]
    fn a_plane_gets_its_uv_direction_and_mirrored_uvs_flip_the_handedness() {
        let m = mikktspace(&quad(1.0));
        assert_eq!(m.positions.len(), 4, "no seam, no split");
        for t in m.tangents.as_ref().unwrap() {
            assert!((*t - Vec4::new(1.0, 0.0, 0.0, 1.0)).abs().max_element() < 1e-6, "{t}");
        }
        // u along −x: the tangent turns, and w = −1 keeps the bitangent w (n × t) along +v = +y.
        let m = mikktspace(&quad(-1.0));
        for t in m.tangents.as_ref().unwrap() {
            assert!((*t - Vec4::new(-1.0, 0.0, 0.0, -1.0)).abs().max_element() < 1e-6, "{t}");
            let b = Vec3::Z.cross(t.truncate()) * t.w;
            assert!((b - Vec3::Y).length() < 1e-6);
        }
        m.validate().unwrap();
    }

    #[test]
    fn vertices_on_a_mirror_seam_are_split() {
        // Two quads side by side sharing an edge, the second with mirrored u: the shared
        // vertices' corners disagree, so they are split (2 vertices become 4).
        let a = quad(1.0);
        let mut m = a.clone();
        let shift = |p: Vec3| p + Vec3::X;
        m.positions = a.positions.iter().copied().chain(a.positions.iter().map(|&p| shift(p))).collect();
        m.normals = Some(vec![Vec3::Z; 8]);
        let uvs = a.uvs.clone().unwrap();
        // Second quad: u from 1 at its left edge (x = 1) back to 0 at x = 2.
        let mirrored: Vec<Vec2> = uvs.iter().map(|uv| Vec2::new(1.0 - uv.x, uv.y)).collect();
        m.uvs = Some(uvs.into_iter().chain(mirrored).collect());
        // Share the edge x = 1: the second quad's vertices 4 (1,0) and 7 (1,1) are 1 and 2.
        m.indices = vec![[0, 1, 2], [0, 2, 3], [1, 5, 6], [1, 6, 2]];
        m.uvs.as_mut().unwrap()[1] = Vec2::new(1.0, 0.0);
        let out = mikktspace(&m);
        out.validate().unwrap();
        let t = out.tangents.as_ref().unwrap();
        for tri in &out.indices[2..] {
            for &v in tri {
                assert_eq!(t[v as usize].w, -1.0, "the mirrored quad is left-handed");
            }
        }
        for tri in &out.indices[..2] {
            for &v in tri {
                assert_eq!(t[v as usize].w, 1.0);
            }
        }
        assert!(out.positions.len() > m.positions.len(), "seam vertices were split");
    }
}
