//! The acceleration structures against each other and against brute force:
//! - list, grid and BVH return the same nearest hit (t within 1e-4 relative; the same
//!   triangle except for exact ties) and the same `occluded` answer, for random rays on random
//!   triangle soups and on a closed mesh, from around it and inside-out (the peers'
//!   incoherent rays in small: origins inside, random directions) (proptest, fixed seed);
//! - the generic [`Accel`] with a caller-supplied box test against brute force;
//! - watertightness: 10⁶ random rays from points inside the closed displaced icosphere
//!   (5 subdivisions, 20,480 triangles) all hit, and rays aimed exactly at its vertices and
//!   edge midpoints all hit;
//! - a scene's flattened still meshes (one world-space structure) against the same scene
//!   traced object by object: the same object, primitive and t (within 1e-5 relative) and
//!   the same `occluded` answers, ray by ray and in frustum packets, with every structure;
//!   and a transformed closed mesh stays watertight when flattened.

use lambert::raycast::{Accel, AccelKind, BoundingVolumeKind, Spans, TraceScene, TraceStats};
use lambert::raycast::{TraversalStats, TriangleAccel, TriangleHit, PACKET_SIZE};
use lambert::{Aabb, Ray};
use lambert::{Geometry, Material, Scene, Shape, Transform, Vec3};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use std::sync::Arc;

fn config(cases: u32) -> Config {
    Config { cases, rng_seed: RngSeed::Fixed(0x01a3_be57), failure_persistence: None, ..Config::default() }
}

