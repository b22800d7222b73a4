//! Depth of field (the thin lens of `camera/lens.rs`, traced by the ray tracer): a point on
//! the focal plane stays sharp, a point off it blurs to the circle of confusion the thin-lens
//! geometry predicts (radius A·|d − F|/d on the focal plane); the image is a pure function of
//! the seed, pixel and sample (any thread count, any crop); the scene file's keys and their
//! errors.

mod common;

use lambert::{load_scene_str, Aov, Loaded, RenderSettings, ThinLens};
use std::path::Path;

const W: u32 = 160;
const H: u32 = 120;
const FOV_DEG: f32 = 40.0;

/// The glowing sphere's radius per unit of eye depth: at any depth its image on the focal
/// plane (radius 5 · 0.012 = 0.06, 2 pixels) stays the same, large enough that many samples
/// see it however wide it blurs.
const RADIUS_PER_DEPTH: f32 = 0.012;

/// A small glowing sphere at eye depth `depth` on black, seen by a camera at the origin
/// looking down −z through `lens` (TOML keys of `[[camera]]`).
fn glow(depth: f32, lens: &str, spp: u32) -> Loaded {
    let text = format!(
        r#"
[render]
width = {W}
height = {H}
renderer = "raytrace"
spp = {spp}
sample_pattern = "stratified"
seed = 5

[[camera]]
eye = [0, 0, 0]
look_at = [0, 0, -1]
fov_deg = {FOV_DEG}
{lens}

[[material]]
name = "glow"
ambient = [0, 0, 0]
diffuse = [0, 0, 0]
specular = [0, 0, 0]
emission = [1, 1, 1]

[[object]]
shape = "sphere"
center = [0, 0, {}]
radius = {}
material = "glow"
"#,
        -depth,
        RADIUS_PER_DEPTH * depth
    );
    load_scene_str(&text, Path::new("dof.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// The image's intensity-weighted RMS radius about its centroid, in pixels, and its total.
fn spread(loaded: &Loaded) -> (f64, f64) {
    let film = common::render(&loaded.scene, &loaded.settings).unwrap();
    let (mut sum, mut sx, mut sy) = (0.0f64, 0.0f64, 0.0f64);
    let px = |i: usize| ((i % W as usize) as f64 + 0.5, (i / W as usize) as f64 + 0.5);
    for (i, c) in film.color.pixels().iter().enumerate() {
        let v = f64::from(c.x);
        let (x, y) = px(i);
        (sum, sx, sy) = (sum + v, sx + v * x, sy + v * y);
    }
    let (cx, cy) = (sx / sum, sy / sum);
    let r2 = film.color.pixels().iter().enumerate().fold(0.0, |acc, (i, c)| {
        let (x, y) = px(i);
        acc + f64::from(c.x) * ((x - cx).powi(2) + (y - cy).powi(2))
    }) / sum;
    (r2.sqrt(), sum)
}

#[test]
fn a_point_off_the_focal_plane_blurs_to_the_predicted_circle_of_confusion() {
    let lens = ThinLens { aperture_radius: 0.2, focal_distance: 5.0 };
    let keys = format!("aperture_radius = {}\nfocal_distance = {}", lens.aperture_radius, lens.focal_distance);
    // Pixels per scene unit on the focal plane.
    let scale = f64::from(H) / 2.0 / (f64::from(lens.focal_distance) * (f64::from(FOV_DEG) / 2.0).to_radians().tan());
    let predicted_in_focus =
        ((f64::from(RADIUS_PER_DEPTH * lens.focal_distance) * scale).powi(2) / 2.0 + 1.0 / 6.0).sqrt();
    let mut totals = Vec::new();
    for depth in [2.5f32, 5.0, 10.0] {
        let (rms, total) = spread(&glow(depth, &keys, 64));
        // The image is the sphere's disk (radius s on the focal plane) blurred by the circle
        // of confusion (radius c) and the pixel's box: second moments add, a uniform disk of
        // radius R has R²/2, a pixel 1/6.
        let c = f64::from(lens.blur_radius(depth)) * scale;
        let s = f64::from(RADIUS_PER_DEPTH * lens.focal_distance) * scale;
        let predicted = ((c * c + s * s) / 2.0 + 1.0 / 6.0).sqrt();
        assert!(
            (rms / predicted - 1.0).abs() < 0.03,
            "depth {depth}: RMS radius {rms:.3} px, predicted {predicted:.3}"
        );
        if depth != 5.0 {
            assert!(rms > predicted_in_focus + 1.0, "out of focus: {rms}");
        }
        totals.push(total);
    }
    // A pinhole sees the sphere sharp at any depth.
    let (pinhole, _) = spread(&glow(10.0, "", 64));
    assert!((pinhole / predicted_in_focus - 1.0).abs() < 0.05, "pinhole: {pinhole}");
    // Blurring spreads the light, it does not change how much arrives (to the sampling error).
    let far = totals[2] / spread(&glow(10.0, "", 64)).1;
    assert!((far - 1.0).abs() < 0.05, "energy ratio {far}");
}

#[test]
fn lens_renders_are_deterministic_across_threads_and_crops() {
    let loaded = glow(2.5, "aperture_radius = 0.2\nfocal_distance = 5", 16);
    let mut s = loaded.settings.clone();
    s.film.aovs = vec![Aov::Depth, Aov::ObjectId];
    let one = common::render(&loaded.scene, &RenderSettings { threads: 1, ..s.clone() }).unwrap();
    let two = common::render(&loaded.scene, &RenderSettings { threads: 2, ..s.clone() }).unwrap();
    common::assert_bit_identical(&one, &two, "1 vs 2 threads");
    let crop = common::render(&loaded.scene, &s.clone().with("crop", vec![70, 50, 21, 19]).unwrap()).unwrap();
    for y in 0..19 {
        for x in 0..21 {
            assert_eq!(crop.color.get(x, y).to_array(), one.color.get(70 + x, 50 + y).to_array(), "({x}, {y})");
        }
    }
    // Another seed, other lens points.
    let other = common::render(&loaded.scene, &s.with("seed", 6).unwrap()).unwrap();
    assert_ne!(other.color.pixels(), one.color.pixels());
}

#[test]
fn the_rasterizer_says_it_draws_through_the_pinhole() {
    let loaded = glow(2.5, "aperture_radius = 0.2\nfocal_distance = 5", 1);
    let film = common::render(&loaded.scene, &loaded.settings.clone().with("renderer", "raster").unwrap()).unwrap();
    assert!(film.log.iter().any(|l| l.contains("depth of field")), "{:?}", film.log);
}

#[test]
fn camera_lens_keys() {
    let lens = |keys: &str| glow(3.0, keys, 1).scene.cameras[0].lens;
    // The focal distance defaults to the look-at point's depth.
    assert_eq!(lens("aperture_radius = 0.1"), Some(ThinLens { aperture_radius: 0.1, focal_distance: 1.0 }));
    // f/2 on a 24 mm-high sensor at 40°: focal length 0.012 / tan 20° m, aperture radius a quarter of it.
    let f = lens("f_number = 2\nfocal_distance = 4").unwrap();
    let length = 0.012 / (20f32).to_radians().tan();
    assert!((f.aperture_radius - length / 4.0).abs() < 1e-6 && f.focal_distance == 4.0, "{f:?}");
    let f = lens("f_number = 4\nfocal_length = 0.05\nfocal_distance = 2").unwrap();
    assert!((f.aperture_radius - 0.05 / 8.0).abs() < 1e-7, "{f:?}");
    assert_eq!(lens(""), None);
    let err = |keys: &str| {
        let text = format!(
            "[[camera]]\neye = [0, 0, 0]\nlook_at = [0, 0, -1]\n{keys}\n[[object]]\nshape = \"sphere\"\ncenter = [0, 0, -3]\n"
        );
        load_scene_str(&text, Path::new("dof.toml")).map(|_| ()).unwrap_err().to_string()
    };
    for (keys, says) in [
        ("aperture_radius = -1", "aperture_radius"),
        ("aperture_radius = 0.1\nf_number = 2", "not both"),
        ("focal_distance = 3", "needs `aperture_radius` or `f_number`"),
        ("f_number = 0", "f_number"),
        ("aperture_radius = 0.1\nfocal_distance = 0", "focal_distance"),
        ("aperture_radius = 0.1\nprojection = \"orthographic\"", "needs projection \"perspective\""),
    ] {
        let e = err(keys);
        assert!(e.contains(says) && e.contains("dof.toml"), "{keys}: {e}");
    }
}
