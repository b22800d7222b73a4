//! `lambert.Camera`: a camera made from the scene file's `[[camera]]` keys (through the
//! scene file's own builder) or from a pinhole K matrix and a pose, and read back as K and
//! a pose in the OpenCV or OpenGL convention (`lambert::Intrinsics`).

use crate::convert;
use crate::errors::{guarded, IntoPy};
use crate::pickle;
use lambert::camera::Viewport;
use lambert::{Intrinsics, Mat4, PoseConvention, Vec3};
use numpy::{PyArray2, ToPyArray};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

/// A camera: where it is (a world-from-camera pose; it looks down its −z axis) and how it
/// projects (perspective, frustum, orthographic; or the panoramas ``"spherical"`` and
/// ``"cylindrical"`` (with ``hfov_deg``), which the ray tracers render and no matrix
/// expresses: :meth:`project`, :meth:`unproject` and :meth:`clip_from_world` raise
/// ``ValueError`` for them).
///
/// ``Camera(**keys)`` takes the scene file's ``[[camera]]`` keys: ``eye``, ``look_at``,
/// ``up``, ``fov_deg`` (vertical), ``projection``, ``near``, ``far``, ``half_height``, ``hfov_deg``,
/// ``intrinsics``, ``pose`` + ``pose_convention``, ``name``.
///
/// >>> cam = lambert.Camera(eye=[0, 0, 5], look_at=[0, 0, 0], fov_deg=90)
/// >>> [round(v, 6) + 0.0 for v in cam.eye], [round(v, 6) + 0.0 for v in cam.forward]
/// ([0.0, 0.0, 5.0], [0.0, 0.0, -1.0])
/// >>> K = cam.K(200, 100)   # 90° vertical: fy = height / 2
/// >>> round(float(K[1, 1]), 3), round(float(K[0, 2]), 3), round(float(K[1, 2]), 3)
/// (50.0, 99.5, 49.5)
#[pyclass(name = "Camera", module = "lambert")]
#[derive(Clone)]
pub struct PyCamera {
    pub camera: lambert::Camera,
}

impl PyCamera {
    /// `ValueError` for a panoramic camera, which no clip-space matrix expresses.
    fn planar(&self) -> PyResult<()> {
        if self.camera.projection.is_panoramic() {
            let name = self.camera.projection.name();
            return Err(PyValueError::new_err(format!("a {name} camera has no projection matrix")));
        }
        Ok(())
    }

    /// A camera from `[[camera]]` keys, built by the scene file's camera builder.
    pub fn from_keys(keys: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let entry = convert::kwargs_table(keys, "camera")?;
        let mut doc = toml::Table::new();
        doc.insert("camera".into(), toml::Value::Array(vec![toml::Value::Table(entry)]));
        let loaded = guarded(|| lambert::load_scene_from(toml::Value::Table(doc), ".".as_ref()).py())?;
        let camera = loaded.scene.cameras.into_iter().next().expect("a [[camera]] loads as one camera");
        Ok(Self { camera })
    }
}

/// `"opencv"` or `"opengl"` as a pose convention.
fn convention(name: &str) -> PyResult<PoseConvention> {
    match name {
        "opencv" => Ok(PoseConvention::OpenCv),
        "opengl" => Ok(PoseConvention::OpenGl),
        other => Err(PyValueError::new_err(format!("invalid convention: '{other}' (expected 'opencv' or 'opengl')"))),
    }
}

/// A row-major 4 × 4 numpy array of `m`.
fn array4<'py>(py: Python<'py>, m: Mat4) -> Bound<'py, PyArray2<f32>> {
    let rows = m.transpose().to_cols_array_2d();
    numpy::ndarray::Array2::from_shape_fn((4, 4), |(r, c)| rows[r][c]).to_pyarray(py)
}

#[pymethods]
impl PyCamera {
    #[new]
    #[pyo3(signature = (**keys))]
    fn new(keys: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Self::from_keys(keys)
    }

