//! Numerics: a scene far from the origin renders as it does at the origin (no shadow acne,
//! no light leaks, no speckles); degenerate triangles give no NaN; a fan of 10,000 slivers
//! is covered exactly once by the rasterizer and without gaps by the ray tracer; near and far
//! planes the z-buffer cannot draw are errors, not black images.

mod common;
use common::{all_aovs, ids, pixel_ray, rt, scalar, settings, test_scene_at};

use lambert::{
    AccelKind, Aov, AovImage, Camera, Film, Light, Material, Mesh, Projection, RenderSettings, Scene, Transform, Vec3,
    NO_ID,
};

/// How far the translated scene is moved on every axis.
const FAR: f32 = 1e5;

/// Colour clamped to the displayable [0, 1].
fn clamped(c: Vec3) -> Vec3 {
    c.clamp(Vec3::ZERO, Vec3::ONE)
}

/// Compares a render at the origin with one of the translated scene: at least 99.5 % of the
/// pixels within 2/255 on every channel, and no pixel in a smooth region of the reference
/// (its 3×3 neighbourhood within 0.02) off by more than 0.1 (a speckle of acne or a leak).
///
/// Why these bounds: the scene's coordinates are on a 1/128 grid, so the translated geometry
/// is exactly the same; only the renderers' own arithmetic changes. At 10⁵ an f32 carries
/// about 1/128 units of absolute precision, 1/10 of a pixel here, so silhouettes and shadow
/// boundaries may move by a fraction of a pixel (a few hundred edge pixels of 12,288 may
/// change, hence 0.5 %), while the inside of any lit or shadowed area must not change.
fn assert_same_picture(near: &Film, far: &Film, what: &str) {
    let (w, h) = (near.width() as usize, near.height() as usize);
    let a: Vec<Vec3> = near.color.pixels().iter().map(|&c| clamped(c)).collect();
    let b: Vec<Vec3> = far.color.pixels().iter().map(|&c| clamped(c)).collect();
    let close = a.iter().zip(&b).filter(|(p, q)| (**p - **q).abs().max_element() <= 2.0 / 255.0).count();
    let mut speckles = Vec::new();
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
            for (dx, dy) in (0..3).flat_map(|i| (0..3).map(move |j| (i, j))) {
                let c = a[(y + dy - 1) * w + x + dx - 1];
                (lo, hi) = (lo.min(c), hi.max(c));
            }
            let i = y * w + x;
            if (hi - lo).max_element() <= 0.02 && (a[i] - b[i]).abs().max_element() > 0.1 {
                speckles.push((x, y, a[i], b[i]));
            }
        }
    }
    let fraction = close as f64 / a.len() as f64;
    eprintln!("{what}: {:.3} % within, {} speckles", fraction * 100.0, speckles.len());
    if std::env::var("SOFT").is_ok() {
        return;
    }
    assert!(
        fraction >= 0.995 && speckles.is_empty(),
        "{what}: {:.3} % of pixels within 2/255, {} speckles in smooth areas (first: {:?})",
        fraction * 100.0,
        speckles.len(),
        speckles.first()
    );
}

/// Renders the test scene at the origin and moved by 10⁵ with each of `cases` and compares
/// them (see [`assert_same_picture`]); object ids must match on 99.5 % of the pixels.
fn translated_case(cases: &[(&str, RenderSettings)], exact: bool) {
    let (near, far) = (test_scene_at(Vec3::ZERO), test_scene_at(Vec3::splat(FAR)));
    for (name, s) in cases {
        let s = common::with_aovs(s, &[Aov::ObjectId]);
        let a = common::render(&near, &s).unwrap();
        let b = common::render(&far, &s).unwrap();
        assert_same_picture(&a, &b, name);
        // Stronger for the ray tracer: the prepared scene renders far scenes moved next to the
        // origin (by a power-of-two multiple, so exactly), and the camera's eye is exact, so a
        // scene on a fine grid traces bit for bit as at home. (The rasterizer's viewing matrix
        // is re-inverted after the move, so it agrees to rounding only.)
        let bits = |f: &Film| f.color.pixels().iter().flat_map(|c| c.to_array().map(f32::to_bits)).collect::<Vec<_>>();
        assert!(!exact || bits(&a) == bits(&b), "{name}: the translated scene's image is not bit-identical");
        let same_ids =
            ids(&a, Aov::ObjectId).pixels().iter().zip(ids(&b, Aov::ObjectId).pixels()).filter(|(p, q)| p == q);
        assert!(same_ids.count() as f64 >= 0.995 * (128.0 * 96.0), "{name}: object ids moved");
    }
}

