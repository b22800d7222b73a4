//! Rasterizer integration tests against analytic answers: perspective-correct
//! interpolation, clipping, each shading mode, each light type (determinism for any thread
//! count: tests/determinism.rs).

mod common;
use common::{ids, one_object_scene, pixel_ray, scalar, settings};

use lambert::shading::{illuminate, NoOcclusion, SurfaceMaterial, SurfacePoint};
use lambert::Aov;
use lambert::{Attenuation, Geometry, Light, Material, Scene};
use lambert::{Camera, Projection};
use lambert::{Mesh, Shape};
use lambert::{ShadingMode, SpecularModel};
use lambert::{Transform, Vec2, Vec3};

fn triangle_mesh(p: [Vec3; 3]) -> Mesh {
    let mut m = Mesh { name: "tri".into(), positions: p.to_vec(), indices: vec![[0, 1, 2]], ..Default::default() };
    m.compute_normals();
    m
}

/// Ray–triangle intersection (Möller–Trumbore), for reference values.
fn hit_triangle(o: Vec3, d: Vec3, p: [Vec3; 3]) -> Option<f32> {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let pv = d.cross(e2);
    let det = e1.dot(pv);
    if det.abs() < 1e-12 {
        return None;
    }
    let tv = o - p[0];
    let u = tv.dot(pv) / det;
    let qv = tv.cross(e1);
    let v = d.dot(qv) / det;
    let t = e2.dot(qv) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0).then_some(t)
}

#[test]
fn eye_space_depth_is_perspective_correct_and_clipping_is_exact() {
    // A large tilted triangle that crosses the near plane and extends behind the eye.
    let p = [Vec3::new(-3.0, -1.0, 1.0), Vec3::new(4.0, -1.5, -8.0), Vec3::new(-1.0, 3.0, -6.0)];
    let cam = Camera::look_at(
        Vec3::ZERO,
        -Vec3::Z,
        Vec3::Y,
        Projection::Perspective { vfov_deg: 60.0, near: 0.5, far: 50.0 },
    )
    .unwrap();
    let scene = one_object_scene(triangle_mesh(p), Material::default(), cam.clone(), vec![]);
    let (w, h) = (96, 64);
    let film = common::render(&scene, &{
        let mut s = settings(w, h);
        s.film.aovs = vec![Aov::ZEye, Aov::Distance, Aov::Depth];
        s
    })
    .unwrap();
    let (z_eye, dist, depth) = (scalar(&film, Aov::ZEye), scalar(&film, Aov::Distance), scalar(&film, Aov::Depth));
    let (mut covered, mut mismatched) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            let (o, d) = pixel_ray(&cam, w, h, x, y);
            // The part of the triangle in front of the near plane is what the camera sees.
            let expected = hit_triangle(cam.eye(), (o - cam.eye()).normalize(), p)
                .map(|t| cam.eye() + (o - cam.eye()).normalize() * t)
                .filter(|q| -q.z > 0.5);
            let got = z_eye.get(x, y).is_finite();
            match (expected, got) {
                (Some(q), true) => {
                    covered += 1;
                    assert!(
                        (z_eye.get(x, y) - q.z).abs() < 1e-3 * q.z.abs(),
                        "z_eye at {x},{y}: {} vs {}",
                        z_eye.get(x, y),
                        q.z
                    );
                    assert!((dist.get(x, y) - q.length()).abs() < 1e-3 * q.length());
                    let zw = (lambert::camera::projection::ndc_depth(-q.z, 0.5, 50.0) + 1.0) * 0.5;
                    assert!((depth.get(x, y) - zw).abs() < 2e-5, "depth {} vs {zw}", depth.get(x, y));
                }
                (None, false) => {
                    assert_eq!(*depth.get(x, y), 1.0);
                    assert_eq!(*z_eye.get(x, y), f32::NEG_INFINITY);
                }
                _ => mismatched += 1,
            }
            let _ = d;
        }
    }
    assert!(covered > 1000, "{covered}");
    // Only samples within rounding distance of an edge may disagree.
    assert!(mismatched * 200 <= (w * h) as usize, "{mismatched} coverage mismatches");
}

