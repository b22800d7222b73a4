//! Panoramas (issue 13, image-based rendering): the spherical and cylindrical cameras, cube
//! and equirectangular capture, stitching with known rotations and re-projected views, each
//! measured against a direct render of the same thing.
//!
//! The PSNR bounds were measured with `cargo test --release -p lambert --test panorama --
//! --nocapture` (each test prints its figure) and are asserted about 2 dB below it.

mod common;

use common::{matte, render, rt};
use lambert::ibr::{self, Blend, Orientation, Source, Unrolled};
use lambert::image::metrics::compare;
use lambert::{
    Attenuation, Camera, Geometry, Image, Light, Material, Prepared, Projection, RenderSettings, Renderer, Scene,
    Shape, Transform, Vec3,
};

/// A closed room (every direction sees a wall) with a ball, a box and a glossy sphere,
/// lit by a point light and ambient light, the camera at its middle looking down −z.
fn room() -> Scene {
    let mut s = Scene::default();
    let wall = s.add_material(Material { double_sided: true, ..matte("wall", Vec3::new(0.7, 0.65, 0.55)) });
    let red = s.add_material(matte("red", Vec3::new(0.8, 0.15, 0.1)));
    let blue = s.add_material(Material::plastic("blue", Vec3::new(0.15, 0.3, 0.8), 0.4, 30.0));
    let green = s.add_material(matte("green", Vec3::new(0.2, 0.7, 0.25)));
    let room = Shape::Cuboid { min: Vec3::new(-4.0, 0.0, -4.0), max: Vec3::new(4.0, 3.0, 4.0) };
    s.add_object("room", Geometry::Shape(room), Transform::IDENTITY, wall);
    let ball = Shape::Sphere { center: Vec3::new(-1.2, 0.6, -2.0), radius: 0.6 };
    s.add_object("ball", Geometry::Shape(ball), Transform::IDENTITY, red);
    let gloss = Shape::Sphere { center: Vec3::new(2.0, 1.0, 1.5), radius: 0.7 };
    s.add_object("gloss", Geometry::Shape(gloss), Transform::IDENTITY, blue);
    let block = Shape::Cuboid { min: Vec3::new(1.0, 0.0, -3.0), max: Vec3::new(2.2, 1.4, -1.8) };
    s.add_object("block", Geometry::Shape(block), Transform::IDENTITY, green);
    let pillar = Shape::Cuboid { min: Vec3::new(-3.0, 0.0, 1.8), max: Vec3::new(-2.4, 3.0, 2.4) };
    s.add_object("pillar", Geometry::Shape(pillar), Transform::IDENTITY, green);
    s.lights = vec![
        Light::Ambient { color: Vec3::ONE, intensity: 0.15 },
        Light::Point {
            position: Vec3::new(0.5, 2.6, 0.5),
            color: Vec3::ONE,
            intensity: 6.0,
            attenuation: Attenuation::INVERSE_SQUARE,
            range: f32::INFINITY,
        },
    ];
    s.cameras.push(eye(Projection::Perspective { vfov_deg: 60.0, near: 0.05, far: 50.0 }));
    s
}

/// The room's eye, looking down −z (a little off axis, so the pose is not the identity).
fn eye(projection: Projection) -> Camera {
    Camera::look_at(Vec3::new(0.2, 1.4, 0.1), Vec3::new(0.6, 1.3, -3.0), Vec3::Y, projection).unwrap()
}

fn settings(renderer: Renderer, spp: u32) -> RenderSettings {
    let mut s = rt(8, 8);
    s.renderer = renderer;
    s.sampling.spp = spp;
    s
}

/// A perspective view of the room turned by `o` from the eye, rendered directly.
fn direct_view(p: &Prepared, s: &RenderSettings, o: Orientation, vfov_deg: f32, w: u32, h: u32) -> Image<Vec3> {
    let base = &p.scene().cameras[0];
    let views = ibr::capture_views(p, s, base, &[o], vfov_deg, w, h).unwrap();
    views.into_iter().next().unwrap().image
}

fn psnr(a: &Image<Vec3>, b: &Image<Vec3>) -> f64 {
    compare(a, b).unwrap().psnr
}

