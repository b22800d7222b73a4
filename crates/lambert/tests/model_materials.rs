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

// ---------------------------------------------------------------- glTF

/// Writes `dir/quad.bin` and `dir/quad.gltf`: a 2 × 2 quad facing +z whose glTF uv runs
/// (0, 0) at the top-left to (1, 1) at the bottom-right, of material `material` (JSON), with
/// `images` (PNG files in `dir`, each with its own texture of a nearest-filtering sampler)
/// and `extra` top-level members.
fn quad_gltf(dir: &Path, material: &str, images: &[&str], extra: &str) -> PathBuf {
    let positions: [f32; 12] = [-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0];
    let uvs: [f32; 8] = [0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0];
    let indices: [u16; 6] = [0, 1, 2, 0, 2, 3];
    let mut bin: Vec<u8> = positions.iter().chain(&uvs).flat_map(|f| f.to_le_bytes()).collect();
    bin.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    std::fs::write(dir.join("quad.bin"), &bin).unwrap();
    let list = |f: &dyn Fn(usize, &str) -> String| {
        images.iter().enumerate().map(|(i, s)| f(i, s)).collect::<Vec<_>>().join(",")
    };
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"TEXCOORD_0":1}},"indices":2,"material":0}}]}}],
        "buffers":[{{"uri":"quad.bin","byteLength":{}}}],
        "bufferViews":[{{"buffer":0,"byteLength":48}},{{"buffer":0,"byteOffset":48,"byteLength":32}},{{"buffer":0,"byteOffset":80,"byteLength":12}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[-1,-1,0],"max":[1,1,0]}},
                     {{"bufferView":1,"componentType":5126,"count":4,"type":"VEC2"}},
                     {{"bufferView":2,"componentType":5123,"count":6,"type":"SCALAR"}}],
        "samplers":[{{"magFilter":9728,"minFilter":9728}}],
        "images":[{}],"textures":[{}],
        "materials":[{material}]{extra}}}"#,
        bin.len(),
        list(&|_, s| format!(r#"{{"uri":"{s}"}}"#)),
        list(&|i, _| format!(r#"{{"source":{i},"sampler":0}}"#)),
    );
    let path = dir.join("quad.gltf");
    std::fs::write(&path, json).unwrap();
    path
}

/// A 2 × 1 PNG: `left` and `right` texels.
fn two_texels(dir: &Path, name: &str, left: [u8; 3], right: [u8; 3]) {
    let img = lambert::Image::from_vec(2, 1, vec![left, right]).unwrap();
    lambert::image::io::write_png_rgb8(&dir.join(name), &img).unwrap();
}

/// The colours of the quad's left and right halves (pixels of 16 × 12), in both renderers.
fn halves(dir: &Path) -> [(Vec3, Vec3); 2] {
    let scene = scene_file(dir, "quad.gltf", [0.0; 3]);
    [Renderer::Raster, Renderer::Raytrace].map(|r| {
        let film = render(&scene, r, 16, 12);
        (*film.color.get(4, 6), *film.color.get(11, 6))
    })
}

#[test]
fn gltf_emissive_textures_render_as_the_texture_in_both_renderers() {
    let dir = tmp_dir("gltf-emissive");
    two_texels(&dir, "e.png", [255, 0, 0], [0, 0, 255]);
    // Black base colour, lit by ambient light only: what shows is the emission.
    let material = r#"{"pbrMetallicRoughness":{"baseColorFactor":[0,0,0,1],"metallicFactor":0},
        "emissiveFactor":[1,1,1],"emissiveTexture":{"index":0}}"#;
    quad_gltf(&dir, material, &["e.png"], "");
    for (left, right) in halves(&dir) {
        assert_close(left, Vec3::X, 1e-4, "left half: the texture's red texel");
        assert_close(right, Vec3::Z, 1e-4, "right half: the texture's blue texel");
    }
    // KHR_materials_emissive_strength multiplies the factor.
    let material = material.replace(
        r#""emissiveFactor":[1,1,1]"#,
        r#""emissiveFactor":[0.5,0.5,0.5],"extensions":{"KHR_materials_emissive_strength":{"emissiveStrength":4}}"#,
    );
    quad_gltf(&dir, &material, &["e.png"], r#","extensionsUsed":["KHR_materials_emissive_strength"]"#);
    for (left, right) in halves(&dir) {
        assert_close(left, 2.0 * Vec3::X, 1e-4, "left half, strength 4 × factor 0.5");
        assert_close(right, 2.0 * Vec3::Z, 1e-4, "right half");
    }
}

#[test]
fn gltf_occlusion_darkens_the_ambient_term_and_metallic_roughness_is_per_texel() {
    // Occlusion 0 (left) and 1 (right) at strength 0.5: ambient × (1 + 0.5 (occ − 1)).
    let dir = tmp_dir("gltf-occlusion");
    two_texels(&dir, "o.png", [0, 255, 255], [255, 0, 0]);
    let material = r#"{"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0},
        "occlusionTexture":{"index":0,"strength":0.5}}"#;
    quad_gltf(&dir, material, &["o.png"], "");
    for (left, right) in halves(&dir) {
        assert_close(left, Vec3::splat(0.5), 1e-4, "occluded half");
        assert_close(right, Vec3::ONE, 1e-4, "open half");
    }
    // Metalness 0 (left) and 1 (right) in blue: the dielectric half keeps its base colour as
    // diffuse (and ambient), the metal half has none. Averaged at load, both would be half.
    let dir = tmp_dir("gltf-metallic");
    two_texels(&dir, "mr.png", [0, 255, 0], [0, 255, 255]);
    let material = r#"{"pbrMetallicRoughness":{"baseColorFactor":[0.8,0.4,0.2,1],"metallicFactor":1,
        "roughnessFactor":1,"metallicRoughnessTexture":{"index":0}}}"#;
    quad_gltf(&dir, material, &["mr.png"], "");
    for (left, right) in halves(&dir) {
        assert_close(left, Vec3::new(0.8, 0.4, 0.2), 1e-4, "dielectric half");
        assert_close(right, Vec3::ZERO, 1e-4, "metal half");
    }
}

