//! Texturing in both renderers (issue 10): filters against a supersampled reference on the
//! notes' receding checkerboard, the same MIP level from the rasterizer's plane equations
//! and the ray tracer's ray differentials, perspective-correct against affine interpolation,
//! and textured images that agree between the pipelines.

mod common;

use lambert::{Aov, Film, Image, Loaded, Prepared, RenderSettings, Renderer, Vec3};
use std::path::Path;

/// A textured plane receding from a camera 1 above it: 8×8-cell checker texture repeated
/// 16 × 64 times over an 8 × 32 quad, lit by ambient light 1 (so colour = texture).
const RECEDING: &str = r#"
background = [0.3, 0.4, 0.6]
[[camera]]
eye = [0, 1, 0]
look_at = [0, 0.6, -10]
fov_deg = 60
[[material]]
name = "checker"
diffuse = 1
texture_scale = [16, 64]
diffuse_texture = { pattern = "checker", size = 256, cells = 8 }
[[light]]
type = "ambient"
color = 1
[[object]]
material = "checker"
shape = "quad"
corner = [-4, 0, 1]
edge_u = [8, 0, 0]
edge_v = [0, 0, -32]
"#;

fn load(text: &str) -> Loaded {
    lambert::load_scene_str(text, Path::new("textures-test.toml")).expect("test scene loads")
}

fn render(loaded: &Loaded, settings: &RenderSettings) -> Film {
    lambert::render(&Prepared::new(loaded.scene.clone()).unwrap(), settings).unwrap()
}

fn settings(w: u32, h: u32, renderer: Renderer, set: &[(&str, &str)]) -> RenderSettings {
    let mut s = RenderSettings { renderer, ..common::settings(w, h) };
    for (k, v) in set {
        s.set_assignment(&format!("{k}={v}")).unwrap();
    }
    s
}

/// `img` box-filtered down by `k` in each direction.
fn downsample(img: &Image<Vec3>, k: u32) -> Image<Vec3> {
    let (w, h) = (img.width() / k, img.height() / k);
    let mut out = Image::new(w, h, Vec3::ZERO);
    for y in 0..h {
        for x in 0..w {
            let mut s = Vec3::ZERO;
            for j in 0..k {
                for i in 0..k {
                    s += *img.get(x * k + i, y * k + j);
                }
            }
            *out.get_mut(x, y) = s / (k * k) as f32;
        }
    }
    out
}

/// RMSE of `a` against `b` over the pixels where `mask` holds.
fn rmse(a: &Image<Vec3>, b: &Image<Vec3>, mask: &dyn Fn(u32, u32) -> bool) -> f64 {
    let (mut s, mut n) = (0.0f64, 0u64);
    for y in 0..a.height() {
        for x in 0..a.width() {
            if mask(x, y) {
                let d = *a.get(x, y) - *b.get(x, y);
                s += d.length_squared() as f64 / 3.0;
                n += 1;
            }
        }
    }
    (s / n.max(1) as f64).sqrt()
}

#[test]
fn receding_checkerboard_error_falls_from_nearest_to_trilinear_to_sat_and_anisotropic() {
    let scene = load(RECEDING);
    let (w, h) = (160, 100);
    // The reference: 256 point samples per pixel (4 × 4 sub-pixels of 16 samples each) of
    // the unfiltered texture.
    let fine =
        render(&scene, &settings(w * 4, h * 4, Renderer::Raster, &[("spp", "16"), ("texture_filter", "nearest")]));
    let reference = downsample(&fine.color, 4);
    let plane = |_x: u32, y: u32| y > h / 2 + 2; // below the horizon, away from it
    let mut errors = Vec::new();
    for filter in ["nearest", "mip", "trilinear", "sat", "anisotropic"] {
        let film = render(&scene, &settings(w, h, Renderer::Raster, &[("texture_filter", filter)]));
        let e = rmse(&film.color, &reference, &plane);
        eprintln!("{filter:>12}: RMSE {e:.4} against the 256-sample reference");
        errors.push((filter, e));
    }
    let e = |name: &str| errors.iter().find(|(f, _)| *f == name).unwrap().1;
    // Point sampling aliases; the MIP map removes most of it (the notes' ⌊λ⌋ level is
    // sharper than trilinear's blend, and on this plane no worse); the summed-area table's
    // box is less blurry across the plane than the isotropic levels, and anisotropic probes
    // follow the footprint best.
    assert!(e("nearest") > 2.0 * e("mip") && e("nearest") > 2.0 * e("trilinear"), "{errors:?}");
    assert!(e("trilinear") > e("sat"), "{errors:?}");
    assert!(e("sat") > 2.0 * e("anisotropic"), "{errors:?}");
}

