//! `lambert.Result`: what a render produced, its outputs as numpy arrays without a copy.
//!
//! The first time Python asks for an output (the colour, an AOV), its pixels move out of
//! the film into a numpy array that takes over the film's buffer (`Vec<Vec3>` seen as
//! `Vec<f32>`: no copy), and that array is the output from then on: later accesses return
//! the same array, and `save`, `color_u8`, pickling and assembling read it. Changing the
//! array in place changes what the result saves.

use crate::errors::{guarded, IntoPy};
use crate::pickle;
use lambert::{Aov, AovImage, Film, Image, OutputSettings, Vec3};
use numpy::{Element, PyArray1, PyArrayDyn, PyArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::sync::Mutex;

/// One output of a film.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Output {
    Color,
    Aov(Aov),
}

/// The outputs: those still in the film, and those given to Python as arrays.
struct Outputs {
    /// The film; an output given to Python is left in it as an empty image.
    film: Film,
    /// The outputs given to Python, which now hold their pixels.
    arrays: Vec<(Output, Py<PyAny>)>,
}

/// A pickled result.
#[derive(serde::Serialize, serde::Deserialize)]
struct PickledResult<'a> {
    film: std::borrow::Cow<'a, Film>,
    output: OutputSettings,
}

/// What a render produced: linear float colour, the requested AOVs, statistics.
///
/// Array properties are H × W [× C] numpy arrays, row 0 at the top, handed over from the
/// film without a copy: each property returns the same array every time, and that array is
/// the result's storage (changing it changes what :meth:`save` writes; copy it to keep the
/// original). AOV properties raise ``ValueError`` when the render did not ask for that AOV
/// (``aovs=[...]``).
///
/// Depth-like AOVs, exactly:
///
/// - ``depth``: the z-buffer value, window depth z_w = (z_ndc + 1) / 2 in [0, 1]
///   (non-linear in distance for perspective cameras); background 1.
/// - ``z_eye``: eye-space z, negative in front of the camera (a point 2 units in front has
///   z_eye = −2); background −inf.
/// - ``distance``: Euclidean distance from the eye to the surface point; background +inf.
///
/// >>> s = lambert.Scene.from_dict({"camera": [{"eye": [0, 0, 4], "look_at": [0, 0, 0]}],
/// ...                              "object": [{"shape": "sphere"}]})
/// >>> r = lambert.render(s, width=16, height=12)
/// >>> r.color is r.color, r.color.flags.owndata   # one array, viewing the film's buffer
/// (True, False)
#[pyclass(name = "Result", module = "lambert")]
pub struct PyRenderResult {
    outputs: Mutex<Outputs>,
    width: u32,
    height: u32,
    aovs: Vec<Aov>,
    output: OutputSettings,
}

/// `image`'s pixels, leaving it empty.
fn take<T: Clone + Default>(image: &mut Image<T>) -> Vec<T> {
    std::mem::replace(image, Image::new(0, 0, T::default())).into_vec()
}

/// The pixels of an output's array: `len` values of `T` (a copy).
fn read<T: Element + Copy>(array: &Bound<'_, PyAny>, len: usize, what: &str) -> PyResult<Vec<T>> {
    let array = array.downcast::<PyArrayDyn<T>>().map_err(|_| {
        PyTypeError::new_err(format!("the result's {what} array no longer holds {}", std::any::type_name::<T>()))
    })?;
    let ro = array.readonly();
    let data = ro.as_slice().map_err(|e| PyValueError::new_err(format!("the result's {what} array: {e}")))?;
    if data.len() != len {
        return Err(PyValueError::new_err(format!("the result's {what} array holds {} values, not {len}", data.len())));
    }
    Ok(data.to_vec())
}

