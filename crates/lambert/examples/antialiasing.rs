//! Regular supersampling's aliasing turned into noise by jittering (the notes' point), on
//! the receding checkerboard of `scenes/texture_filters.toml` with nearest texture
//! filtering (so no texture filter hides the aliasing), ray traced: writes
//! `docs/antialiasing.png`, four panels left to right — 1 sample per pixel (the centre),
//! the regular 4 × 4 `grid`, 16 `stratified` (jittered) samples, and a 1024-sample Sobol
//! reference — and prints each panel's error against the reference as a Markdown table: the
//! RMSE, and the peak of the error's power spectrum over its mean just below the horizon
//! (aliasing is periodic: a strong peak; noise has a flat spectrum).
//!
//!     cargo run --release -p lambert --example antialiasing

use lambert::image::tonemap::{to_srgb8, ToneMap};
use lambert::{Film, Image, Prepared, RenderSettings, Vec3};
use std::path::Path;

/// The panels: label and settings.
const PANELS: [(&str, &[(&str, &str)]); 4] = [
    ("1 spp", &[("spp", "1")]),
    ("grid 16 spp", &[("spp", "16"), ("sample_pattern", "grid")]),
    ("stratified 16 spp", &[("spp", "16"), ("sample_pattern", "stratified")]),
    ("reference (sobol 1024 spp)", &[("spp", "1024"), ("sample_pattern", "sobol")]),
];

fn main() -> lambert::Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let loaded = lambert::load(&root.join("scenes/texture_filters.toml"))?;
    let prepared = Prepared::new(loaded.scene.clone())?;
    let (w, h) = (240, 150);
    let render = |set: &[(&str, &str)]| -> lambert::Result<Film> {
        let mut s: RenderSettings = loaded.settings.clone();
        (s.film.width, s.film.height) = (w, h);
        for (k, v) in [("renderer", "raytrace"), ("texture_filter", "nearest")].iter().chain(set) {
            s.set_assignment(&format!("{k}={v}"))?;
        }
        lambert::render(&prepared, &s)
    };
    let films: Vec<Film> = PANELS.iter().map(|(_, set)| render(set)).collect::<lambert::Result<_>>()?;
    let reference = &films[3].color;
    println!("| panel | RMSE | error spectrum's peak / mean, 24 rows below the horizon |\n| --- | ---: | ---: |");
    for ((label, _), film) in PANELS.iter().zip(&films).take(3) {
        let (e, peak) = (rmse(&film.color, reference), spectral_peak(&film.color, reference, 24));
        println!("| {label} | {e:.4} | {peak:.1} |");
    }
    let strip = Image::from_vec(
        w * 4,
        h,
        (0..h)
            .flat_map(|y| (0..w * 4).map(move |x| (x, y)))
            .map(|(x, y)| to_srgb8(*films[(x / w) as usize].color.get(x % w, y), 1.0, ToneMap::Clamp))
            .collect(),
    )?;
    let out = root.join("docs/antialiasing.png");
    lambert::image::io::write_png_rgb8(&out, &strip)?;
    eprintln!("wrote {}", out.display());
    Ok(())
}

/// The RMSE of `img` against `reference` (mean over channels) on the plane's rows.
fn rmse(img: &Image<Vec3>, reference: &Image<Vec3>) -> f64 {
    let (w, h) = (img.width(), img.height());
    let (mut sum, mut n) = (0.0, 0.0);
    for y in h / 2 + 2..h {
        for x in 0..w {
            sum += (f64::from((*img.get(x, y) - *reference.get(x, y)).element_sum()) / 3.0).powi(2);
            n += 1.0;
        }
    }
    (sum / n).sqrt()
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
