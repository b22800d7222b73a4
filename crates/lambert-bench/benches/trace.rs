//! Criterion benches of the acceleration structures on the peers' ray-casting benchmark
//! (`lambert_bench::peer_primary_rays`: 1920×1080 primary rays from the peers'
//! camera), one thread:
//!
//! - `trace/build/sphere_20k/{bvh,grid}`: building over 20,480 triangles
//! - `trace/bvh/sphere_20k/1920x1080/{closest,occluded}`: closest and any-hit queries, ray by
//!   ray, and `{closest,occluded}_tiles`: the same rays as frustum packets of 4×4 pixels
//!   (`TriangleAccel::intersect_image_into`)
//! - `trace/bvh/sphere_20k/incoherent/{closest,occluded}`: the first [`INCOHERENT`] of the
//!   peers' incoherent rays (`$PEERS_ROOT/inputs/rays_incoherent.f32`, inside-out, random
//!   directions), ray by ray; when that file is absent, as many rays of the seeded equivalent
//!   `lambert_bench::incoherent_rays` (same distribution, not the same rays)
//! - the same for `sphere_1m` (1,310,720 triangles) when `LAMBERT_BENCH_1M=1`
//!
//! Run: `cargo bench -p lambert-bench --bench trace` (`-- build` for one group). The figures beside
//! Embree and Mitsuba come from `lambert bench-trace` / `scripts/bench_trace.sh`.

use criterion::Criterion;
use lambert::raycast::{AccelKind, TraversalStats, TriangleAccel};
use lambert::Ray;
use lambert_bench::peer_primary_rays;
use lambert_bench::{displaced_icosphere, SPHERE_1M_SUBDIVISIONS, SPHERE_20K_SUBDIVISIONS};
use std::hint::black_box;
use std::time::Duration;

/// Incoherent rays per iteration (an eighth of the peers' 2,073,600).
const INCOHERENT: usize = 1 << 18;

/// The incoherent rays: the peers' file when present, else the seeded equivalent.
fn incoherent() -> Vec<Ray> {
    let path = lambert_bench::peer_incoherent_rays_path();
    match lambert_bench::read_rays_f32(&path) {
        Ok(mut rays) if rays.len() >= INCOHERENT => {
            rays.truncate(INCOHERENT);
            rays
        }
        _ => {
            eprintln!("trace bench: {} absent: seeded incoherent rays generated in Rust", path.display());
            lambert_bench::incoherent_rays(INCOHERENT, 1)
        }
    }
}

fn bench_mesh(c: &mut Criterion, name: &str, subdivisions: u32) {
    let mesh = displaced_icosphere(subdivisions);
    let mut group = c.benchmark_group(format!("trace/build/{name}"));
    group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    for kind in [AccelKind::Bvh, AccelKind::Grid] {
        group.bench_function(kind.name(), |b| {
            b.iter(|| TriangleAccel::build(kind, black_box(&mesh.positions), &mesh.indices))
        });
    }
    group.finish();

    let rays = peer_primary_rays(1920, 1080);
    let accel = TriangleAccel::build(AccelKind::Bvh, &mesh.positions, &mesh.indices);
    let mut group = c.benchmark_group(format!("trace/bvh/{name}/1920x1080"));
    group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(5));
    group.bench_function("closest", |b| {
        b.iter(|| {
            let mut s = TraversalStats::default();
            rays.iter().filter(|r| accel.intersect(r, 0.0, f32::INFINITY, &mut s).is_some()).count()
        })
    });
    group.bench_function("occluded", |b| {
        b.iter(|| {
            let mut s = TraversalStats::default();
            rays.iter().filter(|r| accel.occluded(r, 0.0, f32::INFINITY, &mut s)).count()
        })
    });
    let mut hits = vec![None; rays.len()];
    group.bench_function("closest_tiles", |b| {
        b.iter(|| {
            let mut s = TraversalStats::default();
            accel.intersect_image_into(&rays, 1920, 0.0, f32::INFINITY, &mut hits, &mut s);
            hits.iter().filter(|h| h.is_some()).count()
        })
    });
    let mut occ = vec![false; rays.len()];
    group.bench_function("occluded_tiles", |b| {
        b.iter(|| {
            let mut s = TraversalStats::default();
            accel.occluded_image_into(&rays, 1920, 0.0, f32::INFINITY, &mut occ, &mut s);
            occ.iter().filter(|&&o| o).count()
        })
    });
    group.finish();

    let rays = incoherent();
    let mut group = c.benchmark_group(format!("trace/bvh/{name}/incoherent"));
    group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(5));
    let mut hits = vec![None; rays.len()];
    group.bench_function("closest", |b| {
        b.iter(|| {
            let mut s = TraversalStats::default();
            accel.intersect_into(&rays, 0.0, f32::INFINITY, &mut hits, &mut s);
            hits.iter().filter(|h| h.is_some()).count()
        })
    });
    let mut occ = vec![false; rays.len()];
    group.bench_function("occluded", |b| {
        b.iter(|| {
            let mut s = TraversalStats::default();
            accel.occluded_into(&rays, 0.0, f32::INFINITY, &mut occ, &mut s);
            occ.iter().filter(|&&o| o).count()
        })
    });
    group.finish();
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    bench_mesh(&mut c, "sphere_20k", SPHERE_20K_SUBDIVISIONS);
    if std::env::var_os("LAMBERT_BENCH_1M").is_some_and(|v| v == "1") {
        bench_mesh(&mut c, "sphere_1m", SPHERE_1M_SUBDIVISIONS);
    }
    c.final_summary();
}
