//! The `crop` setting: a window of the image rendered alone is that window of the whole
//! image's render, bit for bit (colour and every AOV), for both renderers, every visibility
//! method, jittered samples and an environment background; and windows rendered apart and
//! pasted together ([`Film::paste`]) are the whole image. This is what tiles rendered on
//! other machines (the Python package's Ray rendering) rely on.

mod common;
use common::{all_aovs, assert_bit_identical, test_scene_at};

use lambert::{AovImage, Crop, Film, RenderSettings, Scene, Vec3};
use std::path::Path;

/// Panics unless `part` is the window `c` of `whole`, every channel's bits.
fn assert_window(whole: &Film, part: &Film, c: Crop, what: &str) {
    assert_eq!((part.width(), part.height()), (c.width, c.height), "{what}: size");
    let bits = |v: &Vec3| v.to_array().map(f32::to_bits);
    for y in 0..c.height {
        for x in 0..c.width {
            let (a, b) = (whole.color.get(c.x + x, c.y + y), part.color.get(x, y));
            assert_eq!(bits(a), bits(b), "{what}: colour at ({}, {}): {a} vs {b}", c.x + x, c.y + y);
        }
    }
    assert_eq!(whole.aovs.len(), part.aovs.len(), "{what}: AOVs");
    for ((aov, w), (_, p)) in whole.aovs.iter().zip(&part.aovs) {
        for y in 0..c.height {
            for x in 0..c.width {
                let (wx, wy) = (c.x + x, c.y + y);
                let same = match (w, p) {
                    (AovImage::Scalar(w), AovImage::Scalar(p)) => w.get(wx, wy).to_bits() == p.get(x, y).to_bits(),
                    (AovImage::Vector(w), AovImage::Vector(p)) => bits(w.get(wx, wy)) == bits(p.get(x, y)),
                    (AovImage::Id(w), AovImage::Id(p)) => w.get(wx, wy) == p.get(x, y),
                    _ => false,
                };
                assert!(same, "{what}: {aov:?} differs at ({wx}, {wy})");
            }
        }
    }
}

/// Windows of a `w × h` image: inside one tile, across tile corners (the rasterizer's 64 and
/// the ray tracer's 4 pixels), single pixels at the corners, a tile-aligned one, a strip and
/// the whole image.
fn windows(w: u32, h: u32) -> Vec<Crop> {
    let c = |x, y, width, height| Crop { x, y, width, height };
    vec![
        c(37, 61, 70, 45),
        c(5, 6, 3, 2),
        c(0, 0, 1, 1),
        c(w - 1, h - 1, 1, 1),
        c(64, 64, 64, 64),
        c(0, 66, w, 1),
        c(w - 13, 0, 13, h),
        c(0, 0, w, h),
    ]
}

fn cropped(s: &RenderSettings, c: Crop) -> RenderSettings {
    s.clone().with("crop", vec![c.x, c.y, c.width, c.height]).unwrap()
}

/// Every window of [`windows`] rendered alone equals the whole render's window, and the
/// image cut into uneven pieces, rendered apart and pasted, equals the whole render.
fn check(scene: &Scene, s: &RenderSettings, what: &str) {
    let whole = common::render(scene, s).unwrap_or_else(|e| panic!("{what}: {e}"));
    let (w, h) = (s.film.width, s.film.height);
    for c in windows(w, h) {
        let part = common::render(scene, &cropped(s, c)).unwrap_or_else(|e| panic!("{what} {c:?}: {e}"));
        assert_window(&whole, &part, c, &format!("{what}, crop {c:?}"));
    }
    let mut pasted = Film::blank(w, h, &s.film.aovs);
    let (xs, ys) = ([0, 50, 129, w], [0, 3, 70, h]);
    for y in ys.windows(2) {
        for x in xs.windows(2) {
            let c = Crop { x: x[0], y: y[0], width: x[1] - x[0], height: y[1] - y[0] };
            let part = common::render(scene, &cropped(s, c)).unwrap();
            pasted.paste(&part, c.x, c.y).unwrap();
        }
    }
    assert_bit_identical(&whole, &pasted, &format!("{what}: pasted pieces"));
}

