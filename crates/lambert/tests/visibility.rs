//! Visibility: z-buffer precision, z-fighting and its remedies, overdraw; the painter's
//! algorithm and BSP order against the z-buffer.

mod common;

use lambert::AovImage;
use lambert::Shape;
use lambert::{Aov, DepthFormat, RenderSettings};
use lambert::{Camera, Projection};
use lambert::{Geometry, Light, Material, Scene};
use lambert::{Transform, Vec3};

fn ids(film: &lambert::Film) -> Vec<u32> {
    match film.aov(Aov::ObjectId) {
        Some(AovImage::Id(im)) => im.pixels().to_vec(),
        other => panic!("{other:?}"),
    }
}

fn scalar(film: &lambert::Film, aov: Aov) -> Vec<f32> {
    match film.aov(aov) {
        Some(AovImage::Scalar(im)) => im.pixels().to_vec(),
        other => panic!("{other:?}"),
    }
}

/// Two parallel quads 0.02 apart, 50 units in front of the camera; the far one is submitted
/// first, so wherever the two depths round to the same stored value the far one stays
/// (the less-than test refuses the equal near one): z-fighting.
fn zfight_scene(near: f32, decal_bias: f32) -> Scene {
    let mut s = Scene::default();
    let far_mat = s.add_material(Material::diffuse("far", Vec3::new(0.8, 0.1, 0.1)));
    let near_mat = s
        .add_material(Material { depth_bias_units: decal_bias, ..Material::diffuse("near", Vec3::new(0.1, 0.8, 0.1)) });
    let quad = |z: f32| Shape::Quad {
        corner: Vec3::new(-60.0, -40.0, z),
        edge_u: Vec3::new(120.0, 0.0, 0.0),
        edge_v: Vec3::new(0.0, 80.0, 0.0),
    };
    // A slight tilt about the quads' centre so the rounding differs across the image.
    let c = Vec3::new(0.0, 0.0, -50.0);
    let tilt = Transform::translate(c)
        * Transform::rotate_axis(Vec3::new(1.0, 0.3, 0.0), 0.35).unwrap()
        * Transform::translate(-c);
    s.add_object("far", Geometry::Shape(quad(-50.0)), tilt, far_mat);
    s.add_object("near", Geometry::Shape(quad(-49.98)), tilt, near_mat);
    s.cameras.push(
        Camera::look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y, Projection::Perspective { vfov_deg: 40.0, near, far: 1000.0 })
            .unwrap(),
    );
    s.lights = vec![Light::Ambient { color: Vec3::ONE, intensity: 1.0 }];
    s
}

fn wrong_surface_pixels(scene: &Scene, settings: RenderSettings) -> usize {
    let film = common::render(scene, &{
        let mut s = settings;
        s.film.aovs = vec![Aov::ObjectId];
        s
    })
    .unwrap();
    let id = ids(&film);
    assert!(id.iter().all(|&i| i != u32::MAX), "the quads fill the view");
    id.iter().filter(|&&i| i == 0).count()
}

fn base() -> RenderSettings {
    {
        let mut s = RenderSettings::default();
        s.film.width = 96;
        s.film.height = 64;
        s.raster.depth.format = DepthFormat::Fixed24;
        s
    }
}

#[test]
fn z_fighting_appears_at_24_bits_with_a_tiny_near_plane_and_each_remedy_removes_it() {
    let bad = wrong_surface_pixels(&zfight_scene(0.001, 0.0), base());
    assert!(bad > 500, "expected z-fighting, got {bad} wrong pixels of {}", 96 * 64);
    // Remedy 1: push the near plane out.
    assert_eq!(wrong_surface_pixels(&zfight_scene(1.0, 0.0), base()), 0);
    // Remedy 2: higher precision. A float32 z_w has the same 24-bit mantissa near 1, where
    // these depths lie (z_w = 1 − n/d·… ≈ 0.99998), so it does NOT help on its own...
    let float = {
        let mut s = base();
        s.raster.depth.format = DepthFormat::Float32;
        s
    };
    assert!(wrong_surface_pixels(&zfight_scene(0.001, 0.0), float.clone()) > 100);
    // ...but reversed-z with float32 stores 1 − z_w computed from 1/w, where the float is dense.
    assert_eq!(
        wrong_surface_pixels(&zfight_scene(0.001, 0.0), {
            let mut s = float;
            s.raster.depth.reversed_z = true;
            s
        }),
        0
    );
    // Remedy 3: polygon offset on the nearer surface (a decal pulled towards the viewer).
    assert_eq!(wrong_surface_pixels(&zfight_scene(0.001, -4.0), base()), 0);
}

