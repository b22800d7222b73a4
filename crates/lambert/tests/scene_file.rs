//! The TOML scene file format: every field, the hierarchy, the feature scenes, and errors
//! that name the file, the line and the field.

use lambert::Projection;
use lambert::ShadingMode;
use lambert::Shape;
use lambert::{load, load_scene_str as parse, Loaded};
use lambert::{Geometry, Light};
use lambert::{Mat4, Vec3};
use std::path::{Path, PathBuf};

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/scenes")
}

/// The scene file name inline tests pretend to be (so relative references resolve to
/// tests/data/scenes/).
fn inline_path() -> PathBuf {
    data_dir().join("inline.toml")
}

fn ok(text: &str) -> Loaded {
    parse(text, &inline_path()).unwrap_or_else(|e| panic!("{e}\n--- scene:\n{text}"))
}

/// The error message, checked to name the file and the given 1-based line.
fn err_at(text: &str, line: usize) -> String {
    let e = match parse(text, &inline_path()) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e.to_string(),
    };
    assert!(e.contains(&format!("inline.toml:{line}")), "error does not name inline.toml:{line}: {e}");
    e
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

const CAMERA: &str = "[[camera]]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n";

#[test]
fn a_minimal_scene_loads_with_defaults() {
    let l = ok(&format!("{CAMERA}[[object]]\nshape = \"sphere\"\n"));
    assert_eq!(l.scene.cameras.len(), 1);
    assert_eq!(l.scene.cameras[0].name, "camera0");
    assert_eq!(l.scene.cameras[0].projection, Projection::Perspective { vfov_deg: 45.0, near: 0.1, far: 1000.0 });
    assert!(close(l.scene.cameras[0].eye(), Vec3::new(0.0, 0.0, 5.0)));
    assert!(close(l.scene.cameras[0].forward(), -Vec3::Z));
    assert_eq!(l.scene.objects.len(), 1);
    assert_eq!(l.scene.objects[0].geometry, Geometry::Shape(Shape::Sphere { center: Vec3::ZERO, radius: 1.0 }));
    // The built-in default material.
    assert_eq!(l.scene.materials.len(), 1);
    assert_eq!(l.scene.materials[0].diffuse, Vec3::splat(0.8));
    assert_eq!(l.scene.background, Vec3::ZERO);
    assert_eq!(l.settings, lambert::RenderSettings::default());
    assert_eq!(l.sources, vec![inline_path()]);
}

#[test]
fn render_table_sets_the_settings() {
    let l = ok("background = [0.1, 0.2, 0.3]\n[render]\nwidth = 64\nshading = \"flat\"\naovs = [\"depth\"]\n");
    assert_eq!(l.scene.background, Vec3::new(0.1, 0.2, 0.3));
    assert_eq!(l.settings.get("width").unwrap(), lambert::Value::Int(64));
    let s = &l.settings;
    assert_eq!((s.film.width, s.shading.mode), (64, ShadingMode::Flat));
    assert_eq!(s.film.aovs, vec![lambert::Aov::Depth]);
    // Dotted keys work too.
    let l = ok("render.spp = 4\n");
    assert_eq!(l.settings.sampling.spp, 4);
    let e = err_at("render.spp = 0\n", 1);
    assert!(e.contains("spp"), "{e}");
}

#[test]
fn render_table_typos_name_the_line() {
    let e = err_at("background = 0\n\n[render]\nwidth = 64\nwidht = 64\n", 5);
    assert!(e.contains("widht"), "{e}");
    let e = err_at("[render]\nspp = \"many\"\n", 2);
    assert!(e.contains("spp"), "{e}");
}

#[test]
fn every_camera_kind() {
    let l = ok(r#"
[[camera]]
name = "persp"
eye = [1, 2, 3]
look_at = [0, 0, 0]
up = [0, 0, 1]
fov_deg = 60
near = 0.5
far = 50

[[camera]]
name = "frustum"
eye = [0, 0, 5]
look_at = [0, 0, 0]
projection = "frustum"
left = -0.05
right = 0.15
bottom = -0.05
top = 0.05

[[camera]]
name = "ortho"
eye = [0, 0, 5]
look_at = [0, 0, 0]
projection = "orthographic"
half_height = 2.5
near = -1

[[camera]]
name = "k"
intrinsics = { fx = 100, fy = 100, cx = 63.5, cy = 47.5, width = 128, height = 96 }
pose = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -5], [0, 0, 0, 1]]
pose_convention = "opencv"