fn base(w: u32, h: u32) -> RenderSettings {
    let mut s = RenderSettings::default();
    for (k, v) in [("width", w), ("height", h), ("spp", 4)] {
        s.set(k, v).unwrap();
    }
    s.set("sample_pattern", "stratified").unwrap();
    s.set("seed", 11).unwrap();
    s.film.aovs = all_aovs();
    s
}

#[test]
fn crops_of_the_test_scene_are_windows_of_the_whole() {
    let scene = test_scene_at(Vec3::ZERO);
    let s = base(160, 140);
    check(&scene, &s, "raster z-buffer");
    check(&scene, &s.clone().with("visibility", "painter").unwrap(), "raster painter");
    check(&scene, &s.clone().with("visibility", "bsp").unwrap(), "raster bsp");
    check(&scene, &s.clone().with("renderer", "raytrace").unwrap(), "raytrace");
    check(&scene, &s.clone().with("renderer", "path").unwrap().with("max_depth", 3).unwrap(), "path");
    // Filtered: each pixel's samples reach past it (Gaussian radius 1.5) but are its own.
    let filtered = s.clone().with("renderer", "raytrace").and_then(|s| s.with("sample_pattern", "sobol")).unwrap();
    check(&scene, &filtered.clone().with("filter", "gaussian").unwrap(), "raytrace gaussian filter, sobol");
    check(&scene, &filtered.with("filter", "mitchell").unwrap(), "raytrace mitchell filter, sobol");
    let mut one = s.clone().with("renderer", "raytrace").unwrap().with("spp", 1).unwrap();
    one.film.aovs.clear();
    check(&scene, &one, "raytrace spp 1, packets, no AOVs");
    let mut one = s.with("spp", 1).unwrap();
    one.film.aovs.clear();
    check(&scene, &one, "raster spp 1, no AOVs");
}

#[test]
fn crops_of_the_showcase_are_windows_of_the_whole() {
    // Textures, shadow maps, normal maps, an environment behind everything.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/showcase.toml");
    let loaded = lambert::load(&path).unwrap();
    let mut s = loaded.settings.clone();
    s.set("width", 160).unwrap();
    s.set("height", 140).unwrap();
    s.set("spp", 4).unwrap();
    s.set("sample_pattern", "stratified").unwrap();
    s.film.aovs = all_aovs();
    check(&loaded.scene, &s, "showcase raster");
    check(&loaded.scene, &s.with("renderer", "raytrace").unwrap(), "showcase raytrace");
}

#[test]
fn bad_crops_name_the_setting() {
    let mut s = RenderSettings::default();
    for (bad, says) in [
        ("crop=[0, 0, 0, 5]", "empty window"),
        ("crop=[0, 0, 5]", "expected 4 integers"),
        ("crop=[0, -1, 5, 5]", "is not in 0..="),
        ("crop=\"top\"", "expected a list of 4 integers"),
    ] {
        let e = s.set_assignment(bad).unwrap_err().to_string();
        assert!(e.contains("crop") && e.contains(says), "{bad}: {e}");
    }
    s.set_assignment("crop=[600, 0, 41, 10]").unwrap();
    let e = s.validate().unwrap_err().to_string();
    assert!(e.contains("crop") && e.contains("reaches past the 640×480 image"), "{e}");
    s.set_assignment("crop=[]").unwrap();
    assert_eq!(s, RenderSettings::default());
    let mut film = Film::blank(10, 10, &[]);
    let e = film.paste(&Film::blank(4, 4, &[]), 8, 0).unwrap_err().to_string();
    assert!(e.contains("reaches past the 10×10 image"), "{e}");
    let e = film.paste(&Film::blank(4, 4, &[lambert::Aov::Depth]), 0, 0).unwrap_err().to_string();
    assert!(e.contains("AOVs"), "{e}");
}