#[test]
fn depth_precision_is_concentrated_near_the_near_plane() {
    // A floor receding from the camera: the depth step grows as d².
    let mut s = Scene::default();
    let m = s.add_material(Material::default());
    s.add_object(
        "floor",
        Geometry::Shape(Shape::Quad {
            corner: Vec3::new(-50.0, -1.0, 0.0),
            edge_u: Vec3::new(100.0, 0.0, 0.0),
            edge_v: Vec3::new(0.0, 0.0, -200.0),
        }),
        Transform::IDENTITY,
        m,
    );
    s.cameras.push(
        Camera::look_at(
            Vec3::ZERO,
            Vec3::new(0.0, -0.2, -1.0),
            Vec3::Y,
            Projection::Perspective { vfov_deg: 60.0, near: 0.1, far: 300.0 },
        )
        .unwrap(),
    );
    for format in [DepthFormat::Fixed24, DepthFormat::Float32] {
        let st = {
            let mut s = RenderSettings::default();
            s.film.width = 32;
            s.film.height = 64;
            s.raster.depth.format = format;
            s.film.aovs = vec![Aov::DepthPrecision, Aov::ZEye];
            s
        };
        let film = common::render(&s, &st).unwrap();
        let (prec, z) = (scalar(&film, Aov::DepthPrecision), scalar(&film, Aov::ZEye));
        // Bottom rows are near, upper rows of the floor far.
        let (near_px, far_px) = ((63 * 32 + 16) as usize, (24 * 32 + 16) as usize);
        let (dn, df) = (-z[near_px], -z[far_px]);
        assert!(df > 4.0 * dn, "{dn} {df}");
        assert!(prec[far_px] > 10.0 * prec[near_px], "{format:?}: {} vs {}", prec[far_px], prec[near_px]);
        if format == DepthFormat::Fixed24 {
            // Exactly step · (f − n) d² / (f n).
            let expect = |d: f32| (1.0 / 16_777_215.0) * (300.0 - 0.1) * d * d / (300.0 * 0.1);
            assert!((prec[far_px] / expect(df) - 1.0).abs() < 1e-3);
        }
        let bg = (2 * 32) as usize; // the sky: no surface
        assert_eq!(prec[bg], f32::INFINITY);
    }
}

#[test]
fn overdraw_counts_every_painted_fragment() {
    // Two overlapping squares facing the camera: drawn far-then-near the overlap is painted
    // twice; near-then-far only once (the far one fails the depth test).
    let mk = |far_first: bool| {
        let mut s = Scene::default();
        let m = s.add_material(Material::default());
        let sq = |x: f32, z: f32| {
            Geometry::Shape(Shape::Quad {
                corner: Vec3::new(x, -1.0, z),
                edge_u: Vec3::new(2.0, 0.0, 0.0),
                edge_v: Vec3::new(0.0, 2.0, 0.0),
            })
        };
        let (a, b) = ((sq(-1.5, -6.0), "far"), (sq(-0.5, -5.0), "near"));
        let order = if far_first { [a, b] } else { [b, a] };
        for (g, name) in order {
            s.add_object(name, g, Transform::IDENTITY, m);
        }
        s.cameras.push(
            Camera::look_at(
                Vec3::ZERO,
                -Vec3::Z,
                Vec3::Y,
                Projection::Perspective { vfov_deg: 40.0, near: 0.1, far: 20.0 },
            )
            .unwrap(),
        );
        let film = common::render(&s, &{
            let mut s = RenderSettings::default();
            s.film.width = 64;
            s.film.height = 48;
            s.film.aovs = vec![Aov::Overdraw];
            s
        })
        .unwrap();
        scalar(&film, Aov::Overdraw)
    };
    let (twice, once) = (mk(true), mk(false));
    let count = |v: &[f32], k: f32| v.iter().filter(|&&x| x == k).count();
    assert!(count(&twice, 2.0) > 100);
    assert_eq!(count(&once, 2.0), 0);
    assert_eq!(count(&twice, 1.0) + 2 * count(&twice, 2.0), count(&once, 1.0) + count(&twice, 2.0));
}

use lambert::Mesh;
use lambert::Visibility;

fn camera_at(eye: Vec3) -> Camera {
    Camera::look_at(
        eye,
        Vec3::new(0.0, 0.0, -5.0),
        Vec3::Y,
        Projection::Perspective { vfov_deg: 40.0, near: 0.1, far: 50.0 },
    )
    .unwrap()
}

