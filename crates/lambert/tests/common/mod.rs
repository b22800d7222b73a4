//! Helpers and analytic scenes shared by the integration tests (each test file includes this
//! module with `mod common;`, and uses what it needs).
#![allow(dead_code, reason = "each test file uses a different part")]

use lambert::{
    Aov, AovImage, Camera, Film, Geometry, Image, Light, Material, Mesh, Prepared, Projection, RenderSettings,
    Renderer, Scene, Transform, Vec3,
};

/// Renders `scene` once (preparing it for this render only).
pub fn render(scene: &Scene, settings: &RenderSettings) -> lambert::Result<Film> {
    lambert::render(&Prepared::new(scene.clone())?, settings)
}

/// Default settings at `w × h`.
pub fn settings(w: u32, h: u32) -> RenderSettings {
    let mut s = RenderSettings::default();
    (s.film.width, s.film.height) = (w, h);
    s
}

/// Ray-tracer settings at `w × h`.
pub fn rt(w: u32, h: u32) -> RenderSettings {
    RenderSettings { renderer: Renderer::Raytrace, ..settings(w, h) }
}

/// `s` with the extra outputs `aovs`.
pub fn with_aovs(s: &RenderSettings, aovs: &[Aov]) -> RenderSettings {
    let mut s = s.clone();
    s.film.aovs = aovs.to_vec();
    s
}

/// A perspective camera (40° vertical field of view, near 0.1, far 100) from `eye` at `at`.
pub fn camera(eye: Vec3, at: Vec3) -> Camera {
    Camera::look_at(eye, at, Vec3::Y, Projection::Perspective { vfov_deg: 40.0, near: 0.1, far: 100.0 }).unwrap()
}

/// A diffuse material without ambient reflectance.
pub fn matte(name: &str, c: Vec3) -> Material {
    Material { ambient: Vec3::ZERO, ..Material::diffuse(name, c) }
}

/// The scalar AOV `aov` of a film.
pub fn scalar(film: &Film, aov: Aov) -> &Image<f32> {
    match film.aov(aov) {
        Some(AovImage::Scalar(im)) => im,
        other => panic!("no scalar {aov:?}: {other:?}"),
    }
}

/// The id AOV `aov` of a film.
pub fn ids(film: &Film, aov: Aov) -> &Image<u32> {
    match film.aov(aov) {
        Some(AovImage::Id(im)) => im,
        other => panic!("no id {aov:?}: {other:?}"),
    }
}

/// The vector AOV `aov` of a film.
pub fn vector(film: &Film, aov: Aov) -> &Image<Vec3> {
    match film.aov(aov) {
        Some(AovImage::Vector(im)) => im,
        other => panic!("no vector {aov:?}: {other:?}"),
    }
}

/// The world-space ray through the centre of pixel (x, y), as the rasterizer's projection
/// defines it (the inverse of clip_from_world): its origin on the near plane and its unit
/// direction.
pub fn pixel_ray(cam: &Camera, w: u32, h: u32, x: u32, y: u32) -> (Vec3, Vec3) {
    let inv = cam.clip_from_world(w as f32 / h as f32).inverse();
    let ndc_x = (x as f32 + 0.5) / w as f32 * 2.0 - 1.0;
    let ndc_y = 1.0 - (y as f32 + 0.5) / h as f32 * 2.0;
    let near = inv.project_point3(Vec3::new(ndc_x, ndc_y, -1.0));
    let far = inv.project_point3(Vec3::new(ndc_x, ndc_y, 1.0));
    (near, (far - near).normalize())
}

/// Adds `mesh` placed by `t` with material `material`.
pub fn mesh_object(scene: &mut Scene, name: &str, mesh: Mesh, t: Transform, material: u32) {
    let id = scene.add_mesh(mesh);
    scene.add_object(name, Geometry::Mesh(id), t, material);
}

/// A scene of one mesh, one material, one camera and the given lights.
pub fn one_object_scene(mesh: Mesh, material: Material, camera: Camera, lights: Vec<Light>) -> Scene {
    let mut s = Scene::default();
    let m = s.add_material(material);
    mesh_object(&mut s, "obj", mesh, Transform::IDENTITY, m);
    s.cameras.push(camera);
    s.lights = lights;
    s
}

/// The grid that [`test_scene_at`] snaps its coordinates to: 1/128 is the f32 spacing
/// between 2¹⁶ and 2¹⁷, so every coordinate of the scene (below 2¹⁵ in magnitude) plus an
/// offset of 10⁵ is exactly representable, and the translated scene is the same geometry.
pub const SNAP: f32 = 1.0 / 128.0;

