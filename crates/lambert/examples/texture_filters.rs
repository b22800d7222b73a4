//! The texture filters side by side on the notes' receding checkerboard
//! (`scenes/texture_filters.toml`), each with its error against a 256-sample reference:
//! writes `docs/texture-filters.png` (a 3 × 2 grid: the reference, then nearest, MIP
//! (⌊λ⌋), trilinear, summed-area table, anisotropic) and prints the errors as a Markdown
//! table.
//!
//!     cargo run --release -p lambert --example texture_filters

use lambert::image::tonemap::{to_srgb8, ToneMap};
use lambert::{Film, Image, Prepared, RenderSettings, Vec3};
use std::path::Path;

const FILTERS: [&str; 5] = ["nearest", "mip", "trilinear", "sat", "anisotropic"];

fn main() -> lambert::Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let loaded = lambert::load(&root.join("scenes/texture_filters.toml"))?;
    let prepared = Prepared::new(loaded.scene.clone())?;
    // Panels of 320 × 200 (the scene file's own size is for looking at one filter).
    let (w, h) = (320, 200);
    let render = |scale: u32, set: &[(&str, &str)]| -> lambert::Result<Film> {
        let mut s: RenderSettings = loaded.settings.clone();
        (s.film.width, s.film.height) = (w * scale, h * scale);
        for (k, v) in set {
            s.set_assignment(&format!("{k}={v}"))?;
        }
        lambert::render(&prepared, &s)
    };
    // 4 × 4 sub-pixels of 16 point samples each of the unfiltered texture.
    let fine = render(4, &[("spp", "16"), ("texture_filter", "nearest")])?;
    let reference = grid_image(w, h, |x, y| {
        let mut s = Vec3::ZERO;
        for j in 0..4 {
            for i in 0..4 {
                s += *fine.color.get(x * 4 + i, y * 4 + j);
            }
        }
        s / 16.0
    })?;
    // The error over the plane below the horizon (the rows of the sky are equal anyway).
    let rmse = |img: &Image<Vec3>| {
        let (mut sum, mut n) = (0.0f64, 0u64);
        for y in h / 2 + 2..h {
            for x in 0..w {
                let d = *img.get(x, y) - *reference.get(x, y);
                sum += d.length_squared() as f64 / 3.0;
                n += 1;
            }
        }
        (sum / n as f64).sqrt()
    };
    let mut panels = vec![reference.clone()];
    println!("| filter | RMSE against the 256-sample reference |\n| --- | ---: |");
    for f in FILTERS {
        let film = render(1, &[("texture_filter", f)])?;
        println!("| `{f}` | {:.4} |", rmse(&film.color));
        panels.push(film.color);
    }
    let grid = grid_image(w * 3, h * 2, |x, y| {
        let p = &panels[(y / h * 3 + x / w) as usize];
        to_srgb8(*p.get(x % w, y % h), 1.0, ToneMap::Clamp)
    })?;
    let out = root.join("docs/texture-filters.png");
    lambert::image::io::write_png_rgb8(&out, &grid)?;
    eprintln!("wrote {}", out.display());
    Ok(())
}

/// The `w × h` image of `f(x, y)`.
fn grid_image<T: Clone>(w: u32, h: u32, f: impl Fn(u32, u32) -> T) -> lambert::Result<Image<T>> {
    Image::from_vec(w, h, (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| f(x, y)).collect())
}