#[test]
fn both_renderers_pick_the_same_mip_level() {
    let scene = load(RECEDING);
    let (w, h) = (160, 100);
    let level = |r: Renderer| {
        let film = render(&scene, &common::with_aovs(&settings(w, h, r, &[]), &[Aov::MipLevel]));
        common::scalar(&film, Aov::MipLevel).clone()
    };
    let (raster, traced) = (level(Renderer::Raster), level(Renderer::Raytrace));
    let (mut both, mut close, mut same_level, mut boundary) = (0, 0, 0, 0);
    for (a, b) in raster.pixels().iter().zip(traced.pixels()) {
        assert_eq!(a.is_finite(), b.is_finite(), "the same pixels see the texture");
        if !a.is_finite() {
            continue;
        }
        both += 1;
        if (a - b).abs() < 0.02 {
            close += 1;
        }
        if a.floor() == b.floor() {
            same_level += 1;
        } else if (a - a.round()).abs() < 0.02 {
            boundary += 1;
        }
    }
    assert!(both > 5000, "{both} textured pixels");
    // Both are exact derivatives (plane equations; ray differentials on the tangent plane),
    // computed in f32 by different routes: equal to within 0.02 of a level, and the same MIP
    // level except where λ is within that of an integer.
    assert!(close as f64 >= 0.999 * both as f64, "{close} of {both} within 0.02");
    assert_eq!(same_level + boundary, both, "{same_level} same, {boundary} at a boundary, of {both}");
    let max = raster.pixels().iter().copied().filter(|v| v.is_finite()).fold(0.0f32, f32::max);
    assert!(max > 4.0, "the far plane minifies by 2⁴ and more ({max})");
}

#[test]
fn affine_interpolation_distorts_a_receding_plane_and_nothing_facing_the_camera() {
    let receding = load(RECEDING);
    let (w, h) = (160, 100);
    let correct = render(&receding, &settings(w, h, Renderer::Raster, &[]));
    let affine = render(&receding, &settings(w, h, Renderer::Raster, &[("perspective_correct", "false")]));
    let plane = |_x: u32, y: u32| y > h / 2 + 2;
    let e = rmse(&correct.color, &affine.color, &plane);
    assert!(e > 0.1, "affine texture mapping bends the checkerboard (RMSE {e})");
    // The ray tracer agrees with the perspective-correct image, not the affine one.
    let traced = render(&receding, &settings(w, h, Renderer::Raytrace, &[]));
    let near = |_x: u32, y: u32| y > h * 3 / 4; // the near half, where texels are large
    assert!(rmse(&correct.color, &traced.color, &near) < 0.02);
    assert!(rmse(&affine.color, &traced.color, &near) > 0.1);

    // A quad facing the camera has one w everywhere: both interpolations are the same.
    let facing =
        load(&RECEDING.replace(
            "eye = [0, 1, 0]\nlook_at = [0, 0.6, -10]",
            "eye = [0, 3, 0]\nlook_at = [0, 0, 0]\nup = [0, 0, -1]",
        ));
    let a = render(&facing, &settings(w, h, Renderer::Raster, &[]));
    let b = render(&facing, &settings(w, h, Renderer::Raster, &[("perspective_correct", "false")]));
    let all = |_x: u32, _y: u32| true;
    assert!(rmse(&a.color, &b.color, &all) < 1e-3);
}

