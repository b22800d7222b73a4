//! k-DOP (discrete oriented polytope, "slabs"): the intersection of slabs
//! lo_i ≤ n_i·x ≤ hi_i for a fixed set of directions n_i. With the 3 axes and the 4 cube
//! diagonals (7 directions, a 14-DOP, as Kay and Kajiya's slabs) it is much tighter than a
//! box for diagonal objects. The ray test narrows [t0, t1] slab by slab (Kay–Kajiya).

use super::{pad, slab};
use crate::geometry::Ray;
use crate::math::Vec3;

/// Number of slab directions.
pub const KDOP_DIRECTIONS: usize = 7;

/// The slab directions (unnormalized; the bounds are in the same units).
pub const DIRECTIONS: [Vec3; KDOP_DIRECTIONS] = [
    Vec3::X,
    Vec3::Y,
    Vec3::Z,
    Vec3::new(1.0, 1.0, 1.0),
    Vec3::new(1.0, 1.0, -1.0),
    Vec3::new(1.0, -1.0, 1.0),
    Vec3::new(-1.0, 1.0, 1.0),
];

/// A 14-DOP (padded).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kdop {
    /// Minimum of n_i·x over the points.
    pub lo: [f32; KDOP_DIRECTIONS],
    /// Maximum of n_i·x.
    pub hi: [f32; KDOP_DIRECTIONS],
}

impl Kdop {
    /// The k-DOP around `points` (non-empty).
    pub fn from_points(points: &[Vec3]) -> Self {
        let mut lo = [f32::INFINITY; KDOP_DIRECTIONS];
        let mut hi = [f32::NEG_INFINITY; KDOP_DIRECTIONS];
        for p in points {
            for (k, n) in DIRECTIONS.iter().enumerate() {
                let d = n.dot(*p);
                lo[k] = lo[k].min(d);
                hi[k] = hi[k].max(d);
            }
        }
        for k in 0..KDOP_DIRECTIONS {
            let p = pad((hi[k] - lo[k]) + lo[k].abs().max(hi[k].abs())) * 3.0;
            lo[k] -= p;
            hi[k] += p;
        }
        Self { lo, hi }
    }

    /// Whether `p` is inside.
    pub fn contains(&self, p: Vec3) -> bool {
        DIRECTIONS.iter().enumerate().all(|(k, n)| {
            let d = n.dot(p);
            d >= self.lo[k] && d <= self.hi[k]
        })
    }

    /// Whether the ray may hit the inside for t in (tmin, tmax).
    #[inline]
    pub fn hit(&self, ray: &Ray, tmin: f32, tmax: f32) -> bool {
        let (mut t0, mut t1) = (tmin, tmax);
        DIRECTIONS.iter().enumerate().all(|(k, n)| slab(*n, self.lo[k], self.hi[k], ray, &mut t0, &mut t1))
    }
}
