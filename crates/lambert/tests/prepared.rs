//! The prepared scene: built once, reused by every later render (both renderers, any camera),
//! with the statistics proving it; and scenes from non-text sources through the scene file's
//! own validation.

mod common;

use common::{camera, rt, settings};
use lambert::{Geometry, Light, Material, Prepared, Scene, Shape, Stat, Transform, Vec3};

/// Two shapes and an instanced mesh without normals (so the rasterizer completes them).
fn scene() -> Scene {
    let mut s = Scene::default();
    let m = s.add_material(Material::diffuse("grey", Vec3::splat(0.7)));
    s.add_object("ball", Geometry::Shape(Shape::Sphere { center: Vec3::ZERO, radius: 0.5 }), Transform::IDENTITY, m);
    let quad = Shape::Quad { corner: Vec3::new(-2.0, -0.5, -2.0), edge_u: Vec3::X * 4.0, edge_v: Vec3::Z * 4.0 };
    s.add_object("floor", Geometry::Shape(quad), Transform::IDENTITY, m);
    let tri = lambert::Mesh {
        name: "tri".into(),
        positions: vec![Vec3::new(-0.3, 0.0, 0.0), Vec3::new(0.3, 0.0, 0.0), Vec3::new(0.0, 0.5, 0.0)],
        indices: vec![[0, 1, 2]],
        ..Default::default()
    };
    let id = s.add_mesh(tri);
    for k in 0..3 {
        s.add_object("tri", Geometry::Mesh(id), Transform::translate(Vec3::new(k as f32 - 1.0, 0.6, 0.5)), m);
    }
    s.cameras.push(camera(Vec3::new(0.0, 1.5, 4.0), Vec3::ZERO));
    s.lights = vec![Light::Directional {
        direction: Vec3::new(-1.0, -1.0, -1.0).normalize(),
        color: Vec3::ONE,
        intensity: 1.0,
    }];
    s
}

fn stat(film: &lambert::Film, s: Stat) -> f64 {
    film.stats.get(s).unwrap_or_else(|| panic!("the render did not report {s}"))
}

#[test]
fn the_second_render_of_a_prepared_scene_builds_nothing() {
    let prepared = Prepared::new(scene()).unwrap();
    // Ray tracer: the acceleration structures are built by the first render only.
    let first = lambert::render(&prepared, &rt(48, 32)).unwrap();
    assert_eq!(stat(&first, Stat::AccelBuilds), 1.0);
    assert!(stat(&first, Stat::AccelBytes) > 0.0);
    // Another camera and another image size still reuse them.
    let other = camera(Vec3::new(3.0, 2.0, 3.0), Vec3::ZERO);
    let second = lambert::render_view(&prepared, &rt(40, 40), &other, &lambert::Silent).unwrap();
    assert_eq!(stat(&second, Stat::AccelBuilds), 0.0);
    assert_eq!(stat(&second, Stat::AccelBytes), stat(&first, Stat::AccelBytes));
    // A render with the same settings gives the same picture, bit for bit.
    assert_eq!(lambert::render(&prepared, &rt(48, 32)).unwrap().color, first.color);
    // Another accelerator kind is a rebuild.
    let grid = rt(48, 32).with("accel", "grid").unwrap();
    assert_eq!(stat(&lambert::render(&prepared, &grid).unwrap(), Stat::AccelBuilds), 1.0);

    // Rasterizer: shapes tessellated and normals completed once (2 shapes + 1 shared mesh).
    let raster = lambert::render(&prepared, &settings(48, 32)).unwrap();
    assert_eq!(stat(&raster, Stat::RasterMeshBuilds), 3.0);
    let again = lambert::render_view(&prepared, &settings(48, 32), &other, &lambert::Silent).unwrap();
    assert_eq!(stat(&again, Stat::RasterMeshBuilds), 0.0);

    // BSP: one tree for every view with the same BSP settings; a first render that also
    // prepares the meshes reports both builds.
    let bsp = settings(48, 32).with("visibility", "bsp").unwrap();
    let fresh = Prepared::new(scene()).unwrap();
    let first_bsp = lambert::render(&fresh, &bsp).unwrap();
    assert_eq!((stat(&first_bsp, Stat::RasterMeshBuilds), stat(&first_bsp, Stat::BspBuilds)), (3.0, 1.0));
    let a = lambert::render(&prepared, &bsp).unwrap();
    let b = lambert::render_view(&prepared, &bsp, &other, &lambert::Silent).unwrap();
    assert_eq!((stat(&a, Stat::BspBuilds), stat(&b, Stat::BspBuilds)), (1.0, 0.0));
    assert_eq!(stat(&b, Stat::BspBuildMs), 0.0);
    let fewer = bsp.with("bsp_candidates", 2).unwrap();
    assert_eq!(stat(&lambert::render(&prepared, &fewer).unwrap(), Stat::BspBuilds), 1.0);
}

