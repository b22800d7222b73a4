//! Cancellation: a render whose `Progress::cancelled` says yes stops at its next tile and
//! returns `Error::Cancelled`, for both renderers; one that never says yes is unchanged.

use lambert::{Error, Prepared, Progress};
use std::sync::atomic::{AtomicU64, Ordering};

/// Cancels once `after` progress reports are in, counting the tiles it let start.
struct CancelAfter {
    after: u64,
    reports: AtomicU64,
    started: AtomicU64,
}

impl CancelAfter {
    fn new(after: u64) -> Self {
        Self { after, reports: AtomicU64::new(0), started: AtomicU64::new(0) }
    }
}

impl Progress for CancelAfter {
    fn advance(&self, _: u64, _: u64) {
        self.reports.fetch_add(1, Ordering::Relaxed);
    }
    fn cancelled(&self) -> bool {
        let stop = self.reports.load(Ordering::Relaxed) >= self.after;
        if !stop {
            self.started.fetch_add(1, Ordering::Relaxed);
        }
        stop
    }
}

fn scene() -> (Prepared, lambert::RenderSettings) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/shading_phong.toml");
    let lambert::Loaded { scene, mut settings, .. } = lambert::load(&path).unwrap();
    settings.set("width", 256).unwrap();
    settings.set("height", 256).unwrap();
    settings.set("threads", 1).unwrap();
    (Prepared::new(scene).unwrap(), settings)
}

#[test]
fn a_cancelled_render_stops_early_and_returns_cancelled() {
    let (prepared, mut settings) = scene();
    // The rasterizer reports each 64 × 64 tile, the ray tracer each 4 × 4 tile (its samples
    // × pixels).
    for (renderer, tiles_per_report, tiles) in [("raster", 1, 16), ("raytrace", 1, 4096)] {
        settings.set("renderer", renderer).unwrap();
        let p = CancelAfter::new(2);
        let e = lambert::render_with_progress(&prepared, &settings, &p).unwrap_err();
        assert!(matches!(e, Error::Cancelled), "{renderer}: {e}");
        // One worker: the tiles of the first two reports started, none after them.
        assert_eq!(p.started.load(Ordering::Relaxed), 2 * tiles_per_report, "{renderer}");
        // Not cancelling renders every tile (and the render asks once more at the end).
        let p = CancelAfter::new(u64::MAX);
        let film = lambert::render_with_progress(&prepared, &settings, &p).unwrap();
        assert_eq!(film.width(), 256);
        assert_eq!(p.started.load(Ordering::Relaxed), tiles + 1, "{renderer}");
    }
}

/// Says stop once, at its `at`-th question, and never again.
struct StopOnce {
    at: u64,
    asked: AtomicU64,
}

impl Progress for StopOnce {
    fn advance(&self, _: u64, _: u64) {}
    fn cancelled(&self) -> bool {
        self.asked.fetch_add(1, Ordering::Relaxed) == self.at
    }
}

#[test]
fn the_first_stop_is_final() {
    // A reporter that changes its mind cannot make the render return an incomplete film.
    let (prepared, mut settings) = scene();
    for renderer in ["raster", "raytrace"] {
        settings.set("renderer", renderer).unwrap();
        let p = StopOnce { at: 1, asked: AtomicU64::new(0) };
        let e = lambert::render_with_progress(&prepared, &settings, &p).unwrap_err();
        assert!(matches!(e, Error::Cancelled), "{renderer}: {e}");
        // Asked before the first two tiles only: the second answer was final.
        assert_eq!(p.asked.load(Ordering::Relaxed), 2, "{renderer}");
    }
}
