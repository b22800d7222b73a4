//! BSP trees (3D and 2D) and the painter's overlap detector: splits preserve area (length),
//! the back-to-front order agrees with ray casts from many random viewpoints, splits grow
//! near-linearly with least-crossing, the SVG is well-formed, and the detector finds cyclic
//! overlap and interpenetration and nothing in a scene of separated convex objects; the
//! tree's growth on mutually crossing triangles stops at `bsp_max_growth`.

mod common;

use lambert::visibility::{
    detect_overlaps, detect_overlaps_for, polygon_area, random_segments, Bsp2dTree, BspSettings, BspTree, Fragment,
    PartitionChoice, Segment, Viewer,
};
use lambert::Rng;
use lambert::{Vec2, Vec3};
use proptest::prelude::*;
use std::path::Path;

fn settings(choice: PartitionChoice, seed: u64) -> BspSettings {
    BspSettings { choice, seed, ..BspSettings::default() }
}

fn soup(rng: &mut Rng, n: usize, spread: f32) -> Vec<[Vec3; 3]> {
    let mut r = || (rng.next_f32() - 0.5) * 2.0;
    (0..n)
        .map(|_| {
            let c = Vec3::new(r(), r(), r()) * spread;
            [c + Vec3::new(r(), r(), r()), c + Vec3::new(r(), r(), r()), c + Vec3::new(r(), r(), r())]
        })
        .collect()
}

fn mesh_triangles(m: &lambert::Mesh) -> Vec<[Vec3; 3]> {
    m.indices.iter().map(|i| i.map(|k| m.positions[k as usize])).collect()
}

/// Ray (origin o, direction d) against a convex polygon (as a fan): the hit distance t when
/// the hit is at least `margin` (barycentric) inside a fan triangle.
fn hit(o: Vec3, d: Vec3, poly: &[Vec3], margin: f32) -> Option<f32> {
    for k in 1..poly.len() - 1 {
        let (a, b, c) = (poly[0], poly[k], poly[k + 1]);
        let (e1, e2) = (b - a, c - a);
        let p = d.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-12 {
            continue;
        }
        let s = o - a;
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = d.dot(q) / det;
        let t = e2.dot(q) / det;
        // Interior of the fan triangle, away from the polygon's boundary edges; the fan's own
        // diagonals are inside the polygon, so only the outer edges need the margin.
        let w = 1.0 - u - v;
        let outer_ok = v > margin && (k > 1 || w > margin) && (k + 2 < poly.len() || u > margin);
        let inside = u >= 0.0 && v >= 0.0 && w >= 0.0;
        if inside && outer_ok && t > 1e-4 {
            return Some(t);
        }
    }
    None
}

