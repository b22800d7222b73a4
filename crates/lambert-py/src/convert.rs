//! Python values as the engine's inputs: scene-file tables (`toml::Value`, which the scene
//! file's own schema and builders then read), setting values (`lambert::Value`) and numpy
//! arrays. Only the shape of the data is converted here; what it means is checked by the
//! engine.

use numpy::{PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// `obj` (a dict, list, number, string, bool, numpy array or scalar, path) as a TOML value;
/// `field` names it in errors (`material.diffuse`).
pub fn to_toml(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<toml::Value> {
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        let i: i64 = obj.extract().map_err(|_| PyValueError::new_err(format!("{field}: {obj} is out of range")))?;
        return Ok(toml::Value::Integer(i));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(obj.extract()?));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(obj.extract()?));
    }
    if let Ok(d) = obj.downcast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in d.iter() {
            let key: String =
                k.extract().map_err(|_| PyTypeError::new_err(format!("{field}: the key {k} is not a string")))?;
            let sub = if field.is_empty() { key.clone() } else { format!("{field}.{key}") };
            table.insert(key, to_toml(&v, &sub)?);
        }
        return Ok(toml::Value::Table(table));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let items = obj
            .try_iter()?
            .enumerate()
            .map(|(i, v)| to_toml(&v?, &format!("{field}[{i}]")))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(items));
    }
    // numpy arrays and scalars become Python lists and numbers; paths become strings.
    if obj.hasattr("tolist")? {
        return to_toml(&obj.call_method0("tolist")?, field);
    }
    if obj.hasattr("__fspath__")? {
        return to_toml(&obj.call_method0("__fspath__")?, field);
    }
    let kind = if obj.is_none() { "None (leave the field out for its default)".to_string() } else { type_name(obj) };
    Err(PyTypeError::new_err(format!("{field}: {kind} is not a scene value (numbers, strings, lists, dicts)")))
}

/// Keyword arguments as a TOML table (`None` values are left out: the field's default).
pub fn kwargs_table(kwargs: Option<&Bound<'_, PyDict>>, table: &str) -> PyResult<toml::Table> {
    let mut out = toml::Table::new();
    if let Some(kw) = kwargs {
        for (k, v) in kw.iter() {
            if v.is_none() {
                continue;
            }
            let key: String = k.extract()?;
            let value = to_toml(&v, &format!("{table}.{key}"))?;
            out.insert(key, value);
        }
    }
    Ok(out)
}

/// `obj` as a render-setting value (what `--set key=value` and the scene file's `[render]`
/// table give [`lambert::RenderSettings::set`]).
pub fn to_setting(obj: &Bound<'_, PyAny>, key: &str) -> PyResult<lambert::Value> {
    Ok(match to_toml(obj, key)? {
        toml::Value::Boolean(b) => lambert::Value::Bool(b),
        toml::Value::Integer(i) => lambert::Value::Int(i),
        toml::Value::Float(f) => lambert::Value::Float(f),
        toml::Value::String(s) => lambert::Value::Str(s),
        toml::Value::Array(items) => lambert::Value::List(
            items
                .iter()
                .map(|v| match v {
                    toml::Value::String(s) => Ok(lambert::Value::Str(s.clone())),
                    toml::Value::Integer(i) => Ok(lambert::Value::Int(*i)),
                    toml::Value::Float(f) => Ok(lambert::Value::Float(*f)),
                    toml::Value::Boolean(b) => Ok(lambert::Value::Bool(*b)),
                    _ => Err(PyValueError::new_err(format!("invalid {key}: a list of lists is not a setting value"))),
                })
                .collect::<PyResult<_>>()?,
        ),
        toml::Value::Table(_) | toml::Value::Datetime(_) => {
            return Err(PyValueError::new_err(format!("invalid {key}: a dict is not a setting value")))
        }
    })
}

/// A render-setting value as Python: bool, int, float, str or a list of them.
pub fn from_setting<'py>(py: Python<'py>, v: &lambert::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        lambert::Value::Bool(b) => pyo3::types::PyBool::new(py, *b).to_owned().into_any(),
        lambert::Value::Int(i) => i.into_pyobject(py)?.into_any(),
        lambert::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        lambert::Value::Str(s) => s.into_pyobject(py)?.into_any(),
        lambert::Value::List(items) => {
            pyo3::types::PyList::new(py, items.iter().map(|i| from_setting(py, i)).collect::<PyResult<Vec<_>>>()?)?
                .into_any()
        }
    })
}

/// `obj` as an `N × columns` float64 array (any array-like: numpy arrays of any dtype, nested
/// lists); `name` names the argument in errors.
pub fn rows<'py>(obj: &Bound<'py, PyAny>, name: &str, columns: usize, dtype: &str) -> PyResult<Bound<'py, PyAny>> {
    let numpy = obj.py().import("numpy")?;
    let array = numpy
        .call_method1("asarray", (obj, dtype))
        .map_err(|e| PyValueError::new_err(format!("{name}: not an array of numbers ({})", e.value(obj.py()))))?;
    let shape: Vec<usize> = array.getattr("shape")?.extract()?;
    if shape.len() != 2 || shape[1] != columns {
        return Err(PyValueError::new_err(format!("{name}: expected shape (N, {columns}), got {shape:?}")));
    }
    numpy.call_method1("ascontiguousarray", (array,))
}

