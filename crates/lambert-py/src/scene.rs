//! `lambert.Scene`: a scene loaded from a file or a dict, or built in code, and the prepared
//! scene (`lambert::Prepared`) that every render of it reuses.
//!
//! Everything that names scene-file keys (`from_dict`, `add_material`, `add_light`,
//! `add_camera`) goes through the scene file's own schema and builders
//! (`lambert::load_scene_from`): the small scene they describe is loaded and appended, so
//! its checks and error messages are the scene file's.
//!
//! Mutation after preparation re-prepares transparently: every `add_*` drops the prepared
//! scene, and the next render prepares again (building what it needs anew).

use crate::camera::PyCamera;
use crate::convert;
use crate::errors::{guarded, IntoPy};
use crate::pickle;
use lambert::{Geometry, MaterialId, Mesh, Prepared, RenderSettings, Scene, Transform, Vec2, Vec3};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::path::PathBuf;
use std::sync::Arc;

/// A scene: meshes, materials, lights, cameras and objects, plus the render settings of its
/// file's ``[render]`` table.
///
/// Build one with :func:`lambert.load`, :meth:`Scene.from_dict` or ``Scene()`` and the
/// ``add_*`` methods. It is prepared (acceleration structures, BSP trees, MIP maps) on the
/// first render and the preparation is reused by every later render; any ``add_*`` after
/// that discards it, and the next render prepares again.
///
/// >>> import lambert
/// >>> s = lambert.Scene()
/// >>> s.add_material("red", diffuse=[0.8, 0.1, 0.1])
/// 0
/// >>> s.add_mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], material="red")
/// 0
/// >>> s.material_names, s.object_count, s.triangle_count
/// (['red'], 1, 1)
#[pyclass(name = "Scene", module = "lambert")]
pub struct PyScene {
    scene: Arc<Scene>,
    /// The settings of the scene file's `[render]` table (defaults otherwise).
    settings: RenderSettings,
    /// The folder that relative file references of `add_material` (textures) resolve
    /// against.
    base: PathBuf,
    prepared: Option<Arc<Prepared>>,
    warnings: Vec<String>,
    /// The files the scene was read from (no output may overwrite them).
    sources: Vec<PathBuf>,
}

impl PyScene {
    /// ``add_light("area", object=...)``: every object of that name (or under it) whose
    /// material emits becomes an area light.
    fn add_area_light(&mut self, keys: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
        let wrong = || {
            PyValueError::new_err("add_light(\"area\"): give object=\"name\" (an emitting object), and nothing else")
        };
        let keys = keys.ok_or_else(wrong)?;
        if keys.len() != 1 {
            return Err(wrong());
        }
        let name: String = keys.get_item("object")?.ok_or_else(wrong)?.extract()?;
        let under = format!("{name}/");
        let scene = self.scene_mut();
        let found: Vec<usize> = (0..scene.objects.len())
            .filter(|&k| scene.objects[k].name == name || scene.objects[k].name.starts_with(&under))
            .collect();
        if found.is_empty() {
            return Err(PyValueError::new_err(format!("add_light(\"area\"): no object is named \"{name}\"")));
        }
        for k in found {
            let o = &scene.objects[k];
            let emits = scene.materials.get(o.material as usize).is_some_and(|m| m.emission.max_element() > 0.0);
            if !emits {
                return Err(PyValueError::new_err(format!(
                    "add_light(\"area\"): object \"{}\" emits nothing (give its material an emission)",
                    o.name
                )));
            }
            scene.lights.push(lambert::Light::Area { object: k as u32 });
        }
        Ok(())
    }

    fn from_loaded(loaded: lambert::Loaded, base: PathBuf) -> Self {
        Self {
            scene: Arc::new(loaded.scene),
            settings: loaded.settings,
            base,
            prepared: None,
            warnings: loaded.warnings,
            sources: loaded.sources,
        }
    }