/// Casts `rays` rays from `eye` and checks that, along every ray, a fragment that is hit
/// nearer is drawn later than every fragment hit farther. Returns the number of ray–pair
/// comparisons made.
fn check_order_by_ray_casts(tree: &BspTree, eye: Vec3, rng: &mut Rng, rays: usize, spread: f32) -> usize {
    let order = tree.back_to_front(eye);
    assert_eq!(order.len(), tree.fragments().len());
    let mut compared = 0;
    for _ in 0..rays {
        let target = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() - 0.5) * 2.0 * spread;
        let d = (target - eye).normalize();
        let hits: Vec<(usize, f32)> =
            order.iter().enumerate().filter_map(|(k, f)| hit(eye, d, &f.positions, 1e-3).map(|t| (k, t))).collect();
        for &(ka, ta) in &hits {
            for &(kb, tb) in &hits {
                // a nearer than b by a clear margin: a must be drawn after b.
                if ta < tb - 1e-3 * tb.max(1.0) {
                    compared += 1;
                    assert!(
                        ka > kb,
                        "eye {eye}: fragment of triangle {} (t = {ta}) is nearer but drawn at {ka}, \
                         before triangle {} (t = {tb}) at {kb}",
                        order[ka].source,
                        order[kb].source
                    );
                }
            }
        }
    }
    compared
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn splits_preserve_total_area(seed in any::<u64>(), n in 2usize..60, first in any::<bool>()) {
        let mut rng = Rng::new(&[seed]);
        let tris = soup(&mut rng, n, 3.0);
        let choice = if first { PartitionChoice::FirstPolygon } else { PartitionChoice::LeastCrossing };
        let tree = BspTree::build(&tris, &settings(choice, seed));
        let input: f64 = tris.iter().map(|t| polygon_area(t) as f64).sum();
        let output: f64 = tree.fragments().iter().map(|f| f.area() as f64).sum();
        prop_assert!((input - output).abs() <= 1e-4 * input, "area {input} became {output}");
        // Per source triangle too, and the barycentrics reproduce the positions.
        let mut per = vec![0.0f64; n];
        for f in tree.fragments() {
            per[f.source as usize] += f.area() as f64;
            let t = tris[f.source as usize];
            for (p, b) in f.positions.iter().zip(&f.bary) {
                let q = t[0] * b.x + t[1] * b.y + t[2] * b.z;
                prop_assert!((*p - q).length() < 1e-4, "{p} vs {q}");
            }
        }
        for (i, t) in tris.iter().enumerate() {
            let a = polygon_area(t) as f64;
            prop_assert!((per[i] - a).abs() <= 1e-4 * a.max(1e-3), "triangle {i}: {a} became {}", per[i]);
        }
        let s = tree.stats();
        prop_assert_eq!(s.fragments, n - s.skipped + s.splits);
    }

    #[test]
    fn back_to_front_matches_ray_casts_from_random_viewpoints(seed in any::<u64>(), n in 2usize..40) {
        let mut rng = Rng::new(&[seed, 1]);
        let tris = soup(&mut rng, n, 2.0);
        for choice in [PartitionChoice::LeastCrossing, PartitionChoice::FirstPolygon] {
            let tree = BspTree::build(&tris, &settings(choice, seed));
            for _ in 0..8 {
                // Viewpoints inside and outside the soup.
                let eye = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() - 0.5) * 12.0;
                check_order_by_ray_casts(&tree, eye, &mut rng, 60, 2.0);
            }
        }
    }
}

#[test]
fn back_to_front_on_a_closed_mesh_from_many_viewpoints() {
    // The displaced icosphere is closed and non-convex: every ray crosses it at least twice.
    let tris = mesh_triangles(&lambert_bench::displaced_icosphere(3));
    let tree = BspTree::build(&tris, &BspSettings::default());
    let mut rng = Rng::new(&[77]);
    let mut compared = 0;
    for _ in 0..24 {
        let dir = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() - 0.5).normalize();
        let eye = dir * (1.5 + 3.0 * rng.next_f32());
        compared += check_order_by_ray_casts(&tree, eye, &mut rng, 40, 0.8);
    }
    assert!(compared > 500, "only {compared} comparisons: the test checks nothing");
}

#[test]
fn the_painter_with_the_bsp_order_reproduces_the_nearest_hit() {
    // One tree, many viewpoints (a camera path): the last fragment painted under each ray is
    // the nearest hit, as a z-buffer would show.
    let tris = mesh_triangles(&lambert_bench::displaced_icosphere(2));
    let tree = BspTree::build(&tris, &BspSettings::default());
    for k in 0..16 {
        let a = k as f32 * 0.4;
        let eye = Vec3::new(3.0 * a.cos(), 0.5 * a.sin(), 3.0 * a.sin());
        let order: Vec<&Fragment> = tree.back_to_front(eye);
        let mut rng = Rng::new(&[k]);
        for _ in 0..50 {
            let target = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() - 0.5);
            let d = (target - eye).normalize();
            let painted = order.iter().rev().find_map(|f| hit(eye, d, &f.positions, 0.0).map(|t| (f.source, t)));
            let nearest = tris
                .iter()
                .enumerate()
                .filter_map(|(i, t)| hit(eye, d, t, 0.0).map(|t| (i as u32, t)))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let (Some(p), Some(q)) = (painted, nearest) {
                assert!(
                    (p.1 - q.1).abs() < 1e-4,
                    "eye {eye}: painted triangle {} at {}, nearest {} at {}",
                    p.0,
                    p.1,
                    q.0,
                    q.1
                );
            } else {
                assert_eq!(painted.is_some(), nearest.is_some());
            }
        }
    }
}

