//! The surface area heuristic split of one node of the build ([`super`]): the primitive
//! centroids (or an evenly spaced sample of them) binned along each axis, every bin boundary
//! scored in one sweep per axis, and the node's primitives partitioned in place at the best
//! plane.

use super::{leaf_cost, Ctx, PrimRef, Split, MAX_LEAF, SAMPLE, SAMPLE_MIN};
use crate::math::Vec3A;
use crate::trace::accel::node::Bx;

#[derive(Clone, Copy)]
struct Bin {
    bounds: Bx,
    count: u32,
}

/// The bin of centroid `c` along each axis: ⌊(c − lo)·scale⌋ clamped to 0 ..= NB − 1. The
/// integer is read from the mantissa of k + 2²³ (exact for 0 ≤ k < 2²³), four lanes at once,
/// instead of three saturating float-to-int conversions.
#[inline(always)]
fn bin_index<const NB: usize>(c: Vec3A, lo: Vec3A, scale: Vec3A) -> [usize; 3] {
    const TWO_23: f32 = 8_388_608.0;
    let k = ((c - lo) * scale).max(Vec3A::ZERO).floor().min(Vec3A::splat(NB as f32 - 1.0)) + TWO_23;
    k.to_array().map(|v| (v.to_bits() & 0x7f_ffff) as usize)
}

/// Bins per axis, over three axes.
type Bins<const NB: usize> = [[Bin; NB]; 3];

/// Bins the centroids of `refs` (bin k along an axis holds (c − lo)·scale in [k, k + 1)).
fn bin_all<'a, const NB: usize>(refs: impl Iterator<Item = &'a PrimRef>, lo: Vec3A, scale: Vec3A) -> Bins<NB> {
    let mut bins = [[Bin { bounds: Bx::EMPTY, count: 0 }; NB]; 3];
    for r in refs {
        let k = bin_index::<NB>(r.centroid(), lo, scale);
        let b = r.bx();
        for (axis, k) in k.into_iter().enumerate() {
            let bin = &mut bins[axis][k];
            bin.bounds = bin.bounds.union(b);
            bin.count += 1;
        }
    }
    bins
}

impl Ctx {
    /// Bins, scores every plane, partitions `idx` at the best; returns the split position, or
    /// `None` when a leaf is cheaper (the caller decides if the size allows one).
    pub(super) fn sah_split<const NB: usize>(&self, idx: &mut [PrimRef], bounds: &Bx, cb: &Bx) -> Option<Split> {
        let n = idx.len();
        let ext = cb.hi - cb.lo;
        let scale = Vec3A::select(ext.cmpgt(Vec3A::ZERO), Vec3A::splat(NB as f32 * (1.0 - 1e-6)) / ext, Vec3A::ZERO);
        // Big nodes bin an evenly spaced sample: the plane is chosen from it, and the
        // partition below computes both sides' exact boxes.
        let stride = if n >= SAMPLE_MIN { n / SAMPLE } else { 1 };
        let binned = n.div_ceil(stride);
        let bins = bin_all::<NB>(idx.iter().step_by(stride), cb.lo, scale);
        // Sweep: right-to-left suffix areas, then left-to-right.
        let mut best = (f32::INFINITY, 0usize, 0usize);
        for (axis, bins) in bins.iter().enumerate() {
            if ext[axis] <= 0.0 {
                continue;
            }
            let mut right_cost = [0.0f32; NB];
            let (mut rb, mut rn) = (Bx::EMPTY, 0u32);
            for k in (1..NB).rev() {
                rb = rb.union(bins[k].bounds);
                rn += bins[k].count;
                right_cost[k] = rb.half_area() * leaf_cost(rn as usize);
            }
            let (mut lb, mut ln) = (Bx::EMPTY, 0u32);
            for k in 0..NB - 1 {
                lb = lb.union(bins[k].bounds);
                ln += bins[k].count;
                if ln == 0 || ln as usize == binned {
                    continue;
                }
                let c = lb.half_area() * leaf_cost(ln as usize) + right_cost[k + 1];
                if c < best.0 {
                    best = (c, axis, k);
                }
            }
        }
        let area = bounds.half_area();
        let split_cost = if area > 0.0 { 1.0 + best.0 / area } else { f32::INFINITY };
        if !split_cost.is_finite() || (n <= MAX_LEAF && split_cost >= leaf_cost(n)) {
            return None;
        }
        let (_, axis, k) = best;
        // Partition in place, bin <= k to the left, growing both sides' centroid boxes (and,
        // when a sample was binned, their primitive boxes).
        let (mut lcb, mut rcb) = (Bx::EMPTY, Bx::EMPTY);
        let (mut i, mut j) = (0usize, n);
        // Bin ≤ k exactly when (c − lo)·scale < k + 1 on the axis (the floor is monotone):
        // one scalar test with the binning's own arithmetic.
        let (lo_a, scale_a, edge) = (cb.lo[axis], scale[axis], (k + 1) as f32);
        let left = |c: Vec3A| (c[axis] - lo_a) * scale_a < edge;
        let (lb, rb) = if stride == 1 {
            while i < j {
                let c = idx[i].centroid();
                if left(c) {
                    lcb.grow(c);
                    i += 1;
                } else {
                    rcb.grow(c);
                    j -= 1;
                    idx.swap(i, j);
                }
            }
            let side = |bins: &[Bin]| bins.iter().fold(Bx::EMPTY, |b, bin| b.union(bin.bounds));
            (side(&bins[axis][..=k]), side(&bins[axis][k + 1..]))
        } else {
            let (mut lb, mut rb) = (Bx::EMPTY, Bx::EMPTY);
            while i < j {
                let c = idx[i].centroid();
                if left(c) {
                    lcb.grow(c);
                    lb = lb.union(idx[i].bx());
                    i += 1;
                } else {
                    rcb.grow(c);
                    rb = rb.union(idx[i].bx());
                    j -= 1;
                    idx.swap(i, j);
                }
            }
            (lb, rb)
        };
        (i > 0 && i < n).then_some(Split { mid: i, left: (lb, lcb), right: (rb, rcb) })
    }
}
