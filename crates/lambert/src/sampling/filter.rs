//! Pixel reconstruction filters, applied by filter importance sampling (pbrt-v4's
//! `Filter::Sample` and `RGBFilm::AddSample`).
//!
//! A filtered pixel is I = ∫ f(p) L(c + p) dp / ∫ f(p) dp, where c is the pixel centre and f
//! the filter. Instead of splatting every sample into every pixel within the filter's reach,
//! each pixel draws its own sample offsets p from a density g ∝ |f| and gives each sample
//! the weight w = f(p)/g(p); the pixel is then Σ wᵢ Lᵢ / Σ wᵢ. Every pixel stays a function
//! of its own samples (so crops and tiles stay bit-identical), and for positive filters all
//! weights are equal, so no sample adds noise through its weight.
//!
//! All four filters are separable, f(x, y) = f₁(x) f₁(y), on the square [−r, r]², and each
//! axis is sampled on its own:
//!
//! | filter     | f₁(x) on \|x\| ≤ r                                  | sampling       | weight |
//! |------------|-----------------------------------------------------|----------------|--------|
//! | `box`      | 1                                                   | x = (2u − 1) r | 1      |
//! | `tent`     | r − \|x\|                                           | inverse CDF    | 1      |
//! | `gaussian` | exp(−x²/2σ²) − exp(−r²/2σ²), σ = 0.5                | table          | 1      |
//! | `mitchell` | Mitchell–Netravali k(2x/r), B = C = 1/3             | table of \|f₁\|| ± c    |
//!
//! Default radii: box 0.5 (the pixel: the unfiltered average), tent 1, Gaussian 1.5 (3σ),
//! Mitchell 2. The Gaussian's σ is 0.5 whatever the radius (the radius truncates it).
//!
//! Tabulated filters ([`TABLE_BINS`] bins over [−r, r]) are sampled from the piecewise-constant
//! density of the bins' mean |f₁| (each bin's exact mass, by Simpson's rule over the bin),
//! and weigh each sample by the sign of its bin times Σ|fᵢ| / Σfᵢ, so that the mean weight
//! is exactly 1: the Gaussian's weights are all 1, the Mitchell filter's are ±c with
//! c = ∫|f₁| / ∫f₁ per axis (its negative lobes subtract).
//!
//! The uniform points the warp takes are the sample pattern's offsets in [0, 1)², so a
//! stratified or low-discrepancy pattern stays stratified in the filter's measure.

use std::sync::Arc;

crate::names::named_enum! {
    /// A pixel reconstruction filter (setting `filter`).
    #[derive(Default)]
    pub enum FilterKind: "filter" {
        /// The box: an unweighted average of the samples in the pixel (radius 0.5).
        #[default]
        Box = "box",
        /// The tent (triangle), radius 1.
        Tent = "tent",
        /// A truncated Gaussian, σ = 0.5, radius 1.5.
        Gaussian = "gaussian",
        /// The Mitchell–Netravali cubic with B = C = 1/3, radius 2 (negative lobes).
        Mitchell = "mitchell",
    }
}

impl FilterKind {
    /// The radius the filter has when `filter_radius` is 0 (its default).
    pub fn default_radius(self) -> f32 {
        match self {
            FilterKind::Box => 0.5,
            FilterKind::Tent => 1.0,
            FilterKind::Gaussian => 1.5,
            FilterKind::Mitchell => 2.0,
        }
    }
}

/// The Gaussian filter's standard deviation, pixels.
pub const GAUSSIAN_SIGMA: f32 = 0.5;

/// Bins of a tabulated filter's 1-D table over [−r, r]: fine enough that the sampled density
/// differs from |f| by less than a chi-square test of a million samples can see.
pub const TABLE_BINS: usize = 512;

/// The largest `filter_radius`, pixels (a filter wider than this is a blur, not antialiasing).
pub const MAX_RADIUS: f32 = 8.0;

/// Which filter reconstructs the pixels, and how wide it is (keys `filter`, `filter_radius`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FilterSettings {
    /// The filter.
    pub kind: FilterKind,
    /// Its radius in pixels; 0 for the filter's default ([`FilterKind::default_radius`]).
    pub radius: f32,
}

impl FilterSettings {
    /// The radius in use: the setting, or the filter's default when it is 0.
    pub fn radius(&self) -> f32 {
        if self.radius > 0.0 {
            self.radius
        } else {
            self.kind.default_radius()
        }
    }

    /// Whether this is the box of radius 0.5: sample offsets are the pattern's points in the
    /// pixel, unchanged, with weight 1 (the renderers' unfiltered average).
    pub fn is_pixel_box(&self) -> bool {
        self.kind == FilterKind::Box && self.radius() == 0.5
    }
}

/// A sample drawn from a filter: its offset from the pixel centre and its weight f/g.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterSample {
    /// Offset from the pixel centre, pixels, in [−r, r]².
    pub offset: [f32; 2],
    /// f(offset)/g(offset), normalised so that its mean over the filter is 1.
    pub weight: f32,
}

