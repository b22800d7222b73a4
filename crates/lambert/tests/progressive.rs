//! Progressive ray tracing (`time_limit`) and the `sample_count` and `variance` outputs:
//! a render split into passes is the one-pass render of the sample count it reached, bit
//! for bit (colour and every AOV); the variance output is the sample variance of the
//! pixel's samples over their count, checked against one computed here from the samples'
//! own positions on an analytic scene; settings a time limit cannot work with are errors.

mod common;
use common::{all_aovs, assert_bit_identical, test_scene_at};

use lambert::{Aov, AovImage, RenderSettings, SamplePattern, Stat, Vec3};

fn progressive(spp: u32, time_limit: f32) -> RenderSettings {
    let s = common::rt(64, 48).with("spp", spp).and_then(|s| s.with("sample_pattern", "sobol")).unwrap();
    let s = s.with("time_limit", time_limit).and_then(|s| s.with("seed", 5)).unwrap();
    common::with_aovs(&s, &all_aovs())
}

#[test]
fn passes_give_the_one_pass_image_bit_for_bit() {
    // A budget that is never reached: passes of 1, 1, 2, 4 and 5 samples up to spp = 13.
    let scene = test_scene_at(Vec3::ZERO);
    for filter in ["box", "mitchell"] {
        let s = progressive(13, 1.0e6).with("filter", filter).unwrap();
        let passes = common::render(&scene, &s).unwrap();
        assert_eq!(passes.stats.get(Stat::SamplesPerPixel), Some(13.0));
        let one = common::render(&scene, &s.clone().with("time_limit", 0.0).unwrap()).unwrap();
        assert_bit_identical(&one, &passes, &format!("{filter}: 13 samples in passes vs in one"));
        let AovImage::Scalar(count) = passes.aov(Aov::SampleCount).unwrap() else { panic!("scalar") };
        assert!(count.pixels().iter().all(|&c| c == 13.0));
    }
}

#[test]
fn a_time_limited_render_equals_the_render_of_the_count_it_reached() {
    // However far a 50 ms budget gets on this machine, the image is the render with that
    // many samples (a power of two: the passes double).
    let scene = test_scene_at(Vec3::ZERO);
    let s = progressive(4096, 0.05);
    let limited = common::render(&scene, &s).unwrap();
    let n = limited.stats.get(Stat::SamplesPerPixel).unwrap() as u32;
    assert!(n.is_power_of_two() && n < 4096, "reached {n}");
    let exact = s.clone().with("time_limit", 0.0).and_then(|s| s.with("spp", n)).unwrap();
    assert_bit_identical(&common::render(&scene, &exact).unwrap(), &limited, &format!("time limit vs spp {n}"));
}

#[test]
fn the_variance_output_is_the_sample_variance_of_the_mean() {
    // An emissive half-plane x ≥ 7.3 (image pixels) seen orthographically: a sample's
    // radiance is 1 where its position lies right of the edge, else 0, so each pixel's
    // samples are known here from the Sobol pattern's positions (snapped to the 1/256 grid
    // as the renderers do): the pixel is their mean, `variance` is s²/n.
    let (w, h) = (12u32, 4u32);
    let xe = 7.3f32;
    let text = format!(
        "background = [0, 0, 0]\n[[camera]]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nprojection = \"orthographic\"\n\
         half_height = {}\n[[material]]\nname = \"glow\"\ndiffuse = 0\nspecular = 0\nemission = 1\n\
         [[object]]\nshape = \"quad\"\nmaterial = \"glow\"\ncorner = [{}, -50, 0]\nedge_u = [100, 0, 0]\nedge_v = [0, 100, 0]\n",
        h as f32 / 2.0,
        xe - w as f32 / 2.0
    );
    let scene = lambert::load_scene_str(&text, "variance.toml".as_ref()).unwrap().scene;
    let n = 32u32;
    let s = common::rt(w, h).with("spp", n).and_then(|s| s.with("sample_pattern", "sobol")).unwrap();
    let s = common::with_aovs(&s.with("seed", 3).unwrap(), &[Aov::Variance, Aov::SampleCount]);
    let film = common::render(&scene, &s).unwrap();
    let AovImage::Vector(variance) = film.aov(Aov::Variance).unwrap() else { panic!("vector") };
    let mut noisy = 0;
    for y in 0..h {
        for x in 0..w {
            let offsets = lambert::sampling::sample_offsets(SamplePattern::Sobol, n, 3, x, y);
            let values: Vec<f64> = offsets
                .iter()
                .map(|o| if x as f32 + (o[0] * 256.0).floor() / 256.0 >= xe { 1.0 } else { 0.0 })
                .collect();
            let mean = values.iter().sum::<f64>() / f64::from(n);
            let s2 = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / f64::from(n - 1);
            let expect = s2 / f64::from(n);
            let got = variance.get(x, y);
            assert!((f64::from(film.color.get(x, y).x) - mean).abs() < 1e-6, "pixel ({x}, {y}): mean");
            for c in [got.x, got.y, got.z] {
                assert!((f64::from(c) - expect).abs() < 1e-7, "pixel ({x}, {y}): variance {c}, expected {expect}");
            }
            if expect > 0.0 {
                noisy += 1;
            }
        }
    }
    assert_eq!(noisy, h, "one column of pixels straddles the edge");
}

#[test]
fn time_limits_need_an_open_ended_pattern_and_the_ray_tracer() {
    let scene = test_scene_at(Vec3::ZERO);
    let s = progressive(64, 1.0).with("sample_pattern", "stratified").unwrap();
    let e = common::render(&scene, &s).unwrap_err().to_string();
    assert!(e.contains("time_limit") && e.contains("sobol or random"), "{e}");
    let s = progressive(100, 1.0).with("renderer", "raster").unwrap();
    let e = common::render(&scene, &s).unwrap_err().to_string();
    assert!(e.contains("rasterizer") && e.contains("spp"), "{e}");
    let s = progressive(16, 1.0).with("renderer", "raster").unwrap();
    let e = common::render(&scene, &s).unwrap_err().to_string();
    assert!(e.contains("time_limit") && e.contains("raytrace"), "{e}");
}