#[test]
fn camera_inside_a_closed_mesh_sees_it_everywhere() {
    let cam = Camera::look_at(
        Vec3::ZERO,
        Vec3::new(0.3, 0.1, -1.0),
        Vec3::Y,
        Projection::Perspective { vfov_deg: 90.0, near: 0.01, far: 100.0 },
    )
    .unwrap();
    let mut s = Scene::default();
    let m = s.add_material(Material::default());
    s.add_object("ball", Geometry::Shape(Shape::Sphere { center: Vec3::ZERO, radius: 5.0 }), Transform::IDENTITY, m);
    s.cameras.push(cam);
    let film = common::render(&s, &{
        let mut s = settings(40, 30);
        s.film.aovs = vec![Aov::ObjectId, Aov::Distance];
        s
    })
    .unwrap();
    assert!(ids(&film, Aov::ObjectId).pixels().iter().all(|&i| i == 0));
    // The tessellated sphere lies between the inscribed and the circumscribed radius.
    assert!(scalar(&film, Aov::Distance).pixels().iter().all(|&d| (4.9..=5.001).contains(&d)));
}

fn plane_scene(mode: ShadingMode, lights: Vec<Light>, specular: f32) -> (Scene, Camera) {
    let cam = Camera::look_at(
        Vec3::new(0.0, 3.0, 3.0),
        Vec3::ZERO,
        Vec3::Y,
        Projection::Perspective { vfov_deg: 50.0, near: 0.1, far: 20.0 },
    )
    .unwrap();
    let mut mat = Material::plastic("m", Vec3::new(0.7, 0.5, 0.3), specular, 20.0);
    mat.shading = Some(mode);
    let mesh = Shape::Quad {
        corner: Vec3::new(-4.0, 0.0, 4.0),
        edge_u: Vec3::new(8.0, 0.0, 0.0),
        edge_v: Vec3::new(0.0, 0.0, -8.0),
    }
    .tessellate();
    (one_object_scene(mesh, mat, cam.clone(), lights), cam)
}

fn expected_on_plane(
    scene: &Scene,
    cam: &Camera,
    w: u32,
    h: u32,
    x: u32,
    y: u32,
    model: SpecularModel,
) -> Option<Vec3> {
    let (o, d) = pixel_ray(cam, w, h, x, y);
    let t = -o.y / d.y;
    let p = o + d * t;
    if t <= 0.0 || p.x.abs() > 3.9 || p.z.abs() > 3.9 {
        return None;
    }
    let m = &scene.materials[0];
    let sm = SurfaceMaterial::new(m, Vec3::ONE);
    let sp = SurfacePoint { position: p, normal: Vec3::Y, to_eye: (cam.eye() - p).normalize() };
    Some(illuminate(&sp, &sm, &scene.lights, model, &NoOcclusion))
}

fn all_lights() -> Vec<Vec<Light>> {
    vec![
        vec![Light::Ambient { color: Vec3::new(0.2, 0.3, 0.4), intensity: 1.0 }],
        vec![Light::Directional {
            direction: Vec3::new(-1.0, -2.0, -0.5).normalize(),
            color: Vec3::ONE,
            intensity: 1.2,
        }],
        vec![Light::Point {
            position: Vec3::new(0.5, 1.0, 0.2),
            color: Vec3::new(1.0, 0.9, 0.8),
            intensity: 2.0,
            attenuation: Attenuation::INVERSE_SQUARE,
            range: f32::INFINITY,
        }],
        vec![Light::Spot {
            position: Vec3::new(0.0, 2.0, 0.0),
            direction: Vec3::new(0.2, -1.0, 0.1).normalize(),
            inner_angle: 0.3,
            outer_angle: 0.5,
            color: Vec3::ONE,
            intensity: 3.0,
            attenuation: Attenuation::NONE,
            range: 10.0,
        }],
    ]
}

