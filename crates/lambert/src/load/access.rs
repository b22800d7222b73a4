//! Safe file access: which files a scene may make Lambert read.
//!
//! A scene names other files: a scene file its models and textures, an OBJ its `mtllib`
//! libraries, an MTL its texture maps, a glTF its buffers and images. A scene from a stranger
//! must not read `/etc/passwd` or `~/.ssh/id_rsa` and hand it back as a texture, nor block on
//! a FIFO. Every such reference goes through [`Files::resolve`]:
//!
//! 1. **URIs.** A `file://` (or `file:`) prefix is stripped and percent-escapes are decoded;
//!    glTF URIs are always percent-decoded (the glTF loader does it before calling here).
//!    `data:` URIs are decoded by the glTF loader and never reach the file system. Every other
//!    scheme (`http:`, `https:`, `ftp:` …) is refused: Lambert never reaches the network.
//! 2. **Relative to the naming file.** Backslashes become slashes (Windows exporters write
//!    them), and a relative path is taken from the folder of the file that names it.
//! 3. **Canonical.** `..` components and symbolic links are resolved. When the file does not
//!    exist and the reference names folders (a Windows absolute path such as
//!    `C:\Users\me\wood.png`, or a folder that did not travel with the model), a file of the
//!    same name beside the naming file is used, with a warning, as Blender and assimp do.
//! 4. **Confined.** The canonical path must lie under the *root*, the folder of the top-level
//!    file the user loaded, or under a folder of [`LoadOptions::allow_paths`] (the command
//!    line's `--allow-path DIR`; `--allow-path /` allows every file).
//! 5. **Regular files only.** A FIFO or `/dev/stdin` would block and `/dev/zero` never ends.
//!
//! [`Files`] also records every file read (the `sources` that outputs may never overwrite),
//! collects the loaders' warnings, and decodes each texture image once per load, however many
//! materials, models and scene files name it ([`Files::texture`]).

use crate::load::model::texture::{self, ColorSpace};
use crate::texture::Texels;
use crate::{Error, FileLoc, Result};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// How a load may reach the file system beyond the top-level file.
///
/// Every file a scene names (models, textures, `mtllib` libraries, glTF buffers and images)
/// resolves relative to the file naming it; `file://` URIs and percent-escapes are decoded,
/// `..` and symbolic links resolved, network URIs refused. The result must be a regular file
/// below the top-level file's folder or below one of [`LoadOptions::allow_paths`]; otherwise
/// the load fails with an error naming the file, the line or field, and where the reference
/// led (`docs/reliability.md`, "Safe file access").
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LoadOptions {
    /// Folders, besides the top-level file's own folder, whose files (and everything below
    /// them) the scene may name. `/` allows every file. Each must exist.
    pub allow_paths: Vec<PathBuf>,
}

/// One load's access to files: the confinement, the files read, the warnings, and the
/// decoded textures.
#[derive(Debug)]
pub(crate) struct Files {
    /// The canonical folder of the top-level file.
    root: PathBuf,
    /// Canonical folders allowed besides the root.
    allowed: Vec<PathBuf>,
    /// Every file read, in order, each once.
    pub(crate) sources: Vec<PathBuf>,
    /// What was wrong in the files but recovered from, each naming the file and line.
    pub(crate) warnings: Vec<String>,
    /// Decoded image files by canonical path.
    images: HashMap<PathBuf, Arc<image::DynamicImage>>,
    /// Texels by canonical file and colour space.
    textures: HashMap<(PathBuf, ColorSpace), Arc<Texels>>,
}

impl Files {
    /// Access for a load whose top-level file is `top` (which need not exist: a scene given
    /// as text names its folder through it). The caller records `top` as a source if it is
    /// one.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] `allow_path` when an allowed folder does not exist.
    pub(crate) fn new(top: &Path, options: &LoadOptions) -> Result<Self> {
        let folder = top.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let root = std::fs::canonicalize(folder).unwrap_or_else(|_| absolute(folder));
        let allowed = options
            .allow_paths
            .iter()
            .map(|p| {
                std::fs::canonicalize(p)
                    .map_err(|e| Error::invalid("allow_path", format!("cannot allow '{}': {e}", p.display())))
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            root,
            allowed,
            sources: Vec::new(),
            warnings: Vec::new(),
            images: HashMap::new(),
            textures: HashMap::new(),
        })
    }

