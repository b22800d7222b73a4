//! Model-file materials as the renderers show them: MTL illumination models (mirror and
//! glass in the ray tracer) and glTF textures (emission, occlusion, metallic-roughness),
//! each on a small file written by the test and placed by a scene file.

mod common;

use lambert::{Film, Prepared, RenderSettings, Renderer, Vec3};
use std::path::{Path, PathBuf};

fn tmp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lambert-model-materials-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A scene file in `dir` looking down −z from (0, 0, 3) at the model `model`, lit by an
/// ambient light of intensity 1 only, in front of `background`.
fn scene_file(dir: &Path, model: &str, background: [f32; 3]) -> PathBuf {
    let [r, g, b] = background;
    let text = format!(
        "background = [{r}, {g}, {b}]\n[[camera]]\neye = [0, 0, 3]\nlook_at = [0, 0, 0]\nfov_deg = 40\n\
         [[light]]\ntype = \"ambient\"\ncolor = 1\n[[object]]\nmesh = \"{model}\"\n"
    );
    let path = dir.join("scene.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn render(scene: &Path, renderer: Renderer, w: u32, h: u32) -> Film {
    let loaded = lambert::load(scene).unwrap();
    let settings = RenderSettings { renderer, ..common::settings(w, h) };
    lambert::render(&Prepared::new(loaded.scene).unwrap(), &settings).unwrap()
}

fn centre(film: &Film) -> Vec3 {
    *film.color.get(film.width() / 2, film.height() / 2)
}

fn assert_close(a: Vec3, b: Vec3, tol: f32, what: &str) {
    assert!((a - b).abs().max_element() <= tol, "{what}: {a} vs {b}");
}

/// A 2 × 2 quad facing +z at depth `z`, as OBJ lines (vertices numbered from `first`).
fn quad(name: &str, material: &str, z: f32, first: u32) -> String {
    let f = first;
    format!(
        "o {name}\nusemtl {material}\nv -1 -1 {z}\nv 1 -1 {z}\nv 1 1 {z}\nv -1 1 {z}\nf {} {} {} {}\n",
        f,
        f + 1,
        f + 2,
        f + 3
    )
}

#[test]
fn mtl_illum_3_is_a_mirror_and_illum_4_glass_in_the_ray_tracer() {
    let background = [0.2, 0.5, 0.9];
    // A black quad facing the camera: illum 2 shows it black; illum 3 (Ks 0: a full mirror)
    // reflects the camera's ray straight back, into the background.
    let dir = tmp_dir("mirror");
    for (illum, expected) in [(2, Vec3::ZERO), (3, Vec3::from(background))] {
        std::fs::write(dir.join("m.mtl"), format!("newmtl mirror\nKd 0 0 0\nillum {illum}\n")).unwrap();
        std::fs::write(dir.join("m.obj"), format!("mtllib m.mtl\n{}", quad("mirror", "mirror", 0.0, 1))).unwrap();
        let film = render(&scene_file(&dir, "m.obj", background), Renderer::Raytrace, 16, 12);
        assert_close(centre(&film), expected, 1e-4, &format!("illum {illum}"));
    }
    // Glass (illum 4, d 0, Ni 1: no bending, no Fresnel reflection) of filter colour Tf in
    // front of a white matte quad lit by ambient 1: the pixel is Tf, the glass's own terms 0.
    let dir = tmp_dir("glass");
    std::fs::write(
        dir.join("m.mtl"),
        "newmtl glass\nillum 4\nKd 0 0 0\nKs 0 0 0\nd 0\nNi 1\nTf 1 0.5 0.25\nnewmtl white\nKd 1 1 1\nillum 1\n",
    )
    .unwrap();
    let obj = format!("mtllib m.mtl\n{}{}", quad("glass", "glass", 0.0, 1), quad("wall", "white", -1.0, 5));
    std::fs::write(dir.join("m.obj"), obj).unwrap();
    let scene = scene_file(&dir, "m.obj", background);
    let film = render(&scene, Renderer::Raytrace, 16, 12);
    assert_close(centre(&film), Vec3::new(1.0, 0.5, 0.25), 1e-4, "through the glass");
    // The rasterizer has no transmission: it shows the glass's own (black) surface.
    let film = render(&scene, Renderer::Raster, 16, 12);
    assert_close(centre(&film), Vec3::ZERO, 1e-4, "rasterized glass");
}

#[test]
fn mtl_illum_0_is_a_constant_colour_in_both_renderers() {
    let dir = tmp_dir("constant");
    std::fs::write(dir.join("m.mtl"), "newmtl flat\nKd 0.25 0.5 0.75\nKa 1 1 1\nKs 1 1 1\nillum 0\n").unwrap();
    std::fs::write(dir.join("m.obj"), format!("mtllib m.mtl\n{}", quad("flat", "flat", 0.0, 1))).unwrap();
    let scene = scene_file(&dir, "m.obj", [0.0; 3]);
    for renderer in [Renderer::Raster, Renderer::Raytrace] {
        // Lit by ambient 1, Ka 1 would give 1 + Kd; illum 0 turns the ambient off.
        let film = render(&scene, renderer, 16, 12);
        assert_close(centre(&film), Vec3::new(0.25, 0.5, 0.75), 1e-4, &format!("{renderer:?}"));
    }
}
