//! Pixel reconstruction filters (`filter`, `filter_radius`): each filter's importance
//! sampling draws offsets with density |f|/∫|f| (a chi-square test), and ray-traced images
//! of analytic scenes show the filters: a half-plane's edge under the box converges to the
//! exact pixel coverage, under the Gaussian it follows the erf profile, and a one-pixel line
//! spreads to exactly the neighbours within each filter's support, by the filter's mass there.
//!
//! The scenes are unlit emissive quads (radiance exactly 1) on a black background, seen by an
//! orthographic camera whose view box is the image: one world unit is one pixel, the pixel
//! (x, y) (from the top left) covers X ∈ [x − w/2, x + 1 − w/2], Y ∈ [h/2 − y − 1, h/2 − y].

mod common;

use lambert::sampling::filter::{Filter, FilterKind, FilterSettings};
use lambert::{Rng, Scene};

/// The filter of `kind` at its default radius.
fn filter(kind: FilterKind) -> Filter {
    Filter::new(&FilterSettings { kind, radius: 0.0 })
}

/// ∫ₐᵇ |f₁| (or f₁ when `signed`) by the midpoint rule on 2000 intervals.
fn integral(f: &Filter, a: f32, b: f32, signed: bool) -> f64 {
    let n = 2000;
    let h = f64::from(b - a) / n as f64;
    (0..n)
        .map(|i| {
            let v = f64::from(f.eval_1d(a + ((i as f64 + 0.5) * h) as f32));
            if signed {
                v
            } else {
                v.abs()
            }
        })
        .sum::<f64>()
        * h
}

#[test]
fn filter_sampling_matches_the_filter_chi_square() {
    // 16 × 16 bins over [−r, r]²; expected masses from the separable |f| = |f₁(x)||f₁(y)|.
    // Bins expecting fewer than 5 samples are pooled. The statistic must stay below
    // dof + 5·√(2·dof) (about 5 standard deviations of the chi-square distribution).
    const BINS: usize = 16;
    const N: usize = 400_000;
    for kind in FilterKind::ALL {
        let f = filter(kind);
        let r = f.radius();
        let edge = |i: usize| -r + 2.0 * r * i as f32 / BINS as f32;
        let total = integral(&f, -r, r, false);
        let mass: Vec<f64> = (0..BINS).map(|i| integral(&f, edge(i), edge(i + 1), false) / total).collect();
        let mut observed = vec![0.0f64; BINS * BINS];
        let mut rng = Rng::new(&[17, kind as u64]);
        let mut wrong_sign = 0;
        for _ in 0..N {
            let s = f.sample([rng.next_f32(), rng.next_f32()]);
            let bin = |v: f32| (((v + r) / (2.0 * r) * BINS as f32) as usize).min(BINS - 1);
            observed[bin(s.offset[1]) * BINS + bin(s.offset[0])] += 1.0;
            // The weight's sign is the filter's (but within a table bin of a zero crossing).
            let v = f.eval(s.offset[0], s.offset[1]);
            if v * s.weight < 0.0 && v.abs() > 1e-3 {
                wrong_sign += 1;
            }
        }
        assert!(wrong_sign < N / 1000, "{kind:?}: {wrong_sign} weights of the wrong sign");
        let (mut chi2, mut cells, mut pooled_o, mut pooled_e) = (0.0, 0, 0.0, 0.0);
        for j in 0..BINS {
            for i in 0..BINS {
                let e = mass[i] * mass[j] * N as f64;
                let o = observed[j * BINS + i];
                if e < 5.0 {
                    (pooled_o, pooled_e) = (pooled_o + o, pooled_e + e);
                } else {
                    chi2 += (o - e) * (o - e) / e;
                    cells += 1;
                }
            }
        }
        if pooled_e > 0.0 {
            chi2 += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e.max(1.0);
            cells += 1;
        }
        let dof = (cells - 1) as f64;
        assert!(chi2 < dof + 5.0 * (2.0 * dof).sqrt(), "{kind:?}: chi² {chi2:.1} with {dof} degrees of freedom");
    }
}

