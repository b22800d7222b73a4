//! Ray tracer integration tests: optics through real geometry, closed-form shading,
//! agreement with the rasterizer (colour and AOVs), shadow acne and light leaks, mirrors,
//! nested glass, bounding volumes and accelerators (determinism: tests/determinism.rs).

mod common;
use common::{camera, ids, matte, mesh_object, rt, scalar, vector};

use lambert::raycast::{TraceScene, TraceStats};
use lambert::shading::optics::{critical_sine, refract};
use lambert::{AccelKind, BoundingVolumeKind};
use lambert::{Aov, RenderSettings, Renderer};
use lambert::{Attenuation, Geometry, Light, Material, Scene};
use lambert::{Camera, Projection};
use lambert::{Ray, Shape};
use lambert::{Transform, Vec3};

#[test]
fn snell_round_trip_through_a_glass_slab_keeps_the_direction() {
    // A slab 0 ≤ y ≤ 1 (an analytic box), traced with the trace scene and refracted at both
    // faces with the notes' formula.
    let mut scene = Scene::default();
    let m = scene.add_material(Material::default());
    let slab = Shape::Cuboid { min: Vec3::new(-50.0, 0.0, -50.0), max: Vec3::new(50.0, 1.0, 50.0) };
    scene.add_object("slab", Geometry::Shape(slab), Transform::IDENTITY, m);
    let ts = TraceScene::build(std::sync::Arc::new(scene.clone()), AccelKind::Bvh, BoundingVolumeKind::None);
    let mut stats = TraceStats::default();
    for deg in [0.0f32, 15.0, 30.0, 45.0, 60.0, 75.0] {
        let a = deg.to_radians();
        let v = Vec3::new(a.sin(), -a.cos(), 0.0);
        let ray = Ray::new(Vec3::new(0.0, 3.0, 0.0), v);
        let h1 = ts.intersect(&ray, 0.0, f32::INFINITY, &mut stats).unwrap();
        assert!(!h1.is_back_face(v));
        let t1 = refract(v, h1.geometric_normal, 1.0, 1.5).unwrap();
        let inside = Ray::new(h1.offset_origin(t1), t1);
        let h2 = ts.intersect(&inside, 0.0, f32::INFINITY, &mut stats).unwrap();
        assert!(h2.is_back_face(t1), "leaves through the back of the bottom face");
        let t2 = refract(t1, -h2.geometric_normal, 1.5, 1.0).unwrap();
        assert!((t2 - v).length() < 1e-5, "{deg}°: {t2} vs {v}");
        // Displaced sideways, as the slab geometry predicts: Δx = tan(θt) · thickness.
        let theta_t = (a.sin() / 1.5).asin();
        let slack = 3.0 * (h1.offset() + h2.offset());
        assert!(((h2.point.x - h1.point.x) - theta_t.tan()).abs() < slack);
    }
}

#[test]
fn total_internal_reflection_occurs_exactly_beyond_the_critical_angle() {
    let crit = critical_sine(1.5, 1.0).unwrap().asin();
    for k in (-20..=20).filter(|k| *k != 0) {
        let a = crit + k as f32 * 1e-3;
        let v = Vec3::new(a.sin(), a.cos(), 0.0); // inside glass, going up to the surface y = 0
        let t = refract(v, -Vec3::Y, 1.5, 1.0);
        assert_eq!(t.is_none(), k > 0, "{} rad from the critical angle", k as f32 * 1e-3);
        if let Some(t) = t {
            assert!((1.5 * a.sin() - t.x).abs() < 1e-4, "Snell: n1 sin i = n2 sin t");
        }
    }
}

/// Pixel rays of the test camera through the pixel centre, as the rasterizer's projection
/// defines them (inverse of clip_from_world).
fn pixel_ray(cam: &Camera, w: u32, h: u32, x: u32, y: u32) -> (Vec3, Vec3) {
    let inv = cam.clip_from_world(w as f32 / h as f32).inverse();
    let nx = (x as f32 + 0.5) / w as f32 * 2.0 - 1.0;
    let ny = 1.0 - (y as f32 + 0.5) / h as f32 * 2.0;
    let near = inv.project_point3(Vec3::new(nx, ny, -1.0));
    let far = inv.project_point3(Vec3::new(nx, ny, 1.0));
    (cam.eye(), (far - near).normalize())
}

