//! Safe file access (issue 9): the files a scene names resolve relative to the file naming
//! them, stay below the top-level file's folder unless allowed, are regular files, and are
//! decoded once per load; data: URIs are decoded and network URIs refused.

use lambert::image::io::write_png_rgb8;
use lambert::image::Image;
use lambert::{load, load_with, LoadOptions};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A folder holding `scene/` (the scene's folder) and `outside/` (a sibling it must not read).
struct Tree {
    _dir: tempfile::TempDir,
    scene: PathBuf,
    outside: PathBuf,
}

fn tree() -> Tree {
    let dir = tempfile::tempdir().unwrap();
    let (scene, outside) = (dir.path().join("scene"), dir.path().join("outside"));
    std::fs::create_dir_all(scene.join("textures")).unwrap();
    std::fs::create_dir_all(&outside).unwrap();
    for folder in [&scene, &outside, &scene.join("textures")] {
        let texels = (0..16).map(|i| [(i % 4 * 60) as u8, (i / 4 * 60) as u8, 9]).collect();
        write_png_rgb8(&folder.join("checker.png"), &Image::from_vec(4, 4, texels).unwrap()).unwrap();
        std::fs::write(folder.join("tri.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    }
    std::fs::write(outside.join("secret.bin"), [0u8; 36]).unwrap();
    Tree { _dir: dir, scene, outside }
}

const CAMERA: &str = "[[camera]]\neye = [0, 0, 4]\nlook_at = [0, 0, 0]\n";

fn toml_with_texture(t: &Tree, reference: &str) -> PathBuf {
    let text = format!(
        "{CAMERA}[[material]]\nname = \"m\"\ndiffuse_texture = \"{reference}\"\n[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\n"
    );
    let path = t.scene.join("s.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn err(path: &Path) -> String {
    load(path).map(|_| ()).unwrap_err().to_string()
}

#[test]
fn scene_file_references_stay_in_the_scene_folder_unless_allowed() {
    let t = tree();
    let outside = t.outside.join("checker.png").display().to_string();
    for reference in ["../outside/checker.png", "textures/../../outside/checker.png", outside.as_str(), "/etc/passwd"] {
        let e = err(&toml_with_texture(&t, reference));
        assert!(
            e.contains("s.toml:6") && e.contains("diffuse_texture") && e.contains("outside the scene's folder"),
            "{e}"
        );
        assert!(e.contains("--allow-path"), "{e}");
    }
    // Inside the folder, `..` that stays inside is fine.
    assert!(load(&toml_with_texture(&t, "textures/../checker.png")).is_ok());
    // Allowed: the sibling folder's file loads.
    let path = toml_with_texture(&t, "../outside/checker.png");
    let l = load_with(&path, &LoadOptions { allow_paths: vec![t.outside.clone()] }).unwrap();
    assert_eq!(l.scene.textures.len(), 1);
    assert!(l.sources.iter().any(|s| s.ends_with("outside/checker.png")), "{:?}", l.sources);
    // An allowed folder that does not exist is an error naming it.
    let e = load_with(&path, &LoadOptions { allow_paths: vec![t.outside.join("nope")] }).unwrap_err().to_string();
    assert!(e.contains("allow_path") && e.contains("nope"), "{e}");
    // Network URIs are never fetched.
    let e = err(&toml_with_texture(&t, "https://example.com/checker.png"));
    assert!(e.contains("never fetches"), "{e}");
    // `file://` URIs are percent-decoded and confined like paths.
    let uri = format!("file://{}", t.outside.join("checker.png").display()).replace(' ', "%20");
    assert!(err(&toml_with_texture(&t, &uri)).contains("outside the scene's folder"));
    let uri = format!("file://{}", t.scene.join("checker.png").display()).replace(' ', "%20");
    assert!(load(&toml_with_texture(&t, &uri)).is_ok());
}

#[cfg(unix)]
#[test]
fn symlinks_are_followed_and_then_confined() {
    let t = tree();
    std::os::unix::fs::symlink(t.outside.join("checker.png"), t.scene.join("out.png")).unwrap();
    std::os::unix::fs::symlink(t.scene.join("checker.png"), t.scene.join("in.png")).unwrap();
    let e = err(&toml_with_texture(&t, "out.png"));
    assert!(e.contains("outside the scene's folder") && e.contains("outside/checker.png"), "{e}");
    assert!(load(&toml_with_texture(&t, "in.png")).is_ok());
    // A symlinked folder out of the scene is no way out either.
    std::os::unix::fs::symlink(&t.outside, t.scene.join("door")).unwrap();
    assert!(err(&toml_with_texture(&t, "door/checker.png")).contains("outside the scene's folder"));
}

#[test]
fn obj_and_mtl_references_are_confined() {
    let t = tree();
    std::fs::write(t.outside.join("m.mtl"), "newmtl a\nKd 1 0 0\n").unwrap();
    let obj = t.scene.join("m.obj");
    std::fs::write(&obj, "mtllib ../outside/m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let e = err(&obj);
    assert!(e.contains("m.obj:1") && e.contains("outside the scene's folder"), "{e}");
    // An MTL inside naming a texture outside.
    std::fs::write(t.scene.join("m.mtl"), "newmtl a\nKd 1 0 0\nmap_Kd ../outside/checker.png\n").unwrap();
    std::fs::write(&obj, "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n").unwrap();
    let e = err(&obj);
    assert!(e.contains("m.mtl:3") && e.contains("outside the scene's folder"), "{e}");
    // A scene file placing a model: the model's references are confined to the *scene's*
    // folder, so a model in a subfolder may name a texture beside the scene.
    std::fs::create_dir_all(t.scene.join("models")).unwrap();
    std::fs::write(t.scene.join("models/m.mtl"), "newmtl a\nmap_Kd ../checker.png\n").unwrap();
    std::fs::write(t.scene.join("models/m.obj"), "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n")
        .unwrap();
    let toml = t.scene.join("placed.toml");
    std::fs::write(&toml, format!("{CAMERA}[[object]]\nmesh = \"models/m.obj\"\n")).unwrap();
    let l = load(&toml).unwrap();
    assert_eq!(l.scene.textures.len(), 1);
    // Loaded on its own, the same model may not climb out of its folder.
    assert!(err(&t.scene.join("models/m.obj")).contains("outside the scene's folder"));
}

#[test]
fn windows_paths_fall_back_to_the_file_beside_the_naming_file_with_a_warning() {
    let t = tree();
    std::fs::write(t.scene.join("w.mtl"), "newmtl a\nmap_Kd C:\\Users\\artist\\Desktop\\checker.png\n").unwrap();
    let obj = t.scene.join("w.obj");
    std::fs::write(&obj, "mtllib w.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n").unwrap();
    let l = load(&obj).unwrap();
    assert_eq!(l.scene.textures.len(), 1);
    assert!(l.warnings.iter().any(|w| w.contains("w.mtl:2") && w.contains("not found; using")), "{:?}", l.warnings);
}

/// A glTF whose one buffer (and optionally one image) has the given URIs.
fn gltf(t: &Tree, buffer_uri: &str, image_uri: Option<&str>) -> PathBuf {
    let images = image_uri.map_or(String::new(), |u| {
        format!(r#","images":[{{"uri":"{u}"}}],"textures":[{{"source":0}}],"materials":[{{"pbrMetallicRoughness":{{"baseColorTexture":{{"index":0}}}}}}]"#)
    });
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"buffers":[{{"byteLength":36,"uri":"{buffer_uri}"}}],
        "bufferViews":[{{"buffer":0,"byteLength":36}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}}}}]}}],"nodes":[{{"mesh":0}}],"scenes":[{{"nodes":[0]}}]{images}}}"#
    );
    let path = t.scene.join("m.gltf");
    std::fs::write(&path, json).unwrap();
    path
}

