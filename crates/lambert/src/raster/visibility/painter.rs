//! The painter's algorithm: sort keys, and the detector of what it cannot order (the notes:
//! "Sort by minimum depth and rasterize from farthest to nearest"; problem 2, "cyclical
//! overlap and interpenetration ... impossible to determine").
//!
//! ## Sort keys
//! Depth is eye-space depth d = −z_eye (positive in front of the camera). [`painter_order`]
//! sorts triangles farthest first by one key of their three vertex depths: the notes' minimum
//! ([`PainterKey::Min`], the nearest vertex), or, as documented options, the maximum or the
//! centroid (mean). The sort is stable: ties keep submission order.
//!
//! ## Overlap detection
//! [`detect_overlaps`] works on triangles in eye space (a perspective camera at the origin
//! looking down −z) together with their screen-space projections (any viewport mapping of
//! (x/d, y/d): pixels or NDC); [`detect_overlaps_for`] also takes orthographic views. For every pair whose screen triangles overlap in a region of
//! positive area (touching along an edge does not count), it decides which must be drawn
//! first, with Newell's tests in order:
//!
//! 1. depth extents: if one triangle's whole depth range is beyond the other's, it is first;
//! 2. planes: P is first if P lies wholly behind Q's plane (on the side away from the eye), or
//!    Q lies wholly on the eye's side of P's plane (and symmetrically for Q first);
//! 3. otherwise the pair is **undecidable** by those tests. If the triangles intersect (the
//!    triangle–triangle test: each crosses the other's plane, and the two crossing segments
//!    overlap on the planes' common line) they are **interpenetrating** and no order exists.
//!    If not, one is in front of the other over the whole overlap (else they would intersect),
//!    so the order is decided exactly by casting the ray through the centroid of the screen
//!    overlap polygon.
//!
//! Each decision is an edge "P must be drawn before Q"; a cycle in that graph (found with
//! Tarjan's strongly connected components) is the notes' cyclical overlap: no drawing order of
//! whole triangles is right. Coplanar overlapping pairs (z-fighting) get no edge.
//!
//! Cost: pairs are found through a uniform screen grid (about one cell per triangle, at most
//! [`MAX_GRID_CELLS_PER_AXIS`]² cells, coarser when big triangles would fill it with more than
//! [`MAX_ENTRIES_PER_TRIANGLE`] entries each), so only triangles sharing a cell are compared;
//! at most [`MAX_PAIR_TESTS`] pairs are tested exactly and [`MAX_PAIR_VISITS`] candidate
//! pairs looked at, after which the search stops and the report says so
//! ([`OverlapReport::truncated`]). Triangles with a vertex at or behind the eye (d ≤ 0: the
//! caller should have clipped them), non-finite ones, and ones with no screen area are
//! ignored.

use crate::math::{Vec2, Vec3};

crate::names::named_enum! {
    /// The depth that sorts a triangle in the painter's algorithm (setting `painter_key`).
    #[derive(Default)]
    pub enum PainterKey: "painter key" {
        /// The nearest vertex's depth (the notes' "minimum depth").
        #[default]
        Min = "min",
        /// The farthest vertex's depth.
        Max = "max",
        /// The mean of the three vertex depths.
        Centroid = "centroid",
    }
}

impl PainterKey {
    /// The key of a triangle with vertex depths `d`.
    pub fn of(self, d: [f32; 3]) -> f32 {
        match self {
            PainterKey::Min => d[0].min(d[1]).min(d[2]),
            PainterKey::Max => d[0].max(d[1]).max(d[2]),
            PainterKey::Centroid => (d[0] + d[1] + d[2]) / 3.0,
        }
    }
}

