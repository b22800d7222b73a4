//! Displacement mapping of a scene, before either renderer sees it: the geometry of every
//! object whose material has a displacement texture is tessellated and displaced
//! ([`crate::geometry::displace`]); analytic shapes are tessellated into meshes first. A
//! mesh shared by several objects of one displaced material is displaced once.

use super::{Geometry, MeshId, Scene};
use crate::geometry::displace::{displace, tessellate};
use crate::math::{Vec2, Vec3};
use crate::texture::filter::bilinear;
use crate::{Error, Result};
use std::collections::HashMap;

/// `scene` with its displaced materials' geometry tessellated and moved, or `None` when no
/// material displaces.
///
/// # Errors
/// When the tessellations would add more than [`crate::limits::DISPLACED_TRIANGLES`]
/// triangles to the scene in all, naming the material that passes it.
pub fn displaced(scene: &Scene) -> Result<Option<Scene>> {
    if scene.materials.iter().all(|m| m.textures.displacement.is_none()) {
        return Ok(None);
    }
    let mut out = scene.clone();
    let mut made: HashMap<(MeshId, u32), MeshId> = HashMap::new();
    let limit = crate::limits::DISPLACED_TRIANGLES;
    let most = usize::try_from(limit.get()).unwrap_or(usize::MAX);
    // Triangles added by tessellation so far (a mesh's own do not count).
    let mut grown = 0usize;
    for o in &mut out.objects {
        let m = &scene.materials[o.material as usize];
        let Some(slot) = m.textures.displacement else { continue };
        if let Geometry::Mesh(id) = o.geometry {
            if let Some(&done) = made.get(&(id, o.material)) {
                o.geometry = Geometry::Mesh(done);
                continue;
            }
        }
        let base = match &o.geometry {
            Geometry::Mesh(id) => scene.meshes[*id as usize].clone(),
            Geometry::Shape(s) => s.tessellate(),
        };
        let d = m.displacement;
        let budget = base.indices.len().saturating_add(most.saturating_sub(grown));
        let mut mesh = tessellate(&base, d.levels, d.max_edge, budget).map_err(|n| {
            Error::invalid(
                format!("material '{}' displacement", m.name),
                format!(
                    "tessellating '{}' would add {} triangles to the scene (at most {most}); lower \
                     displacement_levels or raise displacement_max_edge, or {}",
                    base.name,
                    grown.saturating_add(n.saturating_sub(base.indices.len())),
                    limit.hint()
                ),
            )
        })?;
        grown += mesh.indices.len().saturating_sub(base.indices.len());
        let texture = &scene.textures[slot.texture as usize];
        let height = |p: Vec3, uv: Vec2| {
            let uv = if m.mapping.generates() { m.mapping.at(p, Vec3::ZERO, Vec3::ZERO).0 } else { uv };
            bilinear(&texture.texels, (texture.wrap_u, texture.wrap_v), slot.transform.transform_point2(uv)).x
        };
        displace(&mut mesh, height, slot.strength, d.midlevel);
        out.meshes.push(mesh);
        let id = (out.meshes.len() - 1) as MeshId;
        if let Geometry::Mesh(old) = o.geometry {
            made.insert((old, o.material), id);
        }
        o.geometry = Geometry::Mesh(id);
    }
    Ok(Some(out))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Mesh, Shape};
    use crate::math::{Transform, Vec4};
    use crate::scene::{Material, Object, Texture, TextureSlot, WrapMode};
    use crate::texture::Texels;
    use std::sync::Arc;

    /// A 4 × 4 height map of varied values, and a scene of a unit quad (y = 0, normal +y,
    /// uv = (x, −z)) displaced by it at `scale`, tessellated `levels` times.
    fn scene(levels: u32, scale: f32) -> Scene {
        let heights: Vec<Vec4> = (0..16).map(|i| Vec4::splat(((i * 7) % 11) as f32 / 10.0)).collect();
        let texels = Arc::new(Texels::from_linear(4, 4, &heights).unwrap());
        let mut s = Scene::default();
        s.textures.push(Texture {
            name: "h".into(),
            texels,
            wrap_u: WrapMode::Clamp,
            wrap_v: WrapMode::Clamp,
            filter: None,
        });
        let mut m = Material::default();
        m.textures.displacement = Some(TextureSlot { strength: scale, ..TextureSlot::new(0) });
        m.displacement.levels = levels;
        m.displacement.midlevel = 0.25;
        s.materials.push(m);
        s.meshes.push(Mesh {
            uvs1: None,
            tangents: None,
            name: "quad".into(),
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 0.0, -1.0), Vec3::new(0.0, 0.0, -1.0)],
            normals: Some(vec![Vec3::Y; 4]),
            uvs: Some(vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y]),
            colors: None,
            indices: vec![[0, 1, 2], [0, 2, 3]],
        });
        for _ in 0..2 {
            s.objects.push(Object {
                name: "q".into(),
                geometry: Geometry::Mesh(0),
                world_from_object: Transform::IDENTITY,
                material: 0,
                motion: None,
            });
        }
        s
    }

    #[test]
    fn displaced_vertices_stand_at_the_height_maps_values() {
        let s = scene(4, 0.5);
        let d = displaced(&s).unwrap().unwrap();
        let Geometry::Mesh(id) = d.objects[0].geometry else { panic!("a mesh") };
        assert_eq!(d.objects[1].geometry, Geometry::Mesh(id), "one mesh, displaced once, for both objects");
        let m = &d.meshes[id as usize];
        assert_eq!(m.indices.len(), 2 * 256);
        let t = &s.textures[0];
        for (p, uv) in m.positions.iter().zip(m.uvs.as_ref().unwrap()) {
            let h = bilinear(&t.texels, (t.wrap_u, t.wrap_v), *uv).x;
            assert!((p.y - 0.5 * (h - 0.25)).abs() < 1e-6, "{p} at {uv}: height {h}");
            assert!((p.x - uv.x).abs() < 1e-6 && (p.z + uv.y).abs() < 1e-6, "moved along the normal only");
        }
        assert!(m.positions.iter().any(|p| p.y > 0.2) && m.positions.iter().any(|p| p.y < -0.1));
        // The scene's own mesh is untouched.
        assert!(s.meshes[0].positions.iter().all(|p| p.y == 0.0));
    }

    #[test]
    fn scenes_without_displacement_are_left_alone_and_shapes_become_meshes() {
        let mut s = scene(0, 0.1);
        s.materials[0].textures.displacement = None;
        assert!(displaced(&s).unwrap().is_none());
        let mut s = scene(1, 0.1);
        s.objects[0].geometry = Geometry::Shape(Shape::Sphere { center: Vec3::ZERO, radius: 1.0 });
        let d = displaced(&s).unwrap().unwrap();
        assert!(matches!(d.objects[0].geometry, Geometry::Mesh(_)));
    }

    #[test]
    fn tessellations_past_the_budget_are_refused_naming_the_material() {
        let mut s = scene(0, 0.1);
        s.materials[0].displacement.max_edge = Some(1e-5);
        let e = displaced(&s).unwrap_err().to_string();
        assert!(e.contains("material 'default' displacement") && e.contains("displacement_max_edge"), "{e}");
        assert!(e.contains("LAMBERT_MAX_DISPLACED_TRIANGLES"), "{e}");
    }

    #[test]
    fn the_budget_counts_every_displaced_mesh_of_the_scene() {
        // 40 materials, each displacing the quad 8 rounds (2 · 4⁸ = 131,072 triangles): 5.2 M
        // in all fit; 160 (21 M) would pass 2²⁴ although each mesh alone is far below it.
        let many = |n: usize| {
            let mut s = scene(8, 0.1);
            s.objects.clear();
            for k in 0..n {
                let m = Material { name: format!("m{k}"), ..s.materials[0].clone() };
                s.materials.push(m);
                s.objects.push(Object {
                    name: format!("q{k}"),
                    geometry: Geometry::Mesh(0),
                    world_from_object: Transform::IDENTITY,
                    material: k as u32 + 1,
                    motion: None,
                });
            }
            s
        };
        assert!(displaced(&many(40)).is_ok());
        let e = displaced(&many(160)).unwrap_err().to_string();
        assert!(e.contains("would add") && e.contains("16777216"), "{e}");
    }
}