#[test]
fn a_textured_quad_renders_alike_in_both_pipelines() {
    // The UV test pattern on a quad seen at an angle, under a directional light.
    let text = r#"
[[camera]]
eye = [0.6, 0.8, 2.2]
look_at = [0, 0, 0]
fov_deg = 45
[[material]]
name = "uv"
diffuse = 1
specular = 0.3
shininess = 20
diffuse_texture = { pattern = "uv_test", size = 128, cells = 8 }
[[light]]
type = "directional"
direction = [-0.2, -0.4, -1]
[[light]]
type = "ambient"
color = 0.2
[[object]]
material = "uv"
shape = "quad"
corner = [-1, -1, 0]
edge_u = [2, 0, 0]
edge_v = [0, 2, 0]
"#;
    let scene = load(text);
    let (w, h) = (128, 96);
    let a = render(&scene, &settings(w, h, Renderer::Raster, &[("spp", "4")]));
    let b = render(&scene, &settings(w, h, Renderer::Raytrace, &[("spp", "4")]));
    let all = |_x: u32, _y: u32| true;
    let e = rmse(&a.color, &b.color, &all);
    assert!(e < 0.01, "raster and ray tracer differ by RMSE {e}");
    // The texture shows: red rises to the right, green upwards.
    let (left, right) = (a.color.get(30, 48), a.color.get(98, 48));
    assert!(right.x > left.x + 0.2, "{left} {right}");
    let (bottom, top) = (a.color.get(64, 80), a.color.get(64, 16));
    assert!(top.y > bottom.y + 0.2, "{bottom} {top}");
    // Statistics say what the filter needed: the pyramid was built for trilinear.
    assert_eq!(a.stats.get(lambert::Stat::TextureBuilds), Some(1.0));
}

/// A sphere (radius 1, seen from the +z side, a little above) with the UV test pattern
/// through the generated mapping `mapping`, lit by ambient light 1 (colour = texture).
fn mapped_sphere(mapping: &str) -> String {
    format!(
        r#"
[[camera]]
eye = [0.0, 0.8, 3.2]
look_at = [0, 0, 0]
fov_deg = 45
[[material]]
name = "mapped"
diffuse = 1
mapping = "{mapping}"
mapping_size = [2, 2]
diffuse_texture = {{ pattern = "uv_test", size = 256, cells = 8 }}
[[light]]
type = "ambient"
color = 1
[[object]]
material = "mapped"
shape = "sphere"
radius = 1
rotate = [30, 0, 1, 0]
"#
    )
}

#[test]
fn generated_mappings_agree_between_the_renderers() {
    let (w, h) = (128, 128);
    for mapping in ["planar", "cylindrical", "spherical", "cube"] {
        let scene = load(&mapped_sphere(mapping));
        let film = |r: Renderer| render(&scene, &common::with_aovs(&settings(w, h, r, &[]), &[Aov::ObjectId]));
        let (a, b) = (film(Renderer::Raster), film(Renderer::Raytrace));
        let (ia, ib) = (common::ids(&a, Aov::ObjectId), common::ids(&b, Aov::ObjectId));
        // Interior pixels: every neighbour sees the sphere in both images (the tessellated
        // silhouette differs from the analytic one by a pixel).
        let inside = |x: u32, y: u32| {
            x > 0 && y > 0 && x + 1 < w && y + 1 < h && {
                (0..3).all(|j| (0..3).all(|i| *ia.get(x + i - 1, y + j - 1) == 0 && *ib.get(x + i - 1, y + j - 1) == 0))
            }
        };
        let e = rmse(&a.color, &b.color, &inside);
        let n = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).filter(|&(x, y)| inside(x, y)).count();
        eprintln!("{mapping:>12}: RMSE {e:.4} over {n} interior pixels");
        assert!(n > 5000, "{mapping}: {n}");
        // The tessellation moves points by up to ~1 % of the radius: texels near the
        // pattern's cell edges differ, the rest agrees.
        assert!(e < 0.02, "{mapping}: raster and ray tracer differ by RMSE {e}");
    }
}

