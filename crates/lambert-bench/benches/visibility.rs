//! Criterion benches of the visibility building blocks (`lambert::visibility`):
//!
//! - `raster/visibility/bsp/build/{sphere_20k,sphere_327k}`: BSP build time with the
//!   least-crossing choice on the peers' displaced icosphere (subdivisions 5 and 7: 20,480
//!   and 327,680 triangles); the tree's nodes, depth and splits are printed first.
//! - `raster/visibility/bsp/back_to_front/sphere_20k`: one traversal of the 20k tree (the
//!   per-frame cost of a camera path).
//! - `raster/visibility/painter/{order,detect_overlaps}/sphere_20k`: the painter's sort and
//!   the cyclic-overlap detector on the benchmark view of the 20k sphere.
//!
//! Run: `cargo bench -p lambert-bench --bench visibility` (`-- --test` runs each once).

use criterion::{black_box, Criterion};
use lambert::visibility::{detect_overlaps, painter_order, BspSettings, BspTree, PainterKey};
use lambert::{Vec2, Vec3};
use lambert_bench::{displaced_icosphere, BENCH_EYE};
use std::time::Duration;

fn triangles(subdivisions: u32) -> Vec<[Vec3; 3]> {
    let m = displaced_icosphere(subdivisions);
    m.indices.iter().map(|i| i.map(|k| m.positions[k as usize])).collect()
}

fn bsp(c: &mut Criterion) {
    let settings = BspSettings::default();
    let mut group = c.benchmark_group("raster/visibility/bsp/build");
    group.sample_size(10).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(5));
    for (name, level) in [("sphere_20k", 5), ("sphere_327k", 7)] {
        let tris = triangles(level);
        let s = BspTree::build(&tris, &settings).stats();
        eprintln!(
            "{name}: {} triangles -> {} nodes, depth {}, {} splits ({:.3} per triangle), {} fragments",
            tris.len(),
            s.nodes,
            s.depth,
            s.splits,
            s.splits as f64 / tris.len() as f64,
            s.fragments
        );
        group.bench_function(name, |b| b.iter(|| BspTree::build(black_box(&tris), &settings)));
    }
    group.finish();

    let tris = triangles(5);
    let tree = BspTree::build(&tris, &settings);
    let mut group = c.benchmark_group("raster/visibility/bsp/back_to_front");
    group.sample_size(20).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3));
    group.bench_function("sphere_20k", |b| b.iter(|| tree.back_to_front(black_box(BENCH_EYE)).len()));
    group.finish();
}

fn painter(c: &mut Criterion) {
    // The benchmark camera: eye (0, 0, 3) looking at the origin, so eye space is a shift by −3 in z.
    let eye: Vec<[Vec3; 3]> = triangles(5).iter().map(|t| t.map(|p| p - BENCH_EYE)).collect();
    let depths: Vec<[f32; 3]> = eye.iter().map(|t| t.map(|p| -p.z)).collect();
    let screen: Vec<[Vec2; 3]> =
        eye.iter().map(|t| t.map(|p| Vec2::new(960.0 + 1303.0 * p.x / -p.z, 540.0 - 1303.0 * p.y / -p.z))).collect();
    let report = detect_overlaps(&eye, &screen);
    eprintln!("sphere_20k overlaps: {report}");
    let mut group = c.benchmark_group("raster/visibility/painter");
    group.sample_size(10).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3));
    group.bench_function("order/sphere_20k", |b| b.iter(|| painter_order(black_box(&depths), PainterKey::Min)));
    group.bench_function("detect_overlaps/sphere_20k", |b| b.iter(|| detect_overlaps(black_box(&eye), &screen)));
    group.finish();
}

// criterion_main! would generate an undocumented `pub fn` (missing_docs); this is its body.
fn main() {
    let mut c = Criterion::default().configure_from_args();
    bsp(&mut c);
    painter(&mut c);
    c.final_summary();
}