/// A filter ready to sample: the settings' filter and, for tabulated ones, their table.
#[derive(Clone, Debug)]
pub struct Filter {
    kind: FilterKind,
    radius: f32,
    table: Option<Arc<Table>>,
}

/// A tabulated 1-D filter: the cumulative distribution of |f₁| over [`TABLE_BINS`] bins,
/// each bin's sign, and the weight's magnitude Σ|fᵢ| / Σfᵢ.
#[derive(Debug)]
struct Table {
    cdf: Vec<f32>,
    negative: Vec<bool>,
    scale: f32,
}

impl Filter {
    /// The filter of `settings`.
    pub fn new(settings: &FilterSettings) -> Filter {
        let (kind, radius) = (settings.kind, settings.radius());
        let table = match kind {
            FilterKind::Box | FilterKind::Tent => None,
            FilterKind::Gaussian | FilterKind::Mitchell => Some(Arc::new(Table::new(kind, radius))),
        };
        Filter { kind, radius, table }
    }

    /// The filter's kind.
    pub fn kind(&self) -> FilterKind {
        self.kind
    }

    /// The radius, pixels.
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// The 1-D profile f₁(x) (unnormalised, as in the module's table), 0 outside [−r, r].
    pub fn eval_1d(&self, x: f32) -> f32 {
        profile(self.kind, self.radius, x)
    }

    /// f(x, y) = f₁(x) f₁(y).
    pub fn eval(&self, x: f32, y: f32) -> f32 {
        self.eval_1d(x) * self.eval_1d(y)
    }

    /// The sample of the uniform point `u` ∈ [0, 1)²: an offset from the pixel centre drawn
    /// from g ∝ |f| and its weight f/g (mean 1).
    pub fn sample(&self, u: [f32; 2]) -> FilterSample {
        let (x, wx) = self.sample_1d(u[0]);
        let (y, wy) = self.sample_1d(u[1]);
        FilterSample { offset: [x, y], weight: wx * wy }
    }

    /// One axis: the offset drawn from |f₁| and its weight.
    fn sample_1d(&self, u: f32) -> (f32, f32) {
        let r = self.radius;
        match (self.kind, &self.table) {
            (FilterKind::Box, _) => ((2.0 * u - 1.0) * r, 1.0),
            // Inverse CDF of the tent, one half at a time.
            (FilterKind::Tent, _) => {
                if u < 0.5 {
                    (-r + r * (2.0 * u).sqrt(), 1.0)
                } else {
                    (r - r * (2.0 - 2.0 * u).sqrt(), 1.0)
                }
            }
            (FilterKind::Gaussian | FilterKind::Mitchell, Some(t)) => t.sample(u, r),
            (FilterKind::Gaussian | FilterKind::Mitchell, None) => unreachable!("tabulated filters have a table"),
        }
    }
}

