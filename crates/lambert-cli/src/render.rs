//! `lambert render`: load a scene or model, apply the command-line settings, render, write.
//!
//! Settings come from three places, applied in this order to one table (later wins): the
//! scene file's `[render]` table, every `--set key=value` (in command-line order), then the
//! dedicated flags (`--width`, `--spp`, `--aov`, ...). A dedicated flag therefore always wins
//! over a `--set` of the same key. Both go through [`lambert::RenderSettings::set`], so they
//! accept exactly the names and values of the scene file.

use crate::about_file;
use crate::progress::Bar;
use anyhow::{Context, Result};
use clap::builder::PossibleValuesParser;
use clap::Args;
use lambert::output::{check_not_inputs, check_output_path, film_paths, write_film};
use lambert::{Aov, RenderSettings, Renderer, ShadingMode, SpecularModel, Value, VisibilityKind};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `lambert render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The scene file (.toml) or model (.obj, .gltf, .glb, .ply, .ply.gz) to render.
    #[arg(value_name = "SCENE|MODEL")]
    pub scene: PathBuf,
    /// Output image: .png (tone-mapped sRGB, AOVs as <stem>.<aov>.exr) or .exr (linear float,
    /// AOVs as layers). Default: <scene stem>.png in the current folder.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Image width in pixels (setting `width`).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height in pixels (setting `height`).
    #[arg(long)]
    pub height: Option<u32>,
    /// Antialiasing samples per pixel (setting `spp`).
    #[arg(long)]
    pub spp: Option<u32>,
    /// Ray tracer: render progressively for this many seconds, then stop (setting
    /// `time_limit`; `--spp` is then the most samples; needs `--set sample_pattern=sobol`).
    #[arg(long, value_name = "SECONDS")]
    pub time_limit: Option<f32>,
    /// Seed of every random choice (setting `seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads, 0 = one per core (setting `threads`).
    #[arg(short = 't', long)]
    pub threads: Option<usize>,
    /// Which pipeline renders (setting `renderer`).
    #[arg(long, value_parser = PossibleValuesParser::new(Renderer::NAMES))]
    pub renderer: Option<String>,
    /// Default shading mode (setting `shading`).
    #[arg(long, value_parser = PossibleValuesParser::new(ShadingMode::NAMES))]
    pub shading: Option<String>,
    /// Specular model (setting `specular`).
    #[arg(long, value_parser = PossibleValuesParser::new(SpecularModel::NAMES))]
    pub specular: Option<String>,
    /// Hidden-surface method (setting `visibility`).
    #[arg(long, value_parser = PossibleValuesParser::new(VisibilityKind::NAMES))]
    pub visibility: Option<String>,
    /// An extra output (repeatable); replaces the scene's `aovs` list.
    #[arg(long = "aov", value_name = "NAME", value_parser = PossibleValuesParser::new(Aov::NAMES))]
    pub aovs: Vec<String>,
    /// Any render setting as key=value, e.g. --set tonemap=aces (repeatable; dedicated flags win).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Index of the scene camera to render through (setting `camera`).
    #[arg(long)]
    pub camera: Option<usize>,
    /// Depth of field (the ray tracer's): the render camera's thin-lens aperture radius, in
    /// scene units; 0 for a pinhole. See `aperture_radius` in docs/scene-format.md.
    #[arg(long, value_name = "RADIUS")]
    pub aperture: Option<f32>,
    /// The eye depth in focus, in scene units (default: the camera's lens's, else the depth of
    /// the scene's centre).
    #[arg(long, value_name = "DEPTH")]
    pub focal_distance: Option<f32>,
    /// Motion blur (the ray tracer's): the render camera's shutter interval, open and close
    /// times in the units of the scene's keyframes (`--shutter 0 1`); equal times are an
    /// instant. See `shutter_open` in docs/scene-format.md.
    #[arg(long, num_args = 2, value_names = ["OPEN", "CLOSE"], allow_negative_numbers = true)]
    pub shutter: Option<Vec<f32>>,
    /// A folder whose files the scene may name besides its own folder (repeatable; `/`
    /// allows every file). Without it, textures, models, material libraries and buffers must
    /// lie below the scene file's folder.
    #[arg(long = "allow-path", value_name = "DIR")]
    pub allow_paths: Vec<PathBuf>,
    /// Print nothing but errors (no progress bar, no summary).
    #[arg(short, long)]
    pub quiet: bool,

    /// Print what the renderer measured: the time of each pipeline stage, triangle counts.
    #[arg(long)]
    pub stats: bool,
}

