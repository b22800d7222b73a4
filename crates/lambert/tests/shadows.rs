//! Shadow maps in the rasterizer (issue 10): no acne on lit surfaces, and a sphere's shadow
//! on a floor that matches the ray tracer's shadow rays on all but the pixels along the
//! outline, for directional, spot and point lights.

mod common;

use lambert::{Aov, Film, Image, Loaded, Prepared, RenderSettings, Renderer, Stat, Vec3};
use std::path::Path;

/// A floor, optionally a sphere above it, and one light of `light` (a `[[light]]` body);
/// white diffuse surfaces with no ambient light, so a lit pixel is n̂·l̂ × the light.
fn scene(light: &str, sphere: bool) -> Loaded {
    let ball = if sphere {
        "[[object]]\nmaterial = \"white\"\nshape = \"sphere\"\ncenter = [0, 1.2, 0]\nradius = 1\n"
    } else {
        ""
    };
    let text = format!(
        r#"
background = [0, 0, 0]
[[camera]]
eye = [0, 7, 7]
look_at = [0, 0, 0]
fov_deg = 45
[[material]]
name = "white"
diffuse = 1
[[light]]
{light}
[[object]]
material = "white"
shape = "quad"
corner = [-6, 0, 6]
edge_u = [12, 0, 0]
edge_v = [0, 0, -12]
{ball}"#
    );
    lambert::load_scene_str(&text, Path::new("shadows-test.toml")).expect("test scene loads")
}

const SUN: &str = "type = \"directional\"\ndirection = [-0.5, -1, -0.3]\ncolor = 1";
const LOW_SUN: &str = "type = \"directional\"\ndirection = [-1, -0.3, 0.2]\ncolor = 1";
const LAMP: &str = "type = \"point\"\nposition = [1.5, 5, 1]\ncolor = 1\nintensity = 25";
const SPOT: &str =
    "type = \"spot\"\nposition = [1.5, 5, 1]\ndirection = [-1.5, -4, -1]\ncolor = 1\nintensity = 25\nouter_angle_deg = 40";

fn render(loaded: &Loaded, renderer: Renderer, set: &[(&str, &str)]) -> Film {
    let mut s = RenderSettings { renderer, ..common::settings(160, 120) };
    s.film.aovs = vec![Aov::ObjectId];
    for (k, v) in set {
        s.set_assignment(&format!("{k}={v}")).unwrap();
    }
    lambert::render(&Prepared::new(loaded.scene.clone()).unwrap(), &s).unwrap()
}

fn luminance(film: &Film) -> Image<f32> {
    let c = &film.color;
    let mut out = Image::new(c.width(), c.height(), 0.0);
    for y in 0..c.height() {
        for x in 0..c.width() {
            *out.get_mut(x, y) = c.get(x, y).dot(Vec3::splat(1.0 / 3.0));
        }
    }
    out
}

#[test]
fn lit_surfaces_show_no_acne() {
    // Nothing stands between these surfaces and the light: wherever the surface faces it
    // (n̂·l̂ ≥ 0.15, down to a light 81° from the normal), the shadow-mapped image is the
    // unshadowed one, texel for texel, with every filter.
    for light in [SUN, LOW_SUN, LAMP, SPOT] {
        for sphere_only in [false, true] {
            let loaded = if sphere_only { sphere_alone(light) } else { scene(light, false) };
            let plain = luminance(&render(&loaded, Renderer::Raster, &[]));
            for pcf in ["0", "1", "2"] {
                let mapped =
                    luminance(&render(&loaded, Renderer::Raster, &[("shadow_maps", "true"), ("shadow_pcf", pcf)]));
                let acne = plain.pixels().iter().zip(mapped.pixels()).filter(|(p, m)| **p >= 0.15 && p != m).count();
                assert_eq!(acne, 0, "{light} (sphere: {sphere_only}), pcf {pcf}: {acne} lit pixels darkened");
            }
        }
    }
}

/// The sphere with no floor, for self-shadowing.
fn sphere_alone(light: &str) -> Loaded {
    let mut loaded = scene(light, true);
    loaded.scene.objects.remove(0);
    loaded
}