fn quad_mesh(p: [Vec3; 4]) -> Mesh {
    let mut m =
        Mesh { name: "quad".into(), positions: p.to_vec(), indices: vec![[0, 1, 2], [0, 2, 3]], ..Default::default() };
    m.compute_normals();
    m
}

/// Three planks in a pinwheel, each lying over the next at one crossing and under it at the
/// other: no depth order of the three is right (cyclic overlap).
fn pinwheel() -> Scene {
    let mut s = Scene::default();
    let colors = [Vec3::new(0.9, 0.2, 0.2), Vec3::new(0.2, 0.9, 0.2), Vec3::new(0.2, 0.3, 0.9)];
    for (i, c) in colors.iter().enumerate() {
        let m = s.add_material(Material { ambient: *c, ..Material::diffuse("plank", *c) });
        let th = i as f32 * std::f32::consts::TAU / 3.0;
        let (sn, cs) = th.sin_cos();
        let rot = |x: f32, y: f32| (x * cs - y * sn, x * sn + y * cs);
        let corner = |sx: f32, ty: f32| {
            let (x, y) = rot(sx * 1.6, -0.55 + ty * 0.22);
            Vec3::new(x, y, -5.0 + 0.6 * sx)
        };
        let id = s.add_mesh(quad_mesh([corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0)]));
        s.add_object(format!("plank {i}"), Geometry::Mesh(id), Transform::IDENTITY, m);
    }
    s.cameras.push(camera_at(Vec3::new(0.0, 0.0, 0.0)));
    s.lights = vec![Light::Ambient { color: Vec3::ONE, intensity: 1.0 }];
    s
}

/// Two triangles that pass through each other.
fn interpenetrating() -> Scene {
    let mut s = Scene::default();
    let a = s.add_material(Material { ambient: Vec3::X, ..Material::diffuse("a", Vec3::X) });
    let b = s.add_material(Material { ambient: Vec3::Y, ..Material::diffuse("b", Vec3::Y) });
    let tri = |p: [Vec3; 3]| {
        let mut m = Mesh { name: "t".into(), positions: p.to_vec(), indices: vec![[0, 1, 2]], ..Default::default() };
        m.compute_normals();
        m
    };
    let ta = s.add_mesh(tri([Vec3::new(-1.5, -1.0, -4.0), Vec3::new(1.5, -1.0, -6.0), Vec3::new(0.0, 1.5, -5.0)]));
    let tb = s.add_mesh(tri([Vec3::new(-1.5, -0.8, -6.0), Vec3::new(1.5, -0.8, -4.0), Vec3::new(0.2, 1.4, -5.0)]));
    s.add_object("a", Geometry::Mesh(ta), Transform::IDENTITY, a);
    s.add_object("b", Geometry::Mesh(tb), Transform::IDENTITY, b);
    s.cameras.push(camera_at(Vec3::ZERO));
    s.lights = vec![Light::Ambient { color: Vec3::ONE, intensity: 1.0 }];
    s
}

/// Separated boxes at different depths (no cycles, no interpenetration), culled back faces.
fn separated() -> Scene {
    let mut s = Scene::default();
    for i in 0..4 {
        let c = Vec3::new(0.2 + 0.2 * i as f32, 0.9 - 0.2 * i as f32, 0.3);
        let m = s.add_material(Material { ambient: c * 0.3, ..Material::diffuse("box", c) });
        let o = Vec3::new(-1.2 + 0.7 * i as f32, -0.6 + 0.35 * i as f32, -3.5 - 1.3 * i as f32);
        s.add_object(
            format!("box {i}"),
            Geometry::Shape(Shape::Cuboid { min: o, max: o + Vec3::new(0.9, 0.9, 0.9) }),
            Transform::IDENTITY,
            m,
        );
    }
    s.cameras.push(camera_at(Vec3::new(0.6, 0.8, 1.0)));
    s.lights = vec![
        Light::Ambient { color: Vec3::ONE, intensity: 1.0 },
        Light::Directional { direction: Vec3::new(-0.3, -1.0, -0.4).normalize(), color: Vec3::ONE, intensity: 0.8 },
    ];
    s
}