/// Triangle order, farthest first, by the key of eye-space depth d = −z_eye of the vertices
/// (the notes: "sort by minimum depth"); stable (ties keep submission order). A NaN key sorts
/// as farther than everything (`f32::total_cmp`), so such triangles are drawn first.
pub fn painter_order(depths: &[[f32; 3]], key: PainterKey) -> Vec<u32> {
    let keys: Vec<f32> = depths.iter().map(|d| key.of(*d)).collect();
    let mut order: Vec<u32> = (0..depths.len() as u32).collect();
    order.sort_by(|&a, &b| keys[b as usize].total_cmp(&keys[a as usize]));
    order
}

/// The most pairs [`detect_overlaps`] tests exactly before it stops (4,194,304: about a
/// second of work); [`OverlapReport::truncated`] tells when it was reached.
pub const MAX_PAIR_TESTS: usize = 1 << 22;

/// The most candidate pairs (triangles sharing a grid cell, most rejected by their bounding
/// boxes in a few instructions) [`detect_overlaps`] looks at before it stops, with
/// [`OverlapReport::truncated`] set: 2²⁸, well under a second.
pub const MAX_PAIR_VISITS: usize = 1 << 28;

/// The screen grid is made coarser while its cell entries would exceed this many per
/// triangle on average (see [`detect_overlaps`]).
pub const MAX_ENTRIES_PER_TRIANGLE: usize = 16;

/// The screen grid of [`detect_overlaps`] has at most this many cells per axis.
pub const MAX_GRID_CELLS_PER_AXIS: usize = 1024;

/// Screen overlaps narrower than this fraction of the screen extent (the bounding box of all
/// screen triangles) are touches (shared edges and vertices of a mesh), not overlaps: 1e-6 of
/// 2000 px is 0.002 px, far below a sample spacing and well above f32 rounding of shared
/// vertices (exactly equal anyway).
pub const SCREEN_EPSILON_REL: f32 = 1e-6;

/// "On the plane" tolerance of the plane tests, relative to the eye-space bounding box
/// diagonal: f32 plane offsets carry about 1e-7 relative error; 1e-5 keeps adjacent mesh
/// triangles (sharing vertices exactly) from counting as crossing each other's planes.
pub const DEPTH_EPSILON_REL: f32 = 1e-5;

/// What [`detect_overlaps`] found. Pairs are `(lower index, higher index)`, sorted.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct OverlapReport {
    /// Pairs that overlap on screen and that Newell's depth-extent and plane tests cannot
    /// order (a painter would have to split one of them to be sure); not interpenetrating.
    pub undecidable_pairs: Vec<(u32, u32)>,
    /// Pairs that intersect each other: no order of the two whole triangles is right.
    pub interpenetrating_pairs: Vec<(u32, u32)>,
    /// Cycles of the "must be drawn before" graph, one per strongly connected component of
    /// two or more triangles: each triangle must be drawn before the next, and the last
    /// before the first.
    pub cycles: Vec<Vec<u32>>,
    /// Number of pairs tested exactly (screen overlap and depth order).
    pub pairs_tested: usize,
    /// True when the search stopped at [`MAX_PAIR_TESTS`] or [`MAX_PAIR_VISITS`]: the lists
    /// may be incomplete.
    pub truncated: bool,
}

impl OverlapReport {
    /// True when the painter's order is right: no interpenetration and no cycles (and the
    /// search was complete).
    pub fn is_orderable(&self) -> bool {
        self.interpenetrating_pairs.is_empty() && self.cycles.is_empty() && !self.truncated
    }
}

impl std::fmt::Display for OverlapReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} cyclic overlap group(s), {} interpenetrating pair(s), {} pair(s) undecidable by Newell's tests \
             ({} pairs tested{})",
            self.cycles.len(),
            self.interpenetrating_pairs.len(),
            self.undecidable_pairs.len(),
            self.pairs_tested,
            if self.truncated { ", stopped at the cap: incomplete" } else { "" }
        )
    }
}

/// Per-triangle data of the detector.
struct Prepared {
    lo: Vec2,
    hi: Vec2,
    dmin: f32,
    dmax: f32,
    normal: Vec3,
    offset: f32,
}

