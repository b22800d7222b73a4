//! Determinism: every renderer, visibility method, accelerator and sampling setting gives
//! bit-identical colour and AOVs (every AOV the film has, every channel's f32 bits) at 1, 2
//! and 8 worker threads. Each render prepares the scene afresh, so the multi-threaded builds
//! (the BVH, the BSP tree, the rasterizer's meshes) are checked as well as the frame loops.
//!
//! The scene ([`common::test_scene_at`]) has shadows from a point, a spot and a directional
//! light, a mirror and a glass sphere, flat, Gouraud and Phong materials, vertex colours and
//! several objects. The images are tall enough for many parallel bands: the rasterizer
//! renders bands one 64-pixel tile high, the ray tracer bands of four rows.

mod common;
use common::{all_aovs, assert_bit_identical, ids, test_scene_at};

use lambert::{AccelKind, Aov, BoundingVolumeKind, Film, RenderSettings, Renderer, SamplePattern, Scene, Vec3, NO_ID};

/// The thread counts every setting is rendered with.
const THREADS: [usize; 3] = [1, 2, 8];

/// The sampling settings every renderer is checked with: one central sample, the rotated
/// grid (the same in every pixel), Sobol points (per pixel) through the Mitchell filter
/// (negative weights) with the random sampler, the regular grid through the tent, and
/// stratified jitter (seeded per pixel and sample).
fn sampling_variants() -> Vec<(&'static str, RenderSettings)> {
    let base = RenderSettings::default();
    vec![
        ("spp 1", base.clone()),
        ("spp 4 rotated-grid", base.clone().with("spp", 4).unwrap()),
        (
            "spp 5 stratified seed 7",
            base.clone()
                .with("spp", 5)
                .and_then(|s| s.with("sample_pattern", "stratified"))
                .and_then(|s| s.with("seed", 7))
                .unwrap(),
        ),
        (
            "spp 4 sobol, mitchell filter, random sampler",
            base.clone()
                .with("spp", 4)
                .and_then(|s| s.with("sample_pattern", "sobol"))
                .and_then(|s| s.with("filter", "mitchell"))
                .and_then(|s| s.with("sampler", "random"))
                .unwrap(),
        ),
        (
            "spp 4 grid, tent filter",
            base.clone()
                .with("spp", 4)
                .and_then(|s| s.with("filter", "tent"))
                .and_then(|s| s.with("sample_pattern", "grid"))
                .unwrap(),
        ),
        (
            "spp 9 stratified blinn flat",
            base.with("spp", 9)
                .and_then(|s| s.with("sample_pattern", "stratified"))
                .and_then(|s| s.with("specular", "blinn"))
                .and_then(|s| s.with("shading", "flat"))
                .unwrap(),
        ),
    ]
}

/// `variant`'s sampling and shading on `base`'s renderer, image size and method.
fn combine(base: &RenderSettings, variant: &RenderSettings) -> RenderSettings {
    RenderSettings { sampling: variant.sampling, shading: variant.shading, ..base.clone() }
}

/// Renders `scene` with `settings` at every thread count in [`THREADS`] and checks the films
/// are bit-identical; returns the single-threaded film.
fn same_for_every_thread_count(scene: &Scene, settings: &RenderSettings, what: &str) -> Film {
    let render = |threads: usize| {
        let s = RenderSettings { threads, ..settings.clone() };
        common::render(scene, &s).unwrap_or_else(|e| panic!("{what}: {e}"))
    };
    let one = render(THREADS[0]);
    for &t in &THREADS[1..] {
        assert_bit_identical(&one, &render(t), &format!("{what}, 1 vs {t} threads"));
    }
    one
}

/// Checks the film saw the scene (so identical images are not identical blanks): at least
/// five of its seven objects (the painter's algorithm paints the big back wall over some)
/// and many lit pixels.
fn saw_the_scene(film: &Film, what: &str) {
    let mut objects: Vec<u32> = ids(film, Aov::ObjectId).pixels().to_vec();
    objects.sort_unstable();
    objects.dedup();
    objects.retain(|&o| o != NO_ID);
    assert!(objects.len() >= 5, "{what}: objects seen {objects:?}");
    let lit = film.color.pixels().iter().filter(|c| c.max_element() > 0.3).count();
    assert!(lit > film.color.pixels().len() / 10, "{what}: only {lit} lit pixels");
}

