//! 2D binary space partitioning over oriented line segments (the notes' 2D case: "in 2d use
//! lines"), and an SVG drawing of the partition and of the tree, so a learner can see the
//! spatial sort.
//!
//! A segment a → b defines the line n·x + m = 0 with n = perp(b − a)/‖b − a‖ (perp rotates
//! a quarter turn counter-clockwise) and m = −n·a: its **front** is the left side of the
//! direction a → b. As in the notes, "pick oriented line segment from list as the root.
//! Partition rest of lines according to which side they are on: lines in front are moved to
//! the left sub-tree, lines to the back to the right sub-tree"; a segment crossing the line is
//! cut at t = d_a / (d_a − d_b), and collinear segments stay at the node. The partition choice
//! (least crossing among seeded random candidates, or the first segment), the tolerances and
//! the traversal are those of the 3D tree: see [`super::bsp`].
//!
//! ## Segment files
//! [`parse_segments`] reads one segment per line as four numbers `x0 y0 x1 y1` separated by
//! white space (the segment runs from (x0, y0) to (x1, y1); its front is on the left); blank
//! lines and everything after a `#` are ignored. For example:
//!
//! ```text
//! # a square, counter-clockwise: fronts face inward
//! 0 0 10 0
//! 10 0 10 10
//! ```
//!
//! ## The drawing
//! [`Bsp2dTree::to_svg`] draws, on the left, the segments (coloured by the depth of their node
//! in the tree, with a tick on the front side) over the partition lines (each node's line
//! clipped to the convex cell its ancestors leave it, in the same colour, dashed); on the
//! right, the tree as a node-link diagram (front child to the left with a solid link, back
//! child to the right with a dashed link; node labels name the partitioning segment).

use super::bsp::{BspSettings, BspStats, PartitionChoice, BALANCE_WEIGHT, COUNT_SAMPLE, PLANE_EPSILON_REL};
use crate::math::Vec2;
use crate::sampling::rng::Rng;
use crate::{Error, FileLoc, Result};
use std::fmt::Write as _;
use std::path::Path;

/// No child.
const NONE: u32 = u32::MAX;

/// An oriented line segment from `a` to `b`; its front is the left side of a → b.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Start point.
    pub a: Vec2,
    /// End point.
    pub b: Vec2,
}

/// A piece of an input segment stored in the tree, with the input's orientation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentFragment {
    /// Index of the input segment.
    pub source: u32,
    /// Start point.
    pub a: Vec2,
    /// End point.
    pub b: Vec2,
}

impl SegmentFragment {
    /// The piece's length.
    pub fn length(&self) -> f32 {
        (self.b - self.a).length()
    }
}

#[derive(Clone, Debug)]
struct Node {
    normal: Vec2,
    offset: f32,
    /// The input segment whose line this is.
    source: u32,
    first: u32,
    count: u32,
    front: u32,
    back: u32,
    /// 1 at the root.
    depth: u32,
}

/// A 2D BSP tree over oriented segments.
#[derive(Clone, Debug, Default)]
pub struct Bsp2dTree {
    nodes: Vec<Node>,
    fragments: Vec<SegmentFragment>,
    stats: BspStats,
    epsilon: f32,
    /// Bounding box of the input segments.
    lo: Vec2,
    hi: Vec2,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    On,
    Front,
    Back,
    Crossing,
}

fn classify(da: f32, db: f32, eps: f32) -> Side {
    match (da > eps || db > eps, da < -eps || db < -eps) {
        (false, false) => Side::On,
        (true, false) => Side::Front,
        (false, true) => Side::Back,
        (true, true) => Side::Crossing,
    }
}

#[derive(Clone, Copy)]
enum Slot {
    Root,
    Front(u32),
    Back(u32),
}