/// Runs `lambert render`.
///
/// # Errors
/// A bad output path (checked before anything is loaded or rendered), an unreadable or
/// invalid scene, invalid settings, a failed render or write.
pub fn run(args: RenderArgs) -> Result<()> {
    let output = args.output.clone().unwrap_or_else(|| default_output(&args.scene));
    check_output_path(&output)?;

    let started = Instant::now();
    let options = lambert::LoadOptions { allow_paths: args.allow_paths.clone() };
    let loaded = about_file(lambert::load_with(&args.scene, &options), "loading", &args.scene)?;
    if !args.quiet {
        for w in &loaded.warnings {
            eprintln!("warning: {w}");
        }
    }
    let mut settings = loaded.settings;
    apply_args(&mut settings, &args).with_context(|| format!("render settings for {}", args.scene.display()))?;
    // No output, given or derived (AOV files, heat maps), may be a file the scene was read from.
    check_not_inputs(&film_paths(&output, &settings.film.aovs)?, &loaded.sources)?;
    let mut scene = loaded.scene;
    apply_lens(&mut scene, settings.camera, &args)?;
    apply_shutter(&mut scene, settings.camera, &args)?;
    let scene = about_file(lambert::Prepared::new(scene), "loading", &args.scene)?;
    let loaded_in = started.elapsed();

    let progress = Bar::new(args.quiet);
    let started = Instant::now();
    let film = about_file(lambert::render_with_progress(&scene, &settings, &progress), "rendering", &args.scene)?;
    let rendered_in = started.elapsed();
    progress.finish();

    let written = write_film(&output, &film, &settings.output)?;
    if !args.quiet {
        for line in &film.log {
            eprintln!("warning: {line}");
        }
    }
    if args.stats {
        for (stat, value) in film.stats.iter() {
            eprintln!("  {stat}: {value:.1}");
        }
    }
    if !args.quiet {
        let extra = match written.len() {
            1 => String::new(),
            n => format!(" (+{} AOV file{})", n - 1, if n == 2 { "" } else { "s" }),
        };
        eprintln!(
            "{}: {}×{}, {} triangles, {} spp, loaded in {:.2} s, rendered in {:.2} s{extra}",
            output.display(),
            film.width(),
            film.height(),
            scene.scene().triangle_count(),
            film.stats.get(lambert::Stat::SamplesPerPixel).map_or(settings.sampling.spp, |n| n as u32),
            loaded_in.as_secs_f64(),
            rendered_in.as_secs_f64(),
        );
    }
    Ok(())
}

/// `--aperture` and `--focal-distance` on the render camera's lens.
fn apply_lens(scene: &mut lambert::Scene, camera: usize, args: &RenderArgs) -> Result<()> {
    if args.aperture.is_none() && args.focal_distance.is_none() {
        return Ok(());
    }
    let centre = scene.bounds().center();
    let cam =
        scene.cameras.get_mut(camera).ok_or_else(|| anyhow::anyhow!("--aperture: the scene has no camera {camera}"))?;
    let current = cam.lens;
    let radius = match args.aperture.or(current.map(|l| l.aperture_radius)) {
        Some(r) => r,
        None => anyhow::bail!("--focal-distance needs --aperture (the camera has no lens)"),
    };
    if radius == 0.0 {
        cam.lens = None;
        return Ok(());
    }
    let focal_distance = args
        .focal_distance
        .or(current.map(|l| l.focal_distance))
        .unwrap_or_else(|| cam.camera_from_world().point(centre).z.abs());
    let lens = lambert::ThinLens { aperture_radius: radius, focal_distance };
    lens.validate().map_err(|e| anyhow::anyhow!("--aperture / --focal-distance: {e}"))?;
    cam.lens = Some(lens);
    cam.validate().map_err(|e| anyhow::anyhow!("--aperture: {e}"))?;
    Ok(())
}