/// The rasterizer with `visibility` and every sampling variant plus the z-buffer options.
fn raster_case(visibility: &str) {
    let scene = test_scene_at(Vec3::ZERO);
    // Nine bands of 64-pixel tiles.
    let base = common::with_aovs(&common::settings(160, 560), &all_aovs());
    let base = base.with("visibility", visibility).and_then(|s| s.with("camera", 1)).unwrap();
    let mut cases: Vec<(String, RenderSettings)> =
        sampling_variants().into_iter().map(|(n, v)| (n.to_string(), combine(&base, &v))).collect();
    cases.push(("fixed24, cull_backfaces, depth bias".into(), {
        let s = base.clone().with("depth_format", "fixed24").unwrap().with("cull_backfaces", true).unwrap();
        s.with("depth_bias_factor", 1.0).and_then(|s| s.with("depth_bias_units", 2.0)).unwrap()
    }));
    cases.push(("reversed_z, spp 4 stratified".into(), {
        let s = base.clone().with("reversed_z", true).unwrap().with("spp", 4).unwrap();
        s.with("sample_pattern", SamplePattern::Stratified.name()).unwrap()
    }));
    for (name, s) in cases {
        let what = format!("raster {visibility}, {name}");
        let film = same_for_every_thread_count(&scene, &s, &what);
        saw_the_scene(&film, &what);
    }
}

#[test]
fn raster_zbuffer_is_bit_identical_for_1_2_and_8_threads() {
    raster_case("zbuffer");
}

#[test]
fn raster_painter_is_bit_identical_for_1_2_and_8_threads() {
    raster_case("painter");
}

#[test]
fn raster_bsp_is_bit_identical_for_1_2_and_8_threads() {
    raster_case("bsp");
}

/// The ray tracer with `accel` and every sampling variant, each traced ray by ray (the
/// `traversal_cost` output asks for that) and as primary packets (every other output);
/// both must also agree with each other bit for bit.
fn trace_case(accel: AccelKind, width: u32, height: u32) {
    let scene = test_scene_at(Vec3::ZERO);
    let base = common::rt(width, height).with("accel", accel.name()).unwrap();
    let mut cases: Vec<(String, RenderSettings)> =
        sampling_variants().into_iter().map(|(n, v)| (n.to_string(), combine(&base, &v))).collect();
    for bv in BoundingVolumeKind::ALL {
        cases.push((format!("bounding volume {}, no fresnel, max_depth 8", bv.name()), {
            let s = base.clone().with("bounding_volume", bv.name()).unwrap().with("fresnel", false).unwrap();
            s.with("max_depth", 8).unwrap()
        }));
    }
    let without_cost: Vec<Aov> = all_aovs().into_iter().filter(|a| *a != Aov::TraversalCost).collect();
    for (name, s) in cases {
        let what = format!("raytrace {}, {name}", accel.name());
        let per_ray =
            same_for_every_thread_count(&scene, &common::with_aovs(&s, &all_aovs()), &format!("{what}, ray by ray"));
        saw_the_scene(&per_ray, &what);
        let packets =
            same_for_every_thread_count(&scene, &common::with_aovs(&s, &without_cost), &format!("{what}, packets"));
        // The packets find the hits the rays do: the same film but for the cost output.
        let mut per_ray = per_ray;
        per_ray.aovs.retain(|(a, _)| *a != Aov::TraversalCost);
        assert_bit_identical(&per_ray, &packets, &format!("{what}: packets vs ray by ray"));
    }
}

