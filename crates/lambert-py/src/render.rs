//! `lambert.render`: settings by the one key table (`RenderSettings::set`), the render on a
//! worker thread with the GIL released, Ctrl-C and progress callbacks through
//! `lambert::Progress`; what it returns is `lambert.Result` (`result.rs`).
//!
//! The render runs on the engine's worker pool (`lambert::spawn_on_pool`); the calling
//! thread waits for it without the GIL and, every
//! [`SIGNAL_CHECK`], takes it to run Python's signal handlers: a `KeyboardInterrupt` (or an
//! exception raised by the progress callback) cancels the render, which stops at its next
//! tile and returns `lambert::Error::Cancelled`; the Python exception is then raised.

use crate::camera::PyCamera;
use crate::convert;
use crate::errors::{panicked, IntoPy};
use crate::result::PyRenderResult;
use crate::scene::PyScene;
use lambert::RenderSettings;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// How often a waiting render runs Python's signal handlers (Ctrl-C).
const SIGNAL_CHECK: Duration = Duration::from_millis(50);

/// The render's `lambert::Progress`: calls the Python callback and says when to stop.
struct Reporter {
    cancel: AtomicBool,
    callback: Option<Py<PyAny>>,
    /// The callback's exception, raised after the render stops.
    error: Mutex<Option<PyErr>>,
}

