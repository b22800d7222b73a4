//! Model files: `.obj` (+ `.mtl`, [`obj`]), `.gltf` / `.glb` ([`gltf`]), `.ply` and
//! gzip-compressed `.ply.gz` ([`ply`]), and the textures they name ([`texture`]).
//! [`load_model`] loads a model file exactly as it is.
//!
//! Every object gets a material: loaders add [`crate::scene::Material::default`] where the
//! file gives none. Every mesh is validated ([`crate::geometry::Mesh::validate`]) before it
//! is returned; zero-area triangles are kept.

pub(crate) mod gltf;
mod gltf_anim;
mod gltf_check;
mod gltf_data;
mod gltf_material;
mod mtl;
pub(crate) mod obj;
pub(crate) mod ply;
mod ply_header;
pub(crate) mod texture;

use super::access::{Files, LoadOptions};
use super::format::Format;
use crate::scene::Scene;
use crate::{Error, FileLoc, Result};
use std::io::Read;
use std::path::{Path, PathBuf};

/// Inflates gzip data, refusing to grow past `limit` bytes.
fn inflate(path: &Path, compressed: &[u8], limit: u64) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    flate2::read::MultiGzDecoder::new(compressed)
        .take(limit.saturating_add(1))
        .read_to_end(&mut out)
        .map_err(|e| Error::parse(FileLoc::file(path), format!("cannot decompress gzip data: {e}")))?;
    if out.len() as u64 > limit {
        return Err(Error::parse(
            FileLoc::file(path),
            format!("inflates to more than {} MiB (a gzip bomb?); {}", limit >> 20, crate::limits::INFLATED_MIB.hint()),
        ));
    }
    Ok(out)
}

fn max_inflated_bytes() -> u64 {
    crate::limits::INFLATED_MIB.get().saturating_mul(1 << 20)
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
    load_model_file(path).map(|m| (m.scene, m.sources))
}

/// A model file as loaded: the scene, every file read, and what was wrong in the files but
/// recovered from (each warning names the file and line).
#[derive(Clone, Debug, Default)]
pub struct ModelFile {
    /// The model's meshes, materials, textures, objects, cameras and lights.
    pub scene: Scene,
    /// Every file read: the model, `.mtl` libraries, textures, glTF buffers and images.
    pub sources: Vec<PathBuf>,
    /// Values outside their range that were clamped, with where they were.
    pub warnings: Vec<String>,
}

/// [`load_model`], with the files read and the warnings. Files the model names are read
/// only from its own folder and below (see [`LoadOptions`]).
///
/// # Errors
/// As [`load_model`].
pub fn load_model_file(path: &Path) -> Result<ModelFile> {
    load_model_file_with(path, &LoadOptions::default())
}

/// [`load_model_file`] with options: folders besides the model's own that it may name.
///
/// # Errors
/// As [`load_model`]; [`Error::InvalidParameter`] when an allowed folder does not exist.
pub fn load_model_file_with(path: &Path, options: &LoadOptions) -> Result<ModelFile> {
    let mut files = Files::new(path, options)?;
    let scene = load_in(path, &mut files)?;
    Ok(ModelFile { scene, sources: files.sources, warnings: files.warnings })
}

/// Loads a model file within a load's [`Files`] (the top-level file's, for a model placed
/// by a scene file).
pub(crate) fn load_in(path: &Path, files: &mut Files) -> Result<Scene> {
    let format = Format::from_path(path)?;
    if format == Format::SceneFile {
        return Err(Error::UnsupportedFormat {
            path: path.into(),
            reason: "a scene file is not a model (load it with lambert::load)".into(),
        });
    }
    let mut bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    files.add_source(path);
    if format == Format::PlyGz {
        bytes = inflate(path, &bytes, max_inflated_bytes())?;
    }
    if bytes.iter().all(u8::is_ascii_whitespace) {
        return Err(Error::parse(FileLoc::file(path), "the file is empty"));
    }
    let scene = match format {
        Format::Obj => obj::parse(path, &String::from_utf8_lossy(&bytes), files)?,
        Format::Gltf => parse_gltf_guarded(path, &bytes, files)?,
        Format::Ply | Format::PlyGz => ply::parse(path, &bytes, &mut files.warnings)?,
        Format::SceneFile => unreachable!("refused above"),
    };
    scene.validate()?;
    Ok(scene)
}