#[test]
fn splits_grow_near_linearly_with_least_crossing() {
    let mut report = String::from(
        "mesh                 triangles  nodes   depth  splits  splits/triangle  (first-polygon splits)\n",
    );
    let mut row = |name: &str, tris: &[[Vec3; 3]]| {
        let lc = BspTree::build(tris, &BspSettings::default()).stats();
        let fp = BspTree::build(tris, &settings(PartitionChoice::FirstPolygon, 0)).stats();
        let ratio = lc.splits as f64 / tris.len() as f64;
        report += &format!(
            "{name:<20} {:>9} {:>6} {:>7} {:>7} {:>16.3}  ({})\n",
            tris.len(),
            lc.nodes,
            lc.depth,
            lc.splits,
            ratio,
            fp.splits
        );
        (ratio, lc.splits, fp.splits)
    };
    let mut ratios = Vec::new();
    for level in 2..=5 {
        let (ratio, lc, fp) =
            row(&format!("icosphere level {level}"), &mesh_triangles(&lambert_bench::displaced_icosphere(level)));
        assert!(lc < fp, "least-crossing ({lc}) should split less than first-polygon ({fp})");
        ratios.push(ratio);
    }
    let bunny =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/assets/meshes/stanford-bunny/bun_zipper_res4.ply");
    if bunny.exists() {
        let scene = lambert::load_model(&bunny).unwrap();
        let (ratio, _, _) = row("bunny res4", &mesh_triangles(&scene.meshes[0]));
        assert!(ratio < 3.0, "bunny: {ratio} splits per triangle");
    }
    println!("{report}");
    // Near-linear: splits per triangle stay bounded as the mesh grows 64-fold.
    for r in &ratios {
        assert!(*r < 1.5, "splits per triangle {r} (all: {ratios:?})\n{report}");
    }
    assert!(ratios[3] < 2.0 * ratios[1].max(0.25), "{ratios:?}\n{report}");
}

// --- 2D ---------------------------------------------------------------------------------

/// The distance along the 2D ray o + t d to segment (a, b), if it hits at least `margin`
/// (as a fraction of the segment) from its ends.
fn hit2(o: Vec2, d: Vec2, a: Vec2, b: Vec2, margin: f32) -> Option<f32> {
    let e = b - a;
    let den = d.perp_dot(e);
    if den.abs() < 1e-12 {
        return None;
    }
    let w = a - o;
    let t = w.perp_dot(e) / den;
    let s = w.perp_dot(d) / den;
    (t > 1e-4 && s > margin && s < 1.0 - margin).then_some(t)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn segment_splits_preserve_length_and_order_matches_ray_casts(seed in any::<u64>(), n in 2usize..80) {
        let segs = random_segments(n, seed);
        for choice in [PartitionChoice::LeastCrossing, PartitionChoice::FirstPolygon] {
            let tree = Bsp2dTree::build(&segs, &settings(choice, seed));
            let input: f64 = segs.iter().map(|s| (s.b - s.a).length() as f64).sum();
            let output: f64 = tree.fragments().iter().map(|f| f.length() as f64).sum();
            prop_assert!((input - output).abs() <= 1e-4 * input, "length {input} became {output}");
            prop_assert_eq!(tree.stats().fragments, n + tree.stats().splits);
            let mut rng = Rng::new(&[seed, 2]);
            for _ in 0..10 {
                let eye = Vec2::new(rng.next_f32(), rng.next_f32()) * 140.0 - Vec2::splat(20.0);
                let order = tree.back_to_front(eye);
                prop_assert_eq!(order.len(), tree.fragments().len());
                for _ in 0..40 {
                    let d = Vec2::from_angle(rng.next_f32() * std::f32::consts::TAU);
                    let hits: Vec<(usize, f32)> = order
                        .iter()
                        .enumerate()
                        .filter_map(|(k, f)| hit2(eye, d, f.a, f.b, 1e-3).map(|t| (k, t)))
                        .collect();
                    for &(ka, ta) in &hits {
                        for &(kb, tb) in &hits {
                            if ta < tb - 1e-3 * tb.max(1.0) {
                                prop_assert!(ka > kb, "eye {}: nearer segment drawn first", eye);
                            }
                        }
                    }
                }
            }
        }
    }
}

