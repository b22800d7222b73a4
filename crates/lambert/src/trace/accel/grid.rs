//! The uniform grid (spatial subdivision) with 3D-DDA traversal (Amanatides and Woo, "A Fast
//! Voxel Traversal Algorithm for Ray Tracing", 1987).
//!
//! Resolution heuristic: with N primitives in a world box of volume V, cells are cubes of side
//! s = ∛(V / (λ·N)), λ = [`DENSITY`] cells per primitive, so each axis gets
//! `ceil(extent / s)` cells (at least 1, at most [`MAX_RES`]); flat axes are padded first.
//! Every primitive is listed in every cell its box overlaps (its box grown by a small
//! margin, so rounding never drops a cell it touches), stored as one index array with
//! per-cell offsets.
//!
//! Traversal: the entry point into the grid gives the first cell; per axis the distance to
//! the next cell boundary and the distance between boundaries step the ray cell by cell in
//! order. A closest hit found in a cell ends the walk once it lies before the cell's exit
//! distance. Mailboxing: a primitive overlapping several cells is tested once per ray,
//! remembered in a small per-ray hash set of [`MAILBOX`] slots (a local array, so the grid is
//! shared between threads freely).

use super::TraversalStats;
use crate::geometry::{Aabb, Ray};
use crate::math::Vec3;

/// Cells per primitive (λ of the resolution heuristic).
pub const DENSITY: f32 = 2.0;
/// The most cells along an axis.
pub const MAX_RES: u32 = 512;
/// Slots of the per-ray mailbox (a power of two).
pub const MAILBOX: usize = 64;

/// A uniform grid over primitives known by their boxes.
#[derive(Clone, Debug, Default)]
pub struct Grid {
    lo: Vec3,
    hi: Vec3,
    cell: Vec3,
    inv_cell: Vec3,
    res: [u32; 3],
    /// Cell c lists `items[starts[c] .. starts[c + 1]]`.
    starts: Vec<u32>,
    items: Vec<u32>,
}

/// The per-ray mailbox: an open-addressed set of the primitive ids tested so far. When it is
/// three quarters full it is cleared (a primitive may then be tested again: slower, never wrong).
struct Mailbox {
    ids: [u32; MAILBOX],
    len: usize,
}

impl Mailbox {
    #[inline]
    fn new() -> Self {
        Self { ids: [u32::MAX; MAILBOX], len: 0 }
    }

    /// True when `prim` was already tested; otherwise remembers it.
    #[inline]
    fn seen(&mut self, prim: u32) -> bool {
        if self.len >= MAILBOX * 3 / 4 {
            *self = Self::new();
        }
        let mut h = (prim.wrapping_mul(0x9E37_79B1) >> 26) as usize % MAILBOX;
        loop {
            let slot = self.ids[h];
            if slot == prim {
                return true;
            }
            if slot == u32::MAX {
                self.ids[h] = prim;
                self.len += 1;
                return false;
            }
            h = (h + 1) % MAILBOX;
        }
    }
}

impl Grid {
    /// Builds the grid over `bounds` (empty and non-finite boxes are left out).
    pub fn build(bounds: &[Aabb]) -> Self {
        let valid = |b: &Aabb| !b.is_empty() && b.min.is_finite() && b.max.is_finite();
        let world = bounds.iter().filter(|b| valid(b)).fold(Aabb::EMPTY, |a, b| a.union(*b));
        let n = bounds.iter().filter(|b| valid(b)).count();
        if n == 0 {
            return Self::default();
        }
        // Pad flat or tiny axes so every cell has a positive size.
        let ext0 = world.extent();
        let pad = (ext0.max_element() * 1e-3).max(1e-6);
        let ext = ext0.max(Vec3::splat(pad));
        let lo = world.center() - ext * 0.5 * (1.0 + 1e-5);
        let hi = world.center() + ext * 0.5 * (1.0 + 1e-5);
        let ext = hi - lo;
        let side = (ext.x * ext.y * ext.z / (DENSITY * n as f32)).cbrt();
        let res = ext.to_array().map(|e| ((e / side).ceil() as u32).clamp(1, MAX_RES));
        let cell = ext / Vec3::new(res[0] as f32, res[1] as f32, res[2] as f32);
        let mut g = Self { lo, hi, cell, inv_cell: cell.recip(), res, starts: Vec::new(), items: Vec::new() };
        let ncells = res.iter().map(|&r| r as usize).product::<usize>();
        let mut counts = vec![0u32; ncells + 1];
        for b in bounds.iter().filter(|b| valid(b)) {
            let (c0, c1) = g.cell_range(b);
            for z in c0[2]..=c1[2] {
                for y in c0[1]..=c1[1] {
                    for x in c0[0]..=c1[0] {
                        counts[g.index([x, y, z])] += 1;
                    }
                }
            }
        }
        let mut sum = 0u32;
        for c in counts.iter_mut() {
            let k = *c;
            *c = sum;
            sum += k;
        }
        let mut fill = counts.clone();
        let mut items = vec![0u32; sum as usize];
        for (i, b) in bounds.iter().enumerate().filter(|(_, b)| valid(b)) {
            let (c0, c1) = g.cell_range(b);
            for z in c0[2]..=c1[2] {
                for y in c0[1]..=c1[1] {
                    for x in c0[0]..=c1[0] {
                        let c = g.index([x, y, z]);
                        items[fill[c] as usize] = i as u32;
                        fill[c] += 1;
                    }
                }
            }
        }
        g.starts = counts;
        g.items = items;
        g
    }

