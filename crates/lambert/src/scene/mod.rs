//! The scene model: ONE description of what to render, shared by every renderer.
//!
//! A [`Scene`] holds meshes, materials, textures, lights and cameras in flat arrays, and a
//! list of [`Object`]s, each placing one geometry (a mesh or an analytic shape) in the world
//! with a transform and a material. Node hierarchies from files (glTF nodes, scene-file
//! `[[node]]`s) are flattened into objects at load time, composing the transforms.
//!
//! Loaders (`crate::load`) map every supported file format into this model.

pub mod displacement;
pub(crate) mod light;
pub(crate) mod material;
pub mod tangents;
pub(crate) mod texture;

pub use light::{Attenuation, Light};
pub use material::{AlphaMode, Displacement, Material, MetallicRoughness, TextureId, TextureSlot, TextureSlots};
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
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Geometry {
    /// A triangle mesh of the scene.
    Mesh(MeshId),
    /// An analytic shape.
    Shape(Shape),
}

/// One placed piece of geometry: an instance.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Object {
    /// A name, for messages and `info`.
    pub name: String,
    /// The geometry (meshes may be shared by many objects).
    pub geometry: Geometry,
    /// World from object space (for a moving object: see `motion`).
    pub world_from_object: Transform,
    /// The material.
    pub material: MaterialId,
    /// Keyframes of world from object space over time (motion blur), `None` for a still
    /// object. With keys, the transform at time t is `motion.at(t)`
    /// ([`Object::world_from_object_at`], what both renderers use) and loaders set
    /// `world_from_object` to the first key's.
    #[serde(default)]
    pub motion: Option<crate::math::Motion>,
}

impl Object {
    /// World from object space at `time`: the keyframed transform, or the fixed one.
    pub fn world_from_object_at(&self, time: f32) -> Transform {
        match &self.motion {
            Some(m) => m.at(time),
            None => self.world_from_object,
        }
    }
}

/// A scene.
///
/// Scenes serialize with serde (every type of the scene model does), to send one between
/// processes of the same Lambert version (the Python package pickles scenes for Ray
/// workers); that form is not a file format and may change between versions. Run
/// [`Scene::validate`] on a scene from outside before rendering it.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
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
    /// Linear RGB colour where nothing is hit (when there is no environment map).
    pub background: Vec3,
    /// The environment map: what rays that leave the scene see (the background of both
    /// renderers), and what the rasterizer's reflective materials reflect.
    pub environment: Option<Environment>,
}

/// An environment map's images.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum EnvironmentMap {
    /// One equirectangular (latitude/longitude) image.
    Equirect(TextureId),
    /// Six cube faces: +x, −x, +y, −y, +z, −z (OpenGL's order and orientation).
    Cube([TextureId; 6]),
}

/// The light arriving from far away, by direction ([`crate::texture::environment`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Environment {
    /// The images.
    pub map: EnvironmentMap,
    /// Multiplies the map's values.
    pub intensity: f32,
    /// Rotation of the map about the world's y axis, radians (a positive angle turns the
    /// map counter-clockwise seen from above).
    pub rotation: f32,
}

