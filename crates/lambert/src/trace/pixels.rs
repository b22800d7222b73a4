//! The ray tracer's per-pixel accumulators, kept between the passes of a progressive render.
//!
//! Colour is filtered (filter importance sampling, [`crate::sampling::filter`]): a pixel is
//! Σ wᵢ Lᵢ / Σ wᵢ over its samples, with wᵢ = f/pdf of sample i's offset (1 for the box and
//! every other positive filter); a pixel whose weights sum to 0 is black. The other outputs
//! are unweighted: normals and albedo are the means over the samples, the traversal cost is
//! their sum, and depth, distances and ids are those of the sample nearest the pixel centre
//! (the first of equally near ones).
//!
//! `sample_count` is the number of samples, and `variance` is the variance of the pixel's
//! estimate, per RGB channel: s²/n, with s² = Σ(Xᵢ − X̄)²/(n − 1) the unbiased sample variance
//! of the samples' weighted colours Xᵢ = wᵢLᵢ (accumulated by Welford's update in f64), and 0
//! where n < 2. For the box filter Xᵢ = Lᵢ and s²/n is the variance of the mean colour; for
//! the others it is that of the unnormalised estimate Σ wᵢLᵢ/n, whose mean weight is 1.
//!
//! Samples are added in sample-index order whatever the passes are, so a pixel's sums, and
//! the image, are the same for one pass of n samples as for any split of 0..n into passes.

use crate::film::PixelSample;
use crate::math::Vec3;

/// The filtered colour sum of one pixel.
#[derive(Clone, Copy, Default)]
pub(super) struct ColorSum {
    /// Σ wᵢ Lᵢ.
    color: Vec3,
    /// Σ wᵢ.
    weight: f32,
}

impl ColorSum {
    #[inline]
    pub(super) fn add(&mut self, color: Vec3, weight: f32) {
        self.color += color * weight;
        self.weight += weight;
    }

    /// Σ wL / Σ w (as the colour sum times the reciprocal of the weight sum, which for unit
    /// weights is the plain mean the renderers have always computed, bit for bit).
    #[inline]
    pub(super) fn resolve(&self) -> Vec3 {
        if self.weight == 0.0 {
            return Vec3::ZERO;
        }
        self.color * (1.0 / self.weight)
    }
}

/// The sums of one pixel's outputs other than colour, and the sample nearest its centre.
#[derive(Clone, Copy, Default)]
pub(super) struct AovSum {
    n_world: Vec3,
    n_camera: Vec3,
    albedo: Vec3,
    cost: f32,
    count: u32,
    /// Welford's running mean and sum of squared deviations of wL, per channel.
    mean: [f64; 3],
    m2: [f64; 3],
    /// The nearest sample so far and its squared distance from the centre (sample grid units).
    rep: Option<(i64, PixelSample)>,
}

impl AovSum {
    /// Adds sample `smp` of weight `weight` whose squared distance from the pixel centre is
    /// `centre_distance`.
    #[inline]
    pub(super) fn add(&mut self, smp: &PixelSample, weight: f32, centre_distance: i64) {
        self.n_world += smp.n_world;
        self.n_camera += smp.n_camera;
        self.albedo += smp.albedo;
        self.cost += smp.traversal_cost;
        self.count += 1;
        let x = smp.color * weight;
        let n = f64::from(self.count);
        for (c, v) in [x.x, x.y, x.z].into_iter().enumerate() {
            let d = f64::from(v) - self.mean[c];
            self.mean[c] += d / n;
            self.m2[c] += d * (f64::from(v) - self.mean[c]);
        }
        if self.rep.is_none_or(|(d, _)| centre_distance < d) {
            self.rep = Some((centre_distance, *smp));
        }
    }

    /// The pixel's AOV record, its colour being `color`.
    pub(super) fn resolve(&self, color: Vec3) -> PixelSample {
        let inv = 1.0 / self.count.max(1) as f32;
        let mut s = self.rep.map_or_else(|| PixelSample::background(Vec3::ZERO), |(_, s)| s);
        s.color = color;
        s.n_world = self.n_world * inv;
        s.n_camera = self.n_camera * inv;
        s.albedo = self.albedo * inv;
        s.traversal_cost = self.cost;
        s.sample_count = self.count as f32;
        s.variance = if self.count < 2 {
            Vec3::ZERO
        } else {
            let n = f64::from(self.count);
            let v = self.m2.map(|m2| (m2 / (n - 1.0) / n) as f32);
            Vec3::from_array(v)
        };
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welford_matches_the_two_pass_variance() {
        let xs = [0.3f32, 1.7, 0.2, 5.0, 2.5, 0.0, 0.9];
        let mut a = AovSum::default();
        for (i, &x) in xs.iter().enumerate() {
            a.add(&PixelSample::background(Vec3::splat(x)), 1.0, i as i64);
        }
        let n = xs.len() as f64;
        let mean = xs.iter().map(|&x| f64::from(x)).sum::<f64>() / n;
        let s2 = xs.iter().map(|&x| (f64::from(x) - mean).powi(2)).sum::<f64>() / (n - 1.0);
        let r = a.resolve(Vec3::ZERO);
        assert!((f64::from(r.variance.x) - s2 / n).abs() < 1e-6, "{} vs {}", r.variance.x, s2 / n);
        assert_eq!(r.sample_count, 7.0);
        let mut one = AovSum::default();
        one.add(&PixelSample::background(Vec3::ONE), 1.0, 0);
        assert_eq!(one.resolve(Vec3::ONE).variance, Vec3::ZERO);
    }

    #[test]
    fn unit_weights_give_the_plain_mean_and_zero_weights_black() {
        let mut c = ColorSum::default();
        let xs = [Vec3::new(0.1, 0.2, 0.3), Vec3::new(0.7, 0.0, 1.0), Vec3::splat(0.33)];
        for x in xs {
            c.add(x, 1.0);
        }
        assert_eq!(c.resolve(), (xs[0] + xs[1] + xs[2]) * (1.0 / 3.0));
        assert_eq!(ColorSum::default().resolve(), Vec3::ZERO);
    }
}