/// `obj` as rows of `N` f32 (`N` = 2 or 3), converted from float64.
pub fn float_rows<const N: usize>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<[f32; N]>> {
    let array = rows(obj, name, N, "float64")?;
    let array: PyReadonlyArray2<'_, f64> = array.extract()?;
    let view = array.as_array();
    let mut out = Vec::with_capacity(array.shape()[0]);
    for (i, row) in view.rows().into_iter().enumerate() {
        let mut r = [0.0f32; N];
        for (c, &v) in row.iter().enumerate() {
            if !v.is_finite() || v.abs() > f32::MAX as f64 {
                return Err(PyValueError::new_err(format!("{name}[{i}, {c}]: {v} is not a finite float32")));
            }
            r[c] = v as f32;
        }
        out.push(r);
    }
    Ok(out)
}

/// `obj` as a 4 × 4 float matrix, row-major.
pub fn matrix4(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[[f32; 4]; 4]> {
    let r = float_rows::<4>(obj, name)?;
    r.try_into().map_err(|r: Vec<[f32; 4]>| {
        PyValueError::new_err(format!("{name}: expected shape (4, 4), got ({}, 4)", r.len()))
    })
}

/// Faces `obj` (integers) as triangles of u32 vertex indices below `vertices`.
pub fn faces(obj: &Bound<'_, PyAny>, name: &str, vertices: usize) -> PyResult<Vec<[u32; 3]>> {
    let numpy = obj.py().import("numpy")?;
    let array = numpy.call_method1("asarray", (obj,))?;
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    let size: usize = array.getattr("size")?.extract()?;
    if !matches!(kind.as_str(), "i" | "u") && size > 0 {
        return Err(PyValueError::new_err(format!("{name}: expected integer vertex indices, got dtype kind '{kind}'")));
    }
    let array = rows(&array, name, 3, "int64")?;
    let array: PyReadonlyArray2<'_, i64> = array.extract()?;
    let mut out = Vec::with_capacity(array.shape()[0]);
    for (i, row) in array.as_array().rows().into_iter().enumerate() {
        let mut t = [0u32; 3];
        for (c, &v) in row.iter().enumerate() {
            if v < 0 || v as u64 >= vertices as u64 {
                return Err(PyValueError::new_err(format!(
                    "{name}[{i}, {c}]: vertex index {v} is out of range (the mesh has {vertices} vertices)"
                )));
            }
            t[c] = v as u32;
        }
        out.push(t);
    }
    Ok(out)
}

/// The Python type name of `obj`, for messages.
pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into())
}

/// An image array (H × W, or H × W × C with C = 1 to 4; row 0 at the top) as texels: uint8
/// stays 8-bit (sRGB codes when `srgb`, as colour textures are; linear otherwise), floats
/// become linear float RGB(A) (one or two channels as grey).
pub fn texels(obj: &Bound<'_, PyAny>, name: &str, srgb: bool) -> PyResult<lambert::texture::Texels> {
    use lambert::texture::TexelData;
    let np = obj.py().import("numpy")?;
    let shape: Vec<usize> = obj.getattr("shape")?.extract()?;
    let (h, w, c) = match shape[..] {
        [h, w] => (h, w, 1),
        [h, w, c] if (1..=4).contains(&c) => (h, w, c),
        _ => {
            return Err(PyValueError::new_err(format!(
                "{name}: expected an H × W or H × W × (1..4) image, got shape {shape:?}"
            )))
        }
    };
    let too_big = |_| PyValueError::new_err(format!("{name}: a {w} × {h} image is too large"));
    let (wu, hu) = (u32::try_from(w).map_err(too_big)?, u32::try_from(h).map_err(too_big)?);
    let kind: String = obj.getattr("dtype")?.getattr("kind")?.extract()?;
    let itemsize: usize = obj.getattr("dtype")?.getattr("itemsize")?.extract()?;
    let contiguous = |dtype: &str| np.call_method1("ascontiguousarray", (obj, dtype));
    let data = if kind == "u" && itemsize == 1 {
        let a = contiguous("uint8")?;
        let a = a.downcast::<numpy::PyArrayDyn<u8>>()?.readonly();
        let bytes = a.as_slice()?;
        match c {
            1 => TexelData::L8(bytes.to_vec()),
            2 => TexelData::La8(bytes.chunks_exact(2).map(|p| [p[0], p[1]]).collect()),
            3 => TexelData::Rgb8(bytes.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect()),
            _ => TexelData::Rgba8(bytes.chunks_exact(4).map(|p| [p[0], p[1], p[2], p[3]]).collect()),
        }
    } else if kind == "f" {
        let a = contiguous("float32")?;
        let a = a.downcast::<numpy::PyArrayDyn<f32>>()?.readonly();
        let v = a.as_slice()?;
        if v.iter().any(|x| !x.is_finite()) {
            return Err(PyValueError::new_err(format!("{name}: the image has non-finite values")));
        }
        match c {
            1 | 2 => TexelData::Rgb32F(v.chunks_exact(c).map(|p| [p[0]; 3]).collect()),
            3 => TexelData::Rgb32F(v.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect()),
            _ => TexelData::Rgba32F(v.chunks_exact(4).map(|p| [p[0], p[1], p[2], p[3]]).collect()),
        }
    } else {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected a uint8 or float image, got dtype {kind}{itemsize}"
        )));
    };
    lambert::texture::Texels::new(wu, hu, srgb, data).map_err(|e| PyValueError::new_err(format!("{name}: {e}")))
}