impl PyRenderResult {
    /// The result of a render's film.
    pub fn new(film: Film, output: OutputSettings) -> Self {
        let (width, height) = (film.width(), film.height());
        let aovs = film.aovs.iter().map(|(a, _)| *a).collect();
        Self { outputs: Mutex::new(Outputs { film, arrays: Vec::new() }), width, height, aovs, output }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Outputs> {
        self.outputs.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn no_aov(aov: Aov) -> PyErr {
        PyValueError::new_err(format!(
            "the render has no '{}' AOV (ask for it: render(..., aovs=[\"{}\"]))",
            aov.name(),
            aov.name()
        ))
    }

    /// The array of `which`, handed over from the film on first use.
    fn array<'py>(&self, py: Python<'py>, which: Output) -> PyResult<Bound<'py, PyAny>> {
        let mut outputs = self.lock();
        if let Some((_, a)) = outputs.arrays.iter().find(|(o, _)| *o == which) {
            return Ok(a.bind(py).clone());
        }
        let (h, w) = (self.height as usize, self.width as usize);
        let vectors = |v: Vec<Vec3>| -> PyResult<Bound<'py, PyAny>> {
            let flat: Vec<f32> = bytemuck::allocation::cast_vec(v);
            Ok(PyArray1::from_vec(py, flat).reshape([h, w, 3])?.into_any())
        };
        let array = match which {
            Output::Color => vectors(take(&mut outputs.film.color))?,
            Output::Aov(aov) => {
                let image = outputs.film.aovs.iter_mut().find(|(a, _)| *a == aov).map(|(_, im)| im);
                match image.ok_or_else(|| Self::no_aov(aov))? {
                    AovImage::Scalar(im) => PyArray1::from_vec(py, take(im)).reshape([h, w])?.into_any(),
                    AovImage::Vector(im) => vectors(take(im))?,
                    AovImage::Id(im) => PyArray1::from_vec(py, take(im)).reshape([h, w])?.into_any(),
                }
            }
        };
        outputs.arrays.push((which, array.clone().unbind()));
        Ok(array)
    }

    /// The whole film (colour only, when `colour_only`), its outputs read back from the
    /// arrays they were given to (a copy).
    fn film(&self, py: Python<'_>, colour_only: bool) -> PyResult<Film> {
        let outputs = self.lock();
        let (w, h) = (self.width, self.height);
        let n = w as usize * h as usize;
        let mut film = if colour_only {
            Film { color: outputs.film.color.clone(), aovs: Vec::new(), stats: Default::default(), log: Vec::new() }
        } else {
            outputs.film.clone()
        };
        fn image<T>(w: u32, h: u32, v: Vec<T>) -> PyResult<Image<T>> {
            Image::from_vec(w, h, v).py()
        }
        let vectors = |a: &Bound<'_, PyAny>, what| -> PyResult<Image<Vec3>> {
            image(w, h, bytemuck::cast_slice::<f32, Vec3>(&read::<f32>(a, 3 * n, what)?).to_vec())
        };
        for (which, array) in &outputs.arrays {
            let a = array.bind(py);
            match which {
                Output::Color => film.color = vectors(a, "color")?,
                Output::Aov(aov) => {
                    let Some((_, slot)) = film.aovs.iter_mut().find(|(x, _)| x == aov) else { continue };
                    let what = aov.name();
                    *slot = match slot {
                        AovImage::Scalar(_) => AovImage::Scalar(image(w, h, read::<f32>(a, n, what)?)?),
                        AovImage::Vector(_) => AovImage::Vector(vectors(a, what)?),
                        AovImage::Id(_) => AovImage::Id(image(w, h, read::<u32>(a, n, what)?)?),
                    };
                }
            }
        }
        Ok(film)
    }

    /// `f` of the colour's pixels, wherever they are now.
    fn with_color<R>(&self, py: Python<'_>, f: impl FnOnce(&[Vec3]) -> R) -> PyResult<R> {
        let outputs = self.lock();
        match outputs.arrays.iter().find(|(o, _)| *o == Output::Color) {
            Some((_, a)) => {
                let n = self.width as usize * self.height as usize;
                let flat = read::<f32>(a.bind(py), 3 * n, "color")?;
                Ok(f(bytemuck::cast_slice(&flat)))
            }
            None => Ok(f(outputs.film.color.pixels())),
        }
    }

    fn aov_array<'py>(&self, py: Python<'py>, aov: Aov) -> PyResult<Bound<'py, PyAny>> {
        self.array(py, Output::Aov(aov))
    }
}

