//! The path tracer and the distributed ray tracer's area lights and glossy lobes, on
//! analytic scenes: the furnace, a point light in a diffuse sphere (pbrt-v4's case), the
//! penumbra of a disk light behind an edge, and glossiness tending to the mirror.

mod common;

use common::{camera, matte, render, rt};
use lambert::{
    Attenuation, Geometry, Light, Material, Mesh, Projection, RenderSettings, Renderer, SamplePattern, Scene, Shape,
    Transform, Vec3,
};

fn path(w: u32, h: u32, spp: u32, depth: u32) -> RenderSettings {
    let mut s = rt(w, h);
    s.renderer = Renderer::Path;
    s.sampling.spp = spp;
    s.sampling.pattern = SamplePattern::Stratified;
    s.trace.max_depth = depth;
    s
}

fn mean(c: &[Vec3]) -> Vec3 {
    c.iter().copied().sum::<Vec3>() / c.len() as f32
}

/// A sphere mesh of radius 1 at the origin whose triangles face inwards.
fn inward_sphere() -> Mesh {
    let mut m = Shape::Sphere { center: Vec3::ZERO, radius: 1.0 }.tessellate();
    for t in &mut m.indices {
        t.swap(1, 2);
    }
    m.normals = None;
    m.compute_normals();
    m
}

/// Inside a closed diffuse enclosure of reflectance ρ that emits L_e everywhere, the radiance
/// is L_e (1 + ρ + ρ² + …) = L_e / (1 − ρ) in every direction.
#[test]
fn furnace_returns_the_emission_over_one_minus_the_albedo() {
    for (rho, le) in [(0.5f32, 0.5f32), (0.8, 0.2)] {
        let mut scene = Scene::default();
        let mesh = scene.add_mesh(inward_sphere());
        let m = scene.add_material(Material { emission: Vec3::splat(le), ..matte("wall", Vec3::splat(rho)) });
        scene.add_object("enclosure", Geometry::Mesh(mesh), Transform::IDENTITY, m);
        scene.lights.push(Light::Area { object: 0 });
        scene.cameras.push(camera(Vec3::new(0.0, 0.0, 0.3), Vec3::new(0.3, 0.1, -1.0)));
        let film = render(&scene, &path(32, 24, 16, 64)).unwrap();
        let got = mean(film.color.pixels());
        let expected = le / (1.0 - rho);
        assert!((got.x - expected).abs() < 0.02 * expected, "ρ {rho}: {got} vs {expected}");
        assert!(got.x == got.y && got.y == got.z, "grey stays grey: {got}");
    }
}

/// pbrt-v4's analytic case: a point light of intensity I at the centre of a diffuse sphere of
/// radius r and reflectance ½ gives radiance (ρ I / r²) / (1 − ρ) = I / r² everywhere on its
/// inside (Lambert's intensity units: see `Light`), here 1.
#[test]
fn point_light_in_a_diffuse_sphere_gives_radiance_one() {
    let mut scene = Scene::default();
    let m = scene.add_material(matte("inside", Vec3::splat(0.5)));
    scene.add_object(
        "sphere",
        Geometry::Shape(Shape::Sphere { center: Vec3::ZERO, radius: 2.0 }),
        Transform::IDENTITY,
        m,
    );
    scene.lights.push(Light::Point {
        position: Vec3::ZERO,
        color: Vec3::ONE,
        intensity: 4.0,
        attenuation: Attenuation::INVERSE_SQUARE,
        range: f32::INFINITY,
    });
    scene.cameras.push(camera(Vec3::new(0.3, -0.2, 0.5), Vec3::new(1.0, 0.4, -1.0)));
    let film = render(&scene, &path(40, 30, 16, 64)).unwrap();
    let got = mean(film.color.pixels()).x;
    assert!((got - 1.0).abs() < 0.025, "mean radiance {got}");
}