    /// Records a file that was read (once).
    pub(crate) fn add_source(&mut self, path: &Path) {
        if !self.sources.iter().any(|p| p == path) {
            self.sources.push(path.to_path_buf());
        }
    }

    /// Resolves `reference`, named at `at` (whose file's folder relative references start
    /// from), to the canonical path of a regular file the load may read. See the module
    /// documentation for the rules.
    ///
    /// # Errors
    /// [`Error::Parse`] at `at` when the reference is a network URI, names no file, lies
    /// outside the allowed folders, or is not a regular file.
    pub(crate) fn resolve(&mut self, at: &FileLoc, reference: &str) -> Result<PathBuf> {
        let fail = |message: String| Error::parse(at.clone(), message);
        let path = plain_path(reference).map_err(fail)?;
        let folder = at.path.parent().unwrap_or(Path::new(""));
        let joined = folder.join(&path);
        let canonical = match std::fs::canonicalize(&joined) {
            Ok(c) => c,
            Err(_) => {
                let beside = Path::new(&path).file_name().map(|name| folder.join(name));
                match beside.filter(|b| *b != joined).and_then(|b| std::fs::canonicalize(b).ok()) {
                    Some(c) if c.is_file() => {
                        self.warnings.push(format!(
                            "{at}: '{reference}' not found; using {} (the file of that name beside {})",
                            c.display(),
                            at.path.display()
                        ));
                        c
                    }
                    _ => return Err(fail(format!("file '{reference}' not found (looked for {})", joined.display()))),
                }
            }
        };
        if !self.may_read(&canonical) {
            let dir = canonical.parent().unwrap_or(&canonical);
            return Err(fail(format!(
                "file '{reference}' resolves to {}, outside the scene's folder {}: a scene may only read \
                 files below its own folder; allow this one with --allow-path {} (LoadOptions::allow_paths)",
                canonical.display(),
                self.root.display(),
                dir.display()
            )));
        }
        if !canonical.is_file() {
            return Err(fail(format!(
                "'{reference}' ({}) is not a regular file (only regular files are read)",
                canonical.display()
            )));
        }
        Ok(canonical)
    }

    /// Whether a canonical path lies below the root or an allowed folder.
    fn may_read(&self, canonical: &Path) -> bool {
        canonical.starts_with(&self.root) || self.allowed.iter().any(|a| canonical.starts_with(a))
    }

    /// Reads a file [`Files::resolve`] returned, recording it as a source.
    ///
    /// # Errors
    /// [`Error::Io`] naming the file.
    pub(crate) fn read(&mut self, path: &Path) -> Result<Vec<u8>> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        self.add_source(path);
        Ok(bytes)
    }

    /// The image file `path` (from [`Files::resolve`]) decoded, once per load.
    ///
    /// # Errors
    /// [`Error::Io`] when the file cannot be read; [`Error::Image`] when it cannot be
    /// decoded or is larger than a texture may be.
    pub(crate) fn image(&mut self, path: &Path) -> Result<Arc<image::DynamicImage>> {
        if let Some(i) = self.images.get(path) {
            return Ok(Arc::clone(i));
        }
        let bytes = self.read(path)?;
        let image = Arc::new(texture::decode(path, &bytes)?);
        self.images.insert(path.to_path_buf(), Arc::clone(&image));
        Ok(image)
    }

    /// The texels of the texture file `path` (from [`Files::resolve`]) in colour space
    /// `space`, converted on first use and shared by every later one.
    ///
    /// # Errors
    /// As [`Files::image`].
    pub(crate) fn texture(&mut self, path: &Path, space: ColorSpace) -> Result<Arc<Texels>> {
        let key = (path.to_path_buf(), space);
        if let Some(t) = self.textures.get(&key) {
            return Ok(Arc::clone(t));
        }
        let image = self.image(path)?;
        let texels = Arc::new(texture::texels(path, &image, space)?);
        self.textures.insert(key, Arc::clone(&texels));
        Ok(texels)
    }
}

/// `path` made absolute against the working directory, without touching the file system.
fn absolute(path: &Path) -> PathBuf {
    std::env::current_dir().map(|d| d.join(path)).unwrap_or_else(|_| path.to_path_buf())
}

