//! Light tracing (`renderer = "lighttrace"`, forward ray tracing): it converges to what the
//! backward tracers compute where both can see — Mitsuba's converged Cornell box, pbrt-v4's
//! point light in a diffuse sphere, the path tracer under directional, environment and
//! spot lights, through smooth-shaded meshes (the adjoint BSDF), a thin lens and a wide
//! filter — and its image does not depend on the thread count, the crop or the passes.

mod common;

use common::{camera, matte, render, rt};
use lambert::{
    Aov, Attenuation, Geometry, Light, Material, Projection, RenderSettings, Renderer, SamplePattern, Scene, Shape,
    Stat, Transform, Vec3,
};

fn light_trace(w: u32, h: u32, spp: u32, depth: u32) -> RenderSettings {
    let mut s = rt(w, h);
    s.renderer = Renderer::LightTrace;
    s.sampling.spp = spp;
    s.trace.max_depth = depth;
    s
}

fn path(w: u32, h: u32, spp: u32, depth: u32) -> RenderSettings {
    RenderSettings { renderer: Renderer::Path, ..light_trace(w, h, spp, depth) }
}

fn mean(c: &[Vec3]) -> Vec3 {
    c.iter().copied().sum::<Vec3>() / c.len() as f32
}

/// The mean over blocks of k × k pixels (light tracing's noise is per pixel; the comparison
/// is of the converged images).
fn blocks(c: &[Vec3], w: usize, k: usize) -> Vec<Vec3> {
    let h = c.len() / w;
    let mut out = Vec::new();
    for by in 0..h / k {
        for bx in 0..w / k {
            let mut s = Vec3::ZERO;
            for y in by * k..(by + 1) * k {
                for x in bx * k..(bx + 1) * k {
                    s += c[y * w + x];
                }
            }
            out.push(s / (k * k) as f32);
        }
    }
    out
}

/// Σ (a − b)² / (b² + 0.01) over pixels and channels, per value.
fn rel_mse(a: &[Vec3], b: &[Vec3]) -> f32 {
    let s: f32 =
        a.iter().zip(b).map(|(a, b)| ((*a - *b) * (*a - *b) / (*b * *b + Vec3::splat(0.01))).element_sum()).sum();
    s / (3 * a.len()) as f32
}

/// Light tracing Mitsuba's Cornell box converges to Mitsuba's own backward render: mean
/// colour within 0.5 % per channel, and the relative MSE of 4 × 4-pixel blocks within a
/// bound (each light path lands on one pixel, so per-pixel noise is larger than the path
/// tracer's at equal spp; the blocks compare the converged images).
#[test]
fn cornell_box_converges_to_mitsuba() {
    let (w, h, reference) = common::mitsuba_cornell_reference();
    let loaded =
        lambert::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/cornell_mitsuba.toml").as_ref()).unwrap();
    let mut s = loaded.settings.clone();
    s.renderer = Renderer::LightTrace;
    (s.film.width, s.film.height) = (w, h);
    s.sampling.spp = 64;
    let film = lambert::render(&lambert::Prepared::new(loaded.scene).unwrap(), &s).unwrap();
    let got = film.color.pixels();
    let (m_got, m_ref) = (mean(got), mean(&reference));
    for c in 0..3 {
        assert!((m_got[c] / m_ref[c] - 1.0).abs() < 0.005, "channel {c}: mean {} vs Mitsuba's {}", m_got[c], m_ref[c]);
    }
    let e = rel_mse(&blocks(got, w as usize, 4), &blocks(&reference, w as usize, 4));
    eprintln!("light-traced Cornell vs Mitsuba: mean {m_got} vs {m_ref}, 4×4-block relative MSE {e}");
    assert!(e < 2e-3, "block relative MSE {e}");
    let seen = film.stats.get(Stat::LightPathsSeen).unwrap();
    assert!(seen > 0.5 && seen <= 1.0, "the Cornell light faces the camera: {seen}");
    assert_eq!(film.stats.get(Stat::LensHits), Some(0.0), "a pinhole is never hit");
}

/// pbrt-v4's point light at the centre of a diffuse sphere of reflectance ½: radiance 1
/// everywhere inside (`tests/path.rs`), here from the light's side.
#[test]
fn point_light_in_a_diffuse_sphere_gives_radiance_one() {
    let mut scene = Scene::default();
    let m = scene.add_material(matte("inside", Vec3::splat(0.5)));
    let sphere = Shape::Sphere { center: Vec3::ZERO, radius: 2.0 };
    scene.add_object("sphere", Geometry::Shape(sphere), Transform::IDENTITY, m);
    scene.lights.push(Light::Point {
        position: Vec3::ZERO,
        color: Vec3::ONE,
        intensity: 4.0,
        attenuation: Attenuation::INVERSE_SQUARE,
        range: f32::INFINITY,
    });
    scene.cameras.push(camera(Vec3::new(0.3, -0.2, 0.5), Vec3::new(1.0, 0.4, -1.0)));
    let film = render(&scene, &light_trace(40, 30, 16, 64)).unwrap();
    let got = mean(film.color.pixels()).x;
    assert!((got - 1.0).abs() < 0.025, "mean radiance {got}");
}