#[test]
fn gltf_texture_parameters_sampler_filters_and_extensions() {
    let dir = tmp_dir("gltf-params");
    two_texels(&dir, "t.png", [255, 255, 255], [0, 0, 0]);
    let transform = r#""extensions":{"KHR_texture_transform":{"offset":[0.5,0.25],"rotation":0.5,"scale":[2,3]}}"#;
    let material = format!(
        r#"{{"pbrMetallicRoughness":{{"baseColorTexture":{{"index":0,{transform}}}}},
        "normalTexture":{{"index":0,"scale":0.5,{transform}}},
        "occlusionTexture":{{"index":0,"strength":0.25,"texCoord":2}}}}"#
    );
    let used = r#","extensionsUsed":["KHR_texture_transform","EXT_imaginary"]"#;
    let f = lambert::load_model_file(&quad_gltf(&dir, &material, &["t.png"], used)).unwrap();
    let (s, m) = (&f.scene, &f.scene.materials[0]);
    let (d, n, o) = (m.textures.diffuse.unwrap(), m.textures.normal.unwrap(), m.textures.occlusion.unwrap());
    assert_eq!((n.strength, o.strength), (0.5, 0.25));
    // The same transform on a typed textureInfo and on the normal texture's JSON; none on
    // the occlusion texture. Lambert's (0.5, 0.5) is glTF's (0.5, 0.5): 2 · 0.5 = 1 and
    // 3 · 0.5 = 1.5, rotated by 0.5 rad, offset, and flipped back.
    assert_eq!(d.transform, n.transform);
    let (sin, cos) = 0.5f32.sin_cos();
    let expected = lambert::Vec2::new(0.5 + cos * 1.0 + sin * 1.5, 1.0 - (0.25 - sin * 1.0 + cos * 1.5));
    assert!((d.transform.transform_point2(lambert::Vec2::splat(0.5)) - expected).length() < 1e-5);
    assert_eq!(o.transform, lambert::math::Affine2::IDENTITY);
    assert_eq!(s.textures[d.texture as usize].filter, Some(lambert::texture::TextureFilter::Nearest));
    let w = f.warnings.join("\n");
    assert!(w.contains("(extensionsUsed): Lambert does not read EXT_imaginary"), "{w}");
    assert!(w.contains("materials[0].occlusionTexture): texture coordinate set 2"), "{w}");
    assert_eq!(o.uv_set, 0, "an unknown set reads the first");
    assert!(!w.contains("KHR_texture_transform"), "{w}");
    // A required extension Lambert does not read is an error naming it; honoured ones load.
    let required = r#","extensionsUsed":["EXT_imaginary"],"extensionsRequired":["EXT_imaginary"]"#;
    let e = lambert::load_model(&quad_gltf(&dir, &material, &["t.png"], required)).unwrap_err().to_string();
    assert!(e.contains("quad.gltf (extensionsRequired)") && e.contains("requires EXT_imaginary"), "{e}");
    let required = r#","extensionsUsed":["KHR_texture_transform"],"extensionsRequired":["KHR_texture_transform"]"#;
    lambert::load_model(&quad_gltf(&dir, &material, &["t.png"], required)).unwrap();
}