    /// A pinhole camera from a 3 × 3 ``K`` (pixels; OpenCV's pixel convention, no skew) for
    /// a ``width × height`` image and a 4 × 4 world-from-camera ``pose`` whose axes follow
    /// ``convention``: ``"opencv"`` (x right, y down, z forward) or ``"opengl"`` (x right,
    /// y up, looking down −z). Render at ``width × height`` to get exactly ``K``.
    ///
    /// >>> import numpy as np
    /// >>> K = np.array([[100, 0, 31.5], [0, 100, 23.5], [0, 0, 1]])
    /// >>> cam = lambert.Camera.from_K(K, np.eye(4), 64, 48, convention="opencv")
    /// >>> bool(np.allclose(cam.K(64, 48), K, atol=1e-3)), bool(np.allclose(cam.pose("opencv"), np.eye(4)))
    /// (True, True)
    #[staticmethod]
    #[pyo3(name = "from_K", signature = (k, pose, width, height, convention = "opencv", near = 0.1, far = 1000.0))]
    #[allow(clippy::too_many_arguments)] // (the Python keyword arguments)
    fn from_k(
        k: &Bound<'_, PyAny>,
        pose: &Bound<'_, PyAny>,
        width: u32,
        height: u32,
        convention: &str,
        near: f32,
        far: f32,
    ) -> PyResult<Self> {
        let rows = convert::float_rows::<3>(k, "K")?;
        let k: [[f32; 3]; 3] = rows.try_into().map_err(|_| PyValueError::new_err("K: expected shape (3, 3)"))?;
        let pose = Mat4::from_cols_array_2d(&convert::matrix4(pose, "pose")?).transpose();
        let conv = self::convention(convention)?;
        let camera =
            guarded(|| Intrinsics::from_k(k, width, height).and_then(|i| i.camera(pose, conv, near, far)).py())?;
        Ok(Self { camera })
    }