/// `--shutter OPEN CLOSE` on the render camera.
fn apply_shutter(scene: &mut lambert::Scene, camera: usize, args: &RenderArgs) -> Result<()> {
    let Some(times) = &args.shutter else { return Ok(()) };
    let cam =
        scene.cameras.get_mut(camera).ok_or_else(|| anyhow::anyhow!("--shutter: the scene has no camera {camera}"))?;
    cam.shutter = lambert::Shutter { open: times[0], close: times[1] };
    cam.shutter.validate().map_err(|e| anyhow::anyhow!("--shutter: {e}"))?;
    Ok(())
}

/// `<scene stem>.png` in the current folder (`bunny.ply.gz` → `bunny.png`).
fn default_output(scene: &Path) -> PathBuf {
    let name = scene.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let name = name.strip_suffix(".gz").unwrap_or(&name);
    let stem = Path::new(name).file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let stem = if stem.is_empty() { "render".to_string() } else { stem };
    PathBuf::from(format!("{stem}.png"))
}

/// Applies every `--set`, then the dedicated flags, to the scene's settings, and checks the
/// result.
fn apply_args(settings: &mut RenderSettings, args: &RenderArgs) -> lambert::Result<()> {
    for assignment in &args.sets {
        settings.set_assignment(assignment)?;
    }
    let flags: [(&str, Option<Value>); 11] = [
        ("width", args.width.map(Value::from)),
        ("height", args.height.map(Value::from)),
        ("spp", args.spp.map(Value::from)),
        ("time_limit", args.time_limit.map(Value::from)),
        ("seed", args.seed.map(Value::from)),
        ("threads", args.threads.map(Value::from)),
        ("camera", args.camera.map(Value::from)),
        ("renderer", args.renderer.as_deref().map(Value::from)),
        ("shading", args.shading.as_deref().map(Value::from)),
        ("specular", args.specular.as_deref().map(Value::from)),
        ("visibility", args.visibility.as_deref().map(Value::from)),
    ];
    for (key, value) in flags {
        if let Some(v) = value {
            settings.set(key, v)?;
        }
    }
    if !args.aovs.is_empty() {
        settings.set("aovs", args.aovs.clone())?;
    }
    settings.validate()
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Wrapper {
        #[command(flatten)]
        args: RenderArgs,
    }

    fn parse(argv: &[&str]) -> RenderArgs {
        Wrapper::try_parse_from(std::iter::once("render").chain(argv.iter().copied())).unwrap().args
    }

    #[test]
    fn flags_win_over_set_and_set_over_the_scene() {
        let mut s = RenderSettings::default().with("width", 10).and_then(|s| s.with("spp", 2)).unwrap();
        let args = parse(&["s.toml", "--set", "width=20", "--width", "30", "--set", "height=7", "--aov", "depth"]);
        apply_args(&mut s, &args).unwrap();
        assert_eq!((s.film.width, s.film.height, s.sampling.spp), (30, 7, 2));
        assert_eq!(s.film.aovs, vec![Aov::Depth]);
        let args =
            parse(&["s.toml", "--shading", "flat", "--specular", "phong", "--aov", "object_id", "--aov", "albedo"]);
        let mut s = RenderSettings::default();
        apply_args(&mut s, &args).unwrap();
        assert_eq!(s.shading.mode, ShadingMode::Flat);
        assert_eq!(s.shading.specular, SpecularModel::Phong);
        assert_eq!(s.film.aovs, vec![Aov::ObjectId, Aov::Albedo]);
        let args = parse(&["s.toml", "--set", "renderer=raster", "--renderer", "raytrace"]);
        let mut s = RenderSettings::default();
        apply_args(&mut s, &args).unwrap();
        assert_eq!(s.renderer, Renderer::Raytrace);
    }

    #[test]
    fn default_output_is_the_scene_stem_in_the_current_folder() {
        assert_eq!(default_output(Path::new("scenes/room.toml")), PathBuf::from("room.png"));
        assert_eq!(default_output(Path::new("/m/dragon.ply.gz")), PathBuf::from("dragon.png"));
    }
}