impl Bsp2dTree {
    /// Builds the tree over `segments` (index = `SegmentFragment::source`); zero-length or
    /// non-finite segments are skipped and counted in [`BspStats::skipped`].
    pub fn build(segments: &[Segment], settings: &BspSettings) -> Bsp2dTree {
        let finite = |s: &Segment| s.a.is_finite() && s.b.is_finite();
        let (lo, hi) = segments
            .iter()
            .filter(|s| finite(s))
            .fold((Vec2::splat(f32::MAX), Vec2::splat(f32::MIN)), |(lo, hi), s| {
                (lo.min(s.a).min(s.b), hi.max(s.a).max(s.b))
            });
        let diag = if lo.x <= hi.x { (hi - lo).length() } else { 0.0 };
        let eps = (PLANE_EPSILON_REL * diag).max(f32::MIN_POSITIVE);
        let mut lines = vec![(Vec2::ZERO, 0.0f32); segments.len()];
        let mut work = Vec::new();
        let mut skipped = 0;
        for (i, s) in segments.iter().enumerate() {
            let len = (s.b - s.a).length();
            if !finite(s) || len <= eps {
                skipped += 1;
                continue;
            }
            let n = (s.b - s.a).perp() / len;
            lines[i] = (n, -n.dot(s.a));
            work.push(SegmentFragment { source: i as u32, a: s.a, b: s.b });
        }
        let mut tree = Bsp2dTree {
            nodes: Vec::new(),
            fragments: Vec::new(),
            stats: BspStats { skipped, ..BspStats::default() },
            epsilon: eps,
            lo: if lo.x <= hi.x { lo } else { Vec2::ZERO },
            hi: if lo.x <= hi.x { hi } else { Vec2::ONE },
        };
        if work.is_empty() {
            return tree;
        }
        let mut stack: Vec<(Vec<SegmentFragment>, Slot, u32)> = vec![(work, Slot::Root, 1)];
        while let Some((frags, slot, depth)) = stack.pop() {
            let index = tree.nodes.len() as u32;
            let source = frags[choose_line(&frags, &lines, settings, index, eps)].source;
            let (n, m) = lines[source as usize];
            let first = tree.fragments.len() as u32;
            let (mut front, mut back) = (Vec::new(), Vec::new());
            for f in frags {
                let (da, db) = (n.dot(f.a) + m, n.dot(f.b) + m);
                match classify(da, db, eps) {
                    Side::On => tree.fragments.push(f),
                    Side::Front => front.push(f),
                    Side::Back => back.push(f),
                    Side::Crossing => {
                        tree.stats.splits += 1;
                        let x = f.a + (f.b - f.a) * (da / (da - db));
                        let (first_half, second_half) = (SegmentFragment { b: x, ..f }, SegmentFragment { a: x, ..f });
                        if da > 0.0 {
                            front.push(first_half);
                            back.push(second_half);
                        } else {
                            back.push(first_half);
                            front.push(second_half);
                        }
                    }
                }
            }
            let count = tree.fragments.len() as u32 - first;
            tree.nodes.push(Node { normal: n, offset: m, source, first, count, front: NONE, back: NONE, depth });
            match slot {
                Slot::Root => {}
                Slot::Front(p) => tree.nodes[p as usize].front = index,
                Slot::Back(p) => tree.nodes[p as usize].back = index,
            }
            tree.stats.depth = tree.stats.depth.max(depth as usize);
            if !back.is_empty() {
                stack.push((back, Slot::Back(index), depth + 1));
            }
            if !front.is_empty() {
                stack.push((front, Slot::Front(index), depth + 1));
            }
        }
        tree.stats.nodes = tree.nodes.len();
        tree.stats.fragments = tree.fragments.len();
        tree
    }

    /// The tree's size: nodes, depth, splits, fragments, skipped segments.
    pub fn stats(&self) -> BspStats {
        self.stats
    }

    /// Every fragment, in node order.
    pub fn fragments(&self) -> &[SegmentFragment] {
        &self.fragments
    }

    /// The "on the line" tolerance the tree was built with.
    pub fn epsilon(&self) -> f32 {
        self.epsilon
    }

    /// Fragments in back-to-front order for a viewer at `eye` (viewer in front of a node's
    /// line: back subtree, the node's segments, front subtree; behind: the reverse).
    pub fn back_to_front(&self, eye: Vec2) -> Vec<&SegmentFragment> {
        self.order(eye).into_iter().map(|i| &self.fragments[i]).collect()
    }

