//! `lambert bsp2d`: build a 2D BSP tree over oriented line segments and draw it as SVG (the
//! partition lines, the segments coloured by their depth in the tree, and the tree itself).
//!
//! The segments come from a text file, one segment per line as `x0 y0 x1 y1` (from (x0, y0)
//! to (x1, y1); its front is the left side of that direction; `#` starts a comment, blank
//! lines are ignored), or are `--random N` segments generated from `--seed S`. The algorithm
//! and the drawing are `lambert::raster::visibility::bsp2d`'s.

use anyhow::{bail, Context, Result};
use clap::Args;
use lambert::visibility::{random_segments, read_segments, Bsp2dTree, BspSettings, PartitionChoice};
use lambert::Vec2;
use std::path::PathBuf;

/// The most random segments `--random` accepts (the drawing stays readable well below).
const MAX_RANDOM: usize = 100_000;

/// Arguments of `lambert bsp2d`.
#[derive(Debug, Args)]
pub struct Bsp2dArgs {
    /// A segment file: one segment per line, `x0 y0 x1 y1`; `#` starts a comment.
    #[arg(conflicts_with = "random", required_unless_present = "random")]
    pub input: Option<PathBuf>,
    /// Generate N random segments instead of reading a file.
    #[arg(long, value_name = "N")]
    pub random: Option<usize>,
    /// Seed of `--random` and of the partition choice.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// The SVG file to write.
    #[arg(short, long, value_name = "FILE.svg")]
    pub output: PathBuf,
    /// Partition choice: `least-crossing` (the notes' heuristic) or `first-polygon`.
    #[arg(long, default_value = "least-crossing", value_parser = clap::builder::PossibleValuesParser::new(PartitionChoice::NAMES))]
    pub choice: String,
    /// Candidate lines per node for `least-crossing`.
    #[arg(long, value_name = "N", default_value_t = 8)]
    pub candidates: u32,
    /// A viewpoint `X,Y`: drawn as a dot, with every segment numbered in its back-to-front order.
    #[arg(long, value_name = "X,Y", allow_negative_numbers = true)]
    pub eye: Option<String>,
}

fn parse_eye(s: &str) -> Result<Vec2> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [x, y] = parts.as_slice() else { bail!("invalid --eye: `{s}` is not `X,Y`") };
    let num = |v: &str| -> Result<f32> {
        let f: f32 = v.parse().with_context(|| format!("invalid --eye: `{v}` is not a number"))?;
        if !f.is_finite() {
            bail!("invalid --eye: `{v}` is not finite");
        }
        Ok(f)
    };
    Ok(Vec2::new(num(x)?, num(y)?))
}

/// Runs `lambert bsp2d`: writes the SVG and prints the tree's statistics.
///
/// # Errors
/// Bad arguments, an unreadable or malformed segment file, a failed write.
pub fn run(args: Bsp2dArgs) -> Result<()> {
    let choice: PartitionChoice = args.choice.parse().context("invalid --choice")?;
    if args.candidates == 0 {
        bail!("invalid --candidates: must be at least 1");
    }
    let eye = args.eye.as_deref().map(parse_eye).transpose()?;
    let (segments, what) = match (&args.input, args.random) {
        (Some(path), None) => (crate::about_file(read_segments(path), "reading", path)?, path.display().to_string()),
        (None, Some(n)) => {
            if n == 0 || n > MAX_RANDOM {
                bail!("invalid --random: {n} (expected 1 to {MAX_RANDOM})");
            }
            (random_segments(n, args.seed), format!("{n} random segments (seed {})", args.seed))
        }
        _ => bail!("give a segment file or --random N, not both"),
    };
    if segments.is_empty() {
        bail!("{what}: no segments");
    }
    let settings = BspSettings { choice, candidates: args.candidates, seed: args.seed };
    let tree = Bsp2dTree::build(&segments, &settings);
    std::fs::write(&args.output, tree.to_svg(eye)).with_context(|| format!("writing {}", args.output.display()))?;
    let s = tree.stats();
    println!("{what}: {} segments", segments.len());
    println!(
        "BSP ({}): {} nodes, depth {}, {} splits, {} fragments",
        args.choice, s.nodes, s.depth, s.splits, s.fragments
    );
    println!("wrote {}", args.output.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eye_parses_and_rejects_bad_input() {
        assert_eq!(parse_eye("1.5, -2").unwrap(), Vec2::new(1.5, -2.0));
        assert!(parse_eye("1").unwrap_err().to_string().contains("X,Y"));
        assert!(parse_eye("a,1").unwrap_err().to_string().contains("`a`"));
        assert!(parse_eye("inf,1").is_err());
    }
}