impl Table {
    fn new(kind: FilterKind, r: f32) -> Table {
        let h = 2.0 * f64::from(r) / TABLE_BINS as f64;
        // Each bin's mass by Simpson's rule over 8 sub-intervals (|f₁| is smooth within a bin
        // but for Mitchell's sign changes, which fall on bin edges only by luck: the bin's
        // sign is that of its net mass).
        let f = |x: f64| f64::from(profile(kind, r, x as f32));
        let (mut mass, mut net) = (Vec::with_capacity(TABLE_BINS), Vec::with_capacity(TABLE_BINS));
        for i in 0..TABLE_BINS {
            let a = -f64::from(r) + i as f64 * h;
            let n = 8;
            let (mut abs, mut signed) = (0.0, 0.0);
            for k in 0..=n {
                let c = if k == 0 || k == n {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                let v = f(a + h * k as f64 / n as f64);
                abs += c * v.abs();
                signed += c * v;
            }
            mass.push(abs * h / (3.0 * n as f64));
            net.push(signed);
        }
        let total_abs: f64 = mass.iter().sum();
        let negative: Vec<bool> = net.iter().map(|&s| s < 0.0).collect();
        let total_signed: f64 = mass.iter().zip(&negative).map(|(m, &neg)| if neg { -m } else { *m }).sum();
        let mut cdf = Vec::with_capacity(TABLE_BINS + 1);
        let mut acc = 0.0;
        cdf.push(0.0);
        for m in &mass {
            acc += m;
            cdf.push((acc / total_abs) as f32);
        }
        cdf[TABLE_BINS] = 1.0;
        Table { cdf, negative, scale: (total_abs / total_signed) as f32 }
    }

    /// The offset of `u` (piecewise-linear inverse of the CDF) and its weight.
    fn sample(&self, u: f32, r: f32) -> (f32, f32) {
        // The bin i with cdf[i] ≤ u < cdf[i + 1] (empty bins are never chosen).
        let i = self.cdf.partition_point(|&c| c <= u).clamp(1, TABLE_BINS) - 1;
        let (c0, c1) = (self.cdf[i], self.cdf[i + 1]);
        let t = if c1 > c0 { ((u - c0) / (c1 - c0)).clamp(0.0, 1.0) } else { 0.5 };
        let x = -r + 2.0 * r * (i as f32 + t) / TABLE_BINS as f32;
        (x.clamp(-r, r), if self.negative[i] { -self.scale } else { self.scale })
    }
}

/// The 1-D profile of `kind` with radius `r` at `x` (0 outside [−r, r]).
fn profile(kind: FilterKind, r: f32, x: f32) -> f32 {
    let a = x.abs();
    if a > r {
        return 0.0;
    }
    match kind {
        FilterKind::Box => 1.0,
        FilterKind::Tent => r - a,
        FilterKind::Gaussian => {
            let g = |v: f32| (-v * v / (2.0 * GAUSSIAN_SIGMA * GAUSSIAN_SIGMA)).exp();
            (g(a) - g(r)).max(0.0)
        }
        FilterKind::Mitchell => mitchell(2.0 * a / r, 1.0 / 3.0, 1.0 / 3.0),
    }
}

/// The Mitchell–Netravali cubic k(t) for |t| ≤ 2 (Mitchell and Netravali, "Reconstruction
/// filters in computer graphics", 1988), unit integral.
fn mitchell(t: f32, b: f32, c: f32) -> f32 {
    let t = t.abs();
    let v = if t < 1.0 {
        (12.0 - 9.0 * b - 6.0 * c) * t * t * t + (-18.0 + 12.0 * b + 6.0 * c) * t * t + (6.0 - 2.0 * b)
    } else if t < 2.0 {
        (-b - 6.0 * c) * t * t * t + (6.0 * b + 30.0 * c) * t * t + (-12.0 * b - 48.0 * c) * t + (8.0 * b + 24.0 * c)
    } else {
        0.0
    };
    v / 6.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn filter(kind: FilterKind) -> Filter {
        Filter::new(&FilterSettings { kind, radius: 0.0 })
    }

    #[test]
    fn default_radii_and_the_pixel_box() {
        let radii: Vec<f32> = FilterKind::ALL.iter().map(|&k| filter(k).radius()).collect();
        assert_eq!(radii, [0.5, 1.0, 1.5, 2.0]);
        assert!(FilterSettings::default().is_pixel_box());
        assert!(!FilterSettings { kind: FilterKind::Box, radius: 1.0 }.is_pixel_box());
        assert_eq!(FilterSettings { kind: FilterKind::Tent, radius: 3.0 }.radius(), 3.0);
    }

    #[test]
    fn samples_stay_in_the_support_and_weights_have_mean_one() {
        // A 256 × 256 grid of uniform points: the mean weight is 1 for every filter (the
        // positive ones have weight 1 everywhere; Mitchell's ±c average to 1 within the
        // grid's quadrature error, which a 2^16-point grid per axis makes small).
        for kind in FilterKind::ALL {
            let f = filter(kind);
            let n = 256;
            let mut sum = 0.0f64;
            for j in 0..n {
                for i in 0..n {
                    let u = [(i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32];
                    let s = f.sample(u);
                    assert!(s.offset.iter().all(|o| o.abs() <= f.radius()), "{kind:?}: {s:?}");
                    if kind != FilterKind::Mitchell {
                        assert_eq!(s.weight, 1.0, "{kind:?}");
                    }
                    sum += f64::from(s.weight);
                }
            }
            let mean = sum / (n * n) as f64;
            assert!((mean - 1.0).abs() < 1e-2, "{kind:?}: mean weight {mean}");
            // Finer, one axis at a time (f is separable; the centre's y weight is c).
            let m = 1 << 16;
            let wy = f64::from(f.sample([0.5, 0.5]).weight).sqrt();
            let mean_x: f64 =
                (0..m).map(|i| f64::from(f.sample([(i as f32 + 0.5) / m as f32, 0.5]).weight) / wy).sum::<f64>()
                    / m as f64;
            assert!((mean_x - 1.0).abs() < 1e-4, "{kind:?}: mean weight per axis {mean_x}");
        }
    }

    #[test]
    fn mitchell_has_negative_lobes_and_unit_integral() {
        let f = filter(FilterKind::Mitchell);
        assert!(f.eval_1d(1.5) < 0.0 && f.eval_1d(0.0) > 0.0);
        // ∫ k(t) dt = 1 over [−2, 2]; f₁(x) = k(2x/r) integrates to r/2 = 1 at r = 2.
        let n = 4000;
        let h = 4.0 / n as f32;
        let integral: f32 = (0..n).map(|i| f.eval_1d(-2.0 + (i as f32 + 0.5) * h) * h).sum();
        assert!((integral - 1.0).abs() < 1e-4, "{integral}");
        let w: Vec<f32> = [0.5, 0.999].iter().map(|&u| f.sample([u, 0.5]).weight).collect();
        assert!(w[0] > 1.0 && w[1] < 0.0 && (w[0] + w[1]).abs() < 1e-6, "{w:?}");
    }

    #[test]
    fn the_pixel_box_maps_the_pattern_onto_the_pixel() {
        let f = filter(FilterKind::Box);
        for u in [0.0, 0.25, 0.7, 0.999] {
            let s = f.sample([u, u]);
            assert_eq!(s.offset[0] + 0.5, u);
        }
    }
}
