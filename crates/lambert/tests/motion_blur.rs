//! Motion blur (distributed ray tracing in time): rays spread over the camera's shutter
//! interval see moving objects (keyframed instances) and a moving camera where they are at
//! their time. A sphere sliding across an orthographic view leaves the analytic streak (a
//! box of its chord convolved with its path); a rotating object blurs along its arc; a
//! camera sliding one way gives the streak of the object sliding the other; an open shutter
//! changes nothing in a still scene; every accelerator finds moving instances; the scene
//! file's keys and their errors.

mod common;

use lambert::raycast::{AccelKind, BoundingVolumeKind, TraceScene, TraceStats, TriangleAccel};
use lambert::{load_scene_str, Geometry, Keyframe, Loaded, Motion, Quat, Ray, Rng, Shape, Transform, Vec3};
use std::path::Path;
use std::sync::Arc;

const W: u32 = 128;
const H: u32 = 32;
/// The orthographic view's half height: a pixel is 2·HALF/H = 1/16 units wide.
const HALF: f32 = 1.0;
const PIXEL: f32 = 2.0 * HALF / H as f32;
const RADIUS: f32 = 0.5;
const SPP: u32 = 64;

/// A glowing sphere of radius [`RADIUS`] on black through an orthographic camera looking
/// down −z; `object` and `camera` are extra TOML keys of the object and camera tables.
fn glow(object: &str, camera: &str) -> Loaded {
    let text = format!(
        r#"
[render]
width = {W}
height = {H}
renderer = "raytrace"
spp = {SPP}
sample_pattern = "stratified"
seed = 3

[[camera]]
projection = "orthographic"
half_height = {HALF}
near = 1
far = 20
up = [0, 1, 0]
shutter_open = 0
shutter_close = 1
{camera}

[[material]]
name = "glow"
ambient = [0, 0, 0]
diffuse = [0, 0, 0]
specular = [0, 0, 0]
emission = [1, 1, 1]

[[object]]
shape = "sphere"
radius = {RADIUS}
material = "glow"
{object}
"#
    );
    load_scene_str(&text, Path::new("motion.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// The expected value of pixel `px` of the centre row when the sphere's centre slides from
/// x = a to x = b over the shutter: the fraction of the shutter during which the sphere
/// covers each point of the pixel, averaged over the pixel (a 32×32 quadrature; for each
/// point the covered times are an interval, in closed form).
fn expected(px: u32, a: f32, b: f32) -> f64 {
    let n = 32;
    let mut sum = 0.0f64;
    for i in 0..n {
        for j in 0..n {
            let x = (-(W as f32) * 0.5 + px as f32 + (i as f32 + 0.5) / n as f32) * PIXEL;
            let y = ((j as f32 + 0.5) / n as f32 - 0.5) * PIXEL;
            let h = (RADIUS * RADIUS - y * y).max(0.0).sqrt();
            // |x − (a + (b − a) t)| ≤ h for t in [0, 1].
            let (lo, hi) = ((x - h - a) / (b - a), (x + h - a) / (b - a));
            let (lo, hi) = (lo.min(hi).max(0.0), lo.max(hi).min(1.0));
            sum += f64::from((hi - lo).max(0.0));
        }
    }
    sum / (n * n) as f64
}

/// The centre row's values (rows H/2 − 1 and H/2 straddle y = 0: their mean).
fn centre_row(loaded: &Loaded) -> Vec<f64> {
    let film = common::render(&loaded.scene, &loaded.settings).unwrap();
    let img = &film.color;
    (0..W).map(|x| 0.5 * f64::from(img.get(x, H / 2 - 1).x + img.get(x, H / 2).x)).collect()
}

/// Checks a rendered centre row against the analytic streak of a slide from `a` to `b`.
fn assert_streak(row: &[f64], a: f32, b: f32, what: &str) {
    // Expected for the two rows about y = 0: the profile is symmetric in y, so both rows
    // have the same expectation; it is computed for the row just above y = 0 (pixel
    // y ∈ [0, 1/16]) by symmetry of the quadrature.
    let expect: Vec<f64> = (0..W).map(|x| expected_row_above(x, a, b)).collect();
    let mut worst = 0.0f64;
    let mut total_err = 0.0;
    for (x, (r, e)) in row.iter().zip(&expect).enumerate() {
        let d = (r - e).abs();
        worst = worst.max(d);
        total_err += d;
        // 64 samples stratified in time: a pixel's error is a few samples' worth at most.
        assert!(d < 0.08, "{what}: pixel {x}: rendered {r:.3}, analytic {e:.3}");
    }
    assert!(total_err / f64::from(W) < 0.01, "{what}: mean error {}", total_err / f64::from(W));
    // The streak's length: the sphere's displacement plus its diameter, to within a pixel
    // at each end (pixels lit above 1% of the plateau).
    let plateau = (2.0 * RADIUS / (b - a).abs()).min(1.0) as f64;
    let lit: Vec<usize> = (0..row.len()).filter(|&x| row[x] > 0.01 * plateau).collect();
    let length = (lit[lit.len() - 1] - lit[0] + 1) as f32 * PIXEL;
    let predicted = (b - a).abs() + 2.0 * RADIUS;
    assert!((length - predicted).abs() <= 2.0 * PIXEL, "{what}: streak {length} vs {predicted} (worst {worst})");
}

/// [`expected`] for the pixel row just above y = 0 (the quadrature's y range [0, 1/16]).
fn expected_row_above(px: u32, a: f32, b: f32) -> f64 {
    // The quadrature of `expected` spans y ∈ [−1/32, 1/32]; the rows the render averages
    // span [−1/16, 1/16]: redo the quadrature over that range.
    let n = 32;
    let mut sum = 0.0f64;
    for i in 0..n {
        for j in 0..n {
            let x = (-(W as f32) * 0.5 + px as f32 + (i as f32 + 0.5) / n as f32) * PIXEL;
            let y = (j as f32 + 0.5) / n as f32 * PIXEL;
            let h = (RADIUS * RADIUS - y * y).max(0.0).sqrt();
            let (lo, hi) = ((x - h - a) / (b - a), (x + h - a) / (b - a));
            let (lo, hi) = (lo.min(hi).max(0.0), lo.max(hi).min(1.0));
            sum += f64::from((hi - lo).max(0.0));
        }
    }
    sum / (n * n) as f64
}

const SLIDE: &str = r#"motion = [{ time = 0, translate = [-2, 0, 0] }, { time = 1, translate = [1, 0, 0] }]"#;
const STILL_CAMERA: &str = "eye = [0, 0, 5]\nlook_at = [0, 0, 0]";

#[test]
fn a_sliding_sphere_leaves_the_analytic_streak() {
    let row = centre_row(&glow(SLIDE, STILL_CAMERA));
    assert_streak(&row, -2.0, 1.0, "sliding sphere");
    // The quadrature itself: a sphere at rest (a → b tiny) is its chord.
    assert!((expected(64, -1e-4, 1e-4) - 1.0).abs() < 1e-6);
}

#[test]
fn a_camera_sliding_the_other_way_gives_the_same_streak() {
    let camera = r#"motion = [{ time = 0, eye = [2, 0, 5], look_at = [2, 0, 0] }, { time = 1, eye = [-1, 0, 5], look_at = [-1, 0, 0] }]"#;
    let moving_camera = centre_row(&glow("", camera));
    assert_streak(&moving_camera, -2.0, 1.0, "sliding camera");
    let moving_object = centre_row(&glow(SLIDE, STILL_CAMERA));
    let rms =
        (moving_camera.iter().zip(&moving_object).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / f64::from(W)).sqrt();
    // The same rays relative to the sphere, up to rounding of the sample positions.
    assert!(rms < 0.01, "camera vs object motion: RMS {rms}");
}

#[test]
fn a_closed_shutter_sees_one_instant() {
    // Shutter [0, 0]: the sphere sits at its time-0 key, a sharp disk at x = −2.
    let mut loaded = glow(SLIDE, STILL_CAMERA);
    loaded.scene.cameras[0].shutter = lambert::Shutter { open: 0.0, close: 0.0 };
    let row = centre_row(&loaded);
    let centre = ((-2.0 / PIXEL) + W as f32 * 0.5) as usize;
    assert!(row[centre] > 0.99, "{}", row[centre]);
    assert!(row[centre + (2.0 * RADIUS / PIXEL) as usize] < 0.01);
    // At the closing instant 1, it sits at x = 1.
    loaded.scene.cameras[0].shutter = lambert::Shutter { open: 1.0, close: 1.0 };
    let row = centre_row(&loaded);
    assert!(row[centre] < 0.01 && row[((1.0 / PIXEL) + W as f32 * 0.5) as usize] > 0.99);
}

#[test]
fn a_rotating_object_blurs_along_its_arc() {
    // A sphere 2 units off the z axis, turning a quarter turn about it (slerp): lit along
    // the arc, dark at the chord's midpoint, nothing off the swept annulus.
    let object = r#"center = [2, 0, 0]
motion = [{ time = 0, rotate = [0, 0, 0, 1] }, { time = 1, rotate = [90, 0, 0, 1] }]"#;
    let camera = "eye = [1, 1, 5]\nlook_at = [1, 1, 0]";
    let mut loaded = glow(object, camera);
    (loaded.settings.film.width, loaded.settings.film.height) = (96, 96);
    if let lambert::Projection::Orthographic { half_height, .. } = &mut loaded.scene.cameras[0].projection {
        *half_height = 1.5;
    }
    let r = 0.5 * RADIUS; // Smaller than the default: a thin arc.
    if let Geometry::Shape(Shape::Sphere { radius, .. }) = &mut loaded.scene.objects[0].geometry {
        *radius = r;
    }
    let film = common::render(&loaded.scene, &loaded.settings).unwrap();
    let pixel = 3.0 / 96.0;
    // World (x, y) of pixel (px, py): the view is centred on (1, 1).
    let world = |px: u32, py: u32| {
        Vec3::new(1.0 + (px as f32 + 0.5 - 48.0) * pixel, 1.0 - (py as f32 + 0.5 - 48.0) * pixel, 0.0)
    };
    let at = |p: Vec3| {
        let (px, py) = (((p.x - 1.0) / pixel + 48.0) as u32, ((1.0 - p.y) / pixel + 48.0) as u32);
        film.color.get(px, py).x
    };
    // On the arc: the sphere covers an angle 2r/2 of the quarter turn π/2 there.
    let plateau = (2.0 * r / 2.0) / std::f32::consts::FRAC_PI_2;
    let mid_arc = Vec3::new(2.0 * 0.5f32.sqrt(), 2.0 * 0.5f32.sqrt(), 0.0);
    assert!((at(mid_arc) - plateau).abs() < 0.25 * plateau, "arc {} vs {plateau}", at(mid_arc));
    assert!(at(Vec3::new(1.0, 1.0, 0.0)) == 0.0, "the chord's midpoint is off the arc");
    for py in 0..96 {
        for px in 0..96 {
            if film.color.get(px, py).x > 0.0 {
                let p = world(px, py);
                let d = (p.truncate().length() - 2.0).abs();
                let angle = p.y.atan2(p.x);
                let slack = r + pixel;
                assert!(d <= slack, "pixel {px},{py} lit {d} off the arc");
                assert!(angle > -slack / 2.0 - 0.05 && angle < std::f32::consts::FRAC_PI_2 + slack / 2.0 + 0.05);
            }
        }
    }
}

#[test]
fn an_open_shutter_changes_nothing_in_a_still_scene() {
    let scene = common::test_scene_at(Vec3::ZERO);
    let mut settings = common::rt(64, 48);
    settings.sampling.spp = 4;
    let closed = common::render(&scene, &settings).unwrap();
    let mut open = scene.clone();
    for c in &mut open.cameras {
        c.shutter = lambert::Shutter { open: 0.0, close: 1.0 };
    }
    let film = common::render(&open, &settings).unwrap();
    common::assert_bit_identical(&closed, &film, "open shutter, still scene");
}

/// A scene of still and moving objects (spheres, boxes and tessellated-sphere meshes, some
/// turning) for the accelerator comparison.
fn mixed_scene() -> lambert::Scene {
    let mut scene = lambert::Scene::default();
    let m = scene.add_material(common::matte("m", Vec3::ONE));
    let mesh = scene.add_mesh(Shape::Sphere { center: Vec3::ZERO, radius: 0.4 }.tessellate());
    let mut rng = Rng::new(&[11]);
    let mut v = |s: f32| Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() - 0.5) * s;
    for i in 0..40 {
        let geometry = match i % 3 {
            0 => Geometry::Mesh(mesh),
            1 => Geometry::Shape(Shape::Sphere { center: Vec3::ZERO, radius: 0.3 }),
            _ => Geometry::Shape(Shape::Cuboid { min: Vec3::splat(-0.25), max: Vec3::splat(0.25) }),
        };
        let p = v(8.0);
        scene.add_object(format!("o{i}"), geometry, Transform::translate(p), m);
        if i % 2 == 0 {
            let keys = vec![
                Keyframe::new(0.0, p, Quat::IDENTITY, Vec3::ONE),
                Keyframe::new(0.5, p + v(3.0), Quat::from_rotation_y(1.0), Vec3::splat(1.5)),
                Keyframe::new(1.0, p + v(3.0), Quat::from_rotation_x(2.5), Vec3::ONE),
            ];
            scene.objects[i].motion = Some(Motion::new("motion", keys).unwrap());
        }
    }
    scene
}

#[test]
fn every_accelerator_finds_the_moving_instances() {
    let scene = Arc::new(mixed_scene());
    let build = |k| TraceScene::build(scene.clone(), k, BoundingVolumeKind::None);
    let (list, grid, bvh) = (build(AccelKind::List), build(AccelKind::Grid), build(AccelKind::Bvh));
    let with_volumes = TraceScene::build(scene.clone(), AccelKind::Bvh, BoundingVolumeKind::Sphere);
    let mut rng = Rng::new(&[5]);
    let mut hits = 0;
    for _ in 0..4000 {
        let o = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() - 0.5) * 14.0;
        let target = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() - 0.5) * 6.0;
        let ray = Ray::with_time(o, (target - o).normalize(), rng.next_f32() * 1.2 - 0.1);
        let mut st = TraceStats::default();
        let reference = list.intersect(&ray, 0.0, f32::INFINITY, &mut st);
        // The brute-force truth: every object at the ray's time, one by one.
        let truth = (0..scene.objects.len())
            .filter_map(|i| {
                let obj = &scene.objects[i];
                let t = obj.world_from_object_at(ray.time);
                let local = Ray::new(
                    t.inverse_matrix().transform_point3(ray.origin),
                    t.inverse_matrix().transform_vector3(ray.dir),
                );
                let r = match &obj.geometry {
                    Geometry::Shape(s) => {
                        lambert::raycast::intersect::intersect_shape(s, &local, 0.0, f32::INFINITY).map(|h| h.t)
                    }
                    Geometry::Mesh(id) => {
                        let mesh = &scene.meshes[*id as usize];
                        let tris = TriangleAccel::build(AccelKind::List, &mesh.positions, &mesh.indices);
                        tris.intersect(&local, 0.0, f32::INFINITY, &mut Default::default()).map(|h| h.t)
                    }
                };
                r.map(|t| (t, i as u32))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match (&reference, truth) {
            (Some(h), Some((t, _))) => assert!((h.t - t).abs() < 1e-3 * t.max(1.0), "list {} vs truth {t}", h.t),
            (None, None) => {}
            (a, b) => panic!("list {a:?} vs truth {b:?} for {ray:?}"),
        }
        for (name, s) in [("grid", &grid), ("bvh", &bvh), ("bvh+volumes", &with_volumes)] {
            let h = s.intersect(&ray, 0.0, f32::INFINITY, &mut st);
            assert_eq!(h.map(|h| h.object), reference.map(|h| h.object), "{name} vs list for {ray:?}");
            if let (Some(a), Some(b)) = (h, reference) {
                assert!((a.t - b.t).abs() < 1e-4 * b.t.max(1.0), "{name}: {} vs {}", a.t, b.t);
                assert_eq!(a.time, ray.time);
            }
            assert_eq!(s.occluded(&ray, 0.0, f32::INFINITY, &mut st), reference.is_some(), "{name} occlusion");
        }
        hits += usize::from(reference.is_some());
    }
    assert!(hits > 400, "the rays must hit something often: {hits}");
}

#[test]
fn packets_of_rays_at_different_times_find_the_moving_instances() {
    let scene = Arc::new(mixed_scene());
    let bvh = TraceScene::build(scene, AccelKind::Bvh, BoundingVolumeKind::None);
    let mut rng = Rng::new(&[9]);
    let n = lambert::raycast::PACKET_SIZE;
    let mut compared = 0;
    for _ in 0..300 {
        // A packet from one origin towards a small patch, each ray at its own time.
        let o = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, 1.0) * 4.0 + Vec3::Z * 12.0;
        let centre = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() - 0.5) * 6.0;
        let rays: Vec<Ray> = (0..n)
            .map(|k| {
                let target = centre + Vec3::new((k % 4) as f32, (k / 4) as f32, 0.0) * 0.1;
                Ray::with_time(o, (target - o).normalize(), rng.next_f32())
            })
            .collect();
        let idx: Vec<usize> = (0..n).collect();
        let spans = lambert::raycast::Spans::uniform(0.0, f32::INFINITY);
        let mut out = vec![None; n];
        let mut st = TraceStats::default();
        if !bvh.intersect_packet(&rays, &idx, &spans, &mut out, &mut st) {
            continue;
        }
        for (r, h) in rays.iter().zip(&out) {
            let one = bvh.intersect(r, 0.0, f32::INFINITY, &mut st);
            assert_eq!(h.map(|h| h.object), one.map(|h| h.object), "packet vs ray at time {}", r.time);
            compared += usize::from(one.is_some());
        }
    }
    assert!(compared > 50, "packets must be traced and hit: {compared}");
}