/// The test scene with a sphere area light over it, for the integrators that sample lights.
fn with_area_light() -> Scene {
    let mut scene = test_scene_at(Vec3::ZERO);
    let lamp = scene.add_material(lambert::Material { emission: Vec3::splat(6.0), ..lambert::Material::default() });
    let bulb = lambert::Shape::Sphere { center: Vec3::new(0.5, 3.0, 1.0), radius: 0.4 };
    scene.add_object("bulb", lambert::Geometry::Shape(bulb), lambert::Transform::IDENTITY, lamp);
    scene.lights.push(lambert::Light::Area { object: scene.objects.len() as u32 - 1 });
    scene
}

#[test]
fn path_tracer_and_soft_shadows_are_bit_identical_for_1_2_and_8_threads() {
    let scene = with_area_light();
    for renderer in [Renderer::Path, Renderer::Raytrace] {
        let mut s = common::rt(64, 64).with("spp", 4).unwrap().with("max_depth", 4).unwrap();
        s.renderer = renderer;
        let what = format!("{renderer:?} with an area light");
        let film = same_for_every_thread_count(&scene, &common::with_aovs(&s, &all_aovs()), &what);
        saw_the_scene(&film, &what);
    }
}

#[test]
fn the_light_tracer_is_bit_identical_for_1_2_and_8_threads() {
    // Every output but `variance`, which the light tracer refuses (its paths land anywhere).
    let aovs: Vec<Aov> = all_aovs().into_iter().filter(|a| *a != Aov::Variance).collect();
    let mut s = common::rt(64, 64).with("spp", 4).unwrap().with("max_depth", 4).unwrap();
    s.renderer = Renderer::LightTrace;
    let film = same_for_every_thread_count(&with_area_light(), &common::with_aovs(&s, &aovs), "light tracer");
    saw_the_scene(&film, "light tracer");
}

#[test]
fn raytrace_bvh_is_bit_identical_for_1_2_and_8_threads() {
    trace_case(AccelKind::Bvh, 96, 96);
}

#[test]
fn raytrace_grid_is_bit_identical_for_1_2_and_8_threads() {
    trace_case(AccelKind::Grid, 96, 96);
}

#[test]
fn raytrace_list_is_bit_identical_for_1_2_and_8_threads() {
    // Brute force tests every triangle: a smaller image (still 12 bands of 4 rows).
    trace_case(AccelKind::List, 48, 48);
}

#[test]
fn every_renderer_setting_is_covered() {
    // A new renderer, visibility method or accelerator needs its test above.
    assert_eq!(Renderer::ALL.len(), 4);
    assert_eq!(lambert::VisibilityKind::ALL.len(), 3);
    assert_eq!(AccelKind::ALL.len(), 3);
    assert_eq!(SamplePattern::ALL.len(), 5);
    // Every AOV is compared.
    assert_eq!(all_aovs().len(), Aov::NAMES.len());
}

/// An output does not depend on which others are asked for: each AOV rendered alone (the
/// rasterizer then skips the work only other outputs need) equals it rendered among all of
/// them, and the colour equals the colour of a render without AOVs, bit for bit.
#[test]
fn each_aov_alone_equals_it_among_all() {
    let scene = test_scene_at(Vec3::ZERO);
    for renderer in [Renderer::Raster, Renderer::Raytrace] {
        let mut base =
            RenderSettings::default().with("spp", 4).and_then(|s| s.with("sample_pattern", "stratified")).unwrap();
        base.renderer = renderer;
        (base.film.width, base.film.height) = (96, 80);
        let mut all = base.clone();
        all.film.aovs = all_aovs();
        let everything = common::render(&scene, &all).unwrap();
        let plain = common::render(&scene, &base).unwrap();
        let same_colour = Film { color: plain.color.clone(), ..everything.clone() };
        assert_bit_identical(&everything, &same_colour, &format!("{renderer:?}: colour without AOVs"));
        for (k, aov) in all_aovs().into_iter().enumerate() {
            let mut one = base.clone();
            one.film.aovs = vec![aov];
            let alone = common::render(&scene, &one).unwrap();
            let among = Film { aovs: vec![everything.aovs[k].clone()], ..everything.clone() };
            assert_bit_identical(&among, &alone, &format!("{renderer:?}: {aov:?} alone"));
        }
    }
}