[[camera]]
name = "gl-pose"
pose = [[1, 0, 0, 0], [0, 1, 0, 1], [0, 0, 1, 5], [0, 0, 0, 1]]
pose_convention = "opengl"
projection = "perspective"
"#);
    let c = &l.scene.cameras;
    assert_eq!(c.iter().map(|c| c.name.as_str()).collect::<Vec<_>>(), ["persp", "frustum", "ortho", "k", "gl-pose"]);
    assert_eq!(c[0].projection, Projection::Perspective { vfov_deg: 60.0, near: 0.5, far: 50.0 });
    assert!(close(c[0].eye(), Vec3::new(1.0, 2.0, 3.0)));
    // up = +z: the camera's up vector is in the plane of +z and the view direction.
    let cam_up = c[0].world_from_camera.vector(Vec3::Y);
    assert!(cam_up.z > 0.0 && cam_up.dot(c[0].forward()).abs() < 1e-5);
    assert_eq!(
        c[1].projection,
        Projection::Frustum { left: -0.05, right: 0.15, bottom: -0.05, top: 0.05, near: 0.1, far: 1000.0 }
    );
    assert_eq!(c[2].projection, Projection::Orthographic { half_height: 2.5, near: -1.0, far: 1000.0 });
    // OpenCV pose: camera at (0, 0, -5) looking down +z (OpenCV's forward).
    assert!(close(c[3].eye(), Vec3::new(0.0, 0.0, -5.0)));
    assert!(close(c[3].forward(), Vec3::Z));
    let Projection::Frustum { left, right, near, .. } = c[3].projection else { panic!("{:?}", c[3].projection) };
    assert!((left + 64.0 * near / 100.0).abs() < 1e-6 && (right - 64.0 * near / 100.0).abs() < 1e-6);
    // OpenGL pose: looks down −z from (0, 1, 5).
    assert!(close(c[4].eye(), Vec3::new(0.0, 1.0, 5.0)));
    assert!(close(c[4].forward(), -Vec3::Z));
}