#[test]
fn the_scene_file_names_bad_keyframes_and_shutters() {
    let load = |object: &str, camera: &str| {
        let text = format!(
            "[[camera]]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n{camera}\n[[object]]\nshape = \"sphere\"\n{object}\n"
        );
        lambert::load_scene_str(&text, Path::new("bad.toml")).map(|_| ()).unwrap_err().to_string()
    };
    let e = load("motion = [{ time = 1, translate = [0, 0, 0] }, { time = 0.5, translate = [1, 0, 0] }]", "");
    assert!(e.contains("motion[1].time") && e.contains("bad.toml"), "{e}");
    let e = load("motion = [{ time = 0, translate = [0, nan, 0] }]", "");
    assert!(e.contains("motion[0].translate"), "{e}");
    let e = load("motion = [{ time = inf, translate = [0, 0, 0] }]", "");
    assert!(e.contains("motion[0].time"), "{e}");
    let e = load("motion = [{ time = 0, scale = 0 }]", "");
    assert!(e.contains("motion[0].scale"), "{e}");
    let e = load("translate = [1, 0, 0]\nmotion = [{ time = 0 }]", "");
    assert!(e.contains("translate") && e.contains("motion"), "{e}");
    let e = load("", "shutter_open = 1\nshutter_close = 0.5");
    assert!(e.contains("shutter_close"), "{e}");
    let e = load("", "shutter_open = nan");
    assert!(e.contains("shutter_open"), "{e}");
    let e = load("", "motion = [{ time = 0, eye = [0, 0, 5], look_at = [0, 0, 5] }]");
    assert!(e.contains("motion[0].look_at"), "{e}");
    let e = load("", "motion = [{ time = 2, eye = [0, 0, 5], look_at = [0, 0, 0] }, { time = 1, eye = [0, 0, 4], look_at = [0, 0, 0] }]");
    assert!(e.contains("motion[1].time"), "{e}");
}