/// `v` rounded to the [`SNAP`] grid.
pub fn snap(v: Vec3) -> Vec3 {
    (v / SNAP).round() * SNAP
}

/// A mesh with its positions snapped to the [`SNAP`] grid and its normals recomputed.
pub fn snapped(mut m: Mesh) -> Mesh {
    for p in &mut m.positions {
        *p = snap(*p);
    }
    m.compute_normals();
    m
}

/// A scene that exercises what both renderers do, moved by `offset` (camera, lights and
/// geometry alike): analytic spheres, a plane, a box, a quad floor and triangle meshes
/// (a tessellated sphere with vertex colours, a cube rotated by its transform); flat,
/// Gouraud and Phong materials; a mirror and a glass sphere; ambient, point, spot and
/// directional lights (so shadows from a point and from a direction). Every coordinate is on
/// the [`SNAP`] grid, so `test_scene_at(o)` for |o| ≤ 10⁵ is exactly `test_scene_at(0)` moved.
/// Some objects carry the offset in their coordinates, the others in their transforms.
/// Camera 0 has a 40° vertical field of view, camera 1 (for tall images) 80°.
pub fn test_scene_at(offset: Vec3) -> Scene {
    use lambert::{Attenuation, ShadingMode, Shape};
    let mut s = Scene::default();
    let at = |p: Vec3| snap(p) + offset;
    let moved = |p: Vec3| Transform::translate(offset) * Transform::translate(snap(p));
    let red = s.add_material(Material::plastic("red", Vec3::new(0.8, 0.2, 0.1), 0.5, 40.0));
    let green = s.add_material(Material {
        shading: Some(ShadingMode::Gouraud),
        ..Material::plastic("green", Vec3::new(0.2, 0.7, 0.2), 0.3, 20.0)
    });
    let blue = s.add_material(Material {
        shading: Some(ShadingMode::Flat),
        ..Material::diffuse("blue", Vec3::new(0.2, 0.3, 0.8))
    });
    let grey = s.add_material(Material::diffuse("grey", Vec3::splat(0.6)));
    let mirror =
        s.add_material(Material { reflectivity: 0.7, ..Material::plastic("mirror", Vec3::splat(0.1), 0.6, 80.0) });
    let glass = s.add_material(Material {
        transparency: 0.9,
        ior: 1.5,
        ..Material::plastic("glass", Vec3::splat(0.02), 0.8, 200.0)
    });
    let wall = s.add_material(Material { double_sided: true, ..Material::diffuse("wall", Vec3::new(0.7, 0.6, 0.5)) });

    // Analytic shapes, offset in their coordinates.
    s.add_object(
        "mirror ball",
        lambert::Geometry::Shape(Shape::Sphere { center: at(Vec3::new(-1.5, 0.75, -0.5)), radius: 0.75 }),
        Transform::IDENTITY,
        mirror,
    );
    s.add_object(
        "glass ball",
        lambert::Geometry::Shape(Shape::Sphere { center: at(Vec3::new(0.75, 0.5, 1.25)), radius: 0.5 }),
        Transform::IDENTITY,
        glass,
    );
    s.add_object(
        "red box",
        lambert::Geometry::Shape(Shape::Cuboid {
            min: at(Vec3::new(0.5, 0.0, -2.0)),
            max: at(Vec3::new(1.5, 1.0, -1.0)),
        }),
        Transform::IDENTITY,
        red,
    );
    s.add_object(
        "back wall",
        lambert::Geometry::Shape(Shape::Plane { point: at(Vec3::new(0.0, 0.0, -4.0)), normal: Vec3::Z, size: 16.0 }),
        Transform::IDENTITY,
        wall,
    );
    // Triangle meshes, offset by their transforms.
    let floor = Shape::Quad {
        corner: Vec3::new(-6.0, 0.0, 4.0),
        edge_u: Vec3::new(12.0, 0.0, 0.0),
        edge_v: Vec3::new(0.0, 0.0, -8.0),
    };
    mesh_object(&mut s, "floor", snapped(floor.tessellate()), moved(Vec3::ZERO), grey);
    let mut ball = snapped(Shape::Sphere { center: Vec3::ZERO, radius: 0.625 }.tessellate());
    ball.colors = Some(ball.positions.iter().map(|p| Vec3::splat(0.6) + *p * 0.6).collect());
    mesh_object(&mut s, "coloured ball", ball, moved(Vec3::new(-0.25, 0.625, -0.25)), green);
    let cube = snapped(Shape::Cuboid { min: Vec3::splat(-0.375), max: Vec3::splat(0.375) }.tessellate());
    mesh_object(&mut s, "cube", cube, moved(Vec3::new(2.25, 0.375, 0.25)), blue);

    s.lights = vec![
        Light::Ambient { color: Vec3::ONE, intensity: 0.1 },
        Light::Point {
            position: at(Vec3::new(-2.0, 4.0, 3.0)),
            color: Vec3::ONE,
            intensity: 20.0,
            attenuation: Attenuation::INVERSE_SQUARE,
            range: f32::INFINITY,
        },
        Light::Directional { direction: Vec3::new(0.5, -1.0, -0.25).normalize(), color: Vec3::ONE, intensity: 0.5 },
        Light::Spot {
            position: at(Vec3::new(2.0, 3.0, 2.0)),
            direction: Vec3::new(-0.5, -1.0, -0.5).normalize(),
            inner_angle: 0.3,
            outer_angle: 0.5,
            color: Vec3::new(1.0, 0.9, 0.7),
            intensity: 8.0,
            attenuation: Attenuation::INVERSE_SQUARE,
            range: f32::INFINITY,
        },
    ];
    let (eye, look_at) = (at(Vec3::new(0.0, 2.0, 6.5)), at(Vec3::new(0.0, 0.5, 0.0)));
    s.cameras.push(camera(eye, look_at));
    // Camera 1: a wide view for tall images.
    let wide = Projection::Perspective { vfov_deg: 80.0, near: 0.1, far: 100.0 };
    s.cameras.push(Camera::look_at(eye, look_at, Vec3::Y, wide).unwrap());
    s.background = Vec3::new(0.05, 0.05, 0.1);
    s
}

