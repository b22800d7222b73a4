//! `lambert bench`: times the rasterizer on the peers' benchmark scenes
//! (`lambert_bench::benchmark_scene`) or on any model framed like them, and prints
//! machine-readable `RESULT` lines beside the peer scripts' (`../shared/bench/peers/`).
//!
//! ```text
//! lambert bench --mesh sphere_1m --frames 10 --cull
//! RESULT lambert raster sphere_1m cull best_ms 61.20 median_ms 63.02 tris 1310720
//! lambert bench --mesh dragon_vrip.ply.gz
//! RESULT lambert load dragon_vrip.ply.gz ms 812.4
//! ```

use anyhow::{bail, Context};
use lambert::{Prepared, RenderSettings, Scene, Stat, VisibilityKind};
use lambert_bench::{
    benchmark_scene, displaced_icosphere, framed_benchmark_scene, textured_benchmark_scene, SPHERE_1M_SUBDIVISIONS,
    SPHERE_20K_SUBDIVISIONS,
};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options of `lambert bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// `sphere_1m` (1,310,720 triangles), `sphere_20k` (20,480), or a model file (OBJ, glTF,
    /// PLY, .ply.gz) framed like the sphere
    #[arg(long, default_value = "sphere_1m")]
    pub mesh: String,
    /// Timed frames
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub frames: u32,
    /// Untimed warm-up frames before the timed ones
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(0..=1000))]
    pub warmup: u32,
    /// Cull back faces
    #[arg(long)]
    pub cull: bool,
    /// Hidden-surface method; for `bsp` the tree is built once (its build time is reported)
    /// and every frame only traverses it, as for a moving camera
    #[arg(long, default_value = "zbuffer", value_parser = clap::builder::PossibleValuesParser::new(VisibilityKind::NAMES))]
    pub visibility: String,
    /// Worker threads (0 = one per core)
    #[arg(short = 't', long, default_value_t = 0)]
    pub threads: usize,
    /// Image width (default 1920)
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height (default 1080)
    #[arg(long)]
    pub height: Option<u32>,
    /// Write the last frame to this image (.png or .exr)
    #[arg(short = 'o', long)]
    pub output: Option<PathBuf>,
    /// For a model file: only time loading it, `--load-repeats` times; no rendering
    #[arg(long)]
    pub load_only: bool,
    /// For a model file: how many times to load it (the best time is reported)
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub load_repeats: u32,
    /// The textured variant: the albedo from a 2048² RGBA8 texture by spherical mapping,
    /// trilinear (`lambert_bench::textured_benchmark_scene`; bench_gl_textured.py times the
    /// same with llvmpipe)
    #[arg(long)]
    pub texture: bool,
    /// A render setting, KEY=VALUE, as `lambert render --set` (repeatable), applied after the
    /// benchmark's own: `--set fragment_batch=false`, `--set shadow_maps=true`
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// Milliseconds since `t`.
pub(crate) fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// The median of a non-empty list (the mean of the two middle values for an even count, as
/// Python's `statistics.median` in the peer scripts).
pub(crate) fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}

/// Loads a model file `repeats` times, printing the best load time; returns the model.
fn load_timed(path: &Path, repeats: u32) -> anyhow::Result<Scene> {
    let label = path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
    let mut best = f64::INFINITY;
    let mut model = None;
    for _ in 0..repeats {
        let t = Instant::now();
        let scene = lambert::load_model(path).with_context(|| format!("loading model {}", path.display()))?;
        best = best.min(ms_since(t));
        model = Some(scene);
    }
    println!("RESULT lambert load {label} ms {best:.1}");
    model.context("no load was run")
}

/// Runs `lambert bench`.
///
/// # Errors
/// A model file that does not load, invalid settings, a failed render or output file.
pub fn run(args: BenchArgs) -> anyhow::Result<()> {
    // Build the scene once.
    let t = Instant::now();
    let scene_of = |mesh| if args.texture { textured_benchmark_scene(mesh) } else { benchmark_scene(mesh) };
    let (label, (scene, mut settings)) = match args.mesh.as_str() {
        "sphere_1m" => ("sphere_1m".to_string(), scene_of(displaced_icosphere(SPHERE_1M_SUBDIVISIONS))),
        "sphere_20k" => ("sphere_20k".to_string(), scene_of(displaced_icosphere(SPHERE_20K_SUBDIVISIONS))),
        path if args.texture => bail!("--texture needs sphere_1m or sphere_20k for --mesh, not {path}"),
        path => {
            let path = Path::new(path);
            if !path.is_file() {
                bail!("--mesh {}: not sphere_1m, sphere_20k or an existing model file", path.display());
            }
            let model = load_timed(path, args.load_repeats)?;
            if args.load_only {
                return Ok(());
            }
            let label = path.file_name().map_or_else(|| "model".into(), |n| n.to_string_lossy().into_owned());
            (label, framed_benchmark_scene(model))
        }
    };
    if args.load_only {
        bail!("--load-only needs a model file for --mesh, not {}", args.mesh);
    }
    let setup_ms = ms_since(t);
    apply_args(&mut settings, &args).context("bench settings")?;
    let scene = Prepared::new(scene).with_context(|| format!("benchmark scene {label}"))?;
    if let Some(out) = &args.output {
        lambert::output::check_output_path(out).with_context(|| format!("output {}", out.display()))?;
    }
    let tris = scene.scene().triangle_count();
    let cull = if args.cull { "cull" } else { "nocull" };
    eprintln!(
        "bench {label}: {tris} triangles, {}x{}, {cull}, threads {}, scene built in {setup_ms:.1} ms",
        settings.film.width,
        settings.film.height,
        if args.threads == 0 { "all".to_string() } else { args.threads.to_string() },
    );

    // The prepared scene builds what the frames need once (the BSP tree: one tree for every
    // frame, as for a moving camera), on this first render.
    let first = lambert::render(&scene, &settings).context("rendering the preparation frame")?;
    if args.visibility == "bsp" {
        let stat = |s: Stat| first.stats.get(s).unwrap_or(f64::NAN);
        println!(
            "RESULT lambert bsp {label} build_ms {:.2} nodes {} depth {} splits {} fragments {}",
            stat(Stat::BspBuildMs),
            stat(Stat::BspNodes),
            stat(Stat::BspDepth),
            stat(Stat::BspSplits),
            stat(Stat::BspFragments)
        );
    }
    // Every frame renders into the last one's film (`render_into`), as an animation or a
    // dataset generator would: the colour buffer's memory is reused.
    let mut film = first;
    // Warm up, then time each frame.
    for _ in 0..args.warmup {
        lambert::render_into(&scene, &settings, &mut film).context("rendering a warm-up frame")?;
    }
    let mut times = Vec::with_capacity(args.frames as usize);
    for i in 0..args.frames {
        let t = Instant::now();
        lambert::render_into(&scene, &settings, &mut film).context("rendering a timed frame")?;
        let ms = ms_since(t);
        println!("frame {i} ms {ms:.2}");
        times.push(ms);
    }
    let last = Some(film);
    times.sort_by(f64::total_cmp);
    let mut variant = String::new();
    if args.visibility != "zbuffer" {
        variant += &format!(" {}", args.visibility);
    }
    if args.texture {
        variant += " textured";
    }
    if settings.raster.shadows.enabled {
        variant += " shadow";
    }
    println!(
        "RESULT lambert raster {label} {cull}{variant} best_ms {:.2} median_ms {:.2} tris {tris}",
        times[0],
        median(&times)
    );

    if let (Some(out), Some(film)) = (&args.output, &last) {
        let written = lambert::output::write_film(out, film, &settings.output)
            .with_context(|| format!("writing {}", out.display()))?;
        for p in written {
            println!("OUTPUT {}", p.display());
        }
    }
    Ok(())
}

/// The bench's command-line settings over the benchmark's own.
fn apply_args(settings: &mut RenderSettings, args: &BenchArgs) -> lambert::Result<()> {
    if let Some(w) = args.width {
        settings.set("width", w)?;
    }
    if let Some(h) = args.height {
        settings.set("height", h)?;
    }
    settings.set("threads", args.threads)?;
    settings.set("cull_backfaces", args.cull)?;
    settings.set("visibility", args.visibility.as_str())?;
    // Time the algorithm, not its diagnosis.
    settings.set("painter_check", false)?;
    for a in &args.set {
        settings.set_assignment(a)?;
    }
    settings.validate()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_matches_python_statistics() {
        assert_eq!(median(&[3.0]), 3.0);
        assert_eq!(median(&[1.0, 2.0, 10.0]), 2.0);
        assert_eq!(median(&[1.0, 2.0, 4.0, 10.0]), 3.0);
    }
}