#[test]
fn phong_shading_matches_per_pixel_illumination_for_every_light_and_specular_model() {
    let (w, h) = (64, 48);
    for lights in all_lights() {
        for model in [SpecularModel::Phong, SpecularModel::Blinn] {
            let (scene, cam) = plane_scene(ShadingMode::Phong, lights.clone(), 0.6);
            let film = common::render(&scene, &{
                let mut s = settings(w, h);
                s.shading.specular = model;
                s
            })
            .unwrap();
            let mut checked = 0;
            for y in 0..h {
                for x in 0..w {
                    if let Some(e) = expected_on_plane(&scene, &cam, w, h, x, y, model) {
                        let got = *film.color.get(x, y);
                        assert!(
                            (got - e).abs().max_element() < 2e-3,
                            "{} {model}: {got} vs {e} at {x},{y}",
                            lights[0].kind()
                        );
                        checked += 1;
                    }
                }
            }
            assert!(checked > 1000);
        }
    }
}

#[test]
fn gouraud_interpolates_vertex_colours_and_flat_is_constant_per_face() {
    let (w, h) = (64, 48);
    let lights = all_lights()[2].clone();
    let (scene, cam) = plane_scene(ShadingMode::Gouraud, lights.clone(), 0.6);
    let film = common::render(&scene, &settings(w, h)).unwrap();
    // The quad's four corners lit per vertex; the interior is their (perspective-correct)
    // barycentric blend, so it differs from per-pixel lighting under a close point light.
    let phong = common::render(&plane_scene(ShadingMode::Phong, lights.clone(), 0.6).0, &settings(w, h)).unwrap();
    let diff: f32 =
        film.color.pixels().iter().zip(phong.color.pixels()).map(|(a, b)| (*a - *b).abs().max_element()).sum();
    assert!(diff > 1.0, "Gouraud should miss the point light's highlight: {diff}");
    // Gouraud colours stay within the range of the vertex colours.
    let corners =
        [Vec3::new(-4.0, 0.0, 4.0), Vec3::new(4.0, 0.0, 4.0), Vec3::new(4.0, 0.0, -4.0), Vec3::new(-4.0, 0.0, -4.0)];
    let m = &scene.materials[0];
    let sm = SurfaceMaterial::new(m, Vec3::ONE);
    let vc: Vec<Vec3> = corners
        .iter()
        .map(|&p| {
            illuminate(
                &SurfacePoint { position: p, normal: Vec3::Y, to_eye: (cam.eye() - p).normalize() },
                &sm,
                &lights,
                SpecularModel::Blinn,
                &NoOcclusion,
            )
        })
        .collect();
    let (lo, hi) = vc.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(a, b), c| (a.min(*c), b.max(*c)));
    for c in film.color.pixels() {
        if *c != Vec3::ZERO {
            assert!(c.cmpge(lo - 1e-4).all() && c.cmple(hi + 1e-4).all(), "{c} outside [{lo}, {hi}]");
        }
    }

    // Flat: a low-poly sphere; every pixel of one triangle has the same colour.
    let mut s = Scene::default();
    let mut mat = Material::plastic("m", Vec3::new(0.2, 0.6, 0.9), 0.5, 10.0);
    mat.shading = Some(ShadingMode::Flat);
    let mid = s.add_material(mat);
    s.add_object("ball", Geometry::Shape(Shape::Sphere { center: Vec3::ZERO, radius: 1.0 }), Transform::IDENTITY, mid);
    s.cameras.push(
        Camera::look_at(
            Vec3::new(0.0, 0.0, 3.0),
            Vec3::ZERO,
            Vec3::Y,
            Projection::Perspective { vfov_deg: 45.0, near: 0.1, far: 10.0 },
        )
        .unwrap(),
    );
    s.lights = all_lights()[1].clone();
    let film = common::render(&s, &{
        let mut s = settings(64, 64);
        s.film.aovs = vec![Aov::PrimitiveId];
        s
    })
    .unwrap();
    let prim = ids(&film, Aov::PrimitiveId);
    let mut colour_of = std::collections::HashMap::new();
    for (c, p) in film.color.pixels().iter().zip(prim.pixels()) {
        if *p != u32::MAX {
            let prev = colour_of.entry(*p).or_insert(*c);
            assert_eq!(*prev, *c, "triangle {p} is not flat");
        }
    }
    assert!(colour_of.len() > 50);
}

