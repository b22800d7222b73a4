//! Coverage (alpha) in both renderers (issue 10): masked materials cut holes that the camera
//! and the shadows (shadow rays and shadow maps) see alike; blended ones composite "over",
//! far to near whatever the submission order, without entering the outputs other than
//! colour; blended occluders let 1 − α of the light through shadow rays.

mod common;

use lambert::{Aov, Film, Loaded, Prepared, RenderSettings, Renderer, Vec3};
use std::path::Path;

fn load(text: &str) -> Loaded {
    lambert::load_scene_str(text, Path::new("alpha-test.toml")).expect("test scene loads")
}

fn render(loaded: &Loaded, renderer: Renderer, (w, h): (u32, u32), set: &[(&str, &str)]) -> Film {
    let mut s = RenderSettings { renderer, ..common::settings(w, h) };
    for (k, v) in set {
        s.set_assignment(&format!("{k}={v}")).unwrap();
    }
    lambert::render(&Prepared::new(loaded.scene.clone()).unwrap(), &s).unwrap()
}

/// A 2 × 2 quad in z = 0 with a 4 × 4-cell black-and-white checker as its opacity (alpha
/// mode `mode`), green, in front of a red wall at z = −1, lit by ambient light 1, seen
/// from (0, 0, 3).
fn checker_leaf(mode: &str) -> String {
    format!(
        r#"
background = [0, 0, 1]
[[camera]]
eye = [0, 0, 3]
look_at = [0, 0, 0]
fov_deg = 40
[[material]]
name = "leaf"
diffuse = [0, 1, 0]
alpha_mode = "{mode}"
texture_filter = "nearest"
opacity_texture = {{ pattern = "checker", size = 64, cells = 4, colors = [[1, 1, 1], [0, 0, 0]] }}
[[material]]
name = "wall"
diffuse = [1, 0, 0]
[[light]]
type = "ambient"
color = 1
[[object]]
name = "leaf"
material = "leaf"
shape = "quad"
corner = [-1, -1, 0]
edge_u = [2, 0, 0]
edge_v = [0, 2, 0]
[[object]]
name = "wall"
material = "wall"
shape = "quad"
corner = [-3, -3, -1]
edge_u = [6, 0, 0]
edge_v = [0, 6, 0]
"#
    )
}

#[test]
fn masked_surfaces_have_the_holes_of_their_alpha_test_in_both_renderers() {
    let loaded = load(&checker_leaf("mask"));
    let (w, h) = (96, 96);
    let cam = &loaded.scene.cameras[0];
    let films =
        [Renderer::Raster, Renderer::Raytrace].map(|r| render(&loaded, r, (w, h), &[("aovs", "[\"object_id\"]")]));
    // Where each pixel's ray meets the leaf's plane, and the checker cell there.
    let mut parity_green = [[0usize; 2]; 2];
    let mut agree = 0;
    let mut inside = 0;
    for y in 0..h {
        for x in 0..w {
            let (o, d) = common::pixel_ray(cam, w, h, x, y);
            let p = o + d * (-o.z / d.z);
            let (u, v) = ((p.x + 1.0) / 2.0, (p.y + 1.0) / 2.0);
            let cell = |t: f32| t * 4.0;
            // Away from the quad's border and the cells' edges (a pixel is 0.03 wide here).
            let margin = |t: f32| (cell(t) - cell(t).round()).abs() > 0.1;
            if !(0.0..1.0).contains(&u) || !(0.0..1.0).contains(&v) || !margin(u) || !margin(v) {
                continue;
            }
            inside += 1;
            let parity = ((cell(u).floor() + cell(v).floor()) as usize) % 2;
            let [a, b] = [&films[0], &films[1]].map(|f| *f.color.get(x, y));
            for c in [a, b] {
                let green = c.y > 0.99 && c.x < 0.01;
                let red = c.x > 0.99 && c.y < 0.01;
                assert!(green || red, "pixel ({x}, {y}) is {c}: the leaf or the wall, never a mix");
                parity_green[parity][green as usize] += 1;
            }
            agree += ((a - b).abs().max_element() < 1e-3) as usize;
            // The outputs see the hole too: the wall's id where the leaf is cut away.
            for f in &films {
                let id = *common::ids(f, Aov::ObjectId).get(x, y);
                let green = f.color.get(x, y).y > 0.5;
                assert_eq!(id, if green { 0 } else { 1 }, "object id at ({x}, {y})");
            }
        }
    }
    assert!(inside > 4000, "{inside} pixels tested");
    assert_eq!(agree, inside, "the renderers agree away from edges");
    // One parity of cells is all leaf and the other all wall.
    let [[p0_red, p0_green], [p1_red, p1_green]] = parity_green;
    assert!((p0_red == 0 && p1_green == 0) || (p0_green == 0 && p1_red == 0), "cells by parity: {parity_green:?}");
    // Opaque, the same material covers everything.
    let opaque = load(&checker_leaf("opaque"));
    let centre = render(&opaque, Renderer::Raster, (w, h), &[]);
    assert!(centre.color.get(w / 2 + 5, h / 2 + 5).y > 0.99);
}