#[test]
fn every_material_field_and_textures() {
    let l = ok(r#"
[[material]]
name = "all"
ambient = [0.1, 0.2, 0.3]
diffuse = [0.4, 0.5, 0.6]
specular = 0.5
shininess = 64
emission = [2, 0, 0]
reflectivity = 0.25
transparency = 0.5
ior = 1.33
glossiness = 0.1
shading = "gouraud"
double_sided = false
diffuse_texture = "checker2.png"
normal_texture = "checker2.png"
texture_wrap = "clamp"

[[material]]
name = "plain"
diffuse = [0.2, 0.4, 0.6]
specular_texture = "checker2.png"

[[object]]
shape = "box"
material = "all"
"#);
    let m = &l.scene.materials[0];
    assert_eq!(m.name, "all");
    assert_eq!(m.ambient, Vec3::new(0.1, 0.2, 0.3));
    assert_eq!(m.diffuse, Vec3::new(0.4, 0.5, 0.6));
    assert_eq!(m.specular, Vec3::splat(0.5));
    assert_eq!((m.shininess, m.reflectivity, m.transparency, m.ior, m.glossiness), (64.0, 0.25, 0.5, 1.33, 0.1));
    assert_eq!(m.emission, Vec3::new(2.0, 0.0, 0.0));
    assert_eq!(m.shading, Some(ShadingMode::Gouraud));
    assert!(!m.double_sided);
    // Ambient defaults to diffuse; unset fields take the model's defaults.
    let p = &l.scene.materials[1];
    assert_eq!(p.ambient, p.diffuse);
    assert_eq!((p.shininess, p.ior, p.shading, p.double_sided), (32.0, 1.5, None, true));
    // Textures: one file, decoded twice (sRGB colour and linear data), shared by slots.
    let (d, n, s) = (m.textures.diffuse.unwrap(), m.textures.normal.unwrap(), p.textures.specular.unwrap());
    assert_ne!(d.texture, n.texture);
    // The second material's specular texture repeats (its default) while the first one's
    // textures clamp: two textures of one decode (before issue 10 they shared one texture,
    // and the repeat was lost).
    assert_ne!(d.texture, s.texture);
    assert_eq!(l.scene.textures.len(), 3);
    let (td, ts) = (&l.scene.textures[d.texture as usize], &l.scene.textures[s.texture as usize]);
    assert!(std::sync::Arc::ptr_eq(&td.texels, &ts.texels), "one decode");
    assert_eq!((td.wrap_u, ts.wrap_u), (lambert::WrapMode::Clamp, lambert::WrapMode::Repeat));
    let srgb = &l.scene.textures[d.texture as usize];
    let lin = &l.scene.textures[n.texture as usize];
    assert_eq!(srgb.wrap_u, lambert::WrapMode::Clamp);
    // Texel (0, 0) is sRGB code 188: linear ≈ 0.503 as colour, 188/255 as data.
    let c = srgb.texels.fetch(0, 0);
    assert!((c.x - 0.503).abs() < 0.005, "{c}");
    assert!((lin.texels.fetch(0, 0).x - 188.0 / 255.0).abs() < 1e-3);
    assert!(l.sources.contains(&data_dir().join("checker2.png")));
    // The object uses the named material, and no built-in default was added.
    assert_eq!(l.scene.objects[0].material, 0);
    assert_eq!(l.scene.materials.len(), 2);
}

#[test]
fn a_material_named_default_is_used_by_objects_without_one() {
    let l = ok("[[material]]\nname = \"red\"\ndiffuse = [1, 0, 0]\n[[material]]\nname = \"default\"\n\
                diffuse = [0, 1, 0]\n[[object]]\nshape = \"sphere\"\n");
    assert_eq!(l.scene.materials.len(), 2);
    assert_eq!(l.scene.objects[0].material, 1);
}

#[test]
fn every_light_type() {
    let l = ok(r#"
[[light]]
type = "ambient"
color = [0.1, 0.1, 0.2]

[[light]]
type = "directional"
direction = [0, -2, 0]
intensity = 2

[[light]]
type = "point"
position = [1, 2, 3]
attenuation = [1, 0.1, 0.01]
range = 10

[[light]]
type = "spot"
position = [0, 5, 0]
direction = [0, -1, 0]
color = [1, 0.5, 0.25]
inner_angle_deg = 10
outer_angle_deg = 20
"#);
    let [a, d, p, s] = l.scene.lights.as_slice() else { panic!("{:?}", l.scene.lights) };
    assert_eq!(*a, Light::Ambient { color: Vec3::new(0.1, 0.1, 0.2), intensity: 1.0 });
    assert_eq!(*d, Light::Directional { direction: -Vec3::Y, color: Vec3::ONE, intensity: 2.0 });
    let Light::Point { position, attenuation, range, .. } = p else { panic!() };
    assert_eq!(
        (*position, attenuation.linear, attenuation.quadratic, *range),
        (Vec3::new(1.0, 2.0, 3.0), 0.1, 0.01, 10.0)
    );
    let Light::Spot { inner_angle, outer_angle, color, range, attenuation, .. } = s else { panic!() };
    assert!((inner_angle - 10f32.to_radians()).abs() < 1e-6 && (outer_angle - 20f32.to_radians()).abs() < 1e-6);
    assert_eq!((*color, *range, *attenuation), (Vec3::new(1.0, 0.5, 0.25), f32::INFINITY, lambert::Attenuation::NONE));
}

#[test]
fn every_shape_with_its_parameters() {
    let l = ok(r#"
[[object]]
shape = "sphere"
center = [1, 2, 3]
radius = 0.5
[[object]]
shape = "plane"
point = [0, -1, 0]
normal = [0, 2, 0]
size = 8
[[object]]
shape = "box"
min = [0, 0, 0]
max = [1, 2, 3]
[[object]]
shape = "disk"
center = [0, 1, 0]
normal = [0, 0, 1]
radius = 2
[[object]]
shape = "quad"
corner = [0, 0, 0]
edge_u = [2, 0, 0]
edge_v = [0, 0, -1]
"#);
    let shapes: Vec<_> = l.scene.objects.iter().map(|o| o.geometry.clone()).collect();
    assert_eq!(
        shapes,
        [
            Shape::Sphere { center: Vec3::new(1.0, 2.0, 3.0), radius: 0.5 },
            Shape::Plane { point: -Vec3::Y, normal: Vec3::Y, size: 8.0 },
            Shape::Cuboid { min: Vec3::ZERO, max: Vec3::new(1.0, 2.0, 3.0) },
            Shape::Disk { center: Vec3::Y, normal: Vec3::Z, radius: 2.0 },
            Shape::Quad { corner: Vec3::ZERO, edge_u: Vec3::new(2.0, 0.0, 0.0), edge_v: -Vec3::Z },
        ]
        .map(Geometry::Shape)
    );
    assert_eq!(l.scene.objects[0].name, "object[0]");
}

#[test]
fn transforms_compose_t_r_s() {
    let l = ok(r#"
[[object]]
name = "trs"
shape = "sphere"
translate = [1, 2, 3]
rotate = [90, 0, 0, 1]
scale = [2, 3, 4]
[[object]]
name = "euler"
shape = "sphere"
rotate_euler_deg = [90, 0, 90]
[[object]]
name = "matrix"
shape = "sphere"
matrix = [[1, 0, 0, 5], [0, 2, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
[[object]]
name = "uniform"
shape = "sphere"
scale = 3
"#);
    let o = &l.scene.objects;
    // S then R (90° about z: +x → +y) then T.
    assert!(close(o[0].world_from_object.point(Vec3::X), Vec3::new(1.0, 4.0, 3.0)));
    assert!(close(o[0].world_from_object.point(Vec3::Y), Vec3::new(-2.0, 2.0, 3.0)));
    // x first (+y → +z), then z (+z stays).
    assert!(close(o[1].world_from_object.vector(Vec3::Y), Vec3::Z));
    // Row-major: the translation is the last column.
    assert!(close(o[2].world_from_object.point(Vec3::Y), Vec3::new(5.0, 2.0, 0.0)));
    assert!(o[3].world_from_object.matrix().abs_diff_eq(Mat4::from_scale(Vec3::splat(3.0)), 1e-6));
}

#[test]
fn child_world_transform_is_parent_times_child() {
    let l = ok(r#"
[[material]]
name = "red"
diffuse = [1, 0, 0]
[[material]]
name = "blue"
diffuse = [0, 0, 1]

[[object]]
name = "arm"
translate = [1, 0, 0]
rotate = [90, 0, 1, 0]
material = "red"

[[object.children]]
name = "hand"
translate = [0, 0, 2]
shape = "sphere"

[[object.children]]
name = "group"
translate = [0, 1, 0]
scale = 2
children = [
  { name = "finger", shape = "sphere", translate = [1, 0, 0], material = "blue" },
]
"#);
    let find = |n: &str| l.scene.objects.iter().find(|o| o.name == n).unwrap_or_else(|| panic!("no {n}"));
    let hand = find("arm/hand");
    // Parent T·R: rotate (0,0,2) 90° about y → (2,0,0), then translate by (1,0,0).
    assert!(close(hand.world_from_object.point(Vec3::ZERO), Vec3::new(3.0, 0.0, 0.0)));
    let expected = Mat4::from_translation(Vec3::X)
        * Mat4::from_rotation_y(90f32.to_radians())
        * Mat4::from_translation(Vec3::new(0.0, 0.0, 2.0));
    assert!(hand.world_from_object.matrix().abs_diff_eq(expected, 1e-5));
    // Three levels: arm · group · finger.
    let finger = find("arm/group/finger");
    let expected = Mat4::from_translation(Vec3::X)
        * Mat4::from_rotation_y(90f32.to_radians())
        * Mat4::from_translation(Vec3::Y)
        * Mat4::from_scale(Vec3::splat(2.0))
        * Mat4::from_translation(Vec3::X);
    assert!(finger.world_from_object.matrix().abs_diff_eq(expected, 1e-5));
    assert!(close(finger.world_from_object.point(Vec3::ZERO), Vec3::new(1.0, 1.0, -2.0)));
    // Materials: inherited from the nearest ancestor, unless the node names one.
    assert_eq!((hand.material, finger.material), (0, 1));
    assert_eq!(l.scene.objects.len(), 2);
}

#[test]
fn every_feature_scene_parses_and_validates() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut found: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| {
            let l = load(&p).unwrap_or_else(|e| panic!("{e}"));
            l.scene.validate().unwrap();
            let s = &l.settings;
            s.validate().unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            assert!(s.camera < l.scene.cameras.len(), "{}: no camera {}", p.display(), s.camera);
            assert!(!l.scene.objects.is_empty(), "{} is empty", p.display());
            p.file_stem().unwrap().to_string_lossy().into_owned()
        })
        .collect();
    found.sort();
    for name in [
        "shading_flat",
        "shading_gouraud",
        "shading_phong",
        "light_directional",
        "light_point",
        "light_spot",
        "light_ambient",
        "specular_phong",
        "specular_blinn",
        "camera_frustum",
        "camera_orthographic",
        "camera_intrinsics",
        "hierarchy",
        "clipping_near",
        "antialias",
        "showcase",
    ] {
        assert!(found.iter().any(|f| f == name), "scenes/{name}.toml is missing (found {found:?})");
    }
}

#[test]
fn test_data_good_scenes_load_from_disk() {
    let l = load(&data_dir().join("good_textured.toml")).unwrap();
    assert_eq!(l.scene.textures.len(), 1);
    assert_eq!(l.sources[0], data_dir().join("good_textured.toml"));
    assert!(l.sources.contains(&data_dir().join("checker2.png")));
    let e = load(&data_dir().join("does_not_exist.toml")).unwrap_err().to_string();
    assert!(e.contains("does_not_exist.toml"), "{e}");
}

#[test]
fn bad_scene_files_name_file_and_line() {
    for (file, line, needle) in
        [("bad_unknown_field.toml", 9, "radus"), ("bad_unknown_material.toml", 8, "chrome"), ("bad_syntax.toml", 3, "")]
    {
        let e = load(&data_dir().join(file)).unwrap_err().to_string();
        assert!(e.contains(&format!("{file}:{line}")), "{e}");
        assert!(e.contains(needle), "{e}");
    }
}

// ---- Errors: each names the file and the line (and the field). ----

#[test]
fn unknown_field_names_field_and_line() {
    let e = err_at("[[object]]\nshape = \"sphere\"\nradus = 2\n", 3);
    assert!(e.contains("radus"), "{e}");
    let e = err_at(&format!("{CAMERA}fov = 30\n"), 4);
    assert!(e.contains("fov"), "{e}");
    let e = err_at("colour = 1\n", 1);
    assert!(e.contains("colour"), "{e}");
}

#[test]
fn wrong_type_names_field_and_line() {
    let e = err_at("[[object]]\nshape = \"sphere\"\n\nradius = \"big\"\n", 4);
    assert!(e.contains("radius") && e.contains("string"), "{e}");
    let e = err_at("[[object]]\nshape = \"sphere\"\ncenter = [1, 2]\n", 3);
    assert!(e.contains("center"), "{e}");
    let e = err_at("[[light]]\ntype = \"point\"\nposition = [1, 2, 3]\nintensity = true\n", 4);
    assert!(e.contains("intensity"), "{e}");
    let e = err_at("[[material]]\nname = \"m\"\ndiffuse = \"red\"\n", 3);
    assert!(e.contains("diffuse"), "{e}");
}

#[test]
fn light_errors() {
    let e = err_at("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\n\n[[light]]\ntype = \"laser\"\n", 6);
    assert!(e.contains("laser") && e.contains("spot") && e.contains("area"), "{e}");
    // An area light names its object, which must exist and emit.
    let e = err_at("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\n\n[[light]]\ntype = \"area\"\n", 5);
    assert!(e.contains("object"), "{e}");
    let e = err_at("[[light]]\ntype = \"area\"\nobject = \"nothing\"\n", 3);
    assert!(e.contains("no object is named \"nothing\""), "{e}");
    // A field of another light type.
    let e = err_at("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\ninner_angle_deg = 5\n", 4);
    assert!(e.contains("inner_angle_deg") && e.contains("point"), "{e}");
    let e = err_at("[[light]]\ntype = \"directional\"\n", 1);
    assert!(e.contains("direction"), "{e}");
    let e = err_at("[[light]]\ntype = \"directional\"\ndirection = [0, 0, 0]\n", 3);
    assert!(e.contains("direction"), "{e}");
    let e =
        err_at("[[light]]\ntype = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\nouter_angle_deg = 100\n", 5);
    assert!(e.contains("outer_angle_deg"), "{e}");
    let e = err_at("[[light]]\ntype = \"ambient\"\nintensity = -1\n", 3);
    assert!(e.contains("intensity"), "{e}");
    let e = err_at("[[light]]\ntype = \"light\"\n", 2);
    assert!(e.contains("ambient"), "{e}");
}

#[test]
fn unknown_material_name() {
    let e = err_at("[[material]]\nname = \"red\"\n\n[[object]]\nshape = \"sphere\"\nmaterial = \"blue\"\n", 6);
    assert!(e.contains("blue") && e.contains("red"), "{e}");
    // Also inside children.
    let e = err_at("[[object]]\nname = \"g\"\n[[object.children]]\nshape = \"box\"\nmaterial = \"x\"\n", 5);
    assert!(e.contains("'x'"), "{e}");
}

#[test]
fn material_errors() {
    let e = err_at("[[material]]\nname = \"a\"\n[[material]]\nname = \"a\"\n", 4);
    assert!(e.contains("duplicate") && e.contains("line 1"), "{e}");
    let e = err_at("[[material]]\ndiffuse = 1\n", 1);
    assert!(e.contains("name"), "{e}");
    let e = err_at("[[material]]\nname = \"a\"\nreflectivity = 2\n", 3);
    assert!(e.contains("reflectivity"), "{e}");
    let e = err_at("[[material]]\nname = \"a\"\ndiffuse = [1, -1, 0]\n", 3);
    assert!(e.contains("diffuse"), "{e}");
    let e = err_at("[[material]]\nname = \"a\"\nshading = \"toon\"\n", 3);
    assert!(e.contains("toon"), "{e}");
    let e = err_at("[[material]]\nname = \"a\"\n\ndiffuse_texture = \"nope.png\"\n", 4);
    assert!(e.contains("nope.png") && e.contains("not found"), "{e}");
    // A file that is not an image.
    let e = err_at("[[material]]\nname = \"a\"\nbump_texture = \"tri.obj\"\n", 3);
    assert!(e.contains("bump_texture"), "{e}");
}

#[test]
fn missing_mesh_file() {
    let e = err_at("[[object]]\nname = \"bunny\"\nmesh = \"missing/bunny.ply\"\n", 3);
    assert!(e.contains("missing/bunny.ply") && e.contains("not found"), "{e}");
}

#[test]
fn shape_and_mesh_together() {
    let e = err_at("[[object]]\nshape = \"sphere\"\nmesh = \"tri.obj\"\n", 3);
    assert!(e.contains("shape") && e.contains("mesh"), "{e}");
    let e = err_at("[[object]]\nshape = \"sphere\"\nchildren = []\n", 3);
    assert!(e.contains("children"), "{e}");
    let e = err_at("[[object]]\nname = \"nothing\"\n", 1);
    assert!(e.contains("shape") && e.contains("nothing"), "{e}");
}

#[test]
fn shape_parameter_errors() {
    let e = err_at("[[object]]\nshape = \"sphere\"\nradius = 0\n", 3);
    assert!(e.contains("radius"), "{e}");
    let e = err_at("[[object]]\nshape = \"disk\"\nradius = -1\n", 3);
    assert!(e.contains("radius"), "{e}");
    let e = err_at("[[object]]\nshape = \"sphere\"\nsize = 3\n", 3);
    assert!(e.contains("size") && e.contains("sphere"), "{e}");
    let e = err_at("[[object]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [1, 0, 1]\n", 4);
    assert!(e.contains("max"), "{e}");
    let e = err_at("[[object]]\nshape = \"quad\"\nedge_u = [1, 0, 0]\nedge_v = [2, 0, 0]\n", 4);
    assert!(e.contains("edge_v"), "{e}");
    let e = err_at("[[object]]\nshape = \"plane\"\nnormal = [0, 0, 0]\n", 3);
    assert!(e.contains("normal"), "{e}");
    let e = err_at("[[object]]\nshape = \"cone\"\n", 2);
    assert!(e.contains("cone"), "{e}");
    let e = err_at("[[object]]\nname = \"g\"\nradius = 1\nchildren = []\n", 3);
    assert!(e.contains("radius"), "{e}");
    // Inline children report their own line.
    let e = err_at(
        "[[object]]\nname = \"g\"\nchildren = [\n  { shape = \"sphere\" },\n  { shape = \"sphere\", radius = 0 },\n]\n",
        5,
    );
    assert!(e.contains("radius"), "{e}");
}

#[test]
fn transform_errors() {
    let e = err_at(
        "[[object]]\nshape = \"sphere\"\nmatrix = [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\ntranslate = [1, 0, 0]\n",
        4,
    );
    assert!(e.contains("matrix") && e.contains("translate"), "{e}");
    let e = err_at("[[object]]\nname = \"flat\"\nshape = \"sphere\"\nscale = [1, 0, 1]\n", 4);
    assert!(e.contains("flat") && e.contains("scale"), "{e}");
    let e =
        err_at("[[object]]\nname = \"m\"\nshape = \"sphere\"\nmatrix = [[1,0,0,0],[0,0,0,0],[0,0,1,0],[0,0,0,1]]\n", 4);
    assert!(e.contains("'m'") && e.contains("singular"), "{e}");
    let e = err_at("[[object]]\nshape = \"sphere\"\nrotate = [30, 0, 0, 0]\n", 3);
    assert!(e.contains("axis"), "{e}");
    let e = err_at("[[object]]\nshape = \"sphere\"\nrotate = [30, 0, 0, 1]\nrotate_euler_deg = [0, 0, 30]\n", 4);
    assert!(e.contains("rotate"), "{e}");
}

#[test]
fn eye_equal_to_look_at() {
    let e = err_at("[[camera]]\nname = \"cam\"\neye = [1, 1, 1]\nlook_at = [1, 1, 1]\n", 4);
    assert!(e.contains("'cam'") && e.contains("look-at"), "{e}");
}

#[test]
fn up_parallel_to_view() {
    let e = err_at("[[camera]]\neye = [0, 5, 0]\nlook_at = [0, 0, 0]\nup = [0, 2, 0]\n", 4);
    assert!(e.contains("camera[0]") && e.contains("parallel"), "{e}");
}

#[test]
fn camera_errors() {
    let e = err_at("[[camera]]\neye = [0, 0, 5]\n", 1);
    assert!(e.contains("look_at"), "{e}");
    let e = err_at(&format!("{CAMERA}projection = \"frustum\"\nleft = -1\nright = 1\n"), 4);
    assert!(e.contains("bottom"), "{e}");
    let e = err_at(&format!("{CAMERA}projection = \"orthographic\"\nfov_deg = 30\n"), 5);
    assert!(e.contains("fov_deg"), "{e}");
    let e = err_at(&format!("{CAMERA}fov_deg = 190\n"), 4);
    assert!(e.contains("fov_deg"), "{e}");
    let e = err_at(&format!("{CAMERA}near = 0\n"), 4);
    assert!(e.contains("near"), "{e}");
    let e = err_at("[[camera]]\npose = [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\npose_convention = \"opengl\"\n", 2);
    assert!(e.contains("rotation"), "{e}");
    let e = err_at("[[camera]]\npose = [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n", 2);
    assert!(e.contains("pose_convention"), "{e}");
    let e = err_at(
        "[[camera]]\nintrinsics = { fx = -1, fy = 1, cx = 0, cy = 0, width = 4, height = 4 }\n\
         pose = [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\npose_convention = \"opencv\"\n",
        2,
    );
    assert!(e.contains("intrinsics"), "{e}");
    let e = err_at(
        "[[camera]]\nintrinsics = { fx = 1, fy = 1, cx = 0, cy = 0, width = 4, height = 4 }\n\
         eye = [0, 0, 1]\nlook_at = [0, 0, 0]\nfov_deg = 30\n",
        5,
    );
    assert!(e.contains("fov_deg") && e.contains("intrinsics"), "{e}");
}

#[test]
fn syntax_errors_name_the_line() {
    let e = err_at("[[object]]\nshape = \"sphere\"\nradius = \n", 3);
    assert!(!e.is_empty());
    let e = err_at("background = [1, 1, 1]\nbackground = [0, 0, 0]\n", 2);
    assert!(e.contains("background") || e.contains("duplicate"), "{e}");
}

#[test]
fn mesh_instances_keep_or_override_materials() {
    let l = ok(r#"
[[material]]
name = "red"
diffuse = [1, 0, 0]

[[object]]
name = "own"
mesh = "tri.obj"
translate = [0, 0, -2]

[[object]]
name = "painted"
mesh = "tri.obj"
material = "red"
scale = 2
"#);
    let o = &l.scene.objects;
    assert_eq!(o.len(), 2);
    assert_eq!((o[0].name.as_str(), o[1].name.as_str()), ("own", "painted"));
    // The model's own material is kept unless the node names one.
    assert_ne!(o[0].material, 0);
    assert_eq!(o[1].material, 0);
    assert!(matches!(o[0].geometry, Geometry::Mesh(_)));
    assert!(close(o[0].world_from_object.point(Vec3::X), Vec3::new(1.0, 0.0, -2.0)));
    assert!(close(o[1].world_from_object.point(Vec3::X), Vec3::new(2.0, 0.0, 0.0)));
    assert_eq!(l.scene.triangle_count(), 2);
    assert!(l.sources.contains(&data_dir().join("tri.obj")));
    assert_eq!(l.sources.iter().filter(|s| s.ends_with("tri.obj")).count(), 1);
}

#[test]
fn a_broken_model_file_names_the_scene_line_and_the_model() {
    let e = err_at("[[object]]\nname = \"x\"\nmesh = \"bad_syntax.toml\"\n", 3);
    assert!(e.contains("bad_syntax.toml"), "{e}");
}

#[test]
fn the_documented_complete_example_loads() {
    let doc_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scene-format.md");
    let doc = std::fs::read_to_string(&doc_path).unwrap();
    let start = doc.find("## A complete example").expect("section");
    let block = &doc[start..];
    let block = &block[block.find("```toml\n").unwrap() + 8..];
    let block = &block[..block.find("```").unwrap()];
    // The example is a scene of the scenes/ folder (it names assets/...); its texture is
    // swapped for the test data's, in a folder the load is allowed to read.
    let texture = data_dir().join("checker2.png");
    let text = block.replace("textures/checker.png", &texture.display().to_string().replace('\\', "/"));
    let scene_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/doc_example.toml");
    let options = lambert::LoadOptions { allow_paths: vec![data_dir()] };
    let l = lambert::load_scene_str_with(&text, &scene_path, &options).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((l.scene.cameras.len(), l.scene.materials.len(), l.scene.lights.len()), (2, 4, 3));
    assert_eq!(l.scene.objects.len(), 4);
    assert_eq!(l.scene.textures.len(), 1);
    l.settings.validate().unwrap();
}

#[test]
fn the_documented_render_keys_are_the_key_table() {
    let doc =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scene-format.md")).unwrap();
    let section = &doc[doc.find("## `[render]`").unwrap()..doc.find("## `[[camera]]`").unwrap()];
    let mut documented: Vec<String> = section
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .flat_map(|l| {
            let cell = &l[..l.find(" |").unwrap()];
            cell.split(", ").map(|k| k.trim_matches('`').to_string()).collect::<Vec<_>>()
        })
        .collect();
    let mut keys: Vec<String> = lambert::KEYS.iter().map(|k| k.name.to_string()).collect();
    documented.sort();
    keys.sort();
    assert_eq!(documented, keys, "docs/scene-format.md's [render] table and lambert::KEYS");
}

#[test]
fn huge_camera_coordinates_name_the_key() {
    let e = err_at("[[camera]]\neye = [0, 0, 3e38]\nlook_at = [0, 0, 0]\n", 2);
    assert!(e.contains("camera[0].eye") && e.contains("largest supported"), "{e}");
    let e = err_at("[[camera]]\neye = [0, 0, 3]\nlook_at = [0, 0, -2e30]\n", 3);
    assert!(e.contains("camera[0].look_at"), "{e}");
}

#[test]
fn an_empty_render_key_is_an_error_at_the_table_not_a_hang() {
    // Found by the `scene` fuzz target (fuzz/regressions/scene/): the error locator searched
    // for the empty key forever.
    let e = err_at("[render]\n''.'' =\"-?m\"", 1);
    assert!(e.contains("render.''"), "{e}");
    let e = err_at("background = 0\n[render]\nspp = 1\n'' = 3\n", 2);
    assert!(e.contains("render.''"), "{e}");
}
