//! Criterion benches of the z-buffer rasterizer on the peers' benchmark scenes
//! (`lambert_bench::benchmark_scene`: 1920×1080, Blinn-Phong per pixel, one directional
//! light), with and without back-face culling:
//!
//! - `raster/zbuffer/sphere_20k/1920x1080/{nocull,cull}` (20,480 triangles)
//! - `raster/zbuffer/sphere_1m/1920x1080/{nocull,cull}` (1,310,720 triangles)
//!
//! - `raster/visibility/sphere_20k/1920x1080/{zbuffer,painter,bsp}`: the three hidden-surface
//!   methods on the same scene (BSP: the tree built once outside the timing, as for a camera
//!   path; its build is timed in the `visibility` bench).
//!
//! Run: `cargo bench -p lambert-bench --bench raster` (`-- sphere_20k` for one group).

use criterion::Criterion;
use lambert::{Prepared, VisibilityKind};
use lambert_bench::{benchmark_scene, displaced_icosphere, SPHERE_1M_SUBDIVISIONS, SPHERE_20K_SUBDIVISIONS};
use std::time::Duration;

fn bench_mesh(c: &mut Criterion, name: &str, subdivisions: u32, samples: usize) {
    let (scene, settings) = benchmark_scene(displaced_icosphere(subdivisions));
    let scene = Prepared::new(scene).expect("the benchmark scene is valid");
    let mut group =
        c.benchmark_group(format!("raster/zbuffer/{name}/{}x{}", settings.film.width, settings.film.height));
    group.sample_size(samples).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(5));
    for cull in [false, true] {
        let mut settings = settings.clone();
        settings.raster.cull_backfaces = cull;
        group.bench_function(if cull { "cull" } else { "nocull" }, |b| {
            b.iter(|| lambert::render(&scene, &settings).expect("benchmark scene renders"))
        });
    }
    group.finish();
}

fn bench_visibility(c: &mut Criterion) {
    let (scene, settings) = benchmark_scene(displaced_icosphere(SPHERE_20K_SUBDIVISIONS));
    // The prepared scene builds the BSP tree once, on the warm-up, as for a camera path.
    let scene = Prepared::new(scene).expect("the benchmark scene is valid");
    let mut group =
        c.benchmark_group(format!("raster/visibility/sphere_20k/{}x{}", settings.film.width, settings.film.height));
    group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(5));
    for name in VisibilityKind::NAMES {
        let settings = settings.clone().with("visibility", *name).expect("a visibility method");
        group.bench_function(*name, |b| b.iter(|| lambert::render(&scene, &settings).expect("renders")));
    }
    group.finish();
}

fn raster(c: &mut Criterion) {
    bench_visibility(c);
    bench_mesh(c, "sphere_20k", SPHERE_20K_SUBDIVISIONS, 20);
    bench_mesh(c, "sphere_1m", SPHERE_1M_SUBDIVISIONS, 10);
}

// criterion_main! would generate an undocumented `pub fn` (missing_docs); this is its body.
fn main() {
    let mut c = Criterion::default().configure_from_args();
    raster(&mut c);
    c.final_summary();
}
