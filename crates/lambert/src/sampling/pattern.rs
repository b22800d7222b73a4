//! Antialiasing sample positions within a pixel, as offsets in [0, 1)².
//!
//! - Rotated grid: an m × m grid (m = ⌈√n⌉) rotated by atan(1/2) ≈ 26.6° and wrapped into the
//!   pixel, so no two samples share a row or a column (good for near-horizontal and
//!   near-vertical edges); the first n points are taken. The same in every pixel. With n = 1
//!   the sample is the pixel centre.
//! - Stratified: the pixel split into a near-square grid of n cells (rows × cols = n), one
//!   uniformly jittered sample per cell, seeded by (seed, x, y).
//! - Grid: the regular m × m grid of cell centres (m = ⌈√n⌉, the first n points, row by row;
//!   a square n gives the whole grid): the notes' regular supersampling, which turns detail
//!   finer than the grid into aliasing rather than noise. The same in every pixel.
//! - Sobol: sample i is the pixel's Owen-scrambled Sobol point i in the sample dimensions
//!   [`super::dimension::PIXEL`] ([`Sampler::Sobol`]); a (0, 2)-sequence, so the first 2ᵏ
//!   samples of a pixel are stratified in every elementary interval.
//! - Random: sample i is the pixel's independent uniform point i in those dimensions
//!   ([`Sampler::Random`]).
//!
//! Rotated grid, stratified and grid place a single sample (n = 1) at the pixel centre, and
//! their points depend on n. Sobol and random are *open-ended*: sample i is the same whatever
//! n is (no centre special case), so a progressive render can add samples to a pixel later.

use super::{Rng, Sampler};

crate::names::named_enum! {
    /// Where each pixel's antialiasing samples lie (setting `sample_pattern`).
    #[derive(Default)]
    pub enum SamplePattern: "sample pattern" {
        /// A fixed rotated grid (n × n grid rotated by atan(1/2)), the same in every pixel.
        #[default]
        RotatedGrid = "rotated-grid",
        /// One jittered sample in each cell of a near-square grid, seeded per pixel.
        Stratified = "stratified",
        /// The regular, un-rotated m × m grid (m = ⌈√n⌉), the same in every pixel.
        Grid = "grid",
        /// The pixel's Owen-scrambled Sobol points (open-ended: progressive rendering).
        Sobol = "sobol",
        /// Independent uniform points per pixel and sample (open-ended).
        Random = "random",
    }
}

impl SamplePattern {
    /// Whether sample i of a pixel does not depend on the sample count (so samples can be
    /// added later: `time_limit` needs such a pattern).
    pub fn is_open_ended(self) -> bool {
        match self {
            SamplePattern::Sobol | SamplePattern::Random => true,
            SamplePattern::RotatedGrid | SamplePattern::Stratified | SamplePattern::Grid => false,
        }
    }

    /// Whether every pixel has the same `n` offsets.
    pub fn is_shared(self, n: u32) -> bool {
        match self {
            SamplePattern::RotatedGrid | SamplePattern::Grid => true,
            SamplePattern::Stratified => n <= 1,
            SamplePattern::Sobol | SamplePattern::Random => false,
        }
    }
}

/// Sample offsets for pixel (x, y).
pub fn sample_offsets(pattern: SamplePattern, n: u32, seed: u64, x: u32, y: u32) -> Vec<[f32; 2]> {
    if let Some(sampler) = open_sampler(pattern) {
        return (0..n).map(|i| sampler.sample_2d(seed, [x, y], i, super::dimension::PIXEL).to_array()).collect();
    }
    if n <= 1 {
        return vec![[0.5, 0.5]];
    }
    match pattern {
        SamplePattern::RotatedGrid => rotated_grid(n),
        SamplePattern::Stratified => stratified(n, seed, x, y),
        SamplePattern::Grid => grid(n),
        SamplePattern::Sobol | SamplePattern::Random => unreachable!("open-ended patterns returned above"),
    }
}

/// The offsets of samples `indices` of pixel (x, y) for an open-ended pattern (the same as
/// those indices of [`sample_offsets`] with any larger n); `None` for the others.
pub fn open_offsets(
    pattern: SamplePattern,
    seed: u64,
    x: u32,
    y: u32,
    indices: std::ops::Range<u32>,
) -> Option<Vec<[f32; 2]>> {
    let sampler = open_sampler(pattern)?;
    Some(indices.map(|i| sampler.sample_2d(seed, [x, y], i, super::dimension::PIXEL).to_array()).collect())
}

