//! `lambert bench-trace`: times ray casting on the peers' benchmark meshes (or a model framed
//! like them) as `../shared/bench/peers/bench_embree.py` does: one primary ray per pixel
//! centre at 1920×1080 (`common.py`'s camera), closest hit with primitive id and t, then the
//! same rays as any-hit (shadow) queries, each ray by ray (`closest_hit_*`, `occluded_*`) and
//! in frustum packets of 4×4-pixel tiles (`*_packet_*`,
//! `TriangleAccel::intersect_image_into`); BVH build time, Mrays/s on one thread and on all
//! threads (wall and CPU time: CPU time stays meaningful while other jobs share the cores),
//! hit counts, memory per triangle, and the fraction of primitive ids that agree with
//! Embree's reference `out/embree_<mesh>_primid.npy` when it exists.
//!
//! ```text
//! lambert bench-trace --mesh sphere_1m
//! RESULT lambert trace sphere_1m build_ms 559.8 tris 1310720 bytes 86921600 bytes_per_tri 66.3 accel bvh cpu_ms 870
//! RESULT lambert trace sphere_1m closest_hit_1t threads 1 best_ms 336.9 median_ms 339.8 Mrays_per_s_best 6.16 ...
//! ```

use anyhow::{bail, Context};
use lambert::raycast::{AccelKind, TraversalStats, TriangleAccel, TriangleHit, PACKET_TILE};
use lambert::Ray;
use lambert_bench::{displaced_icosphere, framed_benchmark_scene, SPHERE_1M_SUBDIVISIONS, SPHERE_20K_SUBDIVISIONS};
use lambert_bench::{peer_primary_rays, read_npy_i32, world_triangles};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Options of `lambert bench-trace`.
#[derive(Debug, clap::Args)]
pub struct BenchTraceArgs {
    /// `sphere_1m` (1,310,720 triangles), `sphere_20k` (20,480), or a model file framed like
    /// the sphere
    #[arg(long, default_value = "sphere_1m")]
    pub mesh: String,
    /// Acceleration structure: bvh, grid or list
    #[arg(long, default_value = "bvh")]
    pub accel: String,
    /// Timed repetitions of each query (after one warm-up)
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub reps: u32,
    /// Builds timed (the best is reported)
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub builds: u32,
    /// Threads of the multi-threaded queries (0 = one per core)
    #[arg(short = 't', long, default_value_t = 0)]
    pub threads: usize,
    /// Embree's primitive-id reference (default: $PEERS_ROOT/out/embree_<mesh>_primid.npy,
    /// PEERS_ROOT defaulting to ~/.cache/lambert-peers); skipped when absent
    #[arg(long)]
    pub reference: Option<PathBuf>,
}

use crate::bench::{median, ms_since};

/// Rays per work item of the multi-threaded ray-by-ray queries.
const CHUNK: usize = 4096;

/// Runs `query` over all rays on `threads` threads (1 = the calling thread), `chunk` rays at
/// a time, writing one result per ray.
fn run_queries<T: Send + Copy>(
    rays: &[Ray],
    out: &mut [T],
    threads: usize,
    chunk: usize,
    query: impl Fn(&[Ray], &mut [T], &mut TraversalStats) + Sync,
) -> TraversalStats {
    if threads <= 1 {
        let mut s = TraversalStats::default();
        query(rays, out, &mut s);
        return s;
    }
    let next = AtomicUsize::new(0);
    let chunks: Vec<(&[Ray], &mut [T])> = rays.chunks(chunk).zip(out.chunks_mut(chunk)).collect();
    type Slot<'a, T> = std::sync::Mutex<Option<(&'a [Ray], &'a mut [T])>>;
    let slots: Vec<Slot<T>> = chunks.into_iter().map(|c| std::sync::Mutex::new(Some(c))).collect();
    let mut total = TraversalStats::default();
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(|| {
                    let mut st = TraversalStats::default();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(slot) = slots.get(i) else { break };
                        let taken = slot.lock().map(|mut g| g.take()).unwrap_or(None);
                        if let Some((r, o)) = taken {
                            query(r, o, &mut st);
                        }
                    }
                    st
                })
            })
            .collect();
        for h in handles {
            if let Ok(st) = h.join() {
                total += st;
            }
        }
    });
    total
}

struct Timing {
    best: f64,
    median: f64,
    /// CPU time of the whole process during the best repetition, ms (0 when unknown).
    cpu: f64,
}

/// CPU time (user + system) of the whole process so far, ms, from /proc/self/stat (clock ticks
/// of 10 ms); 0 where /proc is absent. Wall times are noisy while other jobs share the cores;
/// CPU time is not.
fn process_cpu_ms() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else { return 0.0 };
    // Fields after the parenthesised command name: state is field 3, utime 14, stime 15.
    let Some(rest) = stat.rsplit_once(')').map(|(_, r)| r) else { return 0.0 };
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) * 10.0
}