#[test]
fn a_traced_scene_translated_by_1e5_renders_as_at_the_origin() {
    translated_case(
        &[("raytrace bvh", rt(128, 96)), ("raytrace grid", rt(128, 96).with("accel", "grid").unwrap())],
        true,
    );
    // The scene's shadows are really there (so the comparison is about shadows too): the ray
    // tracer's image is darker than the unshadowed rasterizer's on many pixels.
    let scene = test_scene_at(Vec3::ZERO);
    let traced = common::render(&scene, &rt(128, 96)).unwrap();
    let raster = common::render(&scene, &settings(128, 96)).unwrap();
    let shadowed = traced
        .color
        .pixels()
        .iter()
        .zip(raster.color.pixels())
        .filter(|(t, r)| t.max_element() + 0.05 < r.max_element())
        .count();
    assert!(shadowed > 500, "the scene should have shadows the rasterizer lacks: {shadowed} px");
}

#[test]
fn a_rasterized_scene_translated_by_1e5_renders_as_at_the_origin() {
    translated_case(
        &[
            ("raster zbuffer", settings(128, 96)),
            ("raster reversed_z", settings(128, 96).with("reversed_z", true).unwrap()),
        ],
        false,
    );
}

/// Degenerate triangles of every kind in one mesh, over a backdrop, lit by a point and a
/// directional light: zero area, repeated vertices, collinear, a needle 10⁻⁷ wide, huge and
/// tiny coordinates mixed, a sliver of 10⁻³⁰ area, and vertex normals that are zero or
/// overflow when squared.
fn degenerate_scene() -> Scene {
    let v = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
    let positions = vec![
        // 0..3: zero area (one point three times).
        v(0.2, 0.2, 0.0),
        v(0.2, 0.2, 0.0),
        v(0.2, 0.2, 0.0),
        // 3..6: two vertices repeated.
        v(-0.5, 0.0, 0.0),
        v(0.5, 0.3, 0.0),
        v(0.5, 0.3, 0.0),
        // 6..9: collinear.
        v(-0.8, -0.8, 0.0),
        v(0.0, 0.0, 0.0),
        v(0.8, 0.8, 0.0),
        // 9..12: a needle 1e-7 wide and 1.5 long.
        v(-0.75, -0.3, 0.1),
        v(0.75, -0.3, 0.1),
        v(0.75, -0.3 + 1e-7, 0.1),
        // 12..15: huge and tiny coordinates mixed.
        v(1e30, 0.0, -1e30),
        v(1e-30, 1e-30, 0.0),
        v(0.0, 1e-30, 1e30),
        // 15..18: tiny: area about 1e-30.
        v(0.3, -0.5, 0.2),
        v(0.3 + 1e-15, -0.5, 0.2),
        v(0.3, -0.5 + 1e-15, 0.2),
        // 18..21: an ordinary triangle whose supplied normals are zero and huge.
        v(-0.9, 0.4, 0.05),
        v(-0.4, 0.4, 0.05),
        v(-0.6, 0.9, 0.05),
    ];
    let mut normals = vec![Vec3::Z; positions.len()];
    normals[18] = Vec3::ZERO;
    normals[19] = Vec3::splat(3e38);
    normals[20] = Vec3::new(1e-30, 0.0, 0.0);
    normals[0] = Vec3::ZERO;
    let mesh = Mesh {
        name: "degenerate".into(),
        indices: (0..positions.len() as u32 / 3).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect(),
        positions,
        normals: Some(normals),
        ..Default::default()
    };
    let mut s = Scene::default();
    let m =
        s.add_material(Material { double_sided: true, ..Material::plastic("m", Vec3::new(0.7, 0.5, 0.3), 0.5, 30.0) });
    let mirror = s.add_material(Material {
        reflectivity: 0.5,
        transparency: 0.3,
        ..Material::diffuse("glassy", Vec3::splat(0.3))
    });
    common::mesh_object(&mut s, "degenerate", mesh.clone(), Transform::IDENTITY, mirror);
    common::mesh_object(&mut s, "degenerate again", mesh, Transform::translate(Vec3::new(0.1, 0.1, 0.3)), m);
    let backdrop =
        lambert::Shape::Quad { corner: Vec3::new(-2.0, -2.0, -0.5), edge_u: Vec3::X * 4.0, edge_v: Vec3::Y * 4.0 };
    common::mesh_object(&mut s, "backdrop", backdrop.tessellate(), Transform::IDENTITY, m);
    s.lights = vec![
        Light::Point {
            position: Vec3::new(0.5, 1.0, 2.0),
            color: Vec3::ONE,
            intensity: 4.0,
            attenuation: lambert::Attenuation::INVERSE_SQUARE,
            range: f32::INFINITY,
        },
        Light::Directional { direction: Vec3::new(0.2, -0.3, -1.0).normalize(), color: Vec3::ONE, intensity: 0.5 },
    ];
    s.cameras.push(common::camera(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO));
    s
}