#[test]
fn lambert_sphere_matches_the_closed_form() {
    // Orthographic view of a unit sphere lit by a directional light: I = k_d · max(n·l, 0).
    let cam = Camera::look_at(
        Vec3::new(0.0, 0.0, 5.0),
        Vec3::ZERO,
        Vec3::Y,
        Projection::Orthographic { half_height: 1.2, near: 0.1, far: 10.0 },
    )
    .unwrap();
    let mut s = Scene::default();
    let mid = s.add_material(Material::diffuse("white", Vec3::splat(0.9)));
    let id = s.add_mesh(Shape::Sphere { center: Vec3::ZERO, radius: 1.0 }.tessellate());
    s.add_object("ball", Geometry::Mesh(id), Transform::IDENTITY, mid);
    s.cameras.push(cam);
    let l = Vec3::new(1.0, 1.0, 1.0).normalize();
    s.lights = vec![Light::Directional { direction: -l, color: Vec3::ONE, intensity: 1.0 }];
    let n = 96;
    let film = common::render(&s, &settings(n, n)).unwrap();
    let mut checked = 0;
    for y in 0..n {
        for x in 0..n {
            let px = ((x as f32 + 0.5) / n as f32 * 2.0 - 1.0) * 1.2;
            let py = (1.0 - (y as f32 + 0.5) / n as f32 * 2.0) * 1.2;
            let r2 = px * px + py * py;
            if r2 > 0.9 {
                continue;
            }
            let normal = Vec3::new(px, py, (1.0 - r2).sqrt());
            let e = 0.9 * normal.dot(l).max(0.0);
            let got = film.color.get(x, y).x;
            assert!((got - e).abs() < 0.01, "{got} vs {e} at {x},{y}");
            checked += 1;
        }
    }
    assert!(checked > 4000);
}

#[test]
fn antialiasing_averages_edges_but_never_ids() {
    let mut s = Scene::default();
    let white = s.add_material(Material { ambient: Vec3::ONE, ..Material::diffuse("w", Vec3::ONE) });
    s.add_object(
        "q",
        Geometry::Shape(Shape::Quad {
            corner: Vec3::new(-0.37, -2.0, 0.0),
            edge_u: Vec3::new(5.0, 0.0, 0.0),
            edge_v: Vec3::new(0.0, 4.0, 0.0),
        }),
        Transform::rotate_axis(Vec3::Z, 0.3).unwrap(),
        white,
    );
    s.cameras.push(
        Camera::look_at(
            Vec3::new(0.0, 0.0, 3.0),
            Vec3::ZERO,
            Vec3::Y,
            Projection::Orthographic { half_height: 1.0, near: 0.1, far: 10.0 },
        )
        .unwrap(),
    );
    s.lights = vec![Light::Ambient { color: Vec3::ONE, intensity: 1.0 }];
    let film = common::render(&s, &{
        let mut s = settings(32, 32);
        s.sampling.spp = 16;
        s.film.aovs = vec![Aov::ObjectId];
        s
    })
    .unwrap();
    let partial = film.color.pixels().iter().filter(|c| c.x > 0.01 && c.x < 0.99).count();
    assert!(partial >= 20, "edge pixels should be fractional: {partial}");
    assert!(ids(&film, Aov::ObjectId).pixels().iter().all(|&i| i == 0 || i == u32::MAX));
    let _ = Vec2::ZERO;
}