/// A 2 × 2 quad in the plane z = 0 facing a camera on +z (∂p/∂u = 2x̂, ∂p/∂v = 2ŷ), with
/// the material lines `material`.
fn flat_quad(material: &str) -> String {
    format!(
        r#"
[[camera]]
eye = [0, 0, 3]
look_at = [0, 0, 0]
fov_deg = 40
[[material]]
name = "m"
diffuse = 1
texture_wrap = "clamp"
{material}
[[light]]
type = "directional"
direction = [0, 0, -1]
[[object]]
material = "m"
shape = "quad"
corner = [-1, -1, 0]
edge_u = [2, 0, 0]
edge_v = [0, 2, 0]
"#
    )
}

/// Every centre-region pixel's world normal, in both renderers, is `want`.
fn assert_normals(scene: &str, want: Vec3) {
    let scene = load(scene);
    let (w, h) = (64, 64);
    for r in [Renderer::Raster, Renderer::Raytrace] {
        let film = render(&scene, &common::with_aovs(&settings(w, h, r, &[]), &[Aov::NormalWorld]));
        let n = common::vector(&film, Aov::NormalWorld);
        let mut checked = 0;
        for y in 16..48 {
            for x in 16..48 {
                let got = *n.get(x, y);
                assert!((got - want).length() < 2e-3, "{r} at ({x}, {y}): {got} instead of {want}");
                checked += 1;
            }
        }
        assert_eq!(checked, 32 * 32);
    }
}