/// Direct lighting from delta lights is the same in the path tracer (depth 0) and the
/// Whitted tracer on a diffuse scene: the intensity units agree.
#[test]
fn direct_light_agrees_with_the_whitted_tracer() {
    let mut scene = Scene::default();
    let m = scene.add_material(matte("floor", Vec3::new(0.7, 0.5, 0.3)));
    let ball = scene.add_material(matte("ball", Vec3::splat(0.6)));
    let plane = Shape::Plane { point: Vec3::ZERO, normal: Vec3::Y, size: 10.0 };
    scene.add_object("floor", Geometry::Shape(plane), Transform::IDENTITY, m);
    let sphere = Shape::Sphere { center: Vec3::new(0.0, 0.6, 0.0), radius: 0.6 };
    scene.add_object("ball", Geometry::Shape(sphere), Transform::IDENTITY, ball);
    scene.lights.push(Light::Directional {
        direction: Vec3::new(-0.3, -1.0, -0.4).normalize(),
        color: Vec3::ONE,
        intensity: 0.9,
    });
    scene.lights.push(Light::Point {
        position: Vec3::new(1.0, 2.0, 1.0),
        color: Vec3::new(1.0, 0.8, 0.6),
        intensity: 2.0,
        attenuation: Attenuation::INVERSE_SQUARE,
        range: f32::INFINITY,
    });
    scene.cameras.push(camera(Vec3::new(0.0, 2.0, 4.0), Vec3::new(0.0, 0.4, 0.0)));
    let whitted = render(&scene, &rt(64, 48)).unwrap();
    let mut p = path(64, 48, 1, 0);
    p.sampling.pattern = SamplePattern::RotatedGrid;
    let traced = render(&scene, &p).unwrap();
    let worst = whitted
        .color
        .pixels()
        .iter()
        .zip(traced.color.pixels())
        .map(|(a, b)| (*a - *b).abs().max_element())
        .fold(0.0, f32::max);
    assert!(worst < 1e-4, "largest difference {worst}");
}

