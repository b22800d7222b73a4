//! The stitch manifest: a small TOML file naming perspective images and their known
//! rotations, for stitching given images (photographs, or renders written earlier).
//!
//! ```toml
//! fov_deg = 60            # vertical field of view of every image (or per image)
//! [[image]]
//! file = "view0.png"      # relative to the manifest's folder, and inside it
//! yaw_deg = 0             # the view's orientation in panorama space (super::view)
//! pitch_deg = 0
//! roll_deg = 0
//! [[image]]
//! file = "view1.png"
//! yaw_deg = 45
//! ```
//!
//! PNG images are decoded from sRGB to linear, EXR and HDR are linear already
//! ([`crate::image::io::read_image`]).

use super::stitch::StitchInput;
use super::view::Orientation;
use crate::{Error, FileLoc, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The largest number of images a manifest may name.
pub const MAX_IMAGES: usize = 1024;

/// One `[[image]]` entry.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ImageEntry {
    /// The image file, relative to the manifest.
    pub file: PathBuf,
    /// Turn to the right, degrees.
    #[serde(default)]
    pub yaw_deg: f32,
    /// Turn up, degrees.
    #[serde(default)]
    pub pitch_deg: f32,
    /// Turn about the view axis, degrees.
    #[serde(default)]
    pub roll_deg: f32,
    /// This image's vertical field of view, degrees (else the manifest's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fov_deg: Option<f32>,
}

/// A manifest (see the module docs).
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The images' vertical field of view, degrees, unless an entry gives its own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fov_deg: Option<f32>,
    /// The images.
    #[serde(default)]
    pub image: Vec<ImageEntry>,
}

impl Manifest {
    /// Parses the manifest file at `path`.
    ///
    /// # Errors
    /// An unreadable file, bad TOML or unknown keys (naming the file and line), no images
    /// or too many.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let m: Manifest = toml::from_str(&text).map_err(|e| {
            let line = e.span().map(|s| text[..s.start].lines().count().max(1));
            let loc = match line {
                Some(l) => FileLoc::line(path, l),
                None => FileLoc::file(path),
            };
            Error::parse(loc, e.message().to_string())
        })?;
        if m.image.is_empty() || m.image.len() > MAX_IMAGES {
            let why = format!("needs 1 to {MAX_IMAGES} [[image]] entries, not {}", m.image.len());
            return Err(Error::parse(FileLoc::file(path), why));
        }
        Ok(m)
    }

    /// Reads every image (relative to `folder`, which must contain it) with its rotation.
    ///
    /// # Errors
    /// A missing field of view, a file outside `folder` or unreadable, a bad rotation.
    pub fn inputs(&self, folder: &Path) -> Result<Vec<StitchInput>> {
        let root = folder.canonicalize().map_err(|e| Error::io(folder, e))?;
        let mut out = Vec::with_capacity(self.image.len());
        for (i, e) in self.image.iter().enumerate() {
            let what = |m: String| Error::invalid(format!("image[{i}] ({})", e.file.display()), m);
            let fov =
                e.fov_deg.or(self.fov_deg).ok_or_else(|| what("needs `fov_deg` (or a manifest-wide one)".into()))?;
            let path = folder.join(&e.file);
            let real = path.canonicalize().map_err(|err| Error::io(&path, err))?;
            if !real.starts_with(&root) || !real.is_file() {
                return Err(what(format!("must be a file inside the manifest's folder {}", folder.display())));
            }
            let image = crate::image::io::read_image(&real)?;
            let o = Orientation { yaw_deg: e.yaw_deg, pitch_deg: e.pitch_deg, roll_deg: e.roll_deg };
            out.push(StitchInput::new(image, fov, o.pano_from_view()).map_err(|err| what(err.to_string()))?);
        }
        Ok(out)
    }

    /// The manifest as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a manifest serializes")
    }
}