/// Every path of the fragment stage at once: Phong, Gouraud and flat objects side by side,
/// a bump-mapped and a normal-mapped one, textures, vertex-colourless meshes, a double-sided
/// plane seen from behind, a reflective sphere in an environment, all four light types and
/// shadow maps.
const EVERY_FRAGMENT_PATH: &str = r#"
background = [0.1, 0.2, 0.3]
[environment]
map = { pattern = "checker", size = 64, cells = 8 }
[render]
shadow_maps = true
[[camera]]
eye = [0.3, 2.5, 5]
look_at = [0, 0.3, 0]
fov_deg = 50
[[material]]
name = "floor"
diffuse = 1
diffuse_texture = { pattern = "uv_test", size = 64 }
bump_texture = { pattern = "checker", size = 32, cells = 4 }
specular = 0.3
shininess = 12
[[material]]
name = "mirror"
diffuse = [0.2, 0.3, 0.8]
specular = 0.9
shininess = 300
reflectivity = 0.5
[[material]]
name = "mapped"
diffuse = [0.8, 0.5, 0.2]
normal_texture = { pattern = "checker", size = 8, cells = 2, colors = [[0.7, 0.5, 0.9], [0.3, 0.5, 0.9]] }
specular = 0.5
shininess = 40
[[material]]
name = "flat"
diffuse = [0.9, 0.2, 0.2]
shading = "flat"
[[material]]
name = "gouraud"
diffuse = [0.2, 0.9, 0.2]
specular = 0.4
shading = "gouraud"
[[material]]
name = "two sided"
diffuse = [0.9, 0.9, 0.3]
specular = 0.5
shininess = 8
double_sided = true
[[light]]
type = "ambient"
color = [0.1, 0.1, 0.12]
[[light]]
type = "directional"
direction = [-0.3, -1, -0.4]
intensity = 0.8
[[light]]
type = "point"
position = [1.5, 1.5, 1.5]
intensity = 2
attenuation = [1, 0.1, 0.3]
range = 6
[[light]]
type = "spot"
position = [-1.5, 3, 1]
direction = [1.5, -3, -1]
inner_angle_deg = 15
outer_angle_deg = 30
intensity = 1.5
[[object]]
shape = "plane"
size = 8
material = "floor"
[[object]]
shape = "sphere"
center = [-0.9, 0.5, 0]
radius = 0.5
material = "mirror"
[[object]]
shape = "sphere"
center = [0.4, 0.5, 0.6]
radius = 0.45
material = "mapped"
[[object]]
shape = "sphere"
center = [1.3, 0.4, -0.5]
radius = 0.4
material = "flat"
[[object]]
shape = "box"
min = [-0.3, 0, -1.4]
max = [0.3, 0.6, -0.8]
material = "gouraud"
[[object]]
shape = "quad"
corner = [-2, 0.05, -2]
edge_u = [0, 1.5, 0]
edge_v = [1.5, 0, 0]
material = "two sided"
"#;