/// The still life's point light, up and to the right.
fn lamp() -> Vec<Light> {
    vec![Light::Point {
        position: Vec3::new(1.0, 3.0, 2.0),
        color: Vec3::ONE,
        intensity: 6.0,
        attenuation: Attenuation::INVERSE_SQUARE,
        range: f32::INFINITY,
    }]
}

/// A smooth-shaded sphere mesh (shading normals differ from the facets'), a floor and a box,
/// lit by `lights`, seen from above and in front.
fn still_life(lights: Vec<Light>) -> Scene {
    let mut scene = Scene::default();
    let floor = scene.add_material(matte("floor", Vec3::new(0.7, 0.6, 0.5)));
    let ball = scene.add_material(Material {
        specular: Vec3::splat(0.3),
        shininess: 20.0,
        ..matte("ball", Vec3::new(0.3, 0.5, 0.7))
    });
    // A finite floor: directional light and the environment reach the scene's bounds only
    // (an infinite plane is lit by them beyond its size in the backward tracers only).
    let quad = Shape::Quad { corner: Vec3::new(-4.0, 0.0, 4.0), edge_u: Vec3::X * 8.0, edge_v: Vec3::Z * -8.0 };
    scene.add_object("floor", Geometry::Shape(quad), Transform::IDENTITY, floor);
    let mut mesh = Shape::Sphere { center: Vec3::new(-0.5, 0.7, 0.0), radius: 0.7 }.tessellate();
    mesh.normals = None;
    mesh.compute_normals();
    let mesh = scene.add_mesh(mesh);
    scene.add_object("ball", Geometry::Mesh(mesh), Transform::IDENTITY, ball);
    let cube = Shape::Cuboid { min: Vec3::new(0.4, 0.0, -0.6), max: Vec3::new(1.2, 0.8, 0.2) };
    scene.add_object("box", Geometry::Shape(cube), Transform::IDENTITY, floor);
    scene.lights = lights;
    scene.cameras.push(camera(Vec3::new(0.0, 2.2, 4.0), Vec3::new(0.0, 0.4, 0.0)));
    scene
}

/// Light tracing and path tracing agree on `scene` (means within `mean_tol`, 8 × 8 blocks
/// within a relative MSE of `block_tol`).
fn agree(scene: &Scene, lt: &RenderSettings, pt: &RenderSettings, mean_tol: f32, block_tol: f32, what: &str) {
    let (a, b) = (render(scene, lt).unwrap(), render(scene, pt).unwrap());
    let w = lt.film.width as usize;
    let (ma, mb) = (mean(a.color.pixels()), mean(b.color.pixels()));
    let e = rel_mse(&blocks(a.color.pixels(), w, 8), &blocks(b.color.pixels(), w, 8));
    eprintln!("{what}: light tracer mean {ma}, path tracer {mb}, block relative MSE {e}");
    for c in 0..3 {
        assert!((ma[c] / mb[c] - 1.0).abs() < mean_tol, "{what}: channel {c}: {} vs {}", ma[c], mb[c]);
    }
    assert!(e < block_tol, "{what}: block relative MSE {e}");
}

#[test]
fn delta_and_infinite_lights_agree_with_the_path_tracer() {
    let lights = vec![
        Light::Directional { direction: Vec3::new(-0.4, -1.0, -0.3).normalize(), color: Vec3::ONE, intensity: 0.6 },
        Light::Spot {
            position: Vec3::new(1.5, 2.5, 1.5),
            direction: (Vec3::new(0.0, 0.3, 0.0) - Vec3::new(1.5, 2.5, 1.5)).normalize(),
            inner_angle: 0.3,
            outer_angle: 0.6,
            color: Vec3::new(1.0, 0.8, 0.5),
            intensity: 3.0,
            attenuation: Attenuation::INVERSE_SQUARE,
            range: f32::INFINITY,
        },
    ];
    let scene = still_life(lights);
    let (w, h) = (64, 48);
    agree(&scene, &light_trace(w, h, 128, 3), &path(w, h, 256, 3), 0.01, 2e-3, "directional + spot");
}

#[test]
fn the_environment_lights_as_in_the_path_tracer() {
    let text = r#"
[[camera]]
eye = [0, 2.2, 4]
look_at = [0, 0.4, 0]
fov_deg = 40
[environment]
map = { pattern = "checker", size = 64, cells = 4, colors = [[1.0, 0.9, 0.8], [0.2, 0.3, 0.6]] }
[[material]]
name = "white"
diffuse = 0.7
ambient = 0
specular = 0
[[object]]
shape = "quad"
material = "white"
corner = [-4, 0, 4]
edge_u = [8, 0, 0]
edge_v = [0, 0, -8]
[[object]]
shape = "sphere"
material = "white"
center = [0, 0.6, 0]
radius = 0.6
"#;
    let loaded = lambert::load_scene_str(text, "env.toml".as_ref()).unwrap();
    let (w, h) = (64, 48);
    // Most of the environment's rays from the disk around the scene miss it: more paths.
    agree(&loaded.scene, &light_trace(w, h, 512, 2), &path(w, h, 256, 2), 0.01, 2e-3, "environment");
}

