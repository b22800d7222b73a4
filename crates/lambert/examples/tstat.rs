use lambert::trace::accel::{bench::peer_primary_rays, AccelKind, TraversalStats, TriangleAccel};
use std::time::Instant;
fn main() {
    let level: u32 = std::env::args().nth(1).map_or(8, |s| s.parse().unwrap());
    let m = lambert::testing::displaced_icosphere(level);
    if std::env::args().nth(2).as_deref() == Some("build") {
        for _ in 0..5 {
            let t = Instant::now();
            let a = TriangleAccel::build(AccelKind::Bvh, &m.positions, &m.indices);
            println!("build {:.1} ms {}", t.elapsed().as_secs_f64() * 1e3, a.memory_bytes());
        }
        return;
    }
    let t = Instant::now();
    let a = TriangleAccel::build(AccelKind::Bvh, &m.positions, &m.indices);
    println!(
        "build {:.1} ms, {} tris, {:.1} B/tri",
        t.elapsed().as_secs_f64() * 1e3,
        m.indices.len(),
        a.memory_bytes() as f64 / m.indices.len() as f64
    );
    let rays = peer_primary_rays(1920, 1080);
    let (mut hs, mut ms) = (TraversalStats::default(), TraversalStats::default());
    let (mut nh, mut nm) = (0u64, 0u64);
    for r in &rays {
        let mut s = TraversalStats::default();
        let h = a.intersect(r, 0.0, f32::INFINITY, &mut s);
        if h.is_some() {
            hs += s;
            nh += 1
        } else {
            ms += s;
            nm += 1
        }
    }
    println!(
        "hit rays {nh}: nodes {:.2} prims {:.2}; miss rays {nm}: nodes {:.2} prims {:.2}",
        hs.nodes_visited as f64 / nh as f64,
        hs.prims_tested as f64 / nh as f64,
        ms.nodes_visited as f64 / nm as f64,
        ms.prims_tested as f64 / nm as f64
    );
    let hit_rays: Vec<_> = rays
        .iter()
        .filter(|r| a.intersect(r, 0.0, f32::INFINITY, &mut TraversalStats::default()).is_some())
        .copied()
        .collect();
    let miss_rays: Vec<_> = rays
        .iter()
        .filter(|r| a.intersect(r, 0.0, f32::INFINITY, &mut TraversalStats::default()).is_none())
        .copied()
        .collect();
    for (name, set) in [("hit", &hit_rays), ("miss", &miss_rays)] {
        let t = Instant::now();
        let mut s = TraversalStats::default();
        let mut n = 0;
        for r in set.iter() {
            n += a.intersect(r, 0.0, f32::INFINITY, &mut s).is_some() as u32;
        }
        let e = t.elapsed().as_secs_f64();
        println!("{name} rays: {:.1} ms, {:.1} ns/ray ({n})", e * 1e3, e * 1e9 / set.len() as f64);
    }
    for _ in 0..3 {
        let t = Instant::now();
        let mut s = TraversalStats::default();
        let mut n = 0;
        for r in &rays {
            n += a.intersect(r, 0.0, f32::INFINITY, &mut s).is_some() as u32;
        }
        println!(
            "closest 1t {:.1} ms ({n} hits) {:.2} Mrays/s",
            t.elapsed().as_secs_f64() * 1e3,
            rays.len() as f64 / t.elapsed().as_secs_f64() / 1e6
        );
    }
    let mut out = vec![None; rays.len()];
    let mut occ = vec![false; rays.len()];
    for _ in 0..3 {
        let t = Instant::now();
        let mut s = TraversalStats::default();
        a.intersect_packets_into(&rays, 0.0, f32::INFINITY, &mut out, &mut s);
        let e = t.elapsed().as_secs_f64();
        let n = out.iter().filter(|h| h.is_some()).count();
        println!(
            "packets {:.1} ms ({n} hits) {:.2} Mrays/s  nodes/ray {:.2} prims/ray {:.2}",
            e * 1e3,
            rays.len() as f64 / e / 1e6,
            s.nodes_visited as f64 / rays.len() as f64,
            s.prims_tested as f64 / rays.len() as f64
        );
    }
    {
        let (w, h) = (1920usize, 1080usize);
        let mut tiled = Vec::with_capacity(rays.len());
        for ty in (0..h).step_by(4) {
            for tx in (0..w).step_by(4) {
                for y in ty..(ty + 4).min(h) {
                    for x in tx..tx + 4 {
                        tiled.push(rays[y * w + x]);
                    }
                }
            }
        }
        let mut o2 = vec![None; tiled.len()];
        for _ in 0..2 {
            let t = Instant::now();
            let mut s = TraversalStats::default();
            a.intersect_image_into(&rays, 1920, 0.0, f32::INFINITY, &mut o2, &mut s);
            let e = t.elapsed().as_secs_f64();
            println!(
                "tiled packets {:.1} ms {:.2} Mrays/s nodes/ray {:.2}",
                e * 1e3,
                rays.len() as f64 / e / 1e6,
                s.nodes_visited as f64 / rays.len() as f64
            );
        }
    }
    let mut same = 0;
    for (r, h) in rays.iter().zip(&out) {
        let single = a.intersect(r, 0.0, f32::INFINITY, &mut TraversalStats::default());
        same += (single.map(|h| (h.t, h.prim)) == h.map(|h| (h.t, h.prim))) as usize;
    }
    println!("packet == single: {same} / {}", rays.len());
    for _ in 0..3 {
        let t = Instant::now();
        let mut s = TraversalStats::default();
        let mut n = 0;
        for r in &rays {
            n += a.occluded(r, 0.0, f32::INFINITY, &mut s) as usize;
        }
        let e = t.elapsed().as_secs_f64();
        let t2 = Instant::now();
        a.occluded_image_into(&rays, 1920, 0.0, f32::INFINITY, &mut occ, &mut s);
        let e2 = t2.elapsed().as_secs_f64();
        let n2 = occ.iter().filter(|&&o| o).count();
        println!(
            "occluded single {:.2} Mrays/s ({n}), packets {:.2} Mrays/s ({n2})",
            rays.len() as f64 / e / 1e6,
            rays.len() as f64 / e2 / 1e6
        );
    }
}