#[test]
fn a_wrong_density_fails_the_chi_square() {
    // The test above has power: the tent's samples binned against the Gaussian's masses.
    const BINS: usize = 16;
    const N: usize = 400_000;
    let (tent, gauss) =
        (Filter::new(&FilterSettings { kind: FilterKind::Tent, radius: 1.5 }), filter(FilterKind::Gaussian));
    let r = 1.5;
    let total = integral(&gauss, -r, r, false);
    let edge = |i: usize| -r + 2.0 * r * i as f32 / BINS as f32;
    let mass: Vec<f64> = (0..BINS).map(|i| integral(&gauss, edge(i), edge(i + 1), false) / total).collect();
    let mut observed = [0.0f64; BINS];
    let mut rng = Rng::new(&[3]);
    for _ in 0..N {
        let x = tent.sample([rng.next_f32(), rng.next_f32()]).offset[0];
        observed[(((x + r) / (2.0 * r) * BINS as f32) as usize).min(BINS - 1)] += 1.0;
    }
    let chi2: f64 = (0..BINS)
        .map(|i| {
            let e = mass[i] * N as f64;
            (observed[i] - e).powi(2) / e
        })
        .sum();
    assert!(chi2 > 1000.0, "chi² {chi2}");
}

/// An orthographic camera over an image `h` pixels high (one world unit per pixel) and `quads`
/// (corner, edge_u, edge_v in pixels-as-world units), each emitting radiance 1.
fn emissive_scene(h: u32, quads: &[([f32; 2], [f32; 2], [f32; 2])]) -> Scene {
    let mut text = format!(
        "background = [0, 0, 0]\n[[camera]]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nprojection = \"orthographic\"\nhalf_height = {}\n\
         [[material]]\nname = \"glow\"\ndiffuse = [0, 0, 0]\nspecular = [0, 0, 0]\nemission = [1, 1, 1]\n",
        h as f32 / 2.0
    );
    for (c, u, v) in quads {
        text += &format!(
            "[[object]]\nshape = \"quad\"\nmaterial = \"glow\"\ncorner = [{}, {}, 0]\nedge_u = [{}, {}, 0]\nedge_v = [{}, {}, 0]\n",
            c[0], c[1], u[0], u[1], v[0], v[1]
        );
    }
    lambert::load_scene_str(&text, "filters.toml".as_ref()).unwrap().scene
}

/// Ray-tracer settings: `w × h`, `spp` Sobol samples, `filter`.
fn traced(w: u32, h: u32, spp: u32, filter: &str) -> lambert::RenderSettings {
    let s = common::rt(w, h).with("spp", spp).and_then(|s| s.with("sample_pattern", "sobol")).unwrap();
    s.with("filter", filter).unwrap()
}

/// Image x of world X, and image y of world Y, in a `w × h` image.
fn world_x(x: f32, w: u32) -> f32 {
    x - w as f32 / 2.0
}

#[test]
fn a_box_filtered_edge_converges_to_the_pixel_coverage() {
    // A half-plane whose edge runs at 30° through the image; 256 Sobol samples per pixel.
    let (w, h) = (24u32, 16u32);
    let (angle, p0) = (30f32.to_radians(), [0.37f32, -0.21f32]);
    let (d, n) = ([angle.cos(), angle.sin()], [-angle.sin(), angle.cos()]);
    let big = 100.0;
    let corner = [p0[0] - big * d[0], p0[1] - big * d[1]];
    let scene = emissive_scene(h, &[(corner, [2.0 * big * d[0], 2.0 * big * d[1]], [big * n[0], big * n[1]])]);
    let film = common::render(&scene, &traced(w, h, 256, "box")).unwrap();
    // The exact coverage of each pixel by n·(P − p0) ≥ 0, by a 256 × 256 midpoint grid.
    let coverage = |x: u32, y: u32| {
        let m = 256;
        let mut inside = 0;
        for j in 0..m {
            for i in 0..m {
                let px = world_x(x as f32 + (i as f32 + 0.5) / m as f32, w);
                let py = h as f32 / 2.0 - (y as f32 + (j as f32 + 0.5) / m as f32);
                if n[0] * (px - p0[0]) + n[1] * (py - p0[1]) >= 0.0 {
                    inside += 1;
                }
            }
        }
        inside as f32 / (m * m) as f32
    };
    let (mut worst, mut sum, mut edge_pixels) = (0.0f32, 0.0f32, 0);
    for y in 0..h {
        for x in 0..w {
            let (c, v) = (coverage(x, y), film.color.get(x, y).x);
            if c > 0.0 && c < 1.0 {
                edge_pixels += 1;
            }
            worst = worst.max((c - v).abs());
            sum += (c - v).abs();
        }
    }
    assert!(edge_pixels > 20, "the edge crosses {edge_pixels} pixels");
    // Sobol points give a 256-sample estimate of a straight edge's coverage within about
    // 1/256 · √2 per pixel; the positions snap to a 1/256 grid (another 1/256 at most).
    assert!(worst < 0.02, "worst pixel error {worst}");
    let mean = sum / (w * h) as f32;
    assert!(mean < 0.002, "mean error {mean}");
}

