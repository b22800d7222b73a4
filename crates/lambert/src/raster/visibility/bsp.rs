//! 3D binary space partitioning trees over triangles (the notes' "Binary Space Partitioning
//! Trees": in 3D, partition with planes).
//!
//! Every node holds a plane n·x + m = 0 (n unit length) taken from one of its polygons (an
//! autopartition) and the polygon fragments that lie in that plane. The remaining fragments
//! are classified by the sign of their vertices' signed distances d = n·p + m:
//!
//! - all d within [`PLANE_EPSILON_REL`] of zero: coplanar, kept at the node;
//! - no vertex with d < −ε: in **front**, moved to the front (the notes' "left") subtree;
//! - no vertex with d > +ε: **behind**, moved to the back (the notes' "right") subtree;
//! - otherwise the fragment crosses the plane and is split by Sutherland–Hodgman: each edge
//!   (pᵢ, pⱼ) whose ends lie strictly on opposite sides gets the vertex
//!   x = pᵢ + t (pⱼ − pᵢ), t = dᵢ / (dᵢ − dⱼ), on both pieces; vertices within ε of the
//!   plane go to both pieces. Barycentric coordinates in the original triangle are
//!   interpolated with the same t, so the rasterizer can interpolate any attribute.
//!
//! ## Choosing the partition plane
//! [`PartitionChoice::LeastCrossing`] follows the notes: randomly select a small number
//! ([`BspSettings::candidates`]) of candidate planes among the node's polygons (seeded by
//! [`BspSettings::seed`] and the node's index, so the tree is deterministic), count how many
//! polygons each candidate crosses (on a sample of [`COUNT_SAMPLE`] polygons in large nodes),
//! and use the candidate with the fewest crossings. Beyond the
//! notes, the count is scored as `crossings + BALANCE_WEIGHT · |front − back|`
//! ([`BALANCE_WEIGHT`]): with crossings alone, a closed, mostly convex mesh (the showcase
//! spheres and models) almost always offers a candidate that has every other polygon behind
//! it, and the tree degenerates into a list of depth ≈ n whose build costs O(n²). The small
//! balance term breaks those ties towards candidates that actually separate the polygons;
//! splits stay near-linear in the triangle count (see the tests and the `visibility` bench).
//! [`PartitionChoice::FirstPolygon`] takes the node's first polygon, the textbook baseline.
//!
//! ## Bounded growth
//! Every split adds a fragment, and triangles that all cross one another split each other
//! again at every level: 4,000 mutually crossing triangles made about 4 million nodes
//! (2.1 GB) before the bound. [`BspTree::build_bounded`] stops as soon as the fragments
//! (stored and still to place) exceed `max_growth` × the usable input triangles, and says
//! so ([`FragmentLimit`]); the renderer's limit is the setting `bsp_max_growth`
//! ([`DEFAULT_MAX_GROWTH`]). Closed meshes with the least-crossing choice need fewer than 3
//! fragments per triangle (see the `bsp` tests), so the default only stops pathological
//! inputs.
//!
//! ## Traversal
//! [`BspTree::back_to_front`] is the notes' traversal: at each node, if the viewer is in front
//! of the plane (n·eye + m > 0), draw the back subtree, then the node's polygons, then the
//! front subtree; if behind, the reverse. The tree depends only on the geometry, so it is
//! built once and reused for every viewpoint (a camera path renders all its frames from one
//! tree); only the traversal changes per frame. Build and traversal are iterative (an explicit
//! stack), so deep trees on big meshes cannot overflow the call stack.

use crate::math::Vec3;
use crate::sampling::rng::Rng;

/// "On the plane" tolerance, relative to the diagonal of the input's bounding box: a vertex
/// whose signed distance to a plane is within ε = `PLANE_EPSILON_REL` · diagonal counts as on
/// it. f32 positions carry a relative error of about 6e-8, and a plane offset computed from
/// them a few times that; 1e-5 leaves two orders of magnitude of margin, while staying far
/// below any feature that a rendering would resolve (1e-5 of the scene is a hundredth of a
/// pixel at 1000 px across).
pub const PLANE_EPSILON_REL: f32 = 1e-5;