/// Every AOV the film knows.
pub fn all_aovs() -> Vec<Aov> {
    Aov::ALL.to_vec()
}

/// Panics unless `a` and `b` have bit-identical colour and AOVs (the same AOVs, each
/// channel's f32 bits equal); `what` names the comparison.
pub fn assert_bit_identical(a: &Film, b: &Film, what: &str) {
    let bits = |v: &Vec3| v.to_array().map(f32::to_bits);
    assert_eq!((a.width(), a.height()), (b.width(), b.height()), "{what}: size");
    if let Some(i) = a.color.pixels().iter().zip(b.color.pixels()).position(|(p, q)| bits(p) != bits(q)) {
        panic!("{what}: colour differs at pixel {i}: {} vs {}", a.color.pixels()[i], b.color.pixels()[i]);
    }
    assert_eq!(a.aovs.len(), b.aovs.len(), "{what}: AOV count");
    for ((aov, x), (aov_b, y)) in a.aovs.iter().zip(&b.aovs) {
        assert_eq!(aov, aov_b, "{what}: AOV order");
        let first_difference = match (x, y) {
            (AovImage::Scalar(x), AovImage::Scalar(y)) => {
                x.pixels().iter().zip(y.pixels()).position(|(p, q)| p.to_bits() != q.to_bits())
            }
            (AovImage::Vector(x), AovImage::Vector(y)) => {
                x.pixels().iter().zip(y.pixels()).position(|(p, q)| bits(p) != bits(q))
            }
            (AovImage::Id(x), AovImage::Id(y)) => x.pixels().iter().zip(y.pixels()).position(|(p, q)| p != q),
            _ => panic!("{what}: {aov:?} changed kind"),
        };
        if let Some(i) = first_difference {
            panic!("{what}: {aov:?} differs at pixel {i}");
        }
    }
}

/// The model files (OBJ, glTF, GLB, PLY, PLY.gz) under `dir`, recursively, sorted.
pub fn model_files(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let mut entries: Vec<_> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            model_files(&p, out);
        } else {
            let n = p.to_string_lossy().to_lowercase();
            if [".obj", ".gltf", ".glb", ".ply", ".ply.gz"].iter().any(|e| n.ends_with(e)) {
                out.push(p);
            }
        }
    }
}

/// The reference of the Cornell tests: Mitsuba 3's own render of its `cornell_box()` at
/// 128 × 128, 16384 spp, `path` max_depth 8, box filter (`scripts/make_cornell_reference.py`).
pub fn mitsuba_cornell_reference() -> (u32, u32, Vec<Vec3>) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/cornell/mitsuba_ref_128.f32");
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"LMBREF1\n");
    let word = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap());
    let (w, h) = (word(8), word(12));
    let floats: Vec<f32> = bytes[16..].chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect();
    assert_eq!(floats.len(), (w * h * 3) as usize);
    (w, h, floats.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect())
}