/// The result of comparing one pair.
enum PairOrder {
    /// No overlap, or nothing to order (coplanar).
    None,
    /// The first must be drawn before the second.
    Before(u32, u32),
    /// Newell's tests fail but the exact test orders them.
    Undecided(u32, u32),
    /// They intersect.
    Interpenetrating,
}

/// Detects pairs whose depth order cannot be decided (the notes' "cyclical overlap and
/// interpenetration") among triangles given in eye space (camera at the origin looking down
/// −z) with their screen-space projections: overlapping screen extents + neither triangle
/// wholly behind the other's plane (Newell's tests), interpenetration (triangle–triangle
/// intersection), and cycles in the "must be drawn before" graph (Tarjan SCC). A screen grid
/// avoids O(n²) on large meshes and the work is capped at [`MAX_PAIR_TESTS`] (see the module
/// docs). `screen_tris` must have one entry per `eye_tris` entry; extra entries of the longer
/// slice are ignored.
pub fn detect_overlaps(eye_tris: &[[Vec3; 3]], screen_tris: &[[Vec2; 3]]) -> OverlapReport {
    detect_overlaps_for(eye_tris, screen_tris, Viewer::Perspective)
}

/// How the screen triangles of [`detect_overlaps_for`] were projected.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Viewer {
    /// A perspective camera at the eye-space origin looking down −z: screen positions are
    /// an affine map of (x/d, y/d).
    #[default]
    Perspective,
    /// An orthographic camera looking down −z (the viewer at infinity towards +z): screen
    /// positions are an affine map of (x, y).
    Orthographic,
}

/// [`detect_overlaps`] for either kind of camera: the plane tests take the eye side of a
/// plane from the viewer (the origin, or +z at infinity), and the exact order is decided
/// along the viewing ray (through the origin, or parallel to z).
pub fn detect_overlaps_for(eye_tris: &[[Vec3; 3]], screen_tris: &[[Vec2; 3]], viewer: Viewer) -> OverlapReport {
    detect_capped(eye_tris, screen_tris, viewer, MAX_PAIR_TESTS)
}

