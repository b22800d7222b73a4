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