fn time_reps(reps: u32, mut f: impl FnMut()) -> Timing {
    f(); // warm-up
    let mut times: Vec<(f64, f64)> = (0..reps)
        .map(|_| {
            let c = process_cpu_ms();
            let t = Instant::now();
            f();
            (ms_since(t), process_cpu_ms() - c)
        })
        .collect();
    times.sort_by(|a, b| a.0.total_cmp(&b.0));
    let walls: Vec<f64> = times.iter().map(|t| t.0).collect();
    Timing { best: walls[0], median: median(&walls), cpu: times[0].1 }
}

fn peers_out() -> PathBuf {
    match std::env::var_os("PEERS_ROOT") {
        Some(root) => PathBuf::from(root).join("out"),
        None => PathBuf::from(std::env::var_os("HOME").unwrap_or_default()).join(".cache/lambert-peers/out"),
    }
}

/// Runs `lambert bench-trace`.
///
/// # Errors
/// An unknown `--accel` or `--mesh`, a model file that does not load, an unreadable reference.
pub fn run(args: BenchTraceArgs) -> anyhow::Result<()> {
    let kind: AccelKind = args.accel.parse().context("--accel")?;
    let (label, positions, indices) = match args.mesh.as_str() {
        "sphere_1m" | "sphere_20k" => {
            let level = if args.mesh == "sphere_1m" { SPHERE_1M_SUBDIVISIONS } else { SPHERE_20K_SUBDIVISIONS };
            let m = displaced_icosphere(level);
            (args.mesh.clone(), m.positions, m.indices)
        }
        path => {
            let path = Path::new(path);
            if !path.is_file() {
                bail!("--mesh {}: not sphere_1m, sphere_20k or an existing model file", path.display());
            }
            let t = Instant::now();
            let model = lambert::load_model(path).with_context(|| format!("loading model {}", path.display()))?;
            let label = path.file_name().map_or_else(|| "model".into(), |n| n.to_string_lossy().into_owned());
            println!("RESULT lambert load {label} ms {:.1}", ms_since(t));
            let (scene, _) = framed_benchmark_scene(model);
            let (p, i) = world_triangles(&scene);
            (label, p, i)
        }
    };
    let tris = indices.len();
    let threads =
        if args.threads == 0 { std::thread::available_parallelism().map_or(1, |n| n.get()) } else { args.threads };
    let (w, h) = (lambert_bench::BENCH_WIDTH, lambert_bench::BENCH_HEIGHT);
    let rays = peer_primary_rays(w, h);
    let nrays = rays.len();
    eprintln!("bench-trace {label}: {tris} triangles, {w}x{h} = {nrays} rays, accel {kind}, {threads} threads");

    // Build (rayon's pool: all cores, started before the timing, as Embree's device threads are
    // before its commit).
    rayon::broadcast(|_| ());
    let mut best_build = (f64::INFINITY, 0.0);
    let mut accel = None;
    for _ in 0..args.builds {
        drop(accel.take());
        let c = process_cpu_ms();
        let t = Instant::now();
        let a = TriangleAccel::build(kind, &positions, &indices);
        let ms = ms_since(t);
        if ms < best_build.0 {
            best_build = (ms, process_cpu_ms() - c);
        }
        accel = Some(a);
    }
    let (best_build, build_cpu) = best_build;
    let accel = accel.context("no build was run")?;
    let bytes = accel.memory_bytes();
    println!(
        "RESULT lambert trace {label} build_ms {best_build:.1} tris {tris} bytes {bytes} bytes_per_tri {:.1} accel {kind} \
         cpu_ms {build_cpu:.0}",
        bytes as f64 / tris.max(1) as f64
    );

    // Closest hit.
    let mut hits: Vec<Option<TriangleHit>> = vec![None; nrays];
    let closest = |r: &[Ray], o: &mut [Option<TriangleHit>], s: &mut TraversalStats| {
        for (ray, slot) in r.iter().zip(o.iter_mut()) {
            *slot = accel.intersect(ray, 0.0, f32::INFINITY, s);
        }
    };
    // Packets: square tiles of the image, a band of tile rows per work item.
    let band = w as usize * PACKET_TILE;
    let closest4 = |r: &[Ray], o: &mut [Option<TriangleHit>], s: &mut TraversalStats| {
        accel.intersect_image_into(r, w as usize, 0.0, f32::INFINITY, o, s);
    };
    let mut stats = TraversalStats::default();
    for (what, n) in [("closest_hit_1t", 1), ("closest_hit_mt", threads)] {
        let tm = time_reps(args.reps, || stats = run_queries(&rays, &mut hits, n, CHUNK, closest));
        let count = hits.iter().filter(|h| h.is_some()).count();
        report(&label, what, n, &tm, nrays, count);
    }
    let single = hits.clone();
    for (what, n) in [("closest_hit_packet_1t", 1), ("closest_hit_packet_mt", threads)] {
        let tm = time_reps(args.reps, || {
            run_queries(&rays, &mut hits, n, band, closest4);
        });
        let count = hits.iter().filter(|h| h.is_some()).count();
        report(&label, what, n, &tm, nrays, count);
    }
    let same = single.iter().zip(&hits).filter(|(a, b)| a.map(|h| h.prim) == b.map(|h| h.prim)).count();
    println!("RESULT lambert trace {label} packet_vs_single_primid_agreement {:.6}", same as f64 / nrays as f64);
    println!(
        "RESULT lambert trace {label} closest_hit_cost nodes_per_ray {:.2} prims_per_ray {:.2}",
        stats.nodes_visited as f64 / nrays as f64,
        stats.prims_tested as f64 / nrays as f64
    );
    let (tmin, tmax) =
        hits.iter().flatten().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), h| (lo.min(h.t), hi.max(h.t)));
    println!("RESULT lambert trace {label} t_min {tmin:.5} t_max {tmax:.5}");

    // Any hit, on the same rays (as bench_embree.py's query="OCCLUDED").
    let mut occ = vec![false; nrays];
    let any = |r: &[Ray], o: &mut [bool], s: &mut TraversalStats| {
        for (ray, slot) in r.iter().zip(o.iter_mut()) {
            *slot = accel.occluded(ray, 0.0, f32::INFINITY, s);
        }
    };
    let any4 = |r: &[Ray], o: &mut [bool], s: &mut TraversalStats| {
        accel.occluded_image_into(r, w as usize, 0.0, f32::INFINITY, o, s)
    };
    for (what, n, packets) in [
        ("occluded_1t", 1, false),
        ("occluded_mt", threads, false),
        ("occluded_packet_1t", 1, true),
        ("occluded_packet_mt", threads, true),
    ] {
        let tm = if packets {
            time_reps(args.reps, || {
                run_queries(&rays, &mut occ, n, band, any4);
            })
        } else {
            time_reps(args.reps, || {
                run_queries(&rays, &mut occ, n, CHUNK, any);
            })
        };
        let count = occ.iter().filter(|&&o| o).count();
        report(&label, what, n, &tm, nrays, count);
    }

    // Primitive ids against Embree's.
    let reference = args.reference.clone().unwrap_or_else(|| peers_out().join(format!("embree_{label}_primid.npy")));
    if reference.is_file() {
        let ((rows, cols), ids) =
            read_npy_i32(&reference).with_context(|| format!("reading {}", reference.display()))?;
        if (rows, cols) != (h as usize, w as usize) {
            bail!("{}: shape ({rows}, {cols}) is not ({h}, {w})", reference.display());
        }
        let mine = hits.iter().map(|h| h.map_or(-1, |h| h.prim as i32));
        let agree = mine.zip(&ids).filter(|(a, b)| a == *b).count();
        let ref_hits = ids.iter().filter(|&&i| i >= 0).count();
        println!(
            "RESULT lambert trace {label} primid_agreement {:.6} embree_hits {ref_hits} ({})",
            agree as f64 / nrays as f64,
            reference.display()
        );
    } else {
        eprintln!("bench-trace: no reference {} (run bench_embree.py): ids not compared", reference.display());
    }
    Ok(())
}

fn report(label: &str, what: &str, threads: usize, tm: &Timing, nrays: usize, hits: usize) {
    println!(
        "RESULT lambert trace {label} {what} threads {threads} best_ms {:.1} median_ms {:.1} Mrays_per_s_best {:.2} \
         Mrays_per_s_median {:.2} hits {hits} cpu_ms {:.0} Mrays_per_cpu_s {:.2}",
        tm.best,
        tm.median,
        nrays as f64 / tm.best / 1e3,
        nrays as f64 / tm.median / 1e3,
        tm.cpu,
        if tm.cpu > 0.0 { nrays as f64 / tm.cpu / 1e3 } else { 0.0 }
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_queries_fill_every_slot() {
        let rays = vec![Ray::new(lambert::Vec3::ZERO, lambert::Vec3::X); 10_000];
        let mut out = vec![0u32; rays.len()];
        let s = run_queries(&rays, &mut out, 3, CHUNK, |r, o, s| {
            for slot in o.iter_mut().take(r.len()) {
                *slot += 1;
                s.prims_tested += 1;
            }
        });
        assert!(out.iter().all(|&v| v == 1));
        assert_eq!(s.prims_tested, 10_000);
    }
}
