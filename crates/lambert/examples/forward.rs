//! Forward against backward ray tracing (the notes: forward tracing "wastes a ton of
//! computation as not many make it to eyepoint"), measured: prints the Markdown tables of
//! `docs/light-tracing.md`.
//!
//! For two scenes — Mitsuba's Cornell box (closed, its light facing the camera; reference:
//! Mitsuba 3's own 16384-spp render, `tests/data/cornell/`) and `scenes/light_point.toml`
//! (three balls on an open floor under a point light; reference: the path tracer at 4096
//! spp) — it reports:
//! - how many light paths would reach the eye if traced forward without connections: the
//!   expected lens hits per path for a pupil of 4 mm radius at the camera (scene units are
//!   metres), and the fraction of light paths that have any vertex the eye sees (what light
//!   tracing's connections make of them);
//! - the relative MSE against the reference and the render time of the path tracer and the
//!   light tracer at equal paths per pixel, and the cost of equal error (time × error, whose
//!   ratio is the time one needs over the other's for the same error, Monte Carlo error
//!   falling as 1/time).
//!
//!     cargo run --release -p lambert --example forward

use lambert::{Film, Prepared, RenderSettings, Stat, ThinLens, Vec3};
use std::path::Path;

const SPPS: [u32; 3] = [16, 64, 256];

/// Σ (a − b)² / (b² + 0.01) per value (the tests' relative MSE).
fn rel_mse(a: &[Vec3], b: &[Vec3]) -> f64 {
    let s: f64 = a
        .iter()
        .zip(b)
        .map(|(a, b)| f64::from(((*a - *b) * (*a - *b) / (*b * *b + Vec3::splat(0.01))).element_sum()))
        .sum();
    s / (3 * a.len()) as f64
}

/// Mitsuba's converged Cornell box at 128².
fn mitsuba_reference(root: &Path) -> Vec<Vec3> {
    let bytes = std::fs::read(root.join("crates/lambert/tests/data/cornell/mitsuba_ref_128.f32")).expect("reference");
    let floats: Vec<f32> = bytes[16..].chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect();
    floats.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect()
}

fn main() -> lambert::Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scenes = [
        ("Cornell box (closed)", "scenes/cornell_mitsuba.toml", 128, 128),
        ("three balls, open floor, point light", "scenes/light_point.toml", 128, 96),
    ];
    let mut lens_rows = Vec::new();
    let mut error_rows = Vec::new();
    let mut cost_rows = Vec::new();
    for (name, file, w, h) in scenes {
        let loaded = lambert::load(&root.join(file))?;
        let prepared = Prepared::new(loaded.scene.clone())?;
        let settings = |renderer: &str, spp: u32| -> lambert::Result<RenderSettings> {
            let mut s = loaded.settings.clone();
            (s.film.width, s.film.height) = (w, h);
            s.set_assignment(&format!("renderer={renderer}"))?;
            s.sampling.spp = spp;
            Ok(s)
        };
        let render = |s: &RenderSettings| -> lambert::Result<(Film, f64)> {
            let film = lambert::render(&prepared, s)?;
            let ms = film.stats.get(Stat::TraceShadeMs).unwrap_or(0.0);
            Ok((film, ms))
        };
        let reference = if file.contains("cornell") {
            mitsuba_reference(&root)
        } else {
            render(&settings("path", 4096)?)?.0.color.pixels().to_vec()
        };

        // The eye's pupil: the camera with a thin lens of 4 mm radius, focused on the scene.
        let mut eye_scene = loaded.scene.clone();
        let b = eye_scene.bounds();
        let camera = &mut eye_scene.cameras[loaded.settings.camera];
        let focus = ((b.min + b.max) * 0.5 - camera.eye()).dot(camera.forward()).max(0.1);
        camera.lens = Some(ThinLens { aperture_radius: 0.004, focal_distance: focus });
        let eye = lambert::render(&Prepared::new(eye_scene)?, &settings("lighttrace", 4)?)?;
        let hits = eye.stats.get(Stat::LensHits).unwrap_or(0.0);
        let seen = eye.stats.get(Stat::LightPathsSeen).unwrap_or(0.0);
        let vertices =
            eye.stats.get(Stat::LightPathVertices).unwrap_or(0.0) / eye.stats.get(Stat::LightPaths).unwrap_or(1.0);
        lens_rows.push(format!(
            "| {name} | {vertices:.2} | {hits:.2e} (1 in {:.0}) | {:.1} % |",
            1.0 / hits.max(f64::MIN_POSITIVE),
            100.0 * seen
        ));

        let mut last = [(0.0, 0.0); 2];
        for spp in SPPS {
            let mut cells = Vec::new();
            for (k, renderer) in ["path", "lighttrace"].into_iter().enumerate() {
                let (film, ms) = render(&settings(renderer, spp)?)?;
                let e = rel_mse(film.color.pixels(), &reference);
                cells.push(format!("{ms:.0} ms | {e:.2e}"));
                last[k] = (ms, e);
            }
            error_rows.push(format!("| {name} | {spp} | {} |", cells.join(" | ")));
        }
        let [(tp, ep), (tl, el)] = last;
        cost_rows.push(format!("| {name} | {:.2e} | {:.2e} | {:.2}× |", tp * ep, tl * el, (tl * el) / (tp * ep)));
    }
    println!("| scene | surface vertices per light path | expected lens hits per path, 4 mm pupil | light paths seen (light tracing) |");
    println!("| --- | ---: | ---: | ---: |");
    lens_rows.iter().for_each(|r| println!("{r}"));
    println!();
    println!("| scene | paths per pixel | path tracer: time | relative MSE | light tracer: time | relative MSE |");
    println!("| --- | ---: | ---: | ---: | ---: | ---: |");
    error_rows.iter().for_each(|r| println!("{r}"));
    println!();
    println!("| scene | path tracer: time × error (ms) | light tracer: time × error (ms) | light tracing's cost for equal error |");
    println!("| --- | ---: | ---: | ---: |");
    cost_rows.iter().for_each(|r| println!("{r}"));
    Ok(())
}