/// The rows of an equirectangular image within `lat_deg` of the equator.
fn band(im: &Image<Vec3>, lat_deg: f32) -> Image<Vec3> {
    let (w, h) = (im.width(), im.height());
    let half = (lat_deg / 180.0 * h as f32) as u32;
    let rows = (h / 2 - half)..(h / 2 + half);
    let data = rows.flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| *im.get(x, y)).collect();
    Image::from_vec(w, 2 * half, data).unwrap()
}

const VIEWS: [Orientation; 3] = [
    Orientation { yaw_deg: 0.0, pitch_deg: 0.0, roll_deg: 0.0 },
    Orientation { yaw_deg: 135.0, pitch_deg: -20.0, roll_deg: 0.0 },
    Orientation { yaw_deg: -70.0, pitch_deg: 35.0, roll_deg: 10.0 },
];

#[test]
fn views_reprojected_from_an_equirect_match_direct_renders() {
    let p = Prepared::new(room()).unwrap();
    let s = settings(Renderer::Raytrace, 4);
    let pano =
        ibr::capture_panorama(&p, &s, &p.scene().cameras[0], Projection::Spherical { near: 0.1, far: 1.0 }, 512, 256)
            .unwrap();
    let source = Source::Unrolled(pano);
    for o in VIEWS {
        let direct = direct_view(&p, &s, o, 60.0, 96, 72);
        let view = ibr::reproject(&source, o.pano_from_view(), 60.0, 96, 72).unwrap();
        let db = psnr(&view, &direct);
        eprintln!("equirect 512×256 → view {o:?}: PSNR {db:.2} dB");
        // Measured 41.7 to 50.6 dB.
        assert!(db > 39.5, "{o:?}: {db}");
    }
}

#[test]
fn views_reprojected_from_a_cube_match_direct_renders_with_either_renderer() {
    let p = Prepared::new(room()).unwrap();
    for renderer in [Renderer::Raster, Renderer::Raytrace] {
        let s = settings(renderer, 4);
        let cube = ibr::capture_cube(&p, &s, &p.scene().cameras[0], 128).unwrap();
        let source = Source::Cube(cube);
        for o in VIEWS {
            let direct = direct_view(&p, &s, o, 60.0, 96, 72);
            let view = ibr::reproject(&source, o.pano_from_view(), 60.0, 96, 72).unwrap();
            let db = psnr(&view, &direct);
            eprintln!("{renderer:?} cube 6×128² → view {o:?}: PSNR {db:.2} dB");
            // Measured 41.3 to 50.1 dB (ray tracer), 42.4 to 50.1 dB (rasterizer).
            assert!(db > 39.0, "{renderer:?} {o:?}: {db}");
        }
    }
}

#[test]
fn a_cube_assembles_into_the_direct_equirect() {
    let p = Prepared::new(room()).unwrap();
    let s = settings(Renderer::Raytrace, 4);
    let cam = &p.scene().cameras[0];
    let direct = ibr::capture_panorama(&p, &s, cam, Projection::Spherical { near: 0.1, far: 1.0 }, 256, 128).unwrap();
    let cube = ibr::capture_cube(&p, &s, cam, 96).unwrap();
    let assembled = cube.to_equirect(256, 128);
    let db = psnr(&assembled.image, &direct.image);
    eprintln!("cube 6×96² → equirect 256×128 vs direct: PSNR {db:.2} dB");
    // Measured 44.4 dB.
    assert!(db > 42.0, "{db}");
    // The rasterizer's cube gives the same panorama (its own shading, so a looser bound).
    let raster = ibr::capture_panorama(
        &p,
        &settings(Renderer::Raster, 4),
        cam,
        Projection::Spherical { near: 0.1, far: 1.0 },
        256,
        128,
    )
    .unwrap();
    let db = psnr(&raster.image, &direct.image);
    eprintln!("rasterizer cube → equirect vs ray-traced equirect: PSNR {db:.2} dB");
    // Measured 33.1 dB.
    assert!(db > 31.0, "{db}");
}