fn render_with(scene: &Scene, visibility: Visibility) -> lambert::Film {
    let st = {
        let mut s = RenderSettings::default();
        s.film.width = 96;
        s.film.height = 72;
        s.raster.visibility = visibility;
        s.raster.cull_backfaces = true;
        s.film.aovs = vec![Aov::ObjectId, Aov::Overdraw];
        s
    };
    common::render(scene, &st).unwrap()
}

fn differing_pixels(a: &lambert::Film, b: &lambert::Film) -> usize {
    a.color.pixels().iter().zip(b.color.pixels()).filter(|(x, y)| (**x - **y).abs().max_element() > 2.0 / 255.0).count()
}

#[test]
fn painter_and_bsp_match_the_zbuffer_without_cycles() {
    let s = separated();
    let z = render_with(&s, Visibility::ZBuffer);
    let painter = render_with(&s, Visibility::Painter(Default::default()));
    let bsp = render_with(&s, Visibility::Bsp(Default::default()));
    assert_eq!(differing_pixels(&z, &painter), 0);
    // BSP splits polygons: only pixels on split edges may differ (rounding of the new edges).
    assert!(differing_pixels(&z, &bsp) <= 96 * 72 / 200, "{}", differing_pixels(&z, &bsp));
    assert!(ids(&z).iter().filter(|&&i| i != u32::MAX).count() > 1000);
    // Painting without a depth test repaints pixels: more work than the z-buffer's.
    let paints = |f: &lambert::Film| scalar(f, Aov::Overdraw).iter().sum::<f32>();
    assert!(paints(&painter) >= paints(&z));
    let report = lambert::Prepared::new(s.clone()).unwrap().painter_report(&s.cameras[0], 96.0 / 72.0);
    assert!(report.is_orderable(), "{report}");
}

#[test]
fn painter_fails_on_cyclic_overlap_and_interpenetration_where_bsp_does_not() {
    for (name, s) in [("pinwheel", pinwheel()), ("interpenetrating", interpenetrating())] {
        let z = render_with(&s, Visibility::ZBuffer);
        let painter = render_with(&s, Visibility::Painter(Default::default()));
        let bsp = render_with(&s, Visibility::Bsp(Default::default()));
        let wrong = differing_pixels(&z, &painter);
        assert!(wrong > 40, "{name}: the painter's algorithm should be wrong somewhere ({wrong} px)");
        let bsp_wrong = differing_pixels(&z, &bsp);
        assert!(bsp_wrong <= 96 * 72 / 200, "{name}: BSP differs from the z-buffer on {bsp_wrong} px");
        // The diagnosis says why, and the render log reports it.
        let report = lambert::Prepared::new(s.clone()).unwrap().painter_report(&s.cameras[0], 96.0 / 72.0);
        assert!(!report.is_orderable(), "{name}: {report}");
        assert!(!painter.log.is_empty(), "{name}: the render log should warn");
        if name == "pinwheel" {
            assert!(!report.cycles.is_empty(), "{report}");
        } else {
            assert!(!report.interpenetrating_pairs.is_empty(), "{report}");
        }
    }
}

#[test]
fn one_bsp_tree_serves_a_camera_path() {
    let s = separated();
    let st = {
        let mut s = RenderSettings::default();
        s.film.width = 48;
        s.film.height = 36;
        s.raster.visibility = Visibility::Bsp(Default::default());
        s.raster.cull_backfaces = true;
        s
    };
    let path: Vec<Camera> = (0..4).map(|k| camera_at(Vec3::new(-1.5 + k as f32, 0.5, 0.5))).collect();
    let prepared = lambert::Prepared::new(s.clone()).unwrap();
    let frames: Vec<lambert::Film> =
        path.iter().map(|c| lambert::render_view(&prepared, &st, c, &lambert::Silent).unwrap()).collect();
    assert_eq!(frames.len(), 4);
    for (k, f) in frames.iter().enumerate() {
        let zst = {
            let mut s = st.clone();
            s.raster.visibility = Visibility::ZBuffer;
            s
        };
        let mut one = s.clone();
        one.cameras = vec![path[k].clone()];
        let z = common::render(&one, &zst).unwrap();
        assert!(differing_pixels(&z, f) <= 48 * 36 / 100, "frame {k}");
        // One tree for every frame: built by the first, reused by the others.
        let built = f.stats.get(lambert::Stat::BspBuilds).expect("BSP renders count their builds");
        assert_eq!(built, if k == 0 { 1.0 } else { 0.0 }, "frame {k}");
        assert_eq!(f.stats.get(lambert::Stat::BspNodes), frames[0].stats.get(lambert::Stat::BspNodes));
    }
}
