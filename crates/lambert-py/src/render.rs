//! `lambert.render` and its `lambert.Result`: settings by the one key table
//! (`RenderSettings::set`), the render on a worker thread with the GIL released, Ctrl-C and
//! progress callbacks through `lambert::Progress`, and the film as numpy arrays.
//!
//! The calling thread waits for the render without the GIL and, every
//! [`SIGNAL_CHECK`], takes it to run Python's signal handlers: a `KeyboardInterrupt` (or an
//! exception raised by the progress callback) cancels the render, which stops at its next
//! tile and returns `lambert::Error::Cancelled`; the Python exception is then raised.

use crate::camera::PyCamera;
use crate::convert;
use crate::errors::{guarded, panicked, IntoPy};
use crate::pickle;
use crate::scene::PyScene;
use lambert::{Aov, AovImage, Film, OutputSettings, RenderSettings};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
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
    Given(lambert::Camera),
}

/// Renders ``scene`` and returns a :class:`Result`.
///
/// ``camera``: ``None`` (the scene's camera of the setting ``camera``, default 0), an index
/// or name of a scene camera, or a :class:`Camera`. Settings start from the scene file's
/// ``[render]`` table; ``width``, ``height``, ``renderer`` (``"raster"`` or
/// ``"raytrace"``), ``spp``, ``seed``, ``threads``, ``aovs`` (a list of AOV names) and any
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
                View::Given(c.borrow().camera.clone())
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
    let reporter = Reporter {
        cancel: AtomicBool::new(false),
        callback: progress.filter(|p| !p.is_none()).map(|p| p.clone().unbind()),
        error: Mutex::new(None),
    };
    let interrupted = std::cell::RefCell::new(None::<PyErr>);
    let outcome = std::thread::scope(|scope| {
        let (tx, rx) = std::sync::mpsc::channel();
        let (prepared, s, view, reporter) = (&*prepared, &s, &view, &reporter);
        scope.spawn(move || {
            let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| match view {
                View::Scene => lambert::render_with_progress(prepared, s, reporter),
                View::Given(camera) => lambert::render_view(prepared, s, camera, reporter),
            }));
            // (The receiver waits until this is sent.)
            let _ = tx.send(result);
        });
        let rx = Mutex::new(rx);
        loop {
            let waited = py.allow_threads(|| rx.lock().unwrap_or_else(|p| p.into_inner()).recv_timeout(SIGNAL_CHECK));
            match waited {
                Ok(result) => break result,
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                    if let Err(e) = py.check_signals() {
                        interrupted.borrow_mut().get_or_insert(e);
                        reporter.cancel.store(true, Ordering::Relaxed);
                    }
                }
                Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                    break Err(Box::new("the render thread ended without a result"));
                }
            }
        }
    });
    if let Some(e) = interrupted.into_inner() {
        return Err(e);
    }
    if let Some(e) = reporter.error.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    let film = outcome.map_err(panicked)?.py()?;
    Ok(PyRenderResult { film, output: s.output })
}

/// A pickled result.
#[derive(serde::Serialize, serde::Deserialize)]
struct PickledResult<'a> {
    film: std::borrow::Cow<'a, Film>,
    output: OutputSettings,
}

/// What a render produced: linear float colour, the requested AOVs, statistics.
///
/// Every array property returns a new numpy array (H × W [× C], row 0 at the top); AOV
/// properties raise ``ValueError`` when the render did not ask for that AOV (``aovs=[...]``).
///
/// Depth-like AOVs, exactly:
///
/// - ``depth``: the z-buffer value, window depth z_w = (z_ndc + 1) / 2 in [0, 1]
///   (non-linear in distance for perspective cameras); background 1.
/// - ``z_eye``: eye-space z, negative in front of the camera (a point 2 units in front has
///   z_eye = −2); background −inf.
/// - ``distance``: Euclidean distance from the eye to the surface point; background +inf.
#[pyclass(name = "Result", module = "lambert")]
pub struct PyRenderResult {
    film: Film,
    output: OutputSettings,
}

impl PyRenderResult {
    fn aov_image(&self, aov: Aov) -> PyResult<&AovImage> {
        self.film.aov(aov).ok_or_else(|| {
            pyo3::exceptions::PyValueError::new_err(format!(
                "the render has no '{}' AOV (ask for it: render(..., aovs=[\"{}\"]))",
                aov.name(),
                aov.name()
            ))
        })
    }

    fn shape(&self) -> (usize, usize) {
        (self.film.height() as usize, self.film.width() as usize)
    }

