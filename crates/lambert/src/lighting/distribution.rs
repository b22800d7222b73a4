//! Piecewise-constant distributions: choosing among lights by power, and the environment
//! map's rows and columns by luminance (pbrt's `PiecewiseConstant1D`, in the discrete form
//! the light choice needs and the continuous form the environment needs).

/// A distribution proportional to non-negative weights f₀ … fₙ₋₁ over n equal bins of
/// [0, 1) (or over the n indices).
#[derive(Clone, Debug, Default)]
pub struct Distribution1D {
    /// The weights (negative and non-finite ones are 0).
    func: Vec<f32>,
    /// cdf[i] = Σ_{j<i} f_j / Σ f, with cdf[n] = 1.
    cdf: Vec<f32>,
    /// Σ f.
    total: f64,
}

impl Distribution1D {
    /// The distribution of `weights`; all-zero (or empty) weights give the uniform
    /// distribution over them.
    pub fn new(weights: &[f32]) -> Self {
        let func: Vec<f32> = weights.iter().map(|&w| if w.is_finite() && w > 0.0 { w } else { 0.0 }).collect();
        let mut total: f64 = func.iter().map(|&w| w as f64).sum();
        let uniform = total <= 0.0;
        if uniform {
            total = func.len() as f64;
        }
        let mut cdf = Vec::with_capacity(func.len() + 1);
        let mut acc = 0.0f64;
        cdf.push(0.0);
        for &w in &func {
            acc += if uniform { 1.0 } else { w as f64 };
            cdf.push((acc / total) as f32);
        }
        if let Some(last) = cdf.last_mut() {
            *last = 1.0;
        }
        let func = if uniform { vec![1.0; func.len()] } else { func };
        Self { func, cdf, total }
    }

    /// The number of bins.
    pub fn len(&self) -> usize {
        self.func.len()
    }

    /// Whether there are no bins.
    pub fn is_empty(&self) -> bool {
        self.func.is_empty()
    }

    /// The sum of the weights (the bin count when they were all zero).
    pub fn total(&self) -> f64 {
        self.total
    }

    /// The probability of index `i`.
    #[inline]
    pub fn pmf(&self, i: usize) -> f32 {
        match self.func.get(i) {
            Some(&f) if self.total > 0.0 => (f as f64 / self.total) as f32,
            _ => 0.0,
        }
    }

    /// The index whose cdf interval holds `u` ∈ [0, 1), its probability, and `u` rescaled to
    /// [0, 1) within that interval (so one number can choose an index and then be reused).
    /// Bins of probability 0 are never chosen. `None` for an empty distribution.
    #[inline]
    pub fn sample_discrete(&self, u: f32) -> Option<(usize, f32, f32)> {
        if self.func.is_empty() {
            return None;
        }
        // The last i with cdf[i] ≤ u, among the bins.
        let n = self.func.len();
        let i = self.cdf[..n].partition_point(|&c| c <= u).saturating_sub(1);
        // Skip zero-probability bins that share the cdf value (possible only at their edges).
        let i = (i..n).find(|&k| self.func[k] > 0.0).unwrap_or(i);
        let (lo, hi) = (self.cdf[i], self.cdf[i + 1]);
        let rescaled = if hi > lo { ((u - lo) / (hi - lo)).clamp(0.0, 1.0 - f32::EPSILON / 2.0) } else { 0.5 };
        Some((i, self.pmf(i), rescaled))
    }

    /// A point x ∈ [0, 1) distributed with density f(x)/∫f (f constant on each of the n bins of
    /// width 1/n), its density, and its bin. `None` for an empty distribution.
    #[inline]
    pub fn sample_continuous(&self, u: f32) -> Option<(f32, f32, usize)> {
        let (i, pmf, du) = self.sample_discrete(u)?;
        let n = self.func.len() as f32;
        let x = ((i as f32 + du) / n).min(1.0 - f32::EPSILON / 2.0);
        Some((x, pmf * n, i))
    }

    /// The density of [`Distribution1D::sample_continuous`] at x ∈ [0, 1).
    #[inline]
    pub fn pdf_continuous(&self, x: f32) -> f32 {
        let n = self.func.len();
        if n == 0 {
            return 0.0;
        }
        let i = ((x * n as f32) as usize).min(n - 1);
        self.pmf(i) * n as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn discrete_frequencies_match_weights() {
        let d = Distribution1D::new(&[1.0, 0.0, 3.0, 4.0]);
        let mut counts = [0u32; 4];
        let n = 80_000;
        for k in 0..n {
            let (i, pmf, r) = d.sample_discrete((k as f32 + 0.5) / n as f32).unwrap();
            assert!((0.0..1.0).contains(&r));
            assert!((pmf - d.pmf(i)).abs() < 1e-7);
            counts[i] += 1;
        }
        assert_eq!(counts[1], 0, "a zero weight is never chosen");
        for (i, w) in [1.0, 0.0, 3.0, 4.0].into_iter().enumerate() {
            let f = counts[i] as f32 / n as f32;
            assert!((f - w / 8.0).abs() < 1e-3, "{i}: {f}");
        }
    }

    #[test]
    fn continuous_density_integrates_to_one_and_matches_samples() {
        let d = Distribution1D::new(&[0.5, 2.0, 0.0, 1.5]);
        let integral: f32 = (0..4000).map(|k| d.pdf_continuous((k as f32 + 0.5) / 4000.0) / 4000.0).sum();
        assert!((integral - 1.0).abs() < 1e-4);
        for k in 0..1000 {
            let (x, pdf, bin) = d.sample_continuous((k as f32 + 0.5) / 1000.0).unwrap();
            assert!((0.0..1.0).contains(&x));
            assert_eq!(bin, (x * 4.0) as usize);
            assert!((pdf - d.pdf_continuous(x)).abs() < 1e-5);
        }
    }

    #[test]
    fn all_zero_is_uniform_and_empty_is_none() {
        let d = Distribution1D::new(&[0.0, f32::NAN, -1.0]);
        assert!((d.pmf(1) - 1.0 / 3.0).abs() < 1e-6);
        assert!(Distribution1D::new(&[]).sample_discrete(0.3).is_none());
    }
}
