//! Integration tests of the model loaders (OBJ/MTL, glTF, PLY) and automatic framing, on the
//! third-party assets in `scenes/assets/` (see scenes/assets/README.md), on malformed files in
//! `tests/data/bad/`, and (the sweep) on every model in `../shared/assets` beside the repository, when present.

mod common;

use lambert::Aabb;
use lambert::Camera;
use lambert::{load as load_path, load_model};
use lambert::{Geometry, Light, Scene};
use lambert::{Vec2, Vec3};
use std::path::{Path, PathBuf};

fn asset(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/assets").join(rel)
}

fn bad(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad").join(name)
}

fn tmp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lambert-loaders-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn vertex_count(s: &Scene) -> usize {
    s.objects
        .iter()
        .map(|o| match o.geometry {
            Geometry::Mesh(id) => s.meshes[id as usize].positions.len(),
            Geometry::Shape(_) => 0,
        })
        .sum()
}

fn assert_close(a: Vec3, b: Vec3, tol: f32, what: &str) {
    assert!((a - b).abs().max_element() <= tol, "{what}: {a} vs {b}");
}

/// All eight corners of `b` project inside NDC with w > 0.
fn camera_sees(cam: &Camera, b: Aabb, aspect: f32) -> bool {
    let m = cam.clip_from_world(aspect);
    (0..8).all(|i| {
        let p = Vec3::new(
            if i & 1 == 0 { b.min.x } else { b.max.x },
            if i & 2 == 0 { b.min.y } else { b.max.y },
            if i & 4 == 0 { b.min.z } else { b.max.z },
        );
        let c = m * p.extend(1.0);
        c.w > 0.0 && (c.truncate() / c.w).abs().max_element() <= 1.0
    })
}

// ---------------------------------------------------------------- OBJ

#[test]
fn cornell_boxes_resolve_negative_indices() {
    let s = load_model(&asset("scenes/cornell-box/mcguire/CornellBox-Original.obj")).unwrap();
    assert_eq!(s.triangle_count(), 36);
    let b = s.bounds();
    assert_close(b.min, Vec3::new(-1.02, 0.0, -1.04), 0.006, "McGuire min");
    assert_close(b.max, Vec3::new(1.00, 1.99, 0.99), 0.006, "McGuire max");
    // Every material of the MTL, with its emission.
    let light = s.materials.iter().find(|m| m.name == "light").expect("light material");
    assert_eq!(light.emission, Vec3::new(17.0, 12.0, 4.0));
    let left = s.materials.iter().find(|m| m.name == "leftWall").unwrap();
    assert_eq!(left.diffuse, Vec3::new(0.63, 0.065, 0.05));
    assert_eq!(left.shininess, 10.0);
    assert_eq!(left.ior, 1.5);
    assert!(s.cameras.is_empty() && s.lights.is_empty());

    let s = load_model(&asset("scenes/cornell-box/cornell-units/cornell_box.obj")).unwrap();
    assert_eq!(s.triangle_count(), 36);
    let b = s.bounds();
    assert_close(b.min, Vec3::ZERO, 1e-3, "cornell_box min");
    assert_close(b.max, Vec3::new(556.0, 548.8, 559.2), 1e-2, "cornell_box max");
    let names: Vec<_> = s.materials.iter().map(|m| m.name.as_str()).collect();
    for n in ["white", "red", "green", "blue", "light"] {
        assert!(names.contains(&n), "{names:?}");
    }
    // One object per (object, material) group; each has a material.
    assert!(s.objects.len() >= 6);
    s.validate().unwrap();
}

#[test]
fn teapot_and_spot_counts_and_computed_normals() {
    let s = load_model(&asset("meshes/utah-teapot/teapot.obj")).unwrap();
    assert_eq!(s.triangle_count(), 992);
    assert_eq!(vertex_count(&s), 792);
    assert!(s.meshes[0].normals.as_ref().unwrap().iter().all(|n| (n.length() - 1.0).abs() < 1e-4));
    assert_eq!(s.materials.len(), 1, "a default material");

    let s = load_model(&asset("meshes/spot/spot_triangulated.obj")).unwrap();
    assert_eq!(s.triangle_count(), 5856);
    let m = &s.meshes[0];
    // One vertex per distinct (v, vt) pair: at least the 3,225 uvs and 2,930 positions.
    assert!(m.positions.len() >= 3225, "{}", m.positions.len());
    let uvs = m.uvs.as_ref().expect("uvs");
    // The file's vt range, as written (OBJ uvs are not flipped).
    let b = uvs.iter().fold((Vec2::MAX, Vec2::MIN), |(lo, hi), uv| (lo.min(*uv), hi.max(*uv)));
    assert!(b.0.abs_diff_eq(Vec2::new(-0.0522421, 0.111175), 1e-6), "{b:?}");
    assert!(b.1.abs_diff_eq(Vec2::new(0.989055, 1.00065), 1e-6), "{b:?}");
    let q = load_model(&asset("meshes/spot/spot_quadrangulated.obj")).unwrap();
    assert_eq!(q.triangle_count(), 5856);
    assert_eq!(q.bounds(), s.bounds());
}