/// A 2 × 1 RGBA PNG: `left` and `right` texels.
fn two_rgba_texels(dir: &Path, name: &str, left: [u8; 4], right: [u8; 4]) {
    let img = image::RgbaImage::from_raw(2, 1, [left, right].concat()).unwrap();
    img.save(dir.join(name)).unwrap();
}

#[test]
fn gltf_alpha_modes_mask_and_blend_in_both_renderers() {
    let background = [0.0, 0.0, 1.0];
    // MASK: the base colour texture's alpha (1 left, 0.2 right) against the cutoff 0.5.
    let dir = tmp_dir("gltf-mask");
    two_rgba_texels(&dir, "a.png", [255, 255, 255, 255], [255, 255, 255, 51]);
    let material = r#"{"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0,
        "baseColorTexture":{"index":0}},"alphaMode":"MASK","alphaCutoff":0.5}"#;
    quad_gltf(&dir, material, &["a.png"], "");
    let scene = scene_file(&dir, "quad.gltf", background);
    let loaded = lambert::load(&scene).unwrap();
    let m = &loaded.scene.materials[0];
    assert_eq!((m.alpha_mode, m.alpha_cutoff, m.opacity), (lambert::AlphaMode::Mask, 0.5, 1.0));
    for (left, right) in halves_over(&dir, background) {
        assert_close(left, Vec3::ONE, 1e-4, "the kept half");
        assert_close(right, Vec3::from(background), 1e-4, "the cut half shows the background");
    }
    // A lower cutoff keeps both halves; OPAQUE ignores alpha.
    for material in [material.replace("0.5}", "0.1}"), material.replace(r#""MASK""#, r#""OPAQUE""#)] {
        quad_gltf(&dir, &material, &["a.png"], "");
        for (left, right) in halves_over(&dir, background) {
            assert_close(left, Vec3::ONE, 1e-4, &material);
            assert_close(right, Vec3::ONE, 1e-4, &material);
        }
    }
    // BLEND: coverage = baseColorFactor's alpha × the texture's: 0.5 and 0.1 over blue.
    let material = r#"{"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,0.5],"metallicFactor":0,
        "baseColorTexture":{"index":0}},"alphaMode":"BLEND"}"#;
    quad_gltf(&dir, material, &["a.png"], "");
    for (left, right) in halves_over(&dir, background) {
        assert_close(left, Vec3::new(0.5, 0.5, 1.0), 1e-3, "half covered");
        assert_close(right, Vec3::new(0.1, 0.1, 1.0), 1e-3, "a tenth covered");
    }
}

/// As [`halves`], in front of `background`.
fn halves_over(dir: &Path, background: [f32; 3]) -> [(Vec3, Vec3); 2] {
    let scene = scene_file(dir, "quad.gltf", background);
    [Renderer::Raster, Renderer::Raytrace].map(|r| {
        let film = render(&scene, r, 16, 12);
        (*film.color.get(4, 6), *film.color.get(11, 6))
    })
}

#[test]
fn mtl_dissolve_and_map_d_blend_in_both_renderers() {
    let background = [0.0, 0.0, 1.0];
    let dir = tmp_dir("map-d");
    // map_d: a grey image (no alpha), white left, black right; `d 0.5` halves it.
    let texels: Vec<u8> = (0..8).flat_map(|i| [if i < 4 { 255 } else { 0 }; 3]).collect();
    image::RgbImage::from_raw(8, 1, texels).unwrap().save(dir.join("d.png")).unwrap();
    std::fs::write(dir.join("m.mtl"), "newmtl leaf\nKd 1 1 1\nKs 0 0 0\nd 0.5\nmap_d d.png\n").unwrap();
    std::fs::write(
        dir.join("m.obj"),
        "mtllib m.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl leaf\n\
         f 1/1 2/2 3/3 4/4\n",
    )
    .unwrap();
    let scene = scene_file(&dir, "m.obj", background);
    let loaded = lambert::load(&scene).unwrap();
    let m = &loaded.scene.materials[0];
    assert_eq!((m.alpha_mode, m.opacity, m.transparency), (lambert::AlphaMode::Blend, 0.5, 0.0));
    assert!(m.textures.opacity.is_some());
    for renderer in [Renderer::Raster, Renderer::Raytrace] {
        let film = render(&scene, renderer, 16, 12);
        let (left, right) = (*film.color.get(4, 6), *film.color.get(11, 6));
        assert_close(left, Vec3::new(0.5, 0.5, 1.0), 1e-3, &format!("{renderer}: white map × d 0.5"));
        assert_close(right, Vec3::from(background), 1e-3, &format!("{renderer}: black map"));
    }
}