#[test]
fn keyframes_in_a_hierarchy_compose_with_the_parents() {
    // A still parent moved up by 1 and a moving child: the child's keys are placed by the
    // parent; a moving parent moves its still child.
    let text = r#"
[[camera]]
eye = [0, 0, 5]
look_at = [0, 0, 0]

[[object]]
translate = [0, 1, 0]
children = [{ shape = "sphere", motion = [{ time = 0, translate = [0, 0, 0] }, { time = 2, translate = [4, 0, 0] }] }]

[[object]]
motion = [{ time = 0, translate = [0, 0, 0] }, { time = 1, translate = [0, 0, -2] }]
children = [{ shape = "sphere", translate = [1, 0, 0] }]
"#;
    let loaded = load_scene_str(text, Path::new("tree.toml")).unwrap_or_else(|e| panic!("{e}"));
    let [a, b] = [&loaded.scene.objects[0], &loaded.scene.objects[1]];
    let p = |o: &lambert::Object, t: f32| o.world_from_object_at(t).point(Vec3::ZERO);
    assert!((p(a, 1.0) - Vec3::new(2.0, 1.0, 0.0)).length() < 1e-5, "{}", p(a, 1.0));
    assert!((p(a, 0.0) - Vec3::new(0.0, 1.0, 0.0)).length() < 1e-5);
    assert!((p(b, 0.5) - Vec3::new(1.0, 0.0, -1.0)).length() < 1e-5, "{}", p(b, 0.5));
    assert_eq!(a.world_from_object, a.world_from_object_at(0.0));
}