/// Triangles whose area is at most `DEGENERATE_AREA_REL` · diagonal² are degenerate (no
/// usable plane) and are skipped: at that size the normal's direction is rounding noise.
pub const DEGENERATE_AREA_REL: f32 = 1e-12;

/// Weight of the imbalance |front − back| against one crossing in the least-crossing score
/// (see the module docs). 1/8: eight polygons of imbalance cost as much as one split, so a
/// candidate that splits nothing still wins unless it leaves the other side nearly empty.
pub const BALANCE_WEIGHT: f32 = 0.125;

/// Nodes with more polygons than this estimate each candidate's counts (crossings, front,
/// back) on a seeded random sample of this many polygons instead of all of them: the
/// estimate's relative error is about 1/√4096 ≈ 1.6 %, plenty to rank a handful of candidates,
/// and it keeps the top levels of a 300k-triangle build from costing `candidates` full passes.
pub const COUNT_SAMPLE: usize = 4096;

/// The default of the setting `bsp_max_growth`: a BSP tree may hold at most this many
/// fragments per usable input triangle. Least-crossing trees over closed meshes need fewer
/// than 3 (the bunny, the icospheres of the `bsp` tests), first-polygon trees a few times
/// that; 16 leaves a wide margin while bounding a hostile input's tree to about 16 × its
/// triangles × ~250 bytes.
pub const DEFAULT_MAX_GROWTH: u32 = 16;

/// The most `bsp_max_growth` accepts (a limit of a million fragments per triangle is no
/// limit in practice).
pub const MAX_GROWTH: u32 = 1_000_000;

/// Why [`BspTree::build_bounded`] stopped: the tree would hold more than `limit` fragments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FragmentLimit {
    /// The usable (non-degenerate) input triangles.
    pub triangles: usize,
    /// The limit that was exceeded: `max_growth` × `triangles`.
    pub limit: usize,
    /// The growth factor the limit came from.
    pub max_growth: u32,
}

impl std::fmt::Display for FragmentLimit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the BSP tree of {} triangles needs more than {} fragments ({} per triangle: its triangles cross \
             one another and split again at every level)",
            self.triangles, self.limit, self.max_growth
        )
    }
}

/// No child.
const NONE: u32 = u32::MAX;

/// A convex polygon fragment of an input triangle: which triangle, and its vertices as
/// world positions plus barycentric coordinates in the original triangle (so the rasterizer
/// can interpolate the original attributes).
#[derive(Clone, Debug, PartialEq)]
pub struct Fragment {
    /// Index of the input triangle this fragment is part of.
    pub source: u32,
    /// The polygon's vertices, world space, in the triangle's winding order (3 or more).
    pub positions: Vec<Vec3>,
    /// Barycentric coordinates of each vertex in the source triangle (weights of its
    /// vertices 0, 1, 2).
    pub bary: Vec<Vec3>,
}

impl Fragment {
    /// The whole triangle `source` with vertices `p`.
    pub fn triangle(source: u32, p: [Vec3; 3]) -> Self {
        Fragment { source, positions: p.to_vec(), bary: vec![Vec3::X, Vec3::Y, Vec3::Z] }
    }

    /// The polygon's area (of the fan from vertex 0; exact for a planar convex polygon).
    pub fn area(&self) -> f32 {
        polygon_area(&self.positions)
    }
}

/// The area of a planar polygon (half the length of the fan's summed cross products).
pub fn polygon_area(p: &[Vec3]) -> f32 {
    if p.len() < 3 {
        return 0.0;
    }
    let mut s = Vec3::ZERO;
    for i in 1..p.len() - 1 {
        s += (p[i] - p[0]).cross(p[i + 1] - p[0]);
    }
    0.5 * s.length()
}