/// [`detect_overlaps_for`] testing at most `cap` pairs.
fn detect_capped(eye_tris: &[[Vec3; 3]], screen_tris: &[[Vec2; 3]], viewer: Viewer, cap: usize) -> OverlapReport {
    let n = eye_tris.len().min(screen_tris.len());
    let mut report = OverlapReport::default();

    // Scales for the tolerances.
    let (mut slo, mut shi) = (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN));
    let (mut elo, mut ehi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for i in 0..n {
        if eye_tris[i].iter().all(|p| p.is_finite()) && screen_tris[i].iter().all(|p| p.is_finite()) {
            for k in 0..3 {
                (slo, shi) = (slo.min(screen_tris[i][k]), shi.max(screen_tris[i][k]));
                (elo, ehi) = (elo.min(eye_tris[i][k]), ehi.max(eye_tris[i][k]));
            }
        }
    }
    if slo.x > shi.x {
        return report;
    }
    let seps = SCREEN_EPSILON_REL * (shi - slo).length().max(f32::MIN_POSITIVE);
    let deps = (DEPTH_EPSILON_REL * (ehi - elo).length()).max(f32::MIN_POSITIVE);

    // Prepare the usable triangles.
    let prepared: Vec<Option<Prepared>> = (0..n)
        .map(|i| {
            let (e, s) = (&eye_tris[i], &screen_tris[i]);
            let finite = e.iter().all(|p| p.is_finite()) && s.iter().all(|p| p.is_finite());
            let d = e.map(|p| -p.z);
            let c = (e[1] - e[0]).cross(e[2] - e[0]);
            let area2 = (s[1] - s[0]).perp_dot(s[2] - s[0]).abs();
            let behind = viewer == Viewer::Perspective && d.iter().any(|&d| d <= 0.0);
            if !finite || behind || c.length() == 0.0 || area2 <= seps * seps {
                return None;
            }
            let normal = c.normalize();
            Some(Prepared {
                lo: s[0].min(s[1]).min(s[2]),
                hi: s[0].max(s[1]).max(s[2]),
                dmin: d[0].min(d[1]).min(d[2]),
                dmax: d[0].max(d[1]).max(d[2]),
                normal,
                offset: -normal.dot(e[0]),
            })
        })
        .collect();

    // Bin into the screen grid.
    // About one cell per triangle, made coarser while the cell entries (triangles × cells
    // each covers) would exceed MAX_ENTRIES_PER_TRIANGLE per triangle (big, overlapping
    // triangles), so the grid's memory stays linear.
    let valid = prepared.iter().filter(|p| p.is_some()).count();
    let extent = (shi - slo).max(Vec2::splat(f32::MIN_POSITIVE));
    let entries = |cells: usize| -> f64 {
        let cell = extent / cells as f32;
        prepared.iter().flatten().map(|p| (((p.hi - p.lo) / cell).floor() + Vec2::ONE).element_product() as f64).sum()
    };
    let mut cells = ((valid as f64).sqrt().ceil() as usize).clamp(1, MAX_GRID_CELLS_PER_AXIS);
    while cells > 1 && entries(cells) > (MAX_ENTRIES_PER_TRIANGLE * valid) as f64 {
        cells /= 2;
    }
    let size = extent / cells as f32;
    let cell_of = |p: Vec2| {
        let c = ((p - slo) / size).floor();
        [(c.x.max(0.0) as usize).min(cells - 1), (c.y.max(0.0) as usize).min(cells - 1)]
    };
    let mut grid: Vec<Vec<u32>> = vec![Vec::new(); cells * cells];
    let mut ranges = vec![[[0usize; 2]; 2]; n];
    for (i, p) in prepared.iter().enumerate() {
        if let Some(p) = p {
            let (a, b) = (cell_of(p.lo), cell_of(p.hi));
            ranges[i] = [a, b];
            for y in a[1]..=b[1] {
                for x in a[0]..=b[0] {
                    grid[y * cells + x].push(i as u32);
                }
            }
        }
    }

    // Test the pairs sharing a cell, each once (in the first cell both cover).
    let mut edges: Vec<(u32, u32)> = Vec::new();
    let mut visits = 0usize;
    'cells: for (c, list) in grid.iter().enumerate() {
        let (cx, cy) = (c % cells, c / cells);
        for (k, &i) in list.iter().enumerate() {
            visits += list.len() - k - 1;
            if visits > MAX_PAIR_VISITS {
                report.truncated = true;
                break 'cells;
            }
            for &j in &list[k + 1..] {
                let (ri, rj) = (ranges[i as usize], ranges[j as usize]);
                if ri[0][0].max(rj[0][0]) != cx || ri[0][1].max(rj[0][1]) != cy {
                    continue;
                }
                let (Some(pi), Some(pj)) = (&prepared[i as usize], &prepared[j as usize]) else { continue };
                if pi.lo.x >= pj.hi.x - seps
                    || pj.lo.x >= pi.hi.x - seps
                    || pi.lo.y >= pj.hi.y - seps
                    || pj.lo.y >= pi.hi.y - seps
                {
                    continue;
                }
                if report.pairs_tested == cap {
                    report.truncated = true;
                    break 'cells;
                }
                report.pairs_tested += 1;
                let pair = Pair { eye: eye_tris, screen: screen_tris, prepared: &prepared, seps, deps, viewer };
                match pair.order(i, j) {
                    PairOrder::None => {}
                    PairOrder::Before(a, b) => edges.push((a, b)),
                    PairOrder::Undecided(a, b) => {
                        edges.push((a, b));
                        report.undecidable_pairs.push((i.min(j), i.max(j)));
                    }
                    PairOrder::Interpenetrating => report.interpenetrating_pairs.push((i.min(j), i.max(j))),
                }
            }
        }
    }
    report.undecidable_pairs.sort_unstable();
    report.interpenetrating_pairs.sort_unstable();
    report.cycles = cycles(n, &edges);
    report
}

