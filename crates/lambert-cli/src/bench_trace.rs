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
//! Then the peers' incoherent rays (`$PEERS_ROOT/inputs/rays_incoherent.f32`, written by
//! `common.incoherent_rays()`: 2,073,600 rays from inside the mesh in random directions, the
//! diffuse-bounce workload), closest hit and any hit on one thread and on all
//! (`incoherent_closest_hit_{1t,mt}`, `incoherent_occluded_{1t,mt}`), their primitive ids
//! against Embree's `out/embree_<mesh>_incoherent_primid.npy`; the rays that disagree are
//! checked for ties (both triangles touched, their hit distances in f64 within 10⁻⁴
//! relative: rays through a shared edge or vertex, or nearly). The same rays are also traced
//! in the order of `TriangleAccel::coherent_order` (`incoherent_*_sorted_*`, the sort
//! included in the time), which must give the same answers. Skipped,
//! with a message, when the rays file is absent (`bench_embree.py` writes it).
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
    /// Which cases: `primary`, `incoherent`, or both (comma-separated)
    #[arg(long, default_value = "primary,incoherent")]
    pub cases: String,
    /// The incoherent rays (default: $PEERS_ROOT/inputs/rays_incoherent.f32)
    #[arg(long)]
    pub rays: Option<PathBuf>,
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
    lambert_bench::peers_root().join("out")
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
    let cases: Vec<&str> = args.cases.split(',').map(str::trim).collect();
    if let Some(c) = cases.iter().find(|c| !["primary", "incoherent"].contains(c)) {
        bail!("--cases: unknown case {c:?} (primary, incoherent)");
    }
    let tris = indices.len();
    let threads =
        if args.threads == 0 { std::thread::available_parallelism().map_or(1, |n| n.get()) } else { args.threads };
    eprintln!("bench-trace {label}: {tris} triangles, accel {kind}, {threads} threads");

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
         cpu_ms {build_cpu:.0} sah_cost {:.2}",
        bytes as f64 / tris.max(1) as f64,
        accel.sah_cost().unwrap_or(0.0)
    );

    if cases.contains(&"primary") {
        primary(&args, &label, &accel, threads)?;
    }
    if cases.contains(&"incoherent") {
        incoherent(&args, &label, &accel, threads, (&positions, &indices))?;
    }
    Ok(())
}

