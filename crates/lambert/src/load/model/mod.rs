//! Model files: `.obj` (+ `.mtl`, [`obj`]), `.gltf` / `.glb` ([`gltf`]), `.ply` and
//! gzip-compressed `.ply.gz` ([`ply`]), and the textures they name ([`texture`]).
//! [`load_model`] loads a model file exactly as it is.
//!
//! Every object gets a material: loaders add [`crate::scene::Material::default`] where the
//! file gives none. Every mesh is validated ([`crate::geometry::Mesh::validate`]) before it
//! is returned; zero-area triangles are kept.

pub(crate) mod gltf;
pub(crate) mod obj;
pub(crate) mod ply;
pub(crate) mod texture;

use super::format::Format;
use crate::scene::Scene;
use crate::{Error, FileLoc, Result};
use std::io::Read;
use std::path::{Path, PathBuf};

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_by_extension() {
        assert_eq!(Format::from_path(Path::new("a/B.OBJ")).unwrap(), Format::Obj);
        assert_eq!(Format::from_path(Path::new("x.Ply.GZ")).unwrap(), Format::PlyGz);
        assert_eq!(Format::from_path(Path::new("x.glb")).unwrap(), Format::Gltf);
        let e = Format::from_path(Path::new("model.stl")).unwrap_err().to_string();
        assert!(e.contains("model.stl") && e.contains("unsupported"), "{e}");
        assert!(load_model(Path::new("scene.toml")).is_err());
    }
}