#[test]
fn analytic_lambert_sphere_matches_the_closed_form_per_pixel() {
    let (w, h) = (96, 72);
    let mut scene = Scene::default();
    let m = scene.add_material(matte("m", Vec3::new(0.8, 0.6, 0.4)));
    let (c, r) = (Vec3::new(0.2, -0.1, -4.0), 1.2);
    scene.add_object("ball", Geometry::Shape(Shape::Sphere { center: c, radius: r }), Transform::IDENTITY, m);
    let dir = Vec3::new(-0.6, -0.5, -0.4).normalize();
    scene.lights.push(Light::Directional { direction: dir, color: Vec3::ONE, intensity: 1.3 });
    scene.cameras.push(camera(Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0)));
    let film = common::render(&scene, &rt(w, h)).unwrap();
    let (mut checked, mut bad) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            let (o, d) = pixel_ray(&scene.cameras[0], w, h, x, y);
            let dp = (c - o).as_dvec3();
            let dd = d.as_dvec3();
            let b = dd.dot(dp);
            let disc = b * b - (dp.length_squared() - (r as f64).powi(2));
            let got = film.color.get(x, y);
            if disc.abs() < 1e-3 {
                continue; // silhouette: either answer is right
            }
            checked += 1;
            let expected = if disc < 0.0 {
                Vec3::ZERO
            } else {
                let t = b - disc.sqrt();
                let n = ((o.as_dvec3() + dd * t) - c.as_dvec3()).normalize().as_vec3();
                Vec3::new(0.8, 0.6, 0.4) * 1.3 * n.dot(-dir).max(0.0)
            };
            if (got - expected).abs().max_element() > 1e-3 {
                bad += 1;
            }
        }
    }
    assert!(checked > 6000);
    assert_eq!(bad, 0, "pixels off the closed form (acne would show here)");
}

/// A scene both renderers draw the same way: meshes only, lit by ambient light and a
/// point light at the eye (so no shadow is visible), no mirrors.
fn agreement_scene() -> Scene {
    let mut scene = Scene::default();
    let eye = Vec3::new(0.5, 1.5, 6.0);
    let red = scene.add_material(Material::plastic("red", Vec3::new(0.8, 0.2, 0.1), 0.5, 40.0));
    let blue = scene.add_material(Material::plastic("blue", Vec3::new(0.1, 0.3, 0.8), 0.3, 20.0));
    let grey = scene.add_material(Material::diffuse("grey", Vec3::splat(0.6)));
    let sphere = Shape::Sphere { center: Vec3::ZERO, radius: 1.0 }.tessellate();
    mesh_object(&mut scene, "ball", sphere.clone(), Transform::translate(Vec3::new(-1.3, 0.8, 0.0)), red);
    let t = Transform::translate(Vec3::new(1.4, 0.7, -0.5)) * Transform::scale(Vec3::new(0.8, 0.7, 0.8)).unwrap();
    mesh_object(&mut scene, "ellipsoid", sphere, t, blue);
    let cube = Shape::Cuboid { min: Vec3::splat(-0.5), max: Vec3::splat(0.5) }.tessellate();
    let t = Transform::translate(Vec3::new(0.1, 0.5, -2.0)) * Transform::rotate_axis(Vec3::Y, 0.6).unwrap();
    mesh_object(&mut scene, "cube", cube, t, blue);
    let floor = Shape::Quad {
        corner: Vec3::new(-6.0, 0.0, 4.0),
        edge_u: Vec3::new(12.0, 0.0, 0.0),
        edge_v: Vec3::new(0.0, 0.0, -12.0),
    };
    mesh_object(&mut scene, "floor", floor.tessellate(), Transform::IDENTITY, grey);
    scene.lights.push(Light::Ambient { color: Vec3::ONE, intensity: 0.15 });
    scene.lights.push(Light::Point {
        position: eye,
        color: Vec3::ONE,
        intensity: 30.0,
        attenuation: Attenuation::INVERSE_SQUARE,
        range: f32::INFINITY,
    });
    scene.cameras.push(camera(eye, Vec3::new(0.0, 0.6, 0.0)));
    scene.background = Vec3::new(0.05, 0.05, 0.1);
    scene
}