/// A thin lens: the light tracer joins each vertex to a point of the lens, and the chance that
/// a path traced forward enters the lens grows with its area.
#[test]
fn a_thin_lens_blurs_as_in_the_path_tracer_and_is_hit_in_proportion_to_its_area() {
    let lights = lamp();
    let mut scene = still_life(lights);
    let (w, h) = (64, 48);
    let hits = |scene: &mut Scene, radius: f32| {
        scene.cameras[0].lens = Some(lambert::ThinLens { aperture_radius: radius, focal_distance: 4.3 });
        render(scene, &light_trace(w, h, 4, 1)).unwrap().stats.get(Stat::LensHits).unwrap()
    };
    let (small, big) = (hits(&mut scene, 0.02), hits(&mut scene, 0.04));
    eprintln!("expected lens hits per light path: aperture 0.02 → {small:e}, 0.04 → {big:e}");
    assert!(small > 0.0 && (big / small / 4.0 - 1.0).abs() < 0.05, "{small} {big}");
    scene.cameras[0].lens = Some(lambert::ThinLens { aperture_radius: 0.15, focal_distance: 3.0 });
    agree(&scene, &light_trace(w, h, 128, 2), &path(w, h, 256, 2), 0.01, 2e-3, "thin lens");
}

/// A wide filter spreads each splat over the pixels within its radius, normalised, so the
/// image agrees with the path tracer's filtered one.
#[test]
fn filters_spread_splats_as_the_path_tracer_weighs_samples() {
    let lights = lamp();
    let scene = still_life(lights);
    let (w, h) = (64, 48);
    let (mut lt, mut pt) = (light_trace(w, h, 128, 1), path(w, h, 256, 1));
    for s in [&mut lt, &mut pt] {
        s.set("filter", "gaussian").unwrap();
    }
    agree(&scene, &lt, &pt, 0.01, 2e-3, "gaussian filter");
}

/// The same image for any thread count, a crop is the window of the whole image, and a
/// time-limited render that reaches every sample equals the one-pass render; the outputs other
/// than colour are the camera rays' (as the path tracer's); `variance` is refused.
#[test]
fn threads_crops_and_passes_do_not_change_the_image() {
    let lights = lamp();
    let mut scene = still_life(lights);
    scene.background = Vec3::new(0.1, 0.2, 0.3);
    let (w, h) = (48, 32);
    let mut s = light_trace(w, h, 4, 2);
    s.film.aovs = vec![Aov::Depth, Aov::ObjectId];
    s.threads = 1;
    let one = render(&scene, &s).unwrap();
    s.threads = 3;
    let three = render(&scene, &s).unwrap();
    assert!(one.color.pixels() == three.color.pixels(), "thread count changed the image");
    let crop = s.clone().with("crop", vec![13u32, 7, 20, 11]).unwrap();
    let part = render(&scene, &crop).unwrap();
    for y in 0..11 {
        for x in 0..20 {
            assert_eq!(part.color.get(x, y), one.color.get(x + 13, y + 7), "crop pixel {x},{y}");
        }
    }
    let mut timed = s.clone();
    timed.sampling.pattern = SamplePattern::Sobol;
    timed.sampling.time_limit = 1e4;
    let mut fixed = timed.clone();
    fixed.sampling.time_limit = 0.0;
    assert!(render(&scene, &timed).unwrap().color.pixels() == render(&scene, &fixed).unwrap().color.pixels());
    // The background where camera rays escape, and the path tracer's depth and ids.
    assert_eq!(*one.color.get(0, 0), Vec3::new(0.1, 0.2, 0.3), "the sky corner shows the background");
    let mut p = s.clone();
    p.renderer = Renderer::Path;
    let traced = render(&scene, &p).unwrap();
    for aov in [Aov::Depth, Aov::ObjectId] {
        assert!(one.aov(aov) == traced.aov(aov), "{aov:?} differs from the path tracer's");
    }
    s.film.aovs = vec![Aov::Variance];
    let e = render(&scene, &s).unwrap_err().to_string();
    assert!(e.contains("variance") && e.contains("path"), "{e}");
}

/// An orthographic camera's importance (1 / pixel area, no distance falloff).
#[test]
fn orthographic_cameras_see_what_the_path_tracer_sees() {
    let lights = vec![Light::Directional {
        direction: Vec3::new(-0.4, -1.0, -0.3).normalize(),
        color: Vec3::ONE,
        intensity: 0.8,
    }];
    let mut scene = still_life(lights);
    scene.cameras[0] = lambert::Camera::look_at(
        Vec3::new(0.0, 2.2, 4.0),
        Vec3::new(0.0, 0.4, 0.0),
        Vec3::Y,
        Projection::Orthographic { half_height: 1.5, near: 0.1, far: 20.0 },
    )
    .unwrap();
    let (w, h) = (64, 48);
    agree(&scene, &light_trace(w, h, 128, 2), &path(w, h, 256, 2), 0.01, 2e-3, "orthographic");
}