    /// Cells per axis.
    #[cfg(test)]
    pub fn resolution(&self) -> [u32; 3] {
        self.res
    }

    /// Heap bytes.
    pub fn memory_bytes(&self) -> usize {
        (self.starts.capacity() + self.items.capacity()) * 4
    }

    #[inline]
    fn index(&self, c: [u32; 3]) -> usize {
        (c[2] as usize * self.res[1] as usize + c[1] as usize) * self.res[0] as usize + c[0] as usize
    }

    fn cell_of(&self, p: Vec3) -> [u32; 3] {
        let f = (p - self.lo) * self.inv_cell;
        [0, 1, 2].map(|a| (f[a].max(0.0) as u32).min(self.res[a] - 1))
    }

    fn cell_range(&self, b: &Aabb) -> ([u32; 3], [u32; 3]) {
        let margin = self.cell * 1e-4;
        (self.cell_of(b.min - margin), self.cell_of(b.max + margin))
    }

    /// Walks the cells the ray crosses within (tmin, tmax) in order; `visit(cell_items, exit_t)`
    /// returns false to stop.
    #[inline]
    fn walk(
        &self,
        ray: &Ray,
        tmin: f32,
        tmax: f32,
        stats: &mut TraversalStats,
        mut visit: impl FnMut(&[u32], f32) -> bool,
    ) {
        let (o, d) = (ray.origin, ray.dir);
        // A ray from a non-finite point (a hit on a triangle near f32's range) or along a
        // non-finite direction crosses no cell it could be walked through.
        if self.items.is_empty() || !o.is_finite() || !d.is_finite() {
            return;
        }
        // Clip to the grid box.
        let (mut t0, mut t1) = (tmin, tmax);
        for a in 0..3 {
            let inv = 1.0 / d[a];
            let (mut n, mut f) = ((self.lo[a] - o[a]) * inv, (self.hi[a] - o[a]) * inv);
            if n > f {
                std::mem::swap(&mut n, &mut f);
            }
            // NaN (d = 0 with o on a plane) keeps the interval.
            if n > t0 {
                t0 = n;
            }
            if f < t1 {
                t1 = f;
            }
        }
        if t0 > t1 * (1.0 + 1e-6) {
            return;
        }
        let mut cell = self.cell_of(ray.at(t0));
        let mut step = [0i32; 3];
        let mut next = [f32::INFINITY; 3];
        let mut delta = [f32::INFINITY; 3];
        for a in 0..3 {
            if d[a] > 0.0 {
                step[a] = 1;
                next[a] = (self.lo[a] + (cell[a] + 1) as f32 * self.cell[a] - o[a]) / d[a];
                delta[a] = self.cell[a] / d[a];
            } else if d[a] < 0.0 {
                step[a] = -1;
                next[a] = (self.lo[a] + cell[a] as f32 * self.cell[a] - o[a]) / d[a];
                delta[a] = -self.cell[a] / d[a];
            }
        }
        let mut visited = 0u64;
        loop {
            visited += 1;
            let c = self.index(cell);
            let exit = next[0].min(next[1]).min(next[2]);
            let items = &self.items[self.starts[c] as usize..self.starts[c + 1] as usize];
            if !visit(items, exit) {
                break;
            }
            let a = if next[0] <= next[1] && next[0] <= next[2] {
                0
            } else if next[1] <= next[2] {
                1
            } else {
                2
            };
            // Past the end, or no axis left to step along (every boundary at infinity: the
            // walk could never leave the cell).
            if next[a] > t1 || next[a].is_nan() || step[a] == 0 {
                break;
            }
            let nc = cell[a] as i32 + step[a];
            if nc < 0 || nc >= self.res[a] as i32 {
                break;
            }
            cell[a] = nc as u32;
            next[a] += delta[a];
        }
        stats.nodes_visited += visited;
    }