    /// The indices of [`Bsp2dTree::back_to_front`]'s fragments in [`Bsp2dTree::fragments`].
    fn order(&self, eye: Vec2) -> Vec<usize> {
        let mut out = Vec::with_capacity(self.fragments.len());
        if self.nodes.is_empty() {
            return out;
        }
        enum Task {
            Subtree(u32),
            Own(u32),
        }
        let mut stack = vec![Task::Subtree(0)];
        while let Some(task) = stack.pop() {
            match task {
                Task::Own(i) => {
                    let n = &self.nodes[i as usize];
                    out.extend(n.first as usize..(n.first + n.count) as usize);
                }
                Task::Subtree(i) => {
                    let n = &self.nodes[i as usize];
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
        out
    }

    /// The depth (1 = root) of the node holding each fragment, in [`Bsp2dTree::fragments`]
    /// order.
    pub fn fragment_depths(&self) -> Vec<u32> {
        let mut d = vec![0; self.fragments.len()];
        for n in &self.nodes {
            d[n.first as usize..(n.first + n.count) as usize].fill(n.depth);
        }
        d
    }

    /// The drawing described in the module docs, as a standalone SVG document. With `eye`,
    /// the viewer is drawn as a point and every fragment is labelled with its position in the
    /// back-to-front order for that viewer (1 = drawn first).
    pub fn to_svg(&self, eye: Option<Vec2>) -> String {
        const MAP: f32 = 640.0;
        const PAD: f32 = 20.0;
        const TREE_W: f32 = 640.0;
        let (width, height) = (MAP + TREE_W + 3.0 * PAD, MAP + 2.0 * PAD + 30.0);
        let max_depth = self.stats.depth.max(1) as u32;
        let mut svg = String::new();
        let _ = writeln!(
            svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}">"#
        );
        let _ = writeln!(svg, r#"<rect x="0" y="0" width="{width}" height="{height}" fill="white"/>"#);
        let s = self.stats;
        let _ = writeln!(
            svg,
            r#"<text x="{PAD}" y="{}" font-family="sans-serif" font-size="13">BSP: {} nodes, depth {}, {} splits, {} fragments. Colour = depth in the tree; tick = front side; tree: front child left (solid), back child right (dashed).</text>"#,
            height - 12.0,
            s.nodes,
            s.depth,
            s.splits,
            s.fragments
        );

        // World → map panel: the segments' box with a 5 % margin, y up.
        let ext = (self.hi - self.lo).max(Vec2::splat(1e-6));
        let margin = 0.05 * ext.max_element();
        let (wlo, whi) = (self.lo - Vec2::splat(margin), self.hi + Vec2::splat(margin));
        let scale = MAP / (whi - wlo).max_element();
        let to_map = |p: Vec2| Vec2::new(PAD + (p.x - wlo.x) * scale, PAD + MAP - (p.y - wlo.y) * scale);
        let _ =
            writeln!(svg, r##"<rect x="{PAD}" y="{PAD}" width="{MAP}" height="{MAP}" fill="none" stroke="#888"/>"##);

        // Partition lines clipped to their cells: a cell is the box plus the ancestors'
        // half-planes (sign +1: front side).
        let mut cells: Vec<(u32, Vec<(Vec2, f32)>)> = vec![];
        if !self.nodes.is_empty() {
            let bounds = vec![(Vec2::X, -wlo.x), (-Vec2::X, whi.x), (Vec2::Y, -wlo.y), (-Vec2::Y, whi.y)];
            cells.push((0, bounds));
        }
        while let Some((i, cons)) = cells.pop() {
            let n = &self.nodes[i as usize];
            if let Some((p, q)) = clip_line(n.normal, n.offset, &cons) {
                let (p, q) = (to_map(p), to_map(q));
                let _ = writeln!(
                    svg,
                    r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{}" stroke-width="1" stroke-dasharray="4 3" opacity="0.7"/>"#,
                    p.x,
                    p.y,
                    q.x,
                    q.y,
                    depth_color(n.depth, max_depth)
                );
            }
            for (child, sign) in [(n.front, 1.0), (n.back, -1.0)] {
                if child != NONE {
                    let mut c = cons.clone();
                    c.push((n.normal * sign, n.offset * sign));
                    cells.push((child, c));
                }
            }
        }

        // Segments with front ticks, and labels of the drawing order.
        let depths = self.fragment_depths();
        let mut rank = vec![0usize; self.fragments.len()];
        if let Some(e) = eye {
            for (k, i) in self.order(e).into_iter().enumerate() {
                rank[i] = k + 1;
            }
        }
        for (i, f) in self.fragments.iter().enumerate() {
            let (a, b) = (to_map(f.a), to_map(f.b));
            let color = depth_color(depths[i], max_depth);
            let _ = writeln!(
                svg,
                r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{color}" stroke-width="2.5" stroke-linecap="round"/>"#,
                a.x, a.y, b.x, b.y
            );
            // The front (left of a → b in world space) is to the right of b − a on the y-down map.
            let mid = 0.5 * (a + b);
            let dir = (b - a).normalize_or_zero();
            let tick = mid + Vec2::new(dir.y, -dir.x) * 6.0;
            let _ = writeln!(
                svg,
                r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{color}" stroke-width="1.5"/>"#,
                mid.x, mid.y, tick.x, tick.y
            );
            if eye.is_some() {
                let _ = writeln!(
                    svg,
                    r#"<text x="{:.2}" y="{:.2}" font-family="sans-serif" font-size="10">{}</text>"#,
                    mid.x + 3.0,
                    mid.y - 3.0,
                    rank[i]
                );
            }
        }
        if let Some(e) = eye {
            let p = to_map(e);
            let _ = writeln!(svg, r#"<circle cx="{:.2}" cy="{:.2}" r="5" fill="black"/>"#, p.x, p.y);
        }

        // The tree: x by in-order rank (front subtree, node, back subtree), y by depth.
        let order = self.in_order();
        let x0 = MAP + 2.0 * PAD;
        let count = self.nodes.len().max(1) as f32;
        let row = (MAP - 20.0) / max_depth as f32;
        let pos = |i: u32| {
            let n = &self.nodes[i as usize];
            Vec2::new(x0 + (order[i as usize] as f32 + 0.5) * TREE_W / count, PAD + 10.0 + (n.depth - 1) as f32 * row)
        };
        let radius = (0.4 * TREE_W / count).clamp(1.5, 9.0);
        for (i, n) in self.nodes.iter().enumerate() {
            let p = pos(i as u32);
            for (child, dash) in [(n.front, ""), (n.back, r#" stroke-dasharray="3 2""#)] {
                if child != NONE {
                    let q = pos(child);
                    let _ = writeln!(
                        svg,
                        r##"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="#555" stroke-width="1"{dash}/>"##,
                        p.x, p.y, q.x, q.y
                    );
                }
            }
        }
        let labels = self.nodes.len() <= 64;
        for (i, n) in self.nodes.iter().enumerate() {
            let p = pos(i as u32);
            let _ = writeln!(
                svg,
                r#"<circle cx="{:.2}" cy="{:.2}" r="{radius:.2}" fill="{}"/>"#,
                p.x,
                p.y,
                depth_color(n.depth, max_depth)
            );
            if labels {
                let _ = writeln!(
                    svg,
                    r#"<text x="{:.2}" y="{:.2}" font-family="sans-serif" font-size="9" text-anchor="middle">{}</text>"#,
                    p.x,
                    p.y - radius - 2.0,
                    n.source
                );
            }
        }
        svg.push_str("</svg>\n");
        svg
    }

    /// The in-order rank of every node (front subtree, node, back subtree), iteratively.
    fn in_order(&self) -> Vec<usize> {
        let mut rank = vec![0; self.nodes.len()];
        let mut next = 0;
        let mut stack: Vec<(u32, bool)> = if self.nodes.is_empty() { vec![] } else { vec![(0, false)] };
        while let Some((i, expanded)) = stack.pop() {
            let n = &self.nodes[i as usize];
            if expanded {
                rank[i as usize] = next;
                next += 1;
                continue;
            }
            if n.back != NONE {
                stack.push((n.back, false));
            }
            stack.push((i, true));
            if n.front != NONE {
                stack.push((n.front, false));
            }
        }
        rank
    }
}

/// The part of the line n·x + m = 0 inside the convex region {x : nᵢ·x + mᵢ ≥ 0 for all i}.
fn clip_line(n: Vec2, m: f32, constraints: &[(Vec2, f32)]) -> Option<(Vec2, Vec2)> {
    let (p0, dir) = (-m * n, n.perp());
    let (mut t0, mut t1) = (f32::NEG_INFINITY, f32::INFINITY);
    for &(cn, cm) in constraints {
        // cn·(p0 + t dir) + cm ≥ 0.
        let (a, b) = (cn.dot(p0) + cm, cn.dot(dir));
        if b.abs() < 1e-12 {
            if a < 0.0 {
                return None;
            }
        } else if b > 0.0 {
            t0 = t0.max(-a / b);
        } else {
            t1 = t1.min(-a / b);
        }
    }
    (t0 < t1 && t0.is_finite() && t1.is_finite()).then(|| (p0 + t0 * dir, p0 + t1 * dir))
}

/// A colour for tree depth `d` of `max`: a hue ramp from red (root) through green to blue.
fn depth_color(d: u32, max: u32) -> String {
    let h = if max <= 1 { 0.0 } else { 0.7 * (d.saturating_sub(1)) as f32 / (max - 1) as f32 };
    // HSV with s = 0.85, v = 0.8.
    let (s, v) = (0.85, 0.8);
    let hh = h * 6.0;
    let i = hh.floor() as i32;
    let f = hh - i as f32;
    let (p, q, t) = (v * (1.0 - s), v * (1.0 - s * f), v * (1.0 - s * (1.0 - f)));
    let (r, g, b) = match i {
        0 => (v, t, p),
        1 => (q, v, p),
        2 => (p, v, t),
        3 => (p, q, v),
        4 => (t, p, v),
        _ => (v, p, q),
    };
    let c = |x: f32| (x * 255.0).round().clamp(0.0, 255.0) as u8;
    format!("#{:02x}{:02x}{:02x}", c(r), c(g), c(b))
}

/// The index (into `frags`) of the segment whose line partitions this node (as
/// [`super::bsp`]'s choice).
fn choose_line(frags: &[SegmentFragment], lines: &[(Vec2, f32)], settings: &BspSettings, node: u32, eps: f32) -> usize {
    let k = frags.len();
    if settings.choice == PartitionChoice::FirstPolygon || k == 1 {
        return 0;
    }
    let wanted = settings.candidates.max(1) as usize;
    let pick = |rng: &mut Rng| ((rng.next_u32() as u64 * k as u64) >> 32) as usize;
    let candidates: Vec<usize> = if k <= wanted {
        (0..k).collect()
    } else {
        let mut rng = Rng::new(&[settings.seed, node as u64, 0xB5B]);
        (0..wanted).map(|_| pick(&mut rng)).collect()
    };
    let sample: Vec<&SegmentFragment> = if k <= COUNT_SAMPLE {
        frags.iter().collect()
    } else {
        let mut rng = Rng::new(&[settings.seed, node as u64, 0xC0C]);
        (0..COUNT_SAMPLE).map(|_| &frags[pick(&mut rng)]).collect()
    };
    let mut best = (f32::INFINITY, candidates[0]);
    for &c in &candidates {
        let (n, m) = lines[frags[c].source as usize];
        let (mut crossing, mut front, mut back) = (0u32, 0u32, 0u32);
        for f in &sample {
            match classify(n.dot(f.a) + m, n.dot(f.b) + m, eps) {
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

/// Parses a segment file (format in the module docs); `path` names the file in errors.
///
/// # Errors
/// [`Error::Parse`] naming the line: not four numbers, a non-finite number, or a zero-length
/// segment.
pub fn parse_segments(text: &str, path: &Path) -> Result<Vec<Segment>> {
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let body = line.split('#').next().unwrap_or("").trim();
        if body.is_empty() {
            continue;
        }
        let loc = || FileLoc::line(path, k + 1);
        let fields: Vec<&str> = body.split_whitespace().collect();
        if fields.len() != 4 {
            return Err(Error::parse(loc(), format!("expected 4 numbers `x0 y0 x1 y1`, found {}", fields.len())));
        }
        let mut v = [0.0f32; 4];
        for (slot, f) in v.iter_mut().zip(&fields) {
            *slot = f.parse::<f32>().map_err(|_| Error::parse(loc(), format!("`{f}` is not a number")))?;
            if !slot.is_finite() {
                return Err(Error::parse(loc(), format!("`{f}` is not a finite number")));
            }
        }
        let s = Segment { a: Vec2::new(v[0], v[1]), b: Vec2::new(v[2], v[3]) };
        if s.a == s.b {
            return Err(Error::parse(loc(), "the segment has zero length (it defines no line)"));
        }
        out.push(s);
    }
    Ok(out)
}

/// Reads a segment file (format in the module docs).
///
/// # Errors
/// [`Error::Io`] when the file cannot be read; the errors of `parse_segments`.
pub fn read_segments(path: &Path) -> Result<Vec<Segment>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_segments(&text, path)
}

/// `n` random segments, deterministic for `seed`: midpoints uniform in [0, 100]², directions
/// uniform, lengths uniform in [5, 25].
pub fn random_segments(n: usize, seed: u64) -> Vec<Segment> {
    let mut rng = Rng::new(&[seed, 0x5E6]);
    (0..n)
        .map(|_| {
            let c = Vec2::new(rng.next_f32(), rng.next_f32()) * 100.0;
            let angle = rng.next_f32() * std::f32::consts::TAU;
            let half = 0.5 * (5.0 + 20.0 * rng.next_f32());
            let d = Vec2::from_angle(angle) * half;
            Segment { a: c - d, b: c + d }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(x0: f32, y0: f32, x1: f32, y1: f32) -> Segment {
        Segment { a: Vec2::new(x0, y0), b: Vec2::new(x1, y1) }
    }

    #[test]
    fn front_is_the_left_side_and_crossing_segments_split() {
        // Root: the x axis pointing +x, so +y is in front; the vertical segment crosses it.
        let s = [seg(-1.0, 0.0, 1.0, 0.0), seg(0.0, -1.0, 0.0, 1.0)];
        let tree = Bsp2dTree::build(&s, &BspSettings { choice: PartitionChoice::FirstPolygon, ..Default::default() });
        assert_eq!(tree.stats().splits, 1);
        assert_eq!(tree.stats().nodes, 3);
        let order = tree.back_to_front(Vec2::new(0.5, 5.0));
        // Viewer above (front): the lower piece, the root, the upper piece.
        assert_eq!(order.len(), 3);
        assert!(order[0].source == 1 && order[0].a.y + order[0].b.y < 0.0);
        assert_eq!(order[1].source, 0);
        assert!(order[2].source == 1 && order[2].a.y + order[2].b.y > 0.0);
        // Pieces keep the orientation of their source.
        assert!(tree.fragments().iter().filter(|f| f.source == 1).all(|f| f.b.y > f.a.y));
    }

    #[test]
    fn parse_reports_the_line() {
        let p = Path::new("segs.txt");
        let ok = parse_segments("# c\n0 0 1 0\n\n  1 1 2 2 # tail\n", p).unwrap();
        assert_eq!(ok, vec![seg(0.0, 0.0, 1.0, 0.0), seg(1.0, 1.0, 2.0, 2.0)]);
        let e = parse_segments("0 0 1 0\n0 0 1\n", p).unwrap_err().to_string();
        assert!(e.contains("segs.txt:2") && e.contains("4 numbers"), "{e}");
        let e = parse_segments("0 0 x 0\n", p).unwrap_err().to_string();
        assert!(e.contains("segs.txt:1") && e.contains("`x`"), "{e}");
        let e = parse_segments("1 1 1 1\n", p).unwrap_err().to_string();
        assert!(e.contains("zero length"), "{e}");
        let e = parse_segments("0 0 inf 1\n", p).unwrap_err().to_string();
        assert!(e.contains("finite"), "{e}");
    }

    #[test]
    fn clip_line_to_a_box() {
        let bx = [(Vec2::X, 0.0), (-Vec2::X, 10.0), (Vec2::Y, 0.0), (-Vec2::Y, 10.0)];
        // The line y = 5.
        let (p, q) = clip_line(Vec2::Y, -5.0, &bx).unwrap();
        let (lo, hi) = (p.x.min(q.x), p.x.max(q.x));
        assert!((lo - 0.0).abs() < 1e-4 && (hi - 10.0).abs() < 1e-4 && (p.y - 5.0).abs() < 1e-4);
        assert!(clip_line(Vec2::Y, -20.0, &bx).is_none());
    }

    #[test]
    fn random_segments_are_deterministic() {
        assert_eq!(random_segments(10, 3), random_segments(10, 3));
        assert_ne!(random_segments(10, 3), random_segments(10, 4));
        assert!(random_segments(50, 1).iter().all(|s| (5.0..=25.01).contains(&(s.b - s.a).length())));
    }
}