/// Renders `scene` with both pipelines and checks colour and AOVs agree.
fn check_agreement(scene: &Scene, base: RenderSettings) {
    let (w, h) = (base.film.width, base.film.height);
    let aovs = vec![
        Aov::Depth,
        Aov::ZEye,
        Aov::Distance,
        Aov::ObjectId,
        Aov::PrimitiveId,
        Aov::MaterialId,
        Aov::NormalWorld,
        Aov::NormalCamera,
        Aov::Albedo,
    ];
    let raster = common::render(
        scene,
        &{
            let mut s = base.clone();
            s.film.aovs = aovs.clone();
            s
        }
        .with_renderer(Renderer::Raster),
    )
    .unwrap();
    let traced = common::render(scene, &{
        let mut s = base;
        s.film.aovs = aovs;
        s
    })
    .unwrap();
    let n = (w * h) as usize;
    let (mut sum, mut within) = (0.0f64, 0usize);
    for (a, b) in raster.color.pixels().iter().zip(traced.color.pixels()) {
        let d = (a.min(Vec3::ONE) - b.min(Vec3::ONE)).abs();
        sum += (d.x + d.y + d.z) as f64 / 3.0;
        within += (d.max_element() <= 2.0 / 255.0) as usize;
    }
    let mean = sum / n as f64;
    assert!(mean < 1.0 / 255.0, "mean abs difference {mean}");
    assert!(within as f64 >= 0.99 * n as f64, "{within} of {n} pixels within 2/255");
    // AOVs: the same definitions.
    let (ro, to) = (ids(&raster, Aov::ObjectId), ids(&traced, Aov::ObjectId));
    let (mut covered, mut same, mut depth_ok, mut vectors_ok, mut both) = (0, 0, 0, 0, 0);
    for i in 0..n {
        let (x, y) = ((i as u32) % w, (i as u32) / w);
        let (a, b) = (*ro.get(x, y), *to.get(x, y));
        if a != u32::MAX || b != u32::MAX {
            covered += 1;
            same += (a == b
                && ids(&raster, Aov::PrimitiveId).get(x, y) == ids(&traced, Aov::PrimitiveId).get(x, y)
                && ids(&raster, Aov::MaterialId).get(x, y) == ids(&traced, Aov::MaterialId).get(x, y))
                as usize;
        }
        if a != u32::MAX && a == b {
            both += 1;
            let dd = (scalar(&raster, Aov::Depth).get(x, y) - scalar(&traced, Aov::Depth).get(x, y)).abs();
            let dz = (scalar(&raster, Aov::ZEye).get(x, y) - scalar(&traced, Aov::ZEye).get(x, y)).abs();
            let dl = (scalar(&raster, Aov::Distance).get(x, y) - scalar(&traced, Aov::Distance).get(x, y)).abs();
            // z_eye and distance: the rasterizer interpolates positions from vertices snapped
            // to its subpixel grid, which at grazing angles moves them by up to ~10⁻³ relative.
            let tol = 1e-3 * scalar(&traced, Aov::Distance).get(x, y);
            depth_ok += (dd < 1e-4 && dz < tol && dl < tol) as usize;
            let dv = [Aov::NormalWorld, Aov::NormalCamera, Aov::Albedo]
                .map(|v| (*vector(&raster, v).get(x, y) - *vector(&traced, v).get(x, y)).abs().max_element());
            vectors_ok += (dv.iter().all(|d| *d < 1e-3)) as usize;
        }
    }
    assert!(same as f64 >= 0.99 * covered as f64, "ids equal on {same} of {covered}");
    assert_eq!(depth_ok, both, "depth within 1e-4 (z_eye, distance within 10⁻³ relative)");
    assert!(vectors_ok as f64 >= 0.99 * both as f64, "normals and albedo agree on {vectors_ok} of {both}");
    assert!(covered > n / 4, "{covered} of {n} pixels covered");
}

#[test]
fn ray_tracer_and_rasterizer_agree_pixel_for_pixel() {
    check_agreement(&agreement_scene(), rt(160, 120));
}

#[test]
fn ray_tracer_and_rasterizer_agree_with_supersampling_and_orthographic_cameras() {
    check_agreement(&agreement_scene(), {
        let mut s = rt(96, 72);
        s.sampling.spp = 4;
        s
    });
    let mut scene = agreement_scene();
    let eye = Vec3::new(0.5, 1.5, 6.0);
    scene.cameras[0] = Camera::look_at(
        eye,
        Vec3::new(0.0, 0.6, 0.0),
        Vec3::Y,
        Projection::Orthographic { half_height: 2.5, near: 0.5, far: 20.0 },
    )
    .unwrap();
    // A directional light along the view: nothing in view is shadowed.
    scene.lights[1] = Light::Directional {
        direction: (Vec3::new(0.0, 0.6, 0.0) - eye).normalize(),
        color: Vec3::ONE,
        intensity: 0.9,
    };
    check_agreement(&scene, rt(96, 72));
}

type AddFloor = Box<dyn Fn(&mut Scene, u32)>;