#[test]
fn obj_textures_from_mtl_and_clear_texture_errors() {
    let dir = tmp_dir("objtex");
    std::fs::copy(asset("meshes/spot/spot_texture.png"), dir.join("spot.png")).unwrap();
    std::fs::write(
        dir.join("quad.mtl"),
        "newmtl tex\nKd 1 1 1\nKs 0.5 0.5 0.5\nNs 64\nd 0.75\nNi 1.33\nmap_Kd -s 1 1 1 spot.png\nbump -bm 0.5 spot.png\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("quad.obj"),
        "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl tex\nf 1/1 2/2 3/3 4/4\n",
    )
    .unwrap();
    let loaded = load_path(&dir.join("quad.obj")).unwrap();
    let s = &loaded.scene;
    let m = &s.materials[0];
    assert_eq!(m.specular, Vec3::splat(0.5));
    assert_eq!(m.shininess, 64.0);
    // `d 0.75` on a model that is not glass: blended coverage, nothing refracts.
    assert_eq!((m.alpha_mode, m.opacity, m.transparency), (lambert::AlphaMode::Blend, 0.75, 0.0));
    assert!((m.ior - 1.33).abs() < 1e-6);
    let d = m.textures.diffuse.expect("diffuse texture").texture as usize;
    let b = m.textures.bump.expect("bump texture").texture as usize;
    assert_ne!(d, b, "sRGB and linear decodes of one file are separate textures");
    assert_eq!(s.textures[d].texels.width(), 1024);
    // The colour texture is read as sRGB: darker than the linear-data copy, same codes.
    let (td, tb) = (s.textures[d].texels.to_linear(), s.textures[b].texels.to_linear());
    let mean = |t: &[lambert::Vec4]| t.iter().map(|p| p.x).sum::<f32>() / t.len() as f32;
    assert!(mean(&td) < mean(&tb));
    assert_eq!(s.textures[d].texels.data(), s.textures[b].texels.data());
    assert!(s.textures[d].texels.is_srgb() && !s.textures[b].texels.is_srgb());
    assert!(loaded.sources.iter().any(|p| p.ends_with("quad.mtl")));
    assert!(loaded.sources.iter().any(|p| p.ends_with("spot.png")));
    assert_eq!(s.meshes[0].uvs.as_ref().unwrap()[2], Vec2::new(1.0, 1.0));
}

#[test]
fn mtl_texture_options_set_the_slots_and_bad_ones_warn() {
    let dir = tmp_dir("mtl-options");
    std::fs::copy(asset("meshes/spot/spot_texture.png"), dir.join("spot tex.png")).unwrap();
    std::fs::write(
        dir.join("m.mtl"),
        "newmtl a\nmap_Kd -blendu on -s 2 4 1 -o 0.5 0.25 -mm 0 1 -clamp on spot tex.png\n\
         bump -bm 0.3 -imfchan l spot tex.png\nmap_Ks -s abc spot tex.png\nnorm -bm spot tex.png\n",
    )
    .unwrap();
    std::fs::write(dir.join("m.obj"), "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n").unwrap();
    let l = load_path(&dir.join("m.obj")).unwrap();
    let (s, m) = (&l.scene, &l.scene.materials[0]);
    let d = m.textures.diffuse.unwrap();
    assert_eq!(d.transform.transform_point2(Vec2::new(1.0, 1.0)), Vec2::new(2.5, 4.25), "uv' = s ⊙ uv + o");
    assert_eq!(s.textures[d.texture as usize].wrap_u, lambert::WrapMode::Clamp);
    let b = m.textures.bump.unwrap();
    assert_eq!((b.strength, b.transform), (0.3, lambert::math::Affine2::IDENTITY));
    assert_eq!(s.textures[b.texture as usize].wrap_u, lambert::WrapMode::Repeat);
    assert_eq!(m.textures.specular.unwrap().transform, lambert::math::Affine2::IDENTITY);
    assert_eq!(m.textures.normal.unwrap().strength, 1.0);
    let w = l.warnings.join("\n");
    assert!(w.contains("m.mtl:4: texture option '-s' needs a number, found 'abc'"), "{w}");
    assert!(w.contains("m.mtl:5: texture option '-bm' needs a number; the option is ignored"), "{w}");
    assert_eq!(l.warnings.len(), 2, "{w}");
}