#[pymethods]
impl PyRenderResult {
    /// Linear RGB radiance, H × W × 3 float32.
    #[getter]
    fn color<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.array(py, Output::Color)
    }

    /// The colour as a PNG shows it: exposure, tone map (the settings ``exposure``,
    /// ``tonemap``) and sRGB encoding, H × W × 3 uint8 (a new array each time).
    #[getter]
    fn color_u8<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let o = self.output;
        let rgb = self.with_color(py, |pixels| lambert::image::tonemap::to_srgb8_all(pixels, o.exposure, o.tonemap))?;
        let data: Vec<u8> = bytemuck::allocation::cast_vec(rgb);
        Ok(PyArray1::from_vec(py, data).reshape([self.height as usize, self.width as usize, 3])?.into_any())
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
        let aov: Aov =
            name.parse().map_err(|e: lambert::UnknownName| PyValueError::new_err(format!("invalid aov: {e}")))?;
        self.aov_array(py, aov)
    }

    /// The names of the rendered AOVs, in order.
    #[getter]
    fn aovs(&self) -> Vec<&'static str> {
        self.aovs.iter().map(|a| a.name()).collect()
    }

    /// Width in pixels.
    #[getter]
    fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    #[getter]
    fn height(&self) -> u32 {
        self.height
    }

    /// What the render measured and built, by the names ``lambert render --stats`` prints
    /// (``"acceleration structures built"``, ``"raster and shade ms"``, ...), as floats.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (stat, value) in self.lock().film.stats.iter() {
            d.set_item(stat.name(), value)?;
        }
        Ok(d)
    }

    /// Messages about this render (e.g. a painter's-algorithm view it cannot order).
    #[getter]
    fn log(&self) -> Vec<String> {
        self.lock().film.log.clone()
    }

    /// Writes the image through the engine's writers, by extension: ``.png`` (exposure,
    /// tone map, sRGB; each AOV beside it as ``<stem>.<aov>.exr``) or ``.exr`` (linear
    /// float, AOVs as layers). Returns the paths written (``pathlib.Path``), the colour file first.
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<Vec<PathBuf>> {
        let film = self.film(py, false)?;
        guarded(|| py.allow_threads(|| lambert::output::write_film(&path, &film, &self.output)).py())
    }

    /// The colour as PNG bytes (for Jupyter), encoded by the engine's PNG writer.
    fn _repr_png_<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        static COUNT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let n = COUNT.fetch_add(1, Ordering::Relaxed);
        let path = std::env::temp_dir().join(format!("lambert-repr-{}-{n}.png", std::process::id()));
        let film = self.film(py, true)?;
        let bytes = guarded(|| {
            py.allow_threads(|| {
                lambert::output::write_film(&path, &film, &self.output)?;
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
        let film = this.film(slf.py(), false)?;
        let payload = PickledResult { film: std::borrow::Cow::Owned(film), output: this.output };
        let bytes = pickle::encode(pickle::Kind::Result, &payload)?;
        Ok((slf.get_type().getattr("_from_bytes")?, (PyBytes::new(slf.py(), &bytes),)))
    }

    /// The result of a pickle made by ``__reduce__``.
    #[staticmethod]
    fn _from_bytes(py: Python<'_>, data: &[u8]) -> PyResult<Self> {
        let p: PickledResult = py.allow_threads(|| pickle::decode(pickle::Kind::Result, data))?;
        Ok(Self::new(p.film.into_owned(), p.output))
    }

    /// The ``width × height`` image of ``parts``: ``(x, y, result)`` triples, each the render
    /// of the window at ``(x, y)`` (the ``crop`` setting), pasted by the engine
    /// (``Film::paste``). Statistics are summed over the parts, log messages kept once each.
    /// Pixels no part covers hold the background of every output (black colour). Used by
    /// ``lambert.distributed``.
    #[staticmethod]
    fn _assemble(py: Python<'_>, width: u32, height: u32, parts: Vec<(u32, u32, PyRef<'_, Self>)>) -> PyResult<Self> {
        lambert::image::check_size(width, height).py()?;
        let first = parts.first().ok_or_else(|| PyValueError::new_err("no parts to assemble"))?;
        let output = first.2.output;
        let mut film = Film::blank(width, height, &first.2.aovs);
        for (x, y, part) in &parts {
            let piece = part.film(py, false)?;
            film.paste(&piece, *x, *y).py()?;
            for (stat, v) in piece.stats.iter() {
                film.stats.set(stat, film.stats.get(stat).unwrap_or(0.0) + v);
            }
            for line in piece.log {
                if !film.log.contains(&line) {
                    film.log.push(line);
                }
            }
        }
        Ok(Self::new(film, output))
    }

    fn __repr__(&self) -> String {
        format!("<lambert.Result {}×{}, aovs {:?}>", self.width, self.height, self.aovs())
    }
}