    /// The scene, for a change: the prepared scene no longer matches it.
    fn scene_mut(&mut self) -> &mut Scene {
        self.prepared = None;
        Arc::make_mut(&mut self.scene)
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The render settings of the scene's file.
    pub fn settings(&self) -> &RenderSettings {
        &self.settings
    }

    /// The prepared scene, made (with the GIL released, and the scene not borrowed, so other
    /// threads may render it meanwhile) on first use after a change.
    pub fn prepared(this: &Bound<'_, Self>) -> PyResult<Arc<Prepared>> {
        let scene = {
            let s = this.borrow();
            if let Some(p) = &s.prepared {
                return Ok(p.clone());
            }
            s.scene.clone()
        };
        let shared = scene.clone();
        let prepared = guarded(|| this.py().allow_threads(|| Prepared::shared(shared)).py())?;
        let prepared = Arc::new(prepared);
        // Kept unless the scene changed meanwhile (a change copies it: `scene` shares it).
        let mut s = this.borrow_mut();
        if Arc::ptr_eq(&s.scene, &scene) {
            s.prepared = Some(prepared.clone());
        }
        Ok(prepared)
    }

    /// Loads the small scene `table` describes (one kind of table, e.g. `material`) through
    /// the scene file's schema and builders.
    fn load_table(&self, kind: &str, entry: toml::Table) -> PyResult<Scene> {
        let mut doc = toml::Table::new();
        doc.insert(kind.to_string(), toml::Value::Array(vec![toml::Value::Table(entry)]));
        let loaded = guarded(|| lambert::load_scene_from(toml::Value::Table(doc), &self.base).py())?;
        Ok(loaded.scene)
    }

    /// The id of the material `material` names (a name or an index); `None`: the default
    /// material, added on first use.
    fn material_id(&mut self, material: Option<&Bound<'_, PyAny>>) -> PyResult<MaterialId> {
        let names = || self.scene.materials.iter().map(|m| format!("'{}'", m.name)).collect::<Vec<_>>().join(", ");
        match material {
            None => match self.scene.materials.iter().position(|m| m.name == "default") {
                Some(i) => Ok(i as MaterialId),
                None => Ok(self.scene_mut().add_material(lambert::Material::default())),
            },
            Some(m) => {
                if let Ok(i) = m.extract::<i64>() {
                    if i < 0 || i as usize >= self.scene.materials.len() {
                        return Err(PyValueError::new_err(format!(
                            "material: index {i} does not exist (the scene has {} materials)",
                            self.scene.materials.len()
                        )));
                    }
                    return Ok(i as MaterialId);
                }
                let name: String = m.extract().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "material: expected a name or an index, got {}",
                        convert::type_name(m)
                    ))
                })?;
                self.scene.materials.iter().position(|x| x.name == name).map(|i| i as MaterialId).ok_or_else(|| {
                    PyValueError::new_err(format!(
                        "material: no material is named '{name}' (the scene has {})",
                        names()
                    ))
                })
            }
        }
    }
}

#[pymethods]
impl PyScene {
    /// An empty scene (no objects, no lights, no camera).
    #[new]
    fn new() -> Self {
        Self::from_loaded(
            lambert::Loaded {
                scene: Scene::default(),
                settings: RenderSettings::default(),
                sources: Vec::new(),
                warnings: Vec::new(),
            },
            PathBuf::from("."),
        )
    }

    /// A scene from a dict with the scene file's keys (``render``, ``camera``, ``material``,
    /// ``light``, ``object``, ``background``, ``environment``; see ``docs/scene-format.md``),
    /// read by the scene file's own parser. Files it names (``mesh = "bunny.ply"``, textures)
    /// resolve against ``base`` (default: the current folder), and must lie below it.
    ///
    /// >>> s = lambert.Scene.from_dict({
    /// ...     "camera": [{"eye": [0, 0, 4], "look_at": [0, 0, 0]}],
    /// ...     "object": [{"shape": "sphere", "radius": 1}],
    /// ... })
    /// >>> s.object_count, len(s.cameras)
    /// (1, 1)
    /// >>> lambert.Scene.from_dict({"object": [{"shape": "sphere", "radius": -1}]})
    /// Traceback (most recent call last):
    /// ...
    /// ValueError: ...radius...
    #[staticmethod]
    #[pyo3(signature = (d, base = None))]
    fn from_dict(d: &Bound<'_, PyAny>, base: Option<PathBuf>) -> PyResult<Self> {
        let value = convert::to_toml(d, "")?;
        if !value.is_table() {
            return Err(PyTypeError::new_err("Scene.from_dict: expected a dict"));
        }
        let base = base.unwrap_or_else(|| PathBuf::from("."));
        let loaded = guarded(|| lambert::load_scene_from(value, &base).py())?;
        Ok(Self::from_loaded(loaded, base))
    }