crate::names::named_enum! {
    /// How the partition plane of a node is chosen (setting `bsp_partition`).
    #[derive(Default)]
    pub enum PartitionChoice: "BSP partition choice" {
        /// The notes' heuristic: among `candidates` randomly chosen polygons, the plane that
        /// crosses the fewest others (with a small balance term, see the module docs).
        #[default]
        LeastCrossing = "least-crossing",
        /// The node's first polygon (in input order): the baseline.
        FirstPolygon = "first-polygon",
    }
}

/// Settings of [`BspTree::build`] (keys `bsp_partition`, `bsp_candidates`; the seed of the
/// candidate selection is the render's `seed`; the renderer's bound on the tree's growth is
/// [`crate::RasterSettings::bsp_max_growth`], key `bsp_max_growth`).
///
/// | field | type | default | meaning |
/// |---|---|---|---|
/// | `choice` | [`PartitionChoice`] | `least-crossing` | how each node's plane is chosen |
/// | `candidates` | u32 | 8 | candidate planes per node (least-crossing); 0 counts as 1 |
/// | `seed` | u64 | 0 | seed of the candidate selection |
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BspSettings {
    /// How each node's partition plane is chosen.
    pub choice: PartitionChoice,
    /// How many candidate planes [`PartitionChoice::LeastCrossing`] evaluates per node.
    pub candidates: u32,
    /// Seed of the random candidate selection.
    pub seed: u64,
}

/// The most candidate planes per node (`bsp_candidates`): each costs a pass over the node's
/// polygons.
pub const MAX_CANDIDATES: u32 = 1024;

impl Default for BspSettings {
    fn default() -> Self {
        BspSettings { choice: PartitionChoice::LeastCrossing, candidates: 8, seed: 0 }
    }
}

/// Size of a built tree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BspStats {
    /// Number of nodes (one per partition plane).
    pub nodes: usize,
    /// Number of nodes on the longest root-to-leaf path (0 for an empty tree).
    pub depth: usize,
    /// Number of times a fragment was cut in two by a partition plane.
    pub splits: usize,
    /// Number of fragments stored in the tree (input triangles used + splits).
    pub fragments: usize,
    /// Number of input triangles skipped as degenerate (zero area or non-finite).
    pub skipped: usize,
}

/// One partition plane n·x + m = 0 and the fragments lying in it.
#[derive(Clone, Debug)]
struct Node {
    normal: Vec3,
    offset: f32,
    /// The node's fragments are `fragments[first..first + count]` of the tree.
    first: u32,
    count: u32,
    front: u32,
    back: u32,
}

/// A 3D BSP tree over triangles: built once ([`BspTree::build`]), traversed back to front
/// for any number of viewpoints ([`BspTree::back_to_front`]).
#[derive(Clone, Debug, Default)]
pub struct BspTree {
    nodes: Vec<Node>,
    fragments: Vec<Fragment>,
    stats: BspStats,
    epsilon: f32,
}

/// Which side of a plane a fragment is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    On,
    Front,
    Back,
    Crossing,
}

fn classify(d: impl Iterator<Item = f32>, eps: f32) -> Side {
    let (mut front, mut back) = (false, false);
    for d in d {
        front |= d > eps;
        back |= d < -eps;
    }
    match (front, back) {
        (false, false) => Side::On,
        (true, false) => Side::Front,
        (false, true) => Side::Back,
        (true, true) => Side::Crossing,
    }
}