/// Textured materials whose lanes the batch textures itself: the mesh's coordinates with a
/// texture transform and a second set, generated coordinates of every kind, vertex colours,
/// metallic-roughness, occlusion, emission and specular textures.
const TEXTURED_LANES: &str = r#"
background = [0.05, 0.05, 0.1]
[render]
shadow_maps = true
[[camera]]
eye = [0.4, 2.2, 4.2]
look_at = [0, 0.3, 0]
fov_deg = 55
[[material]]
name = "decal"
diffuse = 0.9
diffuse_texture = { pattern = "uv_test", size = 64 }
specular = 0.4
specular_texture = { pattern = "checker", size = 16, cells = 4 }
emission = [0.1, 0.05, 0]
emission_texture = { pattern = "grid", size = 32, cells = 4 }
texture_scale = [2, 3]
texture_rotation = 30
texture_offset = [0.1, 0.2]
texture_wrap = "mirror"
double_sided = true
[[material]]
name = "globe"
diffuse = [0.8, 0.7, 0.6]
diffuse_texture = { pattern = "checker", size = 128, cells = 16 }
mapping = "spherical"
specular = 0.5
shininess = 30
[[material]]
name = "can"
diffuse = [0.6, 0.8, 0.7]
diffuse_texture = { pattern = "uv_test", size = 32 }
mapping = "cylindrical"
mapping_axis = "x"
texture_wrap = "clamp"
[[material]]
name = "crate"
diffuse_texture = { pattern = "grid", size = 64, cells = 8 }
mapping = "cube"
[[material]]
name = "tiles"
diffuse_texture = { pattern = "checker", size = 256, cells = 32 }
mapping = "planar"
mapping_axis = "y"
mapping_size = [0.5, 0.25]
specular = 0.2
[[material]]
name = "painted"
diffuse_texture = { pattern = "uv_test", size = 64 }
emission_texture = { pattern = "checker", size = 8, cells = 2 }
emission = 0.2
[[light]]
type = "ambient"
color = [0.2, 0.2, 0.2]
[[light]]
type = "directional"
direction = [-0.3, -1, -0.4]
[[light]]
type = "point"
position = [1, 1.5, 1.5]
intensity = 2
[[object]]
shape = "plane"
size = 8
material = "tiles"
[[object]]
shape = "sphere"
center = [-0.9, 0.5, 0]
radius = 0.5
material = "globe"
[[object]]
shape = "sphere"
center = [0.5, 0.45, 0.5]
radius = 0.45
material = "can"
[[object]]
shape = "box"
min = [0.8, 0, -1.2]
max = [1.4, 0.6, -0.6]
material = "crate"
[[object]]
shape = "quad"
corner = [-2, 0.05, -2]
edge_u = [0, 1.5, 0]
edge_v = [1.5, 0, 0]
material = "decal"
"#;

#[test]
fn batched_textures_are_bit_identical_to_one_at_a_time() {
    let mut loaded = lambert::load_scene_str(TEXTURED_LANES, std::path::Path::new("textured-lanes.toml")).unwrap();
    let scene = &mut loaded.scene;
    // A wavy patch with vertex colours and two coordinate sets (the second mirrored): the
    // diffuse texture reads set 1, the emission set 0; a metallic-roughness copy beside it
    // reads its texture per texel, with an occlusion texture.
    let n = 8;
    let mut mesh = Mesh { name: "patch".into(), ..Mesh::default() };
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
            mesh.positions.push(Vec3::new(u - 0.5, 0.2 * (6.0 * u).sin() * v, v - 0.5));
        }
    }
    let grid = |f: &dyn Fn(f32, f32) -> Vec2| {
        (0..(n + 1) * (n + 1))
            .map(|k| f((k % (n + 1)) as f32 / n as f32, (k / (n + 1)) as f32 / n as f32))
            .collect::<Vec<_>>()
    };
    mesh.uvs = Some(grid(&|u, v| Vec2::new(u, v)));
    mesh.uvs1 = Some(grid(&|u, v| Vec2::new(1.0 - u, v * 2.0)));
    mesh.colors =
        Some(grid(&|u, v| Vec2::new(u, v)).iter().map(|c| Vec3::new(0.3 + 0.7 * c.x, 1.0 - 0.5 * c.y, 0.8)).collect());
    for j in 0..n {
        for i in 0..n {
            let k = (j * (n + 1) + i) as u32;
            let w = (n + 1) as u32;
            mesh.indices.push([k, k + w, k + 1]);
            mesh.indices.push([k + 1, k + w, k + w + 1]);
        }
    }
    mesh.compute_normals();
    let painted = scene.materials.iter().position(|m| m.name == "painted").unwrap();
    let mut m = scene.materials[painted].clone();
    m.textures.diffuse.as_mut().unwrap().uv_set = 1;
    scene.materials[painted] = m.clone();
    let checker = m.textures.emission.unwrap();
    m.name = "metal".into();
    m.metallic_roughness =
        Some(lambert::MetallicRoughness { base_color: Vec3::new(0.9, 0.6, 0.3), metallic: 0.8, roughness: 0.6 });
    m.textures.metallic_roughness = Some(checker);
    m.textures.occlusion = Some(lambert::TextureSlot { strength: 0.5, uv_set: 1, ..checker });
    let metal = scene.add_material(m);
    let at = |x: f32| Transform::from_matrix(lambert::math::Mat4::from_translation(Vec3::new(x, 0.3, 1.2))).unwrap();
    common::mesh_object(scene, "patch", mesh.clone(), at(-1.0), painted as u32);
    common::mesh_object(scene, "metal patch", mesh, at(0.2), metal);
    let prepared = lambert::Prepared::new(loaded.scene).unwrap();
    for filter in ["auto", "nearest", "bilinear", "mip", "trilinear", "sat", "anisotropic"] {
        for affine in [false, true] {
            let mut s = loaded.settings.clone();
            s.set("texture_filter", filter).unwrap();
            s.set("perspective_correct", !affine).unwrap();
            batched_equals_single(&prepared, s, &format!("{filter}, affine {affine}"));
        }
    }
}