#[test]
fn bump_mapping_tilts_the_normal_by_the_height_maps_derivatives() {
    // Height B = u (the UV test pattern's red channel; bilinear filtering keeps a ramp
    // exact): p' = p + B n̂ gives ∂p'/∂u = 2x̂ + ẑ, ∂p'/∂v = 2ŷ, n' ∝ (−2, 0, 4).
    let want = Vec3::new(-2.0, 0.0, 4.0).normalize();
    assert_normals(&flat_quad(r#"bump_texture = { pattern = "uv_test", size = 256 }"#), want);
}

#[test]
fn normal_maps_rotate_the_normal_into_the_tangent_frame() {
    // A constant tangent-space normal n_t = (0.6, 0, 0.8), colour (n_t + 1)/2; T = x̂, B = ŷ.
    let colour = |n: Vec3| {
        let c = (n + Vec3::ONE) * 0.5;
        format!("[[{}, {}, {}], [{}, {}, {}]]", c.x, c.y, c.z, c.x, c.y, c.z)
    };
    for n_t in [Vec3::new(0.6, 0.0, 0.8), Vec3::new(0.0, -0.6, 0.8)] {
        let m = format!(r#"normal_texture = {{ pattern = "checker", size = 8, cells = 2, colors = {} }}"#, colour(n_t));
        assert_normals(&flat_quad(&m), n_t);
    }
}

/// A mirror sphere in front of a camera, inside a checkerboard environment of 64 × 32
/// cells (fine enough to alias), with `lines` added to the scene.
fn mirror_in_environment(lines: &str) -> String {
    format!(
        r#"
[[camera]]
eye = [0, 0, 3]
look_at = [0, 0, 0]
fov_deg = 50
[environment]
map = {{ pattern = "checker", size = 1024, cells = 64 }}
rotation = 20
[[material]]
name = "mirror"
diffuse = 0
specular = 0
reflectivity = 1
[[object]]
material = "mirror"
shape = "sphere"
radius = 1
{lines}
"#
    )
}

#[test]
fn environment_maps_are_the_background_and_the_mirrors_of_both_renderers() {
    let scene = load(&mirror_in_environment(""));
    let (w, h) = (96, 96);
    let film = |r: Renderer, set: &[(&str, &str)]| {
        render(&scene, &common::with_aovs(&settings(w, h, r, set), &[Aov::ObjectId]))
    };
    let (a, b) = (film(Renderer::Raster, &[]), film(Renderer::Raytrace, &[]));
    let ids = common::ids(&a, Aov::ObjectId);
    let tb = common::ids(&b, Aov::ObjectId);
    let (mut sky, mut mirror) = (Vec::new(), Vec::new());
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let all = |v: u32| {
                (0..3)
                    .all(|j| (0..3).all(|i| *ids.get(x + i - 1, y + j - 1) == v && *tb.get(x + i - 1, y + j - 1) == v))
            };
            if all(lambert::NO_ID) {
                sky.push((x, y));
            } else if all(0) {
                mirror.push((x, y));
            }
        }
    }
    assert!(sky.len() > 2000 && mirror.len() > 2000, "{} {}", sky.len(), mirror.len());
    let err = |px: &[(u32, u32)]| {
        let s: f64 =
            px.iter().map(|&(x, y)| (*a.color.get(x, y) - *b.color.get(x, y)).length_squared() as f64 / 3.0).sum();
        (s / px.len() as f64).sqrt()
    };
    // The background is the same lookup in both; the mirror's reflected footprints come
    // from interpolated normals (raster) and the sphere's curvature (ray tracer).
    let (es, em) = (err(&sky), err(&mirror));
    eprintln!("environment: RMSE {es:.4} on the background, {em:.4} on the mirror");
    assert!(es < 0.01, "background differs by RMSE {es}");
    assert!(em < 0.06, "mirror differs by RMSE {em}");
    // The map shows: both checker colours appear in the sky and in the mirror.
    for px in [&sky, &mirror] {
        let lum: Vec<f32> = px.iter().map(|&(x, y)| a.color.get(x, y).x).collect();
        assert!(lum.iter().any(|&l| l > 0.6) && lum.iter().any(|&l| l < 0.3), "no checkerboard");
    }

    // Filtered lookups do not sparkle: against 64 samples per pixel of the unfiltered map,
    // the filtered single sample errs far less than the unfiltered one, on the mirror.
    let reference = film(Renderer::Raytrace, &[("spp", "64"), ("texture_filter", "nearest")]);
    let e = |f: &Film| {
        let s: f64 = mirror
            .iter()
            .map(|&(x, y)| (*f.color.get(x, y) - *reference.color.get(x, y)).length_squared() as f64 / 3.0)
            .sum();
        (s / mirror.len() as f64).sqrt()
    };
    let nearest = film(Renderer::Raytrace, &[("texture_filter", "nearest")]);
    let (e_near, e_tri_trace, e_tri_raster) = (e(&nearest), e(&b), e(&a));
    eprintln!("mirror against the reference: nearest {e_near:.4}, trilinear {e_tri_trace:.4} (ray tracer), {e_tri_raster:.4} (raster)");
    assert!(e_near > 1.5 * e_tri_trace && e_near > 1.5 * e_tri_raster);
}

/// A sphere with a `key` height map (a checker of 8 × 8 cells) of `extra`, lit by a sun.
fn relief(key: &str, extra: &str) -> Loaded {
    let text = format!(
        r#"
background = [0, 0, 0]
[[camera]]
eye = [0, 0, 4]
look_at = [0, 0, 0]
fov_deg = 40
[[material]]
name = "relief"
diffuse = 0.8
mapping = "spherical"
{key} = {{ pattern = "checker", size = 64, cells = 8 }}
{extra}
[[light]]
type = "directional"
direction = [-0.3, -0.5, -1]
[[object]]
material = "relief"
shape = "sphere"
center = [0, 0, 0]
radius = 1
"#
    );
    load(&text)
}

/// Pixels covered by an object.
fn coverage(film: &Film) -> Vec<bool> {
    let Some(lambert::AovImage::Id(ids)) = film.aov(Aov::ObjectId) else { panic!("ids") };
    ids.pixels().iter().map(|&i| i != u32::MAX).collect()
}

#[test]
fn displacement_changes_the_silhouette_and_bump_mapping_does_not() {
    let cover = |l: &Loaded, r: Renderer| {
        let mut s = settings(96, 96, r, &[]);
        s.film.aovs = vec![Aov::ObjectId];
        coverage(&render(l, &s))
    };
    let bumped = relief("bump_texture", "");
    let displaced = relief("displacement_texture", "displacement_scale = 0.15\ndisplacement_levels = 2");
    let mut smooth = bumped.clone();
    smooth.scene.materials[0].textures.bump = None;
    for r in [Renderer::Raster, Renderer::Raytrace] {
        let (s, b, d) = (cover(&smooth, r), cover(&bumped, r), cover(&displaced, r));
        let differ = |a: &[bool], b: &[bool]| a.iter().zip(b).filter(|(x, y)| x != y).count();
        assert_eq!(differ(&s, &b), 0, "{r:?}: bump mapping keeps the outline");
        let moved = differ(&s, &d);
        assert!(moved > 100, "{r:?}: displacement moves the outline ({moved} pixels)");
    }
    // Both renderers see the same displaced mesh: their outlines agree but for edge pixels.
    let (a, b) = (cover(&displaced, Renderer::Raster), cover(&displaced, Renderer::Raytrace));
    let differ = a.iter().zip(&b).filter(|(x, y)| x != y).count();
    assert!(differ < 40, "raster and ray tracer outlines of the displaced sphere differ in {differ} pixels");
}

#[test]
fn normal_maps_on_meshes_use_mikktspace_tangents_along_the_uv_direction() {
    // An OBJ quad in z = 0 whose u runs down (−y) and v to the right: MikkTSpace's tangent
    // is −ŷ (and the bitangent n × t = +x̂ is +v: right-handed), so a map tilting towards +x
    // in tangent space tilts the normal towards −y, in both renderers; with u running up
    // and v still right, the frame is left-handed (w = −1) and the tilt still follows u.
    let dir = std::env::temp_dir().join(format!("lambert-mikktspace-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let n_t = Vec3::new(0.6, 0.0, 0.8);
    let c = (n_t + Vec3::ONE) * 0.5;
    for (uvs, want) in [
        ("vt 1 0\nvt 1 1\nvt 0 1\nvt 0 0\n", Vec3::new(0.0, -0.6, 0.8)),
        ("vt 0 0\nvt 0 1\nvt 1 1\nvt 1 0\n", Vec3::new(0.0, 0.6, 0.8)),
    ] {
        std::fs::write(
            dir.join("quad.obj"),
            format!("v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n{uvs}f 1/1 2/2 3/3 4/4\n"),
        )
        .unwrap();
        let scene = flat_quad(&format!(
            r#"normal_texture = {{ pattern = "checker", size = 8, cells = 2, colors = [[{0}, {1}, {2}], [{0}, {1}, {2}]] }}"#,
            c.x, c.y, c.z
        ));
        let scene = scene.replace(
            "shape = \"quad\"\ncorner = [-1, -1, 0]\nedge_u = [2, 0, 0]\nedge_v = [0, 2, 0]",
            "mesh = \"quad.obj\"",
        );
        let path = dir.join("scene.toml");
        std::fs::write(&path, &scene).unwrap();
        let loaded = lambert::load(&path).unwrap();
        let prepared = Prepared::new(loaded.scene.clone()).unwrap();
        for r in [Renderer::Raster, Renderer::Raytrace] {
            let s = common::with_aovs(&settings(64, 64, r, &[]), &[Aov::NormalWorld]);
            let film = lambert::render(&prepared, &s).unwrap();
            let got = *common::vector(&film, Aov::NormalWorld).get(32, 32);
            assert!((got - want).length() < 2e-3, "{r}, uvs {uvs:?}: {got} instead of {want}");
        }
    }
}
