//! The brute-force "accelerator": every primitive is tested against every ray. The reference
//! the other structures are tested against, and the fastest choice for a handful of objects.

use super::TraversalStats;

/// A list of `count` primitives, tested in index order.
#[derive(Clone, Debug, Default)]
pub struct List {
    count: u32,
}

impl List {
    /// A list of primitives 0 .. `count`.
    pub fn new(count: usize) -> Self {
        Self { count: u32::try_from(count).unwrap_or(u32::MAX) }
    }

    /// The number of primitives.
    pub fn len(&self) -> usize {
        self.count as usize
    }

    /// Closest hit: `hit(prim, t_max_so_far)` returns a distance below `t_max_so_far`.
    #[inline]
    pub fn intersect(
        &self,
        tmin: f32,
        tmax: f32,
        stats: &mut TraversalStats,
        mut hit: impl FnMut(u32, f32) -> Option<f32>,
    ) -> Option<(u32, f32)> {
        let mut best = None;
        let mut t_far = tmax;
        stats.prims_tested += self.count as u64;
        for prim in 0..self.count {
            if let Some(t) = hit(prim, t_far) {
                if t > tmin && t < t_far {
                    t_far = t;
                    best = Some((prim, t));
                }
            }
        }
        best
    }

    /// Any hit, stopping at the first.
    #[inline]
    pub fn occluded(&self, stats: &mut TraversalStats, mut hit: impl FnMut(u32) -> bool) -> bool {
        for prim in 0..self.count {
            stats.prims_tested += 1;
            if hit(prim) {
                return true;
            }
        }
        false
    }
}