#[test]
fn no_shadow_acne_at_grazing_light() {
    // Floors as an infinite plane, a huge two-triangle mesh and a quad, lit at 86° from the
    // normal with nothing in between: every floor pixel is lit exactly as the closed form.
    let floors: [AddFloor; 3] = [
        Box::new(|s, m| {
            s.add_object(
                "plane",
                Geometry::Shape(Shape::Plane { point: Vec3::ZERO, normal: Vec3::Y, size: 100.0 }),
                Transform::IDENTITY,
                m,
            )
        }),
        Box::new(|s, m| {
            let q = Shape::Quad {
                corner: Vec3::new(-500.0, 0.0, 500.0),
                edge_u: Vec3::new(1000.0, 0.0, 0.0),
                edge_v: Vec3::new(0.0, 0.0, -1000.0),
            };
            mesh_object(s, "mesh floor", q.tessellate(), Transform::IDENTITY, m)
        }),
        Box::new(|s, m| {
            let q = Shape::Quad {
                corner: Vec3::new(-50.0, 0.0, 50.0),
                edge_u: Vec3::new(100.0, 0.0, 0.0),
                edge_v: Vec3::new(0.0, 0.0, -100.0),
            };
            s.add_object("quad", Geometry::Shape(q), Transform::IDENTITY, m)
        }),
    ];
    let a = 86f32.to_radians();
    let dir = -Vec3::new(a.sin(), a.cos(), 0.0);
    for (k, add) in floors.iter().enumerate() {
        let mut scene = Scene::default();
        let m = scene.add_material(matte("floor", Vec3::ONE));
        add(&mut scene, m);
        scene.lights.push(Light::Directional { direction: dir, color: Vec3::ONE, intensity: 1.0 });
        scene.cameras.push(camera(Vec3::new(0.0, 2.0, 5.0), Vec3::new(0.0, 0.0, -5.0)));
        let film = common::render(&scene, &{
            let mut s = rt(64, 48);
            s.film.aovs = vec![Aov::ObjectId];
            s
        })
        .unwrap();
        let expected = a.cos();
        let mut lit = 0;
        for (p, id) in film.color.pixels().iter().zip(ids(&film, Aov::ObjectId).pixels()) {
            if *id != u32::MAX {
                assert!((p.x - expected).abs() < 1e-4, "floor {k}: acne ({} vs {expected})", p.x);
                lit += 1;
            }
        }
        assert!(lit > 1000, "floor {k}");
    }
}

#[test]
fn no_light_leaks_into_closed_boxes() {
    // The camera inside a closed box (analytic, and as a mesh), the only light outside.
    // Single-sided walls face outward, so without shadow rays they would be lit as seen.
    for as_mesh in [false, true] {
        let mut scene = Scene::default();
        let m = scene.add_material(Material { double_sided: false, ..matte("wall", Vec3::ONE) });
        let bx = Shape::Cuboid { min: Vec3::splat(-1.0), max: Vec3::splat(1.0) };
        if as_mesh {
            mesh_object(&mut scene, "box", bx.tessellate(), Transform::IDENTITY, m);
        } else {
            scene.add_object("box", Geometry::Shape(bx), Transform::IDENTITY, m);
        }
        scene.lights.push(Light::Point {
            position: Vec3::new(0.3, 0.2, 1.5),
            color: Vec3::ONE,
            intensity: 10.0,
            attenuation: Attenuation::NONE,
            range: f32::INFINITY,
        });
        scene.lights.push(Light::Directional {
            direction: Vec3::new(0.1, -1.0, 0.2).normalize(),
            color: Vec3::ONE,
            intensity: 1.0,
        });
        let cam = Camera::look_at(
            Vec3::new(0.0, 0.0, 0.5),
            Vec3::new(0.0, 0.0, 1.5),
            Vec3::Y,
            Projection::Perspective { vfov_deg: 120.0, near: 0.01, far: 10.0 },
        )
        .unwrap();
        scene.cameras.push(cam);
        let film = common::render(&scene, &rt(48, 48)).unwrap();
        let brightest = film.color.pixels().iter().map(|p| p.max_element()).fold(0.0, f32::max);
        assert_eq!(brightest, 0.0, "light leaked into the box (mesh: {as_mesh})");
        // The same walls seen from outside are lit.
        scene.cameras[0] = camera(Vec3::new(0.5, 0.6, 4.0), Vec3::ZERO);
        let outside = common::render(&scene, &rt(48, 48)).unwrap();
        assert!(outside.color.pixels().iter().any(|p| p.x > 0.5));
    }
}

/// An 8 × 8 checkerboard of alternating quads in the plane z = `z`, facing `facing_z`;
/// white squares glow (ambient 1), black ones are black.
fn checkerboard(scene: &mut Scene, z: f32, facing_z: f32) {
    let white = scene.add_material(Material { ambient: Vec3::ONE, ..matte("white", Vec3::ZERO) });
    let black = scene.add_material(matte("black", Vec3::ZERO));
    for i in 0..8 {
        for j in 0..8 {
            let corner = Vec3::new(i as f32 - 4.0, j as f32 - 4.0, z);
            let (eu, ev) = if facing_z > 0.0 { (Vec3::X, Vec3::Y) } else { (Vec3::Y, Vec3::X) };
            let q = Shape::Quad { corner, edge_u: eu, edge_v: ev };
            scene.add_object(
                format!("square {i} {j}"),
                Geometry::Shape(q),
                Transform::IDENTITY,
                if (i + j) % 2 == 0 { white } else { black },
            );
        }
    }
}