/// What comparing a pair needs.
struct Pair<'a> {
    eye: &'a [[Vec3; 3]],
    screen: &'a [[Vec2; 3]],
    prepared: &'a [Option<Prepared>],
    seps: f32,
    deps: f32,
    viewer: Viewer,
}

/// Where a triangle lies relative to a plane, seen from the eye.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    On,
    Near,
    Far,
    Straddles,
}

impl Pair<'_> {
    fn prep(&self, i: u32) -> &Prepared {
        self.prepared[i as usize].as_ref().unwrap_or_else(|| unreachable!("only prepared triangles are paired"))
    }

    /// Side of triangle `t` relative to the plane of triangle `plane`; `None` when the plane
    /// passes through the eye (seen edge-on).
    fn side(&self, t: u32, plane: u32) -> Option<Side> {
        let q = self.prep(plane);
        // The viewer's side: the sign of the plane at the origin, or of n·(+z) at infinity.
        let eye_sign = match self.viewer {
            Viewer::Perspective if q.offset.abs() > self.deps => q.offset.signum(),
            Viewer::Orthographic if q.normal.z.abs() > 1e-6 => q.normal.z.signum(),
            _ => return None,
        };
        let (mut near, mut far) = (false, false);
        for p in &self.eye[t as usize] {
            let s = (q.normal.dot(*p) + q.offset) * eye_sign;
            near |= s > self.deps;
            far |= s < -self.deps;
        }
        Some(match (near, far) {
            (false, false) => Side::On,
            (true, false) => Side::Near,
            (false, true) => Side::Far,
            (true, true) => Side::Straddles,
        })
    }

    fn order(&self, i: u32, j: u32) -> PairOrder {
        let (si, sj) = (&self.screen[i as usize], &self.screen[j as usize]);
        let Some(overlap) = screen_overlap(si, sj, self.seps) else { return PairOrder::None };
        let (pi, pj) = (self.prep(i), self.prep(j));
        // Test 1: depth extents.
        if pi.dmax <= pj.dmin + self.deps && pi.dmin < pj.dmax {
            return PairOrder::Before(j, i);
        }
        if pj.dmax <= pi.dmin + self.deps && pj.dmin < pi.dmax {
            return PairOrder::Before(i, j);
        }
        // Test 2: planes.
        let (i_vs_j, j_vs_i) = (self.side(i, j), self.side(j, i));
        if i_vs_j == Some(Side::On) || j_vs_i == Some(Side::On) {
            // Coplanar (or a vertex-less touch of planes): z-fighting, not an ordering problem.
            if i_vs_j == Some(Side::On) && j_vs_i == Some(Side::On) {
                return PairOrder::None;
            }
        }
        let i_first = i_vs_j == Some(Side::Far) || j_vs_i == Some(Side::Near);
        let j_first = j_vs_i == Some(Side::Far) || i_vs_j == Some(Side::Near);
        match (i_first, j_first) {
            (true, false) => return PairOrder::Before(i, j),
            (false, true) => return PairOrder::Before(j, i),
            _ => {}
        }
        // Test 3: interpenetration, else the exact order along the ray through the overlap.
        if self.interpenetrate(i, j) {
            return PairOrder::Interpenetrating;
        }
        match self.nearer_at(i, j, overlap) {
            Some(true) => PairOrder::Undecided(j, i),
            Some(false) => PairOrder::Undecided(i, j),
            None => PairOrder::None,
        }
    }

    /// Whether triangles `i` and `j` intersect (more than touching).
    fn interpenetrate(&self, i: u32, j: u32) -> bool {
        let (pi, pj) = (self.prep(i), self.prep(j));
        let dir = pi.normal.cross(pj.normal);
        if dir.length() < 1e-6 {
            return false;
        }
        let dir = dir.normalize();
        let interval = |t: u32, plane: &Prepared| -> Option<(f32, f32)> {
            let v = &self.eye[t as usize];
            let d = v.map(|p| plane.normal.dot(p) + plane.offset);
            if !(d.iter().any(|&x| x > self.deps) && d.iter().any(|&x| x < -self.deps)) {
                return None;
            }
            let (mut lo, mut hi) = (f32::MAX, f32::MIN);
            let mut add = |p: Vec3| {
                let s = dir.dot(p);
                (lo, hi) = (lo.min(s), hi.max(s));
            };
            for a in 0..3 {
                let b = (a + 1) % 3;
                if d[a].abs() <= self.deps {
                    add(v[a]);
                }
                if (d[a] > self.deps && d[b] < -self.deps) || (d[a] < -self.deps && d[b] > self.deps) {
                    add(v[a] + (v[b] - v[a]) * (d[a] / (d[a] - d[b])));
                }
            }
            Some((lo, hi))
        };
        let (Some(a), Some(b)) = (interval(i, pj), interval(j, pi)) else { return false };
        a.1.min(b.1) - a.0.max(b.0) > self.deps
    }

    /// Whether triangle `i` is nearer than `j` along the ray through the screen point `at`
    /// (inside both screen triangles); `None` if the ray misses a plane.
    fn nearer_at(&self, i: u32, j: u32, at: Vec2) -> Option<bool> {
        let b = barycentric(&self.screen[i as usize], at)?;
        let e = &self.eye[i as usize];
        let q = self.prep(j);
        match self.viewer {
            Viewer::Perspective => {
                // Perspective-correct: eye-space weights are the screen weights over depth.
                let w = Vec3::new(b.x / -e[0].z, b.y / -e[1].z, b.z / -e[2].z);
                let x = (e[0] * w.x + e[1] * w.y + e[2] * w.z) / (w.x + w.y + w.z);
                let denom = q.normal.dot(x);
                if denom.abs() < f32::MIN_POSITIVE {
                    return None;
                }
                // The ray t·x meets j's plane at t; i is at t = 1.
                Some(-q.offset / denom > 1.0)
            }
            Viewer::Orthographic => {
                let x = e[0] * b.x + e[1] * b.y + e[2] * b.z;
                if q.normal.z.abs() < 1e-6 {
                    return None;
                }
                // j's plane on the line through x parallel to z; the viewer is towards +z.
                let zj = -(q.normal.x * x.x + q.normal.y * x.y + q.offset) / q.normal.z;
                Some(x.z > zj)
            }
        }
    }
}