#[test]
fn gltf_tangents_orient_the_normal_map_in_both_renderers() {
    // The quad's uv has u along +x, but its TANGENT says +y (w = 1): a map tilting towards
    // the tangent tilts the normal towards +y, which ∂p/∂u alone would put along +x.
    let dir = tmp_dir("gltf-tangents");
    let n_t = Vec3::new(0.6, 0.0, 0.8);
    let c = ((n_t + Vec3::ONE) * 0.5 * 255.0).round();
    two_texels(&dir, "n.png", [c.x as u8, c.y as u8, c.z as u8], [c.x as u8, c.y as u8, c.z as u8]);
    let material = r#"{"pbrMetallicRoughness":{"metallicFactor":0},"normalTexture":{"index":0}}"#;
    let path = quad_gltf(&dir, material, &["n.png"], "");
    // Four times (0, 1, 0, 1).
    let tangents: Vec<f32> = (0..4).flat_map(|_| [0.0, 1.0, 0.0, 1.0]).collect();
    add_attribute(&dir, &path, "TANGENT", &tangents, "VEC4");
    let loaded = lambert::load(&scene_file(&dir, "quad.gltf", [0.0; 3])).unwrap();
    let mesh = &loaded.scene.meshes[0];
    assert_eq!(mesh.tangents.as_deref().map(|t| t[0]), Some(lambert::Vec4::new(0.0, 1.0, 0.0, 1.0)));
    let prepared = Prepared::new(loaded.scene).unwrap();
    let want = Vec3::new(0.0, 0.6, 0.8);
    for renderer in [Renderer::Raster, Renderer::Raytrace] {
        let mut settings = RenderSettings { renderer, ..common::settings(16, 12) };
        settings.film.aovs = vec![lambert::Aov::NormalWorld];
        let film = lambert::render(&prepared, &settings).unwrap();
        let got = *common::vector(&film, lambert::Aov::NormalWorld).get(8, 6);
        assert!((got - want).length() < 0.01, "{renderer}: {got} instead of {want}");
    }
}

/// Appends the attribute `name` (four vertices of `values`, FLOAT of type `ty`) to the quad
/// written by [`quad_gltf`]: its data to the buffer, a buffer view and an accessor to the
/// JSON (accessor 3).
fn add_attribute(dir: &Path, gltf: &Path, name: &str, values: &[f32], ty: &str) {
    let mut bin = std::fs::read(dir.join("quad.bin")).unwrap();
    let offset = bin.len();
    bin.extend(values.iter().flat_map(|v| v.to_le_bytes()));
    std::fs::write(dir.join("quad.bin"), &bin).unwrap();
    let json = std::fs::read_to_string(gltf).unwrap();
    let json = json
        .replace(r#""TEXCOORD_0":1}"#, &format!(r#""TEXCOORD_0":1,"{name}":3}}"#))
        .replace(&format!(r#""byteLength":{offset}}}"#), &format!(r#""byteLength":{}}}"#, bin.len()))
        .replace(
            r#"{"buffer":0,"byteOffset":80,"byteLength":12}"#,
            &format!(
                r#"{{"buffer":0,"byteOffset":80,"byteLength":12}},{{"buffer":0,"byteOffset":{offset},"byteLength":{}}}"#,
                values.len() * 4
            ),
        )
        .replace(
            r#"{"bufferView":2,"componentType":5123,"count":6,"type":"SCALAR"}"#,
            &format!(
                r#"{{"bufferView":2,"componentType":5123,"count":6,"type":"SCALAR"}},{{"bufferView":3,"componentType":5126,"count":4,"type":"{ty}"}}"#
            ),
        );
    std::fs::write(gltf, json).unwrap();
}

#[test]
fn gltf_textures_read_the_second_texture_coordinate_set_when_they_ask_for_it() {
    // Occlusion 0 (left texel) and 1 (right) at strength 0.5, read through TEXCOORD_1 =
    // TEXCOORD_0 mirrored in u: the halves swap, in both renderers.
    let dir = tmp_dir("gltf-texcoord1");
    two_texels(&dir, "o.png", [0, 255, 255], [255, 0, 0]);
    let material = r#"{"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0},
        "occlusionTexture":{"index":0,"strength":0.5,"texCoord":1}}"#;
    let path = quad_gltf(&dir, material, &["o.png"], "");
    // TEXCOORD_0 is (0, 1), (1, 1), (1, 0), (0, 0) (glTF's v down); set 1 mirrors u.
    add_attribute(&dir, &path, "TEXCOORD_1", &[1.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0], "VEC2");
    let loaded = lambert::load(&scene_file(&dir, "quad.gltf", [0.0; 3])).unwrap();
    assert_eq!(loaded.scene.materials[0].textures.occlusion.map(|s| s.uv_set), Some(1));
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    for (left, right) in halves(&dir) {
        assert_close(left, Vec3::ONE, 1e-4, "left half: the right texel through set 1");
        assert_close(right, Vec3::splat(0.5), 1e-4, "right half");
    }
}