#[test]
fn a_mirror_facing_a_checkerboard_reproduces_it() {
    // Mirror in z = −3 facing +z, board in z = +3 behind the camera: the camera sees the
    // board's mirror image, which is the same board placed at z = −9.
    let cam = camera(Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.0, 0.0, -1.0));
    let mut mirrored = Scene::default();
    checkerboard(&mut mirrored, 3.0, -1.0);
    let mirror = mirrored.add_material(Material { reflectivity: 1.0, ..matte("mirror", Vec3::ZERO) });
    let quad = Shape::Quad {
        corner: Vec3::new(-20.0, -20.0, -3.0),
        edge_u: Vec3::new(40.0, 0.0, 0.0),
        edge_v: Vec3::new(0.0, 40.0, 0.0),
    };
    mirrored.add_object("mirror", Geometry::Shape(quad), Transform::IDENTITY, mirror);
    mirrored.lights.push(Light::Ambient { color: Vec3::ONE, intensity: 1.0 });
    mirrored.cameras.push(cam.clone());
    let mut direct = Scene::default();
    checkerboard(&mut direct, -9.0, 1.0);
    direct.lights.push(Light::Ambient { color: Vec3::ONE, intensity: 1.0 });
    direct.cameras.push(cam);
    let (w, h) = (80, 60);
    let a = common::render(&mirrored, &rt(w, h)).unwrap();
    let b = common::render(&direct, &rt(w, h)).unwrap();
    let same =
        a.color.pixels().iter().zip(b.color.pixels()).filter(|(p, q)| (**p - **q).abs().max_element() < 1e-3).count();
    assert!(same as f32 >= 0.99 * (w * h) as f32, "{same} of {}", w * h);
    let white = b.color.pixels().iter().filter(|p| p.x > 0.5).count();
    assert!(white > 1000 && white < 3800, "the view shows both colours ({white} white)");
}

fn glass_scene(inner: Option<f32>, ior: f32) -> Scene {
    let mut scene = Scene::default();
    checkerboard(&mut scene, -6.0, 1.0);
    let glass = scene.add_material(Material { transparency: 1.0, ior, ..matte("glass", Vec3::ZERO) });
    scene.add_object(
        "glass",
        Geometry::Shape(Shape::Sphere { center: Vec3::new(0.0, 0.0, -3.0), radius: 1.0 }),
        Transform::IDENTITY,
        glass,
    );
    if let Some(inner_ior) = inner {
        let m = scene.add_material(Material { transparency: 1.0, ior: inner_ior, ..matte("inner", Vec3::ZERO) });
        scene.add_object(
            "inner",
            Geometry::Shape(Shape::Sphere { center: Vec3::new(0.1, 0.0, -3.0), radius: 0.5 }),
            Transform::IDENTITY,
            m,
        );
    }
    scene.lights.push(Light::Ambient { color: Vec3::ONE, intensity: 1.0 });
    scene.cameras.push(camera(Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0)));
    scene
}

fn render_settings(s: &Scene, settings: &RenderSettings) -> Vec<Vec3> {
    common::render(s, settings).unwrap().color.pixels().to_vec()
}

#[test]
fn index_matched_and_nested_glass() {
    let settings = {
        let mut s = rt(64, 48);
        s.trace.fresnel = false;
        s.trace.max_depth = 8;
        s
    };
    let board = {
        let mut s = glass_scene(None, 1.0);
        s.objects.pop();
        render_settings(&s, &settings)
    };
    // Glass of index 1 (and no Fresnel loss) is invisible.
    assert!(render_settings(&glass_scene(None, 1.0), &settings) == board);
    // Glass of index 1.5 bends the board.
    let single = render_settings(&glass_scene(None, 1.5), &settings);
    let differ = single.iter().zip(&board).filter(|(a, b)| (**a - **b).length() > 0.1).count();
    assert!(differ > 50, "{differ}");
    // A sphere of the same index nested inside is invisible only if the media are tracked
    // (entering it goes from 1.5 to 1.5, not from 1 to 1.5).
    let nested = render_settings(&glass_scene(Some(1.5), 1.5), &settings);
    let off = nested.iter().zip(&single).filter(|(a, b)| (**a - **b).length() > 1e-3).count();
    assert!(off <= 4, "{off} pixels differ");
    // And a nested sphere of another index is visible.
    let water = render_settings(&glass_scene(Some(1.0), 1.5), &settings);
    assert!(water.iter().zip(&single).filter(|(a, b)| (**a - **b).length() > 0.1).count() > 20);
    // Fresnel weighting changes the picture (reflections at grazing angles).
    let fresnel = render_settings(&glass_scene(None, 1.5), &{
        let mut s = settings.clone();
        s.trace.fresnel = true;
        s
    });
    assert!(fresnel != single);
}