/// A sun at 45° (direction (1, −1, 0)) over a white floor at y = −1, and a 1 × 1 checker
/// leaf (alpha mode `mode`) at y = 0 whose shadow falls on x ∈ [−0.5, 0.5]; seen from
/// above, clear of the leaf.
fn leaf_shadow(mode: &str) -> String {
    format!(
        r#"
[[camera]]
eye = [0, 3, 3]
look_at = [0, -1, 0]
fov_deg = 30
[[material]]
name = "leaf"
diffuse = [0, 1, 0]
alpha_mode = "{mode}"
texture_filter = "nearest"
opacity_texture = {{ pattern = "checker", size = 64, cells = 4, colors = [[1, 1, 1], [0, 0, 0]] }}
[[material]]
name = "floor"
diffuse = 1
[[light]]
type = "directional"
direction = [1, -1, 0]
[[light]]
type = "ambient"
color = 0.1
[[object]]
material = "leaf"
shape = "quad"
corner = [-1.5, 0, 0.5]
edge_u = [1, 0, 0]
edge_v = [0, 0, -1]
[[object]]
material = "floor"
shape = "quad"
corner = [-4, -1, 4]
edge_u = [8, 0, 0]
edge_v = [0, 0, -8]
"#
    )
}

/// The floor pixels whose point is shadowed by the leaf's square (the point + (−1, 1, 0)
/// lands inside it, away from its border), and for each renderer whether they are lit.
fn shadow_region(loaded: &Loaded, films: &[Film]) -> Vec<Vec<bool>> {
    let cam = &loaded.scene.cameras[0];
    let (w, h) = (films[0].width(), films[0].height());
    let mut lit = vec![Vec::new(); films.len()];
    for y in 0..h {
        for x in 0..w {
            let (o, d) = common::pixel_ray(cam, w, h, x, y);
            let p = o + d * ((-1.0 - o.y) / d.y);
            let q = p + Vec3::new(-1.0, 1.0, 0.0);
            let (u, v) = (q.x + 1.5, 0.5 - q.z);
            let cell = |t: f32| t * 4.0;
            let margin = |t: f32| (cell(t) - cell(t).round()).abs() > 0.15;
            if (0.0..1.0).contains(&u) && (0.0..1.0).contains(&v) && margin(u) && margin(v) {
                for (l, f) in lit.iter_mut().zip(films) {
                    l.push(f.color.get(x, y).x > 0.4);
                }
            }
        }
    }
    lit
}

#[test]
fn masked_surfaces_cast_the_shadow_of_their_alpha_by_rays_and_by_shadow_maps() {
    let set = [("shadow_maps", "true"), ("shadow_pcf", "0"), ("shadow_map_size", "2048")];
    let render_both = |text: &str| {
        let loaded = load(text);
        let films = [Renderer::Raytrace, Renderer::Raster].map(|r| render(&loaded, r, (128, 96), &set));
        shadow_region(&loaded, &films)
    };
    let lit = render_both(&leaf_shadow("mask"));
    assert!(lit[0].len() > 300, "{} pixels in the shadow's region", lit[0].len());
    for (name, l) in ["shadow rays", "shadow map"].iter().zip(&lit) {
        let fraction = l.iter().filter(|&&b| b).count() as f32 / l.len() as f32;
        assert!((0.4..0.6).contains(&fraction), "{name}: {fraction} of the checker's shadow is lit");
    }
    let differ = lit[0].iter().zip(&lit[1]).filter(|(a, b)| a != b).count();
    assert!(differ * 50 < lit[0].len(), "{differ} of {} pixels differ between rays and maps", lit[0].len());
    // The same leaf opaque shadows the whole square.
    let lit = render_both(&leaf_shadow("opaque"));
    assert!(lit.iter().all(|l| l.iter().all(|&b| !b)), "an opaque leaf's shadow is whole");
}

