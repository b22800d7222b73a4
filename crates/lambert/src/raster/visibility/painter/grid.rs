//! The screen grid of the overlap detector: a uniform grid over the screen extent of the
//! triangles, each triangle listed in every cell its screen bounding box covers, so that only
//! triangles sharing a cell are compared (about one cell per triangle, at most
//! [`MAX_GRID_CELLS_PER_AXIS`]² cells, coarser when big triangles would fill it with more than
//! [`MAX_ENTRIES_PER_TRIANGLE`] entries each).

use super::overlap::Prepared;
use super::{MAX_ENTRIES_PER_TRIANGLE, MAX_GRID_CELLS_PER_AXIS};
use crate::math::Vec2;

/// The triangles binned into the screen grid.
pub(super) struct ScreenGrid {
    /// Cells per axis.
    pub(super) cells: usize,
    /// The triangles whose screen bounding box covers each cell, row-major, in index order.
    pub(super) lists: Vec<Vec<u32>>,
    /// Per triangle, the cells [x, y] of its bounding box's low and high corners ([0, 0]
    /// twice for a triangle left out).
    pub(super) ranges: Vec<[[usize; 2]; 2]>,
}

impl ScreenGrid {
    /// Bins the usable triangles (`Some` in `prepared`) into a grid over the screen extent
    /// `slo ..= shi`.
    pub(super) fn new(prepared: &[Option<Prepared>], slo: Vec2, shi: Vec2) -> Self {
        let n = prepared.len();
        // About one cell per triangle, made coarser while the cell entries (triangles × cells
        // each covers) would exceed MAX_ENTRIES_PER_TRIANGLE per triangle (big, overlapping
        // triangles), so the grid's memory stays linear.
        let valid = prepared.iter().filter(|p| p.is_some()).count();
        let extent = (shi - slo).max(Vec2::splat(f32::MIN_POSITIVE));
        let entries = |cells: usize| -> f64 {
            let cell = extent / cells as f32;
            prepared
                .iter()
                .flatten()
                .map(|p| (((p.hi - p.lo) / cell).floor() + Vec2::ONE).element_product() as f64)
                .sum()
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
        Self { cells, lists: grid, ranges }
    }
}
