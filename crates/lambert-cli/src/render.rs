//! `lambert render`: load a scene or model, apply the command-line settings, render, write.
//!
//! Settings come from three places, applied in this order to one table (later wins): the
//! scene file's `[render]` table, every `--set key=value` (in command-line order), then the
//! dedicated flags (`--width`, `--spp`, `--aov`, ...). A dedicated flag therefore always wins
//! over a `--set` of the same key. Both go through [`lambert::settings::apply_override`], so
//! they accept exactly the names and values of the scene file.

use crate::about_file;
use crate::progress::Bar;
use anyhow::{Context, Result};
use clap::builder::PossibleValuesParser;
use clap::Args;
use lambert::image::io::{check_output_path, write_film};
use lambert::settings::{apply_override, Aov};
use lambert::RenderSettings;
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
    /// Seed of every random choice (setting `seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads, 0 = one per core (setting `threads`).
    #[arg(short = 't', long)]
    pub threads: Option<usize>,
    /// Which pipeline renders (setting `renderer`).
    #[arg(long, value_parser = PossibleValuesParser::new(["raster", "raytrace"]))]
    pub renderer: Option<String>,
    /// Default shading mode (setting `shading`).
    #[arg(long, value_parser = PossibleValuesParser::new(["flat", "gouraud", "phong"]))]
    pub shading: Option<String>,
    /// Specular model (setting `specular`).
    #[arg(long, value_parser = PossibleValuesParser::new(["phong", "blinn"]))]
    pub specular: Option<String>,
    /// Hidden-surface method (setting `visibility`).
    #[arg(long, value_parser = PossibleValuesParser::new(["zbuffer", "painter", "bsp"]))]
    pub visibility: Option<String>,
    /// An extra output (repeatable); replaces the scene's `aovs` list.
    #[arg(long = "aov", value_name = "NAME", value_parser = PossibleValuesParser::new(Aov::ALL.map(|a| a.name())))]
    pub aovs: Vec<String>,
    /// Any render setting as key=value, e.g. --set tonemap=aces (repeatable; dedicated flags win).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Index of the scene camera to render through (setting `camera`).
    #[arg(long)]
    pub camera: Option<usize>,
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
    let mut loaded = about_file(lambert::scene::load::load_path(&args.scene), "loading", &args.scene)?;
    let settings = settings_from(&mut loaded.settings, &args)
        .with_context(|| format!("render settings for {}", args.scene.display()))?;
    let loaded_in = started.elapsed();

    let progress = Bar::new(args.quiet);
    let started = Instant::now();
    let film =
        about_file(lambert::render_with_progress(&loaded.scene, &settings, &progress), "rendering", &args.scene)?;
    let rendered_in = started.elapsed();
    progress.finish();

    let written = write_film(&output, &film, &settings)?;
    if !args.quiet {
        for line in &film.log {
            eprintln!("warning: {line}");
        }
    }
    if args.stats {
        for (name, value) in &film.stats {
            eprintln!("  {name}: {value:.1}");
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
            loaded.scene.triangle_count(),
            settings.spp,
            loaded_in.as_secs_f64(),
            rendered_in.as_secs_f64(),
        );
    }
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

/// Applies `--set`, then the dedicated flags, to the scene's `[render]` table and reads the
/// settings from it.
fn settings_from(table: &mut toml::Table, args: &RenderArgs) -> Result<RenderSettings> {
    for assignment in &args.sets {
        apply_override(table, assignment)?;
    }
    let mut flags: Vec<String> = Vec::new();
    let mut flag = |key: &str, value: Option<String>| {
        if let Some(v) = value {
            flags.push(format!("{key}={v}"));
        }
    };
    flag("width", args.width.map(|v| v.to_string()));
    flag("height", args.height.map(|v| v.to_string()));
    flag("spp", args.spp.map(|v| v.to_string()));
    flag("seed", args.seed.map(|v| v.to_string()));
    flag("threads", args.threads.map(|v| v.to_string()));
    flag("camera", args.camera.map(|v| v.to_string()));
    flag("renderer", args.renderer.as_ref().map(|v| format!("\"{v}\"")));
    flag("shading", args.shading.as_ref().map(|v| format!("\"{v}\"")));
    flag("specular", args.specular.as_ref().map(|v| format!("\"{v}\"")));
    flag("visibility", args.visibility.as_ref().map(|v| format!("\"{v}\"")));
    if !args.aovs.is_empty() {
        // The names were checked by clap against `Aov::ALL`, so they need no escaping.
        let list: Vec<String> = args.aovs.iter().map(|a| format!("\"{a}\"")).collect();
        flag("aovs", Some(format!("[{}]", list.join(", "))));
    }
    for assignment in &flags {
        apply_override(table, assignment)?;
    }
    Ok(RenderSettings::from_table(table)?)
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
        let mut table = toml::Table::new();
        table.insert("width".into(), toml::Value::Integer(10));
        table.insert("spp".into(), toml::Value::Integer(2));
        let args = parse(&["s.toml", "--set", "width=20", "--width", "30", "--set", "height=7", "--aov", "depth"]);
        let s = settings_from(&mut table, &args).unwrap();
        assert_eq!((s.width, s.height, s.spp), (30, 7, 2));
        assert_eq!(s.aovs, vec![Aov::Depth]);
        let args =
            parse(&["s.toml", "--shading", "flat", "--specular", "phong", "--aov", "object_id", "--aov", "albedo"]);
        let s = settings_from(&mut toml::Table::new(), &args).unwrap();
        assert_eq!(s.shading, lambert::shading::ShadingMode::Flat);
        assert_eq!(s.specular, lambert::shading::SpecularModel::Phong);
        assert_eq!(s.aovs, vec![Aov::ObjectId, Aov::Albedo]);
        let args = parse(&["s.toml", "--set", "renderer=raster", "--renderer", "raytrace"]);
        let s = settings_from(&mut toml::Table::new(), &args).unwrap();
        assert_eq!(s.renderer, lambert::settings::Renderer::Raytrace);
    }

    #[test]
    fn default_output_is_the_scene_stem_in_the_current_folder() {
        assert_eq!(default_output(Path::new("scenes/room.toml")), PathBuf::from("room.png"));
        assert_eq!(default_output(Path::new("/m/dragon.ply.gz")), PathBuf::from("dragon.png"));
    }
}