/// Renders `prepared` at 96 × 64 with `s` batched and one fragment at a time, asserts that
/// the films (colour and AOVs) are bit-identical and that the image is not flat (lit,
/// textured and shadowed where the scene says).
fn batched_equals_single(prepared: &lambert::Prepared, mut s: lambert::RenderSettings, what: &str) {
    s.set("width", 96).unwrap();
    s.set("height", 64).unwrap();
    let batched = lambert::render(prepared, &s).unwrap();
    s.set("fragment_batch", false).unwrap();
    let single = lambert::render(prepared, &s).unwrap();
    common::assert_bit_identical(&batched, &single, what);
    let lum: Vec<f32> = batched.color.pixels().iter().map(|c| c.x + c.y + c.z).collect();
    let distinct = lum.iter().map(|l| (l * 64.0) as i32).collect::<std::collections::BTreeSet<_>>();
    assert!(distinct.len() > 50, "{what}: {} distinct levels", distinct.len());
}

#[test]
fn batched_fragments_are_bit_identical_to_one_at_a_time() {
    let loaded = lambert::load_scene_str(EVERY_FRAGMENT_PATH, std::path::Path::new("fragments-test.toml")).unwrap();
    let prepared = lambert::Prepared::new(loaded.scene).unwrap();
    for (specular, spp, aovs) in [("blinn", 1, false), ("phong", 4, true)] {
        let mut s = loaded.settings.clone();
        s.set("specular", specular).unwrap();
        s.set("spp", spp).unwrap();
        if aovs {
            s = common::with_aovs(&s, &[Aov::NormalWorld, Aov::Albedo]);
        }
        batched_equals_single(&prepared, s, &format!("{specular}, {spp} spp"));
    }
}

#[test]
fn render_into_reuses_a_film_and_renders_what_render_renders() {
    let loaded = lambert::load_scene_str(EVERY_FRAGMENT_PATH, std::path::Path::new("fragments-test.toml")).unwrap();
    let prepared = lambert::Prepared::new(loaded.scene).unwrap();
    let mut s = loaded.settings.clone();
    let mut film = lambert::render(&prepared, &common::settings(8, 8)).unwrap();
    // From a smaller film to a larger one and back, and with the same size twice.
    for (w, h) in [(64, 48), (64, 48), (16, 12), (96, 64)] {
        s.set("width", w).unwrap();
        s.set("height", h).unwrap();
        lambert::render_into(&prepared, &s, &mut film).unwrap();
        let fresh = lambert::render(&prepared, &s).unwrap();
        assert_eq!((film.width(), film.height()), (w, h));
        assert_eq!(film.color.pixels(), fresh.color.pixels(), "{w}×{h}");
    }
    // A missing camera is an error, found before the film is touched.
    s.set("camera", 7).unwrap();
    let e = lambert::render_into(&prepared, &s, &mut film).unwrap_err();
    assert!(e.to_string().contains("camera"), "{e}");
    assert_eq!((film.width(), film.height()), (96, 64));
}