    fn array<'py, T: numpy::Element>(
        &self,
        py: Python<'py>,
        data: Vec<T>,
        channels: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (h, w) = self.shape();
        let flat = PyArray1::from_vec(py, data);
        Ok(if channels == 1 { flat.reshape([h, w])?.into_any() } else { flat.reshape([h, w, channels])?.into_any() })
    }

    fn aov_array<'py>(&self, py: Python<'py>, aov: Aov) -> PyResult<Bound<'py, PyAny>> {
        match self.aov_image(aov)? {
            AovImage::Scalar(im) => self.array(py, im.pixels().to_vec(), 1),
            AovImage::Vector(im) => self.array(py, im.pixels().iter().flat_map(|v| v.to_array()).collect(), 3),
            AovImage::Id(im) => self.array(py, im.pixels().to_vec(), 1),
        }
    }

    /// The film written to a file through the Rust writers (colour only, when `colour_only`).
    fn write(&self, path: &std::path::Path, colour_only: bool) -> lambert::Result<Vec<PathBuf>> {
        if colour_only {
            let film =
                Film { color: self.film.color.clone(), aovs: Vec::new(), stats: Default::default(), log: Vec::new() };
            lambert::output::write_film(path, &film, &self.output)
        } else {
            lambert::output::write_film(path, &self.film, &self.output)
        }
    }
}