    /// Closest hit: `hit(prim, t_max_so_far)` returns a distance below `t_max_so_far`.
    pub fn intersect(
        &self,
        ray: &Ray,
        tmin: f32,
        tmax: f32,
        stats: &mut TraversalStats,
        mut hit: impl FnMut(u32, f32) -> Option<f32>,
    ) -> Option<(u32, f32)> {
        let mut best: Option<(u32, f32)> = None;
        let mut t_far = tmax;
        let mut mail = Mailbox::new();
        let mut tested = 0u64;
        self.walk(ray, tmin, tmax, stats, |items, exit| {
            for &p in items {
                if mail.seen(p) {
                    continue;
                }
                tested += 1;
                if let Some(t) = hit(p, t_far) {
                    if t > tmin && t < t_far {
                        t_far = t;
                        best = Some((p, t));
                    }
                }
            }
            // Done when the best hit lies in this cell.
            best.is_none_or(|(_, t)| t > exit)
        });
        stats.prims_tested += tested;
        best
    }

    /// Any hit, stopping at the first.
    pub fn occluded(
        &self,
        ray: &Ray,
        tmin: f32,
        tmax: f32,
        stats: &mut TraversalStats,
        mut hit: impl FnMut(u32) -> bool,
    ) -> bool {
        let mut found = false;
        let mut mail = Mailbox::new();
        let mut tested = 0u64;
        self.walk(ray, tmin, tmax, stats, |items, _| {
            for &p in items {
                if mail.seen(p) {
                    continue;
                }
                tested += 1;
                if hit(p) {
                    found = true;
                    return false;
                }
            }
            true
        });
        stats.prims_tested += tested;
        found
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolution_follows_the_cube_root_heuristic() {
        let boxes: Vec<Aabb> = (0..1000)
            .map(|i| {
                let c = Vec3::new((i % 10) as f32, (i / 10 % 10) as f32, (i / 100) as f32);
                Aabb { min: c, max: c + 0.5 }
            })
            .collect();
        let g = Grid::build(&boxes);
        // Extent ≈ 9.5³ and 2000 cells: side ≈ 0.75, so 13 cells per axis.
        assert_eq!(g.resolution(), [13, 13, 13]);
        // Each unit box spans one or two cells per axis.
        assert!(g.items.len() >= 1000 && g.items.len() <= 8000);
    }

    #[test]
    fn walk_visits_cells_in_order_and_mailboxes() {
        let boxes = vec![Aabb { min: Vec3::ZERO, max: Vec3::new(10.0, 1.0, 1.0) }; 1]
            .into_iter()
            .chain((0..20).map(|i| Aabb {
                min: Vec3::new(i as f32 * 0.5, 0.0, 0.0),
                max: Vec3::new(i as f32 * 0.5 + 0.1, 1.0, 1.0),
            }))
            .collect::<Vec<_>>();
        let g = Grid::build(&boxes);
        let ray = Ray::new(Vec3::new(-1.0, 0.5, 0.5), Vec3::X);
        let mut order = Vec::new();
        let mut stats = TraversalStats::default();
        let got = g.intersect(&ray, 0.0, f32::INFINITY, &mut stats, |p, _| {
            order.push(p);
            None
        });
        assert!(got.is_none());
        // The long box 0 is tested once despite spanning every cell; the others in x order.
        assert_eq!(order.iter().filter(|&&p| p == 0).count(), 1);
        let rest: Vec<u32> = order.iter().copied().filter(|&p| p != 0).collect();
        assert_eq!(rest, (1..=20).collect::<Vec<u32>>());
    }
}