/// A disk light of radius R at height H behind an occluder edge at height h casts a penumbra
/// 2 R h / (H − h) wide on the floor; across it the lit fraction is the part of the disk on
/// one side of the edge's shadow line, which the rendered profile follows.
#[test]
fn disk_light_penumbra_matches_the_geometric_prediction() {
    let (r, big_h, h) = (0.5f32, 4.0f32, 1.0f32);
    let mut scene = Scene::default();
    let floor = scene.add_material(matte("floor", Vec3::ONE));
    let black = scene.add_material(matte("occluder", Vec3::ZERO));
    let lamp = scene.add_material(Material { emission: Vec3::splat(10.0), ..matte("lamp", Vec3::ZERO) });
    let size = 40.0;
    scene.add_object(
        "floor",
        Geometry::Shape(Shape::Plane { point: Vec3::ZERO, normal: Vec3::Y, size }),
        Transform::IDENTITY,
        floor,
    );
    // The occluder covers x < 0 at height h (a quad facing up).
    let occluder = Shape::Quad {
        corner: Vec3::new(-20.0, h, 20.0),
        edge_u: Vec3::new(20.0, 0.0, 0.0),
        edge_v: Vec3::new(0.0, 0.0, -40.0),
    };
    scene.add_object("occluder", Geometry::Shape(occluder), Transform::IDENTITY, black);
    let disk = Shape::Disk { center: Vec3::new(0.0, big_h, 0.0), normal: -Vec3::Y, radius: r };
    scene.add_object("lamp", Geometry::Shape(disk), Transform::IDENTITY, lamp);
    scene.lights.push(Light::Area { object: 2 });
    // Looking straight down at the floor between the occluder and the floor (orthographic).
    let w = 2.0 * r * h / (big_h - h);
    let half = 1.5 * w;
    let mut cam = lambert::Camera::look_at(
        Vec3::new(0.0, 0.5, 0.0),
        Vec3::ZERO,
        -Vec3::Z,
        Projection::Orthographic { half_height: half / 4.0, near: 0.01, far: 10.0 },
    )
    .unwrap();
    cam.name = "down".into();
    scene.cameras.push(cam);
    let (width, height) = (128u32, 32u32);
    let mut s = rt(width, height);
    s.sampling.spp = 64;
    s.sampling.pattern = SamplePattern::Stratified;
    let film = render(&scene, &s).unwrap();
    // The profile along x (image columns), averaged over the rows, normalized by the lit side.
    let profile: Vec<f32> = (0..width as usize)
        .map(|x| {
            (0..height as usize).map(|y| film.color.pixels()[y * width as usize + x].x).sum::<f32>() / height as f32
        })
        .collect();
    let lit = profile[width as usize - 4..].iter().sum::<f32>() / 4.0;
    assert!(lit > 0.0);
    // The disk's visible fraction for a floor point at x: the part beyond the line
    // X = x (1 − H/h) on the light's plane, i.e. of a unit disk beyond c = −x (H/h − 1)/R.
    let fraction = |x: f32| {
        let c = (-x * (big_h / h - 1.0) / r).clamp(-1.0, 1.0);
        (c.acos() - c * (1.0 - c * c).sqrt()) / std::f32::consts::PI
    };
    let x_of = |col: usize| (col as f32 + 0.5) / width as f32 * 2.0 * half - half;
    let mut err2 = 0.0;
    for (col, &v) in profile.iter().enumerate() {
        // (The irradiance falls off a little across the penumbra as cos θ cos θ' / d²: ignored
        // at this distance, under 1 %.)
        let e = v / lit - fraction(x_of(col));
        err2 += e * e;
    }
    let rms = (err2 / width as f32).sqrt();
    assert!(rms < 0.03, "profile RMS error {rms}");
    // The measured 10–90 % width against the prediction's.
    let cross = |level: f32| {
        let k = profile.iter().position(|&v| v / lit >= level).unwrap();
        x_of(k)
    };
    let measured = cross(0.9) - cross(0.1);
    let c10 = (1..1000).map(|i| i as f32 / 1000.0 * w - w / 2.0).find(|&x| fraction(x) >= 0.1).unwrap();
    let c90 = (1..1000).map(|i| i as f32 / 1000.0 * w - w / 2.0).find(|&x| fraction(x) >= 0.9).unwrap();
    let predicted = c90 - c10;
    assert!((measured - predicted).abs() < 0.1 * predicted, "10–90 % width {measured} vs {predicted}");
}

/// Glossiness spreads reflections about the mirror direction; as it tends to 0 the image tends
/// to the mirror's (Whitted's), and glossiness 0 is exactly it.
#[test]
fn glossiness_tends_to_the_whitted_mirror() {
    let render_with = |g: f32| {
        let mut scene = Scene::default();
        let mirror =
            scene.add_material(Material { reflectivity: 0.9, glossiness: g, ..matte("mirror", Vec3::splat(0.05)) });
        let red = scene.add_material(matte("red", Vec3::new(0.9, 0.1, 0.1)));
        let plane = Shape::Plane { point: Vec3::ZERO, normal: Vec3::Y, size: 10.0 };
        scene.add_object("floor", Geometry::Shape(plane), Transform::IDENTITY, mirror);
        let ball = Shape::Sphere { center: Vec3::new(0.0, 0.5, 0.0), radius: 0.5 };
        scene.add_object("ball", Geometry::Shape(ball), Transform::IDENTITY, red);
        scene.lights.push(Light::Directional {
            direction: Vec3::new(0.2, -1.0, -0.3).normalize(),
            color: Vec3::ONE,
            intensity: 1.0,
        });
        scene.background = Vec3::splat(0.3);
        scene.cameras.push(camera(Vec3::new(0.0, 1.0, 3.0), Vec3::new(0.0, 0.2, 0.0)));
        let mut s = rt(64, 48);
        s.sampling.spp = 16;
        s.sampling.pattern = SamplePattern::Stratified;
        render(&scene, &s).unwrap().color.pixels().to_vec()
    };
    let mirror = render_with(0.0);
    let diff = |g: f32| {
        let im = render_with(g);
        (im.iter().zip(&mirror).map(|(a, b)| (*a - *b).length_squared()).sum::<f32>() / im.len() as f32).sqrt()
    };
    let (near, mid, far) = (diff(0.002), diff(0.05), diff(0.3));
    assert!(near < 0.01, "glossiness 0.002 differs from the mirror by RMS {near}");
    assert!(near < mid && mid < far, "blur grows with glossiness: {near} {mid} {far}");
    assert!(far > 0.02, "glossiness 0.3 must blur visibly: {far}");
}