// ---------------------------------------------------------------- PLY

#[test]
fn ply_counts_and_skipped_properties() {
    for (file, verts, tris) in [
        ("meshes/stanford-bunny/bun_zipper_res4.ply", 453, 948),
        ("meshes/stanford-bunny/bun_zipper_res2.ply", 8171, 16301),
        ("meshes/stanford-dragon/dragon_vrip_res4.ply", 5205, 11102),
    ] {
        let s = load_model(&asset(file)).unwrap();
        assert_eq!((vertex_count(&s), s.triangle_count()), (verts, tris), "{file}");
        assert!(s.meshes[0].colors.is_none() && s.meshes[0].uvs.is_none());
        assert!(s.meshes[0].normals.is_some(), "computed normals");
    }
}

/// Writes a mesh as a binary PLY with float positions, an extra double property and
/// uint-count, int-index face lists.
fn write_binary_ply(path: &Path, positions: &[Vec3], tris: &[[u32; 3]], big: bool) {
    let fmt = if big { "binary_big_endian" } else { "binary_little_endian" };
    let mut b = format!(
        "ply\nformat {fmt} 1.0\ncomment written by the loaders test\nelement vertex {}\n\
         property float x\nproperty float y\nproperty float z\nproperty double confidence\n\
         element face {}\nproperty list uint int vertex_indices\nelement extra 1\nproperty list uchar uchar junk\n\
         end_header\n",
        positions.len(),
        tris.len()
    )
    .into_bytes();
    let f32b = |v: f32| if big { v.to_be_bytes() } else { v.to_le_bytes() };
    for p in positions {
        for c in p.to_array() {
            b.extend(f32b(c));
        }
        b.extend(if big { 0.5f64.to_be_bytes() } else { 0.5f64.to_le_bytes() });
    }
    for t in tris {
        b.extend(if big { 3u32.to_be_bytes() } else { 3u32.to_le_bytes() });
        for &i in t {
            b.extend(if big { (i as i32).to_be_bytes() } else { (i as i32).to_le_bytes() });
        }
    }
    b.extend([2u8, 7, 9]);
    std::fs::write(path, b).unwrap();
}

#[test]
fn binary_ply_equals_ascii_ply() {
    let ascii = load_model(&asset("meshes/stanford-bunny/bun_zipper_res4.ply")).unwrap();
    let m = &ascii.meshes[0];
    let dir = tmp_dir("ply");
    for big in [false, true] {
        let p = dir.join(if big { "bunny_be.ply" } else { "bunny_le.ply" });
        write_binary_ply(&p, &m.positions, &m.indices, big);
        let bin = load_model(&p).unwrap();
        assert_eq!(bin.meshes[0].positions, m.positions);
        assert_eq!(bin.meshes[0].indices, m.indices);
        assert_eq!(bin.meshes[0].normals, m.normals);
    }
    // .ply.gz is decompressed.
    use std::io::Write;
    let gz = dir.join("bunny.PLY.GZ");
    let mut enc = flate2_writer(&gz);
    enc.write_all(&std::fs::read(asset("meshes/stanford-bunny/bun_zipper_res4.ply")).unwrap()).unwrap();
    enc.finish().unwrap();
    assert_eq!(load_model(&gz).unwrap().meshes[0].positions, m.positions);
}

fn flate2_writer(path: &Path) -> flate2::write::GzEncoder<std::fs::File> {
    flate2::write::GzEncoder::new(std::fs::File::create(path).unwrap(), flate2::Compression::fast())
}

// ---------------------------------------------------------------- glTF