/// Checks that every tag of a (self-generated, attribute-quoted) SVG is closed in order and
/// returns the count of each element name.
fn check_svg(svg: &str) -> std::collections::BTreeMap<String, usize> {
    let mut counts = std::collections::BTreeMap::new();
    let mut open: Vec<String> = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        let end = rest[start..].find('>').expect("unterminated tag") + start;
        let tag = &rest[start + 1..end];
        assert_eq!(tag.matches('"').count() % 2, 0, "unbalanced quotes in <{tag}>");
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(open.pop().as_deref(), Some(name.trim()), "mismatched </{name}>");
        } else {
            let name = tag.split_whitespace().next().unwrap_or("").trim_end_matches('/').to_string();
            *counts.entry(name.clone()).or_insert(0) += 1;
            if !tag.ends_with('/') {
                open.push(name);
            }
        }
        rest = &rest[end + 1..];
    }
    assert!(open.is_empty(), "unclosed: {open:?}");
    counts
}

#[test]
fn svg_is_well_formed_and_draws_every_fragment_node_and_link() {
    let segs = random_segments(30, 5);
    let tree = Bsp2dTree::build(&segs, &BspSettings::default());
    let svg = tree.to_svg(Some(Vec2::new(50.0, -10.0)));
    assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
    assert!(svg.trim_end().ends_with("</svg>"));
    let counts = check_svg(&svg);
    let s = tree.stats();
    assert_eq!(counts["svg"], 1);
    // The eye plus one circle per node.
    assert_eq!(counts["circle"], s.nodes + 1);
    // Lines: two per fragment (segment + tick), one link per non-root node, and at most one
    // partition line per node (each node's line meets its cell).
    let lines = counts["line"];
    let fixed = 2 * s.fragments + (s.nodes - 1);
    assert!(lines > fixed && lines <= fixed + s.nodes, "{lines} lines, {s:?}");
    // One rank label per fragment, one label per node (≤ 64 nodes) and the caption.
    if s.nodes <= 64 {
        assert_eq!(counts["text"], s.fragments + s.nodes + 1);
    }
    // Without an eye: no labels of the order.
    let plain = check_svg(&tree.to_svg(None));
    assert_eq!(plain["circle"], s.nodes);
}

#[test]
fn a_square_seen_from_inside_needs_no_split() {
    // Counter-clockwise square: every front faces inward; no segment crosses another's line.
    let p = [Vec2::new(0.0, 0.0), Vec2::new(10.0, 0.0), Vec2::new(10.0, 10.0), Vec2::new(0.0, 10.0)];
    let segs: Vec<Segment> = (0..4).map(|i| Segment { a: p[i], b: p[(i + 1) % 4] }).collect();
    let tree = Bsp2dTree::build(&segs, &BspSettings::default());
    assert_eq!(tree.stats().splits, 0);
    assert_eq!(tree.stats().nodes, 4);
    assert_eq!(tree.back_to_front(Vec2::new(5.0, 5.0)).len(), 4);
}