/// The primary-ray cases: closest and any hit, ray by ray and in frustum packets, and the ids
/// against Embree's.
fn primary(args: &BenchTraceArgs, label: &str, accel: &TriangleAccel, threads: usize) -> anyhow::Result<()> {
    let label = label.to_string();
    let (w, h) = (lambert_bench::BENCH_WIDTH, lambert_bench::BENCH_HEIGHT);
    let rays = peer_primary_rays(w, h);
    let nrays = rays.len();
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

/// The incoherent-ray cases (see the module docs).
fn incoherent(
    args: &BenchTraceArgs,
    label: &str,
    accel: &TriangleAccel,
    threads: usize,
    (positions, indices): (&[lambert::Vec3], &[[u32; 3]]),
) -> anyhow::Result<()> {
    let path = args.rays.clone().unwrap_or_else(lambert_bench::peer_incoherent_rays_path);
    if !path.is_file() {
        eprintln!(
            "bench-trace: no incoherent rays {} (run ../shared/bench/peers/bench_embree.py, which writes them): \
             incoherent cases skipped",
            path.display()
        );
        return Ok(());
    }
    let rays = lambert_bench::read_rays_f32(&path).with_context(|| format!("reading {}", path.display()))?;
    let nrays = rays.len();
    eprintln!("bench-trace {label}: {nrays} incoherent rays from {}", path.display());
    let mut hits: Vec<Option<TriangleHit>> = vec![None; nrays];
    let closest = |r: &[Ray], o: &mut [Option<TriangleHit>], s: &mut TraversalStats| {
        accel.intersect_into(r, 0.0, f32::INFINITY, o, s);
    };
    let mut stats = TraversalStats::default();
    for (what, n) in [("incoherent_closest_hit_1t", 1), ("incoherent_closest_hit_mt", threads)] {
        let tm = time_reps(args.reps, || stats = run_queries(&rays, &mut hits, n, CHUNK, closest));
        let count = hits.iter().filter(|h| h.is_some()).count();
        report(label, what, n, &tm, nrays, count);
    }
    println!(
        "RESULT lambert trace {label} incoherent_closest_hit_cost nodes_per_ray {:.2} prims_per_ray {:.2}",
        stats.nodes_visited as f64 / nrays as f64,
        stats.prims_tested as f64 / nrays as f64
    );
    let mut occ = vec![false; nrays];
    let any = |r: &[Ray], o: &mut [bool], s: &mut TraversalStats| accel.occluded_into(r, 0.0, f32::INFINITY, o, s);
    for (what, n) in [("incoherent_occluded_1t", 1), ("incoherent_occluded_mt", threads)] {
        let tm = time_reps(args.reps, || stats = run_queries(&rays, &mut occ, n, CHUNK, any));
        let count = occ.iter().filter(|&&o| o).count();
        report(label, what, n, &tm, nrays, count);
    }
    println!(
        "RESULT lambert trace {label} incoherent_occluded_cost nodes_per_ray {:.2} prims_per_ray {:.2}",
        stats.nodes_visited as f64 / nrays as f64,
        stats.prims_tested as f64 / nrays as f64
    );
    // The same rays reordered for locality (TriangleAccel::coherent_order), the sort and the
    // scatter back included in the time.
    let mut sorted_hits: Vec<Option<TriangleHit>> = vec![None; nrays];
    for (what, n) in [("incoherent_closest_hit_sorted_1t", 1), ("incoherent_closest_hit_sorted_mt", threads)] {
        let tm = time_reps(args.reps, || {
            let order = accel.coherent_order(&rays, n > 1);
            let sorted: Vec<Ray> = order.iter().map(|&i| rays[i as usize]).collect();
            let mut out = vec![None; nrays];
            stats = run_queries(&sorted, &mut out, n, CHUNK, closest);
            for (&i, h) in order.iter().zip(out) {
                sorted_hits[i as usize] = h;
            }
        });
        let count = sorted_hits.iter().filter(|h| h.is_some()).count();
        report(label, what, n, &tm, nrays, count);
    }
    let differ = hits.iter().zip(&sorted_hits).filter(|(a, b)| a.map(|h| h.prim) != b.map(|h| h.prim)).count();
    if differ > 0 {
        bail!("{differ} incoherent rays: the sorted order gives another hit");
    }
    let mut sorted_occ = vec![false; nrays];
    for (what, n) in [("incoherent_occluded_sorted_1t", 1), ("incoherent_occluded_sorted_mt", threads)] {
        let tm = time_reps(args.reps, || {
            let order = accel.coherent_order(&rays, n > 1);
            let sorted: Vec<Ray> = order.iter().map(|&i| rays[i as usize]).collect();
            let mut out = vec![false; nrays];
            stats = run_queries(&sorted, &mut out, n, CHUNK, any);
            for (&i, o) in order.iter().zip(out) {
                sorted_occ[i as usize] = o;
            }
        });
        let count = sorted_occ.iter().filter(|&&o| o).count();
        report(label, what, n, &tm, nrays, count);
    }
    if sorted_occ != occ {
        bail!("incoherent rays: the sorted order gives other any-hit answers");
    }
    let occ_vs_closest = occ.iter().zip(&hits).filter(|(o, h)| **o != h.is_some()).count();
    if occ_vs_closest > 0 {
        bail!("{occ_vs_closest} incoherent rays: occluded disagrees with closest hit");
    }

    let reference = peers_out().join(format!("embree_{label}_incoherent_primid.npy"));
    if !reference.is_file() {
        eprintln!("bench-trace: no reference {} (run bench_embree.py): ids not compared", reference.display());
        return Ok(());
    }
    let ids = lambert_bench::read_npy_i32_1d(&reference).with_context(|| format!("reading {}", reference.display()))?;
    if ids.len() != nrays {
        bail!("{}: {} ids for {nrays} rays", reference.display(), ids.len());
    }
    let mut agree = 0usize;
    let (mut ties, mut others) = (0usize, Vec::new());
    for (i, (h, &e)) in hits.iter().zip(&ids).enumerate() {
        let mine = h.map_or(-1, |h| h.prim as i32);
        if mine == e {
            agree += 1;
            continue;
        }
        // A tie: both triangles are hit, at distances within 1e-4 relative (in f64).
        let t_of =
            |p: i32| usize::try_from(p).ok().and_then(|p| hit_distance_f64(&rays[i], positions, indices.get(p)?));
        match (t_of(mine), t_of(e)) {
            (Some(a), Some(b)) if (a - b).abs() <= 1e-4 * a.abs().max(b.abs()) => ties += 1,
            (a, b) => others.push((i, mine, e, a, b)),
        }
    }
    println!(
        "RESULT lambert trace {label} incoherent_primid_agreement {:.6} differ {} ties {ties} not_ties {} ({})",
        agree as f64 / nrays as f64,
        nrays - agree,
        others.len(),
        reference.display()
    );
    for (i, mine, e, a, b) in others.iter().take(5) {
        eprintln!("bench-trace: ray {i}: lambert prim {mine} (t {a:?}), embree prim {e} (t {b:?})");
    }
    Ok(())
}

/// The distance along `ray` to triangle `tri` of `positions`, in f64 (Möller–Trumbore), for
/// telling ties from disagreements: a ray passing within 10⁻⁴ (in barycentric coordinates)
/// of the triangle's edges counts as touching it, as rays through a shared edge or vertex
/// (where the two f32 tests may pick either neighbour) do.
fn hit_distance_f64(ray: &Ray, positions: &[lambert::Vec3], tri: &[u32; 3]) -> Option<f64> {
    let p = |i: u32| positions.get(i as usize).map(|v| [v.x as f64, v.y as f64, v.z as f64]);
    let (a, b, c) = (p(tri[0])?, p(tri[1])?, p(tri[2])?);
    let sub = |x: [f64; 3], y: [f64; 3]| [x[0] - y[0], x[1] - y[1], x[2] - y[2]];
    let cross =
        |x: [f64; 3], y: [f64; 3]| [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]];
    let dot = |x: [f64; 3], y: [f64; 3]| x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    let o = [ray.origin.x as f64, ray.origin.y as f64, ray.origin.z as f64];
    let d = [ray.dir.x as f64, ray.dir.y as f64, ray.dir.z as f64];
    let (e1, e2) = (sub(b, a), sub(c, a));
    let pv = cross(d, e2);
    let det = dot(e1, pv);
    if det.abs() < 1e-300 {
        return None;
    }
    let tv = sub(o, a);
    let u = dot(tv, pv) / det;
    let qv = cross(tv, e1);
    let v = dot(d, qv) / det;
    let eps = 1e-4;
    if u < -eps || v < -eps || u + v > 1.0 + eps {
        return None;
    }
    let t = dot(e2, qv) / det;
    (t > 0.0).then_some(t)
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