/// A triangle's 36 bytes of positions, as a data: URI.
fn triangle_uri() -> String {
    let floats: [f32; 9] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let bytes: Vec<u8> = floats.iter().flat_map(|f| f.to_le_bytes()).collect();
    format!("data:application/octet-stream;base64,{}", base64(&bytes))
}

fn base64(data: &[u8]) -> String {
    const A: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for c in data.chunks(3) {
        let n = (c[0] as u32) << 16 | (*c.get(1).unwrap_or(&0) as u32) << 8 | *c.get(2).unwrap_or(&0) as u32;
        for i in 0..4 {
            out.push(if i <= c.len() { A[(n >> (18 - 6 * i) & 63) as usize] as char } else { '=' });
        }
    }
    out
}

#[test]
fn gltf_uris_are_confined_decoded_or_refused() {
    let t = tree();
    let secret = t.outside.join("secret.bin").display().to_string();
    let cases = [
        ("../outside/secret.bin", "outside the scene's folder"),
        ("%2e%2e/outside/secret.bin", "outside the scene's folder"),
        (secret.as_str(), "outside the scene's folder"),
        ("http://example.com/secret.bin", "never fetches"),
        ("https://example.com/secret.bin", "never fetches"),
        ("missing.bin", "not found"),
    ];
    for (uri, what) in cases {
        let e = err(&gltf(&t, uri, None));
        assert!(e.contains("m.gltf") && e.contains("buffers[0].uri") && e.contains(what), "{uri}: {e}");
    }
    let file_uri = format!("file://{}", t.outside.join("secret.bin").display()).replace(' ', "%20");
    assert!(err(&gltf(&t, &file_uri, None)).contains("outside the scene's folder"));
    // Images too.
    let e = err(&gltf(&t, &triangle_uri(), Some("../outside/checker.png")));
    assert!(e.contains("images[0].uri") && e.contains("outside the scene's folder"), "{e}");
    // data: URIs are decoded, images included.
    let png = std::fs::read(t.scene.join("checker.png")).unwrap();
    let image_uri = format!("data:image/png;base64,{}", base64(&png));
    let l = load(&gltf(&t, &triangle_uri(), Some(&image_uri))).unwrap();
    assert_eq!(l.scene.textures.len(), 1);
    assert_eq!((l.scene.textures[0].texels.width(), l.scene.textures[0].texels.height()), (4, 4));
    // A broken data: URI names the image.
    let e = err(&gltf(&t, &triangle_uri(), Some("data:image/png;base64,!!!!")));
    assert!(e.contains("images[0]") && e.contains("base64"), "{e}");
}

