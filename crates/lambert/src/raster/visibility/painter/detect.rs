//! The overlap detector's driver and its report: the usable triangles and the tolerances'
//! scales, the pairs sharing a cell of the screen grid ([`super::grid`]) compared once each
//! ([`super::overlap`]) within the caps ([`MAX_PAIR_TESTS`], [`MAX_PAIR_VISITS`]), and the
//! cycles of the resulting "must be drawn before" graph ([`super::scc`]).

use super::grid::ScreenGrid;
use super::overlap::{Pair, PairOrder, Prepared, Viewer};
use super::scc::cycles;
use super::{DEPTH_EPSILON_REL, MAX_PAIR_TESTS, MAX_PAIR_VISITS, SCREEN_EPSILON_REL};
use crate::math::{Vec2, Vec3};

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
    /// True when the search stopped at `MAX_PAIR_TESTS` or `MAX_PAIR_VISITS`: the lists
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

/// Detects pairs whose depth order cannot be decided (the notes' "cyclical overlap and
/// interpenetration") among triangles given in eye space (camera at the origin looking down
/// −z) with their screen-space projections: overlapping screen extents + neither triangle
/// wholly behind the other's plane (Newell's tests), interpenetration (triangle–triangle
/// intersection), and cycles in the "must be drawn before" graph (Tarjan SCC). A screen grid
/// avoids O(n²) on large meshes and the work is capped at `MAX_PAIR_TESTS` (see the module
/// docs). `screen_tris` must have one entry per `eye_tris` entry; extra entries of the longer
/// slice are ignored.
pub fn detect_overlaps(eye_tris: &[[Vec3; 3]], screen_tris: &[[Vec2; 3]]) -> OverlapReport {
    detect_overlaps_for(eye_tris, screen_tris, Viewer::Perspective)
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
    let ScreenGrid { cells, lists: grid, ranges } = ScreenGrid::new(&prepared, slo, shi);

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

#[cfg(test)]
mod tests {
    use super::*;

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
}