impl Scene {
    /// Camera `index` (the render setting `camera`).
    ///
    /// # Errors
    /// When the scene has no such camera.
    pub fn camera(&self, index: usize) -> Result<&Camera> {
        self.cameras.get(index).ok_or_else(|| {
            let reason = match self.cameras.len() {
                0 => "the scene has no camera (a scene file needs a [[camera]]; model files are framed \
                      automatically)"
                    .to_string(),
                n => format!("camera {index} does not exist (the scene has {n}: 0 ..= {})", n - 1),
            };
            Error::invalid("camera", reason)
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
        self.objects.push(Object { name: name.into(), geometry, world_from_object, material, motion: None });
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

    /// Moves `src`'s meshes, materials, textures, objects, lights and cameras into `dst`,
    /// remapping their ids, and places them with `world_from_src` (composed onto every object's
    /// and camera's transform; applied to light positions and directions). Light ranges and
    /// intensities are kept as they are. `dst`'s background is kept.
    ///
    /// Returns the range of the new objects' indices in `dst.objects`.
    pub fn append(&mut self, src: Scene, world_from_src: Transform) -> std::ops::Range<usize> {
        let dst = self;
        let mesh_offset = dst.meshes.len() as u32;
        let material_offset = dst.materials.len() as u32;
        let texture_offset = dst.textures.len() as u32;
        dst.meshes.extend(src.meshes);
        dst.textures.extend(src.textures);
        dst.materials.extend(src.materials.into_iter().map(|mut m| {
            let t = &mut m.textures;
            for slot in
                [&mut t.diffuse, &mut t.specular, &mut t.normal, &mut t.bump, &mut t.emission].into_iter().flatten()
            {
                slot.texture += texture_offset;
            }
            m
        }));
        let first = dst.objects.len();
        dst.objects.extend(src.objects.into_iter().map(|mut o| {
            if let Geometry::Mesh(id) = &mut o.geometry {
                *id += mesh_offset;
            }
            o.material += material_offset;
            o.world_from_object = world_from_src * o.world_from_object;
            o.motion = o.motion.map(|m| m.then(&world_from_src));
            o
        }));
        let direction = |d: crate::math::Vec3| world_from_src.vector(d).normalize_or(d);
        dst.lights.extend(src.lights.into_iter().map(|l| match l {
            Light::Ambient { .. } => l,
            Light::Area { object } => Light::Area { object: object + first as u32 },
            Light::Directional { direction: d, color, intensity } => {
                Light::Directional { direction: direction(d), color, intensity }
            }
            Light::Point { position, color, intensity, attenuation, range } => {
                Light::Point { position: world_from_src.point(position), color, intensity, attenuation, range }
            }
            Light::Spot { position, direction: d, inner_angle, outer_angle, color, intensity, attenuation, range } => {
                Light::Spot {
                    position: world_from_src.point(position),
                    direction: direction(d),
                    inner_angle,
                    outer_angle,
                    color,
                    intensity,
                    attenuation,
                    range,
                }
            }
        }));
        dst.cameras.extend(src.cameras.into_iter().map(|mut c| {
            c.world_from_camera = world_from_src * c.world_from_camera;
            c.motion = c.motion.take().map(|m| m.then(&world_from_src));
            c
        }));
        first..dst.objects.len()
    }

    /// Makes every object whose material emits (a non-zero `emission`, such as OBJ `Ke` or
    /// glTF `emissiveFactor`) an area light, unless it is one already or an infinite plane;
    /// returns how many it added. Model files get this when loaded on their own; scene files
    /// name their area lights.
    pub fn add_emissive_lights(&mut self) -> usize {
        let lit: std::collections::HashSet<u32> = self
            .lights
            .iter()
            .filter_map(|l| if let Light::Area { object } = l { Some(*object) } else { None })
            .collect();
        let mut added = 0;
        for (i, o) in self.objects.iter().enumerate() {
            let emits = self.materials.get(o.material as usize).is_some_and(|m| m.emission.max_element() > 0.0);
            let plane = matches!(o.geometry, Geometry::Shape(Shape::Plane { .. }));
            if emits && !plane && !lit.contains(&(i as u32)) {
                self.lights.push(Light::Area { object: i as u32 });
                added += 1;
            }
        }
        added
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
            if let Some(m) = &o.motion {
                m.validate(&format!("{name}.motion"))?;
            }
        }
        for m in &self.materials {
            for (field, v) in [("opacity", m.opacity), ("alpha_cutoff", m.alpha_cutoff)] {
                if !(0.0..=1.0).contains(&v) {
                    return Err(Error::invalid(
                        format!("material '{}'.{field}", m.name),
                        format!("{v} is not in [0, 1]"),
                    ));
                }
            }
            for (slot, t) in [
                ("diffuse", m.textures.diffuse),
                ("specular", m.textures.specular),
                ("normal", m.textures.normal),
                ("bump", m.textures.bump),
                ("emission", m.textures.emission),
                ("occlusion", m.textures.occlusion),
                ("metallic_roughness", m.textures.metallic_roughness),
                ("displacement", m.textures.displacement),
                ("opacity", m.textures.opacity),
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
        for (i, l) in self.lights.iter().enumerate() {
            if let Light::Area { object } = *l {
                let Some(o) = self.objects.get(object as usize) else {
                    return Err(Error::invalid(format!("light {i}.object"), format!("object {object} does not exist")));
                };
                if let Geometry::Shape(Shape::Plane { .. }) = o.geometry {
                    return Err(Error::invalid(
                        format!("light {i}.object"),
                        format!("object '{}' is an infinite plane, which cannot be an area light", o.name),
                    ));
                }
            }
        }
        for c in &self.cameras {
            c.validate()?;
        }
        if let Some(env) = &self.environment {
            let ids: &[TextureId] = match &env.map {
                EnvironmentMap::Equirect(t) => std::slice::from_ref(t),
                EnvironmentMap::Cube(faces) => faces,
            };
            if let Some(t) = ids.iter().find(|&&t| t as usize >= self.textures.len()) {
                return Err(Error::invalid("environment", format!("texture {t} does not exist")));
            }
            if !(env.intensity.is_finite() && env.intensity >= 0.0 && env.rotation.is_finite()) {
                return Err(Error::invalid("environment", "intensity must be finite and ≥ 0, rotation finite"));
            }
        }
        Ok(())
    }
}

/// Where a scene far from the origin is moved for rendering ([`Scene::recentred`]): the
/// centre of its bounds, snapped to a multiple of a power of two near its extent, when that
/// centre lies more than four extents from the origin; `Vec3::ZERO` otherwise (most scenes,
/// which render exactly as given).
pub(crate) fn render_origin(scene: &Scene) -> Vec3 {
    let b = scene.bounds();
    if b.is_empty() || !b.min.is_finite() || !b.max.is_finite() {
        return Vec3::ZERO;
    }
    let (center, extent) = (b.center(), b.extent().max_element());
    let far = center.abs().max_element();
    if far <= 4.0 * extent || !far.is_finite() {
        return Vec3::ZERO;
    }
    // A power-of-two step: the snapped centre and the coordinates near it subtract exactly
    // (Sterbenz), so a scene moved by a multiple of the step renders bit for bit as at home.
    let step = (extent.max(f32::MIN_POSITIVE)).log2().ceil().exp2();
    (center / step).round() * step
}

impl Scene {
    /// The scene moved by `-origin`, so that f32 arithmetic near its geometry is as precise as
    /// near the origin. Every position moves (object transforms, shape parameters of objects
    /// placed by the identity, light positions, cameras); directions and sizes do not, and
    /// neither does any image: depth, distance and normals are invariant under translation.
    pub(crate) fn recentred(&self, origin: Vec3) -> Scene {
        let mut s = self.clone();
        let by = |t: Transform| moved(t, -origin);
        for o in &mut s.objects {
            match &mut o.geometry {
                Geometry::Shape(shape) if o.world_from_object == Transform::IDENTITY && o.motion.is_none() => {
                    *shape = shape.translated(-origin);
                }
                _ => o.world_from_object = by(o.world_from_object),
            }
            o.motion = o.motion.take().map(|m| m.then(&Transform::translate(-origin)));
        }
        for l in &mut s.lights {
            match l {
                Light::Point { position, .. } | Light::Spot { position, .. } => *position -= origin,
                Light::Ambient { .. } | Light::Directional { .. } | Light::Area { .. } => {}
            }
        }
        for c in &mut s.cameras {
            c.world_from_camera = by(c.world_from_camera);
            c.motion = c.motion.take().map(|m| m.then(&Transform::translate(-origin)));
        }
        s
    }
}

/// `t` followed by a translation by `by`, its inverse computed afresh from the moved matrix
/// (composing the old inverse would cancel large terms and lose the precision moving gains).
pub(crate) fn moved(t: Transform, by: Vec3) -> Transform {
    let m = crate::math::Mat4::from_translation(by) * t.matrix();
    Transform::from_matrix(m).unwrap_or(Transform::translate(by) * t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn append_remaps_ids_and_composes_transforms() {
        let tri = crate::geometry::Mesh {
            name: "t".into(),
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            indices: vec![[0, 1, 2]],
            ..Default::default()
        };
        let mut dst = Scene::default();
        dst.add_mesh(tri.clone());
        dst.add_material(Material::default());
        dst.add_object("a", Geometry::Mesh(0), Transform::IDENTITY, 0);
        let mut src = Scene::default();
        src.add_mesh(tri);
        src.textures.push(crate::scene::Texture {
            name: "t".into(),
            texels: std::sync::Arc::new(
                crate::texture::Texels::from_linear(1, 1, &[crate::math::Vec4::ONE]).expect("one texel"),
            ),
            wrap_u: Default::default(),
            wrap_v: Default::default(),
            filter: None,
        });
        dst.textures.push(src.textures[0].clone());
        let mut m = Material::default();
        m.textures.diffuse = Some(TextureSlot::new(0));
        src.add_material(m);
        src.add_object("b", Geometry::Mesh(0), Transform::translate(Vec3::X), 0);
        src.lights.push(Light::Point {
            position: Vec3::ZERO,
            color: Vec3::ONE,
            intensity: 1.0,
            attenuation: crate::scene::Attenuation::NONE,
            range: f32::INFINITY,
        });
        let r = dst.append(src, Transform::translate(Vec3::Y));
        assert_eq!(r, 1..2);
        let o = &dst.objects[1];
        assert_eq!(o.geometry, Geometry::Mesh(1));
        assert_eq!(o.material, 1);
        assert_eq!(o.world_from_object.point(Vec3::ZERO), Vec3::new(1.0, 1.0, 0.0));
        assert_eq!(dst.materials[1].textures.diffuse, Some(TextureSlot::new(1)));
        assert!(matches!(dst.lights[0], Light::Point { position, .. } if position == Vec3::Y));
        dst.validate().unwrap();
    }
}