#[test]
fn renders_stitched_with_known_rotations_match_the_direct_equirect() {
    let p = Prepared::new(room()).unwrap();
    let s = settings(Renderer::Raytrace, 4);
    let cam = &p.scene().cameras[0];
    let direct = ibr::capture_panorama(&p, &s, cam, Projection::Spherical { near: 0.1, far: 1.0 }, 256, 128).unwrap();
    // Eight 90° × 67.5° views round the horizon (45° apart: every direction within ±30°
    // latitude is seen by two).
    let views = ibr::capture_views(&p, &s, cam, &Orientation::ring(8, 0.0), 67.5, 96, 72).unwrap();
    for blend in [Blend::Feather, Blend::MultiBand { levels: 5 }] {
        let st = ibr::stitch(&views, lambert::camera::Panorama::Spherical, 256, 128, blend).unwrap();
        let db = psnr(&band(&st.panorama.image, 25.0), &band(&direct.image, 25.0));
        eprintln!(
            "8 views stitched ({blend:?}) vs direct equirect, |latitude| < 25°: PSNR {db:.2} dB, coverage {:.3}",
            st.coverage
        );
        // Measured 44.8 dB (feathering), 44.1 dB (multi-band).
        assert!(db > 42.0, "{blend:?}: {db}");
        // Latitudes up to about ±30° are covered, the poles not.
        assert!(st.coverage > 0.3 && st.coverage < 0.5, "{}", st.coverage);
    }
}

#[test]
fn equirect_pixels_and_spherical_camera_rays_agree() {
    // The ray tracer's spherical camera and the panorama's mapping are one convention.
    let cam = eye(Projection::Spherical { near: 0.1, far: 10.0 });
    let (w, h) = (64, 32);
    let rays = lambert::raycast::CameraRays::new(&cam, w, h);
    let pano = Unrolled::equirect(Image::new(w, h, Vec3::ZERO)).unwrap();
    let world_from_camera = cam.world_from_camera;
    for (x, y) in [(0.5f32, 0.5f32), (31.5, 15.5), (63.5, 31.5), (10.0, 20.25)] {
        let (ray, _, _) = rays.ray(x, y);
        let d = world_from_camera.vector(pano.direction(x, y));
        assert!((ray.dir - d).length() < 1e-5, "{x},{y}");
        let [x2, y2] = pano.window(world_from_camera.inverse().vector(ray.dir)).unwrap();
        assert!((x2 - x).abs() < 1e-3 && (y2 - y).abs() < 1e-3);
    }
    // Longitude 0 is the camera's view direction, the top row straight up.
    assert!((rays.ray(32.0, 16.0).0.dir - cam.forward()).length() < 1e-5);
    let up = cam.world_from_camera.vector(Vec3::Y);
    assert!(rays.ray(5.0, 0.0).0.dir.abs_diff_eq(up, 1e-5));
}

#[test]
fn the_light_tracer_sees_through_the_spherical_camera_as_the_path_tracer() {
    let mut scene = room();
    scene.lights.retain(|l| !matches!(l, Light::Ambient { .. }));
    scene.cameras[0] = eye(Projection::Spherical { near: 0.05, far: 50.0 });
    let (w, h) = (64, 32);
    let mut lt = settings(Renderer::LightTrace, 64);
    let mut pt = settings(Renderer::Path, 64);
    for s in [&mut lt, &mut pt] {
        (s.film.width, s.film.height, s.trace.max_depth) = (w, h, 2);
    }
    let (a, b) = (render(&scene, &lt).unwrap(), render(&scene, &pt).unwrap());
    let mean = |im: &Image<Vec3>| im.pixels().iter().copied().sum::<Vec3>() / im.pixels().len() as f32;
    let (ma, mb) = (mean(&a.color), mean(&b.color));
    // The top and bottom halves separately (the importance varies with latitude).
    let half = |im: &Image<Vec3>, top: bool| {
        let rows = if top { 0..h / 2 } else { h / 2..h };
        rows.flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| *im.get(x, y)).sum::<Vec3>()
    };
    eprintln!("spherical camera: light tracer mean {ma}, path tracer {mb}");
    for c in 0..3 {
        assert!((ma[c] / mb[c] - 1.0).abs() < 0.03, "channel {c}: {} vs {}", ma[c], mb[c]);
        for top in [true, false] {
            let (x, y) = (half(&a.color, top)[c], half(&b.color, top)[c]);
            assert!((x / y - 1.0).abs() < 0.05, "channel {c} top {top}: {x} vs {y}");
        }
    }
}