#[test]
fn gltf_box_node_matrix_turns_z_up_into_y_up() {
    for file in ["gltf/box/glTF/Box.gltf", "gltf/box/glTF-Binary/Box.glb"] {
        let s = load_model(&asset(file)).unwrap();
        assert_eq!((vertex_count(&s), s.triangle_count()), (24, 12), "{file}");
        assert_eq!(s.objects.len(), 1);
        let t = s.objects[0].world_from_object;
        assert_close(t.vector(Vec3::Z), Vec3::Y, 1e-6, "object +z is world +y");
        assert_close(t.vector(Vec3::Y), -Vec3::Z, 1e-6, "object +y is world -z");
        let b = s.bounds();
        assert_close(b.min, Vec3::splat(-0.5), 1e-6, file);
        assert_close(b.max, Vec3::splat(0.5), 1e-6, file);
        let m = &s.materials[s.objects[0].material as usize];
        assert_eq!(m.name, "Red");
        assert_close(m.diffuse, Vec3::new(0.8, 0.0, 0.0), 1e-6, "baseColorFactor");
        assert_eq!(m.ambient, m.diffuse);
        assert!(m.specular.x > 0.0 && m.specular.x <= 1.0 && m.shininess >= 1.0);
    }
}

#[test]
fn gltf_vertex_colors() {
    for file in
        ["gltf/box-vertex-colors/glTF/BoxVertexColors.gltf", "gltf/box-vertex-colors/glTF-Binary/BoxVertexColors.glb"]
    {
        let s = load_model(&asset(file)).unwrap();
        assert_eq!(s.triangle_count(), 12);
        let c = s.meshes[0].colors.as_ref().expect("COLOR_0");
        assert_eq!(c.len(), 24);
        let distinct: std::collections::BTreeSet<_> =
            c.iter().map(|c| (c * 100.0).round().to_array().map(|x| x as i32)).collect();
        assert!(distinct.len() > 1, "colours vary: {distinct:?}");
    }
}

#[test]
fn gltf_orientation_test_arrows_point_at_their_targets() {
    let ext = load_model(&asset("gltf/orientation-test/glTF/OrientationTest.gltf")).unwrap();
    let emb = load_model(&asset("gltf/orientation-test/glTF-Embedded/OrientationTest.gltf")).unwrap();
    assert_eq!(ext.triangle_count(), 524);
    assert_eq!(vertex_count(&ext), 1048);
    assert_eq!(ext.meshes, emb.meshes, "data URIs give the same meshes");
    fn world_bounds<'a>(s: &'a Scene, name: &str) -> (&'a lambert::Object, Vec<Vec3>) {
        let o = s.objects.iter().find(|o| o.name == name).unwrap_or_else(|| panic!("no {name}"));
        let Geometry::Mesh(id) = o.geometry else { panic!() };
        let m = &s.meshes[id as usize];
        (o, m.positions.iter().map(|p| o.world_from_object.point(*p)).collect::<Vec<_>>())
    }
    // TRS nodes (…1) and matrix nodes (…2): each arrow's tip (its vertex farthest from the
    // node origin) points at the centre of the target of the same name.
    for arrow in ["X1", "X2", "Y1", "Y2", "Z1", "Z2"] {
        let (o, pts) = world_bounds(&ext, &format!("Arrow{arrow}"));
        let origin = o.world_from_object.point(Vec3::ZERO);
        let tip = *pts.iter().max_by(|a, b| a.distance(origin).total_cmp(&b.distance(origin))).unwrap();
        let (_, target) = world_bounds(&ext, &format!("Target{arrow}"));
        let centre = Aabb::from_points(&target).center();
        let cos = (tip - origin).normalize().dot((centre - origin).normalize());
        assert!(cos > 0.99, "Arrow{arrow}: cos {cos}");
    }
}