/// Panics on a NaN anywhere in the film, or an infinity anywhere but where the AOVs document
/// one: the background of `z_eye`, `distance` and `depth_precision`, and `depth_precision`
/// of the ray tracer (which has no depth buffer).
fn assert_finite(film: &Film, what: &str) {
    if let Some(i) = film.color.pixels().iter().position(|c| !c.is_finite()) {
        panic!("{what}: colour {} at pixel {i}", film.color.pixels()[i]);
    }
    let background: Vec<bool> = ids(film, Aov::ObjectId).pixels().iter().map(|&o| o == NO_ID).collect();
    for (aov, im) in &film.aovs {
        let bad = match im {
            AovImage::Scalar(im) => im.pixels().iter().zip(&background).position(|(v, &bg)| {
                // −∞ is the documented "no texture" of the MIP level.
                let inf_allowed = bg && matches!(aov, Aov::ZEye | Aov::Distance | Aov::DepthPrecision)
                    || (*aov == Aov::DepthPrecision && what.starts_with("raytrace"))
                    || (*aov == Aov::MipLevel && *v == f32::NEG_INFINITY);
                v.is_nan() || (v.is_infinite() && !inf_allowed)
            }),
            AovImage::Vector(im) => im.pixels().iter().position(|v| !v.is_finite()),
            AovImage::Id(_) => None,
        };
        if let Some(i) = bad {
            panic!("{what}: {aov:?} not finite at pixel {i}");
        }
    }
}

#[test]
fn degenerate_triangles_give_no_nan_in_any_renderer_or_aov() {
    degenerate_case(&[AccelKind::List, AccelKind::Bvh]);
}

#[test]
fn degenerate_triangles_give_no_nan_with_the_grid() {
    degenerate_case(&[AccelKind::Grid]);
}

/// Renders [`degenerate_scene`] with every rasterizer setting and the ray tracer with each of
/// `accels`, and checks every output is free of NaN (and of infinities but documented ones).
fn degenerate_case(accels: &[AccelKind]) {
    let scene = degenerate_scene();
    let base = common::with_aovs(&settings(64, 48), &all_aovs());
    let mut cases: Vec<(String, RenderSettings)> = Vec::new();
    for vis in ["zbuffer", "painter", "bsp"] {
        for shading in ["flat", "gouraud", "phong"] {
            cases.push((
                format!("raster {vis} {shading}"),
                base.clone().with("visibility", vis).unwrap().with("shading", shading).unwrap(),
            ));
        }
    }
    cases.push((
        "raster reversed_z spp 4".into(),
        base.clone().with("reversed_z", true).unwrap().with("spp", 4).unwrap(),
    ));
    for accel in accels {
        for shading in ["flat", "phong"] {
            let s = common::with_aovs(&rt(64, 48), &all_aovs()).with("accel", accel.name()).unwrap();
            cases.push((format!("raytrace {} {shading}", accel.name()), s.with("shading", shading).unwrap()));
        }
    }
    for (what, s) in cases {
        let film = common::render(&scene, &s).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_finite(&film, &what);
        // The ordinary triangle with the hostile normals is drawn (object 1 is in front). Not
        // by the BSP tree: its "on the plane" tolerance is relative to the scene's size, which
        // the 10³⁰ triangle makes 10²⁵, so every triangle counts as coplanar and the order is
        // the input's (a known limitation, reported on issue 9).
        let seen = ids(&film, Aov::ObjectId).pixels().iter().filter(|&&o| o <= 1).count();
        assert!(
            seen > 20 || what.starts_with("raster bsp"),
            "{what}: the degenerate mesh's real triangle covers {seen} px"
        );
    }
}

#[test]
fn non_finite_supplied_normals_are_refused_naming_the_vertex() {
    for bad in [Vec3::NAN, Vec3::new(0.0, f32::INFINITY, 0.0)] {
        let mut scene = degenerate_scene();
        scene.meshes[0].normals.as_mut().unwrap()[19] = bad;
        let e = lambert::Prepared::new(scene).unwrap_err().to_string();
        assert!(e.contains("degenerate") && e.contains("vertex 19") && e.contains("normal"), "{e}");
    }
}

/// Number of slivers in the fan.
const SLIVERS: usize = 10_000;