/// Φ(t) = (1 + erf(t/√2))/2, by Simpson's rule from 0.
fn normal_cdf(t: f64) -> f64 {
    let n = 200;
    let h = t / n as f64;
    let g = |x: f64| (-x * x / 2.0).exp() / (2.0 * std::f64::consts::PI).sqrt();
    let s: f64 = (0..=n)
        .map(|i| {
            g(i as f64 * h)
                * if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                }
        })
        .sum();
    0.5 + s * h / 3.0
}

#[test]
fn a_gaussian_filtered_edge_follows_the_erf_profile() {
    // A vertical edge at image x = 12.3 (covered to its right): pixel x's value is the
    // filter's mass right of the edge, Φ((x + 0.5 − 12.3)/σ) for the untruncated Gaussian
    // (σ = 0.5); the truncation at 3σ moves it by less than 0.007.
    let (w, h) = (24u32, 8u32);
    let xe = 12.3f32;
    let scene = emissive_scene(h, &[([world_x(xe, w), -50.0], [100.0, 0.0], [0.0, 100.0])]);
    let film = common::render(&scene, &traced(w, h, 256, "gaussian")).unwrap();
    let mut blurred = 0;
    for x in 0..w {
        let expect = normal_cdf(f64::from(x as f32 + 0.5 - xe) / 0.5) as f32;
        if expect > 0.01 && expect < 0.99 {
            blurred += 1;
        }
        for y in 0..h {
            let v = film.color.get(x, y).x;
            assert!((v - expect).abs() < 0.015, "pixel ({x}, {y}): {v}, erf profile {expect}");
        }
    }
    assert!(blurred >= 2, "the edge spreads over {blurred} columns");
}

#[test]
fn filters_spread_a_one_pixel_line_over_their_support() {
    // A vertical line covering image column 16 exactly. Column c's value is
    // ∫ over the line of f₁(t − centre) / ∫ f₁: 1 and 0 for the box; for the others, nonzero
    // exactly on the columns whose centres lie within r + 1/2 of the line's centre.
    // Its sides lie half a sample-grid step (1/512) inside the column, between the grid's
    // sample positions, so no sample of a neighbour lands exactly on a side.
    let (w, h) = (33u32, 6u32);
    let (a, b) = (16.0 + 1.0 / 512.0, 17.0 - 1.0 / 512.0);
    let scene = emissive_scene(h, &[([world_x(a, w), -50.0], [b - a, 0.0], [0.0, 100.0])]);
    for kind in FilterKind::ALL {
        let f = filter(kind);
        let film = common::render(&scene, &traced(w, h, 1024, kind.name())).unwrap();
        let total = integral(&f, -f.radius(), f.radius(), true);
        for x in 0..w {
            let centre = x as f32 + 0.5;
            let expect = (integral(&f, a - centre, b - centre, true) / total) as f32;
            for y in 0..h {
                let v = film.color.get(x, y).x;
                assert!((v - expect).abs() < 0.01, "{kind:?}, column {x}: {v}, expected {expect}");
            }
            let within = (centre - 16.5).abs() < f.radius() + 0.5;
            assert_eq!(expect.abs() > 1e-4, within, "{kind:?}, column {x}: {expect}");
        }
        let spread = (0..w).filter(|&x| x != 16 && film.color.get(x, 0).x.abs() > 1e-3).count();
        let expected_spread = match kind {
            FilterKind::Box => 0,
            FilterKind::Tent => 2,
            FilterKind::Gaussian => 2,
            FilterKind::Mitchell => 4,
        };
        assert_eq!(spread, expected_spread, "{kind:?}: neighbours reached");
    }
}

#[test]
fn the_rasterizer_notes_that_it_resolves_with_the_box() {
    let (w, h) = (16u32, 8u32);
    let scene = emissive_scene(h, &[([-4.0, -4.0], [8.0, 0.0], [0.0, 8.0])]);
    let s = common::settings(w, h).with("filter", "gaussian").unwrap();
    let film = common::render(&scene, &s).unwrap();
    assert!(film.log.iter().any(|l| l.contains("filter") && l.contains("box")), "{:?}", film.log);
    let plain = common::render(&scene, &common::settings(w, h)).unwrap();
    assert_eq!(film.color, plain.color, "the rasterizer's image is the box's");
    assert!(plain.log.is_empty(), "{:?}", plain.log);
}