    /// A scene of a ``trimesh.Trimesh`` or ``trimesh.Scene`` (trimesh is optional): one
    /// object per mesh instance with the scene graph's transforms, vertex normals, UVs,
    /// vertex colours (sRGB to linear), each material's base colour and its colour texture
    /// image (on meshes with UVs). No camera or light is added: call :meth:`frame` for the
    /// automatic ones.
    #[staticmethod]
    fn from_trimesh<'py>(py: Python<'py>, mesh_or_scene: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        py.import("lambert._trimesh")?.call_method1("from_trimesh", (mesh_or_scene,))
    }

    /// Adds a triangle mesh as a new object and returns the object's index.
    ///
    /// ``vertices`` is (N, 3) floats, ``faces`` (M, 3) vertex indices (counter-clockwise
    /// seen from the front); ``normals`` (N, 3), ``uvs`` (N, 2) and ``colors`` (N, 3, linear
    /// RGB) are per vertex (normals are computed from the faces when omitted);
    /// ``material`` is a material's name or index (default: a matte grey material named
    /// ``"default"``); ``transform`` is the 4 × 4 world-from-object matrix (affine,
    /// invertible).
    #[pyo3(signature = (vertices, faces, normals = None, uvs = None, colors = None, material = None, transform = None, name = None))]
    #[allow(clippy::too_many_arguments)] // (the Python keyword arguments)
    fn add_mesh(
        &mut self,
        vertices: &Bound<'_, PyAny>,
        faces: &Bound<'_, PyAny>,
        normals: Option<&Bound<'_, PyAny>>,
        uvs: Option<&Bound<'_, PyAny>>,
        colors: Option<&Bound<'_, PyAny>>,
        material: Option<&Bound<'_, PyAny>>,
        transform: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
    ) -> PyResult<usize> {
        let positions: Vec<Vec3> =
            convert::float_rows::<3>(vertices, "vertices")?.into_iter().map(Vec3::from).collect();
        let n = positions.len();
        let per_vertex = |what: &str, len: usize| -> PyResult<()> {
            if len != n {
                return Err(PyValueError::new_err(format!("{what}: {len} rows for {n} vertices")));
            }
            Ok(())
        };
        let vec3s = |obj: Option<&Bound<'_, PyAny>>, what: &str| -> PyResult<Option<Vec<Vec3>>> {
            obj.map(|o| {
                let r = convert::float_rows::<3>(o, what)?;
                per_vertex(what, r.len())?;
                Ok(r.into_iter().map(Vec3::from).collect())
            })
            .transpose()
        };
        let normals = vec3s(normals, "normals")?;
        let colors = vec3s(colors, "colors")?;
        let uvs = uvs
            .map(|o| {
                let r = convert::float_rows::<2>(o, "uvs")?;
                per_vertex("uvs", r.len())?;
                Ok::<_, PyErr>(r.into_iter().map(Vec2::from).collect())
            })
            .transpose()?;
        let indices = convert::faces(faces, "faces", n)?;
        let world_from_object = match transform {
            None => Transform::IDENTITY,
            Some(t) => {
                let m = convert::matrix4(t, "transform")?;
                if m[3] != [0.0, 0.0, 0.0, 1.0] {
                    return Err(PyValueError::new_err("transform: the last row must be [0, 0, 0, 1] (affine)"));
                }
                Transform::from_matrix(lambert::Mat4::from_cols_array_2d(&m).transpose())
                    .ok_or_else(|| PyValueError::new_err("transform: the matrix is singular or not finite"))?
            }
        };
        let material = self.material_id(material)?;
        let index = self.scene.objects.len();
        let name = name.unwrap_or_else(|| format!("mesh{index}"));
        let mut mesh = Mesh { name: name.clone(), positions, normals, uvs, colors, indices, ..Mesh::default() };
        if mesh.normals.is_none() {
            mesh.compute_normals();
        }
        mesh.validate().py()?;
        let scene = self.scene_mut();
        let id = scene.add_mesh(mesh);
        scene.add_object(name, Geometry::Mesh(id), world_from_object, material);
        Ok(index)
    }

    /// Adds a material with the scene file's ``[[material]]`` keys (``diffuse``,
    /// ``specular``, ``shininess``, ``reflectivity``, ``ior``, textures, ...), checked by the
    /// scene file's code, and returns its index. Names are unique. A ``*_texture`` key takes
    /// a file name, a procedural pattern dict, or an image array (H × W [× 1..4], row 0 at
    /// the top): uint8 stays 8-bit (sRGB for the colour slots ``diffuse``, ``specular``,
    /// ``emission``; linear data otherwise), floats are linear.
    ///
    /// >>> lambert.Scene().add_material("x", difuse=[1, 0, 0])
    /// Traceback (most recent call last):
    /// ...
    /// ValueError: ...difuse...
    #[pyo3(signature = (name, **keys))]
    fn add_material(&mut self, py: Python<'_>, name: String, keys: Option<&Bound<'_, PyDict>>) -> PyResult<usize> {
        if self.scene.materials.iter().any(|m| m.name == name) {
            return Err(PyValueError::new_err(format!("material '{name}' already exists")));
        }
        // Textures given as arrays: the scene file's code reads the material with a
        // one-texel placeholder in their slot (so the slot gets the material's wrap, filter
        // and transform), whose texels the array's then replace.
        let ndarray = py.import("numpy")?.getattr("ndarray")?;
        let (rest, mut arrays) = (PyDict::new(py), Vec::new());
        for (k, v) in keys.map(|kw| kw.iter()).into_iter().flatten() {
            let key: String = k.extract()?;
            if key.ends_with("_texture") && v.is_instance(&ndarray)? {
                arrays.push((key, v));
            } else {
                rest.set_item(k, v)?;
            }
        }
        let mut table = convert::kwargs_table(Some(&rest), "material")?;
        for (key, _) in &arrays {
            let placeholder: toml::Table = toml::from_str("pattern = \"checker\"\nsize = 1\ncells = 1").expect("valid");
            table.insert(key.clone(), toml::Value::Table(placeholder));
        }
        table.insert("name".into(), toml::Value::String(name.clone()));
        let mut small = self.load_table("material", table)?;
        for (key, array) in arrays {
            let slot = texture_slot(&small.materials[0].textures, &key)
                .ok_or_else(|| PyValueError::new_err(format!("material.{key}: not a texture slot")))?;
            let srgb = ["diffuse_texture", "specular_texture", "emission_texture"].contains(&key.as_str());
            let texels = convert::texels(&array, &format!("material.{key}"), srgb)?;
            let texture = &mut small.textures[slot as usize];
            texture.texels = Arc::new(texels);
            texture.name = format!("{name}.{key}");
        }
        let index = self.scene.materials.len();
        self.scene_mut().append(small, Transform::IDENTITY);
        Ok(index)
    }

    /// Adds a light of ``type`` (``"ambient"``, ``"directional"``, ``"point"``,
    /// ``"spot"``, ``"area"``) with the scene file's ``[[light]]`` keys (``color``,
    /// ``intensity``, ``position``, ``direction``, ...), checked by the scene file's code.
    /// An area light names an emitting object of the scene (``object="name"``: the meshes
    /// added under that name, or every object under it).
    ///
    /// >>> s = lambert.Scene()
    /// >>> s.add_light("point", position=[0, 4, 2], intensity=2)
    /// >>> s.light_count
    /// 1
    #[pyo3(signature = (r#type, **keys))]
    fn add_light(&mut self, r#type: String, keys: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
        if r#type == "area" {
            return self.add_area_light(keys);
        }
        let mut table = convert::kwargs_table(keys, "light")?;
        table.insert("type".into(), toml::Value::String(r#type));
        let small = self.load_table("light", table)?;
        self.scene_mut().append(small, Transform::IDENTITY);
        Ok(())
    }

    /// Adds a camera and returns its index (the render setting ``camera``): a
    /// :class:`Camera`, or the scene file's ``[[camera]]`` keys (``eye``, ``look_at``,
    /// ``up``, ``fov_deg``, ``projection``, ``intrinsics``, ``pose``, ...).
    ///
    /// >>> s = lambert.Scene()
    /// >>> s.add_camera(eye=[0, 0, 5], look_at=[0, 0, 0], fov_deg=30)
    /// 0
    #[pyo3(signature = (camera = None, **keys))]
    fn add_camera(&mut self, camera: Option<PyRef<'_, PyCamera>>, keys: Option<&Bound<'_, PyDict>>) -> PyResult<usize> {
        let camera = match (camera, keys) {
            (Some(c), None) => c.camera.clone(),
            (Some(_), Some(_)) => {
                return Err(PyTypeError::new_err("add_camera: give a Camera or the camera's keys, not both"))
            }
            (None, keys) => PyCamera::from_keys(keys)?.camera,
        };
        let scene = self.scene_mut();
        scene.cameras.push(camera);
        Ok(scene.cameras.len() - 1)
    }

    /// The scene's cameras.
    #[getter]
    fn cameras(&self) -> Vec<PyCamera> {
        self.scene.cameras.iter().map(|c| PyCamera { camera: c.clone() }).collect()
    }

    /// The materials' names, by index (the ``material_id`` AOV's values).
    #[getter]
    fn material_names(&self) -> Vec<String> {
        self.scene.materials.iter().map(|m| m.name.clone()).collect()
    }

    /// The objects' names, by index (the ``object_id`` AOV's values).
    #[getter]
    fn object_names(&self) -> Vec<String> {
        self.scene.objects.iter().map(|o| o.name.clone()).collect()
    }

    /// The number of objects.
    #[getter]
    fn object_count(&self) -> usize {
        self.scene.objects.len()
    }

    /// The number of lights.
    #[getter]
    fn light_count(&self) -> usize {
        self.scene.lights.len()
    }

    /// The number of triangles the rasterizer draws (meshes × instances + tessellated
    /// shapes).
    #[getter]
    fn triangle_count(&self) -> usize {
        self.scene.triangle_count()
    }

    /// The world-space bounding box of all objects, as ``(min, max)`` corners.
    #[getter]
    fn bounds(&self) -> ([f32; 3], [f32; 3]) {
        let b = self.scene.bounds();
        (b.min.to_array(), b.max.to_array())
    }

    /// What the loader recovered from (values out of range, clamped), one message each.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// Whether the scene is prepared (it has been rendered since the last change).
    #[getter]
    fn is_prepared(&self) -> bool {
        self.prepared.is_some()
    }

    /// Adds a framing camera when the scene has none and a key/fill/ambient light rig when
    /// it has no light, as ``lambert render model.ply`` does for a bare model.
    fn frame(&mut self) {
        lambert::complete_scene(self.scene_mut());
    }

    /// The settings a render of this scene uses: its file's ``[render]`` table with
    /// ``overrides`` (the keys of :func:`lambert.render`), checked as a render checks them,
    /// as a dict of every key.
    ///
    /// >>> s = lambert.Scene.from_dict({"render": {"width": 64, "height": 48}})
    /// >>> d = s.render_settings(spp=4)
    /// >>> d["width"], d["height"], d["spp"], d["crop"]
    /// (64, 48, 4, [])
    #[pyo3(signature = (**overrides))]
    fn render_settings<'py>(
        &self,
        py: Python<'py>,
        overrides: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut s = self.settings.clone();
        if let Some(kw) = overrides {
            for (k, v) in kw.iter() {
                let key: String = k.extract()?;
                if !v.is_none() {
                    s.set(&key, convert::to_setting(&v, &key)?).py()?;
                }
            }
        }
        s.validate().py()?;
        let d = PyDict::new(py);
        for k in lambert::KEYS {
            d.set_item(k.name, convert::from_setting(py, &s.get(k.name).py()?)?)?;
        }
        Ok(d)
    }

    /// Checks, before rendering, that ``path`` (and the AOV files a PNG writes beside it for
    /// ``aovs``) can be written and is none of the files the scene was read from, as
    /// ``lambert render`` does; raises ``ValueError`` or ``OSError`` naming the path.
    ///
    /// >>> lambert.Scene().check_output("out.txt")
    /// Traceback (most recent call last):
    /// ...
    /// ValueError: ...out.txt...
    #[pyo3(signature = (path, aovs = None))]
    fn check_output(&self, path: PathBuf, aovs: Option<Vec<String>>) -> PyResult<()> {
        let aovs: Vec<lambert::Aov> = aovs
            .unwrap_or_default()
            .iter()
            .map(|a| a.parse().map_err(|e: lambert::UnknownName| PyValueError::new_err(format!("invalid aovs: {e}"))))
            .collect::<PyResult<_>>()?;
        lambert::output::check_output_path(&path).py()?;
        lambert::output::check_not_inputs(&lambert::output::film_paths(&path, &aovs).py()?, &self.sources).py()
    }

    /// Pickling (Ray ships scenes to its workers this way, through its object store): the
    /// scene model itself, textures included, with the file's render settings, so a worker
    /// needs none of the files it came from. The prepared scene is not sent: each process
    /// prepares on its first render. Unpickling checks the scene as a loader would, and
    /// refuses a pickle of another Lambert version.
    ///
    /// >>> import pickle
    /// >>> s = lambert.Scene.from_dict({"object": [{"shape": "sphere"}], "render": {"spp": 4}})
    /// >>> t = pickle.loads(pickle.dumps(s))
    /// >>> t.object_count, t.triangle_count == s.triangle_count
    /// (1, True)
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let this = slf.borrow();
        let settings: Vec<(String, String)> = lambert::KEYS
            .iter()
            .filter_map(|k| {
                let v = this.settings.get(k.name).ok()?;
                (v != k.default_value()).then(|| (k.name.to_string(), v.to_string()))
            })
            .collect();
        let payload = Pickled {
            scene: std::borrow::Cow::Borrowed(&*this.scene),
            settings,
            base: this.base.to_string_lossy().into_owned(),
            warnings: std::borrow::Cow::Borrowed(&this.warnings),
        };
        let bytes = guarded(|| pickle::encode(pickle::Kind::Scene, &payload))?;
        Ok((slf.get_type().getattr("_from_bytes")?, (PyBytes::new(slf.py(), &bytes),)))
    }

    /// The scene of a pickle made by ``__reduce__``.
    #[staticmethod]
    fn _from_bytes(py: Python<'_>, data: &[u8]) -> PyResult<Self> {
        let p: Pickled = guarded(|| py.allow_threads(|| pickle::decode(pickle::Kind::Scene, data)))?;
        p.scene.validate().py()?;
        let mut settings = RenderSettings::default();
        for (k, v) in &p.settings {
            settings.set(k, lambert::Value::parse(v)).py()?;
        }
        Ok(Self {
            scene: Arc::new(p.scene.into_owned()),
            settings,
            base: PathBuf::from(p.base),
            prepared: None,
            warnings: p.warnings.into_owned(),
            sources: Vec::new(),
        })
    }

    fn __repr__(&self) -> String {
        let s = &self.scene;
        format!(
            "<lambert.Scene: {} objects, {} triangles, {} materials, {} lights, {} cameras>",
            s.objects.len(),
            s.triangle_count(),
            s.materials.len(),
            s.lights.len(),
            s.cameras.len()
        )
    }
}