/// Splits `f` by the plane n·x + m = 0 (Sutherland–Hodgman, see the module docs) into its
/// front and back pieces; a piece with fewer than three vertices is `None`.
fn split(f: &Fragment, n: Vec3, m: f32, eps: f32) -> (Option<Fragment>, Option<Fragment>) {
    let k = f.positions.len();
    let d: Vec<f32> = f.positions.iter().map(|p| n.dot(*p) + m).collect();
    let mut front =
        Fragment { source: f.source, positions: Vec::with_capacity(k + 1), bary: Vec::with_capacity(k + 1) };
    let mut back = front.clone();
    for i in 0..k {
        let j = (i + 1) % k;
        let (pi, bi, di, dj) = (f.positions[i], f.bary[i], d[i], d[j]);
        if di >= -eps {
            front.positions.push(pi);
            front.bary.push(bi);
        }
        if di <= eps {
            back.positions.push(pi);
            back.bary.push(bi);
        }
        if (di > eps && dj < -eps) || (di < -eps && dj > eps) {
            let t = di / (di - dj);
            let x = pi + t * (f.positions[j] - pi);
            let bx = bi + t * (f.bary[j] - bi);
            front.positions.push(x);
            front.bary.push(bx);
            back.positions.push(x);
            back.bary.push(bx);
        }
    }
    let keep = |p: Fragment| (p.positions.len() >= 3).then_some(p);
    (keep(front), keep(back))
}

/// Where a pending subtree's index goes once its node exists.
#[derive(Clone, Copy)]
enum Slot {
    Root,
    Front(u32),
    Back(u32),
}

impl BspTree {
    /// Builds the tree over world-space triangles (index = [`Fragment::source`]); degenerate
    /// (zero-area or non-finite) triangles are skipped and counted in [`BspStats::skipped`].
    ///
    /// The tree's size is not bounded: mutually crossing triangles can make it quadratic or
    /// worse in the input. [`BspTree::build_bounded`] stops at a limit.
    pub fn build(triangles: &[[Vec3; 3]], settings: &BspSettings) -> BspTree {
        match Self::build_bounded(triangles, settings, u32::MAX) {
            Ok(tree) => tree,
            // u32::MAX × the triangles is beyond what memory can hold.
            Err(e) => unreachable!("{e}"),
        }
    }