/// [`gltf::parse`] behind a last-resort guard: the `gltf` crate trusts parts of its input
/// (accessor component types, strides, indices) and panics on some malformed files. A panic
/// inside it becomes an error naming the file. This is a backstop, not the fix: the checks
/// that matter are made before the crate sees the data, and every panic found is a bug to fix
/// there (the panic message still goes to standard error through the default hook).
fn parse_gltf_guarded(path: &Path, bytes: &[u8], files: &mut Files) -> Result<Scene> {
    let guarded = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| gltf::parse(path, bytes, files)));
    guarded.unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "no message".into());
        Err(Error::parse(FileLoc::file(path), format!("malformed glTF: the glTF reader gave up on this file ({what})")))
    })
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

    #[test]
    fn a_float_index_accessor_is_an_error_not_a_panic() {
        // Three positions and an index accessor of component type FLOAT (5126), which the
        // spec forbids and the gltf crate does not expect.
        let dir = std::env::temp_dir().join(format!("lambert-gltf-float-idx-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let positions: Vec<u8> = [0f32, 0., 0., 1., 0., 0., 0., 1., 0.].iter().flat_map(|v| v.to_le_bytes()).collect();
        let indices: Vec<u8> = [0f32, 1., 2.].iter().flat_map(|v| v.to_le_bytes()).collect();
        let data = [positions, indices].concat();
        let uri = format!("data:application/octet-stream;base64,{}", base64(&data));
        let json = format!(
            r#"{{"asset":{{"version":"2.0"}},"buffers":[{{"byteLength":48,"uri":"{uri}"}}],
            "bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":36}},{{"buffer":0,"byteOffset":36,"byteLength":12}}],
            "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
                         {{"bufferView":1,"componentType":5126,"count":3,"type":"SCALAR"}}],
            "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
            "nodes":[{{"mesh":0}}],"scenes":[{{"nodes":[0]}}],"scene":0}}"#
        );
        let path = dir.join("float_indices.gltf");
        std::fs::write(&path, json).unwrap();
        let e = load_model(&path).unwrap_err().to_string();
        assert!(e.contains("float_indices.gltf") && e.contains("unsigned integer scalars"), "{e}");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn malformed_accessors_are_errors_not_panics() {
        let dir = std::env::temp_dir().join(format!("lambert-gltf-accessors-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let positions: Vec<u8> = [0f32, 0., 0., 1., 0., 0., 0., 1., 0.].iter().flat_map(|v| v.to_le_bytes()).collect();
        let uri = format!("data:application/octet-stream;base64,{}", base64(&positions));
        let doc = |view: &str, attribute: usize| {
            format!(
                r#"{{"asset":{{"version":"2.0"}},"buffers":[{{"byteLength":36,"uri":"{uri}"}}],
                "bufferViews":[{view}],
                "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}],
                "meshes":[{{"primitives":[{{"attributes":{{"POSITION":{attribute}}}}}]}}],
                "nodes":[{{"mesh":0}}],"scenes":[{{"nodes":[0]}}],"scene":0}}"#
            )
        };
        let cases = [
            ("stride.gltf", doc(r#"{"buffer":0,"byteLength":36,"byteStride":4}"#, 0)),
            ("missing_accessor.gltf", doc(r#"{"buffer":0,"byteLength":36}"#, 7)),
        ];
        for (name, json) in cases {
            let path = dir.join(name);
            std::fs::write(&path, json).unwrap();
            let e = load_model(&path).unwrap_err().to_string();
            assert!(e.contains(name) && !e.contains("gave up"), "{name}: {e}");
        }
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn gzip_bombs_stop_at_the_inflated_size_limit() {
        use std::io::Write;
        let mut w = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        w.write_all(&vec![b' '; 3 << 20]).unwrap();
        let gz = w.finish().unwrap();
        assert!(gz.len() < 64 << 10, "compresses well");
        let e = inflate(Path::new("bomb.ply.gz"), &gz, 2 << 20).unwrap_err().to_string();
        assert!(
            e.contains("bomb.ply.gz") && e.contains("more than 2 MiB") && e.contains(crate::limits::INFLATED_MIB.env),
            "{e}"
        );
        assert_eq!(inflate(Path::new("ok.ply.gz"), &gz, 3 << 20).unwrap().len(), 3 << 20);
        assert_eq!(
            max_inflated_bytes() >> 20,
            crate::limits::INFLATED_MIB.default,
            "the default (no override in tests)"
        );
    }

    #[test]
    fn node_expansion_is_counted_before_building() {
        // 40 nodes, each naming the next twice: 2^40 placements of the last one.
        let dir = std::env::temp_dir().join(format!("lambert-gltf-laughs-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let nodes: Vec<String> =
            (0..40).map(|i| if i < 39 { format!(r#"{{"children":[{0},{0}]}}"#, i + 1) } else { "{}".into() }).collect();
        let json = format!(
            r#"{{"asset":{{"version":"2.0"}},"nodes":[{}],"scenes":[{{"nodes":[0]}}],"scene":0}}"#,
            nodes.join(",")
        );
        let path = dir.join("laughs.gltf");
        std::fs::write(&path, json).unwrap();
        let e = load_model(&path).unwrap_err().to_string();
        assert!(e.contains("laughs.gltf") && e.contains("placements"), "{e}");
        // A cycle with no scene: no root to start from.
        let cycle = r#"{"asset":{"version":"2.0"},"nodes":[{"children":[1]},{"children":[0]}]}"#;
        std::fs::write(&path, cycle).unwrap();
        let e = load_model(&path).unwrap_err().to_string();
        assert!(e.contains("cycle"), "{e}");
        // A cycle below a scene's root is unbounded.
        let cycle =
            r#"{"asset":{"version":"2.0"},"nodes":[{"children":[1]},{"children":[0]}],"scenes":[{"nodes":[0]}]}"#;
        std::fs::write(&path, cycle).unwrap();
        let e = load_model(&path).unwrap_err().to_string();
        assert!(e.contains("cycle") || e.contains("unboundedly"), "{e}");
        std::fs::remove_dir_all(dir).unwrap();
    }

    fn base64(data: &[u8]) -> String {
        const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        let mut out = String::new();
        for c in data.chunks(3) {
            let n = (c[0] as u32) << 16 | (*c.get(1).unwrap_or(&0) as u32) << 8 | *c.get(2).unwrap_or(&0) as u32;
            for k in 0..4 {
                out.push(if k <= c.len() { A[(n >> (18 - 6 * k) & 63) as usize] as char } else { '=' });
            }
        }
        out
    }
}