fn busy_scene() -> Scene {
    let mut s = agreement_scene();
    let mirror =
        s.add_material(Material { reflectivity: 0.6, ..Material::plastic("mirror", Vec3::splat(0.2), 0.5, 60.0) });
    let glass = s.add_material(Material { transparency: 0.9, ior: 1.5, ..matte("glass", Vec3::splat(0.05)) });
    s.add_object(
        "mirror ball",
        Geometry::Shape(Shape::Sphere { center: Vec3::new(0.0, 0.5, 1.0), radius: 0.5 }),
        Transform::IDENTITY,
        mirror,
    );
    s.add_object(
        "glass box",
        Geometry::Shape(Shape::Cuboid { min: Vec3::new(-2.5, 0.01, 1.0), max: Vec3::new(-1.5, 1.5, 2.0) }),
        Transform::IDENTITY,
        glass,
    );
    s.add_object(
        "disk",
        Geometry::Shape(Shape::Disk {
            center: Vec3::new(2.0, 1.5, 0.5),
            normal: Vec3::new(0.0, 0.3, 1.0),
            radius: 0.6,
        }),
        Transform::IDENTITY,
        mirror,
    );
    s.add_object(
        "plane",
        Geometry::Shape(Shape::Plane { point: Vec3::new(0.0, 0.0, -6.0), normal: Vec3::Z, size: 10.0 }),
        Transform::IDENTITY,
        2,
    );
    s.lights.push(Light::Directional {
        direction: Vec3::new(-0.4, -1.0, -0.3).normalize(),
        color: Vec3::ONE,
        intensity: 0.8,
    });
    s
}

#[test]
fn accelerators_and_bounding_volumes_change_speed_not_pictures() {
    let s = busy_scene();
    let base = {
        let mut s = rt(48, 36);
        s.film.aovs = vec![Aov::ObjectId];
        s
    };
    let reference = common::render(&s, &{
        let mut s = base.clone();
        s.trace.accel = AccelKind::List;
        s
    })
    .unwrap();
    for accel in AccelKind::ALL {
        for bv in BoundingVolumeKind::ALL {
            let film = common::render(&s, &{
                let mut s = base.clone();
                s.trace.accel = accel;
                s.trace.bounding_volume = bv;
                s
            })
            .unwrap();
            let differ: Vec<(usize, f32)> = film
                .color
                .pixels()
                .iter()
                .zip(reference.color.pixels())
                .enumerate()
                .filter(|(_, (a, b))| a != b)
                .map(|(i, (a, b))| (i, (*a - *b).abs().max_element()))
                .collect();
            assert!(
                differ.is_empty(),
                "{accel:?} {bv:?}: {} pixels differ: {:?}",
                differ.len(),
                &differ[..differ.len().min(5)]
            );
            let saved = film.stats.get(lambert::Stat::VolumeRejects).expect("the ray tracer counts volume rejects");
            if bv != BoundingVolumeKind::None && accel == AccelKind::List {
                assert!(saved > 0.0, "{bv:?} saved no object test");
            }
        }
    }
}

#[test]
fn instances_share_one_mesh_accelerator() {
    let mut s = Scene::default();
    let m = s.add_material(Material::default());
    let id = s.add_mesh(Shape::Sphere { center: Vec3::ZERO, radius: 0.4 }.tessellate());
    for i in 0..10 {
        for j in 0..10 {
            let t = Transform::translate(Vec3::new(i as f32 - 4.5, j as f32 - 4.5, -10.0));
            s.add_object(format!("{i},{j}"), Geometry::Mesh(id), t, m);
        }
    }
    let one = {
        let mut s1 = s.clone();
        s1.objects.truncate(1);
        TraceScene::build(std::sync::Arc::new(s1.clone()), AccelKind::Bvh, BoundingVolumeKind::None).memory_bytes()
    };
    let all =
        TraceScene::build(std::sync::Arc::new(s.clone()), AccelKind::Bvh, BoundingVolumeKind::None).memory_bytes();
    assert!(all < one + 100 * 256, "100 instances cost {all} bytes, one {one}");
    // And every instance is hit where it is.
    let ts = TraceScene::build(std::sync::Arc::new(s.clone()), AccelKind::Bvh, BoundingVolumeKind::Obb);
    let mut stats = TraceStats::default();
    for (k, o) in s.objects.iter().enumerate() {
        let c = o.world_from_object.point(Vec3::ZERO);
        let h = ts.intersect(&Ray::new(c + Vec3::Z * 5.0, -Vec3::Z), 0.0, f32::INFINITY, &mut stats).unwrap();
        assert_eq!(h.object, k as u32);
        assert!((h.t - 4.6).abs() < 1e-3, "{}", h.t);
    }
}