/// Barycentric coordinates of `p` in the 2D triangle `t`.
fn barycentric(t: &[Vec2; 3], p: Vec2) -> Option<Vec3> {
    let area = (t[1] - t[0]).perp_dot(t[2] - t[0]);
    if area == 0.0 {
        return None;
    }
    let b1 = (p - t[0]).perp_dot(t[2] - t[0]) / area;
    let b2 = (t[1] - t[0]).perp_dot(p - t[0]) / area;
    Some(Vec3::new(1.0 - b1 - b2, b1, b2))
}

/// The centroid of the overlap of two screen triangles, if it has a width above `eps`.
fn screen_overlap(a: &[Vec2; 3], b: &[Vec2; 3], eps: f32) -> Option<Vec2> {
    // Separating axes: the six edge normals.
    for t in [a, b] {
        for k in 0..3 {
            let e = t[(k + 1) % 3] - t[k];
            let len = e.length();
            if len == 0.0 {
                continue;
            }
            let axis = e.perp() / len;
            let proj = |u: &[Vec2; 3]| {
                let s = u.map(|p| axis.dot(p));
                (s[0].min(s[1]).min(s[2]), s[0].max(s[1]).max(s[2]))
            };
            let (pa, pb) = (proj(a), proj(b));
            if pa.1.min(pb.1) - pa.0.max(pb.0) <= eps {
                return None;
            }
        }
    }
    // Clip a by b (Sutherland–Hodgman in 2D, against b's edges as inside half-planes).
    let orient = (b[1] - b[0]).perp_dot(b[2] - b[0]).signum();
    let mut poly: Vec<Vec2> = a.to_vec();
    for k in 0..3 {
        let (p0, p1) = (b[k], b[(k + 1) % 3]);
        let inside = |p: Vec2| (p1 - p0).perp_dot(p - p0) * orient;
        let mut out = Vec::with_capacity(poly.len() + 1);
        for m in 0..poly.len() {
            let (u, v) = (poly[m], poly[(m + 1) % poly.len()]);
            let (du, dv) = (inside(u), inside(v));
            if du >= 0.0 {
                out.push(u);
            }
            if (du >= 0.0) != (dv >= 0.0) {
                out.push(u + (v - u) * (du / (du - dv)));
            }
        }
        poly = out;
        if poly.is_empty() {
            return None;
        }
    }
    Some(poly.iter().copied().sum::<Vec2>() / poly.len() as f32)
}