/// Pixels of the floor in shadow: darker than half the unshadowed floor there.
fn shadowed(film: &Film, plain: &Image<f32>, floor: &dyn Fn(u32, u32) -> bool) -> Image<bool> {
    let l = luminance(film);
    let mut out = Image::new(l.width(), l.height(), false);
    for y in 0..l.height() {
        for x in 0..l.width() {
            *out.get_mut(x, y) = floor(x, y) && *plain.get(x, y) > 0.02 && *l.get(x, y) < 0.5 * *plain.get(x, y);
        }
    }
    out
}

/// Whether a pixel within `r` pixels of (x, y) differs from it in `mask`.
fn near_edge(mask: &Image<bool>, x: u32, y: u32, r: i64) -> bool {
    let v = *mask.get(x, y);
    (-r..=r).any(|dy| {
        (-r..=r).any(|dx| {
            let (i, j) = (x as i64 + dx, y as i64 + dy);
            i >= 0
                && j >= 0
                && i < mask.width() as i64
                && j < mask.height() as i64
                && *mask.get(i as u32, j as u32) != v
        })
    })
}

#[test]
fn a_spheres_shadow_matches_the_ray_traced_one_but_along_the_outline() {
    // The rasterizer's tessellated sphere and its map's texels against the ray tracer's
    // exact sphere and shadow rays: every pixel that disagrees lies within 2 pixels of the
    // ray-traced shadow's outline, and there is at most one for every five outline pixels.
    for light in [SUN, LAMP, SPOT] {
        let loaded = scene(light, true);
        let traced = render(&loaded, Renderer::Raytrace, &[]);
        let plain = luminance(&render(&loaded, Renderer::Raster, &[]));
        let ids = common::ids(&traced, Aov::ObjectId).clone();
        let floor = |x: u32, y: u32| *ids.get(x, y) == 0;
        let truth = shadowed(&traced, &plain, &floor);
        let outline = (0..truth.height())
            .flat_map(|y| (0..truth.width()).map(move |x| (x, y)))
            .filter(|&(x, y)| *truth.get(x, y) && near_edge(&truth, x, y, 1))
            .count();
        let area = truth.pixels().iter().filter(|&&s| s).count();
        assert!(area > 200 && outline > 20, "{light}: the shadow is on screen ({area} pixels, outline {outline})");
        for pcf in ["0", "1"] {
            let mapped = render(&loaded, Renderer::Raster, &[("shadow_maps", "true"), ("shadow_pcf", pcf)]);
            let got = shadowed(&mapped, &plain, &floor);
            let mut wrong = 0;
            for y in 0..got.height() {
                for x in 0..got.width() {
                    if got.get(x, y) != truth.get(x, y) {
                        assert!(
                            near_edge(&truth, x, y, 2),
                            "{light}, pcf {pcf}: ({x}, {y}) is wrong away from the outline"
                        );
                        wrong += 1;
                    }
                }
            }
            eprintln!("{light:?}, pcf {pcf}: {wrong} of {area} shadow pixels differ, outline {outline}");
            assert!(wrong * 5 <= outline, "{light}, pcf {pcf}: {wrong} pixels differ (outline {outline})");
        }
    }
}

#[test]
fn nearest_comparisons_are_hard_and_pcf_softens_only_the_edge() {
    let loaded = scene(SUN, true);
    let plain = luminance(&render(&loaded, Renderer::Raster, &[]));
    let partial = |pcf: &str| {
        let l = luminance(&render(&loaded, Renderer::Raster, &[("shadow_maps", "true"), ("shadow_pcf", pcf)]));
        let ids = common::ids(&render(&loaded, Renderer::Raster, &[]), Aov::ObjectId).clone();
        (0..l.height())
            .flat_map(|y| (0..l.width()).map(move |x| (x, y)))
            .filter(|&(x, y)| *ids.get(x, y) == 0 && *plain.get(x, y) > 0.02)
            .filter(|&(x, y)| {
                let f = *l.get(x, y) / *plain.get(x, y);
                f > 0.02 && f < 0.98
            })
            .count()
    };
    // One comparison per pixel and no antialiasing: a floor pixel is lit or not.
    assert_eq!(partial("0"), 0);
    let (one, three) = (partial("1"), partial("3"));
    assert!(one > 0 && three > one, "wider filters soften more pixels ({one}, {three})");
}