/// The generator of an open-ended pattern.
fn open_sampler(pattern: SamplePattern) -> Option<Sampler> {
    match pattern {
        SamplePattern::Sobol => Some(Sampler::Sobol),
        SamplePattern::Random => Some(Sampler::Random),
        SamplePattern::RotatedGrid | SamplePattern::Stratified | SamplePattern::Grid => None,
    }
}

/// The regular grid of `n` samples: cell centres of an m × m grid, row by row, the first n.
pub fn grid(n: u32) -> Vec<[f32; 2]> {
    let m = (n as f32).sqrt().ceil().max(1.0) as u32;
    let c = |i: u32| (i as f32 + 0.5) / m as f32;
    (0..m).flat_map(|j| (0..m).map(move |i| [c(i), c(j)])).take(n as usize).collect()
}

/// The rotated-grid pattern of `n` samples (independent of the pixel).
pub fn rotated_grid(n: u32) -> Vec<[f32; 2]> {
    if n <= 1 {
        return vec![[0.5, 0.5]];
    }
    let m = (n as f32).sqrt().ceil() as u32;
    let angle = 0.5f32.atan();
    let (s, c) = angle.sin_cos();
    // Points of a grid of spacing 1/m, rotated and scaled by cos so the pattern tiles the
    // unit square (rotation by atan(1/2) of a lattice with spacing cos/m maps onto a lattice).
    let mut pts = Vec::with_capacity(n as usize);
    for j in 0..m {
        for i in 0..m {
            let u = (i as f32 + 0.5) / m as f32 - 0.5;
            let v = (j as f32 + 0.5) / m as f32 - 0.5;
            let x = (c * u - s * v) + 0.5;
            let y = (s * u + c * v) + 0.5;
            pts.push([x.rem_euclid(1.0), y.rem_euclid(1.0)]);
        }
    }
    pts.truncate(n as usize);
    pts
}

fn stratified(n: u32, seed: u64, x: u32, y: u32) -> Vec<[f32; 2]> {
    let mut rows = (n as f32).sqrt().floor() as u32;
    while !n.is_multiple_of(rows) {
        rows -= 1;
    }
    let cols = n / rows;
    let mut rng = Rng::new(&[seed, x as u64, y as u64, 0x5A3F]);
    let mut pts = Vec::with_capacity(n as usize);
    for r in 0..rows {
        for c in 0..cols {
            let jx = rng.next_f32();
            let jy = rng.next_f32();
            pts.push([(c as f32 + jx) / cols as f32, (r as f32 + jy) / rows as f32]);
        }
    }
    pts
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_stay_in_the_pixel_and_have_n_samples() {
        for n in 1..=16 {
            for pat in SamplePattern::ALL {
                let s = sample_offsets(pat, n, 7, 3, 4);
                assert_eq!(s.len(), n as usize);
                assert!(s.iter().all(|p| (0.0..1.0).contains(&p[0]) && (0.0..1.0).contains(&p[1])));
            }
        }
    }

    #[test]
    fn rotated_grid_has_distinct_rows_and_columns() {
        let s = rotated_grid(4);
        for i in 0..4 {
            for j in 0..i {
                assert!((s[i][0] - s[j][0]).abs() > 0.05 && (s[i][1] - s[j][1]).abs() > 0.05, "{s:?}");
            }
        }
    }

    #[test]
    fn grid_is_regular_and_open_patterns_are_prefixes() {
        let g = sample_offsets(SamplePattern::Grid, 4, 0, 9, 9);
        assert_eq!(g, vec![[0.25, 0.25], [0.75, 0.25], [0.25, 0.75], [0.75, 0.75]]);
        for pat in [SamplePattern::Sobol, SamplePattern::Random] {
            let all = sample_offsets(pat, 16, 3, 5, 6);
            assert_eq!(&all[..4], &sample_offsets(pat, 4, 3, 5, 6)[..], "{pat:?}");
            assert_eq!(&all[4..9], &open_offsets(pat, 3, 5, 6, 4..9).unwrap()[..], "{pat:?}");
            assert_ne!(all, sample_offsets(pat, 16, 3, 6, 5), "{pat:?} differs per pixel");
            assert!(pat.is_open_ended() && !pat.is_shared(1));
        }
        assert!(open_offsets(SamplePattern::Grid, 0, 0, 0, 0..1).is_none());
    }

    #[test]
    fn stratified_puts_one_sample_per_cell() {
        let s = sample_offsets(SamplePattern::Stratified, 4, 1, 0, 0);
        let mut cells: Vec<(u32, u32)> = s.iter().map(|p| ((p[0] * 2.0) as u32, (p[1] * 2.0) as u32)).collect();
        cells.sort();
        assert_eq!(cells, vec![(0, 0), (0, 1), (1, 0), (1, 1)]);
    }
}