/// Emission-only quads (no light): a red wall at z = −1; a green half-covering quad at z = 0
/// and a blue smaller one at z = 0.5, both blended at opacity 0.5 (the nearer one first in
/// the file, so submission order alone would composite them the wrong way round).
const STACK: &str = r#"
[[camera]]
eye = [0, 0, 3]
look_at = [0, 0, 0]
fov_deg = 40
[[material]]
name = "blue"
diffuse = 0
emission = [0, 0, 1]
alpha_mode = "blend"
opacity = 0.5
[[material]]
name = "green"
diffuse = 0
emission = [0, 1, 0]
alpha_mode = "blend"
opacity = 0.5
[[material]]
name = "wall"
diffuse = 0
emission = [1, 0, 0]
[[object]]
material = "blue"
shape = "quad"
corner = [-0.4, -0.4, 0.5]
edge_u = [0.8, 0, 0]
edge_v = [0, 0.8, 0]
[[object]]
material = "green"
shape = "quad"
corner = [-1, -1, 0]
edge_u = [2, 0, 0]
edge_v = [0, 2, 0]
[[object]]
material = "wall"
shape = "quad"
corner = [-3, -3, -1]
edge_u = [6, 0, 0]
edge_v = [0, 6, 0]
"#;

#[test]
fn blended_surfaces_composite_far_to_near_in_both_renderers() {
    let loaded = load(STACK);
    let (w, h) = (64, 64);
    for r in [Renderer::Raster, Renderer::Raytrace] {
        let film = render(&loaded, r, (w, h), &[("aovs", "[\"object_id\", \"z_eye\"]")]);
        let near =
            |a: Vec3, b: Vec3, what: &str| assert!((a - b).abs().max_element() < 1e-3, "{r}, {what}: {a} vs {b}");
        // Blue over green over red; green over red; red.
        near(*film.color.get(32, 32), Vec3::new(0.25, 0.25, 0.5), "centre");
        near(*film.color.get(32, 10), Vec3::new(0.5, 0.5, 0.0), "green only");
        near(*film.color.get(2, 2), Vec3::X, "wall only");
        // The other outputs are the wall's: blended surfaces are drawn into the colour only.
        assert_eq!(*common::ids(&film, Aov::ObjectId).get(32, 32), 2, "{r}: object id at the centre");
        let z = *common::scalar(&film, Aov::ZEye).get(32, 32);
        assert!((z + 4.0).abs() < 1e-3, "{r}: z_eye {z} at the centre is the wall's");
    }
}

#[test]
fn blended_occluders_let_one_minus_alpha_of_the_light_through_shadow_rays() {
    // A sun straight down on a white floor; a blended square of opacity 0.25 above x < 0,
    // seen from below its plane.
    let text = r#"
[[camera]]
eye = [0, -0.5, 3]
look_at = [0, -1, 0]
fov_deg = 40
[[material]]
name = "veil"
alpha_mode = "blend"
opacity = 0.25
[[material]]
name = "floor"
diffuse = 1
[[light]]
type = "directional"
direction = [0, -1, 0]
[[object]]
material = "veil"
shape = "quad"
corner = [-4, 0, 4]
edge_u = [4, 0, 0]
edge_v = [0, 0, -8]
[[object]]
material = "floor"
shape = "quad"
corner = [-4, -1, 4]
edge_u = [8, 0, 0]
edge_v = [0, 0, -8]
"#;
    let loaded = load(text);
    let (w, h) = (64, 48);
    let rays = render(&loaded, Renderer::Raytrace, (w, h), &[]);
    let (under, open) = (rays.color.get(12, 30).x, rays.color.get(52, 30).x);
    assert!(open > 0.5, "the open floor is lit: {open}");
    assert!((under / open - 0.75).abs() < 1e-3, "shadow rays: {under} / {open} ≠ 1 − 0.25");
    // A shadow map holds one depth per texel: a blended occluder casts where α ≥ 1/2.
    let maps = render(&loaded, Renderer::Raster, (w, h), &[("shadow_maps", "true")]);
    let (under, open) = (maps.color.get(12, 30).x, maps.color.get(52, 30).x);
    assert!((under / open - 1.0).abs() < 1e-3, "shadow map at α = 0.25: {under} / {open}");
}

#[test]
fn alpha_settings_are_checked_and_named() {
    let bad = |line: &str, field: &str| {
        let text = checker_leaf("mask").replace("alpha_mode = \"mask\"", line);
        let e = lambert::load_scene_str(&text, Path::new("alpha-test.toml")).expect_err(line).to_string();
        assert!(e.contains(field), "{line}: {e}");
    };
    bad("alpha_cutoff = 1.5", "alpha_cutoff");
    bad("opacity = -0.1", "opacity");
    bad("alpha_mode = \"dither\"", "alpha_mode");
}