#[pymethods]
impl PyRenderResult {
    /// Linear RGB radiance, H × W × 3 float32.
    #[getter]
    fn color<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.array(py, self.film.color.pixels().iter().flat_map(|v| v.to_array()).collect(), 3)
    }

    /// The colour as a PNG shows it: exposure, tone map (the settings ``exposure``,
    /// ``tonemap``) and sRGB encoding, H × W × 3 uint8.
    #[getter]
    fn color_u8<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let o = self.output;
        let data = self
            .film
            .color
            .pixels()
            .iter()
            .flat_map(|&c| lambert::image::tonemap::to_srgb8(c, o.exposure, o.tonemap))
            .collect();
        self.array(py, data, 3)
    }

    /// :attr:`color_u8` (sRGB, uint8).
    fn srgb<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.color_u8(py)
    }

    /// Window depth (the z-buffer value) in [0, 1], H × W float32; background 1.
    #[getter]
    fn depth<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.aov_array(py, Aov::Depth)
    }

    /// Eye-space z (negative in front of the camera), H × W float32; background −inf.
    #[getter]
    fn z_eye<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.aov_array(py, Aov::ZEye)
    }

    /// Euclidean distance from the eye, H × W float32; background +inf.
    #[getter]
    fn distance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.aov_array(py, Aov::Distance)
    }

    /// Unit shading normals in world space (AOV ``normal_world``), H × W × 3 float32;
    /// background 0.
    #[getter]
    fn normals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.aov_array(py, Aov::NormalWorld)
    }

    /// Unit shading normals in camera space (AOV ``normal_camera``), H × W × 3 float32.
    #[getter]
    fn normals_camera<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.aov_array(py, Aov::NormalCamera)
    }

    /// Diffuse reflectance after textures and vertex colours, H × W × 3 float32.
    #[getter]
    fn albedo<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.aov_array(py, Aov::Albedo)
    }

    /// Index of the object seen (``Scene.object_names``), H × W uint32; background
    /// ``lambert.NO_ID``.
    #[getter]
    fn object_id<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.aov_array(py, Aov::ObjectId)
    }

    /// Index of the material seen (``Scene.material_names``), H × W uint32; background
    /// ``lambert.NO_ID``.
    #[getter]
    fn material_id<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.aov_array(py, Aov::MaterialId)
    }

    /// Index of the triangle within its object, H × W uint32; background ``lambert.NO_ID``.
    #[getter]
    fn primitive_id<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.aov_array(py, Aov::PrimitiveId)
    }

    /// Any rendered AOV by its name (``"overdraw"``, ``"traversal_cost"``, ...).
    fn aov<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        let aov: Aov = name
            .parse()
            .map_err(|e: lambert::UnknownName| pyo3::exceptions::PyValueError::new_err(format!("invalid aov: {e}")))?;
        self.aov_array(py, aov)
    }

    /// The names of the rendered AOVs, in order.
    #[getter]
    fn aovs(&self) -> Vec<&'static str> {
        self.film.aovs.iter().map(|(a, _)| a.name()).collect()
    }

    /// Width in pixels.
    #[getter]
    fn width(&self) -> u32 {
        self.film.width()
    }

    /// Height in pixels.
    #[getter]
    fn height(&self) -> u32 {
        self.film.height()
    }

    /// What the render measured and built, by the names ``lambert render --stats`` prints
    /// (``"acceleration structures built"``, ``"raster and shade ms"``, ...), as floats.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (stat, value) in self.film.stats.iter() {
            d.set_item(stat.name(), value)?;
        }
        Ok(d)
    }

    /// Messages about this render (e.g. a painter's-algorithm view it cannot order).
    #[getter]
    fn log(&self) -> Vec<String> {
        self.film.log.clone()
    }

    /// Writes the image through the engine's writers, by extension: ``.png`` (exposure,
    /// tone map, sRGB; each AOV beside it as ``<stem>.<aov>.exr``) or ``.exr`` (linear
    /// float, AOVs as layers). Returns the paths written (``pathlib.Path``), the colour file first.
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<Vec<PathBuf>> {
        guarded(|| py.allow_threads(|| self.write(&path, false)).py())
    }

    /// The colour as PNG bytes (for Jupyter), encoded by the engine's PNG writer.
    fn _repr_png_<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        static COUNT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let n = COUNT.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir();
        let path = dir.join(format!("lambert-repr-{}-{n}.png", std::process::id()));
        let bytes = guarded(|| {
            py.allow_threads(|| {
                self.write(&path, true)?;
                let bytes = std::fs::read(&path).map_err(|e| lambert::Error::io(&path, e));
                let _ = std::fs::remove_file(&path);
                bytes
            })
            .py()
        })?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// Pickling (Ray returns a worker's piece of an image this way): the film, colour and
    /// every AOV, with its statistics and the output settings. A pickle of another Lambert
    /// version is refused.
    ///
    /// >>> import pickle
    /// >>> s = lambert.Scene.from_dict({"camera": [{"eye": [0, 0, 4], "look_at": [0, 0, 0]}],
    /// ...                              "object": [{"shape": "sphere"}]})
    /// >>> r = lambert.render(s, width=16, height=12, aovs=["object_id"])
    /// >>> q = pickle.loads(pickle.dumps(r))
    /// >>> bool((q.color == r.color).all() and (q.object_id == r.object_id).all())
    /// True
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let this = slf.borrow();
        let payload = PickledResult { film: std::borrow::Cow::Borrowed(&this.film), output: this.output };
        let bytes = pickle::encode(pickle::Kind::Result, &payload)?;
        Ok((slf.get_type().getattr("_from_bytes")?, (PyBytes::new(slf.py(), &bytes),)))
    }

    /// The result of a pickle made by ``__reduce__``.
    #[staticmethod]
    fn _from_bytes(py: Python<'_>, data: &[u8]) -> PyResult<Self> {
        let p: PickledResult = py.allow_threads(|| pickle::decode(pickle::Kind::Result, data))?;
        Ok(Self { film: p.film.into_owned(), output: p.output })
    }

    /// The ``width × height`` image of ``parts``: ``(x, y, result)`` triples, each the render
    /// of the window at ``(x, y)`` (the ``crop`` setting), pasted by the engine
    /// (``Film::paste``). Statistics are summed over the parts, log messages kept once each.
    /// Pixels no part covers hold the background of every output (black colour). Used by
    /// ``lambert.distributed``.
    #[staticmethod]
    fn _assemble(width: u32, height: u32, parts: Vec<(u32, u32, PyRef<'_, Self>)>) -> PyResult<Self> {
        lambert::image::check_size(width, height).py()?;
        let first = parts.first().ok_or_else(|| pyo3::exceptions::PyValueError::new_err("no parts to assemble"))?;
        let aovs: Vec<Aov> = first.2.film.aovs.iter().map(|(a, _)| *a).collect();
        let output = first.2.output;
        let mut film = Film::blank(width, height, &aovs);
        for (x, y, part) in &parts {
            film.paste(&part.film, *x, *y).py()?;
            for (stat, v) in part.film.stats.iter() {
                film.stats.set(stat, film.stats.get(stat).unwrap_or(0.0) + v);
            }
            for line in &part.film.log {
                if !film.log.contains(line) {
                    film.log.push(line.clone());
                }
            }
        }
        Ok(Self { film, output })
    }

    fn __repr__(&self) -> String {
        format!("<lambert.Result {}×{}, aovs {:?}>", self.film.width(), self.film.height(), self.aovs())
    }
}