    /// [`BspTree::build`], stopping as soon as the fragments (stored in the tree and still to
    /// be placed) exceed `max_growth` × the usable input triangles (see the module docs).
    ///
    /// # Errors
    /// The limit, when the tree would exceed it.
    pub fn build_bounded(
        triangles: &[[Vec3; 3]],
        settings: &BspSettings,
        max_growth: u32,
    ) -> Result<BspTree, FragmentLimit> {
        // Scene scale for the tolerances: the bounding box of the finite triangles.
        let finite = |t: &[Vec3; 3]| t.iter().all(|p| p.is_finite());
        let (lo, hi) = triangles
            .iter()
            .filter(|t| finite(t))
            .flatten()
            .fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        let diag = if lo.x <= hi.x { (hi - lo).length() } else { 0.0 };
        let eps = (PLANE_EPSILON_REL * diag).max(f32::MIN_POSITIVE);
        let min_area = DEGENERATE_AREA_REL * diag * diag;

        // The plane of every usable input triangle.
        let mut planes = vec![(Vec3::ZERO, 0.0f32); triangles.len()];
        let mut work = Vec::with_capacity(triangles.len());
        let mut skipped = 0;
        for (i, t) in triangles.iter().enumerate() {
            let c = (t[1] - t[0]).cross(t[2] - t[0]);
            let len = c.length();
            if !finite(t) || !len.is_finite() || 0.5 * len <= min_area || len == 0.0 {
                skipped += 1;
                continue;
            }
            let n = c / len;
            planes[i] = (n, -n.dot((t[0] + t[1] + t[2]) / 3.0));
            work.push(Fragment::triangle(i as u32, *t));
        }

        let mut tree = BspTree { nodes: Vec::new(), fragments: Vec::new(), stats: BspStats::default(), epsilon: eps };
        tree.stats.skipped = skipped;
        if work.is_empty() {
            return Ok(tree);
        }
        // Fragments in the tree or still to place, against the limit.
        let limit =
            FragmentLimit { triangles: work.len(), limit: work.len().saturating_mul(max_growth as usize), max_growth };
        let mut live = work.len();
        let mut stack: Vec<(Vec<Fragment>, Slot, usize)> = vec![(work, Slot::Root, 1)];
        while let Some((frags, slot, depth)) = stack.pop() {
            let index = tree.nodes.len() as u32;
            let pick = choose_plane(&frags, &planes, settings, index, eps);
            let (n, m) = planes[frags[pick].source as usize];
            let first = tree.fragments.len() as u32;
            let (mut front, mut back) = (Vec::new(), Vec::new());
            for f in frags {
                match classify(f.positions.iter().map(|p| n.dot(*p) + m), eps) {
                    Side::On => tree.fragments.push(f),
                    Side::Front => front.push(f),
                    Side::Back => back.push(f),
                    Side::Crossing => {
                        tree.stats.splits += 1;
                        let (a, b) = split(&f, n, m, eps);
                        live = live + usize::from(a.is_some()) + usize::from(b.is_some()) - 1;
                        if live > limit.limit {
                            return Err(limit);
                        }
                        front.extend(a);
                        back.extend(b);
                    }
                }
            }
            let count = tree.fragments.len() as u32 - first;
            tree.nodes.push(Node { normal: n, offset: m, first, count, front: NONE, back: NONE });
            match slot {
                Slot::Root => {}
                Slot::Front(p) => tree.nodes[p as usize].front = index,
                Slot::Back(p) => tree.nodes[p as usize].back = index,
            }
            tree.stats.depth = tree.stats.depth.max(depth);
            if !back.is_empty() {
                stack.push((back, Slot::Back(index), depth + 1));
            }
            if !front.is_empty() {
                stack.push((front, Slot::Front(index), depth + 1));
            }
        }
        tree.stats.nodes = tree.nodes.len();
        tree.stats.fragments = tree.fragments.len();
        Ok(tree)
    }

    /// The tree's size: nodes, depth, splits, fragments, skipped triangles.
    pub fn stats(&self) -> BspStats {
        self.stats
    }

    /// Every fragment of the tree, in node order (not a drawing order).
    pub fn fragments(&self) -> &[Fragment] {
        &self.fragments
    }

    /// The "on the plane" tolerance ε the tree was built with (world units).
    pub fn epsilon(&self) -> f32 {
        self.epsilon
    }

    /// Calls `visit` on every fragment in back-to-front order for a viewer at `eye` (see the
    /// module docs): a painter drawing them in this order with no depth test is correct.
    pub fn visit_back_to_front(&self, eye: Vec3, mut visit: impl FnMut(&Fragment)) {
        self.visit_indices(eye, |i| visit(&self.fragments[i]));
    }

    /// Fragments in back-to-front order for a viewer at `eye` (the notes' traversal: viewer in
    /// front of the node's plane: back subtree, node's polygons, front subtree; behind:
    /// reverse).
    pub fn back_to_front(&self, eye: Vec3) -> Vec<&Fragment> {
        let mut out = Vec::with_capacity(self.fragments.len());
        self.visit_indices(eye, |i| out.push(&self.fragments[i]));
        out
    }

    /// The traversal behind [`BspTree::back_to_front`], on fragment indices.
    fn visit_indices(&self, eye: Vec3, mut visit: impl FnMut(usize)) {
        if self.nodes.is_empty() {
            return;
        }
        // Pending work: a subtree to expand, or a node whose own fragments are due.
        enum Task {
            Subtree(u32),
            Own(u32),
        }
        let mut stack = vec![Task::Subtree(0)];
        while let Some(task) = stack.pop() {
            match task {
                Task::Own(i) => {
                    let n = &self.nodes[i as usize];
                    (n.first as usize..(n.first + n.count) as usize).for_each(&mut visit);
                }
                Task::Subtree(i) => {
                    let n = &self.nodes[i as usize];
                    // Viewer in front: back (farther) first; behind: front first. Pushed in
                    // reverse, as the stack pops the last first.
                    let (far, near) =
                        if n.normal.dot(eye) + n.offset > 0.0 { (n.back, n.front) } else { (n.front, n.back) };
                    if near != NONE {
                        stack.push(Task::Subtree(near));
                    }
                    stack.push(Task::Own(i));
                    if far != NONE {
                        stack.push(Task::Subtree(far));
                    }
                }
            }
        }
    }
}