// --- painter ----------------------------------------------------------------------------

/// Perspective projection of eye-space triangles onto a 1000-px-wide screen.
fn project(tris: &[[Vec3; 3]]) -> Vec<[Vec2; 3]> {
    tris.iter().map(|t| t.map(|p| Vec2::new(500.0 + 800.0 * p.x / -p.z, 500.0 - 800.0 * p.y / -p.z))).collect()
}

/// Orthographic projection onto the same screen.
fn project_ortho(tris: &[[Vec3; 3]]) -> Vec<[Vec2; 3]> {
    tris.iter().map(|t| t.map(|p| Vec2::new(500.0 + 100.0 * p.x, 500.0 - 100.0 * p.y))).collect()
}

/// The classic cyclic arrangement: three sticks along the sides of an equilateral triangle,
/// extended past its corners, each sloping in depth so that at every corner the next stick is
/// nearer.
fn three_sticks() -> Vec<[Vec3; 3]> {
    let corner = |k: usize| {
        let a = std::f32::consts::FRAC_PI_2 + k as f32 * std::f32::consts::TAU / 3.0;
        Vec2::new(a.cos(), a.sin())
    };
    (0..3)
        .map(|k| {
            let (a, b) = (corner(k), corner((k + 1) % 3));
            let u = (b - a).normalize();
            let v = u.perp();
            let len = (b - a).length();
            let depth = |p: Vec2| {
                // 0 at the side's midpoint; deeper towards b.
                let s = (p - 0.5 * (a + b)).dot(u) / (0.5 * len);
                -(6.0 + 0.5 * s)
            };
            let e = 0.35 * len;
            let (p0, p1, p2) = (a - u * e - v * 0.12, a - u * e + v * 0.12, b + u * e);
            [p0, p1, p2].map(|p| Vec3::new(p.x, p.y, depth(p)))
        })
        .collect()
}

#[test]
fn three_cyclically_overlapping_triangles_are_a_cycle() {
    let tris = three_sticks();
    let report = detect_overlaps(&tris, &project(&tris));
    assert!(report.interpenetrating_pairs.is_empty(), "{report:?}");
    assert_eq!(report.cycles.len(), 1, "{report:?}");
    let mut c = report.cycles[0].clone();
    c.sort_unstable();
    assert_eq!(c, vec![0, 1, 2]);
    assert!(!report.is_orderable());
    assert!(report.to_string().contains("1 cyclic overlap group"));
}

#[test]
fn two_interpenetrating_triangles_are_reported() {
    let tris = vec![
        [Vec3::new(-1.0, -1.0, -5.0), Vec3::new(1.0, -1.0, -5.0), Vec3::new(0.0, 1.0, -5.0)],
        // Tilted through the first: its top is in front of z = −5, its bottom behind.
        [Vec3::new(-1.0, -0.5, -6.0), Vec3::new(1.0, -0.5, -6.0), Vec3::new(0.0, 0.8, -4.0)],
    ];
    let report = detect_overlaps(&tris, &project(&tris));
    assert_eq!(report.interpenetrating_pairs, vec![(0, 1)], "{report:?}");
    assert!(report.cycles.is_empty());
    // Moved apart (the second entirely behind), the pair is ordered and nothing is reported.
    let apart: Vec<[Vec3; 3]> = vec![tris[0], tris[1].map(|p| p - Vec3::Z * 3.0)];
    let report = detect_overlaps(&apart, &project(&apart));
    assert!(
        report.interpenetrating_pairs.is_empty() && report.cycles.is_empty() && report.undecidable_pairs.is_empty()
    );
    assert!(report.pairs_tested >= 1);
}