#[test]
fn gltf_cameras_and_lights() {
    let s = load_model(&asset("gltf/cameras/glTF/Cameras.gltf")).unwrap();
    assert_eq!(s.cameras.len(), 2);
    use lambert::Projection;
    match s.cameras[0].projection {
        Projection::Perspective { vfov_deg, near, far } => {
            assert!((vfov_deg - 0.7f32.to_degrees()).abs() < 1e-4);
            assert_eq!((near, far), (0.01, 100.0));
        }
        p => panic!("{p:?}"),
    }
    assert_eq!(s.cameras[1].projection, Projection::Orthographic { half_height: 1.0, near: 0.01, far: 100.0 });
    assert_close(s.cameras[0].eye(), Vec3::new(0.5, 0.5, 3.0), 1e-6, "camera position");
    assert_close(s.cameras[0].forward(), -Vec3::Z, 1e-6, "camera looks down -z");

    let s = load_model(&asset("gltf/lights-punctual/Spot/LightsSpot.gltf")).unwrap();
    assert_eq!(s.lights.len(), 3);
    for l in &s.lights {
        let Light::Spot { inner_angle, outer_angle, intensity, .. } = l else { panic!("{l:?}") };
        assert!((inner_angle - 0.314_159_27).abs() < 1e-6 && (outer_angle - std::f32::consts::FRAC_PI_6).abs() < 1e-6);
        assert_eq!(*intensity, 450.0);
    }
    let Light::Spot { position, direction, color, range, .. } = &s.lights[0] else { unreachable!() };
    assert_close(*position, Vec3::new(2.0, 5.0, 0.0), 1e-6, "SpotRed position");
    assert_close(*direction, -Vec3::Y, 1e-5, "SpotRed points down its node's -z = world -y");
    assert_close(*color, Vec3::new(0.8, 0.0, 0.0), 1e-6, "colour");
    assert!(range.is_infinite());
    assert!(matches!(s.lights[2], Light::Spot { range, .. } if range == 40.0));

    let s = load_model(&asset("gltf/lights-punctual/Point/LightsPoint.gltf")).unwrap();
    let kinds: Vec<_> = s.lights.iter().map(Light::kind).collect();
    assert_eq!(kinds, ["point"; 3]);
    assert!(s.lights.iter().all(|l| matches!(l, Light::Point { range, .. } if *range == 10.0)));
    assert!(s.materials[0].double_sided);
    // load_path keeps the file's lights and adds the automatic camera.
    let l = load_path(&asset("gltf/lights-punctual/Point/LightsPoint.gltf")).unwrap();
    assert_eq!((l.scene.lights.len(), l.scene.cameras.len()), (3, 1));
}

#[test]
fn gltf_uvs_are_flipped_to_bottom_left_origin() {
    let s = load_model(&asset("gltf/texture-coordinate-test/glTF/TextureCoordinateTest.gltf")).unwrap();
    assert_eq!(s.objects.len(), 5);
    assert_eq!(s.triangle_count(), 10);
    let mut checked = 0;
    for o in &s.objects {
        let m = &s.materials[o.material as usize];
        if m.textures.diffuse.is_none() {
            continue;
        }
        // Each textured quad sits in one quadrant and shows that quadrant of the image. The
        // model faces −z (seen from there, +x is on the left), so x > 0 ↔ u < 0.5; with
        // (0,0) at the bottom-left, y < 0 ↔ v < 0.5 (without the flip this fails).
        let Geometry::Mesh(id) = o.geometry else { panic!() };
        let mesh = &s.meshes[id as usize];
        for (p, uv) in mesh.positions.iter().zip(mesh.uvs.as_ref().unwrap()) {
            let p = o.world_from_object.point(*p);
            assert_eq!(p.x > 0.0, uv.x < 0.5, "{}: {p} {uv}", o.name);
            assert_eq!(p.y < 0.0, uv.y < 0.5, "{}: {p} {uv}", o.name);
        }
        checked += 1;
    }
    assert_eq!(checked, 4);
    let t = &s.textures[0];
    assert!(t.texels.width() > 0);
}

#[test]
fn gltf_suzanne_textures_and_materials() {
    let s = load_model(&asset("gltf/suzanne/glTF/Suzanne.gltf")).unwrap();
    assert_eq!((vertex_count(&s), s.triangle_count()), (11808, 3936));
    let m = &s.materials[0];
    let d = m.textures.diffuse.expect("baseColorTexture").texture as usize;
    assert_eq!(s.textures[d].texels.width(), 1024);
    // Both images are decoded; the metallicRoughness one (linear) is the material's
    // metallic-roughness slot, converted per texel with the factors (metallic 1, roughness 1).
    assert_eq!(s.textures.len(), 2);
    let mr = m.textures.metallic_roughness.expect("metallicRoughnessTexture").texture as usize;
    assert!(mr != d && !s.textures[mr].texels.is_srgb());
    let f = m.metallic_roughness.expect("the glTF factors");
    assert_eq!((f.base_color, f.metallic, f.roughness), (Vec3::ONE, 1.0, 1.0));
    // The material's own terms (flat and Gouraud shading) use the texture's mean.
    assert!(m.diffuse.max_element() > 0.0, "not fully metallic on average");
}

// ---------------------------------------------------------------- auto