/// One cycle per strongly connected component (of two or more nodes) of the graph on `n`
/// nodes with `edges` (Tarjan's algorithm, iterative).
fn cycles(n: usize, edges: &[(u32, u32)]) -> Vec<Vec<u32>> {
    if edges.is_empty() {
        return Vec::new();
    }
    // Adjacency in compressed rows.
    let mut start = vec![0u32; n + 1];
    for &(a, _) in edges {
        start[a as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut adj = vec![0u32; edges.len()];
    for &(a, b) in edges {
        adj[fill[a as usize] as usize] = b;
        fill[a as usize] += 1;
    }
    let out = |v: u32| &adj[start[v as usize] as usize..start[v as usize + 1] as usize];

    // Tarjan.
    const UNSEEN: u32 = u32::MAX;
    struct Walk {
        index: Vec<u32>,
        low: Vec<u32>,
        on_stack: Vec<bool>,
        stack: Vec<u32>,
        call: Vec<(u32, usize)>,
        next: u32,
    }
    impl Walk {
        fn enter(&mut self, v: u32) {
            self.index[v as usize] = self.next;
            self.low[v as usize] = self.next;
            self.next += 1;
            self.stack.push(v);
            self.on_stack[v as usize] = true;
            self.call.push((v, 0));
        }
    }
    let mut t = Walk {
        index: vec![UNSEEN; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        call: Vec::new(),
        next: 0,
    };
    let mut comp = vec![UNSEEN; n];
    let mut ncomp = 0u32;
    let mut sizes: Vec<u32> = Vec::new();
    for root in 0..n as u32 {
        if t.index[root as usize] != UNSEEN || out(root).is_empty() {
            continue;
        }
        t.enter(root);
        while let Some(&(v, e)) = t.call.last() {
            let succ = out(v);
            if e < succ.len() {
                if let Some(top) = t.call.last_mut() {
                    top.1 += 1;
                }
                let w = succ[e];
                if t.index[w as usize] == UNSEEN {
                    t.enter(w);
                } else if t.on_stack[w as usize] {
                    t.low[v as usize] = t.low[v as usize].min(t.index[w as usize]);
                }
            } else {
                t.call.pop();
                if let Some(&(u, _)) = t.call.last() {
                    t.low[u as usize] = t.low[u as usize].min(t.low[v as usize]);
                }
                if t.low[v as usize] == t.index[v as usize] {
                    let mut size = 0;
                    while let Some(w) = t.stack.pop() {
                        t.on_stack[w as usize] = false;
                        comp[w as usize] = ncomp;
                        size += 1;
                        if w == v {
                            break;
                        }
                    }
                    sizes.push(size);
                    ncomp += 1;
                }
            }
        }
    }

    // A cycle in each component: from its lowest node, follow edges inside the component
    // until a node repeats.
    let mut result = Vec::new();
    let mut seen_comp = vec![false; ncomp as usize];
    let mut pos = vec![UNSEEN; n];
    for s in 0..n as u32 {
        let c = comp[s as usize];
        if c == UNSEEN || sizes[c as usize] < 2 || seen_comp[c as usize] {
            continue;
        }
        seen_comp[c as usize] = true;
        let mut path = Vec::new();
        let mut v = s;
        while pos[v as usize] == UNSEEN {
            pos[v as usize] = path.len() as u32;
            path.push(v);
            // Every node of a component of two or more has a successor inside it.
            v = out(v).iter().copied().find(|&w| comp[w as usize] == c).unwrap_or(s);
        }
        let cycle = path[pos[v as usize] as usize..].to_vec();
        for &p in &path {
            pos[p as usize] = UNSEEN;
        }
        result.push(cycle);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_and_stable_farthest_first_order() {
        let d = [[1.0, 5.0, 3.0], [2.0, 2.0, 2.0], [0.5, 9.0, 0.5], [2.0, 2.0, 2.0]];
        assert_eq!(PainterKey::Min.of(d[0]), 1.0);
        assert_eq!(PainterKey::Max.of(d[0]), 5.0);
        assert_eq!(PainterKey::Centroid.of(d[0]), 3.0);
        // Min keys 1, 2, 0.5, 2: farthest first, the tie 1/3 in submission order.
        assert_eq!(painter_order(&d, PainterKey::Min), vec![1, 3, 0, 2]);
        // Max keys 5, 2, 9, 2.
        assert_eq!(painter_order(&d, PainterKey::Max), vec![2, 0, 1, 3]);
        // Centroid keys 3, 2, 3.33, 2.
        assert_eq!(painter_order(&d, PainterKey::Centroid), vec![2, 0, 1, 3]);
        assert!(painter_order(&[], PainterKey::Min).is_empty());
    }

    #[test]
    fn tarjan_finds_a_cycle_and_ignores_a_dag() {
        assert!(cycles(4, &[(0, 1), (1, 2), (0, 2), (2, 3)]).is_empty());
        let c = cycles(5, &[(0, 1), (1, 2), (2, 0), (3, 4)]);
        assert_eq!(c, vec![vec![0, 1, 2]]);
        let c = cycles(3, &[(2, 1), (1, 2)]);
        assert_eq!(c, vec![vec![1, 2]]);
    }

    #[test]
    fn the_pair_cap_stops_the_search_and_says_so() {
        // Three stacked, screen-overlapping triangles: three pairs.
        let eye: Vec<[Vec3; 3]> = (0..3)
            .map(|k| {
                let z = -2.0 - k as f32;
                [Vec3::new(-1.0, -1.0, z), Vec3::new(1.0, -1.0, z), Vec3::new(0.0, 1.0, z)]
            })
            .collect();
        let screen: Vec<[Vec2; 3]> = eye.iter().map(|t| t.map(|p| Vec2::new(p.x / -p.z, p.y / -p.z))).collect();
        let full = detect_capped(&eye, &screen, Viewer::Perspective, MAX_PAIR_TESTS);
        assert_eq!((full.pairs_tested, full.truncated), (3, false));
        assert!(full.is_orderable());
        let capped = detect_capped(&eye, &screen, Viewer::Perspective, 1);
        assert_eq!((capped.pairs_tested, capped.truncated), (1, true));
        assert!(!capped.is_orderable());
        assert!(capped.to_string().contains("incomplete"));
    }

    #[test]
    fn screen_overlap_ignores_shared_edges() {
        let a = [Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0)];
        let b = [Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0)];
        assert!(screen_overlap(&a, &b, 1e-6).is_none());
        let c = [Vec2::new(0.2, 0.2), Vec2::new(2.0, 0.2), Vec2::new(0.2, 2.0)];
        let at = screen_overlap(&a, &c, 1e-6).unwrap();
        assert!(barycentric(&a, at).unwrap().min_element() > 0.0);
        assert!(barycentric(&c, at).unwrap().min_element() > 0.0);
    }
}
