//! Rust errors and panics as Python exceptions: the one mapping every function uses.
//!
//! | `lambert::Error` | Python |
//! | --- | --- |
//! | `Io` of a missing file | `FileNotFoundError` |
//! | `Io`, any other | `OSError` |
//! | `Parse`, `InvalidParameter`, `DegenerateGeometry`, `UnsupportedFormat`, `Image` | `ValueError` |
//! | `Cancelled` | `KeyboardInterrupt` |
//! | a panic (an engine bug) | `RuntimeError` |
//!
//! The message is the Rust error's (the file, the line or field, and what is wrong).

use pyo3::exceptions::{PyFileNotFoundError, PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;

/// `e` as the Python exception of the table above.
pub fn to_py(e: lambert::Error) -> PyErr {
    let message = e.to_string();
    match e {
        lambert::Error::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(message)
        }
        lambert::Error::Io { .. } => PyOSError::new_err(message),
        lambert::Error::Parse { .. }
        | lambert::Error::InvalidParameter { .. }
        | lambert::Error::DegenerateGeometry { .. }
        | lambert::Error::UnsupportedFormat { .. }
        | lambert::Error::Image { .. } => PyValueError::new_err(message),
        lambert::Error::Cancelled => PyKeyboardInterrupt::new_err(message),
    }
}

/// `Result<T, lambert::Error>` as a `PyResult`.
pub trait IntoPy<T> {
    /// The error as its Python exception.
    fn py(self) -> pyo3::PyResult<T>;
}

impl<T> IntoPy<T> for lambert::Result<T> {
    fn py(self) -> pyo3::PyResult<T> {
        self.map_err(to_py)
    }
}

/// Runs `f`, turning a panic (an engine bug) into a `RuntimeError` with the panic's message
/// rather than PyO3's `PanicException` (a `BaseException` that `except Exception` misses).
pub fn guarded<T>(f: impl FnOnce() -> pyo3::PyResult<T>) -> pyo3::PyResult<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|p| Err(panicked(p)))
}

/// A caught panic's payload as a `RuntimeError`.
pub fn panicked(payload: Box<dyn std::any::Any + Send>) -> PyErr {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string());
    PyRuntimeError::new_err(format!("internal error in the Lambert engine (please report it): {what}"))
}