#[test]
fn load_path_frames_bare_models() {
    for file in ["meshes/stanford-bunny/bun_zipper_res4.ply", "scenes/cornell-box/cornell-units/cornell_box.obj"] {
        let l = load_path(&asset(file)).unwrap();
        assert_eq!(l.scene.cameras.len(), 1);
        assert_eq!(l.scene.lights.len(), 3);
        assert_eq!(l.settings, lambert::RenderSettings::default());
        assert!(camera_sees(&l.scene.cameras[0], l.scene.bounds(), lambert::DEFAULT_ASPECT), "{file}");
    }
}

// ---------------------------------------------------------------- bad input

#[test]
fn bad_files_give_clear_errors() {
    let cases: &[(&str, &[&str])] = &[
        ("malformed_face.obj", &["malformed_face.obj:4", "'x'"]),
        ("short_vertex.obj", &["short_vertex.obj:3", "'v' needs"]),
        ("truncated.obj", &["truncated.obj:7", "at least 3"]),
        ("nan_vertex.obj", &["nan_vertex.obj:2", "non-finite"]),
        ("index_out_of_range.obj", &["index_out_of_range.obj:5", "out of range"]),
        ("missing_mtl.obj", &["missing_mtl.obj:1", "does_not_exist.mtl"]),
        ("missing_texture.obj", &["missing_texture.mtl:4", "no_such_image.png", "not found"]),
        ("empty.obj", &["empty.obj", "empty"]),
        ("empty.ply", &["empty.ply", "empty"]),
        ("empty.gltf", &["empty.gltf", "empty"]),
        ("truncated.ply", &["truncated.ply", "line 15", "face"]),
        ("truncated_binary.ply", &["truncated_binary.ply", "face", "row 0"]),
        ("lying_counts.ply", &["lying_counts.ply", "vertex", "line 13"]),
        ("inf_vertex.ply", &["inf_vertex.ply", "line 11", "non-finite"]),
        ("index_out_of_range.ply", &["index_out_of_range.ply", "line 13", "out of range"]),
        ("bad_header.ply", &["bad_header.ply:5", "flaot"]),
        ("invalid_json.gltf", &["invalid_json.gltf:4", "JSON"]),
        ("missing_buffer.gltf", &["missing_buffer.gltf", "buffers[0]", "no_such_buffer.bin"]),
        ("does_not_exist.obj", &["does_not_exist.obj"]),
        ("model.stl", &["model.stl", "unsupported"]),
    ];
    for (file, needles) in cases {
        let e = load_path(&bad(file)).unwrap_err().to_string();
        for n in *needles {
            assert!(e.contains(n), "{file}: '{e}' lacks '{n}'");
        }
    }
}

// ---------------------------------------------------------------- sweep

/// Every model of `../shared/assets` (beside the repository) loads and is framed. Compiled as
/// ignored when that folder is absent (see `build.rs`).
#[test]
#[cfg_attr(not(shared_assets), ignore = "needs ../shared/assets beside the repository (absent)")]
fn sweep_every_shared_asset() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/assets");
    assert!(root.is_dir(), "{} is absent: rebuild the tests to ignore this one", root.display());
    let mut files = Vec::new();
    common::model_files(&root, &mut files);
    assert!(files.len() >= 20, "{files:?}");
    for f in files {
        let t = std::time::Instant::now();
        let l = load_path(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let s = &l.scene;
        assert!(s.triangle_count() > 0, "{}", f.display());
        assert!(!s.lights.is_empty() && !s.cameras.is_empty());
        s.validate().unwrap();
        // The automatic camera sees the whole model; a file's own camera need not, so check
        // the framing it would get.
        let b = s.bounds();
        let cam = if s.cameras[0].name == "auto" { s.cameras[0].clone() } else { lambert::frame_bounds(b, 4.0 / 3.0) };
        assert!(camera_sees(&cam, b, lambert::DEFAULT_ASPECT), "{}", f.display());
        println!("{}: {} triangles, {:.0} ms", f.display(), s.triangle_count(), t.elapsed().as_secs_f64() * 1e3);
    }
}

