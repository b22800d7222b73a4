//! Loading scenes and models from files.
//!
//! [`load`] picks the loader by extension (case-insensitive): `.toml` scene files
//! ([`crate::scene::file`]); `.obj` (+ `.mtl`, [`obj`]), `.gltf` / `.glb` ([`gltf`]), `.ply`
//! and gzip-compressed `.ply.gz` ([`ply`]) model files, which are completed by
//! [`crate::scene::auto::complete`] with a camera and lights when they define none.
//! [`load_model`] loads a model file exactly as it is; [`append_scene`] places one scene
//! inside another (the scene-file loader uses it for model instances).
//!
//! Every object gets a material: loaders add [`crate::scene::Material::default`] where the
//! file gives none. Every mesh is validated ([`crate::geometry::Mesh::validate`]) before it
//! is returned; zero-area triangles are kept.

pub(crate) mod gltf;
pub(crate) mod obj;
pub(crate) mod ply;
pub(crate) mod texture;

use super::{Geometry, Light, Scene};
use crate::math::Transform;
use crate::{Error, FileLoc, Result};
use std::io::Read;
use std::path::{Path, PathBuf};

/// A loaded scene plus the render settings its file asked for.
#[derive(Clone, Debug, Default)]
pub struct Loaded {
    /// The scene.
    pub scene: Scene,
    /// The settings of the scene file's `[render]` table (the defaults for a bare model), to
    /// which callers apply their own with [`crate::RenderSettings::set`].
    pub settings: crate::RenderSettings,
    /// Every file read, for `info`.
    pub sources: Vec<PathBuf>,
}

/// The file formats [`load`] reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// A Lambert scene file (`.toml`).
    SceneFile,
    /// Wavefront OBJ (`.obj`).
    Obj,
    /// glTF 2.0, JSON (`.gltf`) or binary (`.glb`).
    Gltf,
    /// Stanford PLY (`.ply`).
    Ply,
    /// Gzip-compressed Stanford PLY (`.ply.gz`).
    PlyGz,
}

impl Format {
    /// The format of a file, from its extension (case-insensitive).
    ///
    /// # Errors
    /// [`Error::UnsupportedFormat`] naming the file for any other extension.
    pub fn from_path(path: &Path) -> Result<Self> {
        let name = path.file_name().map(|n| n.to_string_lossy().to_lowercase()).unwrap_or_default();
        let ext = |e: &str| name.ends_with(e) && name.len() > e.len();
        Ok(if ext(".ply.gz") {
            Format::PlyGz
        } else if ext(".toml") {
            Format::SceneFile
        } else if ext(".obj") {
            Format::Obj
        } else if ext(".gltf") || ext(".glb") {
            Format::Gltf
        } else if ext(".ply") {
            Format::Ply
        } else {
            return Err(Error::UnsupportedFormat {
                path: path.into(),
                reason: "unknown extension (expected .toml, .obj, .gltf, .glb, .ply or .ply.gz)".into(),
            });
        })
    }
}

/// Loads a scene file, or a model file completed with an automatic camera and lights
/// ([`crate::scene::auto::complete`]).
///
/// # Errors
/// [`Error::UnsupportedFormat`] for an unknown extension; otherwise the loader's errors, each
/// naming the file and the line or field.
pub fn load(path: &Path) -> Result<Loaded> {
    match Format::from_path(path)? {
        Format::SceneFile => crate::scene::file::load(path),
        Format::Obj | Format::Gltf | Format::Ply | Format::PlyGz => {
            let (mut scene, sources) = load_model_with_sources(path)?;
            super::auto::complete(&mut scene);
            Ok(Loaded { scene, settings: crate::RenderSettings::default(), sources })
        }
    }
}

/// Loads a model file (`.obj`, `.gltf`, `.glb`, `.ply`, `.ply.gz`): its meshes, materials,
/// textures, objects and (glTF) cameras and lights, exactly as the file defines them.
///
/// # Errors
/// [`Error::UnsupportedFormat`] for other extensions (including `.toml`); [`Error::Io`] when
/// the file cannot be read; [`Error::Parse`] naming the file and line or field when it is
/// empty or malformed; [`Error::DegenerateGeometry`] for unusable meshes.
pub fn load_model(path: &Path) -> Result<Scene> {
    load_model_with_sources(path).map(|(s, _)| s)
}