#[test]
fn bounding_volumes_never_miss_what_the_object_hits() {
    // Property: for random rays, the nearest hit (object, t) with each bounding volume is
    // the one without; a volume that missed a hit of its object would change it.
    let mut s = Scene::default();
    let m = s.add_material(Material::default());
    let shapes = [
        Shape::Sphere { center: Vec3::new(-2.0, 0.3, 0.0), radius: 0.7 },
        Shape::Cuboid { min: Vec3::new(-0.5, -0.5, -0.5), max: Vec3::new(0.5, 0.2, 0.9) },
        Shape::Disk { center: Vec3::new(2.0, 0.0, 0.0), normal: Vec3::new(0.3, 1.0, 0.2), radius: 0.8 },
        Shape::Quad {
            corner: Vec3::new(0.0, 1.5, 0.0),
            edge_u: Vec3::new(1.0, 0.2, 0.0),
            edge_v: Vec3::new(0.0, 0.3, 1.0),
        },
    ];
    for (i, sh) in shapes.iter().enumerate() {
        let t = Transform::rotate_axis(Vec3::new(1.0, i as f32, 0.5), 0.3 * i as f32).unwrap();
        s.add_object(format!("shape {i}"), Geometry::Shape(*sh), t, m);
    }
    let id = s.add_mesh(Shape::Sphere { center: Vec3::ZERO, radius: 0.5 }.tessellate());
    let t = Transform::translate(Vec3::new(0.0, -1.5, 0.5)) * Transform::scale(Vec3::new(2.0, 0.5, 1.0)).unwrap();
    s.add_object("squashed mesh", Geometry::Mesh(id), t, m);
    let plain = TraceScene::build(std::sync::Arc::new(s.clone()), AccelKind::List, BoundingVolumeKind::None);
    let mut state = 12345u64;
    let mut next = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
    };
    let rays: Vec<Ray> = (0..20000)
        .map(|_| {
            let o = Vec3::new(next(), next(), next()) * 6.0;
            let target = Vec3::new(next() * 2.5, next() * 2.0, next() * 1.5);
            Ray::new(o, (target - o).normalize())
        })
        .collect();
    let mut st = TraceStats::default();
    let reference: Vec<Option<(u32, f32)>> =
        rays.iter().map(|r| plain.intersect(r, 0.0, f32::INFINITY, &mut st).map(|h| (h.object, h.t))).collect();
    let hits = reference.iter().flatten().count();
    assert!(hits > 4000, "{hits}");
    for kind in BoundingVolumeKind::ALL {
        let ts = TraceScene::build(std::sync::Arc::new(s.clone()), AccelKind::List, kind);
        let mut st = TraceStats::default();
        for (r, want) in rays.iter().zip(&reference) {
            let got = ts.intersect(r, 0.0, f32::INFINITY, &mut st).map(|h| (h.object, h.t));
            assert_eq!(got, *want, "{kind:?} changed the hit of {r:?}");
        }
        if kind != BoundingVolumeKind::None {
            assert!(st.volume_rejects > 0, "{kind:?} saved nothing");
        }
    }
}

#[test]
fn ray_tracer_settings_are_read_and_checked() {
    let mut s = RenderSettings::default();
    for a in ["renderer=raytrace", "accel=grid", "max_depth=3", "fresnel=false", "bounding_volume=obb"] {
        s.set_assignment(a).unwrap();
    }
    let t = s.trace;
    assert_eq!(
        (s.renderer, t.accel, t.max_depth, t.fresnel, t.bounding_volume),
        (Renderer::Raytrace, AccelKind::Grid, 3, false, BoundingVolumeKind::Obb)
    );
    for (bad, key) in [("max_depth=1000", "max_depth"), ("bounding_volume=cone", "cone"), ("accel=kd", "kd")] {
        let e = RenderSettings::default().set_assignment(bad).unwrap_err().to_string();
        assert!(e.contains(key), "{bad}: {e}");
    }
    // A missing camera is an error, not a panic.
    let scene = Scene { materials: vec![Material::default()], ..Default::default() };
    assert!(common::render(&scene, &rt(8, 8)).unwrap_err().to_string().contains("camera"));
}

