//! Oriented bounding box: the box aligned with the principal axes of the points (the
//! eigenvectors of their covariance matrix, by cyclic Jacobi rotations), extended to the
//! points' extreme projections on each axis. The ray test is three slabs along those axes.

use super::{pad, slab};
use crate::geometry::Ray;
use crate::math::{Mat3, Vec3};

/// An oriented box: lo_k ≤ axis_k·x ≤ hi_k (padded).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obb {
    /// Orthonormal axes.
    pub axes: [Vec3; 3],
    /// Minimum projection on each axis.
    pub lo: Vec3,
    /// Maximum projection on each axis.
    pub hi: Vec3,
}

/// Eigenvectors (columns) of a symmetric 3×3 matrix by cyclic Jacobi rotations.
#[allow(clippy::needless_range_loop)] // rows and columns p, q of the same matrix
pub fn symmetric_eigenvectors(m: Mat3) -> Mat3 {
    let mut a = [[0.0f64; 3]; 3];
    for (i, row) in a.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = m.col(j)[i] as f64;
        }
    }
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0f64]];
    for _sweep in 0..32 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        if off < 1e-30 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q].abs() < 1e-300 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in &mut v {
                let (vkp, vkq) = (row[p], row[q]);
                row[p] = c * vkp - s * vkq;
                row[q] = s * vkp + c * vkq;
            }
        }
    }
    let col = |j: usize| Vec3::new(v[0][j] as f32, v[1][j] as f32, v[2][j] as f32);
    Mat3::from_cols(col(0), col(1), col(2))
}

impl Obb {
    /// The PCA box around `points` (non-empty).
    pub fn from_points(points: &[Vec3]) -> Self {
        let n = points.len() as f32;
        let mean = points.iter().fold(Vec3::ZERO, |a, p| a + *p) / n;
        let mut cov = Mat3::ZERO;
        for p in points {
            let d = *p - mean;
            cov += Mat3::from_cols(d * d.x, d * d.y, d * d.z);
        }
        let e = symmetric_eigenvectors(cov * (1.0 / n));
        // Orthonormalize (Gram–Schmidt, then the cross product keeps it exactly right-handed).
        let a0 = e.x_axis.try_normalize().unwrap_or(Vec3::X);
        let a1 = (e.y_axis - a0 * a0.dot(e.y_axis)).try_normalize().unwrap_or_else(|| a0.any_orthonormal_vector());
        let a2 = a0.cross(a1);
        let axes = [a0, a1, a2];
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for p in points {
            for k in 0..3 {
                let d = axes[k].dot(*p);
                lo[k] = lo[k].min(d);
                hi[k] = hi[k].max(d);
            }
        }
        let p = pad((hi - lo).max_element() + lo.abs().max(hi.abs()).max_element()) * 3.0;
        Self { axes, lo: lo - p, hi: hi + p }
    }

    /// Whether `p` is inside.
    pub fn contains(&self, p: Vec3) -> bool {
        (0..3).all(|k| {
            let d = self.axes[k].dot(p);
            d >= self.lo[k] && d <= self.hi[k]
        })
    }

    /// Whether the ray may hit the inside for t in (tmin, tmax).
    #[inline]
    pub fn hit(&self, ray: &Ray, tmin: f32, tmax: f32) -> bool {
        let (mut t0, mut t1) = (tmin, tmax);
        (0..3).all(|k| slab(self.axes[k], self.lo[k], self.hi[k], ray, &mut t0, &mut t1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_diagonalizes() {
        let m = Mat3::from_cols(Vec3::new(4.0, 1.0, 0.5), Vec3::new(1.0, 3.0, 0.2), Vec3::new(0.5, 0.2, 1.0));
        let v = symmetric_eigenvectors(m);
        let d = v.transpose() * m * v;
        for i in 0..3 {
            for j in 0..3 {
                if i != j {
                    assert!(d.col(j)[i].abs() < 1e-5, "{d}");
                }
            }
        }
    }

    #[test]
    fn a_rotated_box_is_tight() {
        let r = Mat3::from_axis_angle(Vec3::new(1.0, 2.0, 3.0).normalize(), 0.8);
        let pts: Vec<Vec3> = (0..8)
            .map(|i| {
                r * Vec3::new(
                    if i & 1 == 0 { -3.0 } else { 3.0 },
                    if i & 2 == 0 { -1.0 } else { 1.0 },
                    if i & 4 == 0 { -0.2 } else { 0.2 },
                )
            })
            .collect();
        let obb = Obb::from_points(&pts);
        let vol = (obb.hi - obb.lo).x * (obb.hi - obb.lo).y * (obb.hi - obb.lo).z;
        assert!((vol - 6.0 * 2.0 * 0.4).abs() < 0.01, "{vol}");
    }
}