/// The index (into `frags`) of the polygon whose plane partitions this node.
fn choose_plane(frags: &[Fragment], planes: &[(Vec3, f32)], settings: &BspSettings, node: u32, eps: f32) -> usize {
    let k = frags.len();
    let wanted = settings.candidates.max(1) as usize;
    if settings.choice == PartitionChoice::FirstPolygon || k == 1 {
        return 0;
    }
    let candidates: Vec<usize> = if k <= wanted {
        (0..k).collect()
    } else {
        let mut rng = Rng::new(&[settings.seed, node as u64, 0xB5B]);
        (0..wanted).map(|_| ((rng.next_u32() as u64 * k as u64) >> 32) as usize).collect()
    };
    // Large nodes: count on a seeded sample of the polygons (the same one for every candidate).
    let sample: Vec<&Fragment> = if k <= COUNT_SAMPLE {
        frags.iter().collect()
    } else {
        let mut rng = Rng::new(&[settings.seed, node as u64, 0xC0C]);
        (0..COUNT_SAMPLE).map(|_| &frags[((rng.next_u32() as u64 * k as u64) >> 32) as usize]).collect()
    };
    let mut best = (f32::INFINITY, candidates[0]);
    for &c in &candidates {
        let (n, m) = planes[frags[c].source as usize];
        let (mut crossing, mut front, mut back) = (0u32, 0u32, 0u32);
        for f in &sample {
            match classify(f.positions.iter().map(|p| n.dot(*p) + m), eps) {
                Side::On => {}
                Side::Front => front += 1,
                Side::Back => back += 1,
                Side::Crossing => crossing += 1,
            }
        }
        let score = crossing as f32 + BALANCE_WEIGHT * front.abs_diff(back) as f32;
        if score < best.0 {
            best = (score, c);
        }
    }
    best.1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(a: [f32; 3], b: [f32; 3], c: [f32; 3]) -> [Vec3; 3] {
        [Vec3::from(a), Vec3::from(b), Vec3::from(c)]
    }

    #[test]
    fn split_of_a_crossing_triangle_keeps_area_and_interpolates_barycentrics() {
        let f = Fragment::triangle(0, tri([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [-1.0, 2.0, 0.0]));
        let (a, b) = split(&f, Vec3::X, 0.0, 1e-6);
        let (a, b) = (a.unwrap(), b.unwrap());
        assert!((a.area() + b.area() - f.area()).abs() < 1e-6);
        assert!(a.positions.iter().all(|p| p.x >= -1e-6));
        assert!(b.positions.iter().all(|p| p.x <= 1e-6));
        // Each vertex's barycentrics reproduce its position.
        let src = [f.positions[0], f.positions[1], f.positions[2]];
        for piece in [&a, &b] {
            for (p, w) in piece.positions.iter().zip(&piece.bary) {
                let q = src[0] * w.x + src[1] * w.y + src[2] * w.z;
                assert!((*p - q).length() < 1e-6, "{p} vs {q}");
            }
        }
    }

    #[test]
    fn vertices_on_the_plane_do_not_split() {
        let f = Fragment::triangle(0, tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]));
        // The plane x = 0 touches the edge from vertex 0 to vertex 2.
        assert_eq!(classify(f.positions.iter().map(|p| p.x), 1e-6), Side::Front);
    }

    #[test]
    fn two_crossing_triangles_make_one_split_and_a_two_node_tree() {
        let t = [
            tri([-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]),
            tri([0.0, -1.0, -1.0], [0.0, -1.0, 1.0], [0.0, 1.0, 0.0]),
        ];
        let tree = BspTree::build(&t, &BspSettings { choice: PartitionChoice::FirstPolygon, ..Default::default() });
        let s = tree.stats();
        assert_eq!((s.nodes, s.splits, s.fragments, s.depth, s.skipped), (3, 1, 3, 2, 0));
        // Seen from +z, the piece behind z = 0 comes first and triangle 0 before the front piece.
        let order: Vec<(u32, f32)> = tree
            .back_to_front(Vec3::new(0.3, 0.0, 5.0))
            .iter()
            .map(|f| (f.source, f.positions.iter().map(|p| p.z).sum::<f32>()))
            .collect();
        assert_eq!(order.len(), 3);
        assert!(order[0].0 == 1 && order[0].1 < 0.0, "{order:?}");
        assert_eq!(order[1].0, 0);
        assert!(order[2].0 == 1 && order[2].1 > 0.0, "{order:?}");
        // From −z the order reverses.
        let rev: Vec<u32> = tree.back_to_front(Vec3::new(0.3, 0.0, -5.0)).iter().map(|f| f.source).collect();
        assert_eq!(rev, vec![1, 0, 1]);
    }

    #[test]
    fn degenerate_and_non_finite_triangles_are_skipped() {
        let t = [
            tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]),
            tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, f32::NAN, 0.0]),
            tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ];
        let tree = BspTree::build(&t, &BspSettings::default());
        assert_eq!(tree.stats().skipped, 2);
        assert_eq!(tree.stats().fragments, 1);
        assert_eq!(tree.back_to_front(Vec3::Z)[0].source, 2);
        assert!(BspTree::build(&[], &BspSettings::default()).back_to_front(Vec3::Z).is_empty());
    }

    #[test]
    fn coplanar_triangles_share_a_node() {
        let t = [
            tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
            tri([2.0, 0.0, 0.0], [3.0, 0.0, 0.0], [2.0, 1.0, 0.0]),
            tri([5.0, 0.0, 0.0], [5.0, 1.0, 0.0], [6.0, 0.0, 0.0]),
        ];
        let tree = BspTree::build(&t, &BspSettings::default());
        assert_eq!(tree.stats().nodes, 1);
        assert_eq!(tree.stats().fragments, 3);
    }

    #[test]
    fn growth_stops_at_the_limit_and_not_before() {
        let t = [
            tri([-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]),
            tri([0.0, -1.0, -1.0], [0.0, -1.0, 1.0], [0.0, 1.0, 0.0]),
        ];
        let s = BspSettings { choice: PartitionChoice::FirstPolygon, ..Default::default() };
        // Three fragments from two triangles: growth 1 is exceeded, growth 2 is not.
        let e = BspTree::build_bounded(&t, &s, 1).unwrap_err();
        assert_eq!(e, FragmentLimit { triangles: 2, limit: 2, max_growth: 1 });
        assert!(e.to_string().contains("more than 2 fragments"), "{e}");
        assert_eq!(BspTree::build_bounded(&t, &s, 2).unwrap().stats().fragments, 3);
    }

    #[test]
    fn the_build_is_deterministic_for_a_seed() {
        let m = crate::geometry::Shape::Sphere { center: Vec3::ZERO, radius: 1.0 }.tessellate();
        let t: Vec<[Vec3; 3]> = m.indices.iter().map(|i| i.map(|k| m.positions[k as usize])).collect();
        let s = BspSettings::default();
        let a = BspTree::build(&t, &s);
        let b = BspTree::build(&t, &s);
        assert_eq!(a.stats(), b.stats());
        assert_eq!(a.fragments(), b.fragments());
    }
}