/// Times a big OBJ (`LAMBERT_BIG_OBJ`, default `~/.cache/lambert-peers/inputs/sphere_1m.obj`,
/// else a generated 1.3M-triangle file). Run with
/// `cargo test -p lambert --test loaders -- --ignored --nocapture big_obj`.
#[test]
#[ignore = "timing; run explicitly"]
fn big_obj_timing() {
    let given = std::env::var_os("LAMBERT_BIG_OBJ").map(PathBuf::from).or_else(|| {
        std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache/lambert-peers/inputs/sphere_1m.obj"))
    });
    let path = match given.filter(|p| p.is_file()) {
        Some(p) => p,
        None => {
            // A 1024 × 640 grid: 1,310,720 triangles with normals, in the peers' "f a//a" style.
            let p = tmp_dir("big").join("grid.obj");
            let (nx, ny) = (1024, 640);
            let mut s = String::new();
            for j in 0..=ny {
                for i in 0..=nx {
                    s += &format!(
                        "v {} {} {}\n",
                        i as f32 / nx as f32,
                        j as f32 / ny as f32,
                        ((i * j) % 7) as f32 * 1e-3
                    );
                    s += "vn 0 0 1\n";
                }
            }
            for j in 0..ny {
                for i in 0..nx {
                    let a = j * (nx + 1) + i + 1;
                    let (b, c, d) = (a + 1, a + nx + 2, a + nx + 1);
                    s += &format!("f {a}//{a} {b}//{b} {c}//{c}\nf {a}//{a} {c}//{c} {d}//{d}\n");
                }
            }
            std::fs::write(&p, s).unwrap();
            p
        }
    };
    let t = std::time::Instant::now();
    let s = load_model(&path).unwrap();
    println!("{}: {} triangles in {:.3} s", path.display(), s.triangle_count(), t.elapsed().as_secs_f64());
}

#[test]
fn models_too_large_to_frame_are_refused_with_their_extent() {
    let dir = tmp_dir("huge");
    for (name, big) in [("huge.obj", "1e30"), ("huger.obj", "3e38")] {
        let p = dir.join(name);
        std::fs::write(&p, format!("v {big} 0 0\nv 0 {big} 0\nv 0 0 {big}\nf 1 2 3\n")).unwrap();
        let e = load_path(&p).unwrap_err().to_string();
        assert!(e.contains(name) && e.contains("too large to frame"), "{e}");
        // As a model file placed by a scene it still loads (its normals are finite).
        let m = load_model(&p).unwrap();
        assert!(m.meshes[0].normals.as_ref().unwrap()[0].is_finite());
    }
}

#[test]
fn out_of_range_mtl_and_gltf_light_values_are_clamped_with_warnings() {
    let dir = tmp_dir("clamped");
    std::fs::write(dir.join("m.mtl"), "newmtl bad\nKd 0.5 -0.2 0.5\nNs -10\nNi 0\nd 1.5\n").unwrap();
    std::fs::write(dir.join("m.obj"), "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl bad\nf 1 2 3\n").unwrap();
    let l = load_path(&dir.join("m.obj")).unwrap();
    let m = &l.scene.materials[0];
    assert_eq!((m.shininess, m.diffuse, m.ior, m.transparency), (0.0, Vec3::new(0.5, 0.0, 0.5), 1.5, 0.0));
    let w = l.warnings.join("\n");
    for needle in ["m.mtl:2: 'Kd'", "m.mtl:3: Ns -10", "m.mtl:4: Ni 0", "m.mtl:5: 'd' 1.5"] {
        assert!(w.contains(needle), "'{needle}' not in:\n{w}");
    }
    let gltf = r#"{"asset":{"version":"2.0"},"extensionsUsed":["KHR_lights_punctual"],
        "extensions":{"KHR_lights_punctual":{"lights":[
            {"type":"point","intensity":-5},
            {"type":"spot","spot":{"innerConeAngle":0.9,"outerConeAngle":0.5}}]}},
        "nodes":[{"extensions":{"KHR_lights_punctual":{"light":0}}},{"extensions":{"KHR_lights_punctual":{"light":1}}}],
        "scenes":[{"nodes":[0,1]}],"scene":0}"#;
    std::fs::write(dir.join("l.gltf"), gltf).unwrap();
    let f = lambert::load_model_file(&dir.join("l.gltf")).unwrap();
    assert!(matches!(f.scene.lights[0], Light::Point { intensity, .. } if intensity == 0.0));
    assert!(
        matches!(f.scene.lights[1], Light::Spot { inner_angle, outer_angle, .. } if inner_angle == 0.5 && outer_angle == 0.5)
    );
    let w = f.warnings.join("\n");
    assert!(w.contains("light 0: intensity -5") && w.contains("light 1: cone angles"), "{w}");
}