#[test]
fn a_fan_of_10000_slivers_is_covered_exactly_once() {
    let (w, h) = (128u32, 128u32);
    let camera = Camera::look_at(
        Vec3::new(0.0, 0.0, 3.0),
        Vec3::ZERO,
        Vec3::Y,
        Projection::Perspective { vfov_deg: 40.0, near: 0.1, far: 10.0 },
    )
    .unwrap();
    // Where a pixel centre's ray meets the plane z = 0.
    let on_plane = |x: u32, y: u32| {
        let (o, d) = pixel_ray(&camera, w, h, x, y);
        let t = -o.z as f64 / d.z as f64;
        [o.x as f64 + t * d.x as f64, o.y as f64 + t * d.y as f64]
    };
    // The fan's centre at a pixel centre, where all 10,000 slivers meet.
    let c = on_plane(64, 64).map(|v| v as f32);
    let radius = 0.9f32;
    let rim: Vec<Vec3> = (0..SLIVERS)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / SLIVERS as f64;
            Vec3::new(c[0] + radius * a.cos() as f32, c[1] + radius * a.sin() as f32, 0.0)
        })
        .collect();
    let mut positions = vec![Vec3::new(c[0], c[1], 0.0)];
    positions.extend(&rim);
    let n = SLIVERS as u32;
    let mesh = Mesh {
        name: "fan".into(),
        indices: (0..n).map(|k| [0, 1 + k, 1 + (k + 1) % n]).collect(),
        positions: positions.clone(),
        normals: Some(vec![Vec3::Z; positions.len()]),
        ..Default::default()
    };
    let lit = Material { ambient: Vec3::ONE, ..Material::diffuse("white", Vec3::ONE) };
    let scene =
        common::one_object_scene(mesh, lit, camera.clone(), vec![Light::Ambient { color: Vec3::ONE, intensity: 1.0 }]);

    // Which sliver contains the plane point q (in f64, on the f32 vertices), or None when q
    // is outside the fan's polygon or too near its rim to tell; `near_edge` when q is within
    // a hair of a sliver's side (then a neighbour may own it).
    let p = |i: usize| [positions[i].x as f64, positions[i].y as f64];
    let cross = |a: [f64; 2], b: [f64; 2], q: [f64; 2]| (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]);
    let owner = |q: [f64; 2]| -> Option<(usize, bool)> {
        let centre = p(0);
        if (q[0] - centre[0]).hypot(q[1] - centre[1]) < 1.5e-4 {
            return Some((0, true)); // where all slivers meet: any one of them is right
        }
        let angle = (q[1] - centre[1]).atan2(q[0] - centre[0]).rem_euclid(std::f64::consts::TAU);
        let k0 = (angle / std::f64::consts::TAU * SLIVERS as f64) as usize;
        // The sliver k has sides centre→rim k and centre→rim k+1; search the neighbours of the
        // angular guess for the one q is inside of.
        for k in [k0 % SLIVERS, (k0 + 1) % SLIVERS, (k0 + SLIVERS - 1) % SLIVERS] {
            let (a, b) = (p(1 + k), p(1 + (k + 1) % SLIVERS));
            let (s0, s1, s2) = (cross(centre, a, q), cross(a, b, q), cross(b, centre, q));
            if s0 >= 0.0 && s1 >= 0.0 && s2 >= 0.0 {
                let chord = ((b[0] - a[0]).hypot(b[1] - a[1])).max(1e-30);
                if s1 / chord < 1e-4 {
                    return None; // on the rim: either answer is right
                }
                let side = |s: f64, u: [f64; 2]| s / (u[0] - centre[0]).hypot(u[1] - centre[1]);
                // The rasterizer snaps vertices to 1/256 pixel (6.7e-5 here): a centre within
                // two such steps of a side may belong to the neighbour.
                return Some((k, side(s0, a) < 1.5e-4 || side(s2, b) < 1.5e-4));
            }
        }
        None
    };

    let painter = settings(w, h).with("visibility", "painter").and_then(|s| s.with("painter_check", false)).unwrap();
    let aovs = [Aov::Overdraw, Aov::PrimitiveId, Aov::ObjectId];
    for (what, s) in [
        ("raster painter", common::with_aovs(&painter, &aovs)),
        ("raster zbuffer", common::with_aovs(&settings(w, h), &aovs)),
        ("raytrace bvh", common::with_aovs(&rt(w, h), &aovs)),
        ("raytrace grid", common::with_aovs(&rt(w, h).with("accel", "grid").unwrap(), &aovs)),
        ("raytrace list", common::with_aovs(&rt(w, h).with("accel", "list").unwrap(), &aovs)),
    ] {
        let film = common::render(&scene, &s).unwrap();
        let (overdraw, prim) = (scalar(&film, Aov::Overdraw), ids(&film, Aov::PrimitiveId));
        let (mut inside, mut wrong) = (0, Vec::new());
        for y in 0..h {
            for x in 0..w {
                let i = (y * w + x) as usize;
                let (count, got) = (overdraw.pixels()[i], prim.pixels()[i]);
                match owner(on_plane(x, y)) {
                    Some((k, near_edge)) => {
                        inside += 1;
                        let neighbour = |j: usize| got as usize == j % SLIVERS;
                        let at_centre = (on_plane(x, y)[0] - p(0)[0]).hypot(on_plane(x, y)[1] - p(0)[1]) < 1.5e-4;
                        let right = neighbour(k)
                            || (near_edge && (neighbour(k + 1) || neighbour(k + SLIVERS - 1)))
                            || (at_centre && (got as usize) < SLIVERS);
                        if count != 1.0 || !right {
                            wrong.push((x, y, count, got, k));
                        }
                    }
                    None => {
                        // Outside (and off the rim): nothing painted.
                        let q = on_plane(x, y);
                        let r = (q[0] - p(0)[0]).hypot(q[1] - p(0)[1]);
                        if r > radius as f64 * 1.001 && (count != 0.0 || got != NO_ID) {
                            wrong.push((x, y, count, got, usize::MAX));
                        }
                    }
                }
            }
        }
        assert!(inside > 8000, "{what}: {inside} pixel centres inside the fan");
        assert!(
            wrong.is_empty(),
            "{what}: {} of {inside} pixels wrong (x, y, times painted, sliver, expected): {:?}",
            wrong.len(),
            &wrong[..wrong.len().min(8)]
        );
    }
}