#[test]
fn a_prepared_scene_is_owned_and_shareable_across_threads() {
    let prepared = std::sync::Arc::new(Prepared::new(scene()).unwrap());
    let reference = lambert::render(&prepared, &rt(32, 24)).unwrap().color;
    let handles: Vec<_> = (0..2)
        .map(|_| {
            let p = prepared.clone();
            std::thread::spawn(move || lambert::render(&p, &rt(32, 24)).unwrap().color)
        })
        .collect();
    for h in handles {
        assert_eq!(h.join().unwrap(), reference);
    }
}

#[test]
fn an_invalid_scene_is_refused_when_prepared() {
    let mut s = scene();
    s.objects[0].material = 99;
    let e = Prepared::new(s).unwrap_err().to_string();
    assert!(e.contains("material 99"), "{e}");
}

#[test]
fn scenes_from_tables_go_through_the_scene_files_checks() {
    let table: toml::Table = toml::from_str(
        r#"
        [render]
        width = 40
        visibility = "painter"
        [[camera]]
        eye = [0, 0, 4]
        look_at = [0, 0, 0]
        [[material]]
        name = "red"
        diffuse = [0.8, 0.1, 0.1]
        [[object]]
        shape = "sphere"
        radius = 1
        material = "red"
        "#,
    )
    .unwrap();
    let l = lambert::load_scene_from(toml::Value::Table(table.clone()), ".".as_ref()).unwrap();
    assert_eq!(l.settings.film.width, 40);
    assert_eq!(l.settings.raster.visibility.kind(), lambert::VisibilityKind::Painter);
    assert_eq!(l.scene.materials[0].diffuse, Vec3::new(0.8, 0.1, 0.1));
    // The same text as a scene file gives the same scene.
    let text = toml::to_string(&table).unwrap();
    let from_text = lambert::load_scene_str(&text, "inline.toml".as_ref()).unwrap();
    assert_eq!(from_text.scene.objects, l.scene.objects);
    assert_eq!(from_text.settings, l.settings);

    // Errors name the field (there is no line to name).
    let mut bad = table.clone();
    bad["object"].as_array_mut().unwrap()[0].as_table_mut().unwrap().insert("material".into(), "blue".into());
    let e = lambert::load_scene_from(toml::Value::Table(bad), ".".as_ref()).unwrap_err().to_string();
    assert!(e.contains("material") && e.contains("blue"), "{e}");
    assert!(!e.contains(".toml:"), "no line without text: {e}");
    let mut bad = table.clone();
    bad["render"].as_table_mut().unwrap().insert("widht".into(), 3.into());
    let e = lambert::load_scene_from(toml::Value::Table(bad), ".".as_ref()).unwrap_err().to_string();
    assert!(e.contains("did you mean 'width'"), "{e}");
    let mut bad = table;
    bad["camera"].as_array_mut().unwrap()[0].as_table_mut().unwrap().insert("fov".into(), 3.into());
    let e = lambert::load_scene_from(toml::Value::Table(bad), ".".as_ref()).unwrap_err().to_string();
    assert!(e.contains("fov"), "{e}");
}