#[test]
fn gltf_images_of_one_file_are_decoded_once_and_bad_images_are_named() {
    let dir = tmp_dir("gltf-images");
    let png = lambert::Image::from_vec(2, 2, vec![[255u8, 0, 0]; 4]).unwrap();
    lambert::image::io::write_png_rgb8(&dir.join("tex.png"), &png).unwrap();
    std::fs::write(dir.join("broken.png"), b"\x89PNG\r\n\x1a\nnot really").unwrap();
    let doc = |second: &str| {
        format!(
            r#"{{"asset":{{"version":"2.0"}},
            "images":[{{"uri":"tex.png"}},{{"uri":"{second}"}}],
            "textures":[{{"source":0}},{{"source":1}},{{"source":1}}],
            "materials":[{{"pbrMetallicRoughness":{{"baseColorTexture":{{"index":0}}}},"emissiveTexture":{{"index":1}}}},
                         {{"pbrMetallicRoughness":{{"baseColorTexture":{{"index":2}}}}}}]}}"#
        )
    };
    std::fs::write(dir.join("shared.gltf"), doc("tex.png")).unwrap();
    let s = load_model(&dir.join("shared.gltf")).unwrap();
    assert_eq!(s.textures.len(), 1, "three textures of one image file in one colour space: one decode");
    std::fs::write(dir.join("broken.gltf"), doc("broken.png")).unwrap();
    let e = load_model(&dir.join("broken.gltf")).unwrap_err().to_string();
    assert!(e.contains("broken.gltf") && e.contains("images[1]"), "{e}");
}

#[test]
fn gltf_nodes_skipped_for_their_matrix_are_reported_unless_scaled_to_zero() {
    let dir = tmp_dir("gltf-matrices");
    let node = |m: &str| format!(r#"{{"matrix":{m}}}"#);
    let zero = node("[0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,1]");
    let huge = node("[1e30,0,0,0, 0,1e30,0,0, 0,0,1e30,0, 0,0,0,1]");
    let infinite = node("[1e39,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]");
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"nodes":[{zero},{huge},{infinite}],"scenes":[{{"nodes":[0,1,2]}}],"scene":0}}"#
    );
    std::fs::write(dir.join("m.gltf"), json).unwrap();
    let f = lambert::load_model_file(&dir.join("m.gltf")).unwrap();
    let w = f.warnings.join("\n");
    assert!(!w.contains("nodes[0]"), "scale 0 hides a node quietly: {w}");
    assert!(w.contains("nodes[1]") && w.contains("nodes[2]"), "{w}");
}

/// Lambert's own glTF sample (scripts/make_lantern_gltf.py): base colour, normal and
/// emissive textures, all three read, and the emissive bricks glow in both renderers.
#[test]
fn gltf_lantern_has_base_colour_normal_and_emissive_maps_and_glows() {
    let path = asset("gltf/lantern/lantern.gltf");
    let scene = load_model(&path).unwrap();
    let m = &scene.materials[0];
    let t = &m.textures;
    assert!(t.diffuse.is_some() && t.normal.is_some() && t.emission.is_some(), "{t:?}");
    assert_eq!(scene.textures.len(), 3);
    // Lit only by a dim ambient light: the emissive bricks are far brighter than the rest.
    let mut lit = scene.clone();
    lit.lights = vec![Light::Ambient { color: Vec3::ONE, intensity: 0.05 }];
    lit.cameras = vec![Camera::look_at(
        Vec3::new(1.2, 0.9, 1.6),
        Vec3::ZERO,
        Vec3::Y,
        lambert::Projection::Perspective { vfov_deg: 45.0, near: 0.1, far: 10.0 },
    )
    .unwrap()];
    let prepared = lambert::Prepared::new(lit).unwrap();
    for renderer in [lambert::Renderer::Raster, lambert::Renderer::Raytrace] {
        let mut s = lambert::RenderSettings { renderer, ..Default::default() };
        (s.film.width, s.film.height) = (96, 72);
        let film = lambert::render(&prepared, &s).unwrap();
        let lum: Vec<f32> = film.color.pixels().iter().map(|c| c.x + c.y + c.z).collect();
        let glowing = lum.iter().filter(|&&l| l > 0.8).count();
        let dim = lum.iter().filter(|&&l| l > 0.0 && l < 0.2).count();
        assert!(glowing > 50 && dim > 500, "{renderer:?}: {glowing} glowing, {dim} dim pixels");
    }
}