#[test]
fn near_and_far_planes_the_zbuffer_cannot_draw_are_errors_not_black_images() {
    let mut scene = test_scene_at(Vec3::ZERO);
    let cam = scene.cameras[0].clone();
    let with_planes = |near: f32, far: f32| {
        let mut c = cam.clone();
        c.projection = c.projection.with_near_far(near, far);
        c
    };
    let reference = common::render(&scene, &settings(64, 48)).unwrap();
    let lit = |f: &Film| f.color.pixels().iter().filter(|c| c.max_element() > 0.2).count();
    assert!(lit(&reference) > 1000);

    // near = 1e-7: everything beyond 1.65 would store the far plane's depth (a black image
    // before); now an error naming the field, the distance and the remedies.
    scene.cameras[0] = with_planes(1e-7, 100.0);
    let e = common::render(&scene, &settings(64, 48)).unwrap_err().to_string();
    assert!(e.contains("camera.near") && e.contains("near >=") && e.contains("reversed_z"), "{e}");
    // The remedies work: reversed-z draws the scene as the ordinary planes do, and so does
    // the ray tracer (no depth buffer) with the same planes.
    let reversed = common::render(&scene, &settings(64, 48).with("reversed_z", true).unwrap()).unwrap();
    assert!(lit(&reversed) as f64 > 0.99 * lit(&reference) as f64, "{} vs {}", lit(&reversed), lit(&reference));
    let traced = common::render(&scene, &rt(64, 48)).unwrap();
    assert!(lit(&traced) > 1000);

    // far = 3e38: the projection matrix overflowed (2fn = inf) and the image was black; now
    // it is finite and the z-buffer draws the scene as with far = 100, depth included.
    scene.cameras[0] = with_planes(0.1, 3e38);
    let s = common::with_aovs(&settings(64, 48), &[Aov::Depth, Aov::ObjectId]);
    let huge = common::render(&scene, &s).unwrap();
    assert!(lit(&huge) as f64 > 0.99 * lit(&reference) as f64, "{} vs {}", lit(&huge), lit(&reference));
    let same_objects = ids(&huge, Aov::ObjectId)
        .pixels()
        .iter()
        .zip(ids(&common::render(&test_scene_at(Vec3::ZERO), &s).unwrap(), Aov::ObjectId).pixels())
        .filter(|(a, b)| a == b)
        .count();
    assert!(same_objects as f64 > 0.99 * 64.0 * 48.0);
    assert!(scalar(&huge, Aov::Depth).pixels().iter().all(|d| d.is_finite() && (0.0..=1.0).contains(d)));
    let traced = common::render(&scene, &common::with_aovs(&rt(64, 48), &[Aov::Depth])).unwrap();
    assert!(scalar(&traced, Aov::Depth).pixels().iter().all(|d| d.is_finite()));
}
