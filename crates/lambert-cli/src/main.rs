//! `lambert`: the command-line front end of the Lambert renderer.
//!
//! Subcommands: `render` (a scene file or a bare model to PNG/EXR), `info` (what a scene
//! contains), `diff` (image metrics and a difference image), `panorama` (capture, stitch,
//! view) and `bench` (timed renders of the
//! benchmark scenes). The binary holds no algorithms: it parses arguments, calls the library
//! and reports.
//!
//! Exit codes: 0 on success; 1 when `diff` finds the images further apart than `--tolerance`;
//! 2 on any error (bad arguments, unreadable or invalid input, failed output). Every error is
//! one line on stderr starting with `error: `.

mod bench;
mod bench_trace;
mod bsp2d;
mod diff;
mod info;
mod panorama;
mod progress;
mod render;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// The Lambert CPU renderer.
#[derive(Debug, Parser)]
#[command(name = "lambert", version, about, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Render a scene file (.toml) or a model (.obj, .gltf, .glb, .ply, .ply.gz) to PNG or EXR.
    Render(Box<render::RenderArgs>),
    /// Print what a scene or model contains: counts, bounds, materials, lights, cameras.
    Info(info::InfoArgs),
    /// Compare two images: MSE, RMSE, PSNR, maximum difference; optionally write |A − B|.
    Diff(diff::DiffArgs),
    /// Time the rasterizer on the peers' benchmark scenes or on a model.
    Bench(bench::BenchArgs),
    /// Time ray casting (BVH build, closest and any hit) on the peers' benchmark meshes or a model.
    BenchTrace(bench_trace::BenchTraceArgs),
    /// Panoramas (image-based rendering): capture, stitch with known rotations, view.
    Panorama(panorama::PanoramaArgs),
    /// Build a 2D BSP tree over line segments (a file or random ones) and draw it as SVG.
    Bsp2d(bsp2d::Bsp2dArgs),
    /// List every render setting (the keys of `[render]` and `--set`): values, default, meaning.
    Settings,
}

/// The exit code of errors (usage and input errors alike, as clap uses for usage errors).
const ERROR_EXIT: u8 = 2;

fn main() -> ExitCode {
    // clap prints usage errors itself and exits with code 2 (0 for --help / --version).
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => render::run(*args).map(|()| ExitCode::SUCCESS),
        Command::Info(args) => info::run(args).map(|()| ExitCode::SUCCESS),
        Command::Diff(args) => diff::run(args),
        Command::Bench(args) => bench::run(args).map(|()| ExitCode::SUCCESS),
        Command::Panorama(args) => panorama::run(args).map(|()| ExitCode::SUCCESS),
        Command::Bsp2d(args) => bsp2d::run(args).map(|()| ExitCode::SUCCESS),
        Command::BenchTrace(args) => bench_trace::run(args).map(|()| ExitCode::SUCCESS),
        Command::Settings => {
            print!("{}", settings_table());
            Ok(ExitCode::SUCCESS)
        }
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", one_line(&e));
            ExitCode::from(ERROR_EXIT)
        }
    }
}

/// Every settings key with its default and meaning, and on the next line its values.
fn settings_table() -> String {
    let mut out = String::new();
    for k in lambert::KEYS {
        let head = format!("{} = {}", k.name, k.default_value());
        out.push_str(&format!("{head:<32} {}\n    values: {}\n", k.help, k.values));
    }
    out
}

/// The error and its causes on one line (`context: cause: cause`), skipping causes whose text
/// the message before already contains (the library's errors print their I/O source), with
/// line breaks inside a message folded into spaces.
fn one_line(e: &anyhow::Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    for cause in e.chain() {
        let text = cause.to_string().split_whitespace().collect::<Vec<_>>().join(" ");
        if parts.last().is_some_and(|last| last.contains(&text)) {
            continue;
        }
        parts.push(text);
    }
    parts.join(": ")
}

/// Adds "`doing` `path`" as context to a library error, unless its message already names
/// the path (most do: loaders and readers name the file and line).
pub(crate) fn about_file<T>(result: lambert::Result<T>, doing: &str, path: &std::path::Path) -> anyhow::Result<T> {
    result.map_err(|e| {
        let shown = path.display().to_string();
        if e.to_string().contains(&shown) {
            anyhow::Error::new(e)
        } else {
            anyhow::Error::new(e).context(format!("{doing} {shown}"))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_settings_table_lists_every_key() {
        let t = settings_table();
        assert_eq!(t.lines().count(), 2 * lambert::KEYS.len());
        assert!(t.contains("visibility = \"zbuffer\""), "{t}");
        assert!(t.contains("values: \"zbuffer\" | \"painter\" | \"bsp\""), "{t}");
    }

    #[test]
    fn errors_print_on_one_line_without_repeats() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "gone");
        let e = about_file::<()>(Err(lambert::Error::io("a.toml", io)), "loading", "a.toml".as_ref()).unwrap_err();
        assert_eq!(one_line(&e), "a.toml: gone");
        let e = about_file::<()>(Err(lambert::Error::invalid("width", "must\nbe > 0")), "loading", "b.toml".as_ref())
            .unwrap_err();
        assert_eq!(one_line(&e), "loading b.toml: invalid width: must be > 0");
    }
}