#[test]
fn the_light_tracer_wraps_its_filter_across_the_spherical_seam() {
    // With a Gaussian filter wider than the pixel, the columns at the seam (longitude ±180°)
    // gather splats from both edges, as the path tracer's filter samples wrap there.
    let mut scene = room();
    scene.lights.retain(|l| !matches!(l, Light::Ambient { .. }));
    scene.cameras[0] = eye(Projection::Spherical { near: 0.05, far: 50.0 });
    let (w, h) = (64, 32);
    let mut lt = settings(Renderer::LightTrace, 64);
    let mut pt = settings(Renderer::Path, 64);
    for s in [&mut lt, &mut pt] {
        (s.film.width, s.film.height, s.trace.max_depth) = (w, h, 2);
        s.set("filter", "gaussian").unwrap();
        s.set("filter_radius", 2.0).unwrap();
    }
    let (a, b) = (render(&scene, &lt).unwrap(), render(&scene, &pt).unwrap());
    let column = |im: &Image<Vec3>, x: u32| (0..h).map(|y| *im.get(x, y)).sum::<Vec3>();
    for x in [0, 1, w - 2, w - 1] {
        let (p, q) = (column(&a.color, x), column(&b.color, x));
        eprintln!("seam column {x}: light tracer {p}, path tracer {q}");
        for c in 0..3 {
            assert!((p[c] / q[c] - 1.0).abs() < 0.08, "column {x} channel {c}: {} vs {}", p[c], q[c]);
        }
    }
}

#[test]
fn the_rasterizer_refuses_panoramic_cameras() {
    let mut scene = room();
    scene.cameras[0] = eye(Projection::Cylindrical { hfov_deg: 180.0, near: 0.1, far: 10.0 });
    let e = render(&scene, &settings(Renderer::Raster, 1)).unwrap_err().to_string();
    assert!(e.contains("cylindrical") && e.contains("ray tracer") && e.contains("cube"), "{e}");
    // The ray tracer renders it, and the partial cylinder round-trips its own mapping.
    let mut s = common::with_aovs(&settings(Renderer::Raytrace, 1), &[lambert::Aov::Distance]);
    (s.film.width, s.film.height) = (90, 30);
    let film = render(&scene, &s).unwrap();
    let distance = common::scalar(&film, lambert::Aov::Distance);
    let (lo, hi) = distance.pixels().iter().fold((f32::INFINITY, 0.0f32), |(lo, hi), d| (lo.min(*d), hi.max(*d)));
    assert!(lo > 0.5 && hi < 8.0, "every pixel sees the room: distances {lo} .. {hi}");
}

#[test]
fn scene_files_name_the_panoramic_projections() {
    let load = |camera: &str| {
        let text = format!(
            "[[camera]]\neye = [0, 1, 0]\nlook_at = [0, 1, -1]\n{camera}\n[[object]]\nshape = \"sphere\"\nradius = 1\n"
        );
        lambert::load_scene_str(&text, "pano.toml".as_ref())
    };
    let sph = load("projection = \"spherical\"\nnear = 0.2").unwrap();
    assert_eq!(sph.scene.cameras[0].projection, Projection::Spherical { near: 0.2, far: 1000.0 });
    let cyl = load("projection = \"cylindrical\"\nhfov_deg = 200").unwrap();
    assert!(matches!(cyl.scene.cameras[0].projection, Projection::Cylindrical { hfov_deg, .. } if hfov_deg == 200.0));
    let e = load("projection = \"spherical\"\nfov_deg = 90").unwrap_err().to_string();
    assert!(e.contains("fov_deg") && e.contains("pano.toml:5"), "{e}");
    let e = load("projection = \"cylindrical\"\nhfov_deg = 400").unwrap_err().to_string();
    assert!(e.contains("hfov_deg") && e.contains("(0, 360]"), "{e}");
    assert!(load("hfov_deg = 90").is_err(), "hfov_deg belongs to the cylinder");
}