#[test]
fn motion_blurred_renders_are_deterministic_across_threads_and_crops() {
    let camera = r#"motion = [{ time = 0, eye = [0, 0, 5], look_at = [0, 0, 0] }, { time = 1, eye = [0.3, 0, 5], look_at = [0.3, 0, 0] }]"#;
    let loaded = glow(SLIDE, camera);
    let s = loaded.settings.clone();
    let one = common::render(&loaded.scene, &lambert::RenderSettings { threads: 1, ..s.clone() }).unwrap();
    let two = common::render(&loaded.scene, &lambert::RenderSettings { threads: 2, ..s.clone() }).unwrap();
    common::assert_bit_identical(&one, &two, "1 vs 2 threads");
    let crop = common::render(&loaded.scene, &s.clone().with("crop", vec![40, 10, 21, 9]).unwrap()).unwrap();
    for y in 0..9 {
        for x in 0..21 {
            assert_eq!(crop.color.get(x, y).to_array(), one.color.get(40 + x, 10 + y).to_array(), "({x}, {y})");
        }
    }
    // Another seed, other sample times.
    let other = common::render(&loaded.scene, &s.with("seed", 6).unwrap()).unwrap();
    assert_ne!(other.color.pixels(), one.color.pixels());
}

#[test]
fn the_rasterizer_draws_the_shutter_opening() {
    let mut loaded = glow(SLIDE, STILL_CAMERA);
    loaded.scene.cameras[0].shutter = lambert::Shutter { open: 1.0, close: 2.0 };
    let film = common::render(&loaded.scene, &loaded.settings.clone().with("renderer", "raster").unwrap()).unwrap();
    assert!(film.log.iter().any(|l| l.contains("motion blur") && l.contains("opening")), "{:?}", film.log);
    // The sphere is drawn where it is at t = 1 (x = 1), not at its first key (x = −2).
    let img = &film.color;
    let at = |x: f32| img.get(((x / PIXEL) + W as f32 * 0.5) as u32, H / 2).x;
    assert!(at(1.0) > 0.5 && at(-2.0) == 0.0, "{} {}", at(1.0), at(-2.0));
}

