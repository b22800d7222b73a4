//! Golden images: every scene in `scenes/` rendered at its own small size (the showcase at
//! 128×96) and compared with `tests/golden/scenes/<name>.png`.
//!
//! Metric: the 8-bit sRGB images may differ by at most one step (1/255) on any channel, on
//! all but 0.1% of pixels, and by at most 8 steps anywhere (rounding of float lighting can
//! flip a value across a step; a wrong feature changes far more). On failure the actual,
//! expected and difference images are written to `target/golden-failures/`.
//! `BLESS=1 cargo test --test golden` rewrites the references.

mod common;

use lambert::image::io::{read_image_encoded, write_png_rgb8};
use lambert::image::tonemap::to_srgb8;
use lambert::image::Image;
use lambert::RenderSettings;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn render_scene(name: &str) -> Image<[u8; 3]> {
    let path = root().join("scenes").join(format!("{name}.toml"));
    let loaded = lambert::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let mut settings: RenderSettings = loaded.settings;
    if settings.film.width > 128 {
        let h = (settings.film.height as u64 * 128 / settings.film.width as u64).max(1);
        settings.set("width", 128).unwrap();
        settings.set("height", h).unwrap();
    }
    let film = common::render(&loaded.scene, &settings).unwrap_or_else(|e| panic!("{name}: {e}"));
    film.color.map(|c| to_srgb8(*c, settings.output.exposure, settings.output.tonemap))
}

fn check(name: &str) {
    let actual = render_scene(name);
    let reference = root().join("crates/lambert/tests/golden/scenes").join(format!("{name}.png"));
    if std::env::var_os("BLESS").is_some() {
        write_png_rgb8(&reference, &actual).unwrap();
        return;
    }
    let (expected, _) = read_image_encoded(&reference)
        .unwrap_or_else(|e| panic!("{name}: no reference ({e}); run BLESS=1 cargo test --test golden"));
    let expected = expected.map(|c| c.to_array().map(|v| (v * 255.0).round() as u8));
    let size_ok = (expected.width(), expected.height()) == (actual.width(), actual.height());
    let (mut off_by_more, mut worst) = (0usize, 0u8);
    if size_ok {
        for (a, e) in actual.pixels().iter().zip(expected.pixels()) {
            let d = (0..3).map(|k| a[k].abs_diff(e[k])).max().unwrap_or(0);
            worst = worst.max(d);
            off_by_more += (d > 1) as usize;
        }
    }
    let allowed = actual.pixels().len() / 1000;
    if !size_ok || off_by_more > allowed || worst > 8 {
        let dir = root().join("target/golden-failures");
        std::fs::create_dir_all(&dir).unwrap();
        write_png_rgb8(&dir.join(format!("{name}.actual.png")), &actual).unwrap();
        write_png_rgb8(&dir.join(format!("{name}.expected.png")), &expected).unwrap();
        if size_ok {
            let diff = Image::from_vec(
                actual.width(),
                actual.height(),
                actual
                    .pixels()
                    .iter()
                    .zip(expected.pixels())
                    .map(|(a, e)| [0, 1, 2].map(|k| a[k].abs_diff(e[k]).saturating_mul(16)))
                    .collect(),
            )
            .unwrap();
            write_png_rgb8(&dir.join(format!("{name}.diff.png")), &diff).unwrap();
        }
        panic!(
            "{name}: {} pixels differ by more than 1/255 (allowed {allowed}), worst {worst}/255; size ok: {size_ok}; see {}",
            off_by_more,
            dir.display()
        );
    }
}

macro_rules! golden {
    ($($name:ident),* $(,)?) => {
        $(#[test] fn $name() { check(stringify!($name)); })*
        const NAMES: &[&str] = &[$(stringify!($name)),*];
    };
}

golden!(
    antialias,
    camera_frustum,
    camera_intrinsics,
    camera_orthographic,
    clipping_near,
    cornell_mitsuba,
    hierarchy,
    light_ambient,
    light_directional,
    light_point,
    light_spot,
    shading_flat,
    shading_gouraud,
    shading_phong,
    shadow_maps,
    showcase,
    specular_blinn,
    specular_phong,
    texture_filters,
    trace_shapes,
    trace_whitted,
    visibility_painter,
    visibility_zfighting,
);

#[test]
fn every_scene_has_a_golden_test() {
    let mut found: Vec<String> = std::fs::read_dir(root().join("scenes"))
        .unwrap()
        .filter_map(|e| Some(e.ok()?.path()).filter(|p| p.extension().is_some_and(|x| x == "toml")))
        .filter_map(|p| p.file_stem()?.to_str().map(String::from))
        .collect();
    found.sort();
    let mut names: Vec<String> = NAMES.iter().map(|s| s.to_string()).collect();
    names.sort();
    assert_eq!(found, names, "add a golden!() entry for each scene");
}

#[test]
fn feature_variants_really_differ() {
    // The per-feature scenes must show their feature: flat ≠ Gouraud ≠ Phong, Phong ≠ Blinn.
    let differ = |a: &str, b: &str| {
        let (x, y) = (render_scene(a), render_scene(b));
        x.pixels().iter().zip(y.pixels()).filter(|(p, q)| p != q).count()
    };
    assert!(differ("shading_flat", "shading_gouraud") > 100);
    assert!(differ("shading_gouraud", "shading_phong") > 100);
    assert!(differ("specular_phong", "specular_blinn") > 100);
}
