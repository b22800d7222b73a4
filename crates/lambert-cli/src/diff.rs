//! `lambert diff`: compare two images.
//!
//! Two 8-bit images (PNG, JPEG) are compared as their sRGB-encoded display values in [0, 1];
//! any other pair (EXR, HDR, or a mix) as linear values (8-bit images decoded from sRGB). See
//! `lambert::image::metrics` for the definitions (PSNR peak 1.0).

use anyhow::{bail, Context, Result};
use clap::Args;
use lambert::image::io::{read_image_encoded, write_exr_rgb, write_png_rgb8, Encoding};
use lambert::image::metrics::{compare, difference_image};
use lambert::image::tonemap::srgb_decode;
use lambert::image::Image;
use lambert::output::{check_not_inputs, check_output_path, OutputFormat};
use lambert::Vec3;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `lambert diff`.
#[derive(Debug, Args)]
pub struct DiffArgs {
    /// The first image (PNG, JPEG, EXR or Radiance HDR).
    pub a: PathBuf,
    /// The second image, of the same size.
    pub b: PathBuf,
    /// Write the difference image |A − B| × scale here (.png: min(d, 1) × 255 with no
    /// transfer function, so a value v means a difference of v / (255 × scale); .exr: linear float).
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Exit with code 1 when the RMSE is above this (default: report only, exit 0).
    #[arg(long, value_name = "RMSE", allow_negative_numbers = true)]
    pub tolerance: Option<f64>,
    /// Multiply the difference image by this, to make small differences visible.
    #[arg(long, value_name = "K", default_value_t = 1.0, allow_negative_numbers = true)]
    pub scale: f32,
}

/// Runs `lambert diff`: prints the metrics to stdout; returns exit code 1 when the RMSE
/// exceeds `--tolerance` (or is NaN).
///
/// # Errors
/// Bad arguments, unreadable images, different sizes, a failed write.
pub fn run(args: DiffArgs) -> Result<ExitCode> {
    if let Some(t) = args.tolerance {
        if !(t.is_finite() && t >= 0.0) {
            bail!("invalid --tolerance: {t} is not a finite number ≥ 0");
        }
    }
    if !(args.scale.is_finite() && args.scale > 0.0) {
        bail!("invalid --scale: {} is not a finite number > 0", args.scale);
    }
    if let Some(out) = &args.output {
        check_output_path(out)?;
        check_not_inputs(std::slice::from_ref(out), &[args.a.clone(), args.b.clone()])?;
    }
    let (a, ea) = read_image_encoded(&args.a)?;
    let (b, eb) = read_image_encoded(&args.b)?;
    let (a, b, space) = if ea == Encoding::Srgb && eb == Encoding::Srgb {
        (a, b, "display (sRGB-encoded 8-bit) values")
    } else {
        (linear(a, ea), linear(b, eb), "linear values")
    };
    let m = compare(&a, &b).with_context(|| format!("comparing {} and {}", args.a.display(), args.b.display()))?;
    let total = a.pixels().len();
    println!("{} vs {}: {}×{}, compared as {space}", args.a.display(), args.b.display(), a.width(), a.height());
    println!("MSE:  {:.6e}", m.mse);
    println!("RMSE: {:.6e}", m.rmse);
    println!("PSNR: {} dB", if m.psnr.is_infinite() { "inf".to_string() } else { format!("{:.3}", m.psnr) });
    println!("max abs difference: {:.6e}", m.max_abs);
    println!("differing pixels: {} of {total}", m.differing_pixels);

    if let Some(out) = &args.output {
        let d = difference_image(&a, &b, args.scale)?;
        match OutputFormat::from_path(out)? {
            OutputFormat::Png => write_png_rgb8(out, &d.map(|c| c.to_array().map(quantize)))?,
            OutputFormat::Exr => write_exr_rgb(out, &d)?,
        }
    }
    match args.tolerance {
        // A NaN RMSE (NaN pixels) fails too.
        Some(t) if m.rmse.is_nan() || m.rmse > t => {
            eprintln!("RMSE {:.6e} exceeds the tolerance {t:e}", m.rmse);
            Ok(ExitCode::from(1))
        }
        _ => Ok(ExitCode::SUCCESS),
    }
}

fn linear(image: Image<Vec3>, encoding: Encoding) -> Image<Vec3> {
    match encoding {
        Encoding::Linear => image,
        Encoding::Srgb => image.map(|c| Vec3::from_array(c.to_array().map(srgb_decode))),
    }
}

/// A difference value to 8 bits, linearly: min(d, 1) × 255 (NaN → 0).
fn quantize(d: f32) -> u8 {
    (d.clamp(0.0, 1.0) * 255.0).round() as u8
}