#[test]
fn gltf_animations_import_as_world_keyframes() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/animated.gltf");
    let model = lambert::load_model_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let o = &model.scene.objects[0];
    let motion = o.motion.as_ref().expect("the child moves");
    // Keys at the union of the clip's times, plus the instant before the STEP at 1.5.
    let times: Vec<f32> = motion.keys().iter().map(|k| k.time).collect();
    assert_eq!(times, vec![0.0, 1.0, 1.5f32.next_down(), 1.5, 2.0], "{times:?}");
    // The object-space point (1, 0, 0): parent T(t) + child T + R(t) S(t) (1, 0, 0).
    for (t, want) in [
        (0.0, Vec3::new(1.0, 0.0, 1.0)),
        (0.5, Vec3::new(2.5, 0.0, 1.0)), // between keys: lerp, rotation still stepped off
        (1.25, Vec3::new(4.25, 0.5, 1.0)), // before the STEP: no rotation yet
        (1.5, Vec3::new(2.0, 3.5, 1.0)), // the STEP: a quarter turn about z
        (2.0, Vec3::new(2.0, 5.0, 1.0)),
        (9.0, Vec3::new(2.0, 5.0, 1.0)), // after the clip: its last pose
    ] {
        let p = o.world_from_object_at(t).point(Vec3::X);
        assert!((p - want).length() < 1e-4, "t = {t}: {p} vs {want}");
    }
    assert_eq!(o.world_from_object, o.world_from_object_at(0.0));
    // The shutter stays closed: the file renders its first pose unless asked.
    let warnings = model.warnings.join("\n");
    assert!(warnings.contains("CUBICSPLINE") && warnings.contains("first only"), "{warnings}");
}