/// A closed cube (12 triangles, outward counter-clockwise) of half-size h at c.
fn cube(c: Vec3, h: f32) -> Vec<[Vec3; 3]> {
    let v = |i: usize| {
        c + h * Vec3::new(
            if i & 1 == 0 { -1.0 } else { 1.0 },
            if i & 2 == 0 { -1.0 } else { 1.0 },
            if i & 4 == 0 { -1.0 } else { 1.0 },
        )
    };
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    quads.iter().flat_map(|q| [[v(q[0]), v(q[1]), v(q[2])], [v(q[0]), v(q[2]), v(q[3])]]).collect()
}

#[test]
fn separated_convex_objects_report_nothing() {
    let mut tris = Vec::new();
    for (k, c) in
        [Vec3::new(-1.5, 0.2, -6.0), Vec3::new(0.3, -0.1, -9.0), Vec3::new(1.2, 0.4, -5.0), Vec3::new(0.0, 0.0, -14.0)]
            .iter()
            .enumerate()
    {
        // Slightly rotated cubes, so no face is seen exactly edge-on.
        let (s, co) = (0.3 + 0.2 * k as f32).sin_cos();
        let rot = |p: Vec3| {
            let q = p - *c;
            *c + Vec3::new(co * q.x + s * q.z, q.y, -s * q.x + co * q.z)
        };
        tris.extend(cube(*c, 0.6).into_iter().map(|t| t.map(rot)));
    }
    let report = detect_overlaps(&tris, &project(&tris));
    assert!(report.pairs_tested > 20, "{report:?}");
    assert!(report.undecidable_pairs.is_empty(), "{report:?}");
    assert!(report.interpenetrating_pairs.is_empty(), "{report:?}");
    assert!(report.cycles.is_empty(), "{report:?}");
    assert!(report.is_orderable());
}

#[test]
fn orthographic_views_find_the_same_problems() {
    let tris = three_sticks();
    let r = detect_overlaps_for(&tris, &project_ortho(&tris), Viewer::Orthographic);
    assert_eq!(r.cycles.len(), 1, "{r:?}");
    let x = vec![
        [Vec3::new(-1.0, -1.0, -5.0), Vec3::new(1.0, -1.0, -5.0), Vec3::new(0.0, 1.0, -5.0)],
        [Vec3::new(-1.0, -0.5, -6.0), Vec3::new(1.0, -0.5, -6.0), Vec3::new(0.0, 0.8, -4.0)],
    ];
    let r = detect_overlaps_for(&x, &project_ortho(&x), Viewer::Orthographic);
    assert_eq!(r.interpenetrating_pairs, vec![(0, 1)], "{r:?}");
    // A cube in front of a bigger one (rotated about y, apart in depth): ordered by depth, nothing to report; the near cube's
    // back faces and the far cube's front faces are ordered by the plane tests.
    let mut cubes = cube(Vec3::new(0.2, 0.1, -3.0), 0.5);
    cubes.extend(cube(Vec3::new(0.0, 0.0, -5.2), 1.0));
    let rot = |p: Vec3| Vec3::new(0.8 * p.x + 0.6 * (p.z + 5.0), p.y, -0.6 * p.x + 0.8 * (p.z + 5.0) - 5.0);
    let cubes: Vec<[Vec3; 3]> = cubes.into_iter().map(|t| t.map(rot)).collect();
    let r = detect_overlaps_for(&cubes, &project_ortho(&cubes), Viewer::Orthographic);
    assert!(r.pairs_tested > 20 && r.is_orderable() && r.undecidable_pairs.is_empty(), "{r:?}");
}

#[test]
fn big_overlapping_triangles_are_each_paired_once_with_a_coarser_grid() {
    // 1,500 screen-filling triangles stacked in depth (tilted a little, differently): every
    // pair overlaps on screen, is tested once and is ordered by depth.
    let n = 1500;
    let tris: Vec<[Vec3; 3]> = (0..n)
        .map(|k| {
            let z = -2.0 - 0.01 * k as f32;
            let tilt = 0.001 * (k % 7) as f32;
            [Vec3::new(-1.0, -1.0, z), Vec3::new(1.0, -1.0, z - tilt), Vec3::new(0.0, 1.0, z)]
        })
        .collect();
    let t0 = std::time::Instant::now();
    let r = detect_overlaps(&tris, &project(&tris));
    assert_eq!(r.pairs_tested, n * (n - 1) / 2, "{r}");
    assert!(r.is_orderable() && r.undecidable_pairs.is_empty(), "{r}");
    assert!(t0.elapsed().as_secs_f64() < 20.0, "took {:?}", t0.elapsed());
}