/// The texture of the slot a material key names (`diffuse_texture`, ...).
fn texture_slot(t: &lambert::TextureSlots, key: &str) -> Option<u32> {
    let slot = match key {
        "diffuse_texture" => t.diffuse,
        "specular_texture" => t.specular,
        "emission_texture" => t.emission,
        "normal_texture" => t.normal,
        "bump_texture" => t.bump,
        "opacity_texture" => t.opacity,
        "displacement_texture" => t.displacement,
        _ => None,
    };
    slot.map(|s| s.texture)
}

/// A pickled scene: the scene model, the non-default settings as `key = value` text (the
/// one settings path), the folder of relative references, the loader's warnings.
#[derive(serde::Serialize, serde::Deserialize)]
struct Pickled<'a> {
    scene: std::borrow::Cow<'a, Scene>,
    settings: Vec<(String, String)>,
    base: String,
    warnings: std::borrow::Cow<'a, [String]>,
}

/// Loads a scene file (``.toml``) or a model file (``.obj``, ``.gltf``, ``.glb``, ``.ply``,
/// ``.ply.gz``; framed with a camera and lights when it has none). Files the scene names
/// must lie below its folder or one of ``allow_paths``.
///
/// Raises ``FileNotFoundError`` for a missing file, ``ValueError`` naming the file, line and
/// field for a malformed one, ``OSError`` for other I/O errors.
#[pyfunction]
#[pyo3(signature = (path, allow_paths = None))]
pub fn load(py: Python<'_>, path: PathBuf, allow_paths: Option<Vec<PathBuf>>) -> PyResult<PyScene> {
    let options = lambert::LoadOptions { allow_paths: allow_paths.unwrap_or_default() };
    // (Large models take a while: other Python threads run meanwhile.)
    let loaded = guarded(|| py.allow_threads(|| lambert::load_with(&path, &options)).py())?;
    let base = path.parent().map(PathBuf::from).unwrap_or_else(|| PathBuf::from("."));
    Ok(PyScene::from_loaded(loaded, base))
}