/// The file path a reference names: `file:` URIs stripped and percent-decoded, backslashes
/// turned into slashes; an error for any other URI scheme.
fn plain_path(reference: &str) -> std::result::Result<String, String> {
    let reference = reference.trim();
    if reference.is_empty() {
        return Err("an empty file reference".into());
    }
    let path = match scheme(reference) {
        Some(s) if s.eq_ignore_ascii_case("file") => {
            let rest = &reference[s.len() + 1..];
            // file:///abs, file://localhost/abs, file:/abs, file:rel
            let rest = match rest.strip_prefix("//") {
                Some(r) => r.strip_prefix("localhost").unwrap_or(r),
                None => rest,
            };
            if !rest.is_empty() && !rest.starts_with('/') && reference[s.len() + 1..].starts_with("//") {
                return Err(format!("'{reference}' names a file on another host; Lambert reads local files only"));
            }
            percent_decode(rest).ok_or_else(|| format!("'{reference}' is not valid UTF-8 once percent-decoded"))?
        }
        Some(s) if s.eq_ignore_ascii_case("data") => {
            return Err(format!("'{}…' is a data: URI, which only glTF files may use", truncate(reference, 24)))
        }
        Some(_) => {
            return Err(format!(
                "'{reference}' is a network URI; Lambert never fetches files over a network (download it and \
                 name the local file)"
            ))
        }
        None => reference.to_string(),
    };
    Ok(path.replace('\\', "/"))
}

/// The URI scheme of a reference (`http` of `http://…`), if it has one. One letter before
/// the colon is a Windows drive (`C:`), not a scheme.
fn scheme(reference: &str) -> Option<&str> {
    let colon = reference.find(':')?;
    let s = &reference[..colon];
    let mut chars = s.chars();
    let first = chars.next()?;
    (s.len() >= 2 && first.is_ascii_alphabetic() && chars.all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c)))
        .then_some(s)
}

fn truncate(s: &str, n: usize) -> &str {
    s.char_indices().nth(n).map_or(s, |(i, _)| &s[..i])
}

/// Decodes the percent-escapes of a URI path (`%20` → space); `None` if the result is not
/// UTF-8. A `%` not followed by two hex digits stays as it is.
pub(crate) fn percent_decode(uri: &str) -> Option<String> {
    String::from_utf8(percent_decode_bytes(uri)).ok()
}

/// The bytes a percent-encoded string stands for.
pub(crate) fn percent_decode_bytes(uri: &str) -> Vec<u8> {
    let b = uri.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b.get(i + 1..i + 3).and_then(|h| std::str::from_utf8(h).ok());
            if let Some(v) = hex.and_then(|h| u8::from_str_radix(h, 16).ok()) {
                out.push(v);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("a%20b.bin").as_deref(), Some("a b.bin"));
        assert_eq!(percent_decode("100%").as_deref(), Some("100%"));
        assert_eq!(percent_decode("%2e%2E/x").as_deref(), Some("../x"));
        assert_eq!(percent_decode("%FF"), None);
    }

    #[test]
    fn references_become_plain_paths_or_are_refused() {
        assert_eq!(plain_path("tex\\wood.png").unwrap(), "tex/wood.png");
        assert_eq!(plain_path("C:\\Users\\me\\wood.png").unwrap(), "C:/Users/me/wood.png");
        assert_eq!(plain_path("file:///tmp/a%20b.png").unwrap(), "/tmp/a b.png");
        assert_eq!(plain_path("file://localhost/tmp/a.png").unwrap(), "/tmp/a.png");
        assert_eq!(plain_path("FILE:rel.png").unwrap(), "rel.png");
        for network in ["http://example.com/a.png", "https://x/y.bin", "ftp://h/f", "smb://h/share/f.png"] {
            assert!(plain_path(network).unwrap_err().contains("never fetches"), "{network}");
        }
        assert!(plain_path("file://server/share/a.png").unwrap_err().contains("another host"));
        assert!(plain_path("data:image/png;base64,AAAA").unwrap_err().contains("only glTF"));
        assert!(plain_path("  ").unwrap_err().contains("empty"));
        assert_eq!(scheme("C:/x"), None);
        assert_eq!(scheme("a+b.c-d:x"), Some("a+b.c-d"));
        assert_eq!(scheme("1a:x"), None);
    }
}
