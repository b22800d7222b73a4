//! `lambert panorama capture|stitch|view`: image-based rendering's panoramas
//! (`lambert::ibr`). The algorithms are the library's; this parses arguments, loads, calls
//! and writes. Outputs are checked before anything renders and written through a temporary
//! file, so an error never leaves half an output.

use crate::about_file;
use anyhow::{bail, Context, Result};
use clap::builder::PossibleValuesParser;
use clap::{Args, Subcommand};
use lambert::camera::Panorama;
use lambert::ibr::{self, manifest::Manifest, Blend, CubeMap, Orientation, PanoramaFormat, Source, Unrolled};
use lambert::output::{check_not_inputs, check_output_path, write_film};
use lambert::{Film, Image, OutputSettings, Projection, Renderer, Vec3};
use std::path::{Path, PathBuf};

/// `lambert panorama ...`.
#[derive(Debug, Args)]
pub struct PanoramaArgs {
    #[command(subcommand)]
    command: PanoramaCommand,
}

#[derive(Debug, Subcommand)]
enum PanoramaCommand {
    /// Render a panorama about a scene camera's eye: equirectangular, cube (six 90° faces, a
    /// 6:1 strip) or cylindrical.
    Capture(CaptureArgs),
    /// Stitch perspective views with known rotations into a panorama: views rendered round a
    /// scene camera's eye, or the images of a manifest.
    Stitch(StitchArgs),
    /// Re-project a view (any direction and field of view) from a panorama file.
    View(ViewArgs),
}

/// What loads and renders a scene.
#[derive(Debug, Args)]
struct SceneArgs {
    /// Which pipeline renders (setting `renderer`; the rasterizer captures through a cube).
    #[arg(long, value_parser = PossibleValuesParser::new(Renderer::NAMES))]
    renderer: Option<String>,
    /// Antialiasing samples per pixel (setting `spp`).
    #[arg(long)]
    spp: Option<u32>,
    /// The scene camera whose eye and frame the panorama has (setting `camera`).
    #[arg(long)]
    camera: Option<usize>,
    /// Any render setting as key=value (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// A folder whose files the scene may name besides its own (repeatable).
    #[arg(long = "allow-path", value_name = "DIR")]
    allow_paths: Vec<PathBuf>,
}

#[derive(Debug, Args)]
struct CaptureArgs {
    /// The scene file (.toml) or model.
    scene: PathBuf,
    /// Output image (.exr linear, or .png).
    #[arg(short, long, value_name = "FILE")]
    output: PathBuf,
    /// Panorama layout.
    #[arg(long, default_value = "equirect", value_parser = PossibleValuesParser::new(PanoramaFormat::NAMES))]
    format: String,
    /// Width of an equirectangular or cylindrical panorama (a cube's faces are size/4).
    #[arg(long, default_value_t = 1024)]
    size: u32,
    /// Height of a cylindrical panorama (default: size/2; an equirect is always size/2).
    #[arg(long)]
    height: Option<u32>,
    /// Horizontal field of view of a cylindrical panorama, degrees.
    #[arg(long, default_value_t = 360.0)]
    hfov: f32,
    #[command(flatten)]
    scene_args: SceneArgs,
}

#[derive(Debug, Args)]
struct StitchArgs {
    /// The scene to render the views from (or give --manifest).
    #[arg(required_unless_present = "manifest", conflicts_with = "manifest")]
    scene: Option<PathBuf>,
    /// A TOML manifest of images and their rotations (yaw_deg, pitch_deg, roll_deg, fov_deg).
    #[arg(long, value_name = "FILE")]
    manifest: Option<PathBuf>,
    /// Output panorama (.exr or .png).
    #[arg(short, long, value_name = "FILE")]
    output: PathBuf,
    /// Panorama layout: equirect or cylinder.
    #[arg(long, default_value = "equirect", value_parser = ["equirect", "cylinder"])]
    format: String,
    /// Panorama width (height: width/2).
    #[arg(long, default_value_t = 1024)]
    size: u32,
    /// Views rendered round the horizon (per pitch).
    #[arg(long, default_value_t = 8)]
    views: u32,
    /// Pitches of the rings of views, degrees (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "0", allow_negative_numbers = true)]
    pitch: Vec<f32>,
    /// Vertical field of view of each rendered view, degrees.
    #[arg(long, default_value_t = 60.0)]
    fov: f32,
    /// Rendered view size, pixels.
    #[arg(long, num_args = 2, value_names = ["W", "H"], default_values_t = [320, 240])]
    view_size: Vec<u32>,
    /// Blending.
    #[arg(long, default_value = "feather", value_parser = ["feather", "multiband"])]
    blend: String,
    /// Pyramid levels of multi-band blending.
    #[arg(long, default_value_t = 5)]
    levels: u32,
    /// Also write the rendered views and their manifest into this folder.
    #[arg(long, value_name = "DIR")]
    save_views: Option<PathBuf>,
    #[command(flatten)]
    scene_args: SceneArgs,
}

