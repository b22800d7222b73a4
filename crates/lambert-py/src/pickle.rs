//! The pickled form of scenes and results: what Ray (or `multiprocessing`, or `pickle`)
//! sends between processes. The engine's scene model and film serialize with serde; here
//! they travel as postcard (a compact binary serde format) behind a header that names the
//! kind and the Lambert version, since the form is not a file format and may change
//! between versions: a payload from another version is refused with a message saying so.
//!
//! A decoded scene is checked by `Scene::validate` (and its images by the engine's
//! constructors) before anything renders it.

use pyo3::exceptions::PyValueError;
use pyo3::PyResult;
use serde::de::DeserializeOwned;
use serde::Serialize;

/// The first bytes of every payload: `LMB`, then the kind.
const MAGIC: &[u8; 3] = b"LMB";

/// What a payload holds.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Kind {
    /// A `lambert.Scene`.
    Scene = b'S' as isize,
    /// A `lambert.Result`.
    Result = b'R' as isize,
    /// A `lambert.Camera`.
    Camera = b'C' as isize,
}

/// The payload of `value`: header (magic, kind, version) then postcard.
pub fn encode<T: Serialize>(kind: Kind, value: &T) -> PyResult<Vec<u8>> {
    let mut out = Vec::with_capacity(64);
    out.extend_from_slice(MAGIC);
    out.push(kind as u8);
    let version = env!("CARGO_PKG_VERSION").as_bytes();
    out.push(version.len() as u8);
    out.extend_from_slice(version);
    postcard::to_io(value, &mut out).map_err(|e| PyValueError::new_err(format!("cannot pickle the {kind:?}: {e}")))?;
    Ok(out)
}

/// The value of a payload made by [`encode`] with the same kind and version.
pub fn decode<T: DeserializeOwned>(kind: Kind, data: &[u8]) -> PyResult<T> {
    let bad = |why: String| PyValueError::new_err(format!("not a pickled lambert.{kind:?}: {why}"));
    let rest = data.strip_prefix(MAGIC.as_slice()).ok_or_else(|| bad("no Lambert header".into()))?;
    let (&k, rest) = rest.split_first().ok_or_else(|| bad("truncated header".into()))?;
    if k != kind as u8 {
        return Err(bad(format!("it holds a '{}'", k as char)));
    }
    let (&n, rest) = rest.split_first().ok_or_else(|| bad("truncated header".into()))?;
    if rest.len() < n as usize {
        return Err(bad("truncated header".into()));
    }
    let (version, body) = rest.split_at(n as usize);
    let ours = env!("CARGO_PKG_VERSION");
    if version != ours.as_bytes() {
        return Err(bad(format!(
            "it was pickled by Lambert {}, this is {ours} (install one version on every node)",
            String::from_utf8_lossy(version)
        )));
    }
    postcard::from_bytes(body).map_err(|e| bad(e.to_string()))
}
