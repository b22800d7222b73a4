//! What `docs/antialiasing.png` shows (`examples/antialiasing.rs`), asserted: on the receding
//! checkerboard with nearest texture filtering, 16 samples on the regular grid leave a
//! periodic error (aliasing: moiré, whose power spectrum has strong peaks), while the same
//! 16 samples jittered (`stratified`) leave noise, whose spectrum is flat (its peak only a
//! few times its mean power). Errors are against a 256-sample Sobol reference.

use lambert::{Film, Image, Prepared, Vec3};
use std::path::Path;

/// The per-pixel error (channel mean) of `img` against `reference` on the plane's rows: its
/// RMSE, and the RMSE of its means over 4 × 4 blocks (the low-frequency part).
fn errors(img: &Image<Vec3>, reference: &Image<Vec3>) -> (f64, f64) {
    let (w, h) = (img.width(), img.height());
    let err = |x: u32, y: u32| f64::from((*img.get(x, y) - *reference.get(x, y)).element_sum()) / 3.0;
    let rows = h / 2 + 2..h;
    let (mut sum, mut n) = (0.0, 0.0);
    for y in rows.clone() {
        for x in 0..w {
            sum += err(x, y).powi(2);
            n += 1.0;
        }
    }
    let (mut low, mut blocks) = (0.0, 0.0);
    for by in (rows.start..rows.end - 3).step_by(4) {
        for bx in (0..w - 3).step_by(4) {
            let m: f64 = (0..16).map(|k| err(bx + k % 4, by + k / 4)).sum::<f64>() / 16.0;
            low += m * m;
            blocks += 1.0;
        }
    }
    ((sum / n).sqrt(), (low / blocks).sqrt())
}

/// The peak over the mean of the power spectrum (without the DC term) of the error of `img`
/// against `reference` (channel mean), over the band of `rows` rows just below the horizon,
/// where the checker is finer than the pixels, by a separable discrete Fourier transform.
fn spectral_peak(img: &Image<Vec3>, reference: &Image<Vec3>, rows: u32) -> f64 {
    let (w, y0) = (img.width() as usize, img.height() / 2 + 2);
    let h = rows as usize;
    let err: Vec<f64> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let (x, y) = (x as u32, y0 + y as u32);
            f64::from((*img.get(x, y) - *reference.get(x, y)).element_sum()) / 3.0
        })
        .collect();
    let tau = std::f64::consts::TAU;
    // Along rows, then along columns.
    let mut rowsf = vec![(0.0, 0.0); w * h];
    for y in 0..h {
        for u in 0..w {
            let (mut re, mut im) = (0.0, 0.0);
            for x in 0..w {
                let a = -tau * (u * x) as f64 / w as f64;
                re += err[y * w + x] * a.cos();
                im += err[y * w + x] * a.sin();
            }
            rowsf[y * w + u] = (re, im);
        }
    }
    let mut power = Vec::with_capacity(w * h);
    for v in 0..h {
        for u in 0..w {
            let (mut re, mut im) = (0.0, 0.0);
            for y in 0..h {
                let a = -tau * (v * y) as f64 / h as f64;
                let (c, s) = (a.cos(), a.sin());
                let (r0, i0) = rowsf[y * w + u];
                re += r0 * c - i0 * s;
                im += r0 * s + i0 * c;
            }
            if u != 0 || v != 0 {
                power.push(re * re + im * im);
            }
        }
    }
    let mean = power.iter().sum::<f64>() / power.len() as f64;
    power.iter().copied().fold(0.0, f64::max) / mean
}

#[test]
fn jitter_turns_the_grids_aliasing_into_noise() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let loaded = lambert::load(&root.join("scenes/texture_filters.toml")).unwrap();
    let prepared = Prepared::new(loaded.scene.clone()).unwrap();
    let render = |spp: u32, pattern: &str| -> Film {
        let mut s = loaded.settings.clone();
        (s.film.width, s.film.height) = (160, 100);
        for (k, v) in [("renderer", "raytrace"), ("texture_filter", "nearest"), ("sample_pattern", pattern)] {
            s.set(k, v).unwrap();
        }
        s.set("spp", spp).unwrap();
        lambert::render(&prepared, &s).unwrap()
    };
    let reference = render(256, "sobol").color;
    let (grid_img, jitter_img) = (render(16, "grid").color, render(16, "stratified").color);
    let (grid, _) = errors(&grid_img, &reference);
    let (jitter, _) = errors(&jitter_img, &reference);
    let (one, _) = errors(&render(1, "grid").color, &reference);
    let (grid_peak, jitter_peak) =
        (spectral_peak(&grid_img, &reference, 16), spectral_peak(&jitter_img, &reference, 16));
    let (centre, random) = (render(1, "grid").color, render(1, "random").color);
    let (centre_peak, random_peak) = (spectral_peak(&centre, &reference, 16), spectral_peak(&random, &reference, 16));
    eprintln!(
        "RMSE: 1 spp {one:.4}, grid {grid:.4}, stratified {jitter:.4}; spectral peak/mean: grid {grid_peak:.1}, \
         stratified {jitter_peak:.1}, 1 spp centre {centre_peak:.1}, 1 spp random {random_peak:.1}"
    );
    // 16 samples of either pattern beat one, by far, with about equal RMSE.
    assert!(grid < 0.5 * one && jitter < 0.5 * one, "1 spp {one}, grid {grid}, stratified {jitter}");
    // The grid's error is periodic: a strong peak in its spectrum (measured 20.4 times the
    // mean power). The jittered error is noise: for a flat spectrum of 2559 exponentially
    // distributed powers the peak is about ln 2559 ≈ 7.8 times the mean (measured 7.5).
    assert!(grid_peak > 2.0 * jitter_peak, "spectral peaks: grid {grid_peak}, stratified {jitter_peak}");
    assert!(jitter_peak < 12.0, "stratified: spectral peak {jitter_peak}");
    // The same at one sample: the centre aliases (16.0), a random point is noise (6.5).
    assert!(centre_peak > 2.0 * random_peak, "1 spp: centre {centre_peak}, random {random_peak}");
}
