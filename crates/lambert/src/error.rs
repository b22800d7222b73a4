//! The library's error type.
//!
//! Every fallible operation returns [`Result`]. Variants carry the context a user needs to
//! fix the input: the file, the line or field, and what was wrong.

use std::path::PathBuf;

/// A location in an input file, for error messages.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FileLoc {
    /// The file.
    pub path: PathBuf,
    /// 1-based line, if known.
    pub line: Option<usize>,
    /// The field or element, if known (e.g. `camera.fov_deg`, `accessor 3`).
    pub field: Option<String>,
}

impl FileLoc {
    /// A location naming only the file.
    pub fn file(path: impl Into<PathBuf>) -> Self {
        Self { path: path.into(), line: None, field: None }
    }
    /// A location naming a line of the file.
    pub fn line(path: impl Into<PathBuf>, line: usize) -> Self {
        Self { path: path.into(), line: Some(line), field: None }
    }
    /// A location naming a field of the file.
    pub fn field(path: impl Into<PathBuf>, field: impl Into<String>) -> Self {
        Self { path: path.into(), line: None, field: Some(field.into()) }
    }
}

impl std::fmt::Display for FileLoc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.path.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        if let Some(field) = &self.field {
            write!(f, " ({field})")?;
        }
        Ok(())
    }
}

/// Everything that can go wrong in Lambert.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// An input file is malformed.
    #[error("{loc}: {message}")]
    Parse {
        /// Where.
        loc: FileLoc,
        /// What is wrong.
        message: String,
    },
    /// A parameter (setting, scene field, function argument) has an invalid value.
    #[error("invalid {name}: {reason}")]
    InvalidParameter {
        /// The parameter's name, as the user spells it.
        name: String,
        /// Why it is invalid.
        reason: String,
    },
    /// Geometry that cannot be used (NaN positions, out-of-range indices, ...).
    #[error("degenerate geometry: {what}")]
    DegenerateGeometry {
        /// What is wrong, naming the mesh.
        what: String,
    },
    /// A file format Lambert does not read or write.
    #[error("{}: unsupported format: {reason}", path.display())]
    UnsupportedFormat {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// An image could not be encoded or decoded.
    #[error("{}: {message}", path.display())]
    Image {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// A render was stopped by its [`crate::Progress::cancelled`] (a Ctrl-C, a closed
    /// window); it produced no film.
    #[error("the render was cancelled")]
    Cancelled,
}

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid(name: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::InvalidParameter { name: name.into(), reason: reason.into() }
    }
    /// Shorthand for [`Error::Parse`].
    pub fn parse(loc: FileLoc, message: impl Into<String>) -> Self {
        Error::Parse { loc, message: message.into() }
    }
    /// Shorthand for [`Error::Io`].
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io { path: path.into(), source }
    }
}

/// `Result` with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