#[test]
fn tile_packets_find_the_single_ray_hits() {
    // The busy scene (meshes, shapes, a plane, mirror and glass) plus rotated and scaled
    // instances, through a pinhole camera: each 4×4 tile of primary rays as one packet gives
    // the hits of ray-by-ray queries (object, primitive, t), with every bounding volume.
    use lambert::raycast::CameraRays;
    use lambert::raycast::{Spans, PACKET_SIZE as SIZE};
    let mut s = busy_scene();
    let m = s.add_material(Material::default());
    let id = s.add_mesh(Shape::Sphere { center: Vec3::ZERO, radius: 0.4 }.tessellate());
    for i in 0..4 {
        let t = Transform::translate(Vec3::new(i as f32 - 1.5, 2.2, -1.0))
            * Transform::rotate_axis(Vec3::new(1.0, 1.0, 0.0), 0.3 * i as f32).unwrap()
            * Transform::scale(Vec3::new(1.0 + 0.3 * i as f32, 1.0, 0.7)).unwrap();
        s.add_object(format!("instance {i}"), Geometry::Mesh(id), t, m);
    }
    let cam = &s.cameras[0];
    let (w, h) = (64, 48);
    let rays = CameraRays::new(cam, w, h);
    for bv in BoundingVolumeKind::ALL {
        let ts = TraceScene::build(std::sync::Arc::new(s.clone()), AccelKind::Bvh, bv);
        let (mut stats, mut single) = (TraceStats::default(), TraceStats::default());
        let (mut hits, mut packets) = (0, 0);
        for ty in (0..h).step_by(4) {
            for tx in (0..w).step_by(4) {
                let mut tile = Vec::new();
                let mut spans = Spans::uniform(0.0, 0.0);
                for (k, (x, y)) in (ty..ty + 4).flat_map(|y| (tx..tx + 4).map(move |x| (x, y))).enumerate() {
                    let (r, t0, t1) = rays.ray(x as f32 + 0.5, y as f32 + 0.5);
                    (spans.tmin[k], spans.tmax[k]) = (t0, t1);
                    tile.push(r);
                }
                let order: Vec<usize> = (0..SIZE).collect();
                let mut out = vec![None; SIZE];
                // Tiles whose rays straddle a direction sign cannot be frusta (the renderer
                // traces those ray by ray).
                if !ts.intersect_packet(&tile, &order, &spans, &mut out, &mut stats) {
                    continue;
                }
                packets += 1;
                for (k, r) in tile.iter().enumerate() {
                    let want = ts.intersect(r, spans.tmin[k], spans.tmax[k], &mut single);
                    let key = |h: &lambert::raycast::Hit| (h.object, h.primitive, h.t);
                    assert_eq!(want.as_ref().map(key), out[k].as_ref().map(key), "{bv:?} ray {r:?}");
                    hits += want.is_some() as usize;
                }
            }
        }
        assert!(packets * 10 > (w as usize / 4) * (h as usize / 4) * 8, "{bv:?}: only {packets} tiles were packets");
        assert!(hits > w as usize * h as usize / 4, "{bv:?}: only {hits} hits");
        assert!(
            stats.traversal.nodes_visited < single.traversal.nodes_visited,
            "{bv:?}: packets did not share node tests"
        );
    }
}

#[test]
fn the_ray_tree_is_bounded_at_any_depth() {
    // Two nested glass spheres: every hit reflects and refracts, so an unbounded tree at
    // max_depth = 64 would hold 2^64 rays. The weight cut-off keeps it small, and what it
    // leaves out is invisible: depth 64 looks like depth 20.
    let scene = glass_scene(Some(1.33), 1.5);
    let deep = {
        let mut s = rt(24, 24);
        s.trace.max_depth = 64;
        s
    };
    let shallow = {
        let mut s = rt(24, 24);
        s.trace.max_depth = 20;
        s
    };
    let film = common::render(&scene, &deep).unwrap();
    let (a, b) = (film.color.pixels().to_vec(), render_settings(&scene, &shallow));
    let worst = a.iter().zip(&b).map(|(x, y)| (*x - *y).abs().max_element()).fold(0.0f32, f32::max);
    assert!(worst < 1.0 / 255.0, "depth 64 vs 20 differ by {worst}");
    // The work is bounded too: at most 4096 secondary rays per primary ray, each testing the
    // three objects and casting one shadow ray per light (here none: ambient only).
    let tests = film.stats.get(lambert::Stat::ObjectTests).expect("object tests are counted");
    assert!(tests <= (24 * 24) as f64 * 4097.0 * 3.0, "{tests} object tests");
}