impl lambert::Progress for Reporter {
    fn advance(&self, done: u64, total: u64) {
        let Some(callback) = &self.callback else { return };
        if self.cancelled() {
            return;
        }
        Python::with_gil(|py| {
            if let Err(e) = callback.call1(py, (done, total)) {
                self.error.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(e);
                self.cancel.store(true, Ordering::Relaxed);
            }
        });
    }

    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// Which camera a render looks through.
enum View {
    /// The scene's camera of the settings' `camera` index.
    Scene,
    /// Any camera.
    Given(Box<lambert::Camera>),
}

/// Renders ``scene`` and returns a :class:`Result`.
///
/// ``camera``: ``None`` (the scene's camera of the setting ``camera``, default 0), an index
/// or name of a scene camera, or a :class:`Camera`. Settings start from the scene file's
/// ``[render]`` table; ``width``, ``height``, ``renderer`` (``"raster"``, ``"raytrace"``,
/// ``"path"`` or ``"lighttrace"``), ``spp``, ``seed``, ``threads``, ``aovs`` (a list of AOV names) and any
/// other ``**settings`` are the keys of ``lambert settings`` / ``--set``, through the same
/// checks (an unknown key or a bad value raises ``ValueError`` with the CLI's message).
/// ``progress(done, total)`` is called from worker threads as tiles finish; an exception it
/// raises stops the render and is re-raised. Ctrl-C stops the render within a tile per
/// worker and raises ``KeyboardInterrupt``.
///
/// >>> s = lambert.Scene.from_dict({"camera": [{"eye": [0, 0, 4], "look_at": [0, 0, 0]}],
/// ...                              "object": [{"shape": "sphere", "radius": 1}]})
/// >>> r = lambert.render(s, width=32, height=24, aovs=["object_id"])
/// >>> r.color.shape, r.color.dtype.name, int(r.object_id[12, 16]), int(r.object_id[0, 0]) == lambert.NO_ID
/// ((24, 32, 3), 'float32', 0, True)
/// >>> lambert.render(s, widht=32)
/// Traceback (most recent call last):
/// ...
/// ValueError: ...did you mean 'width'...
#[pyfunction]
#[pyo3(signature = (scene, camera = None, *, width = None, height = None, renderer = None, spp = None, seed = None, threads = None, aovs = None, progress = None, **settings))]
#[allow(clippy::too_many_arguments)] // (the Python keyword arguments)
pub fn render(
    py: Python<'_>,
    scene: &Bound<'_, PyScene>,
    camera: Option<&Bound<'_, PyAny>>,
    width: Option<&Bound<'_, PyAny>>,
    height: Option<&Bound<'_, PyAny>>,
    renderer: Option<&Bound<'_, PyAny>>,
    spp: Option<&Bound<'_, PyAny>>,
    seed: Option<&Bound<'_, PyAny>>,
    threads: Option<&Bound<'_, PyAny>>,
    aovs: Option<&Bound<'_, PyAny>>,
    progress: Option<&Bound<'_, PyAny>>,
    settings: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyRenderResult> {
    let mut s: RenderSettings = scene.borrow().settings().clone();
    let named = [
        ("width", width),
        ("height", height),
        ("renderer", renderer),
        ("spp", spp),
        ("seed", seed),
        ("threads", threads),
        ("aovs", aovs),
    ];
    let mut set = |key: &str, value: &Bound<'_, PyAny>| -> PyResult<()> {
        let v = convert::to_setting(value, key)?;
        s.set(key, v).py()
    };
    for (key, value) in named {
        if let Some(v) = value.filter(|v| !v.is_none()) {
            set(key, v)?;
        }
    }
    if let Some(kw) = settings {
        for (k, v) in kw.iter() {
            set(&k.extract::<String>()?, &v)?;
        }
    }
    let view = match camera {
        None => View::Scene,
        Some(c) if c.is_none() => View::Scene,
        Some(c) => {
            if let Ok(c) = c.downcast::<PyCamera>() {
                View::Given(Box::new(c.borrow().camera.clone()))
            } else if c.extract::<i64>().is_ok() {
                set("camera", c)?;
                View::Scene
            } else if let Ok(name) = c.extract::<String>() {
                let found = scene.borrow().scene().cameras.iter().position(|x| x.name == name);
                match found {
                    Some(i) => {
                        s.camera = i;
                        View::Scene
                    }
                    None => {
                        let names: Vec<String> =
                            scene.borrow().scene().cameras.iter().map(|x| format!("'{}'", x.name)).collect();
                        return Err(pyo3::exceptions::PyValueError::new_err(format!(
                            "invalid camera: no camera is named '{name}' (the scene has {})",
                            if names.is_empty() { "none".to_string() } else { names.join(", ") }
                        )));
                    }
                }
            } else {
                return Err(PyTypeError::new_err(format!(
                    "camera: expected None, an index, a name or a lambert.Camera, got {}",
                    convert::type_name(c)
                )));
            }
        }
    };
    if let Some(p) = progress.filter(|p| !p.is_none()) {
        if !p.is_callable() {
            return Err(PyTypeError::new_err("progress: expected a callable progress(done, total)"));
        }
    }
    let prepared = PyScene::prepared(scene)?;
    let reporter = Arc::new(Reporter {
        cancel: AtomicBool::new(false),
        callback: progress.filter(|p| !p.is_none()).map(|p| p.clone().unbind()),
        error: Mutex::new(None),
    });
    // The render runs on the engine's worker pool (no thread of its own: no hand-off), while
    // this thread waits without the GIL and runs Python's signal handlers now and then.
    let (tx, rx) = std::sync::mpsc::channel();
    let (threads, job_settings, job_reporter) = (s.threads, s.clone(), Arc::clone(&reporter));
    lambert::spawn_on_pool(threads, move || {
        let (prepared, s, reporter) = (&*prepared, &job_settings, &*job_reporter);
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| match &view {
            View::Scene => lambert::render_with_progress(prepared, s, reporter),
            View::Given(camera) => lambert::render_view(prepared, s, camera, reporter),
        }));
        // (The receiver waits until this is sent.)
        let _ = tx.send(result);
    })
    .py()?;
    let rx = Mutex::new(rx);
    let mut interrupted = None::<PyErr>;
    let outcome = loop {
        let waited = py.allow_threads(|| rx.lock().unwrap_or_else(|p| p.into_inner()).recv_timeout(SIGNAL_CHECK));
        match waited {
            Ok(result) => break result,
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                if let Err(e) = py.check_signals() {
                    interrupted.get_or_insert(e);
                    reporter.cancel.store(true, Ordering::Relaxed);
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                break Err(Box::new("the render thread ended without a result"));
            }
        }
    };
    if let Some(e) = interrupted {
        return Err(e);
    }
    if let Some(e) = reporter.error.lock().unwrap_or_else(|p| p.into_inner()).take() {
        return Err(e);
    }
    let film = outcome.map_err(panicked)?.py()?;
    Ok(PyRenderResult::new(film, s.output))
}
