//! The entry point: render a prepared scene with the settings' renderer.

use crate::camera::Camera;
use crate::film::Film;
use crate::frame::Frame;
use crate::prepared::Prepared;
use crate::progress::{Progress, Silent};
use crate::raster::visibility::Visibility;
use crate::settings::{RenderSettings, Renderer};
use crate::shading::Texturing;
use crate::stats::RenderStats;
use crate::trace::integrator::whitted::Whitted;
use crate::Result;

/// Renders `scene` with `settings`, through the settings' camera.
///
/// # Errors
/// Invalid settings (see [`RenderSettings::validate`]) or a missing camera;
/// [`crate::Error::Cancelled`] when the progress reporter cancelled the render.
pub fn render(scene: &Prepared, settings: &RenderSettings) -> Result<Film> {
    render_with_progress(scene, settings, &Silent)
}

/// [`render`], reporting progress.
///
/// # Errors
/// As [`render`].
pub fn render_with_progress(scene: &Prepared, settings: &RenderSettings, progress: &dyn Progress) -> Result<Film> {
    let camera = scene.scene().camera(settings.camera)?;
    render_view(scene, settings, camera, progress)
}

/// [`render`] into the film of an earlier frame, reusing its colour buffer: a program that
/// renders many frames (a turntable, a dataset) keeps one film's memory instead of
/// allocating (and the system zeroing) a new one per frame. Any size works. A missing
/// camera is found before `film` is touched; after any other error it is left empty
/// (0 × 0).
///
/// # Errors
/// As [`render`].
pub fn render_into(scene: &Prepared, settings: &RenderSettings, film: &mut Film) -> Result<()> {
    let camera = scene.scene().camera(settings.camera)?;
    let recycled = std::mem::replace(&mut film.color, crate::Image::new(0, 0, crate::Vec3::ZERO)).into_vec();
    *film = render_view_reusing(scene, settings, camera, &Silent, recycled)?;
    Ok(())
}

/// Renders `scene` through `camera` (any camera, not only the scene's: a camera path, a
/// turntable); the settings' `camera` index is ignored.
///
/// # Errors
/// Invalid settings or camera.
pub fn render_view(
    scene: &Prepared,
    settings: &RenderSettings,
    camera: &Camera,
    progress: &dyn Progress,
) -> Result<Film> {
    render_view_reusing(scene, settings, camera, progress, Vec::new())
}

/// [`render_view`], with the memory of an earlier colour buffer for the new one (the
/// rasterizer's; the ray tracer allocates its own).
fn render_view_reusing(
    scene: &Prepared,
    settings: &RenderSettings,
    camera: &Camera,
    progress: &dyn Progress,
    recycled: Vec<crate::Vec3>,
) -> Result<Film> {
    settings.validate()?;
    camera.validate()?;
    let latched = crate::progress::Latched::new(progress);
    let progress: &dyn Progress = &latched;
    let view = scene.view(camera);
    let camera = &view;
    let pool = thread_pool(settings.threads)?;
    pool.install(|| {
        // What this render built (nothing, when the prepared scene already had it), then
        // what the renderer measured.
        let mut stats = RenderStats::default();
        let texturing = Texturing {
            textures: scene.textures(settings.shading.texture_filter, &mut stats),
            filter: settings.shading.texture_filter,
        };
        let frame = Frame {
            camera,
            film: &settings.film,
            sampling: &settings.sampling,
            shading: &settings.shading,
            texturing,
            progress,
        };
        let mut film = match settings.renderer {
            Renderer::Raster => {
                crate::raster::check_camera(camera)?;
                let meshes = scene.raster(&mut stats);
                let bsp = match &settings.raster.visibility {
                    Visibility::Bsp(b) => Some(scene.bsp(&meshes, b, settings.raster.bsp_max_growth, &mut stats)?),
                    Visibility::ZBuffer | Visibility::Painter(_) => None,
                };
                crate::raster::render(&meshes, &frame, &settings.raster, bsp.as_deref(), recycled)?
            }
            Renderer::Raytrace => {
                let ts = scene.trace(&settings.trace, &mut stats);
                let whitted = Whitted {
                    scene: &ts,
                    shading: settings.shading,
                    settings: settings.trace,
                    texturing,
                    alpha: crate::trace::alpha::any(ts.scene()),
                    area_lights: Some(crate::lighting::Lights::new(ts.scene())).filter(|l| !l.is_empty()),
                };
                crate::trace::render::render(&ts, &frame, &whitted)
            }
            Renderer::Path => {
                let ts = scene.trace(&settings.trace, &mut stats);
                let path = crate::trace::integrator::path::Path::new(&ts, settings.shading, settings.trace, texturing);
                crate::trace::render::render(&ts, &frame, &path)
            }
            Renderer::LightTrace => {
                let ts = scene.trace(&settings.trace, &mut stats);
                let tracer = crate::trace::forward::LightTracer::new(&ts, settings.shading, settings.trace, texturing);
                crate::trace::forward::render(&ts, &frame, &tracer)
            }
        };
        // A cancelled render skipped tiles: its film is incomplete, and no result.
        if progress.cancelled() {
            return Err(crate::Error::Cancelled);
        }
        stats.extend(&film.stats);
        film.stats = stats;
        Ok(film)
    })
}

/// Runs `job` on the worker pool that renders with `threads` threads (0: one per core) and
/// returns without waiting for it. A render started inside `job` with the same `threads`
/// runs on that pool directly, with no hand-off between threads: for callers that keep
/// their own thread free while a frame renders (the Python package runs Python's signal
/// handlers meanwhile, for Ctrl-C). A panic in `job` aborts the process: catch it inside.
///
/// # Errors
/// When the pool cannot be created (`threads`).
pub fn spawn_on_pool(threads: usize, job: impl FnOnce() + Send + 'static) -> Result<()> {
    thread_pool(threads)?.spawn(job);
    Ok(())
}

/// The worker pool of `threads` threads (0: one per core), created on first use and kept for
/// every later render with that count: creating threads costs more than rendering a
/// thumbnail, and dataset generation renders thousands of them.
fn thread_pool(threads: usize) -> Result<std::sync::Arc<rayon::ThreadPool>> {
    use std::collections::HashMap;
    use std::sync::{Arc, Mutex, OnceLock};
    static POOLS: OnceLock<Mutex<HashMap<usize, Arc<rayon::ThreadPool>>>> = OnceLock::new();
    let mut pools = POOLS.get_or_init(Default::default).lock().unwrap_or_else(|e| e.into_inner());
    if let Some(p) = pools.get(&threads) {
        return Ok(Arc::clone(p));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| crate::Error::invalid("threads", e.to_string()))?;
    let pool = Arc::new(pool);
    // A program cycling through many thread counts keeps at most eight pools' threads.
    if pools.len() >= 8 {
        pools.clear();
    }
    pools.insert(threads, Arc::clone(&pool));
    Ok(pool)
}
