//! Importance sampling of the environment by luminance (pbrt's `ImageInfiniteLight`, over an
//! equirectangular grid in world directions).
//!
//! The environment's radiance is tabulated on a grid of [`WIDTH`] × [`HEIGHT`] cells of the
//! equirectangular parameterisation in *world* directions (so the map's rotation and either
//! map layout, equirectangular or cube, are looked up through the same function the renderers
//! shade with), each cell weighted by its luminance times cos λ (λ the latitude: the cell's
//! solid angle). A direction is drawn as a row from the marginal distribution, then a column
//! from that row's conditional one; with (u, v) the cell coordinates the density per solid
//! angle is p(u, v) / (2π² cos λ). Cells of zero luminance are never drawn: the path tracer
//! combines this strategy with BSDF sampling by multiple importance sampling, which covers
//! them, so the estimate stays unbiased.

use super::Distribution1D;
use crate::math::{Vec2, Vec3};
use std::f32::consts::PI;

/// Grid columns (longitude).
pub const WIDTH: usize = 256;
/// Grid rows (latitude).
pub const HEIGHT: usize = 128;

/// The environment as a light to sample.
#[derive(Clone, Debug)]
pub struct EnvironmentLight {
    /// Over rows (v, bottom to top).
    rows: Distribution1D,
    /// Per row, over columns (u).
    columns: Vec<Distribution1D>,
    /// Σ luminance × solid angle over the grid: a power estimate, for choosing among lights.
    pub power: f32,
}

/// The world direction of equirectangular coordinates (u, v) (the inverse of
/// [`crate::texture::environment::equirect_uv`]), and cos λ.
#[inline]
pub fn direction(uv: Vec2) -> (Vec3, f32) {
    let phi = (uv.x - 0.5) * 2.0 * PI;
    let lat = (uv.y - 0.5) * PI;
    let (sl, cl) = lat.sin_cos();
    let (sp, cp) = phi.sin_cos();
    (Vec3::new(sp * cl, sl, -cp * cl), cl)
}

impl EnvironmentLight {
    /// The environment whose radiance from world direction `d` is `radiance(d)`.
    pub fn new(radiance: impl Fn(Vec3) -> Vec3 + Sync) -> Self {
        use rayon::prelude::*;
        let weights: Vec<Vec<f32>> = (0..HEIGHT)
            .into_par_iter()
            .map(|j| {
                (0..WIDTH)
                    .map(|i| {
                        // The cell's centre and a little around it (a bright sun smaller than
                        // a cell must not fall between samples).
                        let mut sum = 0.0;
                        for (a, b) in [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75), (0.5, 0.5)] {
                            let uv = Vec2::new((i as f32 + a) / WIDTH as f32, (j as f32 + b) / HEIGHT as f32);
                            sum += super::luminance(radiance(direction(uv).0)).max(0.0);
                        }
                        let (_, cos_lat) = direction(Vec2::new(0.5, (j as f32 + 0.5) / HEIGHT as f32));
                        sum / 5.0 * cos_lat
                    })
                    .collect()
            })
            .collect();
        let columns: Vec<Distribution1D> = weights.iter().map(|w| Distribution1D::new(w)).collect();
        let row_sums: Vec<f32> = weights.iter().map(|w| w.iter().sum()).collect();
        let cell = (2.0 * PI / WIDTH as f32) * (PI / HEIGHT as f32);
        let power = row_sums.iter().sum::<f32>() * cell;
        Self { rows: Distribution1D::new(&row_sums), columns, power }
    }

    /// A direction for the uniform numbers `u` and its density per solid angle.
    #[inline]
    pub fn sample(&self, u: Vec2) -> Option<(Vec3, f32)> {
        let (v, pdf_v, row) = self.rows.sample_continuous(u.y)?;
        let (x, pdf_u, _) = self.columns[row].sample_continuous(u.x)?;
        let (d, cos_lat) = direction(Vec2::new(x, v));
        if cos_lat <= 1e-6 {
            return None;
        }
        Some((d, pdf_v * pdf_u / (2.0 * PI * PI * cos_lat)))
    }

    /// The density per solid angle of [`EnvironmentLight::sample`] for world direction `d`.
    #[inline]
    pub fn pdf(&self, d: Vec3) -> f32 {
        let uv = crate::texture::environment::equirect_uv(d);
        let cos_lat = (1.0 - d.normalize_or(Vec3::Y).y.powi(2)).max(0.0).sqrt();
        if cos_lat <= 1e-6 {
            return 0.0;
        }
        let row = ((uv.y * HEIGHT as f32) as usize).min(HEIGHT - 1);
        self.rows.pdf_continuous(uv.y) * self.columns[row].pdf_continuous(uv.x) / (2.0 * PI * PI * cos_lat)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Sampler;

    #[test]
    fn direction_inverts_the_equirect_mapping() {
        for (u, v) in [(0.1, 0.2), (0.5, 0.5), (0.9, 0.8), (0.3, 0.97)] {
            let (d, _) = direction(Vec2::new(u, v));
            let back = crate::texture::environment::equirect_uv(d);
            assert!((back - Vec2::new(u, v)).length() < 1e-4, "{u} {v}: {back}");
        }
    }

    #[test]
    fn estimates_the_integral_of_an_uneven_sky() {
        // L(d) = 1 + 9 max(d·s, 0)⁸: ∫ L dω = 4π + 9 · 2π / 9 = 4π + 2π.
        let s = Vec3::new(0.3, 0.8, -0.2).normalize();
        let l = move |d: Vec3| Vec3::splat(1.0 + 9.0 * d.dot(s).max(0.0).powi(8));
        let env = EnvironmentLight::new(l);
        let n = 1 << 15;
        let (mut sum, mut differ) = (0.0f64, 0);
        for i in 0..n {
            let (d, pdf) = env.sample(Sampler::Sobol.sample_2d(1, [0, 0], i, 0)).unwrap();
            // (A point on a cell's edge may round into the neighbour cell on the way back.)
            differ += usize::from((env.pdf(d) - pdf).abs() > 1e-3 * pdf);
            sum += (l(d).x / pdf) as f64;
        }
        assert!(differ < n as usize / 100, "{differ} densities differ from the sampled ones");
        let got = sum / n as f64;
        let expected = 6.0 * std::f64::consts::PI;
        assert!((got - expected).abs() < 0.01 * expected, "{got} vs {expected}");
    }
}