/// `n` large triangles through the origin with random orientations: every pair crosses, so
/// each partition plane splits nearly every other triangle, at every level.
fn crossing_triangles(n: usize, seed: u64) -> Vec<[Vec3; 3]> {
    let mut rng = Rng::new(&[seed]);
    let mut unit = || {
        let v = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() - 0.5);
        v.normalize_or(Vec3::Z)
    };
    (0..n)
        .map(|_| {
            let (a, b) = (unit(), unit());
            let c = -(a + b).normalize_or(Vec3::X);
            [a * 4.0, b * 4.0, c * 4.0]
        })
        .collect()
}

#[test]
fn fragment_growth_of_mutually_crossing_triangles_is_bounded() {
    // Unbounded, 4,000 of these made about 4 million nodes (2.1 GB). Bounded, the build
    // stops at 16 fragments per triangle.
    let tris = crossing_triangles(4000, 3);
    let e =
        BspTree::build_bounded(&tris, &BspSettings::default(), lambert::visibility::DEFAULT_MAX_GROWTH).unwrap_err();
    assert_eq!((e.triangles, e.limit), (4000, 64_000), "{e}");
    // A small set of them fits a generous limit, and the tree is then the unbounded one.
    let few = crossing_triangles(40, 3);
    let bounded = BspTree::build_bounded(&few, &BspSettings::default(), 1000).unwrap();
    let unbounded = BspTree::build(&few, &BspSettings::default());
    assert_eq!(bounded.fragments(), unbounded.fragments());
    assert!(bounded.stats().fragments > 2 * few.len(), "they do cross: {:?}", bounded.stats());
    assert!(BspTree::build_bounded(&few, &BspSettings::default(), 1).is_err());

    // Rendering them: an error naming the setting; the z-buffer renders them.
    let mut mesh = lambert::Mesh {
        name: "crossing".into(),
        positions: tris.iter().flatten().copied().collect(),
        indices: (0..tris.len() as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect(),
        ..Default::default()
    };
    mesh.compute_normals();
    let material = lambert::Material::diffuse("m", Vec3::ONE);
    let camera = lambert::Camera::look_at(
        Vec3::new(0.0, 0.0, 12.0),
        Vec3::ZERO,
        Vec3::Y,
        lambert::Projection::Perspective { vfov_deg: 45.0, near: 0.1, far: 100.0 },
    )
    .unwrap();
    let light = lambert::Light::Directional { direction: -Vec3::Z, color: Vec3::ONE, intensity: 1.0 };
    let scene = lambert::Prepared::new(common::one_object_scene(mesh, material, camera, vec![light])).unwrap();
    let s = common::settings(32, 32).with("visibility", "bsp").unwrap();
    let e = lambert::render(&scene, &s).unwrap_err().to_string();
    assert!(e.contains("bsp_max_growth") && e.contains("4000 triangles") && e.contains("zbuffer"), "{e}");
    let z = lambert::render(&scene, &s.clone().with("visibility", "zbuffer").unwrap()).unwrap();
    assert!(z.color.pixels().iter().filter(|c| c.max_element() > 0.0).count() > 200);
    // A raised limit is a new build (the failed one was not kept), which again stops.
    let e = lambert::render(&scene, &s.with("bsp_max_growth", 20).unwrap()).unwrap_err().to_string();
    assert!(e.contains("more than 80000 fragments"), "{e}");
}