fn v3(r: f32) -> impl Strategy<Value = Vec3> {
    (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// A soup of `n` triangles: a random centre in [-4, 4]³ and random corners within ±1 of it.
fn soup(max: usize) -> impl Strategy<Value = (Vec<Vec3>, Vec<[u32; 3]>)> {
    prop::collection::vec((v3(4.0), v3(1.0), v3(1.0), v3(1.0)), 1..max).prop_map(|tris| {
        let mut pos = Vec::new();
        let mut idx = Vec::new();
        for (c, a, b, d) in tris {
            let i = pos.len() as u32;
            pos.extend([c + a, c + b, c + d]);
            idx.push([i, i + 1, i + 2]);
        }
        (pos, idx)
    })
}

fn ray() -> impl Strategy<Value = Ray> {
    (v3(6.0), v3(1.0))
        .prop_filter_map("zero direction", |(o, d)| (d.length() > 1e-3).then(|| Ray::new(o, d.normalize())))
}

/// Checks that `b` is the same nearest hit as the reference `a`.
fn same_hit(a: Option<TriangleHit>, b: Option<TriangleHit>, what: &str) -> Result<(), TestCaseError> {
    match (a, b) {
        (None, None) => Ok(()),
        (Some(a), Some(b)) => {
            let tol = 1e-4 * a.t.abs().max(1e-3);
            prop_assert!((a.t - b.t).abs() <= tol, "{what}: t {} vs {}", a.t, b.t);
            prop_assert!(a.prim == b.prim || (a.t - b.t).abs() <= tol, "{what}: prim {} vs {}", a.prim, b.prim);
            Ok(())
        }
        _ => Err(TestCaseError::fail(format!("{what}: {a:?} vs {b:?}"))),
    }
}

fn all_kinds(pos: &[Vec3], idx: &[[u32; 3]]) -> Vec<TriangleAccel> {
    AccelKind::ALL.iter().map(|&k| TriangleAccel::build(k, pos, idx)).collect()
}

fn check_rays(accels: &[TriangleAccel], rays: &[Ray], tmax: f32) -> Result<usize, TestCaseError> {
    let mut hits = 0;
    let mut s = TraversalStats::default();
    for r in rays {
        let reference = accels[0].intersect(r, 0.0, tmax, &mut s);
        let occ_ref = accels[0].occluded(r, 0.0, tmax, &mut s);
        prop_assert_eq!(reference.is_some(), occ_ref);
        hits += reference.is_some() as usize;
        for a in &accels[1..] {
            same_hit(reference, a.intersect(r, 0.0, tmax, &mut s), a.kind().name())?;
            prop_assert_eq!(a.occluded(r, 0.0, tmax, &mut s), occ_ref, "{} occluded", a.kind());
            // A shorter interval: occluded exactly when the nearest hit is inside it.
            if let Some(h) = reference {
                let half = 0.5 * h.t;
                let expect = accels[0].intersect(r, 0.0, half, &mut s).is_some();
                prop_assert_eq!(a.occluded(r, 0.0, half, &mut s), expect, "{} occluded to t/2", a.kind());
            }
        }
    }
    // Packets agree as well: these rays (different origins) fall back to single rays; the
    // fans below share an origin, so they go through the frustum traversal, with mixed
    // direction signs (ray by ray again) or, in the second fan, one octant.
    let o = rays.first().map_or(Vec3::ZERO, |r| r.origin);
    let fan: Vec<Ray> = rays.iter().map(|r| Ray::new(o, r.dir)).collect();
    let s0 = rays.first().map_or(Vec3::ONE, |r| r.dir.signum());
    let octant: Vec<Ray> = rays.iter().map(|r| Ray::new(o, r.dir.abs() * s0)).collect();
    for set in [rays, &fan, &octant] {
        for a in accels {
            let mut many = vec![None; set.len()];
            a.intersect_packets_into(set, 0.0, tmax, &mut many, &mut s);
            let mut occ = vec![false; set.len()];
            a.occluded_packets_into(set, 0.0, tmax, &mut occ, &mut s);
            let mut tiles = vec![None; set.len()];
            a.intersect_image_into(set, 7, 0.0, tmax, &mut tiles, &mut s);
            let mut tile_occ = vec![false; set.len()];
            a.occluded_image_into(set, 7, 0.0, tmax, &mut tile_occ, &mut s);
            for (i, r) in set.iter().enumerate() {
                let want = accels[0].intersect(r, 0.0, tmax, &mut s);
                same_hit(want, many[i], "packet")?;
                same_hit(want, tiles[i], "image tile")?;
                prop_assert_eq!(occ[i], want.is_some(), "packet occluded");
                prop_assert_eq!(tile_occ[i], want.is_some(), "image tile occluded");
            }
        }
    }
    Ok(hits)
}

proptest! {
    #![proptest_config(config(48))]

    #[test]
    fn list_grid_and_bvh_agree_on_random_soups((pos, idx) in soup(300), rays in prop::collection::vec(ray(), 64)) {
        let accels = all_kinds(&pos, &idx);
        check_rays(&accels, &rays, f32::INFINITY)?;
        check_rays(&accels, &rays, 3.0)?;
    }

    #[test]
    fn generic_accel_matches_brute_force_on_boxes(
        boxes in prop::collection::vec((v3(5.0), v3(1.0)), 1..200),
        rays in prop::collection::vec(ray(), 64),
    ) {
        let boxes: Vec<Aabb> = boxes.iter().map(|&(c, e)| Aabb { min: c - e.abs(), max: c + e.abs() }).collect();
        // The entry distance of a ray into a box (slab test), if it enters in (0, ∞).
        let enter = |r: &Ray, b: &Aabb| -> Option<f32> {
            let inv = r.dir.recip();
            let t0 = (b.min - r.origin) * inv;
            let t1 = (b.max - r.origin) * inv;
            let tn = t0.min(t1).max_element();
            let tf = t0.max(t1).min_element();
            (tn <= tf && tn > 0.0).then_some(tn)
        };
        for kind in AccelKind::ALL {
            let accel = Accel::build(kind, &boxes);
            for r in &rays {
                let mut s = TraversalStats::default();
                let brute = boxes.iter().enumerate().filter_map(|(i, b)| enter(r, b).map(|t| (i as u32, t)))
                    .min_by(|a, b| a.1.total_cmp(&b.1));
                let got = accel.intersect(r, 0.0, f32::INFINITY, &mut s, |p, tmax| {
                    enter(r, &boxes[p as usize]).filter(|&t| t < tmax)
                });
                match (brute, got) {
                    (None, None) => {}
                    (Some(a), Some(b)) => prop_assert!(a.1 == b.1, "{kind}: {a:?} vs {b:?}"),
                    _ => prop_assert!(false, "{kind}: {brute:?} vs {got:?}"),
                }
                let occ = accel.occluded(r, 0.0, f32::INFINITY, &mut s, |p, _| enter(r, &boxes[p as usize]).is_some());
                prop_assert_eq!(occ, brute.is_some(), "{} occluded", kind);
            }
        }
    }
}

proptest! {
    #![proptest_config(config(16))]

    #[test]
    fn list_grid_and_bvh_agree_on_a_mesh(rays in prop::collection::vec((v3(1.5), v3(1.0)), 200)) {
        // The displaced icosphere at 3 subdivisions (1,280 triangles), rays from around and inside.
        let m = lambert_bench::displaced_icosphere(3);
        let accels = all_kinds(&m.positions, &m.indices);
        // Each ray aims at a point near the centre, so most hit (from outside or inside).
        let rays: Vec<Ray> = rays
            .iter()
            .map(|&(o, c)| (o, c * 0.5 - o))
            .filter(|(_, d)| d.length() > 1e-3)
            .map(|(o, d)| Ray::new(o, d.normalize()))
            .collect();
        let hits = check_rays(&accels, &rays, f32::INFINITY)?;
        prop_assert!(hits > rays.len() / 2, "{hits} of {} rays hit", rays.len());
    }

    #[test]
    fn list_grid_and_bvh_agree_on_inside_out_rays(seed in 0u64..1 << 40) {
        // The peers' incoherent workload in small: origins in the ball of radius 0.5 inside the
        // displaced icosphere (3 subdivisions), directions uniform; every ray hits from inside.
        let m = lambert_bench::displaced_icosphere(3);
        let accels = all_kinds(&m.positions, &m.indices);
        let rays = lambert_bench::incoherent_rays(300, seed);
        let hits = check_rays(&accels, &rays, f32::INFINITY)?;
        prop_assert_eq!(hits, rays.len());
        check_rays(&accels, &rays, 0.95)?;
    }
}

#[test]
fn packets_of_primary_rays_equal_single_rays() {
    // The peers' camera at 192×108 on the 5-subdivision sphere: one origin, so frustum
    // packets (4×4 tiles and runs of 16), against ray-by-ray queries.
    let m = lambert_bench::displaced_icosphere(lambert_bench::SPHERE_20K_SUBDIVISIONS);
    let accel = TriangleAccel::build(AccelKind::Bvh, &m.positions, &m.indices);
    let rays = lambert_bench::peer_primary_rays(192, 108);
    let mut s = TraversalStats::default();
    let mut tiles = vec![None; rays.len()];
    accel.intersect_image_into(&rays, 192, 0.0, f32::INFINITY, &mut tiles, &mut s);
    let mut tile_occ = vec![false; rays.len()];
    accel.occluded_image_into(&rays, 192, 0.0, f32::INFINITY, &mut tile_occ, &mut s);
    // The frustum traversal ran: a node test serves a whole packet.
    let tile_nodes = s.nodes_visited;
    let mut single = TraversalStats::default();
    for r in &rays {
        accel.intersect(r, 0.0, f32::INFINITY, &mut single);
        accel.occluded(r, 0.0, f32::INFINITY, &mut single);
    }
    assert!(tile_nodes * 4 < single.nodes_visited, "{tile_nodes} packet node tests vs {} single", single.nodes_visited);
    for (i, r) in rays.iter().enumerate() {
        let want = accel.intersect(r, 0.0, f32::INFINITY, &mut single);
        assert_eq!(want.map(|h| (h.t, h.b1, h.b2)), tiles[i].map(|h| (h.t, h.b1, h.b2)), "{r:?}");
        assert_eq!(tile_occ[i], want.is_some());
    }
    let mut packets = vec![None; rays.len()];
    accel.intersect_packets_into(&rays, 0.0, f32::INFINITY, &mut packets, &mut s);
    let mut occ = vec![false; rays.len()];
    accel.occluded_packets_into(&rays, 0.0, f32::INFINITY, &mut occ, &mut s);
    let mut hits = 0;
    for ((r, p), o) in rays.iter().zip(&packets).zip(&occ) {
        let single = accel.intersect(r, 0.0, f32::INFINITY, &mut s);
        match (single, p) {
            (None, None) => {}
            (Some(a), Some(b)) => {
                assert_eq!(a.t, b.t, "{r:?}");
                assert!(a.prim == b.prim || a.t == b.t);
                assert_eq!((a.b1, a.b2), (b.b1, b.b2), "{r:?}");
                hits += 1;
            }
            _ => panic!("{r:?}: single {single:?} vs packet {p:?}"),
        }
        assert_eq!(*o, single.is_some());
        // A shadow interval that ends before the hit.
        if let Some(a) = single {
            let mut o2 = [false; 4];
            let quad = [*r; 4];
            accel.occluded_packets_into(&quad, 0.0, a.t * 0.99, &mut o2, &mut s);
            assert_eq!(o2, [accel.occluded(r, 0.0, a.t * 0.99, &mut s); 4]);
        }
    }
    // About a third of the image is the sphere (684,118 of 2,073,600 at full size).
    assert!((6000..8000).contains(&hits), "{hits} hits");
}

/// A small deterministic generator (SplitMix64) for the million-ray test.
struct Mix(u64);

impl Mix {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
    }
}

#[test]
fn a_million_rays_from_inside_a_closed_mesh_all_hit() {
    let m = lambert_bench::displaced_icosphere(lambert_bench::SPHERE_20K_SUBDIVISIONS);
    let accel = TriangleAccel::build(AccelKind::Bvh, &m.positions, &m.indices);
    let mut rng = Mix(12345);
    let mut s = TraversalStats::default();
    let mut missed = Vec::new();
    for _ in 0..1_000_000 {
        // Origins in the ball of radius 0.85 (the surface lies at radius 0.9 .. 1.1).
        let o = loop {
            let p = Vec3::new(rng.next(), rng.next(), rng.next());
            if p.length() < 1.0 {
                break p * 0.85;
            }
        };
        let d = loop {
            let d = Vec3::new(rng.next(), rng.next(), rng.next());
            if d.length() > 1e-3 && d.length() < 1.0 {
                break d.normalize();
            }
        };
        let r = Ray::new(o, d);
        if accel.intersect(&r, 0.0, f32::INFINITY, &mut s).is_none() || !accel.occluded(&r, 0.0, f32::INFINITY, &mut s)
        {
            missed.push(r);
        }
    }
    assert!(missed.is_empty(), "{} rays escaped, e.g. {:?}", missed.len(), &missed[..missed.len().min(3)]);
    assert!(s.prims_tested > 1_000_000 && s.nodes_visited > 1_000_000);
}

#[test]
fn rays_through_vertices_and_edges_are_never_missed() {
    let m = lambert_bench::displaced_icosphere(4);
    let accels = all_kinds(&m.positions, &m.indices);
    let mut targets: Vec<Vec3> = m.positions.clone();
    for t in &m.indices {
        for k in 0..3 {
            let (a, b) = (m.positions[t[k] as usize], m.positions[t[(k + 1) % 3] as usize]);
            targets.push((a + b) * 0.5);
        }
    }
    let mut s = TraversalStats::default();
    for origin in [Vec3::ZERO, Vec3::new(0.1, -0.2, 0.05)] {
        for &p in &targets {
            let r = Ray::new(origin, (p - origin).normalize());
            for a in &accels {
                assert!(a.intersect(&r, 0.0, f32::INFINITY, &mut s).is_some(), "{}: ray to {p} missed", a.kind());
            }
        }
        // The same rays as frustum packets (one origin; sorted by octant so that packets
        // share direction signs and take the frustum traversal).
        let mut rays: Vec<Ray> = targets.iter().map(|&p| Ray::new(origin, (p - origin).normalize())).collect();
        rays.sort_by_key(|r| (r.dir.x < 0.0, r.dir.y < 0.0, r.dir.z < 0.0));
        let bvh = &accels[2];
        assert_eq!(bvh.kind(), AccelKind::Bvh);
        let mut hits = vec![None; rays.len()];
        bvh.intersect_packets_into(&rays, 0.0, f32::INFINITY, &mut hits, &mut s);
        let mut occ = vec![false; rays.len()];
        bvh.occluded_packets_into(&rays, 0.0, f32::INFINITY, &mut occ, &mut s);
        for ((r, h), o) in rays.iter().zip(&hits).zip(&occ) {
            assert!(h.is_some() && *o, "packet ray {r:?} missed");
        }
    }
}

#[test]
fn frustum_packets_from_inside_a_closed_mesh_all_hit() {
    // 64 origins inside the sphere, 16,384 directions each (a million rays), traced as
    // packets of one origin; directions sorted by octant so most packets are frusta.
    let m = lambert_bench::displaced_icosphere(lambert_bench::SPHERE_20K_SUBDIVISIONS);
    let accel = TriangleAccel::build(AccelKind::Bvh, &m.positions, &m.indices);
    let mut rng = Mix(777);
    let mut s = TraversalStats::default();
    let mut packet_occ = TraversalStats::default();
    let mut single = TraversalStats::default();
    for _ in 0..64 {
        let o = loop {
            let p = Vec3::new(rng.next(), rng.next(), rng.next());
            if p.length() < 1.0 {
                break p * 0.85;
            }
        };
        let mut rays: Vec<Ray> = (0..16_384)
            .map(|_| loop {
                let d = Vec3::new(rng.next(), rng.next(), rng.next());
                if d.length() > 1e-3 && d.length() < 1.0 {
                    break Ray::new(o, d.normalize());
                }
            })
            .collect();
        // Coherent packets: by octant, then by cell of a 16×16 grid over two of the
        // direction's components.
        let key = |r: &Ray| {
            let cell = |c: f32| (c.abs() * 16.0) as i32;
            (r.dir.x < 0.0, r.dir.y < 0.0, r.dir.z < 0.0, cell(r.dir.x), cell(r.dir.y))
        };
        rays.sort_by_key(key);
        let mut hits = vec![None; rays.len()];
        accel.intersect_packets_into(&rays, 0.0, f32::INFINITY, &mut hits, &mut s);
        let mut occ = vec![false; rays.len()];
        accel.occluded_packets_into(&rays, 0.0, f32::INFINITY, &mut occ, &mut packet_occ);
        let escaped: Vec<&Ray> =
            rays.iter().zip(&hits).zip(&occ).filter(|((_, h), o)| h.is_none() || !**o).map(|((r, _), _)| r).collect();
        assert!(
            escaped.is_empty(),
            "{} packet rays escaped, e.g. {:?}",
            escaped.len(),
            &escaped[..escaped.len().min(3)]
        );
        for r in rays.iter().step_by(64) {
            accel.intersect(r, 0.0, f32::INFINITY, &mut single);
        }
    }
    // The rays went through the frustum traversal: fewer node tests than ray by ray
    // (estimated from every 64th ray).
    assert!(s.nodes_visited < single.nodes_visited * 64 / 2, "{} vs {}", s.nodes_visited, single.nodes_visited * 64);
}

/// Meshes used once (identity, translated, rotated and scaled, mirrored), a mesh instanced
/// three times, analytic shapes and an infinite plane.
fn flattening_scene() -> Scene {
    let mut s = Scene::default();
    let m = s.add_material(Material::default());
    let once = |s: &mut Scene, name: &str, mesh: lambert::Mesh, t: Transform| {
        let id = s.add_mesh(mesh);
        s.add_object(name, Geometry::Mesh(id), t, m);
    };
    let floor = Shape::Quad {
        corner: Vec3::new(-5.0, -2.0, 5.0),
        edge_u: Vec3::new(10.0, 0.0, 0.0),
        edge_v: Vec3::new(0.0, 0.0, -10.0),
    };
    once(&mut s, "floor", floor.tessellate(), Transform::IDENTITY);
    once(&mut s, "ball", lambert_bench::displaced_icosphere(2), Transform::translate(Vec3::new(-1.5, 0.2, 0.3)));
    let cube = Shape::Cuboid { min: Vec3::splat(-0.5), max: Vec3::splat(0.5) }.tessellate();
    let t = Transform::translate(Vec3::new(1.2, -0.4, -1.0))
        * Transform::rotate_axis(Vec3::new(0.3, 1.0, 0.2), 0.7).unwrap()
        * Transform::scale(Vec3::new(1.3, 0.6, 0.9)).unwrap();
    once(&mut s, "box", cube, t);
    let t = Transform::translate(Vec3::new(0.0, 1.5, -2.0)) * Transform::scale(Vec3::new(-0.8, 0.8, 0.8)).unwrap();
    once(&mut s, "mirrored", lambert_bench::displaced_icosphere(1), t);
    let shared = s.add_mesh(Shape::Sphere { center: Vec3::ZERO, radius: 0.35 }.tessellate());
    for i in 0..3 {
        let t = Transform::translate(Vec3::new(i as f32 - 1.0, -1.2, 1.5))
            * Transform::rotate_axis(Vec3::X, 0.4 * i as f32).unwrap();
        s.add_object(format!("instance {i}"), Geometry::Mesh(shared), t, m);
    }
    let shapes = [
        Shape::Sphere { center: Vec3::new(2.5, 1.0, 1.0), radius: 0.6 },
        Shape::Cuboid { min: Vec3::new(-3.0, 0.5, -1.0), max: Vec3::new(-2.2, 1.4, 0.2) },
        Shape::Disk { center: Vec3::new(0.5, 0.0, 2.5), normal: Vec3::new(0.2, 1.0, 0.4), radius: 0.7 },
        Shape::Plane { point: Vec3::new(0.0, 0.0, -4.5), normal: Vec3::new(0.1, 0.0, 1.0), size: 10.0 },
    ];
    for (i, shape) in shapes.into_iter().enumerate() {
        let t = Transform::rotate_axis(Vec3::Y, 0.2 * i as f32).unwrap();
        s.add_object(format!("shape {i}"), Geometry::Shape(shape), t, m);
    }
    s
}

/// The hit keys the flat structure must reproduce.
fn same_scene_hit(a: &Option<lambert::raycast::Hit>, b: &Option<lambert::raycast::Hit>, what: &str) {
    match (a, b) {
        (None, None) => {}
        (Some(a), Some(b)) => {
            assert_eq!((a.object, a.primitive), (b.object, b.primitive), "{what}");
            assert!((a.t - b.t).abs() <= 1e-5 * a.t.abs(), "{what}: t {} vs {}", a.t, b.t);
            assert!((a.point - b.point).abs().max_element() <= 1e-5 * a.point.abs().max_element().max(1.0), "{what}");
        }
        _ => panic!("{what}: {a:?} vs {b:?}"),
    }
}

#[test]
fn flattened_scenes_trace_like_object_by_object() {
    let scene = Arc::new(flattening_scene());
    let mut rng = Mix(4242);
    let mut v = |r: f32| Vec3::new(rng.next(), rng.next(), rng.next()) * r;
    let rays: Vec<Ray> = (0..4000)
        .filter_map(|_| {
            let (o, d) = (v(4.5), v(1.0));
            (d.length() > 1e-3).then(|| Ray::new(o, d.normalize()))
        })
        .collect();
    for kind in AccelKind::ALL {
        let flat = TraceScene::build(scene.clone(), kind, BoundingVolumeKind::None);
        let reference = TraceScene::build_with(scene.clone(), kind, BoundingVolumeKind::None, false);
        assert_eq!((flat.flattened_objects(), reference.flattened_objects()), (4, 0), "{kind}");
        let (mut s, mut hits) = (TraceStats::default(), 0);
        for r in &rays {
            let want = reference.intersect(r, 0.0, f32::INFINITY, &mut s);
            let got = flat.intersect(r, 0.0, f32::INFINITY, &mut s);
            same_scene_hit(&want, &got, &format!("{kind} {r:?}"));
            assert_eq!(
                reference.occluded(r, 0.0, f32::INFINITY, &mut s),
                flat.occluded(r, 0.0, f32::INFINITY, &mut s),
                "{kind} {r:?}"
            );
            if let Some(h) = want {
                hits += 1;
                // A shadow interval that ends short of the hit.
                let short = h.t * 0.999;
                assert_eq!(reference.occluded(r, 0.0, short, &mut s), flat.occluded(r, 0.0, short, &mut s), "{r:?}");
                // Spans that start past the nearest hit.
                let beyond = h.t * 1.001;
                let want = reference.intersect(r, beyond, f32::INFINITY, &mut s);
                same_scene_hit(&want, &flat.intersect(r, beyond, f32::INFINITY, &mut s), &format!("{kind} {r:?}"));
            }
        }
        assert!(hits > rays.len() / 2, "{kind}: {hits} hits");
    }
    // Frustum packets (one origin, one octant of directions) against the single rays.
    let flat = TraceScene::build(scene.clone(), AccelKind::Bvh, BoundingVolumeKind::None);
    let reference = TraceScene::build_with(scene, AccelKind::Bvh, BoundingVolumeKind::None, false);
    let mut s = TraceStats::default();
    for p in 0..200 {
        let o = v(4.0);
        let signs = Vec3::new(
            if p & 1 == 0 { 1.0 } else { -1.0 },
            if p & 2 == 0 { 1.0 } else { -1.0 },
            if p & 4 == 0 { 1.0 } else { -1.0 },
        );
        let rays: Vec<Ray> =
            (0..PACKET_SIZE).map(|_| Ray::new(o, (v(1.0).abs() + Vec3::splat(0.01)).normalize() * signs)).collect();
        let order: Vec<usize> = (0..PACKET_SIZE).collect();
        let mut spans = Spans::uniform(0.0, f32::INFINITY);
        spans.tmax[3] = 2.0;
        spans.tmin[5] = 1.0;
        let mut out = vec![None; PACKET_SIZE];
        assert!(flat.intersect_packet(&rays, &order, &spans, &mut out, &mut s), "packet {p}");
        for (k, r) in rays.iter().enumerate() {
            let want = reference.intersect(r, spans.tmin[k], spans.tmax[k], &mut s);
            same_scene_hit(&want, &out[k], &format!("packet {p} ray {k}"));
        }
    }
}

#[test]
fn a_flattened_transformed_closed_mesh_is_watertight() {
    let m = lambert_bench::displaced_icosphere(4);
    let mut scene = Scene::default();
    let mat = scene.add_material(Material::default());
    let id = scene.add_mesh(m);
    let t = Transform::translate(Vec3::new(0.3, -0.7, 2.0))
        * Transform::rotate_axis(Vec3::new(1.0, 2.0, 0.5), 1.1).unwrap()
        * Transform::scale(Vec3::new(1.5, 1.0, 0.7)).unwrap();
    scene.add_object("sphere", Geometry::Mesh(id), t, mat);
    let ts = TraceScene::build(Arc::new(scene), AccelKind::Bvh, BoundingVolumeKind::None);
    assert_eq!(ts.flattened_objects(), 1);
    let mut rng = Mix(99);
    let mut s = TraceStats::default();
    let mut missed = Vec::new();
    for _ in 0..200_000 {
        let local = loop {
            let p = Vec3::new(rng.next(), rng.next(), rng.next());
            if p.length() < 1.0 {
                break p * 0.85;
            }
        };
        let d = loop {
            let d = Vec3::new(rng.next(), rng.next(), rng.next());
            if d.length() > 1e-3 && d.length() < 1.0 {
                break d.normalize();
            }
        };
        let r = Ray::new(t.point(local), d);
        if ts.intersect(&r, 0.0, f32::INFINITY, &mut s).is_none() || !ts.occluded(&r, 0.0, f32::INFINITY, &mut s) {
            missed.push(r);
        }
    }
    assert!(missed.is_empty(), "{} rays escaped, e.g. {:?}", missed.len(), &missed[..missed.len().min(3)]);
}