/// [`load_model`], also returning every file read (the model, `.mtl` libraries, textures,
/// glTF buffers and images).
///
/// # Errors
/// As [`load_model`].
pub fn load_model_with_sources(path: &Path) -> Result<(Scene, Vec<PathBuf>)> {
    let format = Format::from_path(path)?;
    if format == Format::SceneFile {
        return Err(Error::UnsupportedFormat {
            path: path.into(),
            reason: "a scene file is not a model (load it with lambert::load)".into(),
        });
    }
    let mut bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    if format == Format::PlyGz {
        let mut out = Vec::new();
        flate2::read::MultiGzDecoder::new(&bytes[..])
            .read_to_end(&mut out)
            .map_err(|e| Error::parse(FileLoc::file(path), format!("cannot decompress gzip data: {e}")))?;
        bytes = out;
    }
    if bytes.iter().all(u8::is_ascii_whitespace) {
        return Err(Error::parse(FileLoc::file(path), "the file is empty"));
    }
    let mut sources = vec![path.to_path_buf()];
    let scene = match format {
        Format::Obj => obj::parse(path, &String::from_utf8_lossy(&bytes), &mut sources)?,
        Format::Gltf => gltf::parse(path, &bytes, &mut sources)?,
        Format::Ply | Format::PlyGz => ply::parse(path, &bytes)?,
        Format::SceneFile => unreachable!("refused above"),
    };
    scene.validate()?;
    Ok((scene, sources))
}

/// Moves `src`'s meshes, materials, textures, objects, lights and cameras into `dst`,
/// remapping their ids, and places them with `world_from_src` (composed onto every object's
/// and camera's transform; applied to light positions and directions). Light ranges and
/// intensities are kept as they are. `dst`'s background is kept.
///
/// Returns the range of the new objects' indices in `dst.objects`.
pub fn append_scene(dst: &mut Scene, src: Scene, world_from_src: Transform) -> std::ops::Range<usize> {
    let mesh_offset = dst.meshes.len() as u32;
    let material_offset = dst.materials.len() as u32;
    let texture_offset = dst.textures.len() as u32;
    dst.meshes.extend(src.meshes);
    dst.textures.extend(src.textures);
    dst.materials.extend(src.materials.into_iter().map(|mut m| {
        let t = &mut m.textures;
        for slot in [&mut t.diffuse, &mut t.specular, &mut t.normal, &mut t.bump, &mut t.emission].into_iter().flatten()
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
        o
    }));
    let direction = |d: crate::math::Vec3| world_from_src.vector(d).normalize_or(d);
    dst.lights.extend(src.lights.into_iter().map(|l| match l {
        Light::Ambient { .. } => l,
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
        c
    }));
    first..dst.objects.len()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;
    use crate::scene::{Material, TextureSlot};

    #[test]
    fn formats_by_extension() {
        assert_eq!(Format::from_path(Path::new("a/B.OBJ")).unwrap(), Format::Obj);
        assert_eq!(Format::from_path(Path::new("x.Ply.GZ")).unwrap(), Format::PlyGz);
        assert_eq!(Format::from_path(Path::new("x.glb")).unwrap(), Format::Gltf);
        let e = Format::from_path(Path::new("model.stl")).unwrap_err().to_string();
        assert!(e.contains("model.stl") && e.contains("unsupported"), "{e}");
        assert!(load_model(Path::new("scene.toml")).is_err());
    }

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
            image: crate::image::Image::new(1, 1, crate::math::Vec4::ONE),
            wrap_u: Default::default(),
            wrap_v: Default::default(),
        });
        dst.textures.push(src.textures[0].clone());
        let mut m = Material::default();
        m.textures.diffuse = Some(TextureSlot { texture: 0 });
        src.add_material(m);
        src.add_object("b", Geometry::Mesh(0), Transform::translate(Vec3::X), 0);
        src.lights.push(Light::Point {
            position: Vec3::ZERO,
            color: Vec3::ONE,
            intensity: 1.0,
            attenuation: crate::scene::Attenuation::NONE,
            range: f32::INFINITY,
        });
        let r = append_scene(&mut dst, src, Transform::translate(Vec3::Y));
        assert_eq!(r, 1..2);
        let o = &dst.objects[1];
        assert_eq!(o.geometry, Geometry::Mesh(1));
        assert_eq!(o.material, 1);
        assert_eq!(o.world_from_object.point(Vec3::ZERO), Vec3::new(1.0, 1.0, 0.0));
        assert_eq!(dst.materials[1].textures.diffuse, Some(TextureSlot { texture: 1 }));
        assert!(matches!(dst.lights[0], Light::Point { position, .. } if position == Vec3::Y));
        dst.validate().unwrap();
    }
}
