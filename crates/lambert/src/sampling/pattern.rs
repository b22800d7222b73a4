//! Antialiasing sample positions within a pixel, as offsets in [0, 1)².
//!
//! - Rotated grid: an m × m grid (m = ⌈√n⌉) rotated by atan(1/2) ≈ 26.6° and wrapped into the
//!   pixel, so no two samples share a row or a column (good for near-horizontal and
//!   near-vertical edges); the first n points are taken. The same in every pixel. With n = 1
//!   the sample is the pixel centre.
//! - Stratified: the pixel split into a near-square grid of n cells (rows × cols = n), one
//!   uniformly jittered sample per cell, seeded by (seed, x, y).

use super::Rng;

crate::names::named_enum! {
    /// Where each pixel's antialiasing samples lie (setting `sample_pattern`).
    #[derive(Default)]
    pub enum SamplePattern: "sample pattern" {
        /// A fixed rotated grid (n × n grid rotated by atan(1/2)), the same in every pixel.
        #[default]
        RotatedGrid = "rotated-grid",
        /// One jittered sample in each cell of a near-square grid, seeded per pixel.
        Stratified = "stratified",
    }
}

/// Sample offsets for pixel (x, y).
pub fn sample_offsets(pattern: SamplePattern, n: u32, seed: u64, x: u32, y: u32) -> Vec<[f32; 2]> {
    if n <= 1 {
        return vec![[0.5, 0.5]];
    }
    match pattern {
        SamplePattern::RotatedGrid => rotated_grid(n),
        SamplePattern::Stratified => stratified(n, seed, x, y),
    }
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
            for pat in [SamplePattern::RotatedGrid, SamplePattern::Stratified] {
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
    fn stratified_puts_one_sample_per_cell() {
        let s = sample_offsets(SamplePattern::Stratified, 4, 1, 0, 0);
        let mut cells: Vec<(u32, u32)> = s.iter().map(|p| ((p[0] * 2.0) as u32, (p[1] * 2.0) as u32)).collect();
        cells.sort();
        assert_eq!(cells, vec![(0, 0), (0, 1), (1, 0), (1, 1)]);
    }
}