#[test]
fn a_texture_named_many_times_across_files_is_decoded_once() {
    let t = tree();
    // Eight materials of the scene file and an OBJ's MTL, all naming one PNG.
    let mut text = CAMERA.to_string();
    for i in 0..8 {
        text += &format!(
            "[[material]]\nname = \"m{i}\"\ndiffuse_texture = \"checker.png\"\ntexture_wrap = \"{}\"\n",
            ["repeat", "clamp"][i % 2]
        );
        text += &format!("[[object]]\nshape = \"sphere\"\nmaterial = \"m{i}\"\n");
    }
    std::fs::write(t.scene.join("c.mtl"), "newmtl a\nmap_Kd checker.png\nnewmtl b\nmap_Kd -clamp on checker.png\n")
        .unwrap();
    std::fs::write(
        t.scene.join("c.obj"),
        "mtllib c.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\nusemtl b\nf 1 2 3\n",
    )
    .unwrap();
    text += "[[object]]\nmesh = \"c.obj\"\n[[object]]\nmesh = \"c.obj\"\ntranslate = [1, 0, 0]\n";
    let path = t.scene.join("many.toml");
    std::fs::write(&path, text).unwrap();
    let l = load(&path).unwrap();
    let textures = &l.scene.textures;
    assert!(textures.len() >= 3, "{}", textures.len());
    // Every texture shares the texels of one decode.
    assert!(textures.iter().all(|x| Arc::ptr_eq(&x.texels, &textures[0].texels)), "{} textures", textures.len());
    assert_eq!(l.sources.iter().filter(|s| s.ends_with("checker.png")).count(), 1, "{:?}", l.sources);
}