/// Mitsuba's Cornell box (its OBJ export and camera: `scenes/cornell_mitsuba.toml`) path
/// traced converges to Mitsuba 3's own render: the mean colour agrees within 0.5 % per channel
/// (no bias in the lights, materials or depth counting; measured 0.03 %) and the relative MSE,
/// Σ (a − b)² / (b² + 0.01) over pixels and channels, stays within what 256 spp of noise
/// leaves (measured 5.4·10⁻⁴; bound 2·10⁻³).
#[test]
fn cornell_box_converges_to_mitsuba() {
    let (w, h, reference) = common::mitsuba_cornell_reference();
    let loaded =
        lambert::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/cornell_mitsuba.toml").as_ref()).unwrap();
    let mut s = loaded.settings.clone();
    (s.film.width, s.film.height) = (w, h);
    s.sampling.spp = 256;
    s.sampling.pattern = SamplePattern::Stratified;
    let film = lambert::render(&lambert::Prepared::new(loaded.scene).unwrap(), &s).unwrap();
    let got = film.color.pixels();
    let (m_got, m_ref) = (mean(got), mean(&reference));
    for c in 0..3 {
        assert!((m_got[c] / m_ref[c] - 1.0).abs() < 0.005, "channel {c}: mean {} vs Mitsuba's {}", m_got[c], m_ref[c]);
    }
    let rel_mse = got
        .iter()
        .zip(&reference)
        .map(|(a, b)| ((*a - *b) * (*a - *b) / (*b * *b + Vec3::splat(0.01))).element_sum())
        .sum::<f32>()
        / (3 * got.len()) as f32;
    eprintln!("Cornell vs Mitsuba: mean {m_got} vs {m_ref}, relative MSE {rel_mse}");
    assert!(rel_mse < 2e-3, "relative MSE {rel_mse}");
}

/// A model file rendered on its own lights the scene with its emissive surfaces: the Cornell
/// box OBJ's `Ke 17 12 4` ceiling quad becomes the one (area) light, instead of the automatic
/// rig, and every renderer sees the box lit by it.
#[test]
fn model_files_make_their_emissive_objects_area_lights() {
    let path =
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/assets/scenes/cornell-box/mcguire/CornellBox-Original.obj");
    let loaded = lambert::load(path.as_ref()).unwrap();
    let areas: Vec<u32> = loaded
        .scene
        .lights
        .iter()
        .filter_map(|l| if let Light::Area { object } = l { Some(*object) } else { None })
        .collect();
    assert_eq!(
        areas.len(),
        loaded.scene.lights.len(),
        "no automatic rig next to the area light: {:?}",
        loaded.scene.lights
    );
    assert_eq!(areas.len(), 1);
    let light = &loaded.scene.objects[areas[0] as usize];
    assert_eq!(loaded.scene.materials[light.material as usize].emission, Vec3::new(17.0, 12.0, 4.0));
    let prepared = lambert::Prepared::new(loaded.scene).unwrap();
    for renderer in [Renderer::Raster, Renderer::Raytrace, Renderer::Path] {
        let mut s = loaded.settings.clone();
        s.renderer = renderer;
        (s.film.width, s.film.height, s.sampling.spp) = (48, 48, 4);
        let film = lambert::render(&prepared, &s).unwrap();
        let lit = film.color.pixels().iter().filter(|c| c.max_element() > 0.05).count();
        assert!(lit > film.color.pixels().len() / 8, "{renderer:?}: {lit} lit pixels");
    }
}
