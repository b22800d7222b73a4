//! A render loop in Rust, the reference for the Python package's per-frame overhead
//! (`crates/lambert-py/bench/loop_overhead.py` runs the same loop through `lambert.render`;
//! `scripts/bench_python.sh` runs both): loads a scene or model file, prepares it once, and
//! renders it `--frames` times at `--width` × `--height`, reporting the median and best frame.
//!
//!     cargo run --release -p lambert --example render_loop -- MODEL [--frames 100] [--width 640] [--height 480]

use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args.first().ok_or("usage: render_loop MODEL [--frames N] [--width W] [--height H]")?;
    let flag = |name: &str, default: u32| -> Result<u32, Box<dyn std::error::Error>> {
        match args.iter().position(|a| a == name) {
            Some(i) => Ok(args.get(i + 1).ok_or(format!("{name} needs a value"))?.parse()?),
            None => Ok(default),
        }
    };
    let (frames, width, height) = (flag("--frames", 100)?, flag("--width", 640)?, flag("--height", 480)?);
    let loaded = lambert::load(std::path::Path::new(path))?;
    let prepared = lambert::Prepared::new(loaded.scene)?;
    let mut settings = loaded.settings;
    settings.set("width", width as i64)?;
    settings.set("height", height as i64)?;
    let mut times = Vec::with_capacity(frames as usize);
    let mut film = lambert::render(&prepared, &settings)?; // prepares what the renders reuse
    for _ in 0..frames {
        let t = Instant::now();
        film = lambert::render(&prepared, &settings)?;
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    std::hint::black_box(&film);
    times.sort_by(f64::total_cmp);
    let name = std::path::Path::new(path).file_name().map_or(path.clone(), |n| n.to_string_lossy().into_owned());
    println!(
        "RESULT rust render_loop {name} {width}x{height} frames {frames} median_ms {:.3} best_ms {:.3}",
        times[times.len() / 2],
        times[0]
    );
    Ok(())
}