#[derive(Debug, Args)]
struct ViewArgs {
    /// The panorama (.exr, .png, .hdr): 2:1 equirect, 6:1 cube strip, or --format cylinder.
    panorama: PathBuf,
    /// Output view (.png or .exr).
    #[arg(short, long, value_name = "FILE")]
    output: PathBuf,
    /// The panorama's layout (default: cube for a 6:1 image, else equirect).
    #[arg(long, value_parser = PossibleValuesParser::new(PanoramaFormat::NAMES))]
    format: Option<String>,
    /// A cylindrical panorama's horizontal field of view, degrees.
    #[arg(long, default_value_t = 360.0)]
    hfov: f32,
    /// Turn right, degrees.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    yaw: f32,
    /// Turn up, degrees.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pitch: f32,
    /// Turn about the view axis, degrees.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    roll: f32,
    /// Look along this panorama-space direction instead (x,y,z; overrides yaw/pitch/roll).
    #[arg(long, value_name = "X,Y,Z", value_delimiter = ',', allow_negative_numbers = true)]
    look_at: Option<Vec<f32>>,
    /// Vertical field of view, degrees.
    #[arg(long, default_value_t = 60.0)]
    fov: f32,
    /// View width, pixels.
    #[arg(long, default_value_t = 640)]
    width: u32,
    /// View height, pixels.
    #[arg(long, default_value_t = 480)]
    height: u32,
}

/// Runs `lambert panorama ...`.
///
/// # Errors
/// Bad arguments or paths (checked before rendering), unreadable inputs, failed renders or
/// writes.
pub fn run(args: PanoramaArgs) -> Result<()> {
    match args.command {
        PanoramaCommand::Capture(a) => capture(a),
        PanoramaCommand::Stitch(a) => stitch(a),
        PanoramaCommand::View(a) => view(a),
    }
}

/// A scene loaded and prepared with the command line's settings, its camera and its
/// output settings.
struct Loaded {
    scene: lambert::Prepared,
    settings: lambert::RenderSettings,
    camera: lambert::Camera,
}

fn load(path: &Path, a: &SceneArgs, outputs: &[PathBuf]) -> Result<Loaded> {
    let options = lambert::LoadOptions { allow_paths: a.allow_paths.clone() };
    let loaded = about_file(lambert::load_with(path, &options), "loading", path)?;
    check_not_inputs(outputs, &loaded.sources)?;
    let mut settings = loaded.settings;
    let apply = |settings: &mut lambert::RenderSettings| -> lambert::Result<()> {
        for s in &a.sets {
            settings.set_assignment(s)?;
        }
        if let Some(r) = &a.renderer {
            settings.set("renderer", r.as_str())?;
        }
        if let Some(n) = a.spp {
            settings.set("spp", n)?;
        }
        if let Some(c) = a.camera {
            settings.set("camera", c)?;
        }
        settings.validate()
    };
    apply(&mut settings).with_context(|| format!("render settings for {}", path.display()))?;
    let camera = about_file(loaded.scene.camera(settings.camera).cloned(), "loading", path)?;
    let scene = about_file(lambert::Prepared::new(loaded.scene), "loading", path)?;
    Ok(Loaded { scene, settings, camera })
}

fn write(path: &Path, image: Image<Vec3>, output: &OutputSettings) -> Result<()> {
    let mut film = Film::blank(image.width(), image.height(), &[]);
    film.color = image;
    write_film(path, &film, output)?;
    Ok(())
}

fn capture(a: CaptureArgs) -> Result<()> {
    check_output_path(&a.output)?;
    let format: PanoramaFormat = a.format.parse()?;
    let l = load(&a.scene, &a.scene_args, std::slice::from_ref(&a.output))?;
    let image = match format {
        PanoramaFormat::Cube => {
            let size = (a.size / 4).max(1);
            ibr::capture_cube(&l.scene, &l.settings, &l.camera, size)?.to_strip()
        }
        PanoramaFormat::Equirect => {
            let p = Projection::Spherical { near: 0.1, far: 1.0 };
            ibr::capture_panorama(&l.scene, &l.settings, &l.camera, p, a.size, (a.size / 2).max(1))?.image
        }
        PanoramaFormat::Cylinder => {
            let p = Projection::Cylindrical { hfov_deg: a.hfov, near: 0.1, far: 1.0 };
            let h = a.height.unwrap_or(a.size / 2).max(1);
            ibr::capture_panorama(&l.scene, &l.settings, &l.camera, p, a.size, h)?.image
        }
    };
    eprintln!("{}: {} {}×{}", a.output.display(), format, image.width(), image.height());
    write(&a.output, image, &l.settings.output)
}

