//! The scene model: ONE description of what to render, shared by every renderer.
//!
//! A [`Scene`] holds meshes, materials, textures, lights and cameras in flat arrays, and a
//! list of [`Object`]s, each placing one geometry (a mesh or an analytic shape) in the world
//! with a transform and a material. Node hierarchies from files (glTF nodes, scene-file
//! `[[node]]`s) are flattened into objects at load time, composing the transforms.
//!
//! Loaders (`scene::load`) map every supported file format into this model.

pub mod auto;
pub mod file;
pub mod light;
pub mod load;
pub mod material;
pub mod texture;

pub use light::{Attenuation, Light};
pub use material::{Material, TextureId, TextureSlot, TextureSlots};
pub use texture::{Texture, WrapMode};

use crate::camera::Camera;
use crate::geometry::{Aabb, Mesh, Shape};
use crate::math::{Transform, Vec3};
use crate::{Error, Result};

/// Index of a mesh in [`Scene::meshes`].
pub type MeshId = u32;
/// Index of a material in [`Scene::materials`].
pub type MaterialId = u32;

/// What an object is made of.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// A triangle mesh of the scene.
    Mesh(MeshId),
    /// An analytic shape.
    Shape(Shape),
}

/// One placed piece of geometry: an instance.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// A name, for messages and `info`.
    pub name: String,
    /// The geometry (meshes may be shared by many objects).
    pub geometry: Geometry,
    /// World from object space.
    pub world_from_object: Transform,
    /// The material.
    pub material: MaterialId,
}

/// A scene.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    /// Triangle meshes, object space.
    pub meshes: Vec<Mesh>,
    /// Materials.
    pub materials: Vec<Material>,
    /// Textures (decoded images).
    pub textures: Vec<Texture>,
    /// Lights, world space.
    pub lights: Vec<Light>,
    /// Cameras; the render setting `camera` picks one (default: the first).
    pub cameras: Vec<Camera>,
    /// The objects to render.
    pub objects: Vec<Object>,
    /// Linear RGB colour where nothing is hit.
    pub background: Vec3,
}

impl Scene {
    /// Camera `index` (the render setting `camera`).
    ///
    /// # Errors
    /// When the scene has no such camera.
    pub fn camera(&self, index: usize) -> Result<&Camera> {
        self.cameras.get(index).ok_or_else(|| {
            Error::invalid("camera", format!("camera {index} does not exist (the scene has {})", self.cameras.len()))
        })
    }

    /// Adds a material and returns its id.
    pub fn add_material(&mut self, m: Material) -> MaterialId {
        self.materials.push(m);
        (self.materials.len() - 1) as MaterialId
    }

    /// Adds a mesh and returns its id.
    pub fn add_mesh(&mut self, m: Mesh) -> MeshId {
        self.meshes.push(m);
        (self.meshes.len() - 1) as MeshId
    }

    /// Adds an object.
    pub fn add_object(
        &mut self,
        name: impl Into<String>,
        geometry: Geometry,
        world_from_object: Transform,
        material: MaterialId,
    ) {
        self.objects.push(Object { name: name.into(), geometry, world_from_object, material });
    }

    /// The world-space bounding box of all objects (planes count with their drawn square).
    pub fn bounds(&self) -> Aabb {
        self.objects.iter().fold(Aabb::EMPTY, |b, o| {
            let local = match &o.geometry {
                Geometry::Mesh(id) => self.meshes[*id as usize].bounds(),
                Geometry::Shape(s) => s.bounds(),
            };
            b.union(local.transformed(&o.world_from_object))
        })
    }

    /// Total triangle count the rasterizer draws (meshes × instances + tessellated shapes).
    pub fn triangle_count(&self) -> usize {
        self.objects
            .iter()
            .map(|o| match &o.geometry {
                Geometry::Mesh(id) => self.meshes[*id as usize].triangle_count(),
                Geometry::Shape(s) => s.tessellate().triangle_count(),
            })
            .sum()
    }

    /// Checks every cross-reference and every mesh, shape, material and camera.
    ///
    /// # Errors
    /// The first problem found, naming the object, mesh or field.
    pub fn validate(&self) -> Result<()> {
        for m in &self.meshes {
            m.validate()?;
        }
        for (i, o) in self.objects.iter().enumerate() {
            let name = if o.name.is_empty() { format!("object {i}") } else { format!("object '{}'", o.name) };
            if o.material as usize >= self.materials.len() {
                return Err(Error::invalid(
                    format!("{name}.material"),
                    format!("material {} does not exist", o.material),
                ));
            }
            match &o.geometry {
                Geometry::Mesh(id) if *id as usize >= self.meshes.len() => {
                    return Err(Error::invalid(format!("{name}.mesh"), format!("mesh {id} does not exist")));
                }
                Geometry::Mesh(_) => {}
                Geometry::Shape(s) => s.validate()?,
            }
        }
        for m in &self.materials {
            for (slot, t) in [
                ("diffuse", m.textures.diffuse),
                ("specular", m.textures.specular),
                ("normal", m.textures.normal),
                ("bump", m.textures.bump),
                ("emission", m.textures.emission),
            ] {
                if let Some(t) = t {
                    if t.texture as usize >= self.textures.len() {
                        return Err(Error::invalid(
                            format!("material '{}'.{slot}_texture", m.name),
                            format!("texture {} does not exist", t.texture),
                        ));
                    }
                }
            }
        }
        for c in &self.cameras {
            c.projection.validate()?;
        }
        Ok(())
    }
}