#[test]
fn maps_are_sized_by_the_settings_and_reported() {
    let texels = |light: &str, size: &str| {
        let film = render(&scene(light, true), Renderer::Raster, &[("shadow_maps", "true"), ("shadow_map_size", size)]);
        (film.stats.get(Stat::ShadowMapTexels), film.stats.get(Stat::ShadowMapMs).is_some())
    };
    assert_eq!(texels(SUN, "512"), (Some(512.0 * 512.0), true));
    assert_eq!(texels(SPOT, "256"), (Some(256.0 * 256.0), true));
    assert_eq!(texels(LAMP, "256"), (Some(6.0 * 128.0 * 128.0), true), "a cube of half-size faces");
    let film = render(&scene(SUN, true), Renderer::Raster, &[]);
    assert_eq!(film.stats.get(Stat::ShadowMapTexels), None, "off by default");
}

#[test]
fn shadow_settings_are_checked() {
    let mut s = RenderSettings::default();
    for bad in ["shadow_map_size=8", "shadow_map_size=100000", "shadow_bias=-1", "shadow_pcf=99", "shadow_maps=maybe"] {
        let e = s.set_assignment(bad).unwrap_err().to_string();
        assert!(e.contains(bad.split('=').next().unwrap()), "{bad}: {e}");
    }
}

#[test]
fn shadowed_renders_are_the_same_for_any_thread_count() {
    let loaded = scene(LAMP, true);
    let at = |threads: &str| {
        render(&loaded, Renderer::Raster, &[("shadow_maps", "true"), ("threads", threads), ("shading", "gouraud")])
            .color
    };
    assert_eq!(at("1").pixels(), at("2").pixels());
    let phong =
        |threads: &str| render(&loaded, Renderer::Raster, &[("shadow_maps", "true"), ("threads", threads)]).color;
    assert_eq!(phong("1").pixels(), phong("3").pixels());
}

#[test]
fn maps_are_kept_across_frames_directional_ones_for_their_view() {
    for light in [LAMP, SPOT, SUN] {
        let loaded = scene(light, true);
        let prepared = Prepared::new(loaded.scene.clone()).unwrap();
        let settings = |set: &[(&str, &str)]| {
            let mut s = RenderSettings { renderer: Renderer::Raster, ..common::settings(80, 60) };
            for (k, v) in [("shadow_maps", "true")].iter().chain(set) {
                s.set_assignment(&format!("{k}={v}")).unwrap();
            }
            s
        };
        let frame = |set: &[(&str, &str)]| lambert::render(&prepared, &settings(set)).unwrap();
        let (first, second) = (frame(&[]), frame(&[]));
        assert_eq!(first.stats.get(Stat::ShadowMapsReused), Some(0.0), "{light}: first frame");
        assert_eq!(second.stats.get(Stat::ShadowMapsReused), Some(1.0), "{light}: second frame");
        common::assert_bit_identical(&first, &second, light);
        // A window of the same view (a tile rendered apart) reuses the map too.
        let tile = frame(&[("crop", "[10, 20, 30, 20]")]);
        assert_eq!(tile.stats.get(Stat::ShadowMapsReused), Some(1.0), "{light}: a tile");
        // Other map settings are other maps.
        let resized = frame(&[("shadow_map_size", "512")]);
        assert_eq!(resized.stats.get(Stat::ShadowMapsReused), Some(0.0), "{light}: another size");
        // Another view: a directional light's map is fitted to it, the others' are kept.
        let camera = common::camera(Vec3::new(1.5, 2.5, 5.0), Vec3::ZERO);
        let moved = lambert::render_view(&prepared, &settings(&[]), &camera, &lambert::Silent).unwrap();
        let kept = if light == SUN { 0.0 } else { 1.0 };
        assert_eq!(moved.stats.get(Stat::ShadowMapsReused), Some(kept), "{light}: another view");
    }
}