fn stitch(a: StitchArgs) -> Result<()> {
    check_output_path(&a.output)?;
    let (w, h) = (a.size, (a.size / 2).max(1));
    let mapping = match a.format.as_str() {
        "cylinder" => Unrolled::cylinder(Image::new(w, h, Vec3::ZERO), 360.0)?.mapping,
        _ => Panorama::Spherical,
    };
    let blend = if a.blend == "multiband" { Blend::MultiBand { levels: a.levels } } else { Blend::Feather };
    let (inputs, output_settings) = match (&a.scene, &a.manifest) {
        (_, Some(m)) => {
            let folder = m.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
            let manifest = Manifest::load(m)?;
            let files: Vec<PathBuf> = manifest.image.iter().map(|e| folder.join(&e.file)).collect();
            check_not_inputs(std::slice::from_ref(&a.output), &[files, vec![m.clone()]].concat())?;
            (manifest.inputs(folder)?, OutputSettings::default())
        }
        (Some(scene), None) => {
            let l = load(scene, &a.scene_args, std::slice::from_ref(&a.output))?;
            let orientations: Vec<Orientation> = a.pitch.iter().flat_map(|&p| Orientation::ring(a.views, p)).collect();
            if orientations.is_empty() {
                bail!("--views must be at least 1");
            }
            let (vw, vh) = (a.view_size[0], a.view_size[1]);
            let inputs = ibr::capture_views(&l.scene, &l.settings, &l.camera, &orientations, a.fov, vw, vh)?;
            if let Some(dir) = &a.save_views {
                save_views(dir, &inputs, &orientations, a.fov)?;
            }
            (inputs, l.settings.output)
        }
        (None, None) => bail!("give a scene or --manifest"),
    };
    let stitched = ibr::stitch(&inputs, mapping, w, h, blend)?;
    eprintln!(
        "{}: {} views stitched ({}), {}×{}, {:.1}% covered",
        a.output.display(),
        inputs.len(),
        a.blend,
        w,
        h,
        100.0 * stitched.coverage
    );
    write(&a.output, stitched.panorama.image, &output_settings)
}

/// Writes each view as `view<i>.exr` and their `manifest.toml` into `dir`.
fn save_views(dir: &Path, inputs: &[ibr::StitchInput], orientations: &[Orientation], fov: f32) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut manifest = Manifest { fov_deg: Some(fov), image: Vec::new() };
    for (i, (input, o)) in inputs.iter().zip(orientations).enumerate() {
        let file = PathBuf::from(format!("view{i}.exr"));
        write(&dir.join(&file), input.image.clone(), &OutputSettings::default())?;
        manifest.image.push(ibr::manifest::ImageEntry {
            file,
            yaw_deg: o.yaw_deg,
            pitch_deg: o.pitch_deg,
            roll_deg: o.roll_deg,
            fov_deg: None,
        });
    }
    let path = dir.join("manifest.toml");
    std::fs::write(&path, manifest.to_toml()).with_context(|| format!("writing {}", path.display()))
}

fn view(a: ViewArgs) -> Result<()> {
    check_output_path(&a.output)?;
    check_not_inputs(std::slice::from_ref(&a.output), std::slice::from_ref(&a.panorama))?;
    let image = lambert::image::io::read_image(&a.panorama)?;
    let format = match &a.format {
        Some(f) => f.parse()?,
        None if image.width() == 6 * image.height() => PanoramaFormat::Cube,
        None => PanoramaFormat::Equirect,
    };
    let source = match format {
        PanoramaFormat::Cube => Source::Cube(CubeMap::from_strip(&image)?),
        PanoramaFormat::Equirect => Source::Unrolled(Unrolled::equirect(image)?),
        PanoramaFormat::Cylinder => Source::Unrolled(Unrolled::cylinder(image, a.hfov)?),
    };
    let rotation = match &a.look_at {
        Some(d) => {
            let &[x, y, z] = d.as_slice() else { bail!("--look-at takes three numbers x,y,z, not {}", d.len()) };
            ibr::looking_at(Vec3::new(x, y, z), Vec3::Y).context("--look-at")?
        }
        None => Orientation { yaw_deg: a.yaw, pitch_deg: a.pitch, roll_deg: a.roll }.pano_from_view(),
    };
    let out = ibr::reproject(&source, rotation, a.fov, a.width, a.height)?;
    write(&a.output, out, &OutputSettings::default())
}