    /// The 3 × 3 pinhole matrix K (pixels) of this perspective camera rendered at
    /// ``width × height``. Raises ``ValueError`` for an orthographic camera.
    #[pyo3(name = "K")]
    fn k<'py>(&self, py: Python<'py>, width: u32, height: u32) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let (intr, _) = Intrinsics::from_camera(&self.camera, width, height, PoseConvention::OpenGl).py()?;
        let k = intr.k();
        Ok(numpy::ndarray::Array2::from_shape_fn((3, 3), |(r, c)| k[r][c]).to_pyarray(py))
    }

    /// The 4 × 4 world-from-camera pose with the camera axes of ``convention``
    /// (``"opengl"``: Lambert's own, looking down −z; ``"opencv"``: y down, z forward).
    #[pyo3(signature = (convention = "opengl"))]
    fn pose<'py>(&self, py: Python<'py>, convention: &str) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let m = match self::convention(convention)? {
            PoseConvention::OpenGl => self.camera.world_from_camera.matrix(),
            // The OpenCV axes are the OpenGL ones with y and z flipped (camera/intrinsics.rs).
            c @ PoseConvention::OpenCv => Intrinsics::from_camera(&self.camera, 1, 1, c).py()?.1,
        };
        Ok(array4(py, m))
    }

    /// Window coordinates ``(x_w, y_w, z_w)`` of world points ``(N, 3)`` in an image of
    /// ``width × height``: pixels from the top-left corner (pixel (i, j) spans
    /// [i, i + 1) × [j, j + 1), its centre at (i + ½, j + ½)) and the z-buffer value
    /// z_w = (z_ndc + 1) / 2, as the renderers map them (``depth`` AOV). Points on or
    /// behind the eye plane (clip w ≤ 0) give NaN rows.
    ///
    /// >>> cam = lambert.Camera(eye=[0, 0, 1], look_at=[0, 0, 0], fov_deg=90, near=0.1, far=10)
    /// >>> [round(float(v), 4) for v in cam.project([[0, 0, 0]], 40, 30)[0]]
    /// [20.0, 15.0, 0.9091]
    fn project<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        width: u32,
        height: u32,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        self.planar()?;
        let points = convert::float_rows::<3>(points, "points")?;
        let viewport = Viewport::new(width.max(1), height.max(1));
        let clip_from_world = self.camera.clip_from_world(viewport.aspect());
        let rows: Vec<[f32; 3]> = points
            .iter()
            .map(|&p| {
                let c = clip_from_world * Vec3::from(p).extend(1.0);
                if c.w > 0.0 {
                    viewport.window_from_ndc(c.truncate() / c.w).to_array()
                } else {
                    [f32::NAN; 3]
                }
            })
            .collect();
        Ok(numpy::ndarray::Array2::from_shape_fn((rows.len(), 3), |(r, c)| rows[r][c]).to_pyarray(py))
    }

    /// World points of window coordinates ``(x_w, y_w, z_w)`` ``(N, 3)`` (the inverse of
    /// :meth:`project`; z_w is the ``depth`` AOV's value at the pixel).
    fn unproject<'py>(
        &self,
        py: Python<'py>,
        window: &Bound<'py, PyAny>,
        width: u32,
        height: u32,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        self.planar()?;
        let window = convert::float_rows::<3>(window, "window")?;
        let viewport = Viewport::new(width.max(1), height.max(1));
        let world_from_clip = self.camera.clip_from_world(viewport.aspect()).inverse();
        let rows: Vec<[f32; 3]> = window
            .iter()
            .map(|&w| {
                let p = world_from_clip * viewport.ndc_from_window(Vec3::from(w)).extend(1.0);
                (p.truncate() / p.w).to_array()
            })
            .collect();
        Ok(numpy::ndarray::Array2::from_shape_fn((rows.len(), 3), |(r, c)| rows[r][c]).to_pyarray(py))
    }

    /// The eye point, world space.
    #[getter]
    fn eye(&self) -> [f32; 3] {
        self.camera.eye().to_array()
    }

    /// The unit view direction, world space.
    #[getter]
    fn forward(&self) -> [f32; 3] {
        self.camera.forward().to_array()
    }

    /// The camera's name.
    #[getter]
    fn name(&self) -> String {
        self.camera.name.clone()
    }

    /// The 4 × 4 clip-from-world matrix P V for an image of aspect ``width / height``
    /// (OpenGL clip space, w = −z_eye).
    fn clip_from_world<'py>(&self, py: Python<'py>, aspect: f32) -> PyResult<Bound<'py, PyArray2<f32>>> {
        self.planar()?;
        Ok(array4(py, self.camera.clip_from_world(aspect)))
    }

    /// Pickling (cameras are sent to Ray workers with the frames they render).
    ///
    /// >>> import pickle
    /// >>> c = lambert.Camera(eye=[1, 2, 3], look_at=[0, 0, 0], fov_deg=35)
    /// >>> pickle.loads(pickle.dumps(c)).eye == c.eye
    /// True
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let bytes = pickle::encode(pickle::Kind::Camera, &slf.borrow().camera)?;
        Ok((slf.get_type().getattr("_from_bytes")?, (PyBytes::new(slf.py(), &bytes),)))
    }

    /// The camera of a pickle made by ``__reduce__``.
    #[staticmethod]
    fn _from_bytes(data: &[u8]) -> PyResult<Self> {
        let camera: lambert::Camera = pickle::decode(pickle::Kind::Camera, data)?;
        camera.validate().py()?;
        Ok(Self { camera })
    }

    fn __repr__(&self) -> String {
        let [x, y, z] = self.camera.eye().to_array();
        let [fx, fy, fz] = self.camera.forward().to_array();
        format!("<lambert.Camera '{}' at ({x}, {y}, {z}) looking ({fx:.3}, {fy:.3}, {fz:.3})>", self.camera.name)
    }
}
